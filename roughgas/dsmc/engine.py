"""The DSMC behind the engine protocol (roughgas.sim.protocol): the [dsmc] scene section, its
steps, its cost on this machine and its tables.

Cost of one run (seconds, kernels loaded):

    run + particle N + sweep S + particle_sweep N S + collision C

with S = tau / step sweeps and C = N tau / 2 collisions, fitted by relative least squares to
CALIBRATION_RUNS timed on the machine (the fastest of `repeats`, so a passing load stays out).
"""

import math
import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.optimize import nnls

from ..sim import OBSERVABLES, Engine, SimStep
from ..sim.rows import HISTOGRAM, POINT, SERIES, STEADY_MEANS, histogram_rows, series_rows, steady_row
from ..sim.threads import get_threads, set_threads
from . import backends
from .driver import simulate
from .memory import available_bytes, estimate_bytes

# (particles, tau, step): small and large N, few and many sweeps, two steps
CALIBRATION_RUNS = [
    (2_000, 60.0, 0.5),
    (2_000, 60.0, 1.0),
    (20_000, 20.0, 0.5),
    (20_000, 60.0, 0.5),
    (200_000, 4.0, 0.5),
    (200_000, 4.0, 1.0),
    (1_000_000, 1.0, 0.5),
    (1_000_000, 2.0, 1.0),
    (1_000_000, 8.0, 0.5),  # long enough that the per-sweep and per-collision costs dominate
    (3_000_000, 3.0, 0.5),
]
TERMS = ("run", "particle", "sweep", "particle_sweep", "collision")
MIN_PARTICLES = 20_000


@dataclass(frozen=True, kw_only=True)
class DSMCStep(SimStep):
    """One DSMC run (roughgas.dsmc.simulate) per point and seed."""

    engine: ClassVar[str] = "dsmc"
    SCHEMA: ClassVar[int] = 2


def _terms(particles, tau, step):
    s = tau / step
    return np.array([1.0, particles, s, particles * s, particles * tau / 2.0])


class DSMCEngine(Engine):
    name = "dsmc"
    title = "DSMC"
    step_type = DSMCStep
    defaults = {"particles": 100_000, "tau": 60.0, "step": 0.5, "seeds": 1}
    limits = {"particles": (2, 10**10), "step": (1e-6, 2.0)}
    observables = OBSERVABLES
    targets = True
    min_particles = MIN_PARTICLES
    quick_particles = 100_000
    tables = {
        "dsmc_steady": (*POINT, "seed", *STEADY_MEANS),
        "dsmc_series": (*POINT, "seed", *SERIES),
        "histograms": (*POINT, "seed", *HISTOGRAM),
    }

    def max_particles(self):
        """The largest N that fits in the available memory."""
        have = available_bytes()
        if have is None:
            return 10**10
        per = (estimate_bytes(1_000_000) - estimate_bytes(0)) / 1e6
        return max(MIN_PARTICLES, int((0.9 * have - estimate_bytes(0)) / per))

    def backend(self):
        return "numba" if backends.HAVE_NUMBA else "numpy"

    def warm(self):
        simulate(0.9, 0.5, 0.4, particles=64, tau=1.0)

    def calibrate(self, threads=None, repeats=3):
        before = get_threads()
        if threads is not None:
            set_threads(threads)
        try:
            return self._calibrate(repeats)
        finally:
            set_threads(before)

    def _calibrate(self, repeats):
        numpy_only = self.backend() == "numpy"
        self.warm()
        rows, times = [], []
        for n, tau, step in CALIBRATION_RUNS:
            if numpy_only:
                n, tau = min(n, 50_000), min(tau, 4.0)
            best = math.inf
            for _ in range(repeats):
                t0 = time.perf_counter()
                simulate(0.9, 0.5, 0.4, particles=n, tau=tau, step=step, seed=1)
                best = min(best, time.perf_counter() - t0)
            times.append(best)
            rows.append(_terms(n, tau, step))
        a, t = np.array(rows), np.array(times)
        coef, _ = nnls(a / t[:, None], np.ones(len(t)))  # relative least squares
        return {"backend": self.backend(), **dict(zip(TERMS, map(float, coef)))}

    def seconds(self, params, step):
        return float(np.array([params[k] for k in TERMS]) @ _terms(step.particles, step.tau, step.step))

    def execute(self, step):
        res = simulate(
            *step.point,
            **step.run_args(),
            observe=step.observe or ("r",),
            series=bool(step.series),
            histogram=step.histogram,
        )
        out = {}
        if step.observe:
            out["dsmc_steady"] = [steady_row(step, res)]
        if step.series:
            out["dsmc_series"] = series_rows(step, res)
        if step.histogram:
            out["histograms"] = histogram_rows(step, res)
        return out


ENGINE = DSMCEngine()
