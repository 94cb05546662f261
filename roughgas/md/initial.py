"""Set-up of an MD run: the box of a packing fraction, non-overlapping positions, the melt, memory.

Positions come from random sequential addition (RSA: uniform random points, each kept if it is
at least 2a from all kept ones) up to packing RSA_MAX, well below RSA's jamming limit 0.38; denser
gases start from a simple cubic lattice of k^3 >= N sites (N chosen at random, so any N works),
each jittered inside its own cube of side h - 2a.  An elastic smooth-sphere "melt" of a few
collisions per particle then relaxes the structure to that of the equilibrium hard-sphere fluid
(which does not depend on the velocities).  Only then are v and omega drawn as in the DSMC
(Maxwellian, zero momentum, R = r0 T or omega = 0).
"""

import math

import numpy as np
from numba import njit

from ..sim.memory import BASE_BYTES, available_bytes
from . import cells, checks, events, scheduler, state
from .dynamics import rebase
from .observables import g_carnahan_starling
from .state import A_NOW, A_SQT, A_TCHANGE, A_V2, I_SPIN, P_ETA_N, P_ETA_T, P_TC, SIGMA, T_LAST, TALLY

SPHERE = 4.0 * math.pi / 3.0  # volume of a sphere of radius a = 1
MAX_PACKING = 0.45
RSA_MAX = 0.25  # random sequential addition up to this packing, the lattice above
TC_FRACTION = 1e-10  # t_c of the TC model in units of the mean free time 1/omega_E at T = 1: a
# collapse (collision intervals shrinking geometrically) always reaches it, a dilute gas by chance
# about once in 1e9 collisions (t_c = 1e-8 gave one near-triple collision in 5e6)
MELT_BASE, MELT_PER_PACKING = 1.0, 50.0  # default melt: 1 + 50 packing collisions per particle


def box_side(particles, packing):
    """Side of the periodic cube with N (4 pi/3) a^3 / box^3 = packing."""
    return (particles * SPHERE / packing) ** (1.0 / 3.0)


def check_packing(packing, particles):
    if not (isinstance(packing, (int, float)) and math.isfinite(packing) and 0 < packing <= MAX_PACKING):
        raise ValueError(f"packing must lie in (0, {MAX_PACKING}]; got {packing!r}")
    if box_side(particles, packing) < 3 * SIGMA:
        raise ValueError(
            f"particles = {particles} at packing = {packing} make a box narrower than 3 diameters;"
            " use more particles"
        )
    k = math.ceil(round(particles ** (1.0 / 3.0), 9))
    if packing > RSA_MAX and box_side(particles, packing) / k <= SIGMA:
        raise ValueError(
            f"packing = {packing} is too dense for the start lattice of {particles} particles"
            f" ({k}^3 sites); at most {SPHERE / SIGMA**3 * particles / k**3:.3g}"
        )


def lattice(rng, n, box):
    """n random sites of a k^3 simple cubic lattice, each jittered within its own cube."""
    k = math.ceil(round(n ** (1.0 / 3.0), 9))
    h = box / k
    sites = rng.choice(k**3, size=n, replace=False)
    idx = np.stack([sites % k, (sites // k) % k, sites // (k * k)], axis=1)
    jitter = (h - SIGMA) * (1.0 - 1e-9) * (rng.random((n, 3)) - 0.5)
    return (idx + 0.5) * h + jitter


@njit(cache=True)
def _rsa(out, box, seed):
    """Random sequential addition of len(out) spheres into a periodic cube; returns how many fit.

    A grid of cells of side >= 2a (at most 8 centres each) finds the neighbours of a trial point.
    """
    np.random.seed(seed)  # noqa: NPY002 (numba's generator: one seed, one run)
    n = out.shape[0]
    nr = int(box // SIGMA)
    ell = box / nr
    table = np.empty((nr**3, 8), dtype=np.int64)
    count = np.zeros(nr**3, dtype=np.int64)
    placed, tries = 0, 0
    while placed < n and tries < 1000 * n + 10**6:
        tries += 1
        x, y, z = box * np.random.random(3)  # noqa: NPY002
        cx, cy, cz = min(int(x / ell), nr - 1), min(int(y / ell), nr - 1), min(int(z / ell), nr - 1)
        ok = True
        for oz in range(-1, 2):
            kz, sz = cells.wrap(cz + oz, nr, box)
            for oy in range(-1, 2):
                ky, sy = cells.wrap(cy + oy, nr, box)
                for ox in range(-1, 2):
                    kx, sx = cells.wrap(cx + ox, nr, box)
                    c = cells.index(kx, ky, kz, nr)
                    for m in range(count[c]):
                        k = table[c, m]
                        dx, dy, dz = x - out[k, 0] - sx, y - out[k, 1] - sy, z - out[k, 2] - sz
                        if dx * dx + dy * dy + dz * dz < SIGMA * SIGMA:
                            ok = False
        if ok:
            c = cells.index(cx, cy, cz, nr)
            out[placed, 0], out[placed, 1], out[placed, 2] = x, y, z
            table[c, count[c]] = placed
            count[c] += 1
            placed += 1
    return placed


def positions(rng, n, box, packing):
    """Non-overlapping start positions: RSA up to RSA_MAX, the jittered lattice above."""
    if packing > RSA_MAX:
        return lattice(rng, n, box)
    out = np.empty((n, 3))
    placed = _rsa(out, box, int(rng.integers(2**31)))
    if placed < n:
        raise ValueError(
            f"packing = {packing}: random sequential addition placed only {placed} of {n} spheres"
        )
    return out


def mean_free_time(density, g):
    """1/omega_E at T = 1 (m = a = 1)."""
    return 1.0 / (16.0 * math.sqrt(math.pi) * density * g)


def default_melt(packing):
    """Collisions per particle of the melt: 1 + 50 packing (2 at the paper's 0.0146, 16 at 0.3)."""
    return MELT_BASE + MELT_PER_PACKING * packing


def estimate_bytes(particles, nc):
    """Peak bytes of an MD run: State, the set-up and sampling temporaries (~200 B), the base."""
    per = state.bytes_per_particle(nc**3 / particles) + 200
    return BASE_BYTES + int(per * particles)


def check_memory(particles, nc, available=None):
    need = estimate_bytes(particles, nc)
    have = available_bytes() if available is None else available
    if have is not None and need > 0.9 * have:
        raise ValueError(
            f"particles = {particles} needs about {need / 2**30:.1f} GiB, more than the"
            f" {have / 2**30:.1f} GiB available"
        )


def build(rng, particles, packing, gas, spin, cell=None):
    """A State with lattice positions, Maxwellian velocities (T = 1) and an empty calendar."""
    box = box_side(particles, packing)
    density = particles / box**3
    g = g_carnahan_starling(packing)
    nc = cells.choose(box, density, g, SIGMA, cell)
    check_memory(particles, nc)
    conservative = gas.conservative  # no dissipation, no collapse: no TC
    t_c = 0.0 if conservative else TC_FRACTION * mean_free_time(density, g)
    s = state.allocate(particles, box, nc, gas.eta_n, gas.eta_t, 1.0 / gas.q, t_c, spin)
    s.p[:, :3] = positions(rng, particles, box, packing)
    s.p[:, T_LAST] = -math.inf
    cells.fill(s.p, s.ints, s.head, s.nxt, s.prv, s.prm, nc)
    return s


def set_velocities(s, v, w):
    """New velocities and spins at the current time; every event is predicted afresh."""
    rebase(s.p, s.w, s.ev, s.ints, s.tk, s.acc, s.prm, 1.0, np.zeros(3))
    s.p[:, 4:7] = v
    s.w[:] = w
    s.p[:, T_LAST] = -math.inf
    s.acc[:] = np.where(np.arange(len(s.acc)) >= state.A_OVERLAP, s.acc, 0.0)  # keep the run-wide maxima
    s.acc[A_NOW] = s.acc[A_TCHANGE] = 0.0
    s.acc[A_V2] = float(np.sum(v * v))
    s.acc[A_SQT] = math.sqrt(s.acc[A_V2] / (3.0 * len(v)))
    s.tally[:] = np.zeros(TALLY, dtype=np.int64)
    events.predict_all(s)


def renumber(s):
    """Particles in cell order (memory locality of the neighbour scans); the dynamics is unchanged."""
    cells.reorder(s)
    cells.relink(s.ints, s.head, s.nxt, s.prv, int(s.iprm[state.I_NC]))
    scheduler.build(s.tk, s.ti, s.toff)


def melt(s, v, collisions_per_particle, cap_per_collision):
    """Elastic smooth spheres (eta_n = 1, eta_t = 0, no TC) for that many collisions per particle.

    Returns (status, collisions); runs in pieces of one collision per particle, renumbering the
    particles in between."""
    saved = s.prm[P_ETA_N], s.prm[P_ETA_T], s.prm[P_TC], s.iprm[I_SPIN]
    s.prm[P_ETA_N], s.prm[P_ETA_T], s.prm[P_TC], s.iprm[I_SPIN] = 1.0, 0.0, 0.0, 0
    set_velocities(s, v, s.w)
    n = len(v)
    target = int(round(collisions_per_particle * n / 2.0))
    status, done = checks.OK, 0
    while status == checks.OK and done < target:
        step = min(done + n // 2 + 1, target)
        status = events.run(s, step, int(cap_per_collision * (step - done)) + 10**5)
        done = int(s.tally[state.T_COLL])
        renumber(s)
    s.prm[P_ETA_N], s.prm[P_ETA_T], s.prm[P_TC], s.iprm[I_SPIN] = saved
    return status, done


# Run-time model for planners (seconds on the 2-core development machine, single thread, with
# other jobs running; good to about +-50 %): cells.cost units per collision x UNIT_SECONDS x a
# cache factor that grows with N, plus the per-step work (rebase, renumbering, moments).
UNIT_SECONDS = 13e-9
CACHE_FACTOR = ((2e3, 1.2), (8e3, 1.4), (3e4, 1.7), (1e5, 2.7), (3e5, 3.4))
STEP_SECONDS_PER_PARTICLE = 2e-7
START_SECONDS = 1.0  # interpreter, numba cache


def predicted_seconds(particles, packing, tau, step=0.5, melt=None, cell=None):
    """Predicted wall time of simulate() (melt included, spatial observables not)."""
    box = box_side(particles, packing)
    density = particles / box**3
    g = g_carnahan_starling(packing)
    ell = box / cells.choose(box, density, g, SIGMA, cell)
    n, f = np.log([particles]), np.array(CACHE_FACTOR)
    factor = float(np.interp(n, np.log(f[:, 0]), f[:, 1])[0])
    melt = default_melt(packing) if melt is None else melt
    collisions = (tau + melt) * particles / 2.0
    per_step = STEP_SECONDS_PER_PARTICLE * particles
    return (
        START_SECONDS
        + collisions * cells.cost(ell, density, g) * UNIT_SECONDS * factor
        + tau / step * per_step
    )
