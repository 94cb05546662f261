"""Every particle can reach every cell, at every N: the invariants that catch an isolated sub-gas.

Sizes are awkward on purpose: tiny, odd, prime, just off multiples of the cell (2048) and of the
half and eighth cell, and sizes where N mod 2048 < 1024 (the last cell of the old mixing never
exchanged particles).  Both engines are held to the same rule.
"""

import math

import numpy as np
import pytest

from roughgas import dsmc, theory
from roughgas.dsmc import backends as engines
from roughgas.dsmc import checks
from roughgas.sim import Gas, initial_state

BACKENDS = ["numba", "numpy"] if engines.HAVE_NUMBA else ["numpy"]
SIZES = [2, 3, 7, 255, 1023, 2047, 2048, 2049, 3071, 4095, 4097, 10007, 7 * 2048 - 1, 7 * 2048 + 1, 250001]


def _tagged_engine(backend, n):
    v = np.zeros((n, 3))
    v[:, 0] = np.arange(n)  # the particle's id rides in v_x: mixing with shift 0, scale 1 copies it
    return engines.make_engine(backend, v, np.zeros((n, 3)), 1, Gas.of(0.9, 0.5, 0.4), True)


def _cell_of_rows(bounds, n):
    return np.searchsorted(bounds, np.arange(n), side="right") - 1


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("n", SIZES)
def test_tagged_particles_reach_every_cell(backend, n):
    eng = _tagged_engine(backend, n)
    ncell = len(eng.bounds) - 1
    group = _cell_of_rows(eng.bounds, n)  # the cell each particle starts in
    visited = np.zeros((ncell, ncell), bool)  # [start cell, cell reached]
    sweeps = max(8, math.ceil(40 * ncell**2 / n))  # >= 40 expected visits per (start, cell) pair
    for _ in range(sweeps):
        eng.mix(np.zeros(3), 1.0, 1.0)
        ids = eng.v[:, 0].astype(np.int64)
        assert np.array_equal(np.sort(ids), np.arange(n)), "mixing lost or duplicated a particle"
        visited[group[ids], _cell_of_rows(eng.bounds, n)] = True
    assert visited.all(), f"{np.count_nonzero(~visited)} (start cell, cell) pairs never met"
    sizes = np.diff(eng.bounds)
    assert sizes.sum() == n and sizes.min() >= 1 and sizes.max() <= max(2 * n // ncell + 1, 2)


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("n", [2049, 10007, 250001])
def test_cell_flow_stays_statistical_and_clock_counts_collisions(backend, n):
    """Cool far below T0/N: the cells' centre-of-mass energy stays at its statistical size (chi2/dof
    near x*, never growing relative to T) and collisions per particle equal tau within 1 %."""
    if backend == "numpy" and n > 2049:
        pytest.skip("the numpy engine (49x slower) is checked at N = 2049, the numba one at every N")
    point = (0.7, 0.5, 0.4)
    tau = math.log(1e3 * n) / 0.2 + 5  # d ln T / d tau ~ -0.2 here
    res = dsmc.simulate(*point, particles=n, tau=tau, seed=n % 97, series=True, backend=backend, r0=3.5)
    assert res.log_T < math.log(1e-3 / n)
    bulk = res.series["bulk"][1:]
    third = len(bulk) // 3
    expected = checks.bulk_ratio_expected(0.1, engines.make_engine(backend, *_dummy(), True).blocks)
    assert 0.85 < np.median(bulk) < 1.25 * expected, (np.median(bulk), expected)
    assert np.mean(bulk[-third:]) < 1.15 * np.mean(bulk[:third]) + 0.05
    assert abs(res.collisions_per_particle / res.tau - 1.0) < 0.01


def _dummy():
    v, w = initial_state(np.random.default_rng(0), 8, 0.4)
    return v, w, 1, Gas.of(0.9, 0.5, 0.4)


class _FrozenTail(engines.NumpyEngine):
    """The old bug, on purpose: the last cell's rows never leave their cell."""

    def mix(self, shift, sv, sw):
        lo = self.bounds[-2]
        perm = np.concatenate([self._rng.permutation(lo), np.arange(lo, self.v.shape[0])])
        self.v = (self.v[perm] - shift) * sv
        self.w = self.w[perm] * sw


def test_self_check_stops_an_isolated_sub_gas(monkeypatch):
    monkeypatch.setattr(dsmc.driver, "make_engine", lambda backend, *a: _FrozenTail(*a))
    with pytest.raises(dsmc.SelfCheckError, match="bulk flow"):
        dsmc.simulate(0.7, 0.5, 0.4, particles=4 * 512 + 100, tau=120, seed=1, r0=3.5)


def test_clock_check_names_the_cause():
    with pytest.raises(checks.SelfCheckError, match="clock check"):
        checks.check_clock(collisions=10**6, particles=40_000, tau=40.0)  # 50 per particle at tau 40
    checks.check_clock(collisions=10**6, particles=40_000, tau=50.2)


@pytest.mark.slow
def test_issue_command_gives_the_converged_r():
    """The issue's reproduction (N = 4e5, tau = 160): before the fix r = 0.33, now r ~ 3.53."""
    res = dsmc.simulate(0.7, 0.5, 0.4, particles=400_000, tau=160, discard=60, seed=11)
    assert abs(res.collisions_per_particle / res.tau - 1) < 0.005
    other = dsmc.simulate(0.7, 0.5, 0.4, particles=100_001, tau=160, discard=60, seed=12)
    assert abs(res.r - other.r) < 4 * math.hypot(res.r_err, other.r_err)
    ref = float(theory.steady_state(0.7, 0.5, 0.4, method="exact").r)
    assert 0.9 * ref < res.r < ref  # the theory overestimates r_inf by a few per cent here
