"""Hard cases against mpmath (derivation/stability.py), properties over the whole parameter box,
and bad input for every public function."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from roughgas import coefficients, dsmc, theory
from verification import stability

CASES = stability.cases()  # (category, label, eps_n, eps_t, q, one_minus_eps_t)


@pytest.fixture(scope="module", params=CASES, ids=[label for _, label, *_ in CASES])
def hard_case(request):
    """(case, {function: (max rel error, note[, errors by output])}), evaluated once per case."""
    return request.param, stability.evaluate(request.param)


@pytest.mark.parametrize(
    "function",
    ["coefficients", "scaled_coefficients", "steady_state[linear]", "steady_state[exact]", "relaxation"],
)
def test_hard_cases_against_mpmath(function, hard_case):
    bound, _why = stability.BOUNDS.get(function, (stability.RTOL, ""))
    case, res = hard_case
    worst, *_ = res[function]
    assert worst <= bound, (function, case, res[function])


def test_relaxation_time_and_x_inf_keep_full_precision(hard_case):
    case, res = hard_case
    _worst, _note, err = res["relaxation"]
    assert err["tau_rel"] <= stability.RTOL and err["x_inf"] <= stability.RTOL, (case, err)


def test_smooth_limit_against_mpmath():
    for name, err in stability.smooth_limit_rows():
        assert err <= stability.RTOL, name


def test_evolve_against_mpmath():
    for name, err, nfev in stability.evolve_rows():
        assert err <= 1e-8 and nfev > 0, name


def test_r_beyond_float64_raises_clearly():
    ss = theory.steady_state(0.9, None, 0.4, one_minus_eps_t=1e-300)
    assert np.isfinite(ss.log_r) and ss.log_r > 1000 and 0 < ss.cos2 < 1
    with pytest.raises(ValueError, match="log_r"):
        _ = ss.r
    assert ss.cos2 == pytest.approx(1 / 3 + float(theory.smooth_limit(0.9)), rel=1e-12)


@pytest.mark.parametrize("d", [0.5, 1e-3, 2.0**-30])
def test_one_minus_eps_t_matches_eps_t(d):
    a = theory.steady_state(0.8, 1.0 - d, 0.4, method="exact")
    b = theory.steady_state(0.8, None, 0.4, method="exact", one_minus_eps_t=d)
    assert a.cos2 == pytest.approx(b.cos2, rel=1e-14) and a.log_r == pytest.approx(b.log_r, rel=1e-14)


box = st.tuples(st.floats(0, 1), st.floats(-1, 1), st.floats(1e-6, 1e6))


@settings(max_examples=150, deadline=None)
@given(box)
def test_outputs_finite_and_in_range(p):
    en, et, q = p
    for method in ("linear", "exact"):
        ss = theory.steady_state(en, et, q, method=method)
        assert 0.0 <= ss.cos2 <= 1.0
        assert np.isfinite(ss.x)
        if et < 1:
            assert np.isfinite(ss.log_r) and ss.r > 0
    c = theory.coefficients(en, et, q)
    assert all(np.isfinite(v) for v in c.values())
    if et < 1:
        rel = theory.relaxation(en, et, q)
        assert np.isfinite(rel.tau_rel) and rel.tau_rel > 0


@settings(max_examples=60, deadline=None)
@given(st.tuples(st.floats(0, 1), st.floats(-300, -1), st.floats(1e-6, 1e6)))
def test_near_smooth_box_finite(p):
    en, log10_d, q = p
    ss = theory.steady_state(en, None, q, one_minus_eps_t=10.0**log10_d, method="exact")
    assert 0.0 <= ss.cos2 <= 1.0 and np.isfinite(ss.log_r)


PUBLIC = [
    lambda en, et, q: theory.coefficients(en, et, q),
    lambda en, et, q: theory.coefficients(en, et, q, source="paper"),
    lambda en, et, q: coefficients.scaled(en, et, q),
    lambda en, et, q: theory.steady_state(en, et, q),
    lambda en, et, q: theory.steady_state(en, et, q, method="exact"),
    lambda en, et, q: theory.relaxation(en, et, q),
    lambda en, et, q: theory.evolve(en, et, q, r0=1.0, tau=[1.0]),
    lambda en, et, q: dsmc.simulate(en, et, q, particles=100, tau=0.1),
    lambda en, et, q: theory.smooth_limit(en),
]
BAD = [
    ((1.5, 0.5, 0.4), "eps_n"),
    ((-0.1, 0.5, 0.4), "eps_n"),
    ((float("nan"), 0.5, 0.4), "eps_n"),
    ((0.9, 1.2, 0.4), "eps_t"),
    ((0.9, float("inf"), 0.4), "eps_t"),
    ((0.9, 0.5, 0.0), "q"),
    ((0.9, 0.5, -2.0), "q"),
    ((0.9, 0.5, float("nan")), "q"),
]


def _bad_cases():
    for fn in range(len(PUBLIC)):
        for args, name in BAD:
            marks = ()
            if fn == len(PUBLIC) - 1 and name != "eps_n":
                marks = pytest.mark.skip(reason="smooth_limit takes eps_n only")
            yield pytest.param(fn, args, name, marks=marks, id=f"{fn}-{name}-{args}")


@pytest.mark.parametrize("fn,args,name", list(_bad_cases()))
def test_bad_input_names_parameter(fn, args, name):
    with pytest.raises(ValueError, match=name):
        PUBLIC[fn](*args)


def test_shapes_that_do_not_broadcast():
    with pytest.raises(ValueError, match="broadcast"):
        theory.steady_state([0.1, 0.2], [0.1, 0.2, 0.3], 0.4)
    with pytest.raises(ValueError, match="broadcast"):
        theory.coefficients(np.zeros(2), np.zeros(3), 0.4)


def test_reference_precision_is_a_parameter():
    """Each precision is honoured all the way down: 30 digits err at ~1e-31, not at the default's
    60 digits (the accuracy report once measured the reference's precision, not the route's)."""
    import mpmath as mp

    from verification import reference as ref

    truth = ref.steady_linear(0.9, 0.0, 0.4, dps=120)["cos2"]
    with mp.workdps(120):
        err = {d: abs(ref.steady_linear(0.9, 0.0, 0.4, dps=d)["cos2"] - truth) for d in (30, 50, 100)}
    assert 1e-40 < err[30] < 1e-28 and 1e-60 < err[50] < 1e-48 and err[100] < 1e-97, err
