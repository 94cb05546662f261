"""The Sonine closures at run time: emitted rates against the derivation, steady states against an
independent root finder and against long time integration, the exact fixed point of the elastic
perfectly rough gas, and clear errors where a level has no physical root."""

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import root

import generated
from derivation import sonine as so
from derivation.model import eta_n, eta_t, q
from roughgas import parameters, sonine, theory

POINTS = [(0.9, 0.0, 0.4), (0.5, -0.8, 0.4), (0.7, -0.4, 0.2), (0.99, 0.4, 2 / 3)]


@pytest.mark.parametrize("level", [1, 2, 3])
def test_emitted_rates_equal_the_derivation(level):
    ev = so.evolution(level)
    args = [eta_n, eta_t, q, *so.unknowns(level)]
    rng = np.random.default_rng(level)
    fn = getattr(generated, f"sonine{level}_rates")
    for _ in range(5):
        vals = [rng.uniform(0.5, 1.0), rng.uniform(0.05, 0.3), rng.uniform(0.2, 1.0), rng.uniform(0.3, 3.0)]
        vals += list(rng.uniform(-0.2, 0.2, len(args) - 4))
        got = fn(*vals)
        for k, e in ev.items():
            if k == "dr":
                continue
            # evalf with subs evaluates at 30 digits throughout (10x faster than subs, then N,
            # whose subs already rounds every node to the Floats' 15 digits)
            want = float(e.evalf(30, subs=dict(zip(args, map(sp.Float, vals)))))
            assert got[k] == pytest.approx(want, rel=1e-12, abs=1e-13), (level, k)


@pytest.fixture(scope="module", params=[1, 2, 3], ids=lambda level: f"level{level}")
def vectorised(request):
    """(level, the steady states of every point of POINTS from one vectorised call)."""
    en, et, qq = (np.array(v) for v in zip(*POINTS))
    return request.param, sonine.steady_state(en, et, qq, level=request.param)


@pytest.mark.parametrize("i", range(len(POINTS)), ids=[str(p) for p in POINTS])
def test_steady_state_against_an_independent_root_finder(vectorised, i):
    level, ss = vectorised
    assert ss.physical[i] and ss.residual[i] < 1e-9
    eta = tuple(float(v) for v in parameters.etas(*POINTS[i]))
    y0 = np.r_[ss.log_r[i], [ss[t][i] for t in sonine.TERMS[level]]] * (1 + 1e-3)
    sol = root(lambda y: sonine.rates(level, *eta, y[0], y[1:]), y0, tol=1e-14)
    assert np.max(np.abs(sol.fun)) < 1e-12, sol.message
    assert sol.x[0] == pytest.approx(ss.log_r[i], abs=1e-9)
    assert sol.x[1:] == pytest.approx([ss[t][i] for t in sonine.TERMS[level]], abs=1e-9)


def test_long_evolution_reaches_the_steady_state():
    p = POINTS[0]
    ss = sonine.steady_state(*p, level=3)
    ev = theory.evolve(*p, r0=1.0, tau=[400.0], level=3)
    assert ev.r[0] == pytest.approx(float(ss.r), rel=1e-6)
    assert ev.cos2[0] == pytest.approx(float(ss.cos2), abs=1e-8)


@pytest.mark.parametrize("level", [1, 2, 3])
def test_elastic_perfectly_rough_gas_is_maxwellian(level):
    ss = sonine.steady_state(1.0, -1.0, 0.4, level=level)
    assert float(ss.r) == pytest.approx(1.0, abs=1e-12) and abs(float(ss.cos2) - 1 / 3) < 1e-12
    assert all(abs(float(ss[t])) < 1e-12 for t in sonine.TERMS[level])


def test_paper_and_sonine_share_the_cos2_map():
    """At levels 1-2 <cos^2> = 1/3 + a00/5 and the paper's is 1/3 + 6x/5: the same map, a00 = 6x."""
    assert generated.sonine_moments(0, 0, 0, 0.06, 0, 0)["cos2"] == pytest.approx(
        generated.cos2_of_x(0.01)["cos2"], rel=1e-15
    )


def test_no_physical_root_is_a_clear_error():
    with pytest.raises(ValueError, match="no physical steady state at 1 of 2 points"):
        theory.steady_state([0.9, 0.9], [0.0, 0.8], 0.4, method="sonine", level=1)
    ss = theory.steady_state([0.9, 0.9], [0.0, 0.8], 0.4, method="sonine", level=1, missing="nan")
    assert list(ss.physical) == [True, False] and np.isnan(ss.cos2[1]) and np.isfinite(ss.cos2[0])
    with pytest.raises(ValueError, match="level"):
        theory.steady_state(0.9, 0.0, 0.4, method="sonine", level=4)
    with pytest.raises(ValueError, match="r0"):
        theory.evolve(0.9, 0.0, 0.4, r0=0.0, tau=[1.0], level=1)


@pytest.mark.parametrize("point", POINTS[:2])
@pytest.mark.parametrize("level", [1, 3])
def test_runtime_and_prototype_solvers_agree(level, point):
    """Two routes: emitted code with pseudo-transient continuation, and lambdified sympy with
    integration then Newton (verification/sonine_evidence.py)."""
    from verification import sonine_solver as solver

    fast = sonine.steady_state(*point, level=level)
    slow = solver.steady_state(*point, level)
    assert slow["ok"] and float(fast.r) == pytest.approx(slow["r"], rel=1e-8)
    assert float(fast.cos2) == pytest.approx(slow["cos2"], abs=1e-10)


def test_a_runaway_is_flagged_not_a_silent_nan():
    """(0.8, 0.8, 2/5) has no physical root at level 2: the evolution says where it ran away."""
    ev = theory.evolve(0.8, 0.8, 0.4, r0=1e-4, tau=[1.0, 100.0, 400.0], level=2)
    assert ev.runaway_tau is not None and 100.0 < ev.runaway_tau < 400.0
    assert list(ev.valid) == [True, True, False] and np.isnan(ev.cos2[2]) and np.isfinite(ev.cos2[1])
