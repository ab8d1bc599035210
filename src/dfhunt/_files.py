"""Writing files so that nothing a user asked for is lost, half-written or silently destroyed.

:func:`atomic_write` writes under a temporary name beside the target and renames when complete;
:func:`check_output_file` refuses, before anything is computed, a target that writing would
destroy (a device, a FIFO, a link, an input of the run).  Re-exported by :mod:`dfhunt.results`.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile

__all__ = ["atomic_write", "check_output_file", "write_text_safely", "rename_no_clobber", "naming_path",
           "check_output_parent"]


_NAMED_BY_DFHUNT = "(choose another path)"


@contextlib.contextmanager
def naming_path(path, option: str | None = None, what: str = "write"):
    """Inside the block, an operating-system error names ``path`` — the user's output — instead
    of the staging file, lock or temporary name it happened on (``/proc/.x.csv.a2nw.part``).

    An ``OSError`` with an ``strerror`` (one the system raised, not one of dfhunt's own
    messages) is raised again as the same type, ``"cannot write OPTION 'PATH': STRERROR
    (...)"``, with its ``errno`` kept.

    Examples
    --------
    >>> with naming_path("/proc/x.csv", "--output"):
    ...     open("/proc/.x.csv.tmp", "w")
    Traceback (most recent call last):
    ...
    FileNotFoundError: cannot write --output '/proc/x.csv': No such file or directory (choose another path)
    """
    try:
        yield
    except OSError as exc:
        if not exc.strerror or _NAMED_BY_DFHUNT in str(exc):  # dfhunt's own words, or said already
            raise
        name = f"{option} {os.fspath(path)!r}" if option else repr(os.fspath(path))
        new = type(exc)(f"cannot {what} {name}: {exc.strerror} {_NAMED_BY_DFHUNT}")
        new.errno = exc.errno
        raise new from None


def atomic_write(path, writer, *, overwrite: bool = False, binary: bool = False,
                 option: str | None = None) -> str:
    """Write a file atomically: ``writer(fh)`` fills a temporary file that becomes ``path`` when complete.

    The temporary file (``.<name>.<random>.part``) is in the same directory as
    ``path``, so the final rename is atomic: a reader, a crash or an interruption
    (``KeyboardInterrupt`` included) sees the old file or the complete new one,
    never a truncated one; the temporary file is removed when ``writer`` fails.
    Without ``overwrite`` an existing file is refused before anything is written,
    and the final step cannot replace a file that appeared meanwhile (hard link,
    where the file system supports it).

    Parameters
    ----------
    path : str or path-like
        Destination file.
    writer : callable
        ``writer(fh)`` writes the content to the open file object ``fh`` (text,
        UTF-8, no newline translation; or binary with ``binary=True``).
    overwrite : bool, default False
        Replace an existing file.
    binary : bool, default False
        Open the temporary file in binary mode (figures).
    option : str, optional
        The CLI option naming ``path``, for an operating-system error (:func:`naming_path`: the
        error names ``path``, never the temporary file).

    Returns
    -------
    str
        The path written.

    Raises
    ------
    FileExistsError
        ``path`` exists and ``overwrite`` is False (naming the way out).

    Examples
    --------
    >>> import os, tempfile
    >>> d = tempfile.mkdtemp()
    >>> p = atomic_write(os.path.join(d, "a.txt"), lambda fh: fh.write("done\\n"))
    >>> open(p).read(), sorted(os.listdir(d))
    ('done\\n', ['a.txt'])
    """
    path = os.fspath(path)
    check_output_file(path, overwrite=overwrite)
    with naming_path(path, option):  # not the temporary file's name
        return _atomic_write(path, writer, overwrite, binary)


def _atomic_write(path: str, writer, overwrite: bool, binary: bool) -> str:
    directory, name = os.path.split(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".part", dir=directory)
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes it private; a plain open() would not
        mode = "wb" if binary else "w"
        kw = {} if binary else {"encoding": "utf-8", "newline": ""}
        with os.fdopen(fd, mode, **kw) as fh:
            writer(fh)
        if overwrite:
            os.replace(tmp, path)
        else:
            rename_no_clobber(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


def _kind_of(mode: int) -> str:
    """What a non-regular file is, in words."""
    for test, what in ((stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket"),
                       (stat.S_ISDIR, "a directory")):
        if test(mode):
            return what
    return "not a regular file"


def check_output_file(path, *, overwrite: bool = False, inputs=(), option: str | None = None) -> str:
    """Refuse, before anything is computed, an output path that writing would destroy or fail on.

    Replacing is allowed for a **regular file** only, and only with ``overwrite``: a device
    (``/dev/full``), a FIFO, a socket or a directory is never replaced, nor a symbolic link
    (replacing it would silently write somewhere else, or destroy the link), nor a file that
    is one of ``inputs`` (the files the same run reads).  The directory must exist.

    Parameters
    ----------
    path : str or path-like
        The output file.
    overwrite : bool, default False
        Allow replacing an existing regular file.
    inputs : iterable of path-like, optional
        Files the run reads; ``path`` must be none of them (compared by identity of the file,
        so another spelling or a hard link of an input is refused too).
    option : str, optional
        The CLI option naming ``path`` (``'--plot'``): messages then speak of it and of
        ``--force``; without it they name the argument ``overwrite=True``.

    Returns
    -------
    str
        ``path``.

    Raises
    ------
    FileExistsError
        A regular file exists and ``overwrite`` is False.
    ValueError
        ``path`` is a device, FIFO, socket, directory or symbolic link, or an input of the run.
    FileNotFoundError
        Its directory does not exist.

    Examples
    --------
    >>> check_output_file("/dev/null", overwrite=True)
    Traceback (most recent call last):
    ...
    ValueError: '/dev/null' is a character device, not a regular file; refusing to replace it. Choose a file path.
    """
    path = os.fspath(path)
    name = f"{option} {path!r}" if option else repr(path)
    force = "--force" if option else "overwrite=True (CLI: --force)"
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise ValueError(f"cannot write {name}: {exc.strerror}; choose another path.") from None
    if st is not None:
        if stat.S_ISLNK(st.st_mode):
            target = os.path.realpath(path)
            raise ValueError(f"{name} is a symbolic link (to {target!r}); refusing to write through it. "
                             "Give the target's own path, or remove the link.")
        if not stat.S_ISREG(st.st_mode):
            raise ValueError(f"{name} is {_kind_of(st.st_mode)}, not a regular file; refusing to "
                             "replace it. Choose a file path.")
    for inp in inputs:
        inp = os.fspath(inp)
        same = (os.path.realpath(inp) == os.path.realpath(path)
                or (st is not None and os.path.exists(inp) and os.path.samefile(inp, path)))
        if same:
            raise ValueError(f"{name} is also an input of this run ({inp!r}); writing it would destroy "
                             "the input. Choose another output path.")
    if st is not None and not overwrite:
        raise FileExistsError(f"{name} exists; refusing to overwrite it. Pass {force} or choose "
                              "another path.")
    check_output_parent(path, option)
    return path


def check_output_parent(path, option: str | None = None) -> str:
    """The one rule of where an output may go, files and directories alike: the directory that
    will hold it must exist — dfhunt creates the output itself (a ``--out DIR`` included), never
    missing parents.  ``FileNotFoundError`` naming it (and ``option``) otherwise; returns ``path``.

    Examples
    --------
    >>> check_output_parent("/nonexistent/out", "--out")
    Traceback (most recent call last):
    ...
    FileNotFoundError: cannot write --out '/nonexistent/out': its directory '/nonexistent' does not exist; create it first or choose another path.
    """
    path = os.fspath(path)
    name = f"{option} {path!r}" if option else repr(path)
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise FileNotFoundError(f"cannot write {name}: its directory {directory!r} does not exist; "
                                "create it first or choose another path.")
    return path


def rename_no_clobber(tmp: str, path: str) -> None:
    """Move ``tmp`` to ``path`` unless ``path`` exists (atomically where hard links work)."""
    try:
        os.link(tmp, path)
    except FileExistsError:
        raise FileExistsError(f"{path!r} appeared while it was being written; refusing to overwrite "
                              "it. Pass overwrite=True (CLI: --force) or choose another path.") from None
    except OSError:  # no hard links here (some network and FAT file systems)
        if os.path.exists(path):
            raise FileExistsError(f"{path!r} exists; refusing to overwrite it.") from None
        os.replace(tmp, path)
        return
    os.unlink(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_safely(path, text: str, *, overwrite: bool = False) -> str:
    """Write ``text`` to ``path`` atomically (:func:`atomic_write`); refuse to replace a file unless ``overwrite``.

    Returns the path written.  Raises ``FileExistsError`` naming the file and
    the way out (``overwrite=True`` / ``--force``).
    """
    return atomic_write(path, lambda fh: fh.write(text), overwrite=overwrite)
