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
