"""``--out DIR``: an output directory whose files appear complete, or not at all.

A command that writes several files (``dfhunt report``, ``dfhunt bifurcation``)

1. checks ``--out`` when its options are read (:class:`OutputDirectory`): an existing
   non-directory, or a non-empty directory without ``--force``, is refused before any
   computing and before anything is created;
2. writes every file into a hidden *staging* directory (:meth:`OutputDirectory.writing`):
   inside ``DIR`` when it exists, else beside it, in its nearest existing parent;
3. on success moves the files into ``DIR`` (a new ``DIR`` is the staging directory itself,
   renamed in one step), with SIGINT held off for those few renames; on any error or
   interruption the staging directory is removed, so ``DIR`` is neither created nor
   touched and the rerun is not refused.

Staging directories are named ``.dfhunt-partial-<pid>-<random>``.  A run killed outright
(SIGKILL, power loss) can leave one behind: the emptiness check ignores them, and the
next successful run into the same directory removes those whose process is gone.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import tempfile
import threading
from pathlib import Path

__all__ = ["OutputDirectory", "STAGING_PREFIX"]

#: Name prefix of the staging directories (ignored when checking that ``--out`` is empty).
STAGING_PREFIX = ".dfhunt-partial-"


def _is_staging(name: str) -> bool:
    return name.startswith(STAGING_PREFIX)


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


@contextlib.contextmanager
def _sigint_held():
    """Hold SIGINT off (delivered when the block ends) where the platform allows it."""
    can = (hasattr(signal, "pthread_sigmask") and threading.current_thread() is threading.main_thread())
    if not can:
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


class OutputDirectory:
    """The ``--out`` directory of a command, checked now and written all at once later.

    Parameters
    ----------
    path : str or path-like
        The directory named by ``--out``.
    force : bool
        Allow a non-empty directory (files of the same names are replaced).
    option : str, default "--out"
        The option's name, for messages.

    Raises
    ------
    CLIError
        Empty name, an existing non-directory, or a non-empty directory without ``force``.
    """

    def __init__(self, path, force: bool, option: str = "--out"):
        from . import CLIError

        text = os.fspath(path)
        if not str(text).strip():
            raise CLIError(f"{option}: empty directory name; give a DIR")
        self.path = Path(text)
        self.force = bool(force)
        self.option = option
        self.written: list[Path] = []
        if self.path.exists() and not self.path.is_dir():
            raise CLIError(f"{option} {str(self.path)!r} exists and is not a directory; choose a directory")
        if not self.path.exists():  # the one rule of outputs: DIR is created, never its parents
            from .._files import check_output_parent

            try:
                check_output_parent(self.path, option)
            except FileNotFoundError as exc:
                raise CLIError(str(exc)) from None
        if self.path.is_dir() and not self.force and self._entries():
            raise CLIError(
                f"output directory {str(self.path)!r} is not empty; refusing to write into it "
                f"(use --force to replace dfhunt's files there, or choose another {option})"
            )

    def _entries(self) -> list[str]:
        """Names in the directory that are not staging directories."""
        return [n for n in os.listdir(self.path) if not _is_staging(n)]

    def _stage_parent(self) -> Path:
        """Where the staging directory goes: ``DIR`` itself, else its nearest existing parent."""
        if self.path.is_dir():
            return self.path
        parent = self.path.absolute().parent
        while not parent.exists():
            parent = parent.parent
        if not parent.is_dir():
            from . import CLIError

            raise CLIError(f"{self.option} {str(self.path)!r}: {str(parent)!r} is not a directory")
        return parent

    @contextlib.contextmanager
    def writing(self):
        """Yield a staging directory (a :class:`~pathlib.Path`) to write the files into.

        Leaving the block normally commits them into :attr:`path` (listed in
        :attr:`written`); an exception (``KeyboardInterrupt`` included) removes the
        staging directory and leaves :attr:`path` as it was.
        """
        from .._files import naming_path

        with naming_path(self.path, self.option):  # not the staging directory's name
            stage = Path(tempfile.mkdtemp(prefix=f"{STAGING_PREFIX}{os.getpid()}-", dir=self._stage_parent()))
        try:
            yield stage
            with _sigint_held(), naming_path(self.path, self.option):
                self._commit(stage)
        except BaseException:
            shutil.rmtree(stage, ignore_errors=True)
            raise

    def _commit(self, stage: Path) -> None:
        names = sorted(os.listdir(stage))
        if not self.path.exists():
            os.chmod(stage, 0o777 & ~_umask())  # mkdtemp made it private (0700)
            os.rename(stage, self.path)
        else:
            if not self.force:
                clash = [n for n in names if (self.path / n).exists()]
                if clash:
                    raise FileExistsError(f"{str(self.path / clash[0])!r} appeared while dfhunt was "
                                          "computing; nothing was written (use --force to replace it)")
            for n in names:
                os.replace(stage / n, self.path / n)
            os.rmdir(stage)
            self._remove_stale_stages()
        self.written = [self.path / n for n in names]

    def _remove_stale_stages(self) -> None:
        """Staging directories in ``DIR`` left by runs that were killed outright."""
        for n in os.listdir(self.path):
            if not _is_staging(n):
                continue
            try:
                pid = int(n[len(STAGING_PREFIX):].split("-", 1)[0])
            except ValueError:
                continue
            if pid != os.getpid() and not _pid_alive(pid):
                shutil.rmtree(self.path / n, ignore_errors=True)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
