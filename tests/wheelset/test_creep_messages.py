"""``creep_model``: a friction coefficient the law cannot use is refused; ``mu`` in JSON.

Truth: the linear law has no friction coefficient (``LinearCreep().saturates`` is False), so
``"linear:0.3"`` can only be a mistake; JSON has no infinity and
:func:`dfhunt.results.to_jsonable` writes every non-finite float as ``null``.
"""

import json
import math

import pytest

from dfhunt.results import to_jsonable
from dfhunt.wheelset.creep import creep_model


@pytest.mark.parametrize("spec, mu", [("linear:0.3", None), (("linear", 0.3), None), ("linear", 0.05),
                                      (" linear : 0.3", None)])
def test_linear_law_with_a_friction_coefficient_is_refused(spec, mu):
    with pytest.raises(ValueError, match=r"'linear' creep law has no friction coefficient") as info:
        creep_model(spec, mu)
    assert "would be ignored" in str(info.value) and "she:" in str(info.value)


@pytest.mark.parametrize("spec, mu", [("linear", None), (None, None), ("linear", math.inf)])
def test_linear_law_alone_or_with_mu_inf_is_linear(spec, mu):
    assert creep_model(spec, mu).is_linear


def test_cli_refuses_linear_with_mu(capsys):
    from dfhunt.cli import main

    assert main(["assess", "--creep", "linear:0.3"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert "--creep" in err and "no friction coefficient" in err and "use 'linear' alone" in err


def test_mu_inf_is_json_null_like_every_infinity():
    assert to_jsonable(math.inf) is None  # the project's convention
    d = creep_model("she:inf").to_dict()
    assert d["mu"] is None and d["law"] == "she" and "mu = inf" in d["note"]
    assert creep_model("linear").to_dict()["mu"] is None
    assert creep_model("she:0.3").to_dict()["mu"] == 0.3
    json.dumps(d, allow_nan=False)  # strict JSON
