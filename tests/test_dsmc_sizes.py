"""The same steady state at every size and engine (a fast subset of verification/dsmc_validation.py),
and error bars that hold: z-scores of repeated runs have unit variance.

Each value carries its total error: the autocorrelation standard error and the transient-bias
bound of roughgas.budget.  Sizes are odd, prime or off any block size; runs cool far below T0/N.
"""

import math

import numpy as np
import pytest

from roughgas import dsmc, theory
from roughgas.dsmc import backends as engines
from verification import dsmc_validation as dv

Z = 4.0
NUMPY = 100_003 if engines.HAVE_NUMBA else None


@pytest.mark.slow
@pytest.mark.parametrize("point", [(0.9, -0.5, 0.4), (0.9, 0.0, 0.4)])
def test_same_steady_state_at_every_size(point):
    rows = [dv.steady_run(point, n, seed=20 + i) for i, n in enumerate((2_000, 20_011, 100_003))]
    if NUMPY and point[1] == -0.5:
        # window 100: at 50 the r of this run held fewer than 10 independent samples, so steady_run
        # ran it again with 100 (50 tau of the 49x slower engine spent for nothing)
        rows.append(dv.steady_run(point, NUMPY, seed=9, backend="numpy", window=100.0))
    for k in dv.QUANTITIES:
        z = dv.consistency(rows, k)
        assert max(map(abs, z)) < Z, (k, [(r["N"], r["backend"], r[k], r[f"{k}_total"]) for r in rows], z)
    for r in rows:
        if r["backend"] == "numba":
            assert r["log10_T"] < math.log10(1e-3 / r["N"]), r  # cooled far below T0/N
        assert abs(r["cpp_over_tau"] - 1.0) < 0.01, r
        assert r["bulk_max"] < 3.0, r


@pytest.mark.slow
def test_z_scores_of_repeated_runs_have_unit_variance():
    """120 independent runs at N = 2000: the reported errors describe the scatter.  With ten
    batch means the variance of z was 2.5-4 here (reports/dsmc-validation.md)."""
    r0, seeds = float(theory.steady_state(0.9, 0.0, 0.4, method="exact").r), 120
    vals = {"r": [], "cos2": []}
    errs = {"r": [], "cos2": []}
    for s in range(seeds):
        res = dsmc.simulate(0.9, 0.0, 0.4, particles=2_000, tau=210.0, discard=60.0, seed=500 + s, r0=r0)
        for k in vals:
            vals[k].append(res.__dict__[k])
            errs[k].append(res.__dict__[f"{k}_err"])
    sigma = math.sqrt(2.0 / (seeds - 1))  # standard error of a sample variance of Gaussian z
    for k in vals:
        x, e = np.array(vals[k]), np.array(errs[k])
        var_z = ((x - x.mean()) / e).var(ddof=1)
        assert abs(var_z - 1.0) < 3.5 * sigma, (k, var_z)
        assert abs(np.sqrt(np.mean(e**2)) / x.std(ddof=1) - 1.0) < 3.5 * sigma / 2, k
