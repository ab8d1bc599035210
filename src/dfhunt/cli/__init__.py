"""The ``dfhunt`` command line: a thin layer over the public functions.

Every sub-command lives in its own module (listed in :data:`COMMAND_MODULES`)
defining ``register(subparsers)``.  Errors never produce a traceback: a
:class:`CLIError`, ``ValueError``, ``FileExistsError`` or ``OSError`` becomes one
line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

__all__ = ["main", "CLIError", "COMMAND_MODULES", "build_parser"]

#: Sub-command modules of :mod:`dfhunt.cli`, in the order ``--help`` lists them.
COMMAND_MODULES = (
    "report",
    "linear",
    "curve",
    "limit_cycles",
    "bifurcation",
    "orbit",
    "contact",
    "conicity",
)


class CLIError(Exception):
    """A user error on the command line (exit status 2, one line on stderr)."""


class _OneLineParser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors are one line on stderr and exit status 2."""

    def error(self, message):  # noqa: D401 - argparse API
        raise CLIError(f"{self.prog}: {message} (see '{self.prog} --help')")


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser with every registered sub-command."""
    from .. import __version__

    parser = _OneLineParser(
        prog="dfhunt",
        description="Describing-function analysis of wheelset hunting (Garg's report and beyond).",
    )
    parser.add_argument("--version", action="version", version=f"dfhunt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_OneLineParser)
    sub.required = True
    for name in COMMAND_MODULES:
        module = importlib.import_module(f"{__name__}.{name}")
        module.register(sub)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``dfhunt`` command; returns the exit status."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        status = args.func(args)
        return 0 if status is None else int(status)
    except BrokenPipeError:
        # the reader went away (e.g. `dfhunt curve | head`): stop quietly, as Unix tools do
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + 13  # 128 + SIGPIPE
    except (CLIError, ValueError, FileExistsError, OSError, TypeError, KeyError) as exc:
        msg = " ".join(str(exc).split()) or exc.__class__.__name__
        print(f"dfhunt: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("dfhunt: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
