"""Usage errors carry one prefix: ``dfhunt: error: [SUB-COMMAND: ]MESSAGE (see '... --help')``.

Truth: argparse's own wording of each mistake; the sub-command named is the one whose parser
did not accept the argument (unrecognized arguments are blamed on it, not on the top level).
"""

import pytest

from dfhunt.cli import main


@pytest.mark.parametrize("argv, expected", [
    ([], "dfhunt: error: the following arguments are required: COMMAND (see 'dfhunt --help')"),
    (["nope"], "dfhunt: error: argument COMMAND: invalid choice: 'nope'"),
    (["linear", "--bogus"], "dfhunt: error: linear: unrecognized arguments: --bogus "
                            "(see 'dfhunt linear --help')"),
    (["assess", "--conicity-df", "nope"], "dfhunt: error: assess: argument --conicity-df: invalid choice"),
    (["fleet", "synth"], "dfhunt: error: fleet synth: the following arguments are required: --count, --out "
                         "(see 'dfhunt fleet synth --help')"),
    (["fleet", "synth", "--count", "1", "--out", "d", "--zz"],
     "dfhunt: error: fleet synth: unrecognized arguments: --zz (see 'dfhunt fleet synth --help')"),
    (["fleet", "--wheels", "x"], "dfhunt: error: fleet: --rail, --out required"),
    (["fleet", "--wheels", "x", "--rail", "uic60", "--out", "r.csv", "--keep-failed"],
     "dfhunt: error: fleet: --keep-failed applies to --resume only"),
])
def test_one_prefix(argv, expected, capsys):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert err.startswith(expected), err
    assert err.count("dfhunt:") == 1 and "error: dfhunt" not in err
