"""``dfhunt assess`` messages on stderr: a refusal is one line, a slow run reports progress.

Truth: ``f_T = 1e-15`` is a parameter set on which the three linear routes are known to
disagree by orders of magnitude (``dfhunt linear --set f_T=1e-15`` refuses it), so every
spelling of the assessment must refuse it with the one line of that check and nothing else.
"""

import pytest

from dfhunt.cli import main


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("extra", [["--creep", "she:0.3"], ["--creep", "polach:0.2", "--json"],
                                   ["--exact"]])
def test_refusal_is_one_line_without_progress_before_it(extra, capsys):
    code, out, err = run(["assess", "--set", "f_T=1e-15", *extra], capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1, err
    assert err.startswith("dfhunt: error: the linear-stability routes disagree")
    assert "harmonic-balance diagram" not in err and "exact orbit" not in err


def test_slow_assessment_reports_each_diagram_as_it_starts_and_ends(capsys):
    import re
    import time

    start = time.monotonic()
    code, out, err = run(["assess", "--creep", "she:0.3", "--conicity-df", "sidf"], capsys)
    wall = time.monotonic() - start
    assert code == 0 and out.startswith("Stability assessment")
    lines = err.splitlines()
    assert lines[0].startswith("dfhunt assess: 1 harmonic-balance diagram(s) (creep law she, mu = 0.3)")
    assert lines[1].startswith("dfhunt assess: the sidf DF diagram started (")
    m = re.fullmatch(r"dfhunt assess: the sidf DF diagram done in ([0-9.]+) s \(([0-9.]+) s elapsed\)",
                     lines[2])
    assert m, lines
    took, elapsed = float(m.group(1)), float(m.group(2))
    # seconds measured inside the run, printed to 0.1 s (so each may round up by 0.05 s)
    assert 0 < took <= elapsed + 0.05 and elapsed <= wall + 0.05
    assert len(lines) == 3


@pytest.mark.parametrize("command", [["assess"], ["study", "--vary", "k_y=1e4,5e4"]])
def test_creep_with_law_parameters_says_the_cli_takes_law_mu_only(command, capsys):
    code, out, err = run([*command, "--creep", "polach:0.15:0.5:0.2"], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "is not a number" not in err
    assert "takes LAW:MU only" in err and "e.g. polach:0.15" in err
    assert "Polach(k_A=..., k_S=...)" in err and "dfhunt.wheelset.creep" in err


def test_the_python_spelling_the_message_names_works():
    # what the message tells the user to write is the real API: Polach's k_A, k_S and creep_model
    from dfhunt.wheelset.creep import Polach, creep_model

    m = creep_model(Polach(k_A=0.5, k_S=0.2), mu=0.15)
    assert m.to_dict()["parameters"] == {"k_A": 0.5, "k_S": 0.2} and m.mu == 0.15
    with pytest.raises(ValueError, match="takes one friction coefficient"):
        creep_model("polach:0.15:0.5:0.2")
