"""Declarative scenes (TOML): the gas, the start, what to observe, the sources, the accuracy.

A scene file has these sections and keys (the scene TOML reference of the docs is generated from
this table, the constants below and the simulators' registry)::

    title = "..."
    [gas]        eps_n, eps_t, q: a number, a list, or {from, to, num[, log]}; they form a grid
    [initial]    r0 (number or "steady"), omega_zero (bool), cos2_0
    [observe]    steady = ["cos2", "r", "x"], coefficients = true, relaxation = true,
                 series = {tau = [...] or {from, to, num, log}, quantities = [...]}, histograms = true
    [theory]     methods = ["linear", "exact", "sonine1", "sonine2", "sonine3"],
                 coefficients = ["derived", "paper"], correlations = [true, false]
    [<simulator>]  one section per simulator (roughgas.sim.registry: [dsmc], [md], ...), with the
                 shared keys particles, tau, discard, seeds, step (eps_n/eps_t/q override the gas:
                 fewer points; without discard the planner chooses it from the theory's
                 relaxation) and the simulator's own keys (the MD's packing: a list sweeps it);
                 observe.spatial = ["g_contact", "pressure", "density", "vortex", "chaos"] asks for
                 what only the MD shows (and adds an MD with its defaults if there is no [md])
    [accuracy]   ode_rtol; cos2_stderr, r_stderr, r_rel_stderr (standard errors, the last
                 relative to r, of a simulation that takes targets, the DSMC: the planner
                 chooses N, the window and the discard); cos2_error, r_error (the error of
                 the answer itself, model error included, absolute for cos2 and relative for
                 r: the planner picks the source per point, roughgas.scenes.routing) and
                 max_seconds (refuse plans that cost more)
    [plot]       kind = "lines" | "map" | "map_r" | "series" | "coefficients" | "histogram" | "ratio",
                 x, y, by

Every validation error names the offending key and says what is allowed.  A Scene is immutable.

The allowed values:

``STATIC_SECTIONS``
    The sections beside the simulators' ({section: keys}, None for a top-level key);
    `sections` adds one per registered simulator, and so does ``SECTIONS``, read like a
    constant.
``THEORY_STEADY``
    The steady quantities every theory route gives: ``"cos2"``, ``"r"``, ``"x"``.
``STEADY``
    observe.steady: ``"cos2"``, ``"r"``, ``"x"`` (x of eq. (89)), and the fourth cumulants
    ``"a20"``, ``"a02"``, ``"a11"``, ``"cw2"`` that only a simulation measures (its
    ``<engine>_cumulants`` table).
``METHODS``
    theory.methods: ``"linear"``, ``"exact"`` (the paper's routes), ``"sonine1"`` ..
    ``"sonine3"`` (the Sonine closure of that level) and ``"atlas"`` (the DSMC atlas,
    interpolated: roughgas.atlas).
``SERIES``
    observe.series.quantities: ``"r"``, ``"cos2"``, ``"T"``, ``"R"``.
``PLOTS``
    plot.kind: ``"lines"``, ``"map"``, ``"map_r"``, ``"series"``, ``"coefficients"``,
    ``"histogram"``, ``"ratio"``, ``"packing"``.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import tomllib

from .. import parameters
from ..sim import CUMULANTS, SHARED_KEYS, Section, registry

__all__ = [
    "parse",
    "load",
    "Scene",
    "Grid",
    "Initial",
    "Observe",
    "Series",
    "Theory",
    "Accuracy",
    "Plot",
    "SceneError",
    "sections",
    "spatial_choices",
    "STATIC_SECTIONS",
    "STEADY",
    "THEORY_STEADY",
    "METHODS",
    "SERIES",
    "PLOTS",
]

STATIC_SECTIONS = {
    "title": None,
    "figure": None,
    "note": None,
    "gas": {"eps_n", "eps_t", "q"},
    "initial": {"r0", "omega_zero", "cos2_0"},
    "observe": {"steady", "coefficients", "relaxation", "series", "histograms", "spatial"},
    "theory": {"methods", "coefficients", "correlations"},
    "accuracy": {
        "ode_rtol",
        "cos2_stderr",
        "r_stderr",
        "r_rel_stderr",
        "cos2_error",
        "r_error",
        "max_seconds",
    },
    "plot": {"kind", "x", "y", "by"},
}
THEORY_STEADY = ("cos2", "r", "x")  # what every theory route gives
STEADY = (*THEORY_STEADY, *CUMULANTS)
# sonineL: the Sonine closure level L; atlas: the DSMC atlas, interpolated
METHODS = ("linear", "exact", "sonine1", "sonine2", "sonine3", "atlas")
SERIES = ("r", "cos2", "T", "R")
PLOTS = ("lines", "map", "map_r", "series", "coefficients", "histogram", "ratio", "packing")


class SceneError(ValueError):
    """A scene file is invalid: the message names the key and what is allowed.

    A ValueError, so ``python -m roughgas plan|run`` exits with status 2.
    """


def sections():
    """Return every section a scene may have, with its keys.

    The fixed sections (STATIC_SECTIONS) and one per registered simulator, with the shared
    keys (roughgas.sim.SHARED_KEYS) and the simulator's own.

    Returns
    -------
    dict
        {section: set of keys}, None for a top-level key (title, figure, note).

    Examples
    --------
    >>> from roughgas.scenes import scene
    >>> sorted(scene.sections()["gas"])
    ['eps_n', 'eps_t', 'q']
    >>> {"particles", "tau", "discard"} <= scene.sections()["dsmc"]
    True
    """
    out = dict(STATIC_SECTIONS)
    for eng in registry.engines():
        out[eng.name] = set(SHARED_KEYS) | set(eng.keys)
    return out


def spatial_choices():
    """Return the values observe.spatial allows: the observables only some simulator shows.

    Returns
    -------
    tuple of str
        Every registered engine's ``extra_observe`` (the MD's g_contact, pressure, ...).
    """
    return tuple(k for eng in registry.engines() for k in eng.extra_observe)


def __getattr__(name):  # SECTIONS, read like a constant, includes the registered simulators
    if name == "SECTIONS":
        return sections()
    raise AttributeError(name)


@dataclass(frozen=True)
class Grid:
    """The points of a scene: the outer product eps_n x eps_t x q.

    Parameters
    ----------
    eps_n : tuple of float
        Normal coefficients of restitution, each in [0, 1].
    eps_t : tuple of float
        Tangential coefficients of restitution, each in [-1, 1].
    q : tuple of float
        Reduced moments of inertia, each > 0.
    """

    eps_n: tuple
    eps_t: tuple
    q: tuple

    def arrays(self):
        """Return the grid as three flat arrays, eps_n varying slowest (ij order).

        Returns
        -------
        eps_n : numpy.ndarray
            One value per point.
        eps_t : numpy.ndarray
            One value per point.
        q : numpy.ndarray
            One value per point.
        """
        en, et, q = np.meshgrid(self.eps_n, self.eps_t, self.q, indexing="ij")
        return en.ravel(), et.ravel(), q.ravel()

    def points(self):
        """Return the points of the grid, in the order of `arrays`.

        Returns
        -------
        list of tuple
            (eps_n, eps_t, q) per point, as floats.
        """
        return [tuple(map(float, p)) for p in zip(*self.arrays())]

    def __len__(self):
        return len(self.eps_n) * len(self.eps_t) * len(self.q)


@dataclass(frozen=True)
class Initial:
    """The start of a scene's time evolution and simulations, the [initial] section.

    Parameters
    ----------
    r0 : float or str
        R/T at tau = 0, >= 0, or ``"steady"``: the exact theory's r_inf at each point; 0 with
        omega_zero.
    omega_zero : bool
        Start without spin.
    cos2_0 : float
        ``<cos^2 theta>`` at tau = 0 of the theory's evolution, in [0, 1] (1/3: uncorrelated;
        the simulations always start uncorrelated).
    """

    r0: float | str  # R/T at tau = 0, or "steady" (the exact theory's r_inf)
    omega_zero: bool
    cos2_0: float


@dataclass(frozen=True)
class Series:
    """What observe.series asks for: the times and quantities of the time evolution.

    Parameters
    ----------
    tau : tuple of float
        The times, in collisions per particle, each >= 0.
    quantities : tuple of str
        From SERIES: ``"r"``, ``"cos2"``, ``"T"``, ``"R"``.
    """

    tau: tuple
    quantities: tuple


@dataclass(frozen=True)
class Observe:
    """What a scene observes, the [observe] section.

    Parameters
    ----------
    steady : tuple of str
        Steady-state quantities, from STEADY: ``"cos2"``, ``"r"``, ``"x"`` and the
        simulations' cumulants ``"a20"``, ``"a02"``, ``"a11"``, ``"cw2"``.
    coefficients : bool
        The coefficients A ... B1 of eqs. (13), (15)-(18).
    relaxation : bool
        The relaxation a0, a1, a2, tau_rel of eqs. (97a), (rel_time).
    series : Series or None
        The time evolution, or None.
    histograms : bool
        The f(``|cos theta|``) of the speed classes (a simulation measures it).
    spatial : tuple of str, default ()
        Observables only some simulator shows (`spatial_choices`).
    """

    steady: tuple
    coefficients: bool
    relaxation: bool
    series: Series | None
    histograms: bool
    spatial: tuple = ()


@dataclass(frozen=True)
class Theory:
    """The theory a scene computes, the [theory] section.

    Parameters
    ----------
    methods : tuple of str
        Steady-state routes, from METHODS.
    coefficients : tuple of str
        ``"derived"`` (the coefficients derived again) and/or ``"paper"`` (as printed).
    correlations : tuple of bool
        For the time evolution: with (True) and/or without (False) the spin-velocity
        correlation.
    explicit : bool, default False
        Whether the scene lists theory.methods itself (its sources then win over the
        planner's choice for an error target, `Accuracy`).
    """

    methods: tuple
    coefficients: tuple
    correlations: tuple
    explicit: bool = False


@dataclass(frozen=True)
class Accuracy:
    """The accuracy a scene asks for, the [accuracy] section.

    Parameters
    ----------
    ode_rtol : float
        Relative tolerance of the time evolution's ODE solver, in [1e-13, 1e-2].
    cos2_stderr : float or None, default None
        Standard-error target of the steady cos2 of a simulation that takes targets, in
        [1e-9, 1].
    r_stderr : float or None, default None
        Standard-error target of the steady r, in [1e-9, 1].
    max_seconds : float or None, default None
        Refuse plans predicted to take longer, in [1e-3, 1e7] seconds.
    r_rel_stderr : float or None, default None
        Relative standard-error target of the steady r (a fraction of r), in [1e-9, 1]; r
        reaches 10^3 near the smooth limit, where an absolute target cannot be written.
    cos2_error : float or None, default None
        Target of the error of the answer itself, model error included: the absolute error
        of the steady cos2, in [1e-6, 1].  The planner picks per point the cheapest source
        that meets it (roughgas.scenes.routing): a theory route whose model error (from the
        atlas) meets it, else the DSMC at the target.  A scene that names its sources (an
        explicit theory.methods or a simulation section) keeps them: they win, nothing is
        routed, and the plan warns that the target only applies to a routed scene.
    r_error : float or None, default None
        The same for the steady r, relative to r, in [1e-6, 1].
    """

    ode_rtol: float
    cos2_stderr: float | None = None
    r_stderr: float | None = None
    max_seconds: float | None = None
    r_rel_stderr: float | None = None
    cos2_error: float | None = None
    r_error: float | None = None

    def targets(self, r_inf=None):
        """Return the standard-error targets that are set.

        Parameters
        ----------
        r_inf : float or None, default None
            The point's steady r, which turns ``r_rel_stderr`` into an absolute target (None:
            the relative target is left out).

        Returns
        -------
        dict
            {"cos2": stderr, "r": stderr}, only the targets that are set; for r the smaller
            of ``r_stderr`` and ``r_rel_stderr * r_inf``.
        """
        out = {k: v for k, v in (("cos2", self.cos2_stderr), ("r", self.r_stderr)) if v is not None}
        if self.r_rel_stderr is not None and r_inf is not None:
            out["r"] = min(out.get("r", math.inf), self.r_rel_stderr * r_inf)
        return out

    def asked(self):
        """Return the standard-error targets as written in the scene.

        Returns
        -------
        dict
            {key: value} of the keys ``cos2_stderr``, ``r_stderr``, ``r_rel_stderr`` that are set.
        """
        keys = ("cos2_stderr", "r_stderr", "r_rel_stderr")
        return {k: getattr(self, k) for k in keys if getattr(self, k) is not None}

    def errors(self):
        """Return the error targets of the answer that are set.

        Returns
        -------
        dict
            {"cos2": absolute error, "r": error relative to r}, only the targets set.
        """
        pairs = (("cos2", self.cos2_error), ("r", self.r_error))
        return {k: v for k, v in pairs if v is not None}


@dataclass(frozen=True)
class Plot:
    """The figure of a scene, the [plot] section.

    Parameters
    ----------
    kind : str
        From PLOTS; by default the first of the scene's observables that has a plot.
    x : str
        The x axis, ``"eps_t"`` by default.
    y : str
        The quantity plotted (for ``"lines"``: from THEORY_STEADY or ``"tau_rel"``).
    by : str
        The parameter that tells the curves apart, ``"eps_n"`` by default.
    """

    kind: str
    x: str
    y: str
    by: str


@dataclass(frozen=True)
class Scene:
    """A validated scene: everything the planner needs, immutable.

    Build it with `parse` or `load`.

    Parameters
    ----------
    title : str
        The title (default: the file's stem).
    path : str
        The scene file (``"<scene>"`` for a dictionary).
    grid : Grid
        The points of [gas].
    initial : Initial
        The start.
    observe : Observe
        What to observe.
    theory : Theory
        The theory to compute.
    sims : tuple of roughgas.sim.Section
        One section per simulator the scene calls for, in registry order.
    accuracy : Accuracy
        The accuracy asked for.
    plot : Plot
        The figure.
    note : str, default ""
        A note shown with the figure.
    """

    title: str
    path: str
    grid: Grid
    initial: Initial
    observe: Observe
    theory: Theory
    sims: tuple  # sim.Section per simulator the scene calls for, in registry order
    accuracy: Accuracy
    plot: Plot
    note: str = ""

    def section(self, name):
        """Return the simulation section of a simulator.

        Parameters
        ----------
        name : str
            The simulator's name, e.g. ``"dsmc"``.

        Returns
        -------
        roughgas.sim.Section or None
            Its section, or None if the scene does not call for it.
        """
        return next((s for s in self.sims if s.engine == name), None)


def _err(key, msg):
    raise SceneError(f"{key}: {msg}")


def _values(key, spec):
    """A number, a list of numbers, or {from, to, num[, log]} -> tuple of floats."""
    if isinstance(spec, bool):
        _err(key, "expected a number, a list of numbers or {from, to, num}")
    if isinstance(spec, (int, float)):
        return (float(spec),)
    if isinstance(spec, list):
        if not spec or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in spec):
            _err(key, "a list must hold at least one number, and only numbers")
        return tuple(float(v) for v in spec)
    if isinstance(spec, dict):
        extra = set(spec) - {"from", "to", "num", "log"}
        if extra or not {"from", "to", "num"} <= set(spec):
            _err(key, f"a range is {{from, to, num[, log]}}; got keys {sorted(spec)}")
        num = spec["num"]
        if not isinstance(num, int) or num < 1 or num > 10**7:
            _err(f"{key}.num", "must be an integer in [1, 1e7]")
        lo, hi = float(spec["from"]), float(spec["to"])
        if spec.get("log", False):
            if lo <= 0 or hi <= 0:
                _err(key, "a log range needs from > 0 and to > 0")
            return tuple(np.geomspace(lo, hi, num).tolist())
        return tuple(np.linspace(lo, hi, num).tolist())
    _err(key, f"expected a number, a list of numbers or {{from, to, num}}; got {type(spec).__name__}")


def _choices(key, value, allowed):
    vals = value if isinstance(value, list) else [value]
    for v in vals:
        if v not in allowed:
            _err(key, f"{v!r} is not allowed; choose from {', '.join(map(repr, allowed))}")
    return tuple(vals)


def _number(key, value, lo, hi, integer=False):
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or not (lo <= value <= hi) or not math.isfinite(value):
        kind = "an integer" if integer else "a number"
        _err(key, f"must be {kind} in [{lo:g}, {hi:g}]; got {value!r}")
    return value


def _grid(prefix, spec, fallback=None):
    vals = {}
    for k in ("eps_n", "eps_t", "q"):
        if k in spec:
            vals[k] = _values(f"{prefix}.{k}", spec[k])
        elif fallback is not None:
            vals[k] = getattr(fallback, k)
        else:
            _err(f"{prefix}.{k}", "required")
    for name, arr in vals.items():
        try:
            parameters.check(
                *[arr if k == name else 0.5 if k != "q" else 1.0 for k in ("eps_n", "eps_t", "q")]
            )
        except ValueError as exc:
            _err(f"{prefix}.{name}", str(exc))
    return Grid(**vals)


def _check_keys(data):
    allowed = sections()
    for key in data:
        if key not in allowed:
            _err(key, f"unknown section; allowed: {', '.join(allowed)}")
    for sec, keys in allowed.items():
        if keys is None or sec not in data:
            continue
        if not isinstance(data[sec], dict):
            _err(sec, "must be a table [" + sec + "]")
        for k in data[sec]:
            if k not in keys:
                _err(f"{sec}.{k}", f"unknown key; allowed in [{sec}]: {', '.join(sorted(keys))}")


def _initial(ini):
    omega_zero = bool(ini.get("omega_zero", False))
    r0 = 1.0
    if "r0" in ini:
        r0 = ini["r0"] if ini["r0"] == "steady" else float(_number("initial.r0", ini["r0"], 0, 1e300))
    cos2_0 = float(_number("initial.cos2_0", ini["cos2_0"], 0, 1)) if "cos2_0" in ini else 1.0 / 3.0
    return Initial(r0=0.0 if omega_zero else r0, omega_zero=omega_zero, cos2_0=cos2_0)


def _series(s):
    if not isinstance(s, dict) or "tau" not in s:
        _err("observe.series", "needs {tau = [...] or {from, to, num, log}, quantities = [...]}")
    extra = set(s) - {"tau", "quantities"}
    if extra:
        _err(f"observe.series.{sorted(extra)[0]}", "unknown key; allowed: tau, quantities")
    taus = _values("observe.series.tau", s["tau"])
    if min(taus) < 0:
        _err("observe.series.tau", "times must be >= 0")
    return Series(taus, _choices("observe.series.quantities", s.get("quantities", ["r", "cos2"]), SERIES))


def _observe(obs):
    if not obs:
        _err(
            "observe", "required: say what to observe (steady, coefficients, relaxation, series, histograms)"
        )
    return Observe(
        steady=_choices("observe.steady", obs.get("steady", []), STEADY),
        coefficients=bool(obs.get("coefficients", False)),
        relaxation=bool(obs.get("relaxation", False)),
        series=_series(obs["series"]) if "series" in obs else None,
        histograms=bool(obs.get("histograms", False)),
        spatial=_choices("observe.spatial", obs.get("spatial", []), spatial_choices()),
    )


def _theory(th):
    return Theory(
        methods=_choices("theory.methods", th.get("methods", ["linear"]), METHODS),
        coefficients=_choices(
            "theory.coefficients", th.get("coefficients", ["derived"]), ("derived", "paper")
        ),
        correlations=_choices("theory.correlations", th.get("correlations", [True]), (True, False)),
        explicit="methods" in th,
    )


def _sim(eng, d, grid, observe):
    """A simulator's section: the shared keys (defaults and limits from the engine) and its own."""
    name, df = eng.name, eng.defaults
    (plo, phi), (slo, shi) = eng.limits["particles"], eng.limits["step"]
    own = []
    for key, (default, parse_value) in eng.keys.items():
        try:
            own.append((key, parse_value(f"{name}.{key}", d.get(key, default))))
        except ValueError as exc:
            raise SceneError(str(exc)) from None
    out = Section(
        engine=name,
        grid=_grid(name, d, fallback=grid),
        particles=_number(f"{name}.particles", d.get("particles", df["particles"]), plo, phi, integer=True),
        tau=float(_number(f"{name}.tau", d.get("tau", df["tau"]), 1e-9, 1e9)),
        discard=float(_number(f"{name}.discard", d["discard"], 0, 1e9)) if "discard" in d else None,
        seeds=_number(f"{name}.seeds", d.get("seeds", df["seeds"]), 1, 1000, integer=True),
        step=float(_number(f"{name}.step", d.get("step", df["step"]), slo, shi)),
        own=tuple(own),
    )
    if out.discard is not None and out.discard >= out.tau:
        _err(f"{name}.discard", f"must be < {name}.tau = {out.tau:g}")
    extra = set(eng.extra_observe) & set(observe.spatial)
    if not (observe.histograms or observe.steady or observe.series is not None or extra):
        words = ", ".join(("steady", "series", "histograms", *(["spatial"] if eng.extra_observe else [])))
        _err(name, f"a {eng.title} source needs one of the observables {words}")
    return out


def _sims(data, grid, observe):
    return tuple(
        _sim(eng, data.get(eng.name, {}), grid, observe)
        for eng in registry.engines()
        if eng.name in data or eng.implied(observe)
    )


def _accuracy(acc, sims, observe):
    vals = {"ode_rtol": float(_number("accuracy.ode_rtol", acc.get("ode_rtol", 1e-9), 1e-13, 1e-2))}
    takers = [s.engine for s in sims if registry.get(s.engine).targets]
    for k in ("cos2_stderr", "r_stderr", "r_rel_stderr"):
        if k in acc:
            vals[k] = float(_number(f"accuracy.{k}", acc[k], 1e-9, 1.0))
            if not takers:
                able = [e.name for e in registry.engines() if e.targets]
                _err(f"accuracy.{k}", f"a standard-error target needs a [{'] or ['.join(able)}] source")
            quantity = k.split("_")[0]
            if quantity not in observe.steady:
                _err(
                    f"accuracy.{k}",
                    f"targets the steady mean of {quantity}: add {quantity!r} to observe.steady",
                )
    for k in ("cos2_error", "r_error"):
        if k in acc:
            vals[k] = float(_number(f"accuracy.{k}", acc[k], 1e-6, 1.0))
            quantity = k.split("_")[0]
            if quantity not in observe.steady:
                _err(f"accuracy.{k}", f"targets the steady {quantity}: add {quantity!r} to observe.steady")
    if "max_seconds" in acc:
        vals["max_seconds"] = float(_number("accuracy.max_seconds", acc["max_seconds"], 1e-3, 1e7))
    return Accuracy(**vals)


# plot kind -> (what it needs, as a predicate on the scene, and the words for the error)
_PLOT_NEEDS = {
    "lines": (
        lambda s: bool(s.observe.steady) or s.observe.relaxation,
        "observe.steady or observe.relaxation",
    ),
    "map": (lambda s: {"cos2", "r"} <= set(s.observe.steady), 'observe.steady = ["cos2", "r"]'),
    "map_r": (lambda s: {"cos2", "r"} <= set(s.observe.steady), 'observe.steady = ["cos2", "r"]'),
    "series": (lambda s: s.observe.series is not None, "observe.series"),
    "coefficients": (lambda s: s.observe.coefficients, "observe.coefficients = true"),
    "histogram": (lambda s: s.observe.histograms, "observe.histograms = true"),
    "ratio": (
        lambda s: s.observe.series is not None and set(s.theory.correlations) == {True, False},
        "observe.series and theory.correlations = [true, false]",
    ),
    "packing": (
        lambda s: s.section("md") is not None and bool(s.observe.spatial),
        "an [md] source and observe.spatial",
    ),
}


def _default_plot(observe):
    """The plot a scene without [plot] gets: the first of its observables that has one."""
    if observe.spatial:
        return "packing", "cos2"
    if observe.steady or observe.relaxation:
        shown = [k for k in observe.steady if k in THEORY_STEADY]
        return "lines", ("cos2" if "cos2" in shown else (shown or ["tau_rel"])[0])
    if observe.series is not None:
        return "series", "cos2"
    return ("coefficients" if observe.coefficients else "histogram"), "cos2"


def _plot(pl, observe):
    default_kind, default_y = _default_plot(observe)
    kind = _choices("plot.kind", pl.get("kind", default_kind), PLOTS)[0]
    y = pl.get("y", default_y)
    if kind == "lines" and y not in (*THEORY_STEADY, "tau_rel"):
        allowed = ", ".join(map(repr, (*THEORY_STEADY, "tau_rel")))
        _err("plot.y", f"{y!r} is not allowed; choose from {allowed}")
    if kind == "lines" and y in THEORY_STEADY and y not in observe.steady:
        _err("plot.y", f"{y!r} is not observed; add it to observe.steady")
    if kind == "lines" and y == "tau_rel" and not observe.relaxation:
        _err("plot.y", "'tau_rel' needs observe.relaxation = true")
    return Plot(kind=kind, x=pl.get("x", "eps_t"), y=y, by=pl.get("by", "eps_n"))


def parse(data, path="<scene>"):
    """Validate a scene dictionary, as loaded from TOML, and return its Scene.

    Checks every section and key (the table of the module docstring): unknown ones, values out
    of range (eps_n, eps_t, q as in roughgas.parameters.check), simulation sections without
    an observable, accuracy targets without a simulator that takes them, and a plot kind the
    scene cannot draw.

    Parameters
    ----------
    data : dict
        The scene, as tomllib.loads returns it.
    path : str or pathlib.Path, default "<scene>"
        Where it came from: the default title is its stem.

    Returns
    -------
    Scene
        The validated scene.

    Raises
    ------
    SceneError
        On the first invalid entry; the message names the key (e.g. ``gas.eps_t`` or
        ``observe.steady``) and what is allowed.

    See Also
    --------
    load : Read and validate a scene file.

    Examples
    --------
    >>> from roughgas.scenes.scene import parse
    >>> sc = parse({"gas": {"eps_n": 0.9, "eps_t": [0.0, 0.5], "q": 0.4},
    ...             "observe": {"steady": ["cos2", "r"]}})
    >>> sc.grid.points(), sc.plot.kind, sc.sims
    ([(0.9, 0.0, 0.4), (0.9, 0.5, 0.4)], 'lines', ())
    >>> parse({"gas": {"eps_n": 0.9, "eps_t": 1.5, "q": 0.4}, "observe": {"steady": ["r"]}})
    Traceback (most recent call last):
    ...
    roughgas.scenes.scene.SceneError: gas.eps_t: eps_t must be in [-1, 1]; got ...
    """
    _check_keys(data)
    if "gas" not in data:
        _err("gas", "required: [gas] with eps_n, eps_t and q")
    grid = _grid("gas", data["gas"])
    observe = _observe(data.get("observe", {}))
    sims = _sims(data, grid, observe)
    if observe.histograms and not any("histograms" in registry.get(s.engine).tables for s in sims):
        able = [e.name for e in registry.engines() if "histograms" in e.tables]
        _err("observe.histograms", f"f(|cos theta|) needs a [{'] or ['.join(able)}] source")
    measured = [k for k in observe.steady if k in CUMULANTS]
    if measured and not any(f"{s.engine}_cumulants" in registry.get(s.engine).tables for s in sims):
        able = [e.name for e in registry.engines() if f"{e.name}_cumulants" in e.tables]
        _err(
            "observe.steady",
            f"{measured[0]!r} is measured by a simulation: add a [{'] or ['.join(able)}] source",
        )
    sc = Scene(
        title=str(data.get("title", Path(path).stem)),
        path=str(path),
        grid=grid,
        initial=_initial(data.get("initial", {})),
        observe=observe,
        theory=_theory(data.get("theory", {})),
        sims=sims,
        accuracy=_accuracy(data.get("accuracy", {}), sims, observe),
        plot=_plot(data.get("plot", {}), observe),
        note=str(data.get("note", "")),
    )
    fits, needs = _PLOT_NEEDS[sc.plot.kind]
    if not fits(sc):
        _err("plot.kind", f"{sc.plot.kind!r} needs {needs}")
    return sc


def load(path):
    """Read and validate a TOML scene file.

    Parameters
    ----------
    path : str or pathlib.Path
        The scene file, e.g. ``scenes/fig02-cos2-eps_t.toml``.

    Returns
    -------
    Scene
        The validated scene; its default title is the file's stem.

    Raises
    ------
    SceneError
        If the file does not exist, is not valid TOML, or is not a valid scene (`parse`).

    See Also
    --------
    parse : Validate a scene dictionary.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from roughgas.scenes.scene import load
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "my-scene.toml"
    >>> _ = path.write_text('[gas]\\neps_n = 0.9\\neps_t = {from = -1, to = 1, num = 5}\\nq = 0.4\\n'
    ...                     '[observe]\\nsteady = ["cos2"]\\n')
    >>> sc = load(path)
    >>> sc.title, len(sc.grid), sc.observe.steady
    ('my-scene', 5, ('cos2',))
    """
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"{path}: no such scene file")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"{path}: not valid TOML: {exc}") from None
    return parse(data, path)
