"""Theory against DSMC (`make validate`): reports/verification.{md,json}.

Every theory route against DSMC steady states over a grid of 34 points: the paper's theory with
derived or printed coefficients, linear eqs. (93)-(96) or the exact fixed point of (88) = (92) = 0,
and beyond the paper the Sonine closures of levels 1-3 (roughgas/sonine.py), with the fourth
cumulants.  The DSMC runs at N = 100003 (not a multiple of any block size), starts at the exact
r_inf and averages over at least budget.RELIABLE_TIMES correlation times after the planner's
discard; z uses the total error (standard error and transient-bias bound).
"""

import math

import numpy as np

from roughgas import md, theory

from .dsmc_validation import steady_run, transient
from .md_density import COLUMNS, density_scan
from .tables import Report

GRID = (
    [(en, et, 0.4) for en in (0.5, 0.7, 0.9, 0.99) for et in (-0.8, -0.4, 0.0, 0.4, 0.8)]
    + [(0.9, et, q) for q in (0.2, 2 / 3) for et in (-0.8, -0.4, 0.0, 0.4, 0.8)]
    + [(0.9, -0.9, 0.4), (0.9, 0.9, 0.4), (0.5, -0.9, 2 / 3), (0.7, 0.9, 0.2)]  # the corners eps_t = +-0.9
)
PAPER = [("linear", "derived"), ("exact", "derived"), ("linear", "paper"), ("exact", "paper")]
LEVELS = (1, 2, 3)
ROUTES = [f"{m}/{s}" for m, s in PAPER] + [f"sonine{k}" for k in LEVELS]
SHOWN = ["linear/derived", "exact/derived", "exact/paper", "sonine1", "sonine2", "sonine3"]
CUMULANTS = ("a20", "a02", "a11", "cw2")
PARTICLES = 100_003
MD_PARTICLES, MD_PACKING, MD_WINDOW = 8_009, 0.005, 300.0  # low density: the DSMC's regime
DENSITY_POINT, PACKINGS = (0.7, 0.5, 0.4), (0.005, 0.0146, 0.05, 0.15)


def _theory(p):
    """{route: {r, cos2, a20, ...}} at one point (None where a Sonine level has no physical root)."""
    out = {}
    for m, s in PAPER:
        th = theory.steady_state(*p, method=m, coefficients=s)
        out[f"{m}/{s}"] = {
            "r": float(th.r),
            "cos2": float(th.cos2),
            "a20": 0.0,
            "a02": 0.0,
            "a11": 0.0,
            "cw2": 0.75 + 1.25 * 6 * float(th.x),
        }
    for k in LEVELS:
        ss = theory.steady_state(*p, method="sonine", level=k, missing="nan")
        out[f"sonine{k}"] = (
            {q: float(ss[q]) for q in ("r", "cos2", "a20", "a02", "a11", "cw2")}
            if bool(ss.physical)
            else None
        )
    return out


def _md(p, row, seed):
    """The event-driven MD at low density over the DSMC's discard and a window of <= MD_WINDOW."""
    window = min(row["tau"] - row["discard"], MD_WINDOW)
    res = md.simulate(
        *p,
        particles=MD_PARTICLES,
        packing=MD_PACKING,
        tau=row["discard"] + window,
        discard=row["discard"],
        seed=seed,
        r0=float(theory.steady_state(*p, method="exact").r),
    )
    out = {"md_r": res.r, "md_r_err": res.r_err, "md_cos2": res.cos2, "md_cos2_err": res.cos2_err}
    for k in ("r", "cos2"):
        out[f"z_{k}_md"] = (res.__dict__[k] - row[k]) / math.hypot(
            res.__dict__[f"{k}_err"], row[f"{k}_total"]
        )
    return out


def rows(points=GRID, particles=PARTICLES, progress=print, with_md=True):
    out = []
    for i, p in enumerate(points):
        progress(f"  verify {p} ...")
        row = steady_run(p, particles, seed=1000 + i, cumulants=True)
        if with_md:
            row.update(_md(p, row, seed=2000 + i))
        row["theory"] = _theory(p)
        for route, th in row["theory"].items():
            for k in ("r", "cos2"):
                row[f"{k}_{route}"] = th[k] if th else None
                row[f"z_{k}_{route}"] = (row[k] - th[k]) / row[f"{k}_total"] if th else None
        out.append(row)
    return out


def relative_miss(row, route):
    """|theory - DSMC| / |DSMC - 1/3|: the relative error of the correlation (None: no root)."""
    th = row["theory"][route]
    return None if th is None else abs(th["cos2"] - row["cos2"]) / abs(row["cos2"] - 1 / 3)


def _route_columns(k, digits):
    cols = []
    for route in SHOWN:
        cols += [(f"{k}_{route}", route, f".{digits}g"), (f"z_{k}_{route}", "z", "+.1f")]
    return cols


def summary(rs):
    out = []
    for route in ROUTES:
        miss = [m for m in (relative_miss(r, route) for r in rs) if m is not None]
        ok = [r for r in rs if r["theory"][route] is not None]
        dr = [abs(r["theory"][route]["r"] - r["r"]) / r["r"] for r in ok]
        cum = [
            abs(r["theory"][route][c] / r[c] - 1)
            for r in ok
            for c in ("a20", "a02", "a11")
            if abs(r[c]) > 0.02
        ]
        out.append(
            {
                "route": route,
                "roots": f"{len(ok)}/{len(rs)}",
                "median_miss": float(np.median(miss)),
                "max_miss": float(np.max(miss)),
                "median_r": float(np.median(dr)),
                "max_r": float(np.max(dr)),
                "r_within_1pct": f"{sum(d <= 0.01 for d in dr)}/{len(dr)}",
                "cumulants_within_20pct": f"{sum(c <= 0.2 for c in cum)}/{len(cum)}"
                if route.startswith("sonine")
                else "—",
                "max_z": float(max(abs(r[f"z_cos2_{route}"]) for r in ok)),
            }
        )
    return out


def _series_rows(point, taus, runs):
    """Transient from omega ~ 0 (Fig. 7): the paper's theory from omega = 0 and each Sonine level
    from R/T = 1e-4 (the closures need R > 0), against the DSMC from omega = 0."""
    ev = theory.evolve(*point, r0=0.0, tau=taus)
    lv = {k: theory.evolve(*point, r0=1e-4, tau=taus, level=k) for k in LEVELS}
    out = []
    for i, t in enumerate(taus):
        row = {
            "tau": float(t),
            "r": runs["rows"][i]["r"],
            "r_err": runs["rows"][i]["r_err"],
            "r_paper": float(ev.r[i]),
            "cos2": runs["rows"][i]["cos2"],
            "cos2_err": runs["rows"][i]["cos2_err"],
            "cos2_paper": float(ev.cos2[i]),
        }
        for k, e in lv.items():
            row[f"r_L{k}"], row[f"cos2_L{k}"] = float(e.r[i]), float(e.cos2[i])
        out.append(row)
    return out


def _value_tables(rep, rs):
    base = [("eps_n", "ε_n", "g"), ("eps_t", "ε_t", "g"), ("q", "q", ".3g")]
    for k, title, digits in (("cos2", "⟨cos²θ⟩∞", 5), ("r", "r∞", 4)):
        t = rep.table(
            k,
            title,
            [*base, ("dsmc", "DSMC", ""), *_route_columns(k, digits)],
            note="— : the Sonine level has no physical root there (reports/sonine.md).",
        )
        for r in rs:
            cells = {c: r.get(c) for c, *_ in t.columns if c not in ("dsmc",)}
            t.add(**cells, dsmc=f"{r[k]:.{digits + 1}g} ± {r[f'{k}_total']:.1g}")
    t = rep.table(
        "cumulants",
        "Fourth cumulants: DSMC against the Sonine levels",
        [*base, *[(f"{c}_{w}", f"{c} {w}", "") for c in CUMULANTS for w in ("DSMC", "L1", "L3")]],
        note=(
            "DSMC ± is the standard error only: the planner's transient budget covers r and cos², and a02"
            " can relax"
            " more slowly than the Gaussian theory's rates near the smooth limit."
        ),
    )
    for r in rs:
        cells = {}
        for c in CUMULANTS:
            cells[f"{c}_DSMC"] = f"{r[c]:.4g} ± {r[c + '_err']:.1g}"
            for k in (1, 3):
                th = r["theory"][f"sonine{k}"]
                cells[f"{c}_L{k}"] = "—" if th is None else f"{th[c]:.4g}"
        t.add(eps_n=r["eps_n"], eps_t=r["eps_t"], q=r["q"], **cells)


def _density(rep):
    rows = density_scan(*DENSITY_POINT, PACKINGS, particles=20_011, tau=150.0, discard=50.0)
    cols = [("method", "method", ""), ("packing", "φ", "g"), ("particles", "N", "d")]
    cols += [(k, head, f".{digits}g") for head, k, _, digits, _ in COLUMNS]
    rep.table(
        "density",
        f"Where MD and DSMC part as the gas gets denser, {DENSITY_POINT}",
        cols,
        note=(
            "DSMC: molecular chaos and a homogeneous gas, no density. z = (MD − DSMC)/combined error."
            " density,"
            " vortex: smallest-k density and transverse-momentum fluctuations over their homogeneous values;"
            " bulk: coarse-box centre-of-mass energy; chaos: colliding pairs' ⟨|n·v₁₂|⟩ over its"
            " molecular-chaos"
            " value and ⟨v₁·v₂⟩/T (0 under molecular chaos). All are 1 (or 0) in the homogeneous cooling"
            " state. Scene: scenes/fig11-packing.toml."
        ),
    ).rows.extend(rows)


def report(progress=print):
    rs = rows(progress=progress)
    rep = Report(
        "verification",
        "Verification: theory against DSMC",
        intro=(
            f"Generated by `make validate` (verification/theory_vs_dsmc.py). DSMC: N = {PARTICLES}, started"
            " at"
            " the exact r∞, discard and window chosen by roughgas/budget.py (window ≥ 20 correlation times"
            " of r)."
            " ± is the total error (standard error ⊕ transient-bias bound); z = (DSMC − theory)/total."
            " Routes:"
            " the paper's theory (linear eqs. (93)–(96) or the exact fixed point, derived or printed"
            " coefficients)"
            " and, beyond the paper, the Sonine closures of levels 1–3 (reports/sonine.md)."
        ),
    )
    rep.table(
        "summary",
        "Summary over the 34 points",
        [
            ("route", "route", ""),
            ("roots", "physical roots", ""),
            ("median_miss", "median \\|Δcos²\\|/\\|cos² − 1/3\\|", ".2f"),
            ("max_miss", "max", ".2f"),
            ("median_r", "median \\|Δr\\|/r", ".3f"),
            ("max_r", "max", ".3f"),
            ("r_within_1pct", "r within 1 %", ""),
            ("cumulants_within_20pct", "a20, a02, a11 within 20 % (\\|a\\| > 0.02)", ""),
            ("max_z", "max \\|z\\| (cos²)", ".0f"),
        ],
        note="Medians and maxima over the points where the route has a physical root.",
    ).rows.extend(summary(rs))
    _value_tables(rep, rs)
    progress("  verify: transient ...")
    tr = transient()
    taus = [row["tau"] for row in tr["rows"]]
    cols = [
        ("tau", "τ", "g"),
        ("r", "r DSMC", ".4g"),
        ("r_err", "±", ".1g"),
        ("r_paper", "paper", ".4g"),
        *[(f"r_L{k}", f"L{k}", ".4g") for k in LEVELS],
        ("cos2", "⟨cos²θ⟩ DSMC", ".5f"),
        ("cos2_err", "±", ".1g"),
        ("cos2_paper", "paper", ".5f"),
        *[(f"cos2_L{k}", f"L{k}", ".5f") for k in LEVELS],
    ]
    rep.table(
        "transient",
        "Transient from ω = 0 (Fig. 7: ε_n = ε_t = 0.8, q = 2/5)",
        cols,
        note=(
            f"DSMC: N = {tr['particles']}, {tr['seeds']} seeds, from ω = 0; Sonine levels from R/T = 1e-4."
            " There the levels have no physical steady state: — from where a level runs away (|a| > 50)."
        ),
    ).rows.extend(_series_rows(tr["point"], taus, tr))
    rep.check(
        "every DSMC error bar is reliable (window >= 10 correlation times)",
        all(r["r_reliable"] and r["cos2_reliable"] for r in rs),
    )
    zmd = [abs(r[f"z_{k}_md"]) for r in rs for k in ("r", "cos2") if f"z_{k}_md" in r]
    if zmd:
        rep.check(
            f"MD and DSMC agree at volume fraction {MD_PACKING:g}: max |z| < 4",
            max(zmd) < 4,
            f"max |z| = {max(zmd):.2f} over {len(zmd)} values",
        )
    progress("  verify: MD as the packing grows ...")
    _density(rep)
    rep.data["rows"] = [{k: v for k, v in r.items()} for r in rs]
    return rep
