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

``SHARED_KEYS``
    The keys of every simulation section, beside the engine's own: ``eps_n``, ``eps_t``, ``q``
    (override the scene's [gas]: fewer points), ``particles``, ``tau``, ``discard``, ``seeds``,
    ``step``; their defaults and limits are the engine's `Engine.defaults` and `Engine.limits`.
"""

import hashlib
import inspect
import json
from dataclasses import dataclass, fields
from pathlib import Path
from typing import ClassVar

__all__ = ["SHARED_KEYS", "Engine", "Section", "SimStep"]

# the keys of every simulation section, beside the engine's own (defaults: Engine.defaults,
# bounds: Engine.limits)
SHARED_KEYS = ("eps_n", "eps_t", "q", "particles", "tau", "discard", "seeds", "step")


@dataclass(frozen=True, kw_only=True)
class SimStep:
    """One simulation run: a point, a seed number and everything the run depends on.

    Engines subclass it with their own inputs (declared fields) and bump SCHEMA when the meaning
    of a stored step changes.  predicted_seconds, kernel_seconds, budget and target describe
    the step; they are not inputs (`inputs` leaves them out).  Time is the paper's
    tau = omega_E t, the collisions per particle of eq. (12).  A step is immutable and carries
    everything it needs, so it runs anywhere (roughgas.scenes.executors) and is stored under
    its `key` (roughgas.scenes.store).

    Parameters
    ----------
    point : tuple of float
        (eps_n, eps_t, q), validated.
    seed : int
        The seed number, 0 .. seeds - 1 (the random stream is `random_seed`).
    particles : int
        Number of particles N, within the engine's limits.
    tau : float
        Length of the run in collisions per particle, > 0.
    discard : float
        The transient left out of the steady means, in [0, tau).
    step : float
        The tau between two sampling instants (the DSMC's sweep), > 0.
    r0 : float
        The initial R/T, >= 0.
    omega_zero : bool
        Start without spin.
    observe : tuple of str
        The steady means to compute (``"r"``, ``"cos2"``, ...); () for none.
    series : tuple of float
        The tau values to report, () for none.
    histogram : bool
        Whether to measure f(``|cos theta|``) at the end.
    target : tuple, default ()
        ((quantity, standard error), ...) the planner chose N and the window for.
    predicted_seconds : float, default 0.0
        Predicted in-process seconds, including kernel_seconds.
    kernel_seconds : float, default 0.0
        The kernel load, paid by the first step of its engine in a process.
    budget : tuple, default ()
        One roughgas.scenes.budget.Budget per observed steady quantity.

    Attributes
    ----------
    engine : str
        The engine's name (a class variable): the step kind, the scene section.
    SCHEMA : int
        The version of the step's meaning (a class variable): a stored step of another schema
        runs again.
    VARIANT : tuple of str
        The engine's own fields that tell the steps of one point and seed apart (a class
        variable), e.g. the MD's ``("packing",)``.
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
        """The step kind: the engine's name."""
        return self.engine

    def inputs(self):
        """Return everything the run depends on, and nothing it does not, as JSON-ready values.

        A stored step is reused only if its inputs equal these (roughgas.scenes.store).

        Returns
        -------
        dict
            Every field except predicted_seconds, kernel_seconds, budget and target; tuples
            become lists.
        """
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        for k in ("predicted_seconds", "kernel_seconds", "budget", "target"):
            d.pop(k)
        return json.loads(json.dumps(d))

    def identity(self):
        """Return what names the step in a store: its engine, point, seed number and variant.

        Returns
        -------
        dict
            ``engine``, ``point`` (a list), ``seed`` and the VARIANT fields.
        """
        return {
            "engine": self.engine,
            "point": list(self.point),
            "seed": self.seed,
            **{k: getattr(self, k) for k in self.VARIANT},
        }

    @property
    def key(self):
        """The step's name in a store: 16 hex digits of a SHA-256 of its `identity`.

        Stable across refactors of the step's fields, since the identity does not name them.
        """
        return hashlib.sha256(json.dumps(self.identity(), sort_keys=True).encode()).hexdigest()[:16]

    @property
    def random_seed(self):
        """The run's seed: a 63-bit hash of its point, seed number and variant.

        Points draw independent streams, and a step gives the same run wherever and whenever
        it runs (any executor, any order); `seed_suffix` adds the engine's variant.
        """
        p = self.point
        text = f"{p[0]!r},{p[1]!r},{p[2]!r}|{self.seed}" + self.seed_suffix()
        return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "little") >> 1

    def seed_suffix(self):
        """Return the engine's addition to the text `random_seed` hashes.

        Engines with variants override it (the MD adds its packing), so that the steps of one
        point and seed draw independent streams.

        Returns
        -------
        str
            ``""`` for the base step.
        """
        return ""

    def run_args(self):
        """Return the keyword arguments of a simulator's simulate() that every step fixes the same way.

        Returns
        -------
        dict
            ``particles``, ``tau``, ``discard``, ``seed`` (the `random_seed`), ``r0``,
            ``omega_zero``, ``step`` and ``progress=False``.
        """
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
        """The averaging window tau - discard, in collisions per particle."""
        return self.tau - self.discard

    @property
    def what(self):
        """One line that says what the step runs: engine, point, N, tau, discard, seed, outputs."""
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
        """Return the step as ``python -m roughgas plan --json`` prints it.

        Returns
        -------
        dict
            ``point``, ``particles``, ``tau``, ``discard``, ``window``, ``seed``, ``key``, the
            VARIANT fields, ``target`` (if any) and ``budget`` ({quantity: budget as a dict}).
        """
        row = {
            "point": list(self.point),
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
    """A validated simulation section of a scene: the shared keys plus the engine's own.

    Built by roughgas.scenes.scene from a [<simulator>] table, with the engine's defaults and
    limits; the planner makes one step per (point, variant, seed) of it.

    Parameters
    ----------
    engine : str
        The simulator's name (the section's name).
    grid : roughgas.scenes.scene.Grid
        The points it simulates: the scene's [gas], or its own eps_n, eps_t, q.
    particles : int
        Number of particles N, within the engine's limits.
    tau : float
        Length of a run in collisions per particle, in [1e-9, 1e9].
    discard : float or None
        The transient left out, in [0, tau); None: the planner chooses it from the theory's
        relaxation.
    seeds : int
        Independent runs per point, in [1, 1000].
    step : float
        The tau between two sampling instants, within the engine's limits.
    own : tuple, default ()
        ((key, value), ...) of the engine's own keys, parsed.
    """

    engine: str
    grid: object  # scene.Grid: the points it simulates
    particles: int
    tau: float
    discard: float | None  # None: the planner chooses it from the theory's relaxation
    seeds: int
    step: float
    own: tuple = ()  # ((key, value), ...) of the engine's own keys

    def get(self, key):
        """Return the value of one of the engine's own keys.

        Parameters
        ----------
        key : str
            One of the engine's own keys (`Engine.keys`).

        Returns
        -------
        object
            Its parsed value.

        Raises
        ------
        KeyError
            If the engine has no such key.
        """
        return dict(self.own)[key]


class Engine:
    """The engine protocol: all that the scene workflow knows of a simulator.

    Subclasses set the class attributes and override the methods; the defaults suit a
    simulator of steady means without variants.  `calibrate`, `seconds` and `execute` have no
    default.  One instance, ``ENGINE`` in the simulator's ``engine.py``, is found by
    roughgas.sim.registry (see the module docstring and the developer guide).

    Attributes
    ----------
    name : str
        The scene section [name], the step kind and the tables' prefix; unique.
    title : str
        The simulator's name in messages and in the docs.
    step_type : type
        The engine's SimStep subclass.
    defaults : dict
        Defaults of the shared keys ``particles``, ``tau``, ``step``, ``seeds``.
    limits : dict
        (lower, upper) of ``particles`` and ``step``.
    keys : dict
        The engine's own keys: key -> (default, parse), parse(key, value) returning the
        parsed value or raising ValueError naming the key.
    observables : tuple of str
        The steady means it can compute (of roughgas.sim.OBSERVABLES and its own).
    extra_observe : tuple of str
        observe.spatial entries only this engine serves.
    targets : bool
        Whether accuracy targets may choose its N and window.
    min_particles : int
        The least N a target may choose.
    quick_particles : int
        The N of the quick preset.
    threaded : bool
        Whether its kernels run on numba's threads: the cost model then follows the machine
        with the threaded baseline (roughgas.scenes.baseline), else with the serial one.
    tables : dict
        Table name -> its columns, for every table `execute` returns.
    """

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
    threaded: bool = False  # kernels on numba's threads: the cost model's threaded baseline
    tables: dict = {}  # table name -> columns

    def implied(self, observe):
        """Tell whether a scene's [observe] calls for this engine even without its section.

        The MD's answer is yes for an observe.spatial entry only it serves.

        Parameters
        ----------
        observe : roughgas.scenes.scene.Observe
            The scene's validated [observe].

        Returns
        -------
        bool
            True if the scene needs this engine with its defaults; False by default.
        """
        return False

    def max_particles(self):
        """Return the largest N that fits in this machine's memory.

        An accuracy target never chooses more.

        Returns
        -------
        int
            The number of particles; 10**10 (no limit) by default.
        """
        return 10**10

    def warm(self):
        """Load (or compile) the engine's kernels, as a step would the first time in a process.

        The cost model times it in a fresh process as the engine's `kernel_seconds`; the
        default does nothing (no compiled kernels).
        """

    def variants(self, section):
        """Return the own inputs that tell the steps of one point and seed apart.

        The planner makes one step per (point, variant, seed); the MD has one variant per
        packing of its section.

        Parameters
        ----------
        section : Section
            The scene's validated section of this engine.

        Returns
        -------
        list of dict
            One {field: value} per variant, the fields of the engine's VARIANT; ``[{}]`` (one
            step per point and seed) by default.
        """
        return [{}]

    def own_inputs(self, scene, section, variant):
        """Return further own step fields derived from the scene.

        E.g. the MD's spatial observables, from the scene's observe.spatial.

        Parameters
        ----------
        scene : roughgas.scenes.scene.Scene
            The validated scene.
        section : Section
            The scene's section of this engine.
        variant : dict
            One of the `variants` of the section.

        Returns
        -------
        dict
            {field: value} of the engine's step_type; {} by default.
        """
        return {}

    def calibrate(self, threads=None):
        """Measure this engine's cost constants on this machine.

        Called once per machine, numba threads, library versions and engine source (the cost
        model caches the result, roughgas.scenes.cost); should take a few seconds.

        Parameters
        ----------
        threads : int or None, default None
            The numba threads to measure with (None: the current setting).

        Returns
        -------
        dict
            JSON-ready constants, read back by `seconds` and `kernel_seconds`.

        Raises
        ------
        NotImplementedError
            If the engine does not override it.
        """
        raise NotImplementedError

    def seconds(self, params, step):
        """Predict the in-process seconds of a step, without the kernel load.

        Parameters
        ----------
        params : dict
            The constants `calibrate` returned.
        step : SimStep
            A step of this engine (its step_type).

        Returns
        -------
        float
            Predicted seconds, >= 0.

        Raises
        ------
        NotImplementedError
            If the engine does not override it.
        """
        raise NotImplementedError

    def kernel_seconds(self, params):
        """Return the one-off load of the engine's compiled kernels in a fresh process.

        Parameters
        ----------
        params : dict
            The constants `calibrate` returned.

        Returns
        -------
        float
            Seconds: ``params["kernel"]``, 0.0 if absent.
        """
        return float(params.get("kernel", 0.0))

    def sources(self):
        """Return the files whose change invalidates a calibration.

        The cost model hashes them into the key of its cache (roughgas.scenes.cost).

        Returns
        -------
        list of pathlib.Path
            Every ``*.py`` of the folder of the engine's module, sorted.
        """
        return sorted(Path(inspect.getfile(type(self))).parent.glob("*.py"))

    def execute(self, step):
        """Run one step and return its table rows.

        A function of the step alone: its random streams come from ``step.random_seed``, so
        it gives the same rows in any process.  A run-time invariant that fails raises
        roughgas.sim.SelfCheckError.

        Parameters
        ----------
        step : SimStep
            A step of this engine (its step_type).

        Returns
        -------
        dict
            {table name: [row, ...]}, each row a dict with the columns of that table in
            `tables`.

        Raises
        ------
        NotImplementedError
            If the engine does not override it.
        """
        raise NotImplementedError
