"""The event-driven MD behind the engine protocol (roughgas.sim.protocol): the [md] scene section
(the shared keys plus `packing`, a list sweeps it), its steps, its cost and its tables.

Cost of one run: the MD's own cell-list model (initial.predicted_seconds, melt included) times
a scale measured on this machine by one run of about a second.
"""

import time
from dataclasses import dataclass
from typing import ClassVar

from .. import sim
from ..sim import Engine, SimStep
from ..sim.rows import CUMULANT_COLUMNS, POINT, SERIES, STEADY_MEANS, cumulant_rows, series_rows, steady_row
from . import HAVE_NUMBA, OBSERVABLES, simulate

if HAVE_NUMBA:  # the MD has no numpy fallback: without numba, planning an MD step says so
    from . import initial

SPATIAL = tuple(k for k in OBSERVABLES if k not in sim.OBSERVABLES)  # what only the MD shows

STEADY_EXTRA = (
    "events",
    "g_cs",
    "g_contact",
    "g_contact_err",
    "pressure",
    "pressure_err",
    "chaos_gn",
    "chaos_v12",
    "density_ratio",
    "vortex_ratio",
    "bulk",
)
SCALE_RUN = (8000, 0.0146, 20.0)  # particles, packing, tau of the calibration run


@dataclass(frozen=True, kw_only=True)
class MDStep(SimStep):
    """One MD run per point, packing and seed; spatial: the MD-only observables asked for."""

    engine: ClassVar[str] = "md"
    SCHEMA: ClassVar[int] = 2
    VARIANT: ClassVar[tuple] = ("packing",)
    packing: float
    spatial: tuple = ()

    def seed_suffix(self):
        return f"|md|{self.packing!r}"

    @property
    def what(self):
        return super().what + (f"; {', '.join(self.spatial)}" if self.spatial else "")


def _packing(key, value):
    vals = value if isinstance(value, list) else [value]
    if not vals or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
        raise ValueError(f"{key}: a volume fraction or a list of them; got {value!r}")
    if min(vals) <= 0 or max(vals) > 0.45:
        raise ValueError(f"{key}: a volume fraction must lie in (0, 0.45]; got {vals}")
    return tuple(float(v) for v in vals)


def _run_seconds(particles, packing, tau, step=0.5):
    if not HAVE_NUMBA:
        raise ValueError("the MD needs numba: pip install 'roughgas[fast]'")
    return initial.predicted_seconds(particles, packing, tau, step) - initial.START_SECONDS


class MDEngine(Engine):
    name = "md"
    title = "event-driven MD"
    step_type = MDStep
    defaults = {"particles": 8000, "tau": 60.0, "step": 0.5, "seeds": 1}
    limits = {"particles": (2, 10**8), "step": (1e-3, 10.0)}
    keys = {"packing": (0.0146, _packing)}
    observables = OBSERVABLES
    extra_observe = SPATIAL
    quick_particles = 8000
    tables = {
        "md_steady": (*POINT, "packing", "seed", *STEADY_MEANS, *STEADY_EXTRA),
        "md_cumulants": (*POINT, "packing", "seed", *CUMULANT_COLUMNS),
        "md_series": (*POINT, "packing", "seed", *SERIES),
    }

    def implied(self, observe):
        return bool(observe.spatial)

    def variants(self, section):
        return [{"packing": phi} for phi in section.get("packing")]

    def own_inputs(self, scene, section, variant):
        return {"spatial": tuple(scene.observe.spatial)}

    def warm(self):
        """Load every kernel once on a tiny gas (all observables, a short melt)."""
        simulate(0.9, 0.5, 0.4, particles=64, packing=0.05, tau=1.0, observe=OBSERVABLES, melt=1.0)

    def calibrate(self, threads=None):
        self.warm()
        n, phi, tau = SCALE_RUN
        best = float("inf")
        for seed in (1, 2):
            t0 = time.perf_counter()
            simulate(0.8, 0.8, 0.4, particles=n, packing=phi, tau=tau, seed=seed)
            best = min(best, time.perf_counter() - t0)
        return {"backend": "numba", "scale": best / _run_seconds(n, phi, tau)}

    def seconds(self, params, step):
        return params["scale"] * _run_seconds(step.particles, step.packing, step.tau, step.step)

    def execute(self, step):
        res = simulate(
            *step.point,
            **step.run_args(),
            packing=step.packing,
            observe=(*(step.observe or ("r",)), *step.spatial),
            series=bool(step.series),
        )
        spatial, chaos = res.spatial or {}, res.chaos or {}
        row = steady_row(step, res)
        row.update(
            events=res.events,
            g_cs=res.g_cs,
            g_contact=res.g_contact,
            g_contact_err=res.g_contact_err,
            pressure=res.pressure,
            pressure_err=res.pressure_err,
            chaos_gn=chaos.get("chaos_gn"),
            chaos_v12=chaos.get("chaos_v12"),
            density_ratio=spatial.get("density_ratio"),
            vortex_ratio=spatial.get("vortex_ratio"),
            bulk=spatial.get("bulk"),
        )
        out = {"md_steady": [row]}
        if cum := cumulant_rows(step, res):
            out["md_cumulants"] = cum
        if step.series:
            out["md_series"] = series_rows(step, res)
        return out


ENGINE = MDEngine()
