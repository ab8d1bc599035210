"""Real wheel and rail profiles shipped with dfhunt, by name.

The point files live in the package (``dfhunt/data/``, read with
:mod:`importlib.resources`), so they are there after a plain ``pip install``:

=======================  =====  ==============================================================
name                     kind   what
=======================  =====  ==============================================================
``s1002``                wheel  S1002 (EN 13715), Manchester contact benchmark v3 (SIMPACK .prw)
``uic60``                rail   UIC60 as installed, canted 1:40, Manchester benchmark v3 (.prr)
``uic60-upright``        rail   UIC60 upright, vertical sides ("true" shape, .prr): give
                                ``rail_inclination=atan(1/40)`` to cant it
``worn-high-mileage``    wheel  a wheel measured on a North American heavy-haul railway,
                                smoothed (.prw); the file's origin is at the flange back, so it
                                is normalised on loading (recorded in ``notes``)
``en15302-r-uic519-a``   wheel  EN 15302 reference wheel R-UIC519-A (cases E1), two-column y z
``en15302-r-uic519-b``   wheel  EN 15302 reference wheel R-UIC519-B (case E2)
``en15302-s-uic519-a``   rail   EN 15302 reference rail S-UIC519-A, already canted 1:40
=======================  =====  ==============================================================

Every profile is returned in dfhunt's frame (:mod:`dfhunt.geometry.profiles`:
``y`` negative towards the track centre, ``z`` up, a wheel's origin on its
measuring circle 70 mm outboard of the flange back), in mm; each is checked by
:func:`dfhunt.geometry.frame.check_frame` when loaded, and a file not in that
frame is moved into it with :meth:`ProfileData.normalized_wheel` and a note.

Sources and licences: the SIMPACK files come from the public repository
eve70a/CONTACT (testbank), Apache-2.0 (``dfhunt/data/profiles/LICENSE-CONTACT.md``);
the EN 15302 reference profiles from criogenox/A_WRCC-Wheel-Rail-Contact-Characterization
and criogenox/B_ECC-Equivalent-Conicity-Calculation, MIT
(``dfhunt/data/en15302/LICENSE-*``).  Data only; none of their code is used.

Names and paths: :func:`load_profile` takes either.  **An existing file wins**:
a file called ``s1002`` in the working directory is read as a file (a note
says so), so a built-in name never shadows a user's data.
"""

from __future__ import annotations

from contextlib import ExitStack
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from .._files import input_file_problem
from .._names import did_you_mean, match_name
from .._validation import check_choice
from .frame import check_frame
from .profiles import PROFILE_KINDS, ProfileData, read_profile

__all__ = ["ProfileDataEntry", "PROFILE_DATA", "available_profile_data", "get_profile_data",
           "profile_data_path", "load_profile"]

_APACHE = "Apache-2.0 (eve70a/CONTACT testbank; dfhunt/data/profiles/LICENSE-CONTACT.md)"
_MIT = ("MIT (criogenox/A_WRCC-Wheel-Rail-Contact-Characterization, "
        "criogenox/B_ECC-Equivalent-Conicity-Calculation; dfhunt/data/en15302/LICENSE-*)")


@dataclass(frozen=True)
class ProfileDataEntry:
    """A built-in profile: where its points are and what they are.

    Attributes
    ----------
    name : str
        The built-in name.
    kind : {'wheel', 'rail'}
    file : str
        Path of the point file inside the package's ``data`` directory.
    description : str
        What the profile is, and its frame as stored in the file.
    source : str
    licence : str
    """

    name: str
    kind: str
    file: str
    description: str
    source: str
    licence: str

    def to_dict(self) -> dict:
        """JSON-safe description (units: mm)."""
        return {"name": self.name, "kind": self.kind, "file": self.file,
                "description": self.description, "source": self.source, "licence": self.licence,
                "units": {"y": "mm", "z": "mm"}}


_ENTRIES = (
    ProfileDataEntry(
        "s1002", "wheel", "profiles/MBench_S1002_v3.prw",
        "S1002 wheel (EN 13715), SIMPACK .prw; its mirror/inversion flags put the flange inboard, "
        "origin on the measuring circle", "Manchester contact benchmark v3 via eve70a/CONTACT", _APACHE),
    ProfileDataEntry(
        "uic60", "rail", "profiles/MBench_UIC60_v3.prr",
        "UIC60 rail as installed: canted 1:40 in the data (use rail_inclination=0), SIMPACK .prr",
        "Manchester contact benchmark v3 via eve70a/CONTACT", _APACHE),
    ProfileDataEntry(
        "uic60-upright", "rail", "profiles/uic60_true.prr",
        "UIC60 rail upright with vertical sides (\"true\" shape), SIMPACK .prr; not canted: give "
        "rail_inclination=atan(1/40) (CLI: --rail-inclination 1:40) for a 1:40 track",
        "eve70a/CONTACT testbank", _APACHE),
    ProfileDataEntry(
        "worn-high-mileage", "wheel", "profiles/worn_high_mileage.prw",
        "wheel measured on a North American heavy-haul railway (courtesy of Kevin Oldknow), "
        "smoothed, SIMPACK .prw; the file's origin is at the flange back (y = 3.93 .. 143.4 mm): "
        "normalised on loading (origin on the measuring circle 70 mm outboard of the flange back)",
        "eve70a/CONTACT testbank", _APACHE),
    ProfileDataEntry(
        "en15302-r-uic519-a", "wheel", "en15302/RUIC519A.dat",
        "EN 15302 reference wheel R-UIC519-A (case E1), two columns y z in mm, in dfhunt's frame",
        "EN 15302 reference set via criogenox/A_WRCC and B_ECC", _MIT),
    ProfileDataEntry(
        "en15302-r-uic519-b", "wheel", "en15302/RUIC519B.dat",
        "EN 15302 reference wheel R-UIC519-B (case E2), two columns y z in mm, in dfhunt's frame",
        "EN 15302 reference set via criogenox/A_WRCC and B_ECC", _MIT),
    ProfileDataEntry(
        "en15302-s-uic519-a", "rail", "en15302/SUIC519A.dat",
        "EN 15302 reference rail S-UIC519-A, two columns y z in mm, already canted 1:40",
        "EN 15302 reference set via criogenox/A_WRCC and B_ECC", _MIT),
)

#: Built-in profiles: name -> :class:`ProfileDataEntry`.
PROFILE_DATA: dict[str, ProfileDataEntry] = {e.name: e for e in _ENTRIES}


def available_profile_data(kind: str | None = None) -> list[str]:
    """Names of the built-in wheel and rail profiles (sorted), optionally of one ``kind``.

    >>> available_profile_data("rail")
    ['en15302-s-uic519-a', 'uic60', 'uic60-upright']
    """
    if kind is not None and kind not in PROFILE_KINDS:
        raise ValueError(f"`kind` must be one of {PROFILE_KINDS} or None; got {kind!r}.")
    return sorted(n for n, e in PROFILE_DATA.items() if kind is None or e.kind == kind)


def _entry(name: str) -> ProfileDataEntry:
    return check_choice(name, {n: PROFILE_DATA[n] for n in available_profile_data()}, "built-in profile")


def _resource(name: str):
    return resources.files("dfhunt").joinpath("data", *_entry(name).file.split("/"))


def profile_data_path(name: str) -> Path:
    """File-system path of a built-in profile's point file (inside the installed package).

    Raises ``ValueError`` for an unknown name, or when the package is not
    installed as files (a zip import); :func:`get_profile_data` works in every case.
    """
    res = _resource(name)
    if not isinstance(res, Path):
        raise ValueError(f"dfhunt is not installed as files; use get_profile_data({name!r}) instead.")
    return res


def get_profile_data(name: str, *, duplicates: str = "raise") -> ProfileData:
    """A built-in wheel or rail profile (mm, dfhunt's frame), by name.

    Parameters
    ----------
    name : str
        One of :func:`available_profile_data`.
    duplicates : {'raise', 'drop'}, default 'raise'

    Returns
    -------
    ProfileData
        ``name`` is the built-in name, ``source`` says where the points come
        from, ``notes`` what the reader did (SIMPACK flags, units,
        normalisation into the frame).

    Examples
    --------
    >>> w = get_profile_data("s1002")
    >>> w.kind, w.name, round(w.extent[0], 3)
    ('wheel', 's1002', -69.613)
    >>> get_profile_data("worn-high-mileage").extent[0]
    -70.0
    """
    entry = _entry(name)
    with ExitStack() as stack:
        path = stack.enter_context(resources.as_file(_resource(name)))
        p = read_profile(path, kind=entry.kind, name=entry.name, duplicates=duplicates)
    p = ProfileData(p.y, p.z, p.kind, entry.name,
                    f"dfhunt built-in {entry.name!r}: {entry.file} ({entry.source}; {entry.licence})",
                    p.notes)
    chk = check_frame(p)
    if not chk.ok and entry.kind == "wheel":
        p = p.normalized_wheel()
        chk = check_frame(p)
    if not chk.ok:  # pragma: no cover - guarded by tests/geometry/test_builtin.py
        raise RuntimeError(f"built-in profile {name!r}: {chk.message()}")
    return p


def load_profile(source, *, kind: str | None = None, unit: str = "mm",
                 duplicates: str = "raise") -> ProfileData:
    """A profile from a file path or a built-in name (an existing file wins).

    Parameters
    ----------
    source : str or path-like
        A point file (SIMPACK ``.prw``/``.prr`` or two-column text, see
        :func:`~dfhunt.geometry.profiles.read_profile`) or a built-in name
        (:func:`available_profile_data`).
    kind : {'wheel', 'rail'}, optional
        Required of the profile: a built-in of the other kind is refused.
    unit : {'mm', 'm'}, default 'mm'
        Unit of two-column text files.
    duplicates : {'raise', 'drop'}, default 'raise'

    Returns
    -------
    ProfileData
        A file is returned as read (check its frame with
        :func:`~dfhunt.geometry.frame.check_frame`); a built-in name is in dfhunt's frame.

    Raises
    ------
    ValueError
        Neither an existing file nor a built-in name; a built-in of the wrong kind.
    """
    text = str(source)
    path = Path(text)
    if path.is_file():
        p = read_profile(path, kind=kind, unit=unit, duplicates=duplicates)
        if text in PROFILE_DATA:
            p = ProfileData(p.y, p.z, p.kind, p.name, p.source, p.notes + (
                f"{text!r} is an existing file: read it, not the built-in profile of that name",))
        return p
    text = match_name(text, PROFILE_DATA) or text  # a built-in name in other case (S1002)
    if text in PROFILE_DATA:
        entry = PROFILE_DATA[text]
        if kind is not None and entry.kind != kind:
            raise ValueError(
                f"{text!r} is a built-in {entry.kind} profile; a {kind} is needed here "
                f"(built-in {kind}s: {', '.join(available_profile_data(kind))}).")
        return get_profile_data(text, duplicates=duplicates)
    why = input_file_problem(path)
    if why:
        raise ValueError(f"profile {text!r} {why}.")
    looks_like_name = path.suffix == "" and path.parent == Path(".")
    hint = (f"built-in {kind + ' ' if kind else ''}profiles: "
            f"{', '.join(available_profile_data(kind))}")
    if looks_like_name:
        near = did_you_mean(text, available_profile_data(kind))
        raise ValueError(f"profile {text!r} not found: no such file, and not a built-in name"
                         f"{near} ({hint}).")
    raise ValueError(f"profile file {text!r} not found ({hint}).")

