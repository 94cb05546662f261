"""The engine protocol: all that the scene workflow (planner, runner, cost model, CLI) knows of a
simulator.  A simulator is one folder with a module `engine.py` whose ENGINE implements Engine;
registry.py finds it.  Nothing in the workflow names a simulator.

An engine declares
- its scene section: `name` (the TOML table [name], the step kind, the tables' prefix), its own
  keys beyond the shared ones (`keys`), and what it can observe (`observables`, `extra_observe`);
- its steps: `step_type` (a SimStep with the engine's own inputs) and `variants` (e.g. the MD's
  packings), one step per (point, variant, seed);
- its cost: `calibrate` measures its constants on this machine, `seconds` predicts a step from
  them, `kernel_seconds` is the one-off load of its compiled kernels in a process;
- its execution: `execute(step)` returns {table name: rows}, with `tables` their schemas.
"""

import hashlib
import inspect
import json
from dataclasses import dataclass, fields
from pathlib import Path
from typing import ClassVar

# the keys of every simulation section, beside the engine's own: (default, lower, upper)
SHARED_KEYS = ("eps_n", "eps_t", "q", "particles", "tau", "discard", "seeds", "step")


@dataclass(frozen=True, kw_only=True)
class SimStep:
    """One simulation run: a point, a seed number and everything the run depends on.

    Engines subclass it with their own inputs (declared fields) and bump SCHEMA when the meaning
    of a stored step changes.  predicted_seconds and budget describe the step; they are not inputs.
    """

    engine: ClassVar[str] = "sim"
    SCHEMA: ClassVar[int] = 1
    VARIANT: ClassVar[tuple] = ()  # own fields that tell steps of one point and seed apart
    point: tuple
    seed: int
    particles: int
    tau: float
    discard: float
    step: float
    r0: float
    omega_zero: bool
    observe: tuple  # steady means: "r", "cos2", ...
    series: tuple  # tau values to report, () for none
    histogram: bool
    target: tuple = ()  # ((quantity, standard error), ...) the planner chose N and the window for
    predicted_seconds: float = 0.0  # in-process, including kernel_seconds
    kernel_seconds: float = 0.0  # the kernel load, paid by the first step of its engine in a process
    budget: tuple = ()  # budget.Budget per observed steady quantity

    @property
    def kind(self):
        return self.engine

    def inputs(self):
        """Everything the run depends on (and nothing it does not), as JSON-ready values."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        for k in ("predicted_seconds", "kernel_seconds", "budget", "target"):
            d.pop(k)
        return json.loads(json.dumps(d))

    def identity(self):
        """What names the step in a store: its engine, point, seed number and variant."""
        return {
            "engine": self.engine,
            "point": list(self.point),
            "seed": self.seed,
            **{k: getattr(self, k) for k in self.VARIANT},
        }

    @property
    def key(self):
        """A hash of the identity: stable across refactors of the step's fields."""
        return hashlib.sha256(json.dumps(self.identity(), sort_keys=True).encode()).hexdigest()[:16]

    @property
    def random_seed(self):
        """The run's seed: a hash of its point, seed number and variant, so points draw
        independent streams and a step gives the same run wherever and whenever it runs."""
        p = self.point
        text = f"{p[0]!r},{p[1]!r},{p[2]!r}|{self.seed}" + self.seed_suffix()
        return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "little") >> 1

    def seed_suffix(self):
        return ""

    def run_args(self):
        """The keyword arguments of a simulator's simulate() that every step fixes the same way."""
        return {
            "particles": self.particles,
            "tau": self.tau,
            "discard": self.discard,
            "seed": self.random_seed,
            "r0": self.r0,
            "omega_zero": self.omega_zero,
            "step": self.step,
            "progress": False,
        }

    @property
    def window(self):
        return self.tau - self.discard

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
        own = "".join(f"{k}={getattr(self, k):g}, " for k in self.VARIANT)
        return (
            f"{self.engine.upper()} eps_n={en:g} eps_t={et:g} q={q:g}: {own}N={self.particles},"
            f" tau={self.tau:.4g}, discard={self.discard:.3g}, seed {self.seed}; {', '.join(wants)}"
        )

    def public(self):
        """The step as `plan --json` prints it."""
        row = {
            "particles": self.particles,
            "tau": self.tau,
            "discard": self.discard,
            "window": self.window,
            "seed": self.seed,
            "key": self.key,
        }
        row.update({k: getattr(self, k) for k in self.VARIANT})
        if self.target:
            row["target"] = dict(self.target)
        row["budget"] = {b.quantity: b.as_dict() for b in self.budget}
        return row


@dataclass(frozen=True)
class Section:
    """A validated simulation section of a scene: the shared keys plus the engine's own."""

    engine: str
    grid: object  # scene.Grid: the points it simulates
    particles: int
    tau: float
    discard: float | None  # None: the planner chooses it from the theory's relaxation
    seeds: int
    step: float
    own: tuple = ()  # ((key, value), ...) of the engine's own keys

    def get(self, key):
        return dict(self.own)[key]


class Engine:
    """The protocol (see the module docstring).  Subclasses set the class attributes and override
    the methods; the defaults suit a simulator of steady means without variants."""

    name: str = ""
    title: str = ""
    step_type: type = SimStep
    defaults: dict = {"particles": 100_000, "tau": 60.0, "step": 0.5, "seeds": 1}
    limits: dict = {"particles": (2, 10**10), "step": (1e-6, 2.0)}
    keys: dict = {}  # own key -> (default, parse(key, value) -> value)
    observables: tuple = ()
    extra_observe: tuple = ()  # observe.<name> entries only this engine serves
    targets: bool = False  # accuracy targets may choose its N and window
    min_particles: int = 2  # the least N a target may choose
    quick_particles: int = 100_000
    tables: dict = {}  # table name -> columns

    def implied(self, observe):
        """True if the scene's observe asks for this engine even without its section."""
        return False

    def max_particles(self):
        """The largest N that fits in this machine's memory."""
        return 10**10

    def warm(self):
        """Load (or compile) the engine's kernels, as a step would the first time in a process."""

    def variants(self, section):
        """The own inputs of the steps of one point and seed: a list of {field: value}."""
        return [{}]

    def own_inputs(self, scene, section, variant):
        """Further own step fields derived from the scene (e.g. the MD's spatial observables)."""
        return {}

    def calibrate(self, threads=None):
        """This engine's cost constants on this machine: a JSON-ready dict."""
        raise NotImplementedError

    def seconds(self, params, step):
        """Predicted in-process seconds of a step (without kernel loading), from calibrate()'s dict."""
        raise NotImplementedError

    def kernel_seconds(self, params):
        """The one-off load of the engine's compiled kernels in a fresh process."""
        return float(params.get("kernel", 0.0))

    def sources(self):
        """Paths of the files whose change invalidates a calibration: the engine's folder."""
        return sorted(Path(inspect.getfile(type(self))).parent.glob("*.py"))

    def execute(self, step):
        """Run one step; returns {table name: rows}."""
        raise NotImplementedError
