"""An append-only journal of finished rows: what makes a batch resumable.

A journal is a text file of JSON lines.  The first line is the header (what produced the
rows: the settings and the dfhunt version); every further line is one finished row,
written, flushed and ``fsync``-ed the moment its result arrives, so that an interrupted run
(Ctrl-C, a killed process, a crashed machine) loses at most the row being written.  A
torn last line (no newline, or not JSON) is the trace of such a crash: reopening for
resumption cuts it off.  The journal is locked (POSIX ``flock``) while open, so two runs
cannot write the same journal at once.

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
from pathlib import Path

__all__ = ["Journal", "JournalMismatch", "JOURNAL_FORMAT"]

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
        if path.exists():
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
        return cls(path, header, key, kept, fh)

    @classmethod
    def resume(cls, path, header: dict, *, key: str = "profile") -> "Journal":
        """Reopen the journal at ``path`` to append to it; its finished rows are in :attr:`rows`.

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
            rows = cls._read(fh, path, header, key)
        except BaseException:
            fh.close()
            raise
        fh.seek(0, os.SEEK_END)
        return cls(path, header, key, rows, fh)

    @staticmethod
    def _read(fh, path, header, key) -> dict:
        text = fh.read()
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
            diff = sorted(k for k in set(found) | set(header) if found.get(k) != header.get(k))
            raise JournalMismatch(
                f"journal {str(path)!r} was written with other settings ({', '.join(diff)} differ); "
                "resuming would mix results. Rerun with the same settings, or delete the journal "
                "and start afresh."
            )
        rows = {}
        for i, line in enumerate(complete[1:], start=2):
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                # a torn line in the middle cannot come from a crash of an append-only writer
                raise ValueError(f"{str(path)!r}: line {i} is not JSON; the journal is damaged. "
                                 "Delete it and start afresh.") from None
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
        _write_line(self._fh, row)
        self.rows[k] = row
        return True

    def close(self) -> None:
        """Release the lock and close the file (the journal stays on disk)."""
        if not self._fh.closed:
            self._fh.close()

    def remove(self) -> None:
        """Close and delete the journal (after its rows went into the final results file)."""
        self.close()
        self.path.unlink(missing_ok=True)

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
