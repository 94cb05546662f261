"""The reading of a scene: a dictionary, as loaded from TOML, or a TOML file, validated section by
section into a Scene (`parse`, `load`); every error names the key and what is allowed.

Part of roughgas.scenes.scene, which re-exports `parse` and `load` and documents them: no public
API of its own (``__all__`` is empty).
"""

import math
from pathlib import Path

import numpy as np
import tomllib

from .. import parameters
from ..sim import CUMULANTS, Section, registry
from .parts import Accuracy, Grid, Initial, Observe, Plot, Scene, Series, Theory
from .schema import METHODS, PLOTS, SERIES, STEADY, THEORY_STEADY, SceneError, sections, spatial_choices

__all__ = []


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
