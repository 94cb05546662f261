"""The Sonine closures (derivation/sonine.py): exact identities, published limits, the engine against
the pair-variable engine, the cos^2 formula against sampling, the collision integrals against MC."""

import numpy as np
import pytest
import sympy as sp

from derivation import moments, sonine
from derivation.model import POST, Rtilde, Ttilde, a, dot, eta_n, eta_t, m, nutilde, q, r, v1, v2, w1, w2
from verification import sonine_evidence as se
from verification import sonine_solver as solver

ZERO = {c: 0 for c in sonine.COEFFICIENTS.values()}
ALPHA = sp.Symbol("alpha")
SMOOTH = {eta_t: 0, eta_n: (1 + ALPHA) / 2}


@pytest.fixture(scope="module")
def derived():
    from derivation.evolution import derive

    return derive()[0]


@pytest.mark.parametrize("level", [1, 2, 3, "paper"])
def test_free_symbols_are_declared(level):
    allowed = {eta_n, eta_t, q, r, *sonine.unknowns(level)}
    for name, expr in sonine.evolution(level).items():
        assert expr.free_symbols <= allowed, (level, name)
    eps = sonine.evolution(level, eps=True)["dr"].free_symbols
    assert eps <= {
        sp.Symbol("eps_n", real=True),
        sp.Symbol("eps_t", real=True),
        q,
        r,
        *sonine.unknowns(level),
    }


def test_basis_is_orthogonal_and_coefficients_are_moments():
    names = list(sonine.BASIS)
    gram = sp.Matrix(
        [[sonine.maxwell_average(sonine.BASIS[s] * sonine.BASIS[t]) for t in names] for s in names]
    )
    assert gram.is_diagonal()
    for t in names:  # each correction averages to zero against 1, c^2, w^2: f normalised, T and R exact
        for low in (1, sonine.C2, sonine.W2):
            assert sonine.maxwell_average(low * sonine.BASIS[t]) == 0
    terms = tuple(names)
    c = sonine.COEFFICIENTS
    assert sp.expand(sonine.moment_of("a20", terms) - sp.Rational(15, 4) * (1 + c["a20"])) == 0
    assert sp.expand(sonine.moment_of("a11", terms) - sp.Rational(9, 4) * (1 + c["a11"])) == 0
    assert sp.expand(sonine.moment_of("a00", terms) - sp.Rational(5, 4) * c["a00"]) == 0
    b10_moment = sonine.moment_of("b10", terms) - sp.Rational(7, 2) * sonine.moment_of("a00", terms)
    assert sp.expand(b10_moment - sp.Rational(35, 8) * c["b10"]) == 0


def test_paper_ansatz_is_a00_equal_6x():
    """1 + b v^2 omega^2 P2(cos theta) = 1 + 6x Psi exactly, x = b T R/(q m^2 a^2) (eq. 89)."""
    b_, T_, R_ = sp.symbols("b T R", positive=True)
    vv, oo = sp.symbols("vx vy vz", real=True), sp.symbols("ox oy oz", real=True)
    vdot = lambda p, s: sum(i * j for i, j in zip(p, s))  # noqa: E731
    paper = sp.Rational(3, 2) * b_ * (vdot(vv, oo) ** 2 - vdot(vv, vv) * vdot(oo, oo) / 3)
    cs = [x / sp.sqrt(2 * T_ / m) for x in vv]
    ws = [x / sp.sqrt(2 * R_ / (q * m * a**2)) for x in oo]
    psi = vdot(cs, ws) ** 2 - vdot(cs, cs) * vdot(ws, ws) / 3
    x_ = b_ * T_ * R_ / (q * m**2 * a**2)
    assert sp.simplify(paper - sonine.a00_of_x(x_) * psi) == 0
    assert sp.simplify(sonine.b_of_a00(sonine.a00_of_x(x_), T_, R_) - b_) == 0
    assert sonine.x_of_a00(sonine.a00_of_x(x_)) == x_


def test_cos2_and_cw2_formulas():
    c = sonine.COEFFICIENTS
    assert sp.expand(sonine.cos2() - (sp.Rational(1, 3) + (c["a00"] - c["b10"] - c["b01"]) / 5)) == 0
    assert sp.expand(sonine.cw2() - (sp.Rational(3, 4) * (1 + c["a11"]) + sp.Rational(5, 4) * c["a00"])) == 0
    assert sonine.cos2(sonine.BASE) == sp.Rational(1, 3) + c["a00"] / 5  # = 1/3 + 6x/5, eq. (89)


def test_cos2_against_sampling():
    rng = np.random.default_rng(7)
    n = 2_000_000
    cvec, wvec = rng.normal(0, np.sqrt(0.5), (n, 3)), rng.normal(0, np.sqrt(0.5), (n, 3))
    coeffs = {"a20": 0.1, "a02": -0.2, "a11": 0.15, "a00": -0.3, "b10": 0.12, "b01": -0.08}
    b = se.basis(cvec, wvec)
    weight = 1 + sum(v * b[k] for k, v in coeffs.items())
    cos2 = np.sum(cvec * wvec, axis=1) ** 2 / (np.sum(cvec**2, axis=1) * np.sum(wvec**2, axis=1))
    cw2 = np.sum(cvec * wvec, axis=1) ** 2
    sub = {sonine.COEFFICIENTS[k]: v for k, v in coeffs.items()}
    for sample, formula in ((cos2 * weight, sonine.cos2()), (cw2 * weight, sonine.cw2())):
        chunks = sample.reshape(40, -1).mean(axis=1)
        z = (chunks.mean() - float(formula.subs(sub))) / (chunks.std(ddof=1) / np.sqrt(40))
        assert abs(z) < 4.5, z


def test_van_noije_ernst_smooth_limit():
    lev1 = sonine.evolution(1)
    a20 = sp.solve(lev1["da20"].subs(SMOOTH), sonine.a20)[0]
    vne = 16 * (1 - ALPHA) * (1 - 2 * ALPHA**2) / (81 - 17 * ALPHA + 30 * ALPHA**2 * (1 - ALPHA))
    assert sp.simplify(a20 - vne) == 0
    zeta = lev1["dlnT"].subs(SMOOTH)
    assert sp.simplify(zeta / zeta.subs(sonine.a20, 0) - (1 + 3 * sonine.a20 / 16)) == 0
    zeta2 = sonine.evolution(2)["dlnT"].subs(SMOOTH)  # Brilliantov & Poeschel: 1 + 3a2/16 + 9a2^2/1024
    assert sp.simplify(zeta2 / zeta2.subs(sonine.a20, 0) - (1 + 3 * sonine.a20 / 32) ** 2) == 0


@pytest.mark.parametrize("level", [1, 2, 3])
def test_maxwellian_rates_and_elastic_rough_fixed_point(derived, level):
    A, B, C = derived["A"], derived["B"], derived["C"]
    ev = sonine.evolution(level)
    assert sp.simplify(ev["dlnT"].subs(ZERO) - (-A + B * r)) == 0
    assert sp.simplify(ev["dlnR"].subs(ZERO) - (B / r - C)) == 0
    elastic = {eta_n: 1, eta_t: q / (1 + q), r: 1, **ZERO}
    assert all(sp.simplify(v.subs(elastic)) == 0 for v in ev.values())


def test_paper_closure_reproduces_eqs_88_92(derived):
    c = derived
    x = sp.Symbol("x")
    ev = sonine.evolution("paper")
    dr88 = c["B"] - c["C"] * (1 - x / 2) * r + c["A"] * r - c["B"] * (1 - x / 2) * r**2
    bracket = (
        c["A1"]
        + c["B1"] * r
        - 20 * (c["A"] + c["C"])
        + 20 * c["B"] * (r + 1 / r)
        + 10 * x * (c["C"] - c["B"] * r)
    )
    dx92 = (-x * bracket - c["A0"] - c["B0"] * r - c["C0"] / r) / 20
    assert sp.simplify(ev["dr"].subs(sonine.a00, 6 * x) - dr88) == 0
    assert sp.simplify(ev["da00"].subs(sonine.a00, 6 * x) / 6 - dx92) == 0


def _pair_engine_rate(observable_post_minus_pre, weight):
    """The same collision integral by the pair-variable engine of derivation/moments.py."""
    avg = moments.weighted_collision_average(observable_post_minus_pre, weight) / (-2 * nutilde)
    return avg.subs({Ttilde: 1, Rtilde: r / q, a: 1, m: 1})


def _reduced_basis(vi, wi):
    C2, W2 = dot(vi, vi) / (2 * Ttilde), dot(wi, wi) / (2 * Rtilde)
    CW2 = dot(vi, wi) ** 2 / (4 * Ttilde * Rtilde)
    return {
        "a20": sonine.BASIS["a20"].subs(sonine.C2, C2),
        "a11": sonine.BASIS["a11"].subs({sonine.C2: C2, sonine.W2: W2}),
        "a00": CW2 - C2 * W2 / 3,
    }


@pytest.mark.parametrize("weight_name", ["a20", "a11", "a00"])
def test_engine_against_pair_variable_engine(weight_name):
    """First-order terms of d<v^4>/dtau: the particle-factorised engine against the paper's engine."""
    change = sp.expand(
        dot(POST[0], POST[0]) ** 2 + dot(POST[1], POST[1]) ** 2 - dot(v1, v1) ** 2 - dot(v2, v2) ** 2
    )
    b1, b2 = _reduced_basis(v1, w1), _reduced_basis(v2, w2)
    expected = _pair_engine_rate(change, b1[weight_name] + b2[weight_name])
    mine = sp.diff(sonine.collision_rate("v4", 1), sonine.COEFFICIENTS[weight_name]).subs(ZERO)
    assert sp.simplify(expected - mine) == 0


@pytest.mark.parametrize("pair", [("a11", "a00"), ("a20", "a20")])
def test_product_terms_against_pair_variable_engine(pair):
    """Quadratic terms of d<v^2>/dtau under the product weight (level 2) by both engines."""
    s, t = pair
    change = sp.expand(dot(POST[0], POST[0]) + dot(POST[1], POST[1]) - dot(v1, v1) - dot(v2, v2))
    b1, b2 = _reduced_basis(v1, w1), _reduced_basis(v2, w2)
    weight = b1[s] * b2[t] + b1[t] * b2[s] if s != t else b1[s] * b2[s]
    expected = _pair_engine_rate(change, weight)
    mine = sp.diff(sonine.collision_rate("v2", 2), sonine.COEFFICIENTS[s], sonine.COEFFICIENTS[t])
    if s == t:
        mine = mine / 2
    assert sp.simplify(expected - mine.subs(ZERO)) == 0


@pytest.mark.validate
def test_psi_product_term_against_pair_variable_engine():
    """The a20 * a00 cross term of d<Psi>/dtau under the product weight (level 2), about a minute."""
    from derivation.model import single_delta

    change = sp.expand(single_delta(POST[0], POST[2]) + single_delta(POST[1], POST[3]))
    change -= sp.expand(single_delta(v1, w1) + single_delta(v2, w2))
    b1, b2 = _reduced_basis(v1, w1), _reduced_basis(v2, w2)
    expected = _pair_engine_rate(change, b1["a20"] * b2["a00"] + b1["a00"] * b2["a20"])
    mine = sp.diff(sonine.collision_rate("psi", 2), sonine.a20, sonine.a00).subs(ZERO)
    assert sp.simplify(expected - mine) == 0


def test_pair_integrals_are_exchange_symmetric():
    from derivation import sonine_moments as sm

    basis = sonine._particle_basis(("a20", "a00", "b01"))
    got = sm.pair_integrals("psi_o2", basis, [(1, 2), (2, 1), (1, 3), (3, 1)])
    assert got[(1, 2)] == got[(2, 1)] and got[(1, 3)] == got[(3, 1)]


@pytest.mark.parametrize("name", ["dlnT", "da02", "db10"])
def test_coefficient_form_matches_evolution(name):
    terms, _weight, _order = sonine.closure(3)
    form = sonine.coefficient_form(3)[name]
    total = sum(
        c * sp.Mul(*(sonine.COEFFICIENTS[t] ** e for t, e in zip(terms, key))) for key, c in form.items()
    )
    assert sp.expand(total - sonine.evolution(3)[name]) == 0


@pytest.mark.parametrize("level", [1, 2, 3])
def test_collision_integrals_against_monte_carlo_quick(level):
    rows = se.mc_evidence(levels=(level,), points=se.MC_POINTS[:1], samples=400_000, chunks=20, seed=3)
    z = {quantity: score for _level, _point, quantity, _exact, _mc, _err, score in rows}
    assert len(z) == len(rows) > 0  # one row per quantity
    assert max(map(abs, z.values())) < 5, {k: v for k, v in z.items() if abs(v) >= 5}


def test_steady_state_matches_dsmc_where_the_closure_holds():
    """eps_n = 0.9, eps_t = 0, q = 0.4: DSMC (N = 1e5, tau in [150, 400]) r = 0.546(4), cos2 = 0.32359(9)."""
    st = solver.steady_state(0.9, 0.0, 0.4, 1)
    assert st["ok"] and st["stable"]
    assert abs(st["r"] / 0.5460 - 1) < 0.01
    assert abs(st["cos2"] - 0.32359) < 0.1 * abs(0.32359 - 1 / 3)


def test_quasi_smooth_region_has_no_physical_root():
    """eps_n = 0.9, eps_t = 0.8, q = 0.4: the a02 mode is not self-relaxing (w^4 tail)."""
    st = solver.steady_state(0.9, 0.8, 0.4, 2)
    assert not st["ok"]


@pytest.mark.validate
def test_collision_integrals_against_monte_carlo_full():
    rows = se.mc_evidence()
    z = {(level, point, quantity): score for level, point, quantity, _exact, _mc, _err, score in rows}
    assert len(z) == len(rows)  # one row per level, point and quantity
    assert {(level, point) for level, point, _ in z} == {(lv, p) for lv in (1, 2, 3) for p in se.MC_POINTS}
    assert max(map(abs, z.values())) < 5, {k: v for k, v in z.items() if abs(v) >= 5}
