"""``dfhunt fleet``: the stability assessment of many wheel profiles, in parallel, resumable.

``dfhunt fleet --wheels PATH ... --rail R --out RESULTS.parquet|RESULTS.csv`` assesses every
wheel profile against the rail (:func:`dfhunt.studies.assess_fleet`): serially
(``--workers 1``), on an embedded Dask ``LocalCluster`` (default: one worker per core) or on
a running cluster (``--scheduler tcp://host:port``).  Progress on stderr (a bar on a
terminal, plain lines otherwise), a summary on stdout, ``--plot FILE`` for histograms.
``--resume`` finishes an interrupted or a finished run: ok rows kept, failed rows computed again
(``--keep-failed`` keeps them), missing ones computed.
``dfhunt fleet synth --count N --seed S --out DIR`` writes a synthetic fleet of worn S1002
wheels (:func:`dfhunt.studies.synthetic_fleet`).

Heavy modules (numpy, Dask, pyarrow, the compute layers) are imported inside the command
functions only.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from . import CLIError
from ._pair_creep import add_creep_coefficients_option

#: Seconds between two plain progress lines when stderr is not a terminal.
PLAIN_PROGRESS_INTERVAL = 5.0
#: Width of the progress bar on a terminal (characters).
BAR_WIDTH = 28


def register(subparsers) -> None:
    from ._common import add_conicity_df_option, add_model_options

    p = subparsers.add_parser(
        "fleet", help="assess many wheel profiles against a rail, in parallel on Dask, resumable",
        description="One row per wheel profile: EN 15302 conicity at 3 mm, Hopf, fold and lowest "
                    "speed with a limit cycle (describing function, closed form). Every finished "
                    "row is journaled next to --out; --resume finishes the job of an interrupted "
                    "or a finished run: ok rows kept, failed rows computed again, missing ones "
                    "computed. "
                    "'dfhunt fleet synth' writes a synthetic fleet of worn S1002 wheels.")
    p.add_argument("--wheels", nargs="+", action="extend", default=[], metavar="PATH",
                   help="wheel profile files, directories of them (.prw .prf .txt .dat .csv) or "
                        "glob patterns (quote them)")
    p.add_argument("--rail", metavar="NAME_OR_FILE",
                   help="rail profile: a built-in name (e.g. uic60) or a file (an existing file wins)")
    add_model_options(p, vehicles=True)
    add_conicity_df_option(p, default="sidf")
    p.add_argument("--amplitudes", metavar="N|START:STOP:STEP",
                   help="amplitude grid of the bifurcation diagram: N points over each profile's "
                        "validity, or a grid from 0 in the preset's length unit (or give one: 0:12:0.01mm; default: the "
                        "diagram's own, 2001 points; coarser grids can miss close folds, "
                        "see docs/fleet.md)")
    p.add_argument("--out", metavar="RESULTS", help="results file, .parquet or .csv")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes of the embedded Dask cluster (default: one per core); "
                        "1 runs in this process without Dask")
    p.add_argument("--force-workers", action="store_true",
                   help="start --workers processes even beyond the cores this machine has "
                        "(otherwise capped at them, with a warning)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on an existing Dask cluster, e.g. tcp://host:8786 (the workers must "
                        "see the profile files at the same paths)")
    p.add_argument("--resume", action="store_true",
                   help="finish an earlier run with the same settings: from its journal "
                        "(RESULTS.journal) if it was interrupted, else from RESULTS; rows "
                        "already ok are kept, failed rows are computed again (after you fixed "
                        "the file or the cause), each profile appears once")
    p.add_argument("--keep-failed", action="store_true",
                   help="with --resume: keep the earlier run's failed rows as they are instead "
                        "of computing them again")
    p.add_argument("--force", action="store_true", help="replace an existing results or plot file")
    p.add_argument("--plot", metavar="FILE", help="histograms of conicity_3mm and lowest_speed (PNG, ...)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    add_creep_coefficients_option(p)
    # not an option of fleet: taken only to refuse it with the reason (otherwise its value
    # would be read as the sub-command and refused as "invalid choice" of {synth})
    p.add_argument("--creep", default=None, help=argparse.SUPPRESS)
    p.set_defaults(func=run)

    sub = p.add_subparsers(dest="fleet_command", metavar="{synth}", parser_class=type(p))
    s = sub.add_parser(
        "synth", help="write a synthetic fleet of worn S1002 wheels (SIMPACK .prw)",
        description="N worn variants of S1002 (tread hollowing, flange thinning; a deterministic "
                    "parametrisation drawn from a seeded generator, see docs/fleet.md) as SIMPACK "
                    ".prw files, with manifest.json recording each profile's wear.")
    s.add_argument("--count", type=int, required=True, metavar="N", help="number of profiles")
    s.add_argument("--seed", type=int, default=0, metavar="S", help="random seed (default 0)")
    s.add_argument("--out", dest="synth_out", required=True, metavar="DIR", help="output directory")
    s.add_argument("--force", dest="synth_force", action="store_true",
                   help="replace a synthetic fleet already in DIR")
    s.set_defaults(func=run_synth)


def run_synth(args) -> int:
    from .._files import check_output_parent
    from ..studies.fleet._synth import synthetic_fleet

    if not os.path.exists(args.synth_out):  # the one rule of outputs, in the option's words
        check_output_parent(args.synth_out, "--out")
    paths = synthetic_fleet(args.count, args.seed, args.synth_out, overwrite=args.synth_force)
    print(f"wrote {len(paths)} profiles and manifest.json to {args.synth_out}")
    return 0


def _amplitudes(text, params, converted: dict):
    """``--amplitudes``: a point count N, or a grid in the preset's length unit (or in the
    unit given after it, e.g. ``0:12:0.01mm``, converted and recorded in ``converted``)."""
    if text is None:
        return None
    if text.strip().isdigit():
        return int(text)
    from ._common import LENGTH, parse_amplitudes, quantity_option, unit_factor

    amps, unit = quantity_option(text, "--amplitudes", parse_amplitudes)
    return amps * unit_factor(unit, "--amplitudes", LENGTH, params, converted)


def _speed_kmh_line(result, params) -> str:
    """The summary's lowest_speed distribution in km/h (the summary gives it in the preset's unit)."""
    from ._common import SPEED

    d = result.summary(0)["lowest_speed"]
    if d["count"] == 0:
        return ""
    k = params.units.factor_to_si(SPEED) * 3.6
    return "lowest_speed [km/h]: " + "  ".join(f"{q} {d[q] * k:.1f}" for q in ("min", "p05", "median", "p95", "max"))


#: Why ``dfhunt fleet --creep`` is refused, and what to use instead.
NO_CREEP = ("--creep is not an option of fleet: its rows are linear-creep assessments (the closed form "
            "of the describing function, which assumes constant creep coefficients); for "
            "saturated creep assess one profile with 'dfhunt assess --wheel W --rail R --creep "
            "LAW:MU'")


def run(args) -> int:
    if args.creep is not None:
        raise CLIError(NO_CREEP)
    missing = [o for o, v in (("--wheels", args.wheels), ("--rail", args.rail), ("--out", args.out))
               if not v]
    if missing:
        raise CLIError(f"fleet: {', '.join(missing)} required (or 'dfhunt fleet synth ...')")
    if args.keep_failed and not args.resume:
        raise CLIError("fleet: --keep-failed applies to --resume only (a new run has no "
                       "failed rows to keep)")
    if args.force_workers and args.workers is None:
        raise CLIError("fleet: --force-workers applies to --workers N only")
    if args.plot is not None:
        _check_plot(args)
    from ..studies.fleet import JOURNAL_SUFFIX, assess_fleet
    from ..wheelset.parameters import get_preset
    from ._common import overrides_from_args, units_note

    from ._choices import VEHICLE_PRESETS

    if args.preset in VEHICLE_PRESETS:  # every wheelset of the vehicle on each measured wheel
        from ..vehicle import get_vehicle
        from ._vehicle_df import vehicle_overrides

        params = get_vehicle(args.preset)
        overrides = vehicle_overrides(args, params)
    else:
        params = get_preset(args.preset)
        overrides = overrides_from_args(args)
    converted = {}  # the units given on the command line, stated in the output
    amplitudes = _amplitudes(args.amplitudes, params, converted)
    bar = None if args.quiet else ProgressBar(sys.stderr)
    try:
        result = assess_fleet(
            args.wheels, args.rail, out=args.out, params=args.preset,
            overrides=overrides, conicity_df=args.conicity_df,
            amplitudes=amplitudes, workers=args.workers,
            scheduler=args.scheduler, resume=args.resume, retry_failed=not args.keep_failed,
            overwrite=args.force, force_workers=args.force_workers, progress=bar,
            creep_coefficients=args.creep_coefficients)
    except ImportError as exc:
        raise CLIError(str(exc)) from None
    except KeyboardInterrupt:
        if bar is not None:
            bar.close()
        journal = f"{args.out}{JOURNAL_SUFFIX}"
        if os.path.exists(journal):
            print(f"dfhunt: interrupted; the finished rows are journaled in {journal} — rerun the "
                  "same command with --resume to continue", file=sys.stderr)
        else:
            print("dfhunt: interrupted before any row was finished; nothing was written",
                  file=sys.stderr)
        return 130
    if bar is not None:
        bar.close()
    print(result.summary_text())
    kmh = _speed_kmh_line(result, params)
    if kmh:
        print(kmh)
    if converted:
        print(units_note(converted))
    print(f"results: {args.out}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")  # a file, never a window
        import matplotlib.pyplot as plt

        h = result.plot()
        try:
            h.savefig(args.plot, overwrite=args.force)
        finally:
            plt.close(h.figure)
        print(f"histograms: {args.plot}")
    return _all_failed_status(result, args.out)


def _all_failed_status(result, out) -> int:
    """0, or 1 with one line on stderr when every row failed (the rows are kept in ``out``)."""
    s = result.summary(worst=0)
    if s["profiles"] == 0 or s["ok"] > 0:
        return 0
    first = next(r for r in result.rows() if r["status"] != "ok")
    why = first["reason"] if first["profile"] in first["reason"] else f"{first['profile']}: {first['reason']}"
    print(f"dfhunt: error: every one of the {s['profiles']} profile(s) failed (first: {why}); the "
          f"rows and their reasons are in {out}: fix the inputs and rerun with --resume",
          file=sys.stderr)
    return 1


def _check_plot(args) -> None:
    """Refuse a ``--plot`` that cannot be written, before anything is computed: a format
    matplotlib does not write, a missing directory, the ``--out`` file or its journal, an
    input, a device/FIFO/link, or an existing file without ``--force``."""
    from ..results import check_output_file
    from ..studies.fleet import JOURNAL_SUFFIX, LOCK_SUFFIX

    suffix = os.path.splitext(args.plot)[1][1:].lower()
    formats = _figure_formats()
    if suffix not in formats:
        raise CLIError(f"--plot {args.plot!r}: {'no file suffix' if not suffix else f'.{suffix} is no image format'}; "
                       f"give one of {', '.join('.' + f for f in sorted(formats))} (e.g. fleet.png)")
    if args.out:
        own = [args.out + sfx for sfx in ("", JOURNAL_SUFFIX, LOCK_SUFFIX)]
        if any(os.path.realpath(args.plot) == os.path.realpath(o) for o in own):
            raise CLIError(f"--plot {args.plot!r} is the results file --out (or its journal); give "
                           "the histograms another file name")
    inputs = [w for w in args.wheels if os.path.isfile(w)]
    inputs += [args.rail] if args.rail and os.path.isfile(args.rail) else []
    try:
        check_output_file(args.plot, overwrite=args.force, inputs=inputs, option="--plot")
    except (ValueError, OSError) as exc:
        raise CLIError(str(exc)) from None


def _figure_formats() -> set:
    """File suffixes the Agg canvas writes (png, pdf, svg, ...)."""
    from matplotlib.backend_bases import FigureCanvasBase

    return set(FigureCanvasBase.get_supported_filetypes())


def _clock(seconds: float) -> str:
    import math

    if not math.isfinite(seconds):  # not known yet
        return "--:--:--"
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


class ProgressBar:
    """Progress of a fleet on a stream: a bar redrawn in place on a terminal, plain lines
    (at most one per :data:`PLAIN_PROGRESS_INTERVAL` seconds, and the last) otherwise.

    Call it with a :class:`dfhunt.studies.fleet.FleetProgress`; :meth:`close` ends the line.
    """

    def __init__(self, stream, *, tty: bool | None = None):
        self.stream = stream
        self.tty = stream.isatty() if tty is None else tty
        self._last = -float("inf")
        self._drawn = False
        self._started = False

    @staticmethod
    def text(p) -> str:
        """One status line: done / total (from the journal, failed rows retried), failed, rate, ETA."""
        rate = p.rate
        r = "-- profiles/s" if rate != rate else f"{rate:.2f} profiles/s"  # NaN before the first
        notes = [f"{p.resumed} from the journal"] if p.resumed else []
        if p.retried:
            notes.append(f"{p.retried} failed retried, {p.recovered} now ok")
        resumed = f" ({'; '.join(notes)})" if notes else ""
        if p.resumed and p.done == p.total and p.done == p.resumed:  # no rate of nothing
            return f"{p.done}/{p.total} done{resumed}, {p.failed} failed, none computed by this run"
        return (f"{p.done}/{p.total} done{resumed}, {p.failed} failed, {r}, "
                f"ETA {_clock(p.eta)}")

    def __call__(self, p) -> None:
        line = self.text(p)
        if self.tty:
            filled = int(BAR_WIDTH * p.done / p.total) if p.total else BAR_WIDTH
            bar = "#" * filled + "." * (BAR_WIDTH - filled)
            self.stream.write(f"\r[{bar}] {line}\x1b[K")
            self._drawn = True
        else:
            now = time.monotonic()
            if not self._started or p.done == p.total or now - self._last >= PLAIN_PROGRESS_INTERVAL:
                self.stream.write(f"fleet: {line}\n")
                self._last = now
        self._started = True
        self.stream.flush()

    def close(self) -> None:
        """End the bar's line on a terminal."""
        if self.tty and self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False
