"""``--creep-coefficients pair|preset``: a wheel-rail pair's own creep coefficients and normal load.

For a wheel-rail pair, ``pair`` (the default) replaces the preset's ``f_L`` and ``f_T`` by the
pair's Kalker coefficients at the centred position (``f_T = f11``, ``f_L = f22`` per wheel,
converted from N to the preset's force unit; :func:`dfhunt.geometry.pair_creep_coefficients`,
axle load the preset's ``W``, steel) and, with a saturating creep law, the Coulomb limit's
``N = W/2`` by the pair's normal load; ``preset`` keeps the preset's, bit for bit.  A name given
by ``--set`` keeps its value.  Like :mod:`._common` it imports nothing heavy at module level.
"""

from __future__ import annotations

from ._choices import CREEP_COEFFICIENT_SOURCES

__all__ = ["add_creep_coefficients_option", "pair_creep_from_args"]


def add_creep_coefficients_option(parser) -> None:
    """``--creep-coefficients pair|preset`` (default ``pair``)."""
    parser.add_argument(
        "--creep-coefficients", choices=CREEP_COEFFICIENT_SOURCES, default="pair",
        help="for a wheel-rail pair: 'pair' (default) uses the pair's own Kalker creep coefficients "
             "at y = 0 (f_T = f11, f_L = f22 per wheel, from Hertz's patch under the preset's axle "
             "load W, steel) and, with a saturating --creep law, its own normal load; 'preset' "
             "keeps the preset's f_L, f_T and N = W/2")


def pair_creep_from_args(args, params, creep, contact, varied=()):
    """``(params, creep, said)`` with the pair's creep coefficients (module docstring).

    ``contact`` is the pair's :class:`~dfhunt.geometry.ContactGeometry` at ``y = 0`` (None: not a
    pair, nothing changes).  A centred contact without a Hertz patch (a two-point or conformal
    contact) raises ``ValueError`` naming ``--creep-coefficients preset``.
    """
    import dataclasses

    if contact is None or getattr(args, "creep_coefficients", "preset") == "preset":
        return params, creep, []
    from ..geometry import pair_creep_coefficients

    W = float(params.W) * params.units.factor_to_si({"force": 1})
    pc = pair_creep_coefficients(contact, W)
    new, said = pc.to_params(params)
    overrides = {item.split("=", 1)[0].strip() for item in getattr(args, "overrides", ())}
    kept = sorted({"f_L", "f_T"} & (overrides | set(varied)))
    if kept:
        new = new.replace(**{k: getattr(params, k) for k in kept})
        said.append(f"{', '.join(kept)} from --set or --vary (not the pair's)")
    if not creep.is_linear:
        creep = dataclasses.replace(creep, normal_force=pc.normal_load_in(params))
    return new, creep, said
