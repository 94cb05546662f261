"""DSMC validation: conservation per collision, exact smooth-sphere spin, equilibration, Haff's
law, eq. (93), reproducibility, numba against numpy, omega = 0 starts, bad input.

Tolerances of statistical tests are multiples (Z) of standard errors measured from independent
seeds or batch means."""

import math

import numpy as np
import pytest

from roughgas import dsmc, theory
from roughgas.dsmc import backends as engines
from roughgas.sim import Gas, initial_state

Z = 4.0
BACKENDS = ["numba", "numpy"] if engines.HAVE_NUMBA else ["numpy"]


def _engine(backend, eps_n, eps_t, q, n=4096, seed=0, r0=1.0):
    v, w = initial_state(np.random.default_rng(seed), n, q, r0)
    return engines.make_engine(backend, v, w, seed + 1, Gas.of(eps_n, eps_t, q), True)


def _totals(eng, q):
    v, w = eng.v, eng.w
    return v.sum(axis=0), np.sum(v * v) + q * np.sum(w * w)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("eps_n,eps_t", [(0.7, 0.3), (1.0, 1.0), (1.0, -1.0)])
def test_conservation_per_sweep(backend, eps_n, eps_t):
    q = 0.4
    eng = _engine(backend, eps_n, eps_t, q)
    p0, e0 = _totals(eng, q)
    for _ in range(5):
        hits, trunc, _ = eng.sweep(np.zeros(3), 1.0, 1.0, 0.1, False)
        assert hits > 0
    p1, e1 = _totals(eng, q)
    np.testing.assert_allclose(p1, p0, atol=1e-12 * math.sqrt(len(eng.v)))
    if eps_n == 1.0:
        assert e1 == pytest.approx(e0, rel=1e-13)
    else:
        assert e1 < e0


@pytest.mark.parametrize("backend", BACKENDS)
def test_smooth_spheres_leave_spin_untouched(backend):
    eng = _engine(backend, 0.8, 1.0, 0.4)
    before = np.sort(np.linalg.norm(eng.w, axis=1))
    for _ in range(5):
        eng.sweep(np.zeros(3), 1.0, 1.0, 0.1, False)
    assert np.array_equal(np.sort(np.linalg.norm(eng.w, axis=1)), before)


def test_dsmc_elastic_rough_gas_equilibrates():
    """eps_n = 1, eps_t = -1 conserves energy: equipartition r = 1 and no correlation."""
    res = dsmc.simulate(1.0, -1.0, 0.4, particles=100_000, tau=30, discard=15, seed=3, r0=0.2)
    assert abs(res.r - 1.0) < Z * res.r_err + 1e-3
    assert abs(res.cos2 - 1 / 3) < Z * res.cos2_err


def test_dsmc_reproduces_haff_cooling_with_its_sonine_correction():
    """eps_t = 1: d ln T/dtau = -(1 - eps_n^2)/3 (1 + 3 a2/16), the Haff rate with the Sonine
    correction a2 = 16 (1 - e)(1 - 2 e^2)/(81 - 17 e + 30 e^2 (1 - e)) of van Noije and Ernst (1998).
    At eps_n = 0.9 the correction (-0.27 %) is resolved; tolerance Z seed-to-seed standard errors."""
    e = 0.9
    a2 = 16 * (1 - e) * (1 - 2 * e**2) / (81 - 17 * e + 30 * e**2 * (1 - e))
    haff = -(1 - e**2) / 3 * (1 + 3 * a2 / 16)
    slopes = []
    for seed in range(6):
        res = dsmc.simulate(e, 1.0, 0.4, particles=100_000, tau=10, seed=seed, series=True, observe=("T",))
        s = res.series
        keep = s["tau"] > 2.0  # let a2 build up from the Maxwellian start
        slopes.append(np.polyfit(s["tau"][keep], np.log(s["T"][keep]), 1)[0])
    mean, err = np.mean(slopes), np.std(slopes, ddof=1) / math.sqrt(len(slopes))
    assert abs(mean - haff) < Z * err, (mean, err, haff)
    assert abs(mean - haff) < 0.003 * abs(haff)


def test_r_inf_close_to_eq93():
    """Rough spheres relax fast; the Gaussian theory is approximate, so 'close' is 3 %."""
    res = dsmc.simulate(0.9, -0.5, 0.4, particles=100_000, tau=40, discard=15, seed=4)
    r93 = float(theory.steady_state(0.9, -0.5, 0.4).r)
    assert abs(res.r - r93) / r93 < 0.03, (res.r, res.r_err, r93)


def test_dsmc_same_seed_same_run():
    a = dsmc.simulate(0.9, 0.5, 0.4, particles=20_000, tau=5, seed=7)
    b = dsmc.simulate(0.9, 0.5, 0.4, particles=20_000, tau=5, seed=7)
    assert (a.r, a.cos2, a.collisions, a.tau) == (b.r, b.cos2, b.collisions, b.tau)


@pytest.mark.slow
@pytest.mark.skipif(not engines.HAVE_NUMBA, reason="numba not installed")
def test_numba_and_numpy_agree_statistically():
    """Both engines run the same protocol, the transient included (the same in expectation for
    both: only the window [2, 8] of 6 tau per seed sets the error, the scatter of four seeds)."""
    out = {}
    for backend in ("numba", "numpy"):
        vals = [
            dsmc.simulate(0.8, 0.0, 0.4, particles=40_000, tau=8, discard=2, seed=s, backend=backend)
            for s in range(4)
        ]
        out[backend] = [
            (np.mean([getattr(v, k) for v in vals]), np.std([getattr(v, k) for v in vals], ddof=1) / 2)
            for k in ("r", "cos2")
        ]
    for (m1, e1), (m2, e2) in zip(out["numba"], out["numpy"]):
        assert abs(m1 - m2) < Z * math.hypot(e1, e2)


def test_spin_free_start_has_no_nan():
    res = dsmc.simulate(0.8, 0.8, 0.4, particles=20_000, tau=3, seed=1, omega_zero=True, series=True)
    s = res.series
    assert np.all(np.isfinite(s["cos2"])) and s["r"][0] == 0.0 and s["r"][-1] > 0
    assert s["cos2"][0] == pytest.approx(1 / 3)  # no omega yet: no correlation defined
    assert np.mean(s["cos2"][1:10]) < 1 / 3  # tennis-ball start, as theory.evolve predicts


def test_tau_counts_collisions():
    res = dsmc.simulate(0.9, 0.5, 0.4, particles=100_000, tau=10, seed=2)
    # collisions per particle and tau agree to the Poisson error of the collision count
    assert abs(res.collisions_per_particle - res.tau) < Z * 2 * math.sqrt(res.collisions) / res.particles


def test_histogram_classes():
    res = dsmc.simulate(0.9, 0.9, 0.4, particles=60_013, tau=8, discard=2, seed=5, histogram=True)  # prime
    h = res.histograms
    n = h["snapshots"]
    assert n == 7  # one snapshot per collision per particle over [2, 8]
    width = np.diff(h["edges"])
    for k in ("all", "fast", "slow"):
        assert float(h[k] @ width) == pytest.approx(1.0, rel=1e-12)  # a density
        assert np.all(h[f"{k}_err"] > 0)
    assert h["all_count"] > 0.99 * 60_013 * n
    assert 0 < h["fast_count"] < 60_013 * n / 3 and 0 < h["slow_count"] < 60_013 * n / 3
    # the errors shrink as 1/sqrt(class size): fast and slow are about a ninth of all
    assert 2.0 < np.median(h["fast_err"] / h["all_err"]) < 4.5


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"particles": 1}, "particles"),
        ({"tau": -1.0}, "tau"),
        ({"discard": 5.0, "tau": 2.0}, "discard"),
        ({"step": 0.0}, "step"),
        ({"observe": ("x",)}, "observe"),
        ({"r0": -1.0}, "r0"),
        ({"backend": "gpu"}, "backend"),
    ],
)
def test_bad_run_options(kwargs, match):
    """The gas parameters are checked for every public function in tests/test_stability.py."""
    args = {"particles": 1000, "tau": 1.0, **kwargs}
    with pytest.raises(ValueError, match=match):
        dsmc.simulate(0.9, 0.5, 0.4, **args)


def test_a_size_that_does_not_fit_is_refused_before_allocating():
    with pytest.raises(ValueError, match="particles = 1000000000 needs about"):
        dsmc.simulate(0.9, 0.5, 0.4, particles=10**9, tau=1.0)
