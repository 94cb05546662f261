"""The DSMC behind the engine protocol (roughgas.sim.protocol): the [dsmc] scene section, its
steps, its cost on this machine and its tables.

Cost of one run (seconds, kernels loaded):

    run + particle N + sweep S + particle_sweep N S + collision C

with S = tau / step sweeps and C = N tau / 2 collisions, fitted by relative least squares to
CALIBRATION_RUNS timed on the machine (the fastest of `repeats`, so a passing load stays out).

``ENGINE``
    The DSMC's engine, the instance roughgas.sim.registry finds.
``CALIBRATION_RUNS``
    The (particles, tau, step) of the timed runs.
``TERMS``
    The names of the cost constants, in the order of the model above.
``MIN_PARTICLES``
    The least N an accuracy target chooses, 20 000.
"""

import math
import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.optimize import nnls

from ..sim import OBSERVABLES, Engine, SimStep
from ..sim.rows import (
    CUMULANT_COLUMNS,
    HISTOGRAM,
    POINT,
    SERIES,
    STEADY_MEANS,
    cumulant_rows,
    histogram_rows,
    series_rows,
    steady_row,
)
from ..sim.threads import get_threads, set_threads
from . import backends
from .driver import simulate
from .memory import available_bytes, estimate_bytes

__all__ = ["CALIBRATION_RUNS", "ENGINE", "MIN_PARTICLES", "TERMS", "DSMCEngine", "DSMCStep"]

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
    """One DSMC run (roughgas.dsmc.simulate) per point and seed.

    The fields of roughgas.sim.SimStep, with no own inputs and no variants.

    Parameters
    ----------
    point : tuple of float
        (eps_n, eps_t, q), validated.
    seed : int
        The seed number.
    particles : int
        Number of particles N.
    tau : float
        Length of the run in collisions per particle.
    discard : float
        The transient left out of the steady means.
    step : float
        The tau per sweep.
    r0 : float
        The initial R/T.
    omega_zero : bool
        Start without spin.
    observe : tuple of str
        The steady means to compute.
    series : tuple of float
        The tau values to report.
    histogram : bool
        Whether to measure f(``|cos theta|``) at the end.
    target : tuple, default ()
        ((quantity, standard error), ...) the planner chose N and the window for.
    predicted_seconds : float, default 0.0
        Predicted in-process seconds.
    kernel_seconds : float, default 0.0
        The kernel load, paid by the first DSMC step in a process.
    budget : tuple, default ()
        The error budget per observed steady quantity.
    """

    engine: ClassVar[str] = "dsmc"
    SCHEMA: ClassVar[int] = 2


def _terms(particles, tau, step):
    s = tau / step
    return np.array([1.0, particles, s, particles * s, particles * tau / 2.0])


class DSMCEngine(Engine):
    """The DSMC behind the engine protocol: the [dsmc] scene section, its steps, cost and tables.

    Takes accuracy targets (the planner chooses N, the window and the discard); writes the
    tables ``dsmc_steady``, ``dsmc_cumulants``, ``dsmc_series`` and ``histograms``; its cost
    model is the one of the module docstring.
    """

    name = "dsmc"
    title = "DSMC"
    step_type = DSMCStep
    defaults = {"particles": 100_000, "tau": 60.0, "step": 0.5, "seeds": 1}
    limits = {"particles": (2, 10**10), "step": (1e-6, 2.0)}
    observables = OBSERVABLES
    targets = True
    min_particles = MIN_PARTICLES
    quick_particles = 100_000
    threaded = True
    tables = {
        "dsmc_steady": (*POINT, "seed", *STEADY_MEANS),
        "dsmc_cumulants": (*POINT, "seed", *CUMULANT_COLUMNS),
        "dsmc_series": (*POINT, "seed", *SERIES),
        "histograms": (*POINT, "seed", *HISTOGRAM),
    }

    def max_particles(self):
        """Return the largest N that fits in the available memory.

        Returns
        -------
        int
            At least MIN_PARTICLES; 10**10 where the memory is unknown.
        """
        have = available_bytes()
        if have is None:
            return 10**10
        per = (estimate_bytes(1_000_000) - estimate_bytes(0)) / 1e6
        return max(MIN_PARTICLES, int((0.9 * have - estimate_bytes(0)) / per))

    def backend(self):
        """Return the backend the DSMC's steps run on.

        Returns
        -------
        str
            ``"numba"`` if installed, else ``"numpy"``.
        """
        return "numba" if backends.HAVE_NUMBA else "numpy"

    def warm(self):
        """Load (or compile) the kernels: a tiny run of 64 particles."""
        simulate(0.9, 0.5, 0.4, particles=64, tau=1.0)

    def calibrate(self, threads=None, repeats=3):
        """Measure the cost constants of the module docstring on this machine.

        Times CALIBRATION_RUNS (smaller ones on the numpy backend), the fastest of `repeats`
        each, and fits the TERMS by non-negative relative least squares.

        Parameters
        ----------
        threads : int or None, default None
            The numba threads to measure with (None: the current setting, restored after).
        repeats : int, default 3
            Timings per run, >= 1.

        Returns
        -------
        dict
            ``backend`` and one constant (seconds per unit) per TERMS entry.
        """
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
        """Predict the in-process seconds of a DSMC step from the calibrated constants.

        Parameters
        ----------
        params : dict
            The constants of `calibrate`.
        step : DSMCStep
            The step.

        Returns
        -------
        float
            The seconds run + particle N + sweep S + particle_sweep N S + collision N tau / 2,
            with S = tau / step sweeps.
        """
        return float(np.array([params[k] for k in TERMS]) @ _terms(step.particles, step.tau, step.step))

    def execute(self, step):
        """Run one DSMC step and return its table rows.

        Parameters
        ----------
        step : DSMCStep
            The step.

        Returns
        -------
        dict
            ``dsmc_steady`` (one row, if the step observes steady means), ``dsmc_cumulants``
            (one row, if it observes a fourth cumulant), ``dsmc_series`` and
            ``histograms`` (if asked for), as lists of row dicts.

        Raises
        ------
        roughgas.sim.SelfCheckError
            If a run-time invariant fails.
        """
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
        if cum := cumulant_rows(step, res):
            out["dsmc_cumulants"] = cum
        if step.series:
            out["dsmc_series"] = series_rows(step, res)
        if step.histogram:
            out["histograms"] = histogram_rows(step, res)
        return out


ENGINE = DSMCEngine()
