"""``--creep-coefficients pair|preset``: a wheel-rail pair's own creep coefficients and normal load.

For a wheel-rail pair, ``pair`` (the default) makes the pair's source imply its Kalker
coefficients at the centred position (``f_T = f11``, ``f_L = f22`` per wheel, converted from N to
the preset's force unit; :func:`dfhunt.geometry.with_pair_creep_coefficients`, axle load the
preset's ``W``, steel), applied with ``r0`` and ``l`` by
:meth:`~dfhunt.geometry.ProfileSource.vehicle`, and, with a saturating creep law, replaces the
Coulomb limit's ``N = W/2`` by the pair's normal load; ``preset`` keeps the preset's, bit for bit.
Every command that takes ``--profile`` takes it (:func:`source_from_args` applies it;
``linear --preset VEHICLE`` puts the pair's ``f11``, ``f22`` on every wheelset of the vehicle).
A name given by ``--set`` (or varied by ``study --vary``) keeps its value.  Like :mod:`._common`
it imports nothing heavy at module level.
"""

from __future__ import annotations

from ._choices import CREEP_COEFFICIENT_SOURCES

__all__ = ["add_creep_coefficients_option", "pair_creep_source", "source_from_args", "vehicle_from_args",
           "vehicle_pair_creep"]


def add_creep_coefficients_option(parser) -> None:
    """``--creep-coefficients pair|preset`` (default ``pair``)."""
    if "--creep-coefficients" in parser._option_string_actions:
        return
    parser.add_argument(
        "--creep-coefficients", choices=CREEP_COEFFICIENT_SOURCES, default="pair",
        help="for a wheel-rail pair: 'pair' (default) uses the pair's own Kalker creep coefficients "
             "at y = 0 (f_T = f11, f_L = f22 per wheel, from Hertz's patch under the preset's axle "
             "load W, steel) and, with a saturating --creep law, its own normal load; 'preset' "
             "keeps the preset's f_L, f_T and N = W/2")


def pair_creep_source(args, src, params, creep, varied=()):
    """``(src, creep, said)``: a pair's source implying its creep coefficients (module docstring).

    Anything but a pair, or ``--creep-coefficients preset``, comes back unchanged with nothing
    said; ``creep`` None (a command without a creep law) stays None.  A centred contact without a Hertz patch (a two-point or conformal contact) raises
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
    if creep is not None and not creep.is_linear:
        creep = dataclasses.replace(creep, normal_force=pc.normal_load_in(params))
    return src, creep, said


def source_from_args(args, params, varied=()):
    """``(params, profile, said)`` of ``--profile``: the vehicle with what the source implies.

    A wheel-rail pair's ``r0`` and ``l`` (its contact set-up's) and, under
    ``--creep-coefficients pair`` (the default of every command that takes it), its creep
    coefficients ``f_L``, ``f_T`` (:func:`pair_creep_source`) replace the preset's
    unless ``--set`` gives them or ``varied`` (``study --vary``) names them; ``said`` holds one
    sentence per assumption, for the output (:meth:`~dfhunt.geometry.ProfileSource.vehicle`).
    """
    params, profile, _, said = vehicle_from_args(args, None, params, None, varied)
    return params, profile, said


def vehicle_from_args(args, src, params, creep, varied=()):
    """``(params, profile, creep, said)``: :func:`pair_creep_source`, then the source's vehicle.

    ``src`` None: the source of ``--profile`` (:func:`._profiles.read_source_from_args`);
    ``creep`` None: a command without a creep law.
    """
    from ._profiles import cli_names, given_from_args, max_amplitude_from_args, read_source_from_args, set_units_said

    src = read_source_from_args(args, params) if src is None else src
    src, creep, creep_said = pair_creep_source(args, src, params, creep, varied)
    params, said = src.vehicle(params, given=given_from_args(args), varied=varied, names=cli_names())
    return (params, src.profile, creep,
            said + creep_said + max_amplitude_from_args(args, params.units)[1] + set_units_said(args, params.units))


def vehicle_pair_creep(args, src, vehicle):
    """``(changes, said)``: a pair's ``f11``, ``f22`` (N) for every wheelset of a vehicle preset
    (``linear --preset cooperrider-dytsi``), at ``y = 0`` under the vehicle's axle load ``W`` (N);
    names ``--set`` gives keep their values.  Nothing for anything but a pair or with
    ``--creep-coefficients preset``; a centred contact without a Hertz patch raises ``ValueError``
    naming ``--creep-coefficients preset``.
    """
    if getattr(src, "kind", "") != "pair" or getattr(args, "creep_coefficients", "preset") == "preset":
        return {}, []
    from ..geometry import pair_creep_coefficients
    from ._profiles import given_from_args

    per = vehicle.units.factor_to_si({"force": 1})  # N per force unit
    pc = pair_creep_coefficients(src.contact, float(vehicle.parameters["W"]) * per)
    if not pc.valid:
        raise ValueError(f"the pair {pc.pair} has no Hertz patch at y = 0 ({pc.reason}), so its creep "
                         "coefficients are undefined; use the preset's (--creep-coefficients preset)")
    given = given_from_args(args)
    changes = {k: v / per for k, v in (("f11", pc.f11), ("f22", pc.f22)) if k not in given}
    said = [pc.statement(()) + " (f11, f22 on every wheelset)"]
    kept = sorted({"f11", "f22"} & given)
    if kept:
        said.append(f"{', '.join(kept)} from --set (not the pair's)")
    return changes, said
