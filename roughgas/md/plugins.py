"""The MD's observables, one plugin each (sampling.Plugin), and the registry that names them.

An observable is a Plugin subclass plus its names in REGISTRY (the `observe` names of simulate);
ALWAYS run in every simulation, FLAGS with simulate's series= and histogram=.  Nothing in the
driver's loop names an observable.
"""

import math

import numpy as np

from ..sim import CUMULANTS
from ..sim.histograms import Snapshots
from . import checks, observables
from .sampling import Plugin, nan_if_missing
from .state import I_NC, KEEP_CHAOS, KEEP_VIRIAL, P_BOX, SIGMA, positions, velocities

CHAOS_PAIRS = 100_000  # random pairs of the molecular-chaos reference


class Moments(Plugin):
    """T, R, r = R/T, <cos^2 theta> (eq. 4) and the fourth cumulants a20, a02, a11, cw2 of the
    velocities and spins (the DSMC's definitions); the run computes them at every step anyway."""

    def __init__(self, observe):
        super().__init__(observe)
        self.cumulants = [k for k in CUMULANTS if k in observe]
        self.steady = [k for k in ("r", "cos2", *self.cumulants) if k in observe]
        self.columns = tuple(self.cumulants)

    def start(self, snap):
        snap.values.update({k: snap.moments[k] for k in self.cumulants})

    def sample(self, snap):
        for k in self.steady:
            self.put(snap, k, snap.moments[k])

    def close(self, run, stats):
        return {
            "r": stats.mean("r"),
            "r_err": stats.err("r"),
            "cos2": stats.mean("cos2"),
            "cos2_err": stats.err("cos2"),
            "samples": len(self.samples.get(self.steady[0], ())) if self.steady else 0,
            "cumulants": stats.means(self.cumulants) if self.cumulants else None,
        }


class CollisionRate(Plugin):
    """g_collisions: the g2(2a) that makes Enskog's omega_E = 16 (pi T)^(1/2) n a^2 g2 equal the
    measured collisions per particle per time, 2 C / (N int omega_E(g2 = 1) dt) over an interval."""

    def __init__(self, observe):
        super().__init__(observe)
        self.columns = ("g_collisions",)

    def sample(self, snap):
        if snap.measured:
            run, sums = snap.run, snap.sums
            omega_1 = observables.enskog_frequency(run.density, 1.0)
            self.put(snap, "g_collisions", 2.0 * sums["collisions"] / run.n / (omega_1 * sums["int_sqt"]))

    def close(self, run, stats):
        return {"g_collisions": stats.mean("g_collisions"), "g_collisions_err": stats.err("g_collisions")}


class Pressure(Plugin):
    """p/(n T) = 1 + sum_coll r_ij . (v_i' - v_i) / (3 N int T dt): the collisional virial of hard
    spheres over an interval (m = 1; Carnahan-Starling's 1 + 4 phi g2 in equilibrium)."""

    keeps = KEEP_VIRIAL

    def __init__(self, observe):
        super().__init__(observe)
        self.columns = ("pressure",)

    def sample(self, snap):
        if snap.measured:
            sums = snap.sums
            self.put(snap, "pressure", 1.0 + sums["virial"] / (3.0 * snap.run.n * sums["int_t"]))

    def close(self, run, stats):
        return {"pressure": stats.mean("pressure"), "pressure_err": stats.err("pressure")}


class Contact(Plugin):
    """g(r) just beyond contact from a pair scan (with the full overlap check): g_contact, Enskog's
    g2(2a), is the contact value of approaching pairs; g_contact_all that of all pairs."""

    def __init__(self, observe):
        super().__init__(observe)
        self.columns = ("g_contact", "g_contact_all")

    def sample(self, snap):
        if not snap.wanted:
            return
        run = snap.run
        g_all, g_in, centres, dmin = pair_scan(run)
        checks.check_overlap(SIGMA - dmin, snap.tau)
        self.put(snap, "g_contact", observables.contact_value(g_in, centres, SIGMA))
        self.put(snap, "g_contact_all", observables.contact_value(g_all, centres, SIGMA))

    def close(self, run, stats):
        g = stats.mean("g_contact")
        out = {
            "g_contact": g,
            "g_contact_err": stats.err("g_contact"),
            "omega_E": observables.enskog_frequency(run.density, g) if g is not None else None,
        }
        spatial = stats.means(["g_contact_all"])
        return {**out, "spatial": spatial} if spatial else out


def pair_scan(run):
    """observables.pair_histogram of the run's gas now (positions as the cells see them)."""
    s = run.s
    r = positions(s, wrapped=False)
    return observables.pair_histogram(r, velocities(s), s, int(s.iprm[I_NC]), s.prm[P_BOX], SIGMA)


class Bulk(Plugin):
    """chi2/dof of the coarse boxes' centre-of-mass velocities (1 for a homogeneous gas) at every
    step: its largest value, and its mean when the vortex indicator is observed."""

    def __init__(self, observe):
        super().__init__(observe)
        self.columns = ("bulk",)
        self.largest = None

    def sample(self, snap):
        run = snap.run
        b = observables.bulk(snap.positions(), snap.velocities(), run.box, observables.coarse_boxes(run.n))
        if math.isfinite(b):
            self.largest = max(self.largest or 0.0, b)
        self.put(snap, "bulk", b, keep="vortex" in self.observe)

    def close(self, run, stats):
        spatial = stats.means(["bulk"])
        return {"coarse_bulk_max": self.largest, **({"spatial": spatial} if spatial else {})}


class Modes(Plugin):
    """Smallest-k density, transverse (vortex) and longitudinal momentum modes against their
    homogeneous values (observables.modes); the coarse-box flow comes from Bulk."""

    requires = (Bulk,)
    KEYS = ("density_ratio", "vortex_ratio", "longitudinal_ratio")

    def __init__(self, observe):
        super().__init__(observe)
        self.columns = self.KEYS

    def sample(self, snap):
        if snap.wanted:
            run = snap.run
            for k, v in observables.modes(snap.positions(), snap.velocities(), run.box, run.packing).items():
                self.put(snap, k, v)

    def close(self, run, stats):
        spatial = stats.means(self.KEYS)
        return {"spatial": spatial} if spatial else {}


class Chaos(Plugin):
    """Colliding pairs against molecular chaos: chaos_gn = <|n.v_ij|>_coll over its value for
    independent velocities (1 under molecular chaos), chaos_v12 = <v_i.v_j>_coll minus its value
    (0 under it); the reference averages the random-pair values at the ends of each interval."""

    keeps = KEEP_CHAOS

    def __init__(self, observe):
        super().__init__(observe)
        self.columns = ("chaos_gn", "chaos_v12")
        self.ref = None

    def _reference(self, snap):
        run = snap.run
        return observables.chaos_reference(run.rng, snap.velocities(), min(CHAOS_PAIRS, run.n))

    def start(self, snap):
        self.ref = self._reference(snap)

    def sample(self, snap):
        if not snap.measured:
            return
        ref = self._reference(snap)
        gn_mc, v12_mc = (0.5 * (a + b) for a, b in zip(self.ref, ref))
        self.ref = ref
        sums, coll = snap.sums, snap.sums["collisions"]
        self.put(snap, "chaos_gn", sums["gn"] / coll / gn_mc)
        self.put(snap, "chaos_v12", sums["v12"] / coll - v12_mc)

    def close(self, run, stats):
        chaos = stats.means(["chaos_gn", "chaos_v12"])
        return {"chaos": chaos} if chaos else {}


class Series(Plugin):
    """Every sampling step, the initial state included: tau, T and R relative to T(0), r, cos2,
    the physical time t and the Enskog clock tau_E, and every value the run's other plugins put."""

    requires = (Bulk,)
    BASE = ("tau", "T", "R", "r", "cos2", "t", "tau_E")

    def __init__(self, observe):
        super().__init__(observe)
        self.rows = {}

    def start(self, snap):
        self.sample(snap)

    def sample(self, snap):
        run, m = snap.run, snap.moments
        scale = math.exp(run.log_T)
        vals = {"tau": snap.tau, "T": scale * m["T"], "R": scale * m["R"], "r": m["r"], "cos2": m["cos2"]}
        vals.update(t=run.time, tau_E=run.tau_E, **nan_if_missing(snap.values, snap.columns))
        for k, v in vals.items():
            self.rows.setdefault(k, []).append(v)

    def close(self, run, stats):
        return {"series": {k: np.asarray(v) for k, v in self.rows.items()}}


class Histograms(Plugin):
    """f(|cos theta|) by speed class (Sec. V.C of the paper), averaged over the window's samples
    with per-bin errors (sim.histograms.Snapshots); the final state if none fell in it."""

    def __init__(self, observe):
        super().__init__(observe)
        self.snaps = Snapshots()

    def sample(self, snap):
        if snap.steady:
            self.snaps.add(snap.velocities(), snap.run.s.w)

    def close(self, run, stats):
        if not self.snaps.densities["all"]:
            self.snaps.add(velocities(run.s), run.s.w)
        return {"histograms": self.snaps.result()}


REGISTRY = {
    **{k: Moments for k in ("T", "R", "r", "cos2", *CUMULANTS)},
    "pressure": Pressure,
    "g_contact": Contact,
    "density": Modes,
    "vortex": Modes,
    "chaos": Chaos,
}
ALWAYS = (Moments, CollisionRate)  # the moments check and rescale the gas; the rate is free
FLAGS = {"series": Series, "histogram": Histograms}


def build(observe, **flags):
    """The plugins of a run, each once, the ones it requires first: ALWAYS, the observed ones in
    registry order, then those of the flags that are on (so the series sees every value)."""
    order = [*ALWAYS]
    order += [cls for k, cls in REGISTRY.items() if k in observe]
    order += [FLAGS[k] for k, on in flags.items() if on]
    out = []

    def add(cls):
        if cls not in out:
            for dep in cls.requires:
                add(dep)
            out.append(cls)

    for cls in order:
        add(cls)
    return [cls(observe) for cls in out]
