"""DescribingFunctionCurve: the result object (JSON, CSV, plot) around describing_function."""

import json

import numpy as np
import pytest

from dfhunt.engine.describing import DescribingFunctionCurve, describing_function_curve
from dfhunt.nonlinearities import backlash, deadband_spring, relief_damper


def test_curve_fields_json_and_csv(tmp_path):
    blk = deadband_spring(0.02, 1e6, units={"input": "ft", "output": "lbf"})
    c = describing_function_curve(blk, np.linspace(0, 0.1, 6))
    assert isinstance(c, DescribingFunctionCurve)
    assert c.units == {"amplitude": "ft", "N": "lbf/ft", "omega": "rad/s"}
    d = json.loads(json.dumps(c.to_dict()))
    assert d["block"] == "deadband_spring" and d["kind"] == "first-harmonic"
    assert d["columns"]["N"][0] == {"real": 0.0, "imag": 0.0}
    path = tmp_path / "df.csv"
    text = c.to_csv(path)
    assert text.startswith("# units: amplitude=ft, N=lbf/ft")
    assert text.splitlines()[1] == "amplitude,N_real,N_imag"
    with pytest.raises(FileExistsError):
        c.to_csv(path, overwrite=False)


def test_curve_plot_and_frequency_dependent():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c1 = describing_function_curve(backlash(1.0), np.linspace(0.1, 5, 30))
    c2 = describing_function_curve(relief_damper(2.0, 1.0), np.linspace(0.1, 5, 30), omega=1.5)
    assert c2.omega == 1.5 and np.all(c2.N.real == 0)
    h = c1.plot()
    assert len(h.lines[0, 0]) == 2            # Re and Im (backlash lags)
    from dfhunt.plotting.describing import describing_function_curve_plot

    h2 = describing_function_curve_plot([c1, c2], parts=("abs",), labels=["a", "b"], logx=True)
    assert len(h2.lines[0, 0]) == 2
    with pytest.raises(ValueError, match="parts"):
        describing_function_curve_plot(c1, parts=("phase",))
    plt.close("all")
