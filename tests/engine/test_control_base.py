"""Blocks are python-control describing-function nonlinearities whatever the import order.

dfhunt does not import python-control to define or evaluate a block (it costs seconds);
the base class is bound when python-control is imported (``dfhunt.engine._control_base``).
Each order is checked in a fresh interpreter, since this test process has long imported
python-control (each pays python-control's import: three orders only).
"""

import json
import subprocess
import sys

import pytest

#: Run in a fresh interpreter; prints a JSON dict of facts.
PROBE = r"""
import json, sys
import numpy as np
{first}
from dfhunt.engine import Block
from dfhunt.nonlinearities import saturation

before = "control" in sys.modules
sat = saturation(1.0)

class Cubic(Block):          # a user's block made before python-control is imported
    def _map(self, x):
        return x ** 3

cubic = Cubic()
{then}
import control

class Late(Block):           # and one made after
    def _map(self, x):
        return 2.0 * x

A = np.array([0.5, 2.0, 7.0])
facts = {{
    "control_loaded_before": before,
    "isinstance": [isinstance(b, control.DescribingFunctionNonlinearity) for b in (sat, cubic, Late())],
    "issubclass_block": issubclass(Block, control.DescribingFunctionNonlinearity),
    "df_sat": np.abs(control.describing_function(sat, A) - sat.describing_function(A)).max().tolist(),
    "df_cubic_method": np.abs(control.describing_function(cubic, A) - 0.75 * A ** 2).max().tolist(),
    "df_cubic_numeric": np.abs(control.describing_function(cubic, A, try_method=False) - 0.75 * A ** 2).max().tolist(),
    "df_late": np.abs(control.describing_function(Late(), A) - 2.0).max().tolist(),
}}
print(json.dumps(facts))
"""


def _run(first="", then=""):
    code = PROBE.format(first=first, then=then)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("first, then, loaded_before", [
    ("import control", "", True),                      # python-control first
    ("", "import control.descfcn", False),             # dfhunt first, python-control (a submodule) later
    ("", "from dfhunt.wheelset import Wheelset, get_preset; Wheelset(get_preset('garg-base')).plant(150.0)",
     False),                                           # dfhunt imports it for a plant
])
def test_blocks_are_python_control_nonlinearities_in_any_import_order(first, then, loaded_before):
    f = _run(first, then)
    assert f["control_loaded_before"] is loaded_before
    assert f["isinstance"] == [True, True, True]
    assert f["issubclass_block"] is True
    # python-control uses the block's own describing function, or its numerical route
    # (Gauss points on the block's map) — both against N(A) = 3 A^2 / 4 for x^3
    assert f["df_sat"] <= 1e-15
    assert f["df_cubic_method"] <= 1e-12 * 0.75 * 49
    assert f["df_cubic_numeric"] <= 1e-2 * 0.75 * 49
    assert f["df_late"] <= 1e-12


def test_defining_and_evaluating_blocks_imports_no_python_control():
    code = ("import sys, numpy as np\nfrom dfhunt.nonlinearities import saturation\n"
            "from dfhunt.engine import describing_function\n"
            "s = saturation(1.0); s.describing_function(np.array([0.5, 3.0])); s(np.array([2.0]))\n"
            "print('control' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "False"


def test_the_stand_in_is_refused_below_another_base():
    from dfhunt.engine._control_base import DescribingFunctionBase, rebase_on_import

    class Other:
        pass

    with pytest.raises(TypeError, match="DescribingFunctionBase alone"):
        @rebase_on_import
        class Mixed(Other, DescribingFunctionBase):
            pass
