"""``reproduce_report``: the report's analysis as a Python result, the same as ``dfhunt report``.

Truth: the report's own numbers — Section 3's 184.16 ft/s for the cone of conicity 0.05, the
text value 184.26 ft/s for the cone with its gravitational stiffnesses, and its printed
Appendix C (within 1e-3 relative, A4 corrected per errata 8) — and the command's output.
"""

import json

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.studies import ReportReproduction, reproduce_report
from dfhunt.wheelset import get_preset


@pytest.fixture(scope="module")
def report():
    return reproduce_report()


def test_the_reports_numbers(report):
    assert isinstance(report, ReportReproduction)
    assert round(report.linear["eigenvalues"].critical_speed, 2) == 184.16
    assert round(report.cone_with_gravity.critical_speed, 2) == 184.26
    assert report.appendix_c["rows"] == 19 and report.appendix_c["max_rel"] < 1e-3
    assert report.to_dict()["units"]["speed"] == "ft/s"
    assert reproduce_report(get_preset("garg-base").replace(k_y=4e4)).appendix_c is None


def test_the_command_prints_and_writes_the_result(report, tmp_path, capsys):
    assert main(["report", "--out", str(tmp_path / "r")]) == 0
    out = capsys.readouterr().out
    assert out.startswith(report.summary() + "\n\nwrote 8 files to ")
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["curves"]["sidf"]["peak"] == pytest.approx(list(report.curves["sidf"].peak), rel=1e-15)


def test_a_profile_source_in_python_takes_the_pairs_r0_and_l():
    r = reproduce_report(profile="wheel=s1002,rail=uic60", amplitudes=[0.005, 0.01])
    assert (r.params.r0, r.params.l) == pytest.approx((460 / 304.8, 750 / 304.8), rel=1e-15)
    assert np.all(r.curves["report"].valid) and r.appendix_c is None
