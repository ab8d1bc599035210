"""The inputs of a fleet: the wheel files named by paths, directories and patterns, and the
digests of their content that a resumption compares (:mod:`dfhunt.studies.fleet`)."""

from __future__ import annotations

import glob
import os

import numpy as np

__all__ = ["expand_wheel_paths", "wheel_inputs", "input_digest", "file_digest", "profile_digest",
           "file_id", "PROFILE_SUFFIXES"]

#: File suffixes a directory given in ``wheels`` contributes (SIMPACK wheel profiles, text).
PROFILE_SUFFIXES = (".prw", ".prf", ".txt", ".dat", ".csv")


def expand_wheel_paths(wheels, *, exclude=()) -> list[str]:
    """The profile files named by ``wheels``: files, directories and glob patterns.

    A file is taken as given (its path normalised: ``./a//b.prw`` is ``a/b.prw``); a directory
    contributes its files with a suffix in :data:`PROFILE_SUFFIXES` (not recursively), sorted
    by name; anything else is a glob pattern (sorted matches).  A file named twice — also by
    another spelling, a symbolic link or a hard link — is kept once, first occurrence first.
    Files of a directory or a pattern that are in ``exclude`` (a run's own results file and
    journal), dangling links and non-files are skipped (:func:`wheel_inputs` lists them).

    Raises
    ------
    ValueError
        An entry that is no file, no directory and matches nothing; an empty directory;
        nothing at all.
    """
    return wheel_inputs(wheels, exclude=exclude)[0]


def file_id(path):
    """Identity of an existing file (device, inode), or None."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_dev, st.st_ino)


def wheel_inputs(wheels, *, exclude=()) -> tuple[list[str], list[tuple[str, str]]]:
    """``(paths, skipped)``: :func:`expand_wheel_paths` and the ``(path, reason)`` it skipped."""
    if isinstance(wheels, (str, os.PathLike)):
        wheels = [wheels]
    excluded = {i for i in (file_id(e) for e in exclude) if i is not None}
    excluded_names = {os.path.realpath(os.fspath(e)) for e in exclude}
    out, seen, skipped = [], set(), []

    def candidates(w):
        if os.path.isfile(w):
            return [w], True
        if os.path.isdir(w):
            names = sorted(n for n in os.listdir(w) if n.lower().endswith(PROFILE_SUFFIXES))
            if not names:
                raise ValueError(f"wheel directory {w!r} holds no profile files "
                                 f"({', '.join(PROFILE_SUFFIXES)}).")
            return [os.path.join(w, n) for n in names], False
        found = sorted(glob.glob(w))
        if not any(os.path.isfile(p) for p in found):
            raise ValueError(f"wheels: {w!r} is no file or directory and matches no file as a "
                             "glob pattern; check the path.")
        return found, False

    for w in wheels:
        found, given = candidates(os.fspath(w))
        for p in found:
            p = os.path.normpath(p)
            ident = file_id(p)
            if not given:
                if os.path.islink(p) and ident is None:
                    skipped.append((p, "dangling symbolic link"))
                    continue
                if not os.path.isfile(p):
                    skipped.append((p, "not a regular file"))
                    continue
                if ident in excluded or os.path.realpath(p) in excluded_names:
                    skipped.append((p, "an output of this run"))
                    continue
            key = ident if ident is not None else os.path.realpath(p)
            if key not in seen:
                seen.add(key)
                out.append(p)
    if not out:
        raise ValueError("`wheels` is empty; give profile files, directories or glob patterns.")
    return out, skipped


def input_digest(data: bytes) -> str:
    """The digest recorded for an input's content (SHA-256, first 16 hex digits: 64 bits)."""
    import hashlib

    return hashlib.sha256(data).hexdigest()[:16]


def file_digest(path) -> str | None:
    try:
        with open(path, "rb") as fh:
            return input_digest(fh.read())
    except OSError:
        return None  # unreadable: its row fails, and is computed again on resumption


def profile_digest(profile) -> str:
    y = np.ascontiguousarray(profile.y, dtype=float)
    z = np.ascontiguousarray(profile.z, dtype=float)
    return input_digest(y.tobytes() + b"|" + z.tobytes() + profile.kind.encode())
