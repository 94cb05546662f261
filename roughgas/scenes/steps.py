"""The typed steps of a plan and the plan itself: each step carries all its inputs, so it can run
anywhere (execute.py) and a simulation step can be stored under its key (store.py).

SteadyStep, CoefficientsStep, RelaxationStep and EvolveStep are theory steps (vectorised over the
grid); simulation steps are the engines' own (roughgas.sim.SimStep subclasses), one per point,
variant and seed.
"""

from dataclasses import dataclass

from ..sim import SimStep

__all__ = ["CoefficientsStep", "EvolveStep", "Plan", "RelaxationStep", "SteadyStep", "THEORY_PER_POINT"]

# Seconds per point of a steady-state route (orders of magnitude: they rank the routes and steps)
THEORY_PER_POINT = {
    "linear": 2e-7,
    "exact": 4e-6,
    "sonine1": 3e-4,
    "sonine2": 5e-4,
    "sonine3": 3e-3,
    "atlas": 1e-3,  # the interpolation; its data file loads once per process (a few seconds)
}


@dataclass(frozen=True)
class SteadyStep:
    """The steady state of one theory route on every point of the grid (one vectorised call).

    roughgas.theory.steady_state: r_inf, x_inf of eq. (89) and ``<cos^2 theta>`` of the
    paper's linear or exact route (eqs. (93)-(96)) or of a Sonine closure.

    Parameters
    ----------
    method : str
        ``"linear"``, ``"exact"``, ``"sonine1"`` .. ``"sonine3"`` or ``"atlas"`` (the DSMC
        atlas, interpolated).
    coefficients : str
        ``"derived"`` or ``"paper"`` (the Sonine closures use the derived ones).
    points : tuple of tuple
        The (eps_n, eps_t, q) it answers.
    predicted_seconds : float
        Predicted seconds (only ranks the step: theory steps take milliseconds).

    Attributes
    ----------
    kind : str
        ``"theory"``.
    """

    method: str
    coefficients: str
    points: tuple
    predicted_seconds: float
    kind = "theory"

    @property
    def what(self):
        """One line that says what the step computes."""
        n = len(self.points)
        return f"steady_state(method={self.method}, coefficients={self.coefficients}) on {n} points"


@dataclass(frozen=True)
class CoefficientsStep:
    """The coefficients A ... B1 of eqs. (13), (15)-(18) on every point of the grid.

    One vectorised call of roughgas.theory.coefficients.

    Parameters
    ----------
    coefficients : str
        ``"derived"`` or ``"paper"``.
    points : tuple of tuple
        The (eps_n, eps_t, q) it answers.
    predicted_seconds : float
        Predicted seconds (only ranks the step: theory steps take milliseconds).

    Attributes
    ----------
    kind : str
        ``"theory"``.
    call : str
        The theory function it calls, ``"coefficients"``.
    """

    coefficients: str
    points: tuple
    predicted_seconds: float
    kind = "theory"
    call = "coefficients"

    @property
    def what(self):
        """One line that says what the step computes."""
        return f"{self.call} ({self.coefficients}) on {len(self.points)} points"


@dataclass(frozen=True)
class RelaxationStep(CoefficientsStep):
    """The relaxation a0, a1, a2 of eq. (97a), tau_rel of eq. (rel_time) and x_inf on every point.

    One vectorised call of roughgas.theory.relaxation; smooth points (eps_t = 1) have no
    steady state and are left out.

    Parameters
    ----------
    coefficients : str
        ``"derived"`` or ``"paper"``.
    points : tuple of tuple
        The (eps_n, eps_t, q) it answers.
    predicted_seconds : float
        Predicted seconds (only ranks the step: theory steps take milliseconds).

    Attributes
    ----------
    kind : str
        ``"theory"``.
    call : str
        ``"relaxation"``.
    """

    call = "relaxation"


@dataclass(frozen=True)
class EvolveStep:
    """The time evolution of T, R and ``<cos^2 theta>`` at every point (eqs. (12), (88), (92)).

    One roughgas.theory.evolve per point, with or without the spin-velocity correlation.

    Parameters
    ----------
    coefficients : str
        ``"derived"`` or ``"paper"``.
    correlations : bool
        With the correlation (the paper's theory) or without it (x = 0).
    points : tuple of tuple
        The (eps_n, eps_t, q) it answers.
    r0 : tuple of float
        R/T at tau = 0, one per point.
    cos2_0 : float
        ``<cos^2 theta>`` at tau = 0, in [0, 1].
    taus : tuple of float
        The times to report, in collisions per particle.
    rtol : float
        Relative tolerance of the ODE solver.
    predicted_seconds : float
        Predicted seconds (only ranks the step: theory steps take milliseconds).

    Attributes
    ----------
    kind : str
        ``"ode"``.
    """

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
        """One line that says what the step computes."""
        return (
            f"evolve(coefficients={self.coefficients}, correlations={self.correlations})"
            f" for {len(self.points)} parameter points at {len(self.taus)} times"
        )


@dataclass(frozen=True)
class Plan:
    """The plan of a scene: its typed steps, in the order they run, and what it will cost.

    Made by roughgas.scenes.plan.make; immutable (presets such as quick return a new plan).

    Parameters
    ----------
    scene : str
        The scene's title.
    steps : tuple
        The theory steps, then the simulation steps (roughgas.sim.SimStep subclasses).
    startup_seconds : float
        The process: interpreter, imports, writing the outputs.
    warnings : tuple of str, default ()
        Where the plan cannot keep the error budget (a discard too short, a window with few
        correlation times, the quick preset's smaller N).
    notes : tuple of str, default ()
        What the cost model said (rescaled to this machine's speed, a busy calibration).
    routes : tuple, default ()
        For a scene with an error target (accuracy.cos2_error, r_error): one
        roughgas.scenes.routing.PointRoute per point, the source the planner picked there
        with its error and cost; () otherwise.
    planning_seconds : float, default 0.0
        The route choice of a routed scene, measured while planning (a run plans again, and
        it can take longer than the routes it picks); 0 otherwise.
    """

    scene: str
    steps: tuple
    startup_seconds: float  # the process: interpreter, imports, writing the outputs
    warnings: tuple = ()
    notes: tuple = ()  # what the cost model said (rescaled to this machine's speed, ...)
    routes: tuple = ()  # routing.PointRoute per point of a scene with an error target
    planning_seconds: float = 0.0  # a routed scene's route choice, measured while planning

    def simulations(self):
        """Return the simulation steps of the plan.

        Returns
        -------
        list of roughgas.sim.SimStep
            The steps that run on a simulator, in plan order.
        """
        return [s for s in self.steps if isinstance(s, SimStep)]

    @property
    def predicted_seconds(self):
        """Predicted seconds of the whole plan in one process: start-up, the route choice, every step."""
        return self.startup_seconds + self.planning_seconds + sum(s.predicted_seconds for s in self.steps)

    def public(self):
        """Return the plan as ``python -m roughgas plan --json`` prints it.

        Returns
        -------
        dict
            ``scene``, ``predicted_seconds``, ``startup_seconds``, ``planning_seconds``,
            ``steps`` (kind, what,
            predicted seconds, and the simulation steps' `roughgas.sim.SimStep.public` or the
            theory steps' number of points), ``warnings``, ``notes`` and, for a routed scene,
            ``routes`` (per point its route, model error and predicted seconds,
            roughgas.scenes.routing.PointRoute.public).
        """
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
            "planning_seconds": self.planning_seconds,
            "steps": steps,
            "warnings": list(self.warnings),
            "notes": list(self.notes),
        }
        if self.routes:
            out["routes"] = [r.public() for r in self.routes]
        return out
