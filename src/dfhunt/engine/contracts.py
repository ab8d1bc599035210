"""The block contract checked on user code, cheaply: real outputs, a (y, state) pair, a state
that is not None, and one spot check of a closed form against the block's own map."""

from __future__ import annotations

import numpy as np

__all__ = ["checked_hook", "complex_refusal", "spot_check_closed_form", "CLOSED_FORM_SPOT_RTOL"]

#: Relative disagreement above which a user block's closed-form describing function is refused
#: against its own map (one numeric spot check per block, :meth:`Block.describing_function`).
CLOSED_FORM_SPOT_RTOL = 1e-2


def complex_refusal(block, hook: str, y) -> ValueError:
    return ValueError(
        f"block {block.name!r}: {hook} returned complex values (dtype {np.asarray(y).dtype}); a "
        "block's output is real. Return the real part explicitly (np.real) if that is meant, or "
        "fix the map.")


def checked_hook(hook: str, func):
    """``func`` (a block hook) with its output checked against the contract: real values; a
    ``(y, state)`` pair from ``_step``; a state that is not ``None`` from ``_initial_state``.
    The checks cost a dtype test per call; the values pass through unchanged."""
    import functools

    if hook in ("_map", "_map_rate"):
        @functools.wraps(func)
        def checked(self, *args):
            y = func(self, *args)
            if np.iscomplexobj(y):
                raise complex_refusal(self, hook, y)
            return y
    elif hook == "_step":
        @functools.wraps(func)
        def checked(self, x, state):
            out = func(self, x, state)
            if not (isinstance(out, tuple) and len(out) == 2):
                raise ValueError(f"block {self.name!r}: _step must return a pair (y, state); got "
                                 f"{type(out).__name__}.")
            if np.iscomplexobj(out[0]):
                raise complex_refusal(self, hook, out[0])
            return out
    else:  # _initial_state
        @functools.wraps(func)
        def checked(self, x0):
            state = func(self, x0)
            if state is None:
                raise ValueError(
                    f"block {self.name!r} (memory = True): _initial_state returned None; it must "
                    "return the block's state (e.g. an array shaped like x0), which _step then "
                    "receives and returns updated.")
            return state
    checked.__dfhunt_checked__ = True
    return checked


def spot_check_closed_form(block, ap, wp, val) -> None:
    """Once per block of user code: its closed form ``val`` at amplitudes ``ap`` (frequencies
    ``wp``) against the numeric engine on its own map at one amplitude (the middle one asked
    for); ``ValueError`` if they disagree by more than :data:`CLOSED_FORM_SPOT_RTOL`.  dfhunt's
    own blocks are checked by their tests."""
    from .numeric import numeric_sidf

    if type(block).__module__.split(".")[0] == "dfhunt" or block.__dict__.get("_closed_form_checked"):
        return
    i = ap.size // 2
    w = None if wp is None else wp[i:i + 1]
    ref = complex(np.asarray(numeric_sidf(block, ap[i:i + 1], w)).ravel()[0])
    got = complex(np.asarray(val).ravel()[i])
    if abs(got - ref) > CLOSED_FORM_SPOT_RTOL * max(abs(ref), 1e-12):
        raise ValueError(
            f"block {block.name!r}: its closed-form describing function gives {got:.6g} at "
            f"amplitude {ap[i]!r} but its own map gives {ref:.6g} (numeric engine); fix "
            "_describing_function or the map (method='numeric' uses the map alone).")
    block.__dict__["_closed_form_checked"] = True
