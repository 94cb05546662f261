"""MDResult (the shared keys of sim.SimResult plus the MD's own) and the sampling window that fills it."""

import math
from dataclasses import dataclass

import numpy as np

from .. import statistics
from ..sim import SimResult
from . import observables
from .state import I_NC, P_BOX, P_ELL, T_COLL

SERIES = ("tau", "T", "R", "r", "cos2", "bulk", "t", "tau_E")
SPATIAL_KEYS = ("g_contact", "g_contact_all", "density_ratio", "vortex_ratio", "longitudinal_ratio", "bulk")
PER_INTERVAL = ("g_collisions", "pressure", "chaos_gn", "chaos_v12")


@dataclass(kw_only=True)
class MDResult(SimResult):
    """The shared keys (sim.SimResult; samples = sampling steps in the window, step = tau between
    them, backend = "numba") plus the MD's own."""

    intervals: int  # sampling steps of the whole run
    cell_list: int  # cells of the cell list
    coarse_bulk_max: float | None  # the largest coarse-box bulk ratio (None unless measured)
    packing: float
    box: float  # side of the periodic cube, units of a
    cell_side: float
    events: int
    events_per_s: float
    events_per_collision: float
    crossings: int
    invalid_events: int
    max_overlap: float  # largest sigma - |r_ij| ever seen (<= 0: never overlapped), units of a
    contact_error: float  # largest ||r_ij| - sigma| at a collision
    tc_collisions: int  # collisions made elastic by the TC model
    t_c: float  # contact duration of the TC model (simulation units: T = 1 at every rescale)
    melt: float  # collisions per particle of the elastic melt before tau = 0
    melt_s: float
    g_cs: float  # Carnahan-Starling g2(2a)
    g_contact: float | None  # Enskog's g2(2a): g(r) of approaching pairs at contact (observe 'g_contact')
    g_contact_err: float | None
    g_collisions: float | None  # the g2 that makes Enskog's omega_E equal the measured collision rate
    g_collisions_err: float | None
    omega_E: float | None  # 16 sqrt(pi T0/m) n a^2 g_contact at the initial temperature
    omega_E_cs: float  # the same with the Carnahan-Starling g2
    time: float | None  # physical time, unit a (m/T0)^(1/2) (None if it overflows)
    log_time: float
    tau_E: float  # int omega_E dt with the Carnahan-Starling g2 (the Enskog clock)
    pressure: float | None  # p/(n T) from the collisional virial (observe 'pressure')
    pressure_err: float | None
    spatial: dict | None  # g_contact_all (all pairs), density_ratio, vortex_ratio, longitudinal_ratio, bulk
    chaos: dict | None  # chaos_gn (1 under molecular chaos), chaos_v12 (0 under it) (+ _err)
    energy_drift: float | None  # relative, conservative runs only


class Window:
    """Collects the steady samples (tau >= discard) and the series."""

    def __init__(self, discard, observe, series):
        self.discard, self.observe = discard, tuple(observe)
        self.cumulants = [k for k in ("a20", "a02", "a11", "cw2") if k in observe]
        self.steady = [k for k in ("r", "cos2", *self.cumulants) if k in observe]
        self.per = ["g_collisions"] + [k for k in PER_INTERVAL[1:] if k.split("_")[0] in observe]
        self.samples = {k: [] for k in (*self.steady, *self.per, *SPATIAL_KEYS)}
        self.series = {k: [] for k in SERIES} if series else None
        modes = bool({"density", "vortex"} & set(observe))
        self.spatial_series = (list(SPATIAL_KEYS[:2]) if "g_contact" in observe else []) + (
            list(SPATIAL_KEYS[2:5]) if modes else []
        )
        self.steps = 0
        self.bulk_max = None

    def record(self, run, m, per, spat, initial=False):
        """One sampling step; the initial state goes into the series only, never into a mean."""
        t = run.tau()
        if spat.get("bulk") is not None and math.isfinite(spat["bulk"]):
            self.bulk_max = max(self.bulk_max or 0.0, spat["bulk"])
        if self.series is not None:
            scale = math.exp(run.log_T)
            vals = {"tau": t, "T": scale * m["T"], "R": scale * m["R"], "r": m["r"], "cos2": m["cos2"]}
            vals.update(t=run.time, tau_E=run.tau_E, bulk=spat.get("bulk", math.nan))
            vals.update({k: m[k] for k in self.cumulants})
            vals.update({k: per.get(k, math.nan) for k in self.per})
            vals.update({k: spat.get(k, math.nan) for k in self.spatial_series})
            for k, val in vals.items():
                self.series.setdefault(k, []).append(val)
        if initial:
            return
        self.steps += 1
        if t < self.discard:
            return
        for k in self.steady:
            self.samples[k].append(m[k])
        for k in self.per:
            if k in per:
                self.samples[k].append(per[k])
        for k in SPATIAL_KEYS:
            if k in spat and (k != "bulk" or "vortex" in self.observe):
                self.samples[k].append(spat[k])

    def stats(self):
        return {k: statistics.mean_error(v) for k, v in self.samples.items() if v}

    def result(
        self, run, *, eps_n, eps_t, seed, step, wall, melt, melt_s, final, histograms, counts, extrema
    ):
        st = self.stats()

        def mean(k):
            return st[k].mean if k in st else None

        def err(k):
            return st[k].stderr if k in st else None

        s, n = run.s, run.n
        coll = int(s.tally[T_COLL])
        box = float(s.prm[P_BOX])
        g = mean("g_contact")
        spatial = {k: mean(k) for k in SPATIAL_KEYS[1:] if k in st}
        spatial.update({f"{k}_err": err(k) for k in SPATIAL_KEYS[1:] if k in st})  # g_contact is top level
        chaos = {k: mean(k) for k in ("chaos_gn", "chaos_v12") if k in st}
        chaos.update({f"{k}_err": err(k) for k in ("chaos_gn", "chaos_v12") if k in st})
        log_time = math.log(run.time) if run.time > 0 else -math.inf
        overlap, contact, t_c = extrema
        return MDResult(
            eps_n=eps_n,
            eps_t=eps_t,
            q=run.q,
            particles=n,
            seed=seed,
            tau=run.tau(),
            discard=self.discard,
            r=mean("r"),
            r_err=err("r"),
            cos2=mean("cos2"),
            cos2_err=err("cos2"),
            collisions=coll,
            collisions_per_particle=2.0 * coll / n,
            intervals=self.steps,
            wall_s=wall,
            backend="numba",
            step=step,
            samples=len(next(iter(self.samples[k] for k in self.steady), [])) if self.steady else 0,
            log_T=run.log_T,
            cell_list=int(s.iprm[I_NC]) ** 3,
            coarse_bulk_max=self.bulk_max,
            packing=run.packing,
            box=box,
            cell_side=float(s.prm[P_ELL]),
            events=counts["events"],
            events_per_s=counts["events"] / wall if wall > 0 else math.nan,
            events_per_collision=counts["events"] / coll if coll else math.nan,
            crossings=counts["crossings"],
            invalid_events=counts["invalid"],
            max_overlap=max(overlap, final["overlap"]),
            contact_error=contact,
            tc_collisions=counts["tc"],
            t_c=t_c,
            melt=melt,
            melt_s=melt_s,
            g_cs=run.g_cs,
            g_contact=g,
            g_contact_err=err("g_contact"),
            g_collisions=mean("g_collisions"),
            g_collisions_err=err("g_collisions"),
            omega_E=observables.enskog_frequency(run.density, g) if g is not None else None,
            omega_E_cs=observables.enskog_frequency(run.density, run.g_cs),
            time=run.time if math.isfinite(run.time) else None,
            log_time=log_time,
            tau_E=run.tau_E,
            pressure=mean("pressure"),
            pressure_err=err("pressure"),
            spatial=spatial or None,
            chaos=chaos or None,
            energy_drift=abs(run.energy() / run.energy0 - 1.0) if run.conservative else None,
            errors={k: v.info() for k, v in st.items()},
            cumulants={**{k: mean(k) for k in self.cumulants}, **{f"{k}_err": err(k) for k in self.cumulants}}
            if self.cumulants
            else None,
            series={k: np.asarray(v) for k, v in self.series.items()} if self.series is not None else None,
            histograms=histograms,
        )
