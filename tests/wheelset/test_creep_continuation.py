"""The saturated-creep diagram by continuation along the amplitudes against the route before it.

The reference is the route before issue 22 (``creep_speed_route(..., continuation=False)``):
every amplitude solved on its own from the linearized loop (a homotopy each, also beyond the
end of the balance) and the folds refined on central differences of two solves.  It shares no
step with the continuation (predictors, tangents, the end rule, the derivative of the folds)
but the balance equations themselves, so agreement to 1e-8 says the continuation found the
same cycles and no row was lost by treating the end of the continued branch as the balance's
end.  Cases: the report's base wheelset on its new conical wheel, as ``dfhunt bifurcation
--creep she:0.3`` computes it (both conicity describing functions), and Polach's law.
"""

import numpy as np
import pytest

from dfhunt.engine import vector_balance
from dfhunt.wheelset import get_preset, get_profile
from dfhunt.wheelset.bifurcation import _speed_at
from dfhunt.wheelset.creep._balance import CONTINUATION_STRIDE, creep_speed_route
from dfhunt.wheelset.diagram import diagram_features
from dfhunt.wheelset.model import as_hunting_model
from dfhunt.wheelset.speed_at_amplitude import SPEED_BRACKET_FACTORS

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
CASES = [("she:0.3", "sidf", None), ("she:0.3", "report", 401), ("polach:0.15", "sidf", 401)]


def _diagram(creep, cdf, n, continuation, monkeypatch=None, cold=None):
    model = as_hunting_model(BASE, CONICAL, creep=creep, conicity_df=cdf)
    problem = model.quasilinear()
    Y = problem.amplitude_grid(None if n is None else np.linspace(0.0, CONICAL.max_amplitude, n))
    route = creep_speed_route(model.creep, SPEED_BRACKET_FACTORS, continuation=continuation)
    if cold is not None:  # count the rows solved from the linearized loop
        real = vector_balance._balance_from_linearization
        monkeypatch.setattr(vector_balance, "_balance_from_linearization",
                            lambda loop, y, g: cold.append(y.size) or real(loop, y, g))
    V, W, valid, reason = route(problem, Y)
    f = diagram_features(Y, V[None], W[None], valid[None], _speed_at(route, problem), reason=reason[None],
                         saturated=True)
    return Y, V, W, valid, reason, f


@pytest.fixture(scope="module", params=CASES, ids=[f"{c}-{d}-{n or 2001}" for c, d, n in CASES])
def pair(request):
    creep, cdf, n = request.param
    mp = pytest.MonkeyPatch()
    cold = []
    try:
        new = _diagram(creep, cdf, n, True, mp, cold)
    finally:
        mp.undo()
    return new, _diagram(creep, cdf, n, False), cold


def test_the_continued_rows_are_those_of_fresh_homotopies(pair):
    (Y, V, W, valid, reason, f), (_, V0, W0, valid0, reason0, f0), _ = pair
    # no row gained or lost, the end of the continued branch is the balance's end
    assert np.array_equal(valid, valid0)
    assert valid.sum() > 0.4 * Y.size and not valid[-1]    # the balance ends inside the validity
    np.testing.assert_allclose(V[valid], V0[valid], rtol=1e-8)
    np.testing.assert_allclose(W[valid], W0[valid], rtol=1e-8)
    assert np.array_equal(f["stable"], f0["stable"]) and np.array_equal(f["branch"], f0["branch"])
    # beyond the end: not solved at all (the reason says so), where the reference's homotopy failed
    beyond = ~valid & (reason == vector_balance.BEYOND_BALANCE_END_REASON)
    assert beyond.sum() > 0.8 * (~valid).sum()
    assert np.all(np.char.startswith(reason0[beyond], "no harmonic balance reached"))


def test_folds_from_the_converged_jacobian_are_those_of_central_differences(pair):
    (*_, f), (*_, f0), _ = pair
    folds, folds0 = f["folds"][0], f0["folds"][0]
    assert [x.kind for x in folds] == [x.kind for x in folds0]
    for a, b in zip(folds, folds0):
        assert a.speed == pytest.approx(b.speed, rel=1e-8)
        assert a.frequency == pytest.approx(b.frequency, rel=1e-8)
        # the amplitude of a fold is ill-conditioned (V is flat there): the reference's central
        # difference of two solves carries ~1e-10 ft of rounding; the IFT slope none of it
        assert a.amplitude == pytest.approx(b.amplitude, rel=1e-6)
    for key in ("hopf_speed", "fold_speed", "lowest_speed", "balance_end_amplitude", "balance_end_speed"):
        np.testing.assert_allclose(getattr(f["speeds"], key), getattr(f0["speeds"], key), rtol=1e-8)


def test_rows_beyond_the_end_cost_no_homotopy(pair):
    (Y, *_), _, cold = pair
    # the coarsest level and at most a few rows rejected by the predictors, not every row beyond the end
    levels = vector_balance._levels(Y.size, CONTINUATION_STRIDE)
    assert cold and cold[0] == levels[-1].size
    assert sum(cold) < 2 * CONTINUATION_STRIDE


def _trapezoid_residual(loop, law, V, W, Y, X, n=2**14):
    """Relative residual of the balance with the creep map's first harmonic by the trapezoidal rule."""
    A, B, C = (M[0] for M in loop.evaluate(V, Y))
    v = C @ X
    th = np.arange(n) * 2 * np.pi / n
    vt = np.real(v[None, :] * np.exp(1j * th)[:, None])
    phi = (vt * law.ratio(np.linalg.norm(vt, axis=1))[:, None] * np.exp(-1j * th)[:, None]).sum(0) * (2 / n)
    R = (1j * W * np.eye(4) - A) @ X - B @ phi
    return np.linalg.norm(R) / (np.linalg.norm(W * X) + np.linalg.norm(A @ X) + np.linalg.norm(B @ phi))


def test_rows_the_continuation_adds_at_the_end_of_the_branch_are_balances():
    # she:0.05: the homotopy of the route before misses the last row before V -> inf; the
    # continuation reaches it.  It is a balance: checked with an independent first harmonic.
    from dfhunt.wheelset.creep._balance import creep_loop

    model = as_hunting_model(BASE, CONICAL, creep="she:0.05", conicity_df="sidf")
    problem = model.quasilinear()
    Y = problem.amplitude_grid(None)
    new = creep_speed_route(model.creep, SPEED_BRACKET_FACTORS).balance(problem, Y)
    _, _, old, _ = creep_speed_route(model.creep, SPEED_BRACKET_FACTORS, continuation=False)(problem, Y)
    k = int(np.flatnonzero(old)[-1])
    assert np.all(new.valid[old])                               # no row lost
    extra = np.flatnonzero(new.valid & ~old)
    assert 1 <= extra.size <= 2 and np.array_equal(extra, k + 1 + np.arange(extra.size))
    assert not new.valid[extra[-1] + 1:].any()
    assert np.all(new.parameter[extra] > new.parameter[k])      # still climbing towards V -> inf
    loop, law = creep_loop(problem, model.creep), model.creep.law
    for r in np.r_[k, extra]:
        res = _trapezoid_residual(loop, law, new.parameter[r], new.frequency[r], Y[r], new.states[r])
        assert res < 1e-12   # (a 1e-8 change of the frequency gives 4e-9)
