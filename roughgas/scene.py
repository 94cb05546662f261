"""Declarative scenes (TOML): the gas, the start, what to observe, the sources, the accuracy.

    title = "..."
    [gas]        eps_n, eps_t, q: a number, a list, or {from, to, num}; together they form a grid
    [initial]    r0 (number or "steady"), omega_zero (bool), cos2_0
    [observe]    steady = ["cos2", "r", "x"], coefficients = true, relaxation = true,
                 series = {tau = [...] or {from, to, num, log}, quantities = [...]}, histograms = true
    [theory]     methods = ["linear", "exact"], coefficients = ["derived", "paper"],
                 correlations = [true, false]
    [dsmc]       particles, tau, discard, seeds, step; eps_n/eps_t/q override the gas (fewer points)
    [accuracy]   ode_rtol; cos2_stderr, r_stderr (DSMC standard errors: the planner chooses N and the
                 averaging window) and max_seconds (refuse targets that cost more)
    [plot]       kind = "lines" | "map" | "map_r" | "series" | "coefficients" | "histogram" | "ratio",
                 x, y, by

Every validation error names the offending key and says what is allowed.
"""

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import tomllib

import generated

SECTIONS = {
    "title": None,
    "figure": None,
    "note": None,
    "gas": {"eps_n", "eps_t", "q"},
    "initial": {"r0", "omega_zero", "cos2_0"},
    "observe": {"steady", "coefficients", "relaxation", "series", "histograms"},
    "theory": {"methods", "coefficients", "correlations"},
    "dsmc": {"eps_n", "eps_t", "q", "particles", "tau", "discard", "seeds", "step"},
    "accuracy": {"ode_rtol", "cos2_stderr", "r_stderr", "max_seconds"},
    "plot": {"kind", "x", "y", "by"},
}
STEADY = ("cos2", "r", "x")
SERIES = ("r", "cos2", "T", "R")
PLOTS = ("lines", "map", "map_r", "series", "coefficients", "histogram", "ratio")


class SceneError(ValueError):
    """A scene file is invalid; the message names the key and what is allowed."""


@dataclass
class Scene:
    title: str
    path: str
    grid: dict  # eps_n, eps_t, q as 1-d arrays
    initial: dict
    observe: dict
    theory: dict
    dsmc: dict | None
    accuracy: dict
    plot: dict
    note: str = ""
    raw: dict = field(default_factory=dict)


def _err(key, msg):
    raise SceneError(f"{key}: {msg}")


def _values(key, spec):
    """A number, a list of numbers, or {from, to, num[, log]} -> 1-d float array."""
    if isinstance(spec, bool):
        _err(key, "expected a number, a list of numbers or {from, to, num}")
    if isinstance(spec, (int, float)):
        return np.array([float(spec)])
    if isinstance(spec, list):
        if not spec or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in spec):
            _err(key, "a list must hold at least one number, and only numbers")
        return np.array(spec, dtype=float)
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
            return np.geomspace(lo, hi, num)
        return np.linspace(lo, hi, num)
    _err(key, f"expected a number, a list of numbers or {{from, to, num}}; got {type(spec).__name__}")


def _choices(key, value, allowed):
    vals = value if isinstance(value, list) else [value]
    for v in vals:
        if v not in allowed:
            _err(key, f"{v!r} is not allowed; choose from {', '.join(map(repr, allowed))}")
    return vals


def _number(key, value, lo, hi, integer=False):
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or not (lo <= value <= hi) or not math.isfinite(value):
        kind = "an integer" if integer else "a number"
        _err(key, f"must be {kind} in [{lo:g}, {hi:g}]; got {value!r}")
    return value


def _check_gas(prefix, grid):
    for name, arr in grid.items():
        try:
            generated.check_parameters(
                *[arr if k == name else 0.5 if k != "q" else 1.0 for k in ("eps_n", "eps_t", "q")]
            )
        except ValueError as exc:
            _err(f"{prefix}.{name}", str(exc))


def parse(data, path="<scene>"):
    """Validate a scene dictionary (as loaded from TOML) and return a Scene."""
    for key in data:
        if key not in SECTIONS:
            _err(key, f"unknown section; allowed: {', '.join(SECTIONS)}")
    for sec, keys in SECTIONS.items():
        if keys is None or sec not in data:
            continue
        if not isinstance(data[sec], dict):
            _err(sec, "must be a table [" + sec + "]")
        for k in data[sec]:
            if k not in keys:
                _err(f"{sec}.{k}", f"unknown key; allowed in [{sec}]: {', '.join(sorted(keys))}")
    if "gas" not in data:
        _err("gas", "required: [gas] with eps_n, eps_t and q")
    gas = data["gas"]
    grid = {}
    for k in ("eps_n", "eps_t", "q"):
        if k not in gas:
            _err(f"gas.{k}", "required")
        grid[k] = _values(f"gas.{k}", gas[k])
    _check_gas("gas", grid)
    ini = data.get("initial", {})
    initial = {"r0": 1.0, "omega_zero": bool(ini.get("omega_zero", False)), "cos2_0": 1.0 / 3.0}
    if "r0" in ini:
        initial["r0"] = ini["r0"] if ini["r0"] == "steady" else _number("initial.r0", ini["r0"], 0, 1e300)
    if "cos2_0" in ini:
        initial["cos2_0"] = _number("initial.cos2_0", ini["cos2_0"], 0, 1)
    if initial["omega_zero"]:
        initial["r0"] = 0.0
    obs = data.get("observe", {})
    if not obs:
        _err(
            "observe", "required: say what to observe (steady, coefficients, relaxation, series, histograms)"
        )
    observe = {
        "steady": _choices("observe.steady", obs.get("steady", []), STEADY),
        "coefficients": bool(obs.get("coefficients", False)),
        "relaxation": bool(obs.get("relaxation", False)),
        "histograms": bool(obs.get("histograms", False)),
        "series": None,
    }
    if "series" in obs:
        s = obs["series"]
        if not isinstance(s, dict) or "tau" not in s:
            _err("observe.series", "needs {tau = [...] or {from, to, num, log}, quantities = [...]}")
        extra = set(s) - {"tau", "quantities"}
        if extra:
            _err(f"observe.series.{sorted(extra)[0]}", "unknown key; allowed: tau, quantities")
        taus = _values("observe.series.tau", s["tau"])
        if np.any(taus < 0):
            _err("observe.series.tau", "times must be >= 0")
        observe["series"] = {
            "tau": taus,
            "quantities": _choices("observe.series.quantities", s.get("quantities", ["r", "cos2"]), SERIES),
        }
    th = data.get("theory", {})
    theory = {
        "methods": _choices("theory.methods", th.get("methods", ["linear"]), ("linear", "exact")),
        "coefficients": _choices(
            "theory.coefficients", th.get("coefficients", ["derived"]), ("derived", "paper")
        ),
        "correlations": _choices("theory.correlations", th.get("correlations", [True]), (True, False)),
    }
    dsmc = None
    if "dsmc" in data:
        d = data["dsmc"]
        dgrid = {k: _values(f"dsmc.{k}", d[k]) if k in d else grid[k] for k in ("eps_n", "eps_t", "q")}
        _check_gas("dsmc", dgrid)
        dsmc = {
            "grid": dgrid,
            "particles": _number("dsmc.particles", d.get("particles", 100_000), 2, 10**9, integer=True),
            "tau": float(_number("dsmc.tau", d.get("tau", 60.0), 1e-9, 1e9)),
            "discard": float(_number("dsmc.discard", d.get("discard", 0.0), 0, 1e9)),
            "seeds": _number("dsmc.seeds", d.get("seeds", 1), 1, 1000, integer=True),
            "step": float(_number("dsmc.step", d.get("step", 0.5), 1e-6, 2.0)),
        }
        if dsmc["discard"] >= dsmc["tau"]:
            _err("dsmc.discard", f"must be < dsmc.tau = {dsmc['tau']:g}")
        if observe["histograms"] is False and not observe["steady"] and observe["series"] is None:
            _err("dsmc", "a DSMC source needs a steady, series or histograms observable")
    elif observe["histograms"]:
        _err("observe.histograms", "f(|cos theta|) needs a [dsmc] source")
    acc = data.get("accuracy", {})
    accuracy = {"ode_rtol": float(_number("accuracy.ode_rtol", acc.get("ode_rtol", 1e-9), 1e-13, 1e-2))}
    for k in ("cos2_stderr", "r_stderr"):
        if k in acc:
            accuracy[k] = float(_number(f"accuracy.{k}", acc[k], 1e-9, 1.0))
            if "dsmc" not in data:
                _err(f"accuracy.{k}", "a DSMC standard error needs a [dsmc] source")
    if "max_seconds" in acc:
        accuracy["max_seconds"] = float(_number("accuracy.max_seconds", acc["max_seconds"], 1e-3, 1e7))
    pl = data.get("plot", {})
    plot = {
        "kind": _choices("plot.kind", pl.get("kind", "lines"), PLOTS)[0],
        "x": pl.get("x", "eps_t"),
        "y": pl.get("y", "cos2"),
        "by": pl.get("by", "eps_n"),
    }
    title = data.get("title", Path(path).stem)
    return Scene(
        title=str(title),
        path=str(path),
        grid=grid,
        initial=initial,
        observe=observe,
        theory=theory,
        dsmc=dsmc,
        accuracy=accuracy,
        plot=plot,
        note=str(data.get("note", "")),
        raw=data,
    )


def load(path):
    """Read and validate a TOML scene file."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"{path}: no such scene file")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"{path}: not valid TOML: {exc}") from None
    return parse(data, path)
