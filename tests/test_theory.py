"""roughgas.theory against independent routes: ODE integration, root finding, printed formulas,
detailed balance, and the relaxation of eq. (97)."""

import mpmath
import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import generated
from derivation import paper
from derivation.evolution import COEFFICIENT_NAMES
from roughgas import theory

POINTS = [(0.9, 0.5, 0.4), (0.8, 0.8, 0.4), (0.7, -0.5, 0.2), (0.95, 0.0, 2 / 3)]


@pytest.mark.parametrize("point", POINTS)
def test_evolve_reaches_exact_steady_state(point):
    ss = theory.steady_state(*point, method="exact")
    ev = theory.evolve(*point, r0=1.0, tau=[0.0, 400.0])
    assert ev.r[-1] == pytest.approx(ss.r, rel=1e-7)
    assert ev.cos2[-1] == pytest.approx(ss.cos2, rel=1e-8)
    assert ev.nfev > 0


@pytest.mark.parametrize("point", POINTS)
def test_linear_r_inf_is_the_uncorrelated_fixed_point(point):
    lin = theory.steady_state(*point)
    ev = theory.evolve(*point, r0=1.0, tau=[400.0], correlations=False)
    assert ev.r[-1] == pytest.approx(lin.r, rel=1e-7)
    c = theory.coefficients(*point)
    root = brentq(lambda r: generated.rhs_rx(r, 0.0, **c)["dr"], 1e-6, 1e6, xtol=1e-14, rtol=1e-15)
    assert root == pytest.approx(lin.r, rel=1e-12)


@pytest.fixture(scope="module")
def printed_eq96():
    """Eq. (96) at r_inf of eq. (93) with the printed coefficients, as an mpmath function of the etas."""
    A, B, C = paper.A, paper.B, paper.C
    rinf = paper.EQ93
    cos2 = paper.EQ96.subs(paper.r, rinf)
    syms = [paper.COEFFICIENTS[k] for k in COEFFICIENT_NAMES]
    abstract = [A, B, C, paper.A0, paper.B0, paper.C0, paper.A1, paper.B1]
    expr = cos2.subs(dict(zip(abstract, syms)))
    return sp.lambdify([paper.eta_n, paper.eta_t, paper.q], expr, "mpmath")


@pytest.mark.parametrize("point", POINTS)
def test_paper_coefficients_reproduce_printed_eq96(printed_eq96, point):
    en, et, q = point
    got = theory.steady_state(en, et, q, coefficients="paper").cos2
    with mpmath.workdps(40):
        want = printed_eq96(
            (1 + mpmath.mpf(en)) / 2,
            mpmath.mpf(q) * (1 - mpmath.mpf(et)) / (2 * (1 + mpmath.mpf(q))),
            mpmath.mpf(q),
        )
    assert got == pytest.approx(float(want), rel=1e-12)


@pytest.mark.parametrize("method", ["linear", "exact"])
@pytest.mark.parametrize("q", [0.2, 0.4, 2 / 3, 5.0])
def test_detailed_balance_at_elastic_rough_point(q, method):
    """eps_n = 1, eps_t = -1 conserves energy: the Gaussian with r = 1, b = 0 is stationary."""
    ss = theory.steady_state(1.0, -1.0, q, method=method)
    assert ss.r == pytest.approx(1.0, rel=1e-13)
    assert abs(ss.x) < 1e-13


@pytest.mark.parametrize("method", ["linear", "exact"])
def test_steady_state_is_vectorised(method):
    en, et = np.meshgrid(np.linspace(0.1, 1, 7), np.linspace(-1, 0.95, 9), indexing="ij")
    ss = theory.steady_state(en, et, 0.4, method=method)
    assert ss.cos2.shape == en.shape and ss["r"].shape == en.shape
    single = theory.steady_state(en[3, 4], et[3, 4], 0.4, method=method)
    assert ss.cos2[3, 4] == pytest.approx(single.cos2, rel=1e-12)


@pytest.mark.parametrize("method", ["linear", "exact"])
def test_smooth_limit_is_approached(method):
    k0 = theory.smooth_limit(0.9, method=method)
    near = theory.steady_state(0.9, None, 0.4, method=method, one_minus_eps_t=1e-6)
    assert near.cos2 - 1 / 3 == pytest.approx(k0, rel=1e-4)


def test_smooth_spheres_exactly():
    ss = theory.steady_state(0.9, [0.5, 1.0], 0.4)
    assert np.isinf(ss.r[1]) and ss.cos2[1] == pytest.approx(1 / 3) and ss.x[1] == 0
    ev = theory.evolve(0.9, 1.0, 0.4, r0=2.0, cos2_0=0.2, tau=[0, 50])
    assert ev.R[-1] == pytest.approx(1.0) and ev.cos2[-1] == pytest.approx(1 / 3, abs=1e-6)


def test_relaxation_time_matches_riccati_decay():
    """tau_rel of eq. (98): |x - x_inf| ~ exp(-2 tau/tau_rel) for dx/dtau = -a0 - a1 x - a2 x^2."""
    rel = theory.relaxation(0.8, 0.8, 0.4)
    a0, a1, a2 = float(rel.a0), float(rel.a1), float(rel.a2)
    sol = solve_ivp(
        lambda t, x: -a0 - a1 * x - a2 * x**2, (0, 30), [0.0], rtol=1e-12, atol=1e-15, dense_output=True
    )
    t1, t2 = 5.0, 10.0
    d1, d2 = (abs(sol.sol(t)[0] - rel.x_inf) for t in (t1, t2))
    rate = np.log(d1 / d2) / (t2 - t1)
    assert rate == pytest.approx(2 / rel.tau_rel, rel=1e-6)
    assert sol.sol(30)[0] == pytest.approx(rel.x_inf, rel=1e-9)


def test_spin_free_start():
    ev = theory.evolve(0.8, 0.8, 0.4, r0=0.0, tau=[0.0, 1e-6, 1.0, 1e4])
    c = theory.coefficients(0.8, 0.8, 0.4)
    assert ev.R is None and ev.r[0] == 0.0
    assert ev.r[1] == pytest.approx(float(c["B"]) * 1e-6, rel=1e-3)  # r ~ B tau, eq. (88)
    assert np.all(np.isfinite(ev.cos2)) and ev.cos2[1] < 1 / 3  # tennis-ball start
    ss = theory.steady_state(0.8, 0.8, 0.4, method="exact")
    assert ev.r[-1] == pytest.approx(ss.r, rel=1e-6)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"method": "newton"}, "method"),
        ({"coefficients": "mine"}, "coefficients"),
    ],
)
def test_bad_options_name_the_option(kwargs, match):
    """The gas parameters are checked for every public function in tests/test_stability.py."""
    args = {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4, **kwargs}
    with pytest.raises(ValueError, match=match):
        theory.steady_state(args.pop("eps_n"), args.pop("eps_t"), args.pop("q"), **args)


def test_evolve_bad_input():
    with pytest.raises(ValueError, match="r0"):
        theory.evolve(0.9, 0.5, 0.4, r0=-1.0, tau=[1.0])
    with pytest.raises(ValueError, match="tau"):
        theory.evolve(0.9, 0.5, 0.4, r0=1.0, tau=[-1.0])
    with pytest.raises(ValueError, match="cos2_0"):
        theory.evolve(0.9, 0.5, 0.4, r0=1.0, cos2_0=1.5, tau=[1.0])
