"""The smooth-side prototype's exact reductions and its quasi-smooth breakdown (issue 22)."""

import numpy as np
import pytest

from roughgas.parameters import etas
from verification import quasi_smooth, quasi_smooth_limit, smooth_route


def _a20_rate(eps_n, q_, r_, coeffs, a20):
    """The prototype's da20/dtau (level 3 with a02, b01 pinned) at eta_t = 0."""
    free, f = smooth_route._residual(("a02", "b01"))
    values = dict(zip(("a02", "a11", "a00", "b10", "b01"), coeffs))
    args = [values.get(k, a20) if k != "a20" else a20 for k in smooth_route.NAMES]
    return f((1 + eps_n) / 2, 0.0, q_, r_, *args)[1 + free.index("a20")]


@pytest.mark.parametrize("eps_n", [0.5, 0.7, 0.9])
def test_smooth_a20_reduces_to_van_noije_ernst(eps_n):
    # at eta_t = 0 the a20 equation forgets r, q and the spin; linearised, its root is vNE's a2
    ref = _a20_rate(eps_n, 0.4, 3.0, (0.0,) * 5, 0.01)
    for q_, r_, c in ((0.1, 50.0, (1.0, -0.3, 0.2, 0.1, -0.2)), (1.0, 0.2, (0.3, 0.2, -0.1, 0.05, 0.1))):
        assert _a20_rate(eps_n, q_, r_, c, 0.01) == pytest.approx(ref, rel=1e-12, abs=1e-15)
    a = np.linspace(-0.1, 0.1, 7)  # the rate is a polynomial of degree <= 4 in a20: fitted exactly
    c = np.polyfit(a, [_a20_rate(eps_n, 0.4, 1.0, (0.0,) * 5, x) for x in a], 4)
    vne = quasi_smooth_limit.van_noije_ernst(eps_n)
    assert -c[4] / c[3] == pytest.approx(vne, rel=1e-8)
    full = np.roots(c)
    assert np.min(np.abs(full - vne)) < 0.02 * abs(vne) + 1e-4


@pytest.mark.parametrize("q_", [0.1, 0.4, 1.0])
def test_elastic_rough_equilibrium(q_):
    assert quasi_smooth.tail_a02(1.0, -1.0, q_, 1.0, 1 / 3) == pytest.approx(0.0, abs=1e-12)
    p = smooth_route.steady((1.0, -1.0, q_))
    assert p is not None and p["stable"]
    assert p["r"] == pytest.approx(1.0, abs=1e-12) and p["cos2"] == pytest.approx(1 / 3, abs=1e-12)
    assert max(abs(p[k]) for k in smooth_route.NAMES) < 1e-12


def test_tail_margin_turns_positive_in_the_quasi_smooth_limit():
    # the prototype's tail model loses its Kesten root as eta_t -> 0+ at finite K0 (margin > 0)
    near = quasi_smooth_limit.drift_margin((0.5, 1 - 1e-4, 0.4))
    assert near > 100
    assert quasi_smooth_limit.drift_margin((0.9, 0.8, 0.4)) < 0
    assert quasi_smooth_limit.prototype((0.5, 1 - 1e-3, 0.4)) is None
    assert quasi_smooth_limit.eps_of((0.7, 0.99, 0.4)) == pytest.approx(float(etas(0.7, 0.99, 0.4)[1]) / 0.4)


@pytest.mark.slow
def test_dsmc_quasi_smooth_cos2_near_the_paper():
    from roughgas.dsmc import simulate

    res = simulate(0.7, 0.99, 0.4, particles=4000, tau=600, discard=200, seed=3, r0=2.4e4, progress=False)
    assert abs(res.cos2 - 1 / 3) > 5 * res.cos2_err
