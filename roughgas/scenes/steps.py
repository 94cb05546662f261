"""The typed steps of a plan and the plan itself: each step carries all its inputs, so it can run
anywhere (execute.py) and a simulation step can be stored under its key (store.py).

SteadyStep, CoefficientsStep, RelaxationStep and EvolveStep are theory steps (vectorised over the
grid); simulation steps are the engines' own (roughgas.sim.SimStep subclasses), one per point,
variant and seed.
"""

from dataclasses import dataclass

from ..sim import SimStep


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
class Plan:
    scene: str
    steps: tuple
    startup_seconds: float  # the process: interpreter, imports, writing the outputs
    warnings: tuple = ()
    notes: tuple = ()  # what the cost model said (rescaled to this machine's speed, ...)

    def simulations(self):
        return [s for s in self.steps if isinstance(s, SimStep)]

    @property
    def predicted_seconds(self):
        return self.startup_seconds + sum(s.predicted_seconds for s in self.steps)

    def public(self):
        """The plan as printed by `python -m roughgas plan --json`."""
        steps = []
        for s in self.steps:
            row = {"kind": s.kind, "what": s.what, "predicted_seconds": s.predicted_seconds}
            if isinstance(s, SimStep):
                row.update(s.public())
            else:
                row["points"] = len(s.points)
            steps.append(row)
        out = {
            "scene": self.scene,
            "predicted_seconds": self.predicted_seconds,
            "startup_seconds": self.startup_seconds,
            "steps": steps,
            "warnings": list(self.warnings),
            "notes": list(self.notes),
        }
        return out
