"""The spin-tail sampler, the Kesten exponent and the smooth-side prototype (issue 22)."""

import numpy as np
import pytest
from scipy import stats

from verification import quasi_smooth, spin_tail
from verification.spin_sampler import THRESHOLDS, TailSampler


def test_sampler_maxwellian_fractions_and_a02():
    rng = np.random.default_rng(5)
    s = TailSampler()
    for _ in range(3):
        s.add(rng.normal(size=(200_000, 3)), rng.normal(size=(200_000, 3)) * 7.0)
    ser = s.series()
    p = ser["w_gt"].mean(axis=0)
    ref = stats.chi2.sf(2 * np.array(THRESHOLDS), 3)
    err = np.sqrt(ref * (1 - ref) / 600_000)
    ok = ref * 600_000 > 50
    assert np.all(np.abs(p - ref)[ok] < 5 * err[ok])
    assert abs(ser["w4"].mean() * 4 / 15 - 1) < 0.02
    assert ser["w_gt"].shape == (3, len(THRESHOLDS)) and ser["c_gt"].shape == (3, len(THRESHOLDS))


@pytest.mark.parametrize("eps", [1e-2, 1e-3, 1e-4])
def test_kesten_exponent_quasi_smooth_limit(eps):
    # zeta -> (4/3) eps (1 - eps): s -> 13/8 whatever eps_n and q
    s = quasi_smooth.kesten_root(4 * eps / 3 * (1 - eps), eps)
    assert abs(s - 13 / 8) < 0.6 * eps + 1e-3


def test_kesten_exponent_rough_side_is_steep_and_smooth_side_below_two():
    rough = quasi_smooth.tail_exponent(0.9, -0.8, 0.4, r=1.025, cos2=0.3347)["s"]
    smooth = quasi_smooth.tail_exponent(0.9, 0.8, 0.4, r=4.2, cos2=0.3334)["s"]
    assert rough > 8 and 1.5 < smooth < 2


def test_power_law_fit_recovers_the_exponent():
    k = np.array(THRESHOLDS)
    p = 0.3 * k**-1.7
    fit = spin_tail._fits(k, p, 0.02 * p)
    assert abs(fit["power"]["slope"] - 1.7) < 1e-9 and fit["power"]["chi2"] < 1e-12
    assert fit["exp"]["chi2"] > 10


def test_tail_model_bounds():
    xs, p, sl, a02, m1 = quasi_smooth.tail_model(0.9, 0.8, 0.4, 4.2, 0.3334)
    assert np.all(np.diff(p) <= 1e-15) and a02 > -0.4
    assert quasi_smooth.tail_a02(0.9, -0.8, 0.4, 1.025, 0.3347) == pytest.approx(0.0, abs=0.01)
