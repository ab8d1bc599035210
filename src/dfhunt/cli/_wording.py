"""The command line speaks in options: Python argument names in a message become options.

The compute layers raise messages in the caller's language, Python (``pass
overwrite=True``, ``use method='harmonic-balance'``), sometimes with the CLI's way in
parentheses (``overwrite=True (CLI: --force)``).  :func:`cli_wording` rewrites such a
message for the command line, in one place, rather than every message knowing both:

* ``<python> (CLI: <option>)`` -> ``<option>`` when ``<python>`` is an argument
  (``name=value``, ``name()``, ``without name``); else ``(<option>)``;
* ``(<python>, CLI: <option>)`` -> ``(<option>)``;
* ``name='value'`` / ``name=True`` -> ``--name value`` / ``--name`` when the command
  line has that option (``options``); so does an argument quoted as ```name```.
"""

from __future__ import annotations

import re

__all__ = ["cli_wording", "parser_options"]

_WITH_CLI = re.compile(r"(?:\b[\w.]+(?:=\S+|\(\))|\bwithout \w+) \(CLI: ([^)]*)\)")
_CLI_ONLY = re.compile(r"\(CLI: ([^)]*)\)")
_BOTH_INSIDE = re.compile(r"\((?:[\w.]+=[^,)\s]+|[\w.]+\(\)), CLI: ([^)]*)\)")
_QUOTED = re.compile(r"`([a-z][a-z0-9_]*)`(?: = )?")
_ARGUMENT = re.compile(r"\b([a-z][a-z0-9_]*)=(?:'([^']*)'|\"([^\"]*)\"|(True)\b)")


def parser_options(parser) -> set[str]:
    """Every ``--option`` of ``parser`` and its sub-command parsers."""
    found, todo = set(), [parser]
    while todo:
        p = todo.pop()
        for action in p._actions:
            found.update(s for s in action.option_strings if s.startswith("--"))
            if isinstance(getattr(action, "choices", None), dict):
                todo.extend(action.choices.values())
    return found


def cli_wording(message: str, options=frozenset()) -> str:
    """``message`` with its Python arguments named as command-line options.

    >>> cli_wording("exists. Pass overwrite=True (CLI: --force) or choose another path.")
    'exists. Pass --force or choose another path.'
    >>> cli_wording("use method='harmonic-balance' (or linear creep).", {"--method"})
    'use --method harmonic-balance (or linear creep).'
    >>> cli_wording("give the profile a validity (CLI: --max-amplitude).")
    'give the profile a validity (--max-amplitude).'
    >>> cli_wording("Resume it (resume=True, CLI: --resume) or delete it.", {"--resume"})
    'Resume it (--resume) or delete it.'
    >>> cli_wording("`speed` must be > 0 (ft/s); got -1.0.", {"--speed"})
    '--speed must be > 0 (ft/s); got -1.0.'
    >>> cli_wording("`speed` = 1e-300 ft/s is too small", {"--speed"})
    '--speed 1e-300 ft/s is too small'
    """
    text = _CLI_ONLY.sub(r"(\1)", _WITH_CLI.sub(r"\1", _BOTH_INSIDE.sub(r"(\1)", message)))
    def quoted(m):
        opt = f"--{m.group(1).replace('_', '-')}"
        return opt + (" " if m.group(0).endswith(" = ") else "") if opt in options else m.group(0)

    text = _QUOTED.sub(quoted, text)

    def option(m):
        opt = "--" + m.group(1).replace("_", "-")
        if opt not in options:
            return m.group(0)
        value = m.group(2) if m.group(2) is not None else m.group(3)
        return opt if m.group(4) else f"{opt} {value}"

    return _ARGUMENT.sub(option, text)
