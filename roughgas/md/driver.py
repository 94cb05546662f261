"""Event-driven MD of rough inelastic hard spheres in a periodic cube: simulate() and MDResult.

Time is the paper's tau counted, not integrated: tau = 2 (collisions) / N, so transients
compare with theory.evolve and the DSMC directly.  The physical time t (unit a (m/T0)^(1/2))
and the Enskog clock tau_E = int omega_E dt are reported beside it.  Every `step` in tau the
loop returns to Python, which samples the observables asked for, checks the invariants
(checks.py) and, for a dissipative gas, rescales all velocities to T = 1 (keeping ln T; no event
is recomputed, see dynamics.rebase).
"""

import math
import time

import numpy as np

from .. import parameters
from ..sim import OBSERVABLES as SHARED_OBSERVABLES
from ..sim import Gas, histograms, initial_state
from ..progress import bar as progress_bar
from . import checks, initial, observables
from .cells import events_per_collision
from .result import Window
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
    positions,
    velocities,
)

SPATIAL = ("pressure", "g_contact", "density", "vortex", "chaos")
OBSERVABLES = SHARED_OBSERVABLES + SPATIAL
CUMULANTS = ("a20", "a02", "a11", "cw2")
CAP_PER_COLLISION = 200.0  # event cap of an interval, times its expected events per collision
CHAOS_PAIRS = 100_000  # random pairs of the molecular-chaos reference


def _check_inputs(particles, tau, discard, step, r0, observe, melt):
    parameters.check_run(particles, tau, discard, step, r0, observe, OBSERVABLES, step_max=10.0)
    if melt is not None and not (math.isfinite(melt) and melt >= 0):
        raise ValueError(f"melt must be finite and >= 0 (collisions per particle); got {melt!r}")


def _need_numba():
    try:
        import numba  # noqa: F401
    except ImportError:
        raise ValueError("the MD needs numba: pip install 'roughgas[fast]'") from None


class _Run:
    """The running simulation: the State plus the clocks and per-interval bookkeeping."""

    def __init__(self, s, packing, q, conservative, rng, chaos):
        self.s, self.packing, self.q, self.conservative, self.rng = s, packing, q, conservative, rng
        self.chaos = chaos
        self.n = s.p.shape[0]
        self.density = self.n / s.prm[P_BOX] ** 3
        self.g_cs = observables.g_carnahan_starling(packing)
        self.log_T = 0.0
        self.time = 0.0  # physical time, unit a (m/T0)^(1/2)
        self.tau_E = 0.0  # Enskog clock with the Carnahan-Starling g2
        self.energy0 = self.energy()
        if chaos:
            self.chaos_ref = observables.chaos_reference(rng, velocities(s), min(CHAOS_PAIRS, self.n))
        x = events_per_collision(s.prm[P_ELL], self.density, self.g_cs)
        self.cap_per_collision = CAP_PER_COLLISION * (3.0 + x)

    def energy(self):
        v, w = velocities(self.s), self.s.w
        return float(np.sum(v * v) + self.q * np.sum(w * w))

    def advance(self, collisions):
        from . import events

        status = events.run(self.s, collisions, int(self.cap_per_collision * collisions) + 10**5)
        checks.check_status(status, self.tau())

    def tau(self):
        return 2.0 * self.s.tally[T_COLL] / self.n

    def close_interval(self):
        """Per-interval estimates (collision rate, pressure, chaos); advances the clocks."""
        acc, s = self.s.acc, self.s
        now = acc[A_NOW]
        acc[A_INT_SQT] += acc[A_SQT] * (now - acc[A_TCHANGE])
        acc[A_INT_T] += acc[A_SQT] ** 2 * (now - acc[A_TCHANGE])
        acc[A_TCHANGE] = now
        coll = int(s.tally[T_INT_COLL])
        out = {}
        if coll and acc[A_INT_SQT] > 0:
            out["g_collisions"] = (
                2.0 * coll / self.n / (observables.enskog_frequency(self.density, 1.0) * acc[A_INT_SQT])
            )
            out["pressure"] = 1.0 + acc[A_VIRIAL] / (3.0 * self.n * acc[A_INT_T])
            if self.chaos:
                ref = observables.chaos_reference(self.rng, velocities(s), min(CHAOS_PAIRS, self.n))
                gn_mc, v12_mc = (0.5 * (a + b) for a, b in zip(self.chaos_ref, ref))
                self.chaos_ref = ref
                out["chaos_gn"] = acc[A_GN] / coll / gn_mc
                out["chaos_v12"] = acc[A_V12] / coll - v12_mc
        self.time += now * math.exp(-0.5 * self.log_T)
        self.tau_E += observables.enskog_frequency(self.density, self.g_cs) * acc[A_INT_SQT]
        for k in (A_INT_SQT, A_INT_T, A_VIRIAL, A_GN, A_V12):
            acc[k] = 0.0
        s.tally[T_INT_COLL] = 0
        return out

    def spatial(self, want_pairs, want_modes, want_bulk):
        """g(r) near contact (and the full overlap scan), smallest-k modes, coarse-box bulk flow."""
        s, out = self.s, {}
        box, nc = s.prm[P_BOX], int(s.iprm[I_NC])
        if want_pairs:
            r = positions(s, wrapped=False)
            g_all, g_in, centres, dmin = observables.pair_histogram(r, velocities(s), s, nc, box, SIGMA)
            out["overlap"] = SIGMA - dmin
            checks.check_overlap(out["overlap"], self.tau())
            out["g_contact"] = observables.contact_value(g_in, centres, SIGMA)
            out["g_contact_all"] = observables.contact_value(g_all, centres, SIGMA)
        if want_modes or want_bulk:
            r, v = positions(s), velocities(s)
            if want_modes:
                out.update(observables.modes(r, v, box, self.packing))
            if want_bulk:
                out["bulk"] = observables.bulk(r, v, box, observables.coarse_boxes(self.n))
        return out

    def check(self, T):
        s, tau = self.s, self.tau()
        checks.check_overlap(s.acc[A_OVERLAP], tau)
        if s.tally[T_TC] >= 100:
            checks.check_collapse(int(s.tally[T_TC]), int(s.tally[T_COLL]), tau)
        if self.conservative:
            checks.check_energy(self.energy(), self.energy0, tau)
        checks.check_momentum(velocities(s).sum(axis=0), self.n, T, tau)

    def rescale(self, T):
        """A dissipative gas: zero momentum and T -> 1 (ln T kept), as in the DSMC.  A conservative
        one: only the time origin moves, so its energy and momentum stay checkable to round-off."""
        from .dynamics import rebase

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


def _prepare(gas, particles, packing, seed, r0, omega_zero, melt, cell, chaos):
    """Build, melt and start the gas; returns (_Run, melt collisions per particle, melt seconds)."""
    warm()
    rng = np.random.default_rng(seed)
    q, conservative = gas.q, gas.conservative
    s = initial.build(rng, particles, packing, gas, not gas.smooth, cell)
    melt = initial.default_melt(packing) if melt is None else melt
    t0 = time.perf_counter()
    v_melt, _ = initial_state(rng, particles, q)
    status, melted = initial.melt(s, v_melt, melt, 1e3)
    checks.check_status(status, 0.0)
    v, w = initial_state(rng, particles, q, r0, omega_zero or r0 == 0.0)
    initial.set_velocities(s, v, w)
    run = _Run(s, packing, q, conservative, rng, chaos)
    return run, 2.0 * melted / particles, time.perf_counter() - t0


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
    """Run the MD to tau (collisions per particle) and average over [discard, tau].

    packing: volume fraction N (4 pi/3) a^3 / V.  observe: steady means to compute, from the
    DSMC's list ('T', 'R', 'r', 'cos2', 'a20', 'a02', 'a11', 'cw2') and the MD's own: 'pressure'
    (collisional virial, p/(nT)), 'g_contact' (g(r) at contact, with a full overlap scan),
    'density' and 'vortex' (smallest-k modes, coarse-box bulk flow), 'chaos' (colliding pairs
    against molecular chaos).  series: record every `step` in tau; histogram: f(|cos theta|) at
    the end.  melt: collisions per particle of the elastic melt of the start lattice (None: enough
    to carry a particle a wavelength box/2pi); cell: smallest cell side in units of a (None: the
    cost model of cells.py).  Raises ValueError for bad input and MDSelfCheckError when an
    invariant fails.
    """
    gas = Gas.of(eps_n, eps_t, q)  # ValueError naming the parameter
    q = gas.q
    _check_inputs(particles, tau, discard, step, r0, observe, melt)
    initial.check_packing(packing, particles)
    _need_numba()
    args = (particles, packing, seed, r0, omega_zero, melt, cell, "chaos" in observe)
    run, melted, melt_s = _prepare(gas, *args)
    win = Window(discard, observe, series)
    pairs = "g_contact" in observe
    modes = bool({"density", "vortex"} & set(observe))
    t0 = time.perf_counter()
    bar = progress_bar(total=tau, enabled=progress, unit="tau", desc="md")
    m = observables.moments(velocities(run.s), run.s.w, q)
    win.record(run, m, {}, {}, initial=True)
    target, t_prev = 0.0, 0.0
    while run.tau() < tau:
        target += step * particles / 2.0
        run.advance(max(int(round(target)), int(run.s.tally[T_COLL]) + 1))
        t = run.tau()
        per = run.close_interval()
        m = observables.moments(velocities(run.s), run.s.w, q)
        run.check(m["T"])
        sample = t >= discard
        spat = run.spatial(pairs and (sample or series), modes and (sample or series), series or modes)
        win.record(run, m, per, spat)
        run.rescale(m["T"])
        bar.update(t - t_prev)
        t_prev = t
    bar.close()
    wall = time.perf_counter() - t0
    final = run.spatial(True, False, False)  # the closing overlap scan
    return win.result(
        run,
        eps_n=gas.eps_n,
        eps_t=gas.eps_t,
        seed=seed,
        step=step,
        wall=wall,
        melt=melted,
        melt_s=melt_s,
        final=final,
        histograms=histograms(velocities(run.s), run.s.w) if histogram else None,
        counts={
            "events": int(run.s.tally[T_EVENTS]),
            "crossings": int(run.s.tally[T_CROSS]),
            "invalid": int(run.s.tally[T_INVALID]),
            "tc": int(run.s.tally[T_TC]),
        },
        extrema=(float(run.s.acc[A_OVERLAP]), float(run.s.acc[A_CONTACT]), float(run.s.prm[P_TC])),
    )
