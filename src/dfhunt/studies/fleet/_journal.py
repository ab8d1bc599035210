"""An append-only journal of finished rows: what makes a batch resumable.

A journal is a text file of JSON lines.  The first line is the header (what produced the
rows: the settings and the dfhunt version); every further line is one finished row,
written, flushed and ``fsync``-ed the moment its result arrives, so that an interrupted run
(Ctrl-C, a killed process, a crashed machine) loses at most the row being written.  A
torn last line (no newline, or not JSON) is the trace of such a crash: reopening for
resumption cuts it off.  The journal is locked (POSIX ``flock``) while open, so two runs
cannot write the same journal at once; a whole run holds a :class:`RunLock` (a lock file
naming its pid and host, checked for liveness), so that a second run on the same output is
told that another is running rather than offered to delete the first one's journal.

A damaged journal (not UTF-8, a line that is not a JSON object, a row missing a field or
holding a value of the wrong type) is refused naming the file, the line and what to do, before
anything is computed: nothing journaled is lost.

A key may be journaled again (:meth:`Journal.append` with ``supersede=True``, how a failed
row that is computed again is recorded): the file stays append-only and, on reading, **the
latest entry of a key wins**.  A kill at any point therefore leaves a resumable journal: before
the new entry is complete on disk the earlier one stands (a torn new entry is cut off), after
it the new one.  Journals written before supersession existed hold each key once, so both
readings agree on them.

A new journal (:meth:`Journal.create`, also one seeded with the rows of an earlier run) is
written and ``fsync``-ed under a temporary name and linked to its name only when complete:
it appears whole or not at all.

Floats are written by ``repr`` (``json``), which reads back bit for bit; NaN is written as
``NaN`` (the journal is dfhunt's own file, read back only by :class:`Journal`).
"""

from __future__ import annotations

import json
import os
import socket
import time
from pathlib import Path

__all__ = ["Journal", "JournalMismatch", "JOURNAL_FORMAT", "RunLock", "describe_difference"]

#: Identifier and version written in every journal's header line.
JOURNAL_FORMAT = "dfhunt-journal/1"

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - Windows: no locking
    fcntl = None


class JournalMismatch(ValueError):
    """The journal (or the results file) on disk was written by a run with other settings."""


class Journal:
    """An open, locked, append-only journal of rows keyed by ``key``.

    Use :meth:`create` for a new journal and :meth:`resume` to continue one; both return an
    open journal (a context manager) whose :attr:`rows` holds the rows already finished.

    Parameters
    ----------
    path : path-like
    header : dict
        JSON-safe description of what produces the rows; :meth:`resume` refuses a journal
        whose header differs.
    key : str, default 'profile'
        The row field that identifies a row.  A key is journaled once, unless a later entry
        explicitly supersedes it (``append(row, supersede=True)``); the latest entry wins.
    """

    def __init__(self, path, header: dict, key: str, rows: dict, fh):
        self.path = Path(path)
        self.header = header
        self.key = key
        self.rows = rows
        self._fh = fh
        self._appended = 0
        #: Whether this run created the journal (False: it continues an interrupted run's).
        self.created = False

    # -- opening --------------------------------------------------------------------
    @classmethod
    def create(cls, path, header: dict, *, key: str = "profile", rows=()) -> "Journal":
        """Start a new journal at ``path``; ``FileExistsError`` if one is there.

        ``rows`` (row dicts, optional) are journaled with the header, as if appended — the
        rows of an earlier run that a resumption starts from.  The file is written and
        ``fsync``-ed under a temporary name in the same directory, then linked to ``path``:
        a kill leaves either no journal or the complete one (at worst a stray temporary file).
        On a file system without hard links it is written in place instead: a kill may then
        leave a journal holding only some of ``rows`` (the others are computed again on
        resumption — never wrong, only slower).
        """
        path = Path(path)
        exists = FileExistsError(
            f"journal {str(path)!r} exists: an earlier run was interrupted. Resume it "
            "(resume=True, CLI: --resume) or delete the journal to start afresh.")
        if os.path.lexists(path):
            _refuse_if_in_use(path)
            raise exists
        tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
        fh = open(tmp, "w", encoding="utf-8")
        kept, in_place = {}, False
        try:
            _lock(fh, tmp)
            lines = [json.dumps({"format": JOURNAL_FORMAT, **header})]
            for row in rows:
                kept[row[key]] = row
                lines.append(json.dumps(row))
            fh.write("\n".join(lines) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
            try:
                os.link(tmp, path)  # atomic, and refuses an existing path
            except FileExistsError:
                raise exists from None
            except OSError:  # no hard links here (FAT, some network file systems)
                in_place = True
                fh.close()
        except BaseException:
            fh.close()
            raise
        finally:
            tmp.unlink(missing_ok=True)
        if in_place:
            try:
                fh = open(path, "x", encoding="utf-8")
            except FileExistsError:
                raise exists from None
            _lock(fh, path)
            for line in lines:
                fh.write(line + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        journal = cls(path, header, key, kept, fh)
        journal.created = True
        return journal

    @classmethod
    def resume(cls, path, header: dict, *, key: str = "profile", check_row=None) -> "Journal":
        """Reopen the journal at ``path`` to append to it; its finished rows are in :attr:`rows`.

        ``check_row(row)`` (optional) returns what is wrong with a row (a short phrase) or
        ``None``; a row it faults, like a line that is not a JSON object or lacks ``key``, is
        refused with the line number (``ValueError``).

        Raises
        ------
        FileNotFoundError
            No journal at ``path`` (nothing to resume).
        JournalMismatch
            Its header differs from ``header``: the rows were computed with other settings.
        ValueError
            The file is not a journal.
        """
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(
                f"no journal {str(path)!r} to resume: the run either never started or finished "
                "(its results file was written and the journal removed). Run without resume."
            )
        fh = open(path, "r+", encoding="utf-8")
        try:
            _lock(fh, path)
            rows = cls._read(fh, path, header, key, check_row)
        except BaseException:
            fh.close()
            raise
        fh.seek(0, os.SEEK_END)
        return cls(path, header, key, rows, fh)

    @staticmethod
    def _read(fh, path, header, key, check_row=None) -> dict:
        try:
            text = fh.read()
        except UnicodeDecodeError as exc:
            fh.seek(0)
            raw = fh.buffer.read()
            line = raw[:exc.start].count(b"\n") + 1
            raise ValueError(f"journal {str(path)!r}: line {line} is not text (byte 0x{raw[exc.start]:02x}); "
                             "the journal is damaged. Delete it and start afresh (without resume), or "
                             "restore it from a copy.") from None
        lines = text.split("\n")
        # every complete line ends with "\n": the last element is "" or a torn line
        good_end = len(text) - len(lines[-1])
        complete = lines[:-1]
        if not complete:
            raise ValueError(f"{str(path)!r} is empty or torn before its header; not a dfhunt journal. "
                             "Delete it and run without resume.")
        try:
            head = json.loads(complete[0])
        except json.JSONDecodeError:
            head = None
        if not isinstance(head, dict) or head.get("format") != JOURNAL_FORMAT:
            raise ValueError(f"{str(path)!r} is not a dfhunt journal ({JOURNAL_FORMAT}); delete it "
                             "or choose another output.")
        found = {k: v for k, v in head.items() if k != "format"}
        if _canonical(found) != _canonical(header):
            raise JournalMismatch(
                f"journal {str(path)!r} was written with other settings or inputs "
                f"({describe_difference(found, header)}); resuming would mix results. Rerun with "
                "the same settings and inputs, or delete the journal and start afresh."
            )
        rows = {}
        for i, line in enumerate(complete[1:], start=2):
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                # a torn line in the middle cannot come from a crash of an append-only writer
                row, problem = None, "is not JSON"
            else:
                problem = _row_problem(row, key, check_row)
            if problem:
                raise ValueError(
                    f"journal {str(path)!r}: line {i} {problem}; the journal is damaged. Delete that "
                    "line (its row is computed again on resumption) or the journal (to start "
                    "afresh); the other rows are kept.")
            rows[row[key]] = row  # the latest entry of a key wins (supersession)
        if good_end < len(text):  # cut off the torn last line
            fh.truncate(good_end)
        return rows

    # -- writing ---------------------------------------------------------------------
    def append(self, row: dict, *, supersede: bool = False) -> bool:
        """Persist ``row`` (durably) unless its key is journaled already; True if written.

        With ``supersede=True`` a key already journaled gets a new entry after the old one,
        which stays in the file; from then on (and on reading) the new entry is the row.
        """
        k = row[self.key]
        if k in self.rows and not supersede:
            return False
        # counted first: a Ctrl-C during the write (its fsync, say) must not leave a journaled
        # row uncounted, or the run would think it journaled nothing and delete the journal
        self._appended += 1
        _write_line(self._fh, row)
        self.rows[k] = row
        return True

    def close(self) -> None:
        """Release the lock and close the file (the journal stays on disk)."""
        if not self._fh.closed:
            self._fh.close()

    def remove(self) -> None:
        """Close and delete the journal (after its rows went into the final results file).

        Only the file this journal wrote is deleted: if the path now names another file (a
        user deleted the journal and another run created a new one), it is left alone.
        """
        ours = None
        if not self._fh.closed:
            ours = os.fstat(self._fh.fileno())
        self.close()
        try:
            now = os.stat(self.path)
        except FileNotFoundError:
            return
        if ours is None or (now.st_dev, now.st_ino) == (ours.st_dev, ours.st_ino):
            self.path.unlink(missing_ok=True)

    @property
    def appended(self) -> int:
        """Rows this open journal wrote since it was opened (seeded rows not counted)."""
        return self._appended

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _canonical(doc) -> str:
    return json.dumps(doc, sort_keys=True)


def _write_line(fh, doc) -> None:
    fh.write(json.dumps(doc, sort_keys=False) + "\n")
    fh.flush()
    os.fsync(fh.fileno())


def _lock(fh, path) -> None:
    if fcntl is None:  # pragma: no cover
        return
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.close()
        raise OSError(f"journal {str(path)!r} is in use by another run; wait for it to finish "
                      "or stop it first.") from None


def _row_problem(row, key, check_row) -> str | None:
    """What is wrong with a journaled row, or None."""
    if not isinstance(row, dict):
        return f"is a JSON {type(row).__name__}, not a row (a JSON object)"
    if key not in row or not isinstance(row[key], str):
        return f"has no {key!r} field"
    return check_row(row) if check_row is not None else None


def _short(value, width: int = 40) -> str:
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= width else text[:width - 1] + "…"


def describe_difference(found: dict, expected: dict, *, limit: int = 4) -> str:
    """What differs between two JSON documents, leaf by leaf, in words.

    ``'settings.params.k_y: 10000.0 on disk, 20000.0 now; settings.rail: …'`` — at most
    ``limit`` differences, then how many more.

    Examples
    --------
    >>> describe_difference({"s": {"k": 1, "a": 2}}, {"s": {"k": 3, "a": 2}})
    's.k: 1 on disk, 3 now'
    """
    diffs: list[str] = []

    def walk(a, b, where):
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b)):
                name = f"{where}.{k}" if where else str(k)
                if k not in a:
                    diffs.append(f"{name}: absent on disk, {_short(b[k])} now")
                elif k not in b:
                    diffs.append(f"{name}: {_short(a[k])} on disk, absent now")
                else:
                    walk(a[k], b[k], name)
        elif _canonical(a) != _canonical(b):
            diffs.append(f"{where or 'the document'}: {_short(a)} on disk, {_short(b)} now")

    walk(found, expected, "")
    shown = "; ".join(diffs[:limit])
    return shown + (f"; and {len(diffs) - limit} more" if len(diffs) > limit else "")


# -- one run per output: the run lock ----------------------------------------------------
def _owner_text(owner: dict) -> str:
    started = owner.get("started")
    when = time.strftime(" since %Y-%m-%d %H:%M:%S UTC", time.gmtime(started)) if isinstance(
        started, (int, float)) else ""
    return f"pid {owner.get('pid', '?')} on host {owner.get('host', '?')}{when}"


def _read_owner(path) -> dict:
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.loads(fh.readline() or "{}")
    except (OSError, ValueError):
        return {}
    return doc if isinstance(doc, dict) else {}


def _pid_alive(pid) -> bool:
    if not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # exists, another user's
        return True
    return True


def _locked_by_other(path) -> bool:
    """Whether another process holds the ``flock`` of ``path`` (False where it cannot be told)."""
    if fcntl is None:  # pragma: no cover
        return False
    try:
        fh = open(path, "rb")
    except OSError:
        return False
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_SH | fcntl.LOCK_NB)
    except OSError:
        return True
    finally:
        fh.close()
    return False


def _refuse_if_in_use(journal_path) -> None:
    """``OSError`` if a live run holds the journal at ``journal_path`` (its lock says who)."""
    if _locked_by_other(journal_path):
        owner = _read_owner(Path(str(journal_path)[:-len(".journal")] + RunLock.SUFFIX)) \
            if str(journal_path).endswith(".journal") else {}
        who = f" ({_owner_text(owner)})" if owner else ""
        raise OSError(f"another run{who} is writing {str(journal_path)!r} now; wait for it to finish "
                      "or stop it first (do not delete its journal).")


class RunLock:
    """The lock of one run on one results file: ``RESULTS.lock`` names the owner's pid and host.

    :meth:`acquire` creates the lock file exclusively and holds its ``flock`` until
    :meth:`release`.  A lock file left by a run that is gone (its ``flock`` is free and, on
    this host, its pid is not running) is taken over; a live owner — or one on another host,
    whose liveness cannot be checked from here — makes :meth:`acquire` raise ``OSError``
    naming it.
    """

    #: Suffix appended to the results path to name its lock file.
    SUFFIX = ".lock"

    def __init__(self, path, fh):
        self.path = Path(path)
        self._fh = fh

    @classmethod
    def acquire(cls, path) -> "RunLock":
        """Take the lock at ``path`` (module docstring); ``OSError`` naming the live owner.

        The lock file appears complete and already ``flock``-ed: it is written and locked under
        a private name, then hard-linked to ``path`` (``os.link`` fails if ``path`` exists), so
        no other run ever sees it unlocked.  A stale lock is taken over under its own
        ``flock``: only the run that holds it may unlink it, and only while ``path`` is still
        that file, so two runs finding the same stale lock cannot both take it.
        """
        path = Path(path)
        me = {"pid": os.getpid(), "host": socket.gethostname(), "started": round(time.time(), 3)}
        for _ in range(5):
            fh, tmp = cls._private_lock(path, me)
            try:
                os.link(tmp, path)
            except FileExistsError:
                cls._discard(fh, tmp)
                cls._clear_stale(path, me["host"])
                continue
            except OSError:
                cls._discard(fh, tmp)
                raise
            os.unlink(tmp)
            return cls(path, fh)
        raise OSError(f"could not take the lock {str(path)!r}; another run keeps creating it.")

    @staticmethod
    def _private_lock(path: Path, me: dict):
        """A new lock file under a private name beside ``path``: written, flushed and ``flock``-ed."""
        tmp = path.with_name(f".{path.name}.{me['pid']}.{os.urandom(4).hex()}.tmp")
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        fh = os.fdopen(fd, "w", encoding="utf-8")
        if fcntl is not None:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        fh.write(json.dumps(me) + "\n")
        fh.flush()
        return fh, tmp

    @staticmethod
    def _discard(fh, tmp) -> None:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        fh.close()

    @staticmethod
    def _clear_stale(path: Path, host: str) -> None:
        """Unlink the lock at ``path`` if its run is gone, holding that file's ``flock`` meanwhile;
        ``OSError`` naming a live owner (or one on another host)."""
        try:
            fh = open(path, "rb")
        except FileNotFoundError:
            return  # released meanwhile: take it
        with fh:
            if fcntl is not None:
                try:
                    fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
                except OSError:
                    owner = _read_owner(path)
                    raise OSError(f"another run ({_owner_text(owner) or 'owner unknown'}) is writing "
                                  f"{str(path)[:-len(RunLock.SUFFIX)]!r} now; wait for it to finish or "
                                  "stop it first.") from None
            owner = _read_owner(path)
            if not RunLock._same_file(path, fh):
                return  # replaced meanwhile (taken over by another run): judge the new one
            if owner.get("host") == host and _pid_alive(owner.get("pid")) and owner.get("pid") != os.getpid():
                raise OSError(f"another run ({_owner_text(owner)}) is writing "
                              f"{str(path)[:-len(RunLock.SUFFIX)]!r} now; wait for it to finish or stop "
                              "it first.")
            if owner.get("host") not in (None, host):
                raise OSError(f"{str(path)!r} says a run ({_owner_text(owner)}) is writing "
                              f"{str(path)[:-len(RunLock.SUFFIX)]!r}; its liveness cannot be checked from "
                              f"host {host}. If that run is gone, delete the lock file and rerun.")
            if RunLock._same_file(path, fh):  # still the stale file, and ours alone (its flock)
                path.unlink()

    @staticmethod
    def _same_file(path: Path, fh) -> bool:
        try:
            now = os.stat(path)
        except FileNotFoundError:
            return False
        ours = os.fstat(fh.fileno())
        return (now.st_dev, now.st_ino) == (ours.st_dev, ours.st_ino)

    def release(self) -> None:
        """Delete the lock file (if it is still this run's) and release the ``flock``."""
        if self._fh.closed:
            return
        ours = os.fstat(self._fh.fileno())
        try:
            now = os.stat(self.path)
            if (now.st_dev, now.st_ino) == (ours.st_dev, ours.st_ino):
                self.path.unlink()
        except FileNotFoundError:
            pass
        self._fh.close()
