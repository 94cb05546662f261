"""Homogeneous DSMC of rough inelastic spheres (molecular chaos, no positions).

Collision rule: eqs. (1)-(4), (def_delta).  Units m = a = 1, I = q.  Time is the paper's
tau = omega_E t, the expected number of collisions per particle (omega_E = 16 (pi T/m)^(1/2)
n a^2 g2 is the Enskog collision frequency): a sweep of fixed physical dt advances tau by
omega_E dt, integrated with sqrt(T) at the start and the end of the sweep.
Velocities are rescaled to T = 1 every sweep (log scale kept, total momentum reset to zero), so
long runs never underflow.  Observables are computed only when asked for.  The invariants of
checks.py are tested every sweep; a run that breaks one raises SelfCheckError.
"""

import math
import time
from dataclasses import dataclass

import numpy as np

from .. import parameters, statistics
from ..progress import bar as progress_bar
from ..sim import CUMULANTS, OBSERVABLES, Gas, SimResult, initial_state
from ..sim.histograms import Snapshots, snapshot_every
from . import checks
from .backends import candidate_rate, make_engine
from .memory import check_memory

__all__ = ["DSMCResult", "simulate"]


@dataclass(kw_only=True)
class DSMCResult(SimResult):
    """The result of a DSMC run: the keys of every simulator plus the DSMC's own.

    The shared keys are those of roughgas.sim.SimResult (samples = sweeps in the window,
    step = tau per sweep); the DSMC adds the sweep count and the diagnostics of its run-time
    checks (roughgas.dsmc.checks).  Means and standard errors are over tau in [discard, tau],
    tau = omega_E t of eq. (12).

    Parameters
    ----------
    eps_n : float
        Normal coefficient of restitution, in [0, 1].
    eps_t : float
        Tangential coefficient of restitution, in [-1, 1].
    q : float
        Reduced moment of inertia, q > 0.
    particles : int
        Number of particles N.
    seed : int
        The seed of the run's random stream.
    tau : float
        The final tau reached (>= the requested one: the last sweep may overshoot).
    discard : float
        The transient left out of the means, in collisions per particle.
    step : float
        The tau per sweep (two sampling instants are one sweep apart).
    r : float or None
        The steady mean of r = R/T; None if not observed.
    r_err : float or None
        Its standard error; None if not observed or fewer than 4 samples.
    cos2 : float or None
        The steady mean of ``<cos^2 theta>``, eq. (4); None if not observed.
    cos2_err : float or None
        Its standard error; None if not observed or fewer than 4 samples.
    collisions : int
        Collisions over the whole run.
    collisions_per_particle : float
        2 collisions / N: equals tau within the clock check.
    samples : int
        Sweeps in the window [discard, tau].
    log_T : float
        The logarithm ln T(tau)/T(0) (the velocities are rescaled to T = 1 every sweep).
    wall_s : float
        Wall seconds of the run.
    backend : str
        ``"numba"`` or ``"numpy"``.
    errors : dict, default {}
        Per observable: ``tau_int_samples``, ``effective_samples``, ``reliable``, ``method``
        (roughgas.statistics.MeanError.info).
    cumulants : dict or None, default None
        ``a20``, ``a02``, ``a11``, ``cw2`` and their ``*_err`` when observed.
    series : dict or None, default None
        Arrays ``tau``, ``T``, ``R`` (relative to T(0)), ``r``, ``cos2``, ``bulk`` and the
        observed cumulants, one value per sweep from tau = 0.
    histograms : dict or None, default None
        The f(``|cos theta|``) of the speed classes averaged over the window's snapshots, about
        one per collision per particle, with per-bin errors (roughgas.sim.histograms.Snapshots).
    sweeps : int
        Sweeps (mixing plus collisions in every cell) of the run.
    truncated_pairs : int
        Candidate pairs whose acceptance exceeded 1 (a speed grew past the cell's majorant).
    cells : int
        Collision cells.
    bulk_ratio_max : float
        The largest chi2/dof over the sweeps of the cells' centre-of-mass motion (about 1 in
        a well-mixed gas).
    clock_drift : float
        ``|collisions per particle / tau - 1|`` at the end.

    See Also
    --------
    simulate : The run that returns it.
    """

    sweeps: int
    truncated_pairs: int  # candidates whose acceptance exceeded 1 (speed grew past the majorant)
    cells: int  # collision cells
    bulk_ratio_max: float  # max over sweeps of chi2/dof of the cells' centre-of-mass motion
    clock_drift: float  # |collisions per particle / tau - 1| at the end


class _Moments:
    """T, R, r, cos2, the cumulants and the bulk chi2 from the engine's per-cell moments.

    With c = v/sqrt(2T/m), w = omega/sqrt(2R/I) (Santos et al. 2011): a20 = (4/15)<c^4> - 1,
    a02 = (4/15)<w^4> - 1, a11 = (4/9)<c^2 w^2> - 1, and cw2 = <(c.w)^2> (3/4 without correlation).
    """

    def __init__(self, cell_mom, bounds, n, q):
        mom = cell_mom.sum(axis=0)
        self.momentum = mom[:3]
        self.T = mom[3] / (3 * n)
        self.R = q * mom[4] / (3 * n)
        self.cos2 = mom[5] / mom[6] if mom[6] > 0 else 1.0 / 3.0
        self.chi2, self.dof = checks.bulk_chi2(cell_mom, bounds, self.T)
        v2, w2 = mom[3] / n, mom[4] / n  # <v^2> = 3T, <omega^2> = 3R/I
        den = v2 * w2 if v2 > 0 and w2 > 0 else math.nan
        self.cumulants = {
            "a20": 0.6 * (mom[7] / n) / v2**2 - 1.0 if v2 > 0 else math.nan,
            "a02": 0.6 * (mom[8] / n) / w2**2 - 1.0 if w2 > 0 else math.nan,
            "a11": (mom[9] / n) / den - 1.0,
            "cw2": 2.25 * (mom[10] / n) / den,
        }

    def value(self, name):
        return self.R / self.T if name == "r" else self.cos2 if name == "cos2" else self.cumulants[name]


def _histograms(snaps, eng):
    """The window's averaged f(|cos theta|); the final state alone if no snapshot fell in it."""
    if snaps is None:
        return None
    if not snaps.densities["all"]:
        snaps.add(eng.v, eng.w)
    return snaps.result()


def simulate(
    eps_n,
    eps_t,
    q,
    *,
    particles,
    tau,
    discard=0.0,
    seed=0,
    r0=1.0,
    omega_zero=False,
    observe=("r", "cos2"),
    series=False,
    histogram=False,
    samplers=(),
    step=0.5,
    backend="auto",
    progress=None,
):
    """Run the homogeneous DSMC to tau and average over [discard, tau].

    Direct simulation Monte Carlo of the Boltzmann equation of rough inelastic spheres under
    molecular chaos (Sec. IV of the paper, sec:simulations): Bird's no-time-counter collisions
    in random cells with the collision rule of eqs. (1)-(3), (def_delta), (def_etaeta) and
    normals drawn from the collision kernel of eq. (6).  Time is tau = omega_E t, the expected
    collisions per particle (eq. (12)); T and R are the temperatures of eq. (5), r = R/T and
    cos2 the ``<cos^2 theta>`` of eq. (4).  With eps_t = 1 and no spin observable the
    rotational update is skipped.  Standard errors come from the autocorrelation of the
    sampled series (roughgas.statistics.mean_error).  The run is reproducible bit for bit for
    a given seed and backend, whatever the thread count.

    Parameters
    ----------
    eps_n : float
        Normal coefficient of restitution, in [0, 1].
    eps_t : float
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough).
    q : float
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
    particles : int
        Number of particles N, an integer >= 2 that fits in memory.
    tau : float
        Length of the run in collisions per particle, finite and > 0.
    discard : float, default 0.0
        The transient left out of the steady means, in [0, tau).
    seed : int, default 0
        Seed of the random streams.
    r0 : float, default 1.0
        The initial R/T, finite and >= 0 (the start is Maxwellian and uncorrelated).
    omega_zero : bool, default False
        Start without spin (also with r0 = 0).
    observe : tuple of str, default ("r", "cos2")
        The steady means to compute, from roughgas.sim.OBSERVABLES: ``"r"``, ``"cos2"`` and
        the cumulants ``"a20"``, ``"a02"``, ``"a11"``, ``"cw2"``.
    series : bool, default False
        Record tau, T, R, r, cos2, the bulk ratio (and the observed cumulants) every sweep.
    histogram : bool, default False
        Measure f(``|cos theta|``) of the speed classes (eq. (angular_dist)), averaged over
        the window's snapshots (about one per collision per particle, at most 200).
    samplers : tuple, default ()
        Objects with a method ``add(v, w)``, called with the velocities and spins (arrays of
        shape (N, 3), in units where T = 1 at that instant; read, do not keep or modify) at
        the same snapshots: a measurement of the state beyond the built-in observables.
    step : float, default 0.5
        The tau per sweep (collisions per particle between two mixings of the cells), in
        (0, 2]; halve it to measure the step bias.
    backend : {"auto", "numba", "numpy"}, default "auto"
        The sweep engine: numba if installed (``"auto"``), else the numpy fallback.
    progress : bool or None, default None
        Show a progress bar on stderr (None: only on a terminal).

    Returns
    -------
    DSMCResult
        The means, standard errors, diagnostics and, if asked for, the series and histograms.

    Raises
    ------
    ValueError
        Naming the parameter: eps_n, eps_t or q out of range, particles, tau, discard, step,
        r0 or observe invalid, backend unknown or ``"numba"`` without numba, or particles
        too many for the available memory.
    roughgas.sim.SelfCheckError
        If a run-time invariant fails (the bulk flow or the clock check of
        roughgas.dsmc.checks, or a frozen gas); ``python -m roughgas dsmc`` exits with
        status 3.

    See Also
    --------
    roughgas.theory.steady_state : The theory it checks.

    Examples
    --------
    >>> from roughgas import theory
    >>> from roughgas.dsmc import simulate
    >>> res = simulate(0.9, 0.0, 0.4, particles=2000, tau=40, discard=20, seed=1)
    >>> res.particles, res.tau >= 40, res.samples > 20
    (2000, True, True)
    >>> ss = theory.steady_state(0.9, 0.0, 0.4)
    >>> bool(abs(res.r / ss.r - 1) < 0.1), bool(res.cos2 < 1 / 3)
    (True, True)
    """
    gas = Gas.of(eps_n, eps_t, q)  # ValueError naming the parameter
    q = gas.q
    parameters.check_run(particles, tau, discard, step, r0, observe, OBSERVABLES, step_max=2.0)
    check_memory(particles, histogram=histogram)
    spin_needed = (
        not gas.smooth or bool({"R", "r", "cos2"} & set(observe)) or series or histogram or bool(samplers)
    )
    rng = np.random.default_rng(seed)
    v, w = initial_state(rng, particles, q, r0, omega_zero or r0 == 0.0)
    eng = make_engine(backend, v, w, int(rng.integers(2**62)), gas, spin_needed)
    cumulants = [k for k in CUMULANTS if k in observe]
    level = 2 if cumulants else 1 if ("cos2" in observe or series) else 0
    steady = [k for k in ("r", "cos2", *CUMULANTS) if k in observe]
    t0 = time.perf_counter()
    n = float(particles)
    m = _Moments(eng.measure(level), eng.bounds, n, q)
    log_T, t, sweeps, collisions, truncated, bulk_max = 0.0, 0.0, 0, 0, 0, 0.0
    samples = {k: [] for k in steady}
    snaps = Snapshots() if histogram else None
    watchers = [*samplers, *([snaps] if snaps is not None else [])]
    every, next_snap = snapshot_every(tau - discard), discard
    rec = {k: [] for k in ("tau", "T", "R", "r", "cos2", "bulk", *cumulants)} if series else None

    def record(t, log_T, bulk):
        scale = math.exp(log_T)
        vals = (t, scale * m.T, scale * m.R, m.R / m.T, m.cos2, bulk, *(m.cumulants[k] for k in cumulants))
        for k, val in zip(rec, vals):
            rec[k].append(val)

    if series:
        record(t, 0.0, 0.0)
        rec["T"][0] = 1.0
    bar = progress_bar(total=tau, enabled=progress, unit="tau", desc="dsmc")
    while t < tau:
        sv = 1.0 / math.sqrt(m.T)
        shift = m.momentum / n
        T_start = (m.T - float(shift @ shift) / 3.0) * sv * sv  # after the rescale: ~1
        hits, trunc, cell_mom = eng.sweep(shift, sv, sv, candidate_rate(step, T_start), level)
        log_T += math.log(m.T)  # T_phys = exp(log_T) T_sim, T_sim = 1 after the rescale
        m = _Moments(cell_mom, eng.bounds, n, q)
        if m.T == 0.0:
            raise checks.SelfCheckError("all velocities vanished: the gas has frozen")
        dt = step * (1.0 + math.sqrt(m.T / T_start)) / 2.0  # omega_E ~ sqrt(T), trapezoid
        t += dt
        sweeps += 1
        collisions += hits
        truncated += trunc
        checks.check_bulk(m.chi2, m.dof, 1.0 - m.T / T_start, eng.blocks, t)
        checks.check_clock(collisions, particles, t)
        bulk = m.chi2 / m.dof if m.dof else 0.0
        bulk_max = max(bulk_max, bulk)
        if series:
            record(t, log_T, bulk)
        if t >= discard:
            for k in steady:
                samples[k].append(m.value(k))
            if watchers and t >= next_snap:
                for x in watchers:
                    x.add(eng.v, eng.w)
                next_snap += every
        bar.update(dt)
    bar.close()
    wall = time.perf_counter() - t0
    stats = {k: statistics.mean_error(samples[k]) for k in steady}
    return DSMCResult(
        eps_n=gas.eps_n,
        eps_t=gas.eps_t,
        q=q,
        particles=particles,
        seed=seed,
        tau=t,
        discard=discard,
        r=stats["r"].mean if "r" in stats else None,
        r_err=stats["r"].stderr if "r" in stats else None,
        cos2=stats["cos2"].mean if "cos2" in stats else None,
        cos2_err=stats["cos2"].stderr if "cos2" in stats else None,
        collisions=collisions,
        collisions_per_particle=2.0 * collisions / n,
        sweeps=sweeps,
        wall_s=wall,
        backend=eng.name,
        step=step,
        truncated_pairs=truncated,
        samples=len(next(iter(samples.values()), [])),
        log_T=log_T + math.log(m.T),
        cells=len(eng.bounds) - 1,
        bulk_ratio_max=bulk_max,
        clock_drift=checks.clock_drift(collisions, particles, t)[0],
        errors={k: s.info() for k, s in stats.items()},
        cumulants={
            **{k: stats[k].mean for k in cumulants},
            **{f"{k}_err": stats[k].stderr for k in cumulants},
        }
        if cumulants
        else None,
        series={k: np.asarray(val) for k, val in rec.items()} if series else None,
        histograms=_histograms(snaps, eng),
    )
