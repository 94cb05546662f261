"""The typed steps of a plan and the plan itself: each step carries all its inputs, so it can run
anywhere (runner/execute.py) and be stored under a hash of them (store.py).

SteadyStep, CoefficientsStep, RelaxationStep and EvolveStep are theory steps (vectorised over the
grid); DSMCStep and MDStep are one simulation each, per (point, seed) and for the MD per packing.
"""

import hashlib
import json
from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class SteadyStep:
    method: str
    coefficients: str
    points: tuple
    predicted_seconds: float
    kind = "theory"

    @property
    def what(self):
        n = len(self.points)
        return f"steady_state(method={self.method}, coefficients={self.coefficients}) on {n} points"


@dataclass(frozen=True)
class CoefficientsStep:
    """A..B1 on every point of the grid (one vectorised call)."""

    coefficients: str
    points: tuple
    predicted_seconds: float
    kind = "theory"
    call = "coefficients"

    @property
    def what(self):
        return f"{self.call} ({self.coefficients}) on {len(self.points)} points"


@dataclass(frozen=True)
class RelaxationStep(CoefficientsStep):
    """a0, a1, a2, tau_rel and x_inf of eq. (97a) on every point (one vectorised call)."""

    call = "relaxation"


@dataclass(frozen=True)
class EvolveStep:
    coefficients: str
    correlations: bool
    points: tuple
    r0: tuple  # one per point
    cos2_0: float
    taus: tuple
    rtol: float
    predicted_seconds: float
    kind = "ode"

    @property
    def what(self):
        return (
            f"evolve(coefficients={self.coefficients}, correlations={self.correlations})"
            f" for {len(self.points)} parameter points at {len(self.taus)} times"
        )


@dataclass(frozen=True)
class DSMCStep:
    point: tuple
    seed: int
    particles: int
    tau: float
    discard: float
    step: float
    r0: float
    omega_zero: bool
    observe: tuple  # steady means: "r", "cos2"
    series: tuple  # tau values to report, () for none
    histogram: bool
    predicted_seconds: float
    budget: tuple = ()  # budget.Budget per observed steady quantity
    kind = "dsmc"

    @property
    def what(self):
        wants = [
            w
            for w, on in (
                ("steady means", self.observe),
                ("series", self.series),
                ("histograms", self.histogram),
            )
            if on
        ]
        en, et, q = self.point
        return (
            f"DSMC eps_n={en:g} eps_t={et:g} q={q:g}: N={self.particles}, tau={self.tau:.4g},"
            f" discard={self.discard:.3g}, seed {self.seed}; {', '.join(wants)}"
        )

    def inputs(self):
        """Everything the run depends on (and nothing it does not)."""
        d = asdict(self)
        for k in ("predicted_seconds", "budget"):
            d.pop(k)
        return d

    @property
    def key(self):
        """A content hash of the inputs: the same inputs give the same run, bit for bit."""
        return hashlib.sha256(json.dumps(self.inputs(), sort_keys=True).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class MDStep(DSMCStep):
    """An event-driven MD run: the DSMC step's inputs plus the volume fraction and spatial observables."""

    packing: float = 0.0146
    spatial: tuple = ()
    kind = "md"

    @property
    def what(self):
        base = super().what.replace("DSMC", "MD", 1)
        return base.replace(": N=", f": phi={self.packing:g}, N=", 1) + (
            f"; {', '.join(self.spatial)}" if self.spatial else ""
        )


@dataclass(frozen=True)
class Plan:
    scene: str
    steps: tuple
    startup_seconds: float
    warnings: tuple = ()
    chosen: dict | None = None

    @property
    def predicted_seconds(self):
        return self.startup_seconds + sum(s.predicted_seconds for s in self.steps)

    def public(self):
        """The plan as printed by `python -m roughgas plan --json`."""
        steps = []
        for s in self.steps:
            row = {"kind": s.kind, "what": s.what, "predicted_seconds": s.predicted_seconds}
            if isinstance(s, DSMCStep):
                row.update(particles=s.particles, tau=s.tau, discard=s.discard, seed=s.seed, key=s.key)
                if isinstance(s, MDStep):
                    row["packing"] = s.packing
                row["budget"] = {b.quantity: b.as_dict() for b in s.budget}
            else:
                row["points"] = len(s.points)
            steps.append(row)
        out = {
            "scene": self.scene,
            "predicted_seconds": self.predicted_seconds,
            "startup_seconds": self.startup_seconds,
            "steps": steps,
            "warnings": list(self.warnings),
        }
        if self.chosen is not None:
            out["chosen"] = self.chosen
        return out
