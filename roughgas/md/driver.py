"""Event-driven MD of rough inelastic hard spheres in a periodic cube: simulate().

Time is the paper's tau counted, not integrated: tau = 2 (collisions) / N, so transients
compare with theory.evolve and the DSMC directly.  The physical time t (unit a (m/T0)^(1/2))
and the Enskog clock tau_E = int omega_E dt are reported beside it.  Every `step` in tau the
loop returns to Python, closes the interval into a snapshot, checks the invariants (checks.py),
hands the snapshot to the run's observables (plugins.py, sampling.py) and, for a dissipative gas,
rescales all velocities to T = 1 (keeping ln T; no event is recomputed, see dynamics.rebase).
"""

import math
import time

import numpy as np

from .. import parameters
from ..progress import bar as progress_bar
from ..sim import OBSERVABLES as SHARED_OBSERVABLES
from ..sim import Gas, initial_state
from . import checks, events, initial, observables, plugins
from .cells import events_per_collision
from .dynamics import rebase
from .result import MDResult
from .sampling import Observers
from .state import (
    A_CONTACT,
    A_GN,
    A_INT_SQT,
    A_INT_T,
    A_NOW,
    A_OVERLAP,
    A_SQT,
    A_TCHANGE,
    A_V12,
    A_VIRIAL,
    I_KEEP,
    I_NC,
    P_BOX,
    P_ELL,
    P_TC,
    SIGMA,
    T_COLL,
    T_CROSS,
    T_EVENTS,
    T_INT_COLL,
    T_INVALID,
    T_TC,
    velocities,
)

OBSERVABLES = tuple(plugins.REGISTRY)
SPATIAL = tuple(k for k in OBSERVABLES if k not in SHARED_OBSERVABLES)  # what only the MD shows
CAP_PER_COLLISION = 200.0  # event cap of an interval, times its expected events per collision
SUMS = {"virial": A_VIRIAL, "gn": A_GN, "v12": A_V12}  # kernel sums of an interval (state.KEEP_*)


def _check_inputs(particles, tau, discard, step, r0, observe, melt):
    parameters.check_run(particles, tau, discard, step, r0, observe, tuple(plugins.REGISTRY), step_max=10.0)
    if melt is not None and not (math.isfinite(melt) and melt >= 0):
        raise ValueError(f"melt must be finite and >= 0 (collisions per particle); got {melt!r}")


class _Run:
    """The running simulation: the State plus the clocks and per-interval bookkeeping."""

    def __init__(self, s, packing, q, conservative, rng):
        self.s, self.packing, self.q, self.conservative, self.rng = s, packing, q, conservative, rng
        self.n = s.p.shape[0]
        self.box = float(s.prm[P_BOX])
        self.density = self.n / self.box**3
        self.g_cs = observables.g_carnahan_starling(packing)
        self.log_T = 0.0
        self.time = 0.0  # physical time, unit a (m/T0)^(1/2)
        self.tau_E = 0.0  # Enskog clock with the Carnahan-Starling g2
        self.intervals = 0
        self.energy0 = self.energy()
        x = events_per_collision(s.prm[P_ELL], self.density, self.g_cs)
        self.cap_per_collision = CAP_PER_COLLISION * (3.0 + x)

    def energy(self):
        v, w = velocities(self.s), self.s.w
        return float(np.sum(v * v) + self.q * np.sum(w * w))

    def moments(self):
        return observables.moments(velocities(self.s), self.s.w, self.q)

    def advance(self, collisions):
        status = events.run(self.s, collisions, int(self.cap_per_collision * collisions) + 10**5)
        checks.check_status(status, self.tau())

    def tau(self):
        return 2.0 * self.s.tally[T_COLL] / self.n

    def close_interval(self):
        """The interval's kernel sums (then reset), with the clocks advanced to now."""
        acc, tally = self.s.acc, self.s.tally
        now = acc[A_NOW]
        acc[A_INT_SQT] += acc[A_SQT] * (now - acc[A_TCHANGE])
        acc[A_INT_T] += acc[A_SQT] ** 2 * (now - acc[A_TCHANGE])
        acc[A_TCHANGE] = now
        sums = {"collisions": int(tally[T_INT_COLL]), "int_sqt": acc[A_INT_SQT], "int_t": acc[A_INT_T]}
        sums.update({k: acc[a] for k, a in SUMS.items()})
        self.time += now * math.exp(-0.5 * self.log_T)
        self.tau_E += observables.enskog_frequency(self.density, self.g_cs) * acc[A_INT_SQT]
        for k in (A_INT_SQT, A_INT_T, *SUMS.values()):
            acc[k] = 0.0
        tally[T_INT_COLL] = 0
        self.intervals += 1
        return {k: float(v) for k, v in sums.items()}

    def check(self, T):
        s, tau = self.s, self.tau()
        checks.check_overlap(s.acc[A_OVERLAP], tau)
        if s.tally[T_TC] >= 100:
            checks.check_collapse(int(s.tally[T_TC]), int(s.tally[T_COLL]), tau)
        if self.conservative:
            checks.check_energy(self.energy(), self.energy0, tau)
        checks.check_momentum(velocities(s).sum(axis=0), self.n, T, tau)

    def final_overlap(self):
        """The closing full pair scan: sigma - the smallest pair distance, checked."""
        overlap = SIGMA - plugins.pair_scan(self)[3]
        checks.check_overlap(overlap, self.tau())
        return overlap

    def rescale(self, T):
        """A dissipative gas: zero momentum and T -> 1 (ln T kept), as in the DSMC.  A conservative
        one: only the time origin moves, so its energy and momentum stay checkable to round-off."""
        s = self.s
        shift = np.zeros(3)
        scale = 1.0
        if not self.conservative:
            shift = velocities(s).mean(axis=0)
            self.log_T += math.log(T)
            scale = 1.0 / math.sqrt(T)
        rebase(s.p, s.w, s.ev, s.ints, s.tk, s.acc, s.prm, scale, shift)
        initial.renumber(s)


_warm = False


def warm():
    """Load (or compile) every kernel once on a tiny gas, outside any timed region."""
    global _warm
    if not _warm:
        _warm = True
        simulate(0.9, 0.5, 0.4, particles=64, packing=0.05, tau=1.0, observe=OBSERVABLES, melt=1.0)


def _prepare(gas, particles, packing, seed, r0, omega_zero, melt, cell):
    """Build, melt and start the gas; returns (_Run, melt collisions per particle, melt seconds)."""
    warm()
    rng = np.random.default_rng(seed)
    q = gas.q
    s = initial.build(rng, particles, packing, gas, not gas.smooth, cell)
    melt = initial.default_melt(packing) if melt is None else melt
    t0 = time.perf_counter()
    v_melt, _ = initial_state(rng, particles, q)
    status, melted = initial.melt(s, v_melt, melt, 1e3)
    checks.check_status(status, 0.0)
    v, w = initial_state(rng, particles, q, r0, omega_zero or r0 == 0.0)
    initial.set_velocities(s, v, w)
    run = _Run(s, packing, q, gas.conservative, rng)
    return run, 2.0 * melted / particles, time.perf_counter() - t0


def _loop(run, obs, tau, discard, step, progress):
    """Sample every `step` in tau up to tau; returns the wall time of the loop."""
    t0 = time.perf_counter()
    bar = progress_bar(total=tau, enabled=progress, unit="tau", desc="md")
    obs.start(obs.snapshot(run, run.moments()))
    target, t_prev = 0.0, 0.0
    while run.tau() < tau:
        target += step * run.n / 2.0
        run.advance(max(int(round(target)), int(run.s.tally[T_COLL]) + 1))
        t = run.tau()
        sums = run.close_interval()
        snap = obs.snapshot(run, run.moments(), sums, steady=t >= discard)
        run.check(snap.moments["T"])
        obs.sample(snap)
        run.rescale(snap.moments["T"])
        bar.update(t - t_prev)
        t_prev = t
    bar.close()
    return time.perf_counter() - t0


def simulate(
    eps_n,
    eps_t,
    q,
    *,
    particles,
    packing,
    tau,
    discard=0.0,
    seed=0,
    r0=1.0,
    omega_zero=False,
    observe=("r", "cos2"),
    series=False,
    histogram=False,
    step=0.5,
    melt=None,
    cell=None,
    progress=None,
):
    """Run the event-driven MD to tau and average over [discard, tau].

    N rough inelastic hard spheres in a periodic cube collide by eqs. (1)-(4) with delta of eq.
    (def_delta) (roughgas.collision.collide_pair, the kernel the DSMC shares). Time is the paper's
    tau, counted as 2 collisions / N, so transients compare with theory.evolve and the DSMC.

    Parameters
    ----------
    eps_n : float
        Normal coefficient of restitution, in [0, 1].
    eps_t : float
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough).
    q : float
        Reduced moment of inertia, I = q m a^2, q > 0.
    particles : int
        Number of particles N >= 2.
    packing : float
        Volume fraction N (4 pi/3) a^3 / V, in (0, 0.45]; the box is at least 3 diameters wide.
    tau : float
        Final time, collisions per particle, > 0.
    discard : float, default 0.0
        Transient left out of the means, in [0, tau).
    seed : int, default 0
        Seed of the run's random stream (one seed gives the same run).
    r0 : float, default 1.0
        Initial R/T, >= 0.
    omega_zero : bool, default False
        Start with omega = 0 (r0 = 0).
    observe : tuple of str, default ("r", "cos2")
        Steady means to compute: the shared ones ('T', 'R', 'r', 'cos2', 'a20', 'a02', 'a11',
        'cw2') and the MD's own: 'pressure' (collisional virial, p/(nT)), 'g_contact' (g(r) at
        contact, with a full overlap scan), 'density' and 'vortex' (smallest-k modes, coarse-box
        bulk flow), 'chaos' (colliding pairs against molecular chaos).
    series : bool, default False
        Record the series every `step` in tau.
    histogram : bool, default False
        The f(``|cos theta|``) of the speed classes at the end.
    step : float, default 0.5
        Tau between two sampling steps, in (0, 10].
    melt : float or None, default None
        Collisions per particle of the elastic melt of the start structure (None:
        initial.default_melt, 1 + 50 packing).
    cell : float or None, default None
        Smallest cell side in units of a (None: the cost model of cells.py).
    progress : bool or None, default None
        A tqdm bar on stderr (None: on a terminal).

    Returns
    -------
    MDResult
        The means, their errors and the run's diagnostics.

    Raises
    ------
    ValueError
        For bad input, naming the parameter and its range, or without numba.
    MDSelfCheckError
        When a run-time invariant (overlap, collapse, conservation, clock) fails.
    """
    gas = Gas.of(eps_n, eps_t, q)  # ValueError naming the parameter
    _check_inputs(particles, tau, discard, step, r0, observe, melt)
    initial.check_packing(packing, particles)
    run, melted, melt_s = _prepare(gas, particles, packing, seed, r0, omega_zero, melt, cell)
    obs = Observers(plugins.build(observe, series=series, histogram=histogram), series)
    run.s.iprm[I_KEEP] = obs.keeps  # the kernel keeps only the sums some plugin reads
    wall = _loop(run, obs, tau, discard, step, progress)
    own = _fields(run, gas, seed=seed, discard=discard, step=step, wall=wall, melt=melted, melt_s=melt_s)
    return MDResult(**own, **obs.closings(run))


def _fields(run, gas, *, seed, discard, step, wall, melt, melt_s):
    """The result fields of the run itself (the observables' come from their plugins)."""
    s, n = run.s, run.n
    coll, events_ = int(s.tally[T_COLL]), int(s.tally[T_EVENTS])
    return dict(
        eps_n=gas.eps_n,
        eps_t=gas.eps_t,
        q=run.q,
        particles=n,
        seed=seed,
        tau=run.tau(),
        discard=discard,
        step=step,
        collisions=coll,
        collisions_per_particle=2.0 * coll / n,
        log_T=run.log_T,
        wall_s=wall,
        backend="numba",
        intervals=run.intervals,
        cell_list=int(s.iprm[I_NC]) ** 3,
        packing=run.packing,
        box=run.box,
        cell_side=float(s.prm[P_ELL]),
        events=events_,
        events_per_s=events_ / wall if wall > 0 else math.nan,
        events_per_collision=events_ / coll if coll else math.nan,
        crossings=int(s.tally[T_CROSS]),
        invalid_events=int(s.tally[T_INVALID]),
        max_overlap=max(float(s.acc[A_OVERLAP]), run.final_overlap()),
        contact_error=float(s.acc[A_CONTACT]),
        tc_collisions=int(s.tally[T_TC]),
        t_c=float(s.prm[P_TC]),
        melt=melt,
        melt_s=melt_s,
        g_cs=run.g_cs,
        omega_E_cs=observables.enskog_frequency(run.density, run.g_cs),
        time=run.time if math.isfinite(run.time) else None,
        log_time=math.log(run.time) if run.time > 0 else -math.inf,
        tau_E=run.tau_E,
        energy_drift=abs(run.energy() / run.energy0 - 1.0) if run.conservative else None,
    )
