"""Names on the command line: any case, near misses, options not arguments (issue 23, item 4)."""

import subprocess
import sys

import pytest

from dfhunt._names import did_you_mean, match_name
from dfhunt._validation import check_choice
from dfhunt.cli import build_parser, main
from dfhunt.cli._wording import cli_wording, parser_options


def test_match_name_is_case_insensitive_only_when_unambiguous():
    assert match_name("S1002", ["s1002", "uic60"]) == "s1002"
    assert match_name("ab", ["AB", "ab"]) == "ab"            # exact wins
    assert match_name("Ab", ["AB", "ab"]) is None             # ambiguous: refused
    assert match_name(3, ["3"]) is None


def test_did_you_mean_ignores_case_and_separators():
    assert did_you_mean("garg_base", ["garg-base", "law-brand"]) == " (did you mean 'garg-base'?)"
    assert did_you_mean("eigenvalue", ["eigenvalues", "closed-form"]) == " (did you mean 'eigenvalues'?)"
    assert did_you_mean("zzz", ["garg-base"]) == ""


def test_check_choice_accepts_any_case_and_names_the_near_miss():
    assert check_choice("SIDF", {"report": 1, "sidf": 2}, "conicity_df") == 2
    with pytest.raises(ValueError, match=r"unknown preset 'garg_base' \(did you mean 'garg-base'\?\); "
                                         r"available: garg-base, law-brand"):
        check_choice("garg_base", {"garg-base": 1, "law-brand": 2}, "preset")


def test_the_preset_name_is_checked_before_the_compute_layers_load():
    code = ("import sys; from dfhunt.cli import main; rc = main(['linear', '--preset', 'garg_base']); "
            "print(rc, 'dfhunt.wheelset' in sys.modules, 'scipy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.split() == ["2", "False", "False"]
    assert "did you mean 'garg-base'?" in out.stderr and len(out.stderr.strip().splitlines()) == 1


def test_choices_on_the_command_line_take_any_case_and_suggest(capsys):
    assert main(["curv"]) == 2
    assert "invalid choice: 'curv' (did you mean 'curve'?)" in capsys.readouterr().err
    assert main(["linear", "--method", "eigenvalue"]) == 2
    assert "(did you mean 'eigenvalues'?)" in capsys.readouterr().err
    args = build_parser().parse_args(["linear", "--method", "Eigenvalues", "--preset", "LAW-BRAND"])
    assert args.method == "eigenvalues" and args.preset == "law-brand"


def test_cli_wording_names_options_not_arguments():
    opts = parser_options(build_parser())
    assert {"--method", "--force", "--resume", "--speed"} <= opts
    assert cli_wording("Pass overwrite=True (CLI: --force) or choose another path.", opts) == \
        "Pass --force or choose another path."
    assert cli_wording("pass overwrite=True (CLI: --force), or resume=True (CLI: --resume).", opts) \
        == "pass --force, or --resume."
    assert cli_wording("Run without resume (CLI: without --resume).", opts) == "Run without --resume."
    assert cli_wording("use method='harmonic-balance' (or linear creep).", opts) == \
        "use --method harmonic-balance (or linear creep)."
    assert cli_wording("give the profile a validity (CLI: --max-amplitude).", opts) == \
        "give the profile a validity (--max-amplitude)."
    assert cli_wording("unknown_thing='x' stays", opts) == "unknown_thing='x' stays"


def test_limit_cycles_with_creep_answers_with_the_option(capsys):
    assert main(["limit-cycles", "--creep", "she:0.3", "--method", "closed-form", "--speed", "150"]) == 2
    err = capsys.readouterr().err
    assert "use --method harmonic-balance" in err and "method=" not in err
