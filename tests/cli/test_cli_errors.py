"""How ``dfhunt`` ends: user errors (2), internal errors (1), SIGINT (130), a closed pipe (141).

Internal errors are simulated by monkeypatching a command function; SIGINT by raising
KeyboardInterrupt in-process and by sending the signal to a running ``dfhunt`` (during
its heavy imports and in the middle of a long ``dfhunt orbit`` sweep).
"""

import errno
import os
import pathlib
import signal
import subprocess
import sys
import warnings

import numpy as np
import pytest

import dfhunt.cli
import dfhunt.cli.linear
from dfhunt.cli import CLIError, main

BIN = pathlib.Path(sys.executable).parent / "dfhunt"
#: The installed console script when there is one (the real entry point), else ``python -m``.
DFHUNT = [str(BIN)] if BIN.exists() else [sys.executable, "-m", "dfhunt.cli"]


def run_with(monkeypatch, capsys, func, args=("linear",)):
    """Run ``dfhunt ARGS`` in-process with the ``linear`` command's function replaced by ``func``."""
    monkeypatch.setattr(dfhunt.cli.linear, "run", func)
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def raising(exc):
    def func(args):
        raise exc
    return func


# -- internal errors ------------------------------------------------------------------

@pytest.mark.parametrize("exc, text", [
    (KeyError("k_y"), "KeyError: 'k_y'"),
    (TypeError("linear_stability() got an unexpected keyword argument 'methd'"),
     "TypeError: linear_stability() got an unexpected keyword argument 'methd'"),
    (ZeroDivisionError("float division by zero"), "ZeroDivisionError: float division by zero"),
    (AttributeError("'NoneType' object has no attribute 'critical_speed'"),
     "AttributeError: 'NoneType' object has no attribute 'critical_speed'"),
    (IndexError(), "IndexError ("),
])
def test_internal_error_is_one_line_exit_1(exc, text, monkeypatch, capsys):
    monkeypatch.delenv("DFHUNT_DEBUG", raising=False)
    code, out, err = run_with(monkeypatch, capsys, raising(exc))
    assert code == 1
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"dfhunt: internal error: {text}")
    assert "please report this" in err and "with the command line" in err and "DFHUNT_DEBUG=1" in err
    assert "dfhunt: error:" not in err  # not passed off as the user's mistake


def test_internal_error_traceback_with_dfhunt_debug(monkeypatch, capsys):
    monkeypatch.setenv("DFHUNT_DEBUG", "1")

    def buggy_command(args):
        return {}["k_y"]

    code, _, err = run_with(monkeypatch, capsys, buggy_command)
    assert code == 1
    lines = err.splitlines()
    assert lines[0] == "Traceback (most recent call last):"
    assert any("buggy_command" in line for line in lines)
    assert lines[-1].startswith("dfhunt: internal error: KeyError: 'k_y' (please report this")


def test_dfhunt_debug_0_is_off(monkeypatch, capsys):
    monkeypatch.setenv("DFHUNT_DEBUG", "0")
    code, _, err = run_with(monkeypatch, capsys, raising(KeyError("x")))
    assert code == 1 and err.count("\n") == 1


def test_internal_error_subprocess():
    # a real bug path end to end: a command function that fails outside the user-error family
    code = ("import sys, dfhunt.cli.linear as m; from dfhunt.cli import main\n"
            "def broken(args): raise LookupError('no such table row')\n"
            "m.run = broken\nsys.exit(main(['linear']))")
    env = {k: v for k, v in os.environ.items() if k != "DFHUNT_DEBUG"}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 1
    assert proc.stderr.startswith("dfhunt: internal error: LookupError: no such table row (please report")
    assert proc.stderr.count("\n") == 1


# -- user errors ----------------------------------------------------------------------

@pytest.mark.parametrize("exc, text", [
    (CLIError("--out 'x' exists and is not a directory"), "--out 'x' exists and is not a directory"),
    (ValueError("`m` must be > 0 (slug); got -1.0.\nPhysical parameters are positive."),
     "`m` must be > 0 (slug); got -1.0. Physical parameters are positive."),
    (FileExistsError("'c.csv' exists; pass --force to replace it"), "'c.csv' exists; pass --force"),
    (FileNotFoundError(errno.ENOENT, "No such file or directory", "wheel.prw"),
     "[Errno 2] No such file or directory: 'wheel.prw'"),
    (PermissionError(errno.EACCES, "Permission denied", "/out"), "Permission denied: '/out'"),
    (IsADirectoryError(errno.EISDIR, "Is a directory", "d"), "Is a directory: 'd'"),
])
def test_user_errors_are_one_line_exit_2(exc, text, monkeypatch, capsys):
    monkeypatch.delenv("DFHUNT_DEBUG", raising=False)
    code, _, err = run_with(monkeypatch, capsys, raising(exc))
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("dfhunt: error: ") and text in err


def test_user_error_traceback_only_with_dfhunt_debug(monkeypatch, capsys):
    monkeypatch.setenv("DFHUNT_DEBUG", "1")
    code, _, err = run_with(monkeypatch, capsys, raising(ValueError("bad --speed")))
    assert code == 2
    assert err.startswith("Traceback") and err.splitlines()[-1] == "dfhunt: error: bad --speed"


# -- warnings -------------------------------------------------------------------------

def test_numpy_warning_before_a_refusal_names_the_cause_in_one_line(monkeypatch, capsys):
    monkeypatch.delenv("DFHUNT_DEBUG", raising=False)

    def overflowing(args):
        big = np.float64(1e300) * np.float64(1e300)  # RuntimeWarning: overflow, big = inf
        raise ValueError(f"critical speed is not finite ({big})")

    code, _, err = run_with(monkeypatch, capsys, overflowing)
    assert code == 2 and err.count("\n") == 1
    assert err.startswith("dfhunt: error: critical speed is not finite (inf) (numpy warned first: overflow")
    assert "RuntimeWarning" not in err


def test_warnings_of_a_successful_command_are_one_line_each(monkeypatch, capsys):
    def noisy(args):
        for _ in range(3):
            warnings.warn("cycle near the validity limit", RuntimeWarning)
        with np.errstate(divide="warn"):
            np.float64(1.0) / np.float64(0.0)
        print("result")
        return 0

    code, out, err = run_with(monkeypatch, capsys, noisy)
    assert code == 0 and out == "result\n"
    lines = err.splitlines()
    assert len(lines) == 2, err
    assert lines[0].startswith("dfhunt: warning: cycle near the validity limit (RuntimeWarning in "
                               "test_cli_errors.py:")  # once, though raised three times
    assert lines[1].startswith("dfhunt: warning: divide by zero encountered")


def test_refused_overflowing_command_has_no_warning_block():
    # far-out input: before, five multi-line RuntimeWarning blocks preceded the error line; then
    # numpy's overflow was named as the cause; now the parameter check refuses it before any
    # arithmetic, naming the parameter and the range that works (k_y/m within 1e-30 .. 1e30)
    proc = subprocess.run(DFHUNT + ["limit-cycles", "--speed", "150", "--method", "nyquist",
                                    "--set", "k_y=1e308"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and proc.stderr.startswith("dfhunt: error: `k_y` = 1e+308 lbf/ft")
    assert "numpy warned" not in proc.stderr
    assert "k_y must lie in [9.00e-29, 9.00e+31] lbf/ft" in proc.stderr  # 1e+/-30 times m = 90 slug


# -- SIGINT ---------------------------------------------------------------------------

def test_keyboard_interrupt_in_command_exits_130(monkeypatch, capsys):
    code, out, err = run_with(monkeypatch, capsys, raising(KeyboardInterrupt()))
    assert code == 130 and err == "dfhunt: interrupted\n"


def test_keyboard_interrupt_while_importing_a_layer(monkeypatch, capsys, tmp_path):
    (tmp_path / "dfhunt_test_slow_layer.py").write_text("raise KeyboardInterrupt\n")
    monkeypatch.syspath_prepend(str(tmp_path))

    def importing(args):
        import dfhunt_test_slow_layer  # noqa: F401 - interrupted while it loads

    code, _, err = run_with(monkeypatch, capsys, importing)
    assert code == 130 and err == "dfhunt: interrupted\n"


def test_keyboard_interrupt_while_building_the_parser(monkeypatch, capsys):
    def interrupted_import(name, *a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(dfhunt.cli.importlib, "import_module", interrupted_import)
    assert main(["--help"]) == 130
    assert capsys.readouterr().err == "dfhunt: interrupted\n"


def _interrupt_after(cmd, marker, env=None):
    """Start ``cmd``, wait for ``marker`` on its stderr, send SIGINT; (status, stderr after marker)."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    try:
        seen = []
        for line in proc.stderr:
            seen.append(line)
            if marker in line:
                break
        else:
            pytest.fail(f"{marker!r} never appeared on stderr: {''.join(seen)}")
        proc.send_signal(signal.SIGINT)
        rest = proc.stderr.read()
        return proc.wait(timeout=60), rest
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


#: Runs dfhunt with an import hook that announces the import of scipy and stalls in it,
#: so that SIGINT arrives while a heavy layer is being imported (after parsing).
STALL_IN_IMPORT = r"""
import sys, time
class StallInScipy:
    def find_spec(self, name, path=None, target=None):
        if name == "scipy":
            sys.stderr.write("importing scipy\n"); sys.stderr.flush()
            time.sleep(60)
        return None
sys.meta_path.insert(0, StallInScipy())
from dfhunt.cli import main
sys.exit(main(sys.argv[1:]))
"""


def test_sigint_during_heavy_imports_exits_130_without_traceback():
    status, rest = _interrupt_after([sys.executable, "-c", STALL_IN_IMPORT, "orbit", "--speed", "150"],
                                    "importing scipy")
    assert status == 130
    assert rest == "dfhunt: interrupted\n"


def test_sigint_during_a_long_orbit_sweep_exits_130_without_traceback():
    # 86 speeds of exact orbits take minutes; interrupt once the first one is reported
    status, rest = _interrupt_after(DFHUNT + ["orbit", "--speed", "100:185:1", "--conicity-df", "sidf"],
                                    "dfhunt orbit: V = 100")
    assert status == 130
    assert "Traceback" not in rest and rest.splitlines()[-1] == "dfhunt: interrupted"
    assert all(line.startswith("dfhunt") for line in rest.splitlines())  # progress lines, then the end


# -- a closed pipe --------------------------------------------------------------------

def test_closed_pipe_ends_quietly_141():
    # ~1,800 rows (640 kB, > the 64 KiB pipe buffer): the reader closes after the first line.
    # Without PYTHONUNBUFFERED: with it, CPython's unbuffered text layer drops the unwritten
    # rest of a partial write silently, so no error is ever raised (nothing dfhunt can see).
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    proc = subprocess.Popen(DFHUNT + ["curve", "--format", "csv", "--amplitudes", "0:0.18:0.0001"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    first = proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read()
    assert proc.wait(timeout=120) == 141
    assert first.startswith(b"# units:") and err == b""
