"""``--creep-coefficients pair|preset``: a wheel-rail pair's own creep coefficients and normal load.

For a wheel-rail pair, ``pair`` (the default) makes the pair's source imply its Kalker
coefficients at the centred position (``f_T = f11``, ``f_L = f22`` per wheel, converted from N to
the preset's force unit; :func:`dfhunt.geometry.with_pair_creep_coefficients`, axle load the
preset's ``W``, steel), applied with ``r0`` and ``l`` by
:meth:`~dfhunt.geometry.ProfileSource.vehicle`, and, with a saturating creep law, replaces the
Coulomb limit's ``N = W/2`` by the pair's normal load; ``preset`` keeps the preset's, bit for bit.
A name given by ``--set`` (or varied by ``study --vary``) keeps its value.  Like :mod:`._common`
it imports nothing heavy at module level.
"""

from __future__ import annotations

from ._choices import CREEP_COEFFICIENT_SOURCES

__all__ = ["add_creep_coefficients_option", "pair_creep_source", "vehicle_from_args"]


def add_creep_coefficients_option(parser) -> None:
    """``--creep-coefficients pair|preset`` (default ``pair``)."""
    parser.add_argument(
        "--creep-coefficients", choices=CREEP_COEFFICIENT_SOURCES, default="pair",
        help="for a wheel-rail pair: 'pair' (default) uses the pair's own Kalker creep coefficients "
             "at y = 0 (f_T = f11, f_L = f22 per wheel, from Hertz's patch under the preset's axle "
             "load W, steel) and, with a saturating --creep law, its own normal load; 'preset' "
             "keeps the preset's f_L, f_T and N = W/2")


def pair_creep_source(args, src, params, creep, varied=()):
    """``(src, creep, said)``: a pair's source implying its creep coefficients (module docstring).

    Anything but a pair, or ``--creep-coefficients preset``, comes back unchanged with nothing
    said.  A centred contact without a Hertz patch (a two-point or conformal contact) raises
    ``ValueError`` naming ``--creep-coefficients preset``.
    """
    import dataclasses

    if getattr(src, "kind", "") != "pair" or getattr(args, "creep_coefficients", "preset") == "preset":
        return src, creep, []
    from ..geometry import with_pair_creep_coefficients
    from ._profiles import given_from_args

    src, pc = with_pair_creep_coefficients(src, params)
    said = [pc.statement()]
    kept = sorted({"f_L", "f_T"} & (given_from_args(args) | set(varied)))
    if kept:
        said.append(f"{', '.join(kept)} from --set or --vary (not the pair's)")
    if not creep.is_linear:
        creep = dataclasses.replace(creep, normal_force=pc.normal_load_in(params))
    return src, creep, said


def vehicle_from_args(args, src, params, creep, varied=()):
    """``(params, profile, creep, said)``: :func:`pair_creep_source`, then the source's vehicle.

    ``src`` None: the source of ``--profile`` (:func:`._profiles.read_source_from_args`).
    """
    from ._profiles import cli_names, given_from_args, max_amplitude_from_args, read_source_from_args, set_units_said

    src = read_source_from_args(args, params) if src is None else src
    src, creep, creep_said = pair_creep_source(args, src, params, creep, varied)
    params, said = src.vehicle(params, given=given_from_args(args), varied=varied, names=cli_names())
    return (params, src.profile, creep,
            said + creep_said + max_amplitude_from_args(args, params.units)[1] + set_units_said(args, params.units))
