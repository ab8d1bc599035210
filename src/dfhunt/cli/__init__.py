"""The ``dfhunt`` command line: a thin layer over the public functions.

Every sub-command lives in its own module (listed in :data:`COMMAND_MODULES`)
defining ``register(subparsers)``.  Building the parser imports nothing heavy
(no numpy, scipy, python-control, matplotlib or dfhunt compute layer at module
level in ``dfhunt.cli``; the choices it lists come from :mod:`._choices`): the
command function imports what it needs, so ``dfhunt --help``, ``dfhunt CMD
--help`` and usage errors answer at once.

Exit statuses and what goes to standard error (:func:`main`):

* 0 — success; each distinct warning raised while the command ran is one line
  ``dfhunt: warning: ...``;
* 2 — a user error: :class:`CLIError` (usage errors included), ``ValueError``,
  ``FileExistsError`` and the other ``OSError`` file errors; one line
  ``dfhunt: error: ...`` and nothing else — warnings raised on the way are not
  printed, but when numpy warned of a floating-point overflow / invalid value /
  division by zero first, the line names the first one as the likely cause;
* 1 — an unexpected exception, i.e. a bug in dfhunt: one line ``dfhunt: internal
  error: <Type>: <message> (please report this ...)``, with the same numerical cause;
  also ``dfhunt fleet`` when every row failed: its summary and results are written, and one
  line ``dfhunt: error: every one of the N profile(s) failed (first, ...)``;
* 130 — interrupted (SIGINT / Ctrl-C) at any moment after start-up, imports
  included: one line ``dfhunt: interrupted``, no traceback;
* 141 — the reader of standard output went away (``dfhunt curve | head``): quietly.

With ``DFHUNT_DEBUG=1`` in the environment an error also prints its traceback and
the warnings raised before it.
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys

from ._wording import cli_wording, parser_options

__all__ = ["main", "CLIError", "COMMAND_MODULES", "build_parser", "USER_ERRORS", "REPORT_BUGS_TO",
           "say_on_success"]

#: Sub-command modules of :mod:`dfhunt.cli`, in the order ``--help`` lists them.
COMMAND_MODULES = (
    "report",
    "linear",
    "curve",
    "limit_cycles",
    "bifurcation",
    "orbit",
    "study",
    "assess",
    "contact",
    "conicity",
    "fleet",
)

#: Where an internal error asks to be reported.
REPORT_BUGS_TO = "the dfhunt issue tracker"

#: Exit statuses (see the module docstring).
EXIT_INTERNAL_ERROR = 1
EXIT_USER_ERROR = 2
EXIT_INTERRUPTED = 128 + 2  # 128 + SIGINT
EXIT_BROKEN_PIPE = 128 + 13  # 128 + SIGPIPE
#: Most warnings listed, one line each, after a successful command.
MAX_WARNING_LINES = 10
#: numpy's floating-point warnings (``np.errstate``), named as the cause of an error that follows.
_FLOATING_POINT_WARNING = re.compile(r"(overflow|underflow|invalid value|divide by zero) encountered")


class CLIError(Exception):
    """A user error on the command line (exit status 2, one line on stderr)."""


#: Exceptions that are the user's to fix: one line on stderr and exit status 2.  Anything
#: else escaping a command is a bug in dfhunt (exit status 1).  ``FileExistsError`` is an
#: ``OSError``; it is listed because refusing to overwrite a file is the commonest case.
USER_ERRORS = (CLIError, ValueError, FileExistsError, OSError)


#: Attribute of the parsed namespace naming the deepest (sub-)command parser that ran.
_PROG_ATTR = "_dfhunt_prog"
#: ... and the ``--options`` that parser knows (for "did you mean" on a misspelt one).
_OPTIONS_ATTR = "_dfhunt_options"


class _OneLineParser(argparse.ArgumentParser):
    """ArgumentParser whose usage errors are one line on stderr and exit status 2.

    :func:`main` prints a user error as ``dfhunt: error: MESSAGE``, so the message names the
    sub-command without the program name (``fleet synth: the following arguments ...``), and
    nothing for the top level: one prefix, never ``dfhunt: error: dfhunt: ...``.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)  # unambiguous prefixes stay accepted (argparse's default)
        # a value starting with "-" and a digit, "." or "inf" is a value, not an option:
        # --speed -1e5, --y -8:8:0.1, --conicity -inf (argparse's own matcher takes only plain
        # negative numbers; no option of dfhunt looks like one)
        self._negative_number_matcher = re.compile(r"^-\d|^-\.\d|^-inf")

    def error(self, message):  # noqa: D401 - argparse API
        raise CLIError(_usage_error(self.prog, message))

    # choices (sub-commands, methods, DFs...): any case when unambiguous; a near miss is named
    def _get_value(self, action, arg_string):
        from .._names import match_name  # light (no numpy), but outside dfhunt.cli

        value = super()._get_value(action, arg_string)
        if action.choices is not None and isinstance(value, str) and value not in action.choices:
            value = match_name(value, list(action.choices)) or value
        return value

    def _check_value(self, action, value):
        from .._names import did_you_mean

        if action.choices is not None and value not in action.choices:
            raise argparse.ArgumentError(
                action, f"invalid choice: {value!r}{did_you_mean(value, list(action.choices))} "
                        f"(choose from {', '.join(map(repr, action.choices))})")

    def parse_known_args(self, args=None, namespace=None):
        # record the deepest parser, so that unrecognized arguments (which argparse reports at
        # the top level) are blamed on the sub-command that did not know them
        namespace, extras = super().parse_known_args(args, namespace)
        if not hasattr(namespace, _PROG_ATTR):
            setattr(namespace, _PROG_ATTR, self.prog)
            setattr(namespace, _OPTIONS_ATTR, [o for o in self._option_string_actions if o.startswith("--")])
        return namespace, extras

    def parse_args(self, args=None, namespace=None):
        namespace, extras = self.parse_known_args(args, namespace)
        if extras:
            prog = getattr(namespace, _PROG_ATTR, self.prog)
            raise CLIError(_usage_error(prog, f"unrecognized arguments: {' '.join(extras)}"
                                              + _near_options(extras, getattr(namespace, _OPTIONS_ATTR, []))))
        delattr(namespace, _PROG_ATTR)
        delattr(namespace, _OPTIONS_ATTR)
        return namespace


def _near_options(extras, options) -> str:
    """`` (did you mean --x?)`` for the first unrecognized ``--option`` that is a near miss (or
    an abbreviation) of one of ``options``; ``''`` otherwise."""
    from .._names import did_you_mean

    for word in extras:
        name = word.split("=", 1)[0]
        if not name.startswith("--"):
            continue
        starts = [o for o in options if o.startswith(name)]
        if len(starts) == 1:
            return f" (did you mean {starts[0]}?)"
        near = did_you_mean(name, options)
        if near:
            return near.replace("'", "")
    return ""


def _usage_error(prog: str, message: str) -> str:
    """The one-line usage error of parser ``prog`` (``'dfhunt fleet'``): ``'fleet: MESSAGE
    (see 'dfhunt fleet --help')'``, with no program-name prefix (:func:`main` adds it)."""
    where = prog.partition(" ")[2]  # '' at the top level, 'fleet synth' for a nested one
    return f"{where + ': ' if where else ''}{message} (see '{prog} --help')"


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser with every registered sub-command."""
    from .. import __version__

    parser = _OneLineParser(
        prog="dfhunt",
        description="Describing-function analysis of wheelset hunting (Garg's report and beyond).",
        epilog="Exit status: 0 success, 2 user error (one line on stderr), 1 internal error "
               "(DFHUNT_DEBUG=1 shows the traceback) or a fleet whose every row failed (one line; "
               "the rows are kept), 130 interrupted.",
    )
    parser.add_argument("--version", action="version", version=f"dfhunt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_OneLineParser)
    sub.required = True
    for name in COMMAND_MODULES:
        module = importlib.import_module(f"{__name__}.{name}")
        module.register(sub)
    return parser


def _debug() -> bool:
    return os.environ.get("DFHUNT_DEBUG", "") not in ("", "0")


def _say(text: str) -> None:
    print(f"dfhunt: {text}", file=sys.stderr, flush=True)


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


#: The options that set each quantity a plausibility warning names (issue 23, item 7): on the
#: command line the warning names the option and its value, not the Python argument.
PLAUSIBILITY_OPTIONS = {"speed": ("speed", "speeds"), "conicity": ("conicity",), "mu": ("creep",)}


def _in_option_words(message, args) -> str:
    """A plausibility warning (``speed = 1e+09 ft/s ...``) as ``--speed 1e9: 1e+09 ft/s ...``
    when the command has the option that set the value; any other message unchanged."""
    text = _one_line(message)
    quantity, argument = getattr(message, "quantity", ""), getattr(message, "argument", "")
    for dest in PLAUSIBILITY_OPTIONS.get(quantity, ()):
        given = getattr(args, dest, None)
        if isinstance(given, str) and given:
            if quantity != "mu" and argument and text.startswith(f"{argument} = "):
                text = text[len(argument) + 3:]
            return f"--{dest} {given}: {text}"
    return text


def _warning_lines(caught, args=None) -> list:
    """Each distinct recorded warning as one line (at most :data:`MAX_WARNING_LINES` unless debugging)."""
    distinct = dict.fromkeys(
        f"warning: {_in_option_words(w.message, args)} ({w.category.__name__} in "
        f"{os.path.basename(w.filename)}:{w.lineno})"
        for w in caught)
    lines = list(distinct)
    if len(lines) > MAX_WARNING_LINES and not _debug():
        extra = len(lines) - MAX_WARNING_LINES
        lines = lines[:MAX_WARNING_LINES] + [f"warning: ... and {extra} more (DFHUNT_DEBUG=1 lists them)"]
    return lines


def _numerical_cause(caught) -> str:
    """`` (...)``: the first numpy floating-point warning before an error, as its likely cause."""
    for w in caught:
        if issubclass(w.category, RuntimeWarning) and _FLOATING_POINT_WARNING.search(str(w.message)):
            return (f" (numpy warned first: {_one_line(w.message)} in {os.path.basename(w.filename)}:"
                    f"{w.lineno}, so an input is probably far outside its usual range)")
    return ""


#: Lines a command asked to say on stderr once it has succeeded (:func:`say_on_success`).
_PENDING: list = []


def say_on_success(text: str) -> None:
    """Say ``dfhunt: TEXT`` on stderr when the running command succeeds (e.g. a unit converted):
    a command that fails says its one error line and nothing else."""
    _PENDING.append(text)


def _run_command(args, caught: list) -> int:
    """Run the parsed command, recording its warnings into ``caught``; print them (and the lines
    of :func:`say_on_success`) on success."""
    import warnings

    _PENDING.clear()
    with warnings.catch_warnings(record=True) as recorded:
        try:
            status = args.func(args)
            sys.stdout.flush()  # a closed pipe shows here, inside main, not at interpreter exit
        finally:
            caught.extend(recorded)
            said = list(dict.fromkeys(_PENDING))
            _PENDING.clear()
    for line in said + _warning_lines(caught, args):
        _say(line)
    return 0 if status is None else int(status)


def _report_error(exc: BaseException, line: str, caught: list) -> None:
    """The one-line error; with ``DFHUNT_DEBUG=1`` first the traceback and the warnings."""
    if _debug():
        import traceback

        traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)
        for warning in _warning_lines(caught):
            _say(warning)
    _say(line)


def main(argv=None) -> int:
    """Entry point of the ``dfhunt`` command; returns the exit status.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``dfhunt`` (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0 on success, 2 for a user error, 1 for an internal error, 130 when
        interrupted, 141 when standard output was closed (see the module docstring).
    """
    if argv is None:
        _redeliver_swallowed_interrupts()
    status = _main(argv)
    if argv is None:
        _ignore_late_interrupts()
    return status


#: Delay (s) before a swallowed Ctrl-C is delivered again to the main thread.
REDELIVER_DELAY = 0.02


def _redeliver_swallowed_interrupts() -> None:
    """A Ctrl-C that lands inside a callback Python cannot raise from (a weakref callback, a
    ``__del__``) is "ignored" with a traceback on stderr and lost; delivered again to the main
    thread it ends the command like any other Ctrl-C (one line, exit status 130).

    Only for the ``dfhunt`` process itself, as :func:`_ignore_late_interrupts`.
    """
    import _thread
    import threading

    default = sys.unraisablehook

    def hook(unraisable):
        if unraisable.exc_type is not None and issubclass(unraisable.exc_type, KeyboardInterrupt):
            # from another thread, a moment later: raised in the main thread at once, the
            # interrupt would land in this hook (and be swallowed again)
            timer = threading.Timer(REDELIVER_DELAY, _thread.interrupt_main)
            timer.daemon = True
            timer.start()
            return
        default(unraisable)

    sys.unraisablehook = hook


def _ignore_late_interrupts() -> None:
    """The command is over (its output complete): a SIGINT now, while the interpreter shuts down,
    would only turn a finished run into a traceback and exit status -2, so it is ignored.

    Only for the ``dfhunt`` process itself (``main()`` reading ``sys.argv``): a caller running
    ``main([...])`` in its own process keeps its SIGINT handling.
    """
    import signal
    import threading

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _main(argv=None) -> int:
    """:func:`main` without the end-of-run SIGINT guard."""
    caught: list = []  # warnings recorded while the command ran
    parser = None
    try:
        try:
            parser = build_parser()
            args = parser.parse_args(argv)
            return _run_command(args, caught)
        except BrokenPipeError:
            # the reader went away (e.g. `dfhunt curve | head`): stop quietly, as Unix tools do
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            return EXIT_BROKEN_PIPE
        except USER_ERRORS as exc:
            text = _one_line(exc) or type(exc).__name__
            if parser is not None:  # Python argument names -> the options that set them
                text = cli_wording(text, parser_options(parser))
            _report_error(exc, f"error: {text}{_numerical_cause(caught)}", caught)
            return EXIT_USER_ERROR
        except Exception as exc:  # a bug in dfhunt: say so, do not dress it up as the user's error
            message = _one_line(exc)
            _report_error(exc, f"internal error: {type(exc).__name__}"
                               + (f": {message}" if message else "")
                               + _numerical_cause(caught)
                               + f" (please report this at {REPORT_BUGS_TO} with the command line"
                               + ("" if _debug() else "; DFHUNT_DEBUG=1 shows the traceback") + ")",
                          caught)
            return EXIT_INTERNAL_ERROR
    except KeyboardInterrupt:
        _say("interrupted")
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
