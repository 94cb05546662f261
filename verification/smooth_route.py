"""A smooth-side route (issue 22, part 2): a prototype, measured at the 34 points of reports/verification.md.

Why the polynomial closures fail there (verification/quasi_smooth.py): far in the tail one collision
multiplies a spin's w~^2 by 1 - eps (2 - eps) sin^2 theta, a Kesten process whose tail exponent s
(P(w~^2 > k) ~ k^-s) drops below 2 exactly where level 1's a02 self-rate turns non-negative
(`kesten_map`): the Maxwell-like spin dynamics has no finite fourth moment, so no Sonine coefficient
a02 can be steady.  The tail is finite only because a large spin kicks its own velocity
(c^2 ~ lambda sin^2 theta w~^2, lambda = eta_t^2 r/q) and so collides more often.

The prototype (`steady`): level 3 of derivation/sonine.py with the spin marginal's shape supplied
instead of solved, its two equations (da02, db01) dropped and a02, b01 pinned:
- a02 from the local-Kesten tail (`tail_a02`): the local exponent s(x) solves
  zeta s = nu(x) (1 - <(1 - eps (2 - eps) sin^2 theta)^s>), nu(x) the hard-sphere collision rate of a
  particle of reduced speed^2 c_th^2 + (2/3) lambda x (c_th Maxwellian), normalised to 1; the survival
  function is the Maxwellian's up to where its log-slope reaches s(x), then exp(-int s(x)/x dx);
  a02 = (3/5) <x^2>/<x>^2 - 1 (scale-free), iterated with the closure's own r and cos2;
- b01 = 0.
The hybrid route uses level 3 where the runtime finds a physical root and the prototype elsewhere.
"""

import hashlib
import inspect
import json
from functools import cache
from pathlib import Path

import numpy as np
from scipy.optimize import root

import derivation.sonine_moments
import generated
from derivation import sonine as so
from roughgas import sonine as runtime
from roughgas import theory
from roughgas.parameters import etas

from . import quasi_smooth
from .cache import cached
from .quasi_smooth import tail_a02, tail_exponent, tail_fractions

ROOT = Path(__file__).resolve().parent.parent
NAMES = ("a20", "a02", "a11", "a00", "b10", "b01")


@cache
def _residual(pinned):
    """(free coefficients, f): f(eta_n, eta_t, q, r, *NAMES) = [dln r, d(free)] of level 3, from the
    emitted generated.sonine3_rates (derivation/sonine.py's level 3, fresh byte for byte)."""
    free = [k for k in NAMES if k not in pinned]

    def f(*args):
        out = generated.sonine3_rates(*args)
        return [out["dlnR"] - out["dlnT"]] + [out["d" + k] for k in free]

    return free, f


def cos2_of(v):
    """<cos^2 theta> = 1/3 + (a00 - b10 - b01)/5 (reports/sonine.md)."""
    return 1 / 3 + (v["a00"] - v["b10"] - v["b01"]) / 5


def solve_pinned(point, pinned, start=None):
    """Level 3 with the coefficients in `pinned` fixed: (r, {coefficient: value}) or None."""
    free, f = _residual(tuple(sorted(pinned)))
    hn, ht = (float(v) for v in etas(*point)[:2])
    r0 = float(theory.steady_state(*point, method="exact").r)

    def values(y):
        return {**{k: 0.0 for k in NAMES}, **pinned, **dict(zip(free, y[1:]))}

    def F(y):
        return np.array(f(hn, ht, point[2], np.exp(y[0]), *(values(y)[k] for k in NAMES)), float)

    starts = [start] if start is not None else []
    starts += [np.r_[np.log(r0), np.zeros(len(free))], np.r_[np.log(r0) + 0.1, 0.1 * np.ones(len(free))]]
    for s0 in starts:
        sol = root(F, s0, method="hybr")
        # hybr reports "no progress" when it starts on an exact root (the elastic rough equilibrium)
        converged = sol.success or np.max(np.abs(F(sol.x))) < 1e-12
        if converged and np.all(np.abs(sol.x[1:]) < 3):
            v = values(sol.x)
            v["stable"] = bool(np.all(np.linalg.eigvals(_jacobian(F, sol.x)).real < 0))
            return float(np.exp(sol.x[0])), v, sol.x
    return None


def _jacobian(F, y, h=1e-6):
    """dF/dy by central differences; F is the vector field in (ln r, free coefficients)."""
    cols = [(F(y + h * e) - F(y - h * e)) / (2 * h) for e in np.eye(y.size)]
    return np.array(cols).T


def steady(point, iterations=4):
    """The prototype: pinned level 3 with a02 from the tail model, iterated to self-consistency."""
    ss = theory.steady_state(*point, method="exact")
    r_, c2, start, a02 = float(ss.r), float(ss.cos2), None, 0.0
    for _ in range(iterations):
        a02 = tail_a02(*point, r_, c2)
        out = solve_pinned(point, {"a02": a02, "b01": 0.0}, start)
        if out is None:
            return None
        r_, v, start = out
        c2 = cos2_of(v)
    return {"r": r_, "cos2": c2, **v}


def grid_coverage(qs=(0.2, 0.4, 2 / 3)):
    """On the breakdown grid: points where sonine3 has no physical root, and where the prototype has a
    converged root there (and a stable one, the a02 and b01 equations dropped)."""
    en_axis, et_axis = np.round(np.linspace(0.5, 1.0, 11), 3), np.round(np.linspace(-0.95, 0.95, 39), 3)
    rows = []
    for q_ in qs:
        en, et = (g.ravel() for g in np.meshgrid(en_axis, et_axis, indexing="ij"))
        ok = runtime.steady_state(en, et, np.full(en.size, q_), level=3, missing="nan").physical
        found = [steady((float(a), float(b), q_)) for a, b in zip(en[~ok], et[~ok])]
        rows.append(
            {
                "q": q_,
                "points": int(en.size),
                "no_root3": int(np.sum(~ok)),
                "proto_root": sum(f is not None for f in found),
                "proto_stable": sum(f is not None and f["stable"] for f in found),
            }
        )
    return rows


def kesten_map(qs=(0.2, 0.4, 2 / 3)):
    """Where s <= 2 (exact theory's r_inf, cos2) against where level 1 and level 3 have no physical root."""
    en_axis, et_axis = np.round(np.linspace(0.5, 1.0, 11), 3), np.round(np.linspace(-0.95, 0.95, 39), 3)
    rows = []
    for q_ in qs:
        en, et = (g.ravel() for g in np.meshgrid(en_axis, et_axis, indexing="ij"))
        ex = theory.steady_state(en, et, np.full(en.size, q_), method="exact")
        s = np.array(
            [
                tail_exponent(a, b, q_, float(rr), float(cc))["s"]
                for a, b, rr, cc in zip(en, et, np.ravel(ex.r), np.ravel(ex.cos2))
            ]
        )
        for lv in (1, 3):
            ok = runtime.steady_state(en, et, np.full(en.size, q_), level=lv, missing="nan").physical
            rows.append(
                {
                    "q": q_,
                    "level": lv,
                    "points": int(en.size),
                    "agree": int(np.sum((s > 2) == ok)),
                    "root_s_le_2": int(np.sum(ok & (s <= 2))),
                    "no_root_s_gt_2": int(np.sum(~ok & (s > 2))),
                }
            )
    return rows


def evaluate(path=ROOT / "reports" / "verification.json"):
    """Per point of reports/verification.json: DSMC, level 3 (runtime), the prototype, the hybrid."""
    rows = json.loads(Path(path).read_text())["rows"]
    out = []
    for x in rows:
        pt = (x["eps_n"], x["eps_t"], x["q"])
        l3 = runtime.steady_state(*pt, level=3, missing="nan")
        has3 = bool(np.all(l3.physical))
        proto = steady(pt)
        row = {
            "point": pt,
            "dsmc_r": x["r"],
            "dsmc_cos2": x["cos2"],
            "dsmc_a02": x["a02"],
            "level3": has3,
            "l3_r": float(l3.r) if has3 else None,
            "l3_cos2": float(l3.cos2) if has3 else None,
            "proto": proto,
        }
        hyb = (
            (row["l3_r"], row["l3_cos2"])
            if has3
            else ((proto["r"], proto["cos2"]) if proto else (None, None))
        )
        row["hybrid_r"], row["hybrid_cos2"] = hyb
        zero = solve_pinned(pt, {"a02": 0.0, "b01": 0.0})
        row["zero"] = {"r": zero[0], "cos2": cos2_of(zero[1])} if zero else None
        oracle = solve_pinned(pt, {"a02": x["a02"], "b01": 0.0})
        row["oracle"] = {"r": oracle[0], "cos2": cos2_of(oracle[1])} if oracle else None
        paper = x["theory"]["exact/derived"]
        row["paper_r"], row["paper_cos2"] = paper["r"], paper["cos2"]
        out.append(row)
    return out


ROUTES = {
    "exact/derived (the paper)": lambda x: (x["paper_r"], x["paper_cos2"]),
    "sonine3 (runtime)": lambda x: (x["l3_r"], x["l3_cos2"]),
    "level 3 with a02 = b01 = 0 (Maxwellian spin marginal)": lambda x: (
        (x["zero"]["r"], x["zero"]["cos2"]) if x["zero"] else (None, None)
    ),
    "prototype: level 3, a02 from the tail model, b01 = 0": lambda x: (
        (x["proto"]["r"], x["proto"]["cos2"]) if x["proto"] else (None, None)
    ),
    "hybrid: sonine3 where it has a root, else the prototype": lambda x: (x["hybrid_r"], x["hybrid_cos2"]),
    "oracle (not a route): level 3, a02 = DSMC, b01 = 0": lambda x: (
        (x["oracle"]["r"], x["oracle"]["cos2"]) if x["oracle"] else (None, None)
    ),
}


def _inputs():
    mods = (so, derivation.sonine_moments, runtime, quasi_smooth)
    files = [Path(m.__file__) for m in mods] + [ROOT / "reports" / "verification.json"]
    return files + [ROOT / "generated" / "sonine.py"]


def _code():
    """The source of what the cached result computes (this module's presentation left out)."""
    funcs = (_residual, cos2_of, solve_pinned, _jacobian, steady, grid_coverage, kesten_map, evaluate)
    text = "".join(inspect.getsource(f) for f in funcs)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def add_sections(rep, progress=print, full=False, tails=()):
    """The section "A smooth-side route" of reports/sonine.md (cached: its inputs by content)."""
    progress("  sonine: the smooth-side route (prototype) ...")
    data, hit = cached(
        "smooth-route",
        _inputs(),
        {"code": _code()},
        lambda: {"rows": evaluate(), "map": kesten_map(), "grid": grid_coverage()},
        full,
    )
    progress("  sonine: " + ("cached smooth-side route" if hit else "smooth-side route computed"))
    rows = data["rows"]
    t = rep.table(
        "smooth_route",
        "A smooth-side route: what was tried, what it reaches (34 points of reports/verification.md)",
        [
            ("route", "route", ""),
            ("roots", "physical roots", ""),
            ("median", "median miss", ".3f"),
            ("median_smooth", "median miss, ε_t ≥ 0.4", ""),
            ("max", "max", ".2f"),
            ("above_half", "> 0.5", "d"),
            ("r_1pct", "r within 1 %", ""),
            ("median_r", "median |Δr|/r", ".4f"),
        ],
        note=(
            "miss = |theory − DSMC|/|DSMC − 1/3| of ⟨cos²θ⟩; medians over the points where the route has a"
            " root."
            " Goals of issue 22: roots at 34/34, median ≤ 0.10 over all and over ε_t ≥ 0.4, none above 0.5,"
            " r within 1 % at ≥ 30/34. The oracle pins a02 at the DSMC value of reports/verification.md"
            " (at the points measured above it agrees with the long runs within its quoted error, though"
            " that error is not always reliable): what knowing the spin marginal's kurtosis would buy."
        ),
    )
    for name, key in ROUTES.items():
        f = figures(rows, key)
        t.add(
            route=name,
            roots=f"{f['roots']}/{f['of']}",
            median=f["median"],
            median_smooth=f"{f['median_smooth']:.3f} ({f['smooth_n']})",
            max=f["max"],
            above_half=f["above_half"],
            r_1pct=f"{f['r_1pct']}/{f['roots']}",
            median_r=f["median_r"],
        )
    pts = rep.table(
        "smooth_route_points",
        "The prototype at the points where sonine3 has no physical root",
        [
            ("point", "(ε_n, ε_t, q)", ""),
            ("dsmc_r", "r DSMC", ".4g"),
            ("paper_r", "r paper", ".4g"),
            ("proto_r", "r prototype", ".4g"),
            ("dsmc_cos2", "cos² DSMC", ".5f"),
            ("paper_cos2", "cos² paper", ".5f"),
            ("proto_cos2", "cos² prototype", ".5f"),
            ("miss", "miss", ".2f"),
            ("dsmc_a02", "a02 DSMC", ".3f"),
            ("proto_a02", "a02 tail model", ".3f"),
        ],
    )
    for x in rows:
        if x["level3"] or not x["proto"]:
            continue
        p = x["proto"]
        pts.add(
            point=str(tuple(round(v, 3) for v in x["point"])),
            dsmc_r=x["dsmc_r"],
            paper_r=x["paper_r"],
            proto_r=p["r"],
            dsmc_cos2=x["dsmc_cos2"],
            paper_cos2=x["paper_cos2"],
            proto_cos2=p["cos2"],
            miss=abs(p["cos2"] - x["dsmc_cos2"]) / abs(x["dsmc_cos2"] - 1 / 3),
            dsmc_a02=x["dsmc_a02"],
            proto_a02=p["a02"],
        )
    rep.table(
        "kesten_map",
        "Where the Kesten exponent s ≤ 2 (no finite ⟨w⁴⟩) against where the levels have no physical root",
        [
            ("q", "q", ".3g"),
            ("level", "level", "d"),
            ("points", "grid points", "d"),
            ("agree", "agree", "d"),
            ("root_s_le_2", "root but s ≤ 2", "d"),
            ("no_root_s_gt_2", "no root but s > 2", "d"),
        ],
        note=(
            "The grid of the breakdown table above; s at the exact theory's r∞ and ⟨cos²θ⟩"
            " (verification/quasi_smooth.py)."
        ),
    ).rows.extend(data["map"])
    rep.table(
        "smooth_route_grid",
        "The hybrid on the breakdown grid: the prototype where sonine3 has no physical root",
        [
            ("q", "q", ".3g"),
            ("points", "grid points", "d"),
            ("no_root3", "sonine3 without a root", "d"),
            ("proto_root", "prototype root there", "d"),
            ("proto_stable", "of them stable", "d"),
        ],
        note="Stable: every eigenvalue of the pinned system's Jacobian (ln r, free coefficients) < 0.",
    ).rows.extend(data["grid"])
    if tails:
        _tail_table(rep, tails)
    rep.text(_route_text(rows, data["grid"]))
    rep.data["smooth_route"] = rows
    return rows


def _pt(p):
    return str(tuple(round(v, 3) for v in p))


def _route_text(rows, grid):
    """The paragraph of the route section: what it reaches against the goals, where it fails and why."""
    keys = list(ROUTES.values())
    zero, proto, hyb, orc = (figures(rows, keys[i]) for i in (2, 3, 4, 5))
    worst = sorted(
        (abs(x["proto"]["cos2"] - x["dsmc_cos2"]) / abs(x["dsmc_cos2"] - 1 / 3), x["point"])
        for x in rows
        if x["proto"]
    )[-3:]
    r_bad = [x["point"] for x in rows if x["proto"] and abs(x["proto"]["r"] / x["dsmc_r"] - 1) >= 0.01]
    covered = sum(g["proto_root"] for g in grid)
    missing = sum(g["no_root3"] for g in grid)
    return (
        "**A smooth-side route: what was tried, what it reaches, where it fails and why.** The spin"
        " marginal's shape is what no polynomial closure can hold on the smooth side, and r and ⟨cos²θ⟩"
        " need it only through a02 (which feeds a11 and a00 at order η_t² r/q = O(1)); so the prototype"
        " keeps level 3 for everything else and supplies a02 from the local-Kesten tail, b01 = 0 (its"
        f" w-tail partner). It has a root at {proto['roots']}/{proto['of']} verification points and at"
        f" {covered} of the {missing} grid points where sonine3 has none. Against the goals: median miss"
        f" {proto['median']:.3f} over all points (goal 0.10; hybrid {hyb['median']:.3f}),"
        f" {proto['median_smooth']:.3f} over ε_t ≥ 0.4 (hybrid {hyb['median_smooth']:.3f}),"
        f" {proto['above_half']} points above 0.5 (goal 0), r within 1 % at"
        f" {proto['r_1pct']}/{proto['roots']} (hybrid {hyb['r_1pct']}/{hyb['roots']}; goal 30)."
        f" A Maxwellian spin marginal (a02 = b01 = 0) gives {zero['median']:.3f},"
        f" {zero['median_smooth']:.3f} and {zero['r_1pct']}/{zero['roots']}; the oracle a02 = DSMC"
        f" {orc['median']:.3f}, {orc['median_smooth']:.3f} and {orc['r_1pct']}/{orc['roots']}. Where it"
        " fails: the worst misses are at"
        f" {', '.join(f'{_pt(p)} ({m:.2f})' for m, p in worst)}; at (0.9, 0.8, 0.4)"
        " ⟨cos²θ⟩ − 1/3 is 1·10⁻⁴, so any absolute error of 10⁻³ is a miss of 10 (the paper's is 3.1)."
        f" r misses 1 % at {len(r_bad)} points ({', '.join(_pt(p) for p in r_bad)}),"
        " where the prototype's r is 1–2.5 % high: its a02 is a quarter to a half of the DSMC's and its"
        " survival fractions are 1.5–8 times too small (z of 35–450, table above; goal |z| ≤ 2): the bulk"
        " is Maxwellian up to the matching point and the cutoff uses the mean-field rate of a kicked"
        " particle, both crude. The oracle shows that with the right a02 r is"
        " within 1 % nearly everywhere, but cos² is not (b01 = 0 and the a00, b10 equations still assume a"
        " polynomial w-dependence). Not tried for lack of time: a closure whose w-weight is a Gaussian scale"
        " mixture (Student-t-like, tail-capable) derived with the sympy engine (per-particle variances λR),"
        " and the exact Fourier-space solution of the Maxwell-like spin equation. The η_t → 0⁺ limit and"
        " the reductions (van Noije–Ernst at η_t = 0, the elastic rough equilibrium) are in the next"
        " section: the reductions hold, but the prototype has no limit η_t → 0⁺ (its tail model loses its"
        " exponent). Not emitted: it does not beat level 3 where level 3 has a root."
    )


def figures(rows, key):
    """Goal figures of one route: roots, median/max correlation miss (all, eps_t >= 0.4), r within 1 %."""
    miss, miss_s, rerr = [], [], []
    for row in rows:
        r_, c2 = key(row)
        if r_ is None:
            continue
        m = abs(c2 - row["dsmc_cos2"]) / abs(row["dsmc_cos2"] - 1 / 3)
        miss.append(m)
        if row["point"][1] >= 0.4:
            miss_s.append(m)
        rerr.append(abs(r_ / row["dsmc_r"] - 1))
    return {
        "roots": len(miss),
        "of": len(rows),
        "median": float(np.median(miss)),
        "max": float(np.max(miss)),
        "median_smooth": float(np.median(miss_s)) if miss_s else float("nan"),
        "smooth_n": len(miss_s),
        "above_half": int(np.sum(np.array(miss) > 0.5)),
        "r_1pct": int(np.sum(np.array(rerr) < 0.01)),
        "median_r": float(np.median(rerr)),
    }


__all__ = ["solve_pinned", "steady", "grid_coverage", "kesten_map", "evaluate", "figures", "add_sections"]


def _tail_table(rep, tails, ks=(4.0, 8.0, 16.0)):
    """The tail model's survival fractions against the DSMC's (verification/spin_tail.py)."""
    cols = [("point", "(ε_n, ε_t, q)", "")]
    for k in ks:
        cols += [
            (f"d{k:g}", f"P(w~² > {k:g}) DSMC", ".3g"),
            (f"m{k:g}", "model", ".3g"),
            (f"z{k:g}", "z", "+.0f"),
        ]
    t = rep.table(
        "tail_model_fractions",
        "The tail model's spin survival fractions against the DSMC (at the measured r, cos²)",
        cols + [("a02_dsmc", "a02 DSMC (long runs)", ".3f"), ("a02_model", "a02 model", ".3f")],
    )
    for m in tails:
        pt = tuple(m["point"])
        r_ = m["r"][0]
        cos2 = m["configs"]["N, W"][0]["cos2"]
        model = tail_fractions(*pt, r_, cos2, ks)
        row = {"point": str(pt), "a02_model": tail_a02(*pt, r_, cos2)}
        a02 = [c["a02"] for cfg in m["configs"].values() for c in cfg]
        row["a02_dsmc"] = float(np.mean(a02))
        for k, pm in zip(ks, model):
            j = list(m["thresholds"]).index(k)
            row[f"d{k:g}"], row[f"m{k:g}"] = m["w"]["p"][j], float(pm)
            row[f"z{k:g}"] = (m["w"]["p"][j] - pm) / m["w"]["err"][j]
        t.add(**row)
