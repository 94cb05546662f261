"""Evidence for the Sonine closures of derivation/sonine.py (issue 12).

1. Monte Carlo of every level's own collision integrals (as derivation/montecarlo.py does for the
   paper): pairs drawn with the exact collision weight, the numpy collision rule of
   roughgas.collision, the ansatz polynomials written here by hand; z = (exact - MC)/sigma.
   For the untruncated levels the closed equations themselves are rebuilt from the MC rates with
   the moment definitions (chain rule and coefficient map typed independently here).
2. Reductions to published results (`published_checks`).  The printed equations of Santos, Kremer
   and dos Santos (2011) were not retrievable here (only abstracts), so level 1 is checked against
   van Noije & Ernst (smooth a2, cooling rate), Brilliantov & Poeschel (quadratic cooling rate),
   the Maxwellian two-temperature theory, the elastic rough equilibrium and the paper itself.
3. Where each level has a physical steady state (the runtime, over a grid).  Where the rotational
   dynamics is Maxwell-like (large r: quasi-smooth or strongly inelastic with moderate roughness),
   d(da02/dtau)/da02 > 0 or the levels run away: no physical root.  An independent prototype
   solver is verification/sonine_solver.py.

The report: `python -m verification sonine` (reports/sonine.md).
"""

from pathlib import Path

import numpy as np
import sympy as sp

import derivation.model
import derivation.sonine
import derivation.sonine_moments
import roughgas.collision
import roughgas.parameters
from derivation import sonine as so
from derivation.evolution import derive
from derivation.model import eta_n, eta_t, q, r
from roughgas import sonine as runtime
from roughgas.collision import collide
from roughgas.parameters import etas

from . import montecarlo as mc
from . import quasi_smooth_limit, smooth_route, spin_tail
from .cache import cached
from .tables import Report

_N = np.array([0.0, 0.0, 1.0])
NAMES = ("a20", "a02", "a11", "a00", "b10", "b01")


# ---- the ansatz and the observables, by hand -------------------------------------------------


def _dot(p, s):
    return np.sum(p * s, axis=1)


def basis(c, w):
    """The ansatz polynomials of one particle (reduced c, w), as in the docstring of sonine.py."""
    C2, W2, CW = _dot(c, c), _dot(w, w), _dot(c, w)
    psi = CW**2 - C2 * W2 / 3
    s2 = lambda x: 0.5 * x**2 - 2.5 * x + 1.875  # noqa: E731
    return {
        "a20": s2(C2),
        "a02": s2(W2),
        "a11": (1.5 - C2) * (1.5 - W2),
        "a00": psi,
        "b10": psi * (C2 - 3.5),
        "b01": psi * (W2 - 3.5),
    }


def phi(vi, wi):
    """Raw single-particle observables (m = a = 1), the names of sonine_moments.OBSERVABLES."""
    v2, o2, vo = _dot(vi, vi), _dot(wi, wi), _dot(vi, wi)
    psi = vo**2 - v2 * o2 / 3
    return {
        "v2": v2,
        "o2": o2,
        "v4": v2**2,
        "o4": o2**2,
        "v2o2": v2 * o2,
        "psi": psi,
        "psi_v2": psi * v2,
        "psi_o2": psi * o2,
    }


def _weight(pre, rho, coeffs, product):
    v1, v2, w1, w2 = pre
    s = np.sqrt(2.0 * rho)
    b1, b2 = basis(v1 / np.sqrt(2.0), w1 / s), basis(v2 / np.sqrt(2.0), w2 / s)
    p1 = sum(a * b1[k] for k, a in coeffs.items())
    p2 = sum(a * b2[k] for k, a in coeffs.items())
    return (1.0 + p1) * (1.0 + p2) if product else 1.0 + p1 + p2


def mc_rates(eps_n, eps_t, q_, r_, coeffs, product, seed=1, samples=4_000_000, chunks=40):
    """MC of d<phi>/dtau for every raw observable, T/m = 1, R/I = r/q: {name: per-chunk values}."""
    rng = np.random.default_rng(seed)
    rho = r_ / q_
    rows = []
    for _ in range(chunks):
        pair = mc.sample_pairs(rng, samples // chunks, 1.0, rho)
        pre = mc.particles(*pair)
        post = collide(*pre, _N, eps_n, eps_t, q_)
        wt = _weight(pre, rho, coeffs, product)
        f1, f2 = phi(pre[0], pre[2]), phi(pre[1], pre[3])
        g1, g2 = phi(post[0], post[2]), phi(post[1], post[3])
        rows.append({k: 0.5 * np.mean((g1[k] + g2[k] - f1[k] - f2[k]) * wt) for k in f1})
    return {k: np.array([row[k] for row in rows]) for k in rows[0]}


_DEG = {"v4": (2, 0), "o4": (0, 2), "v2o2": (1, 1), "psi": (1, 1), "psi_v2": (2, 1), "psi_o2": (1, 2)}


def equations_from_rates(rates, r_, q_, coeffs):
    """The closed equations rebuilt from raw rates: reduced moments <X> = X_raw/(2^(p+s) rho^s) with
    d<X>/dtau = Rate/(2^(p+s) rho^s) - <X>(p dlnT + s dlnR), and the coefficient definitions."""
    rho = r_ / q_
    a = {k: coeffs.get(k, 0.0) for k in NAMES}
    lnT, lnR = rates["v2"] / 3.0, rates["o2"] / (3.0 * rho)
    mom = {
        "v4": 3.75 * (1 + a["a20"]),
        "o4": 3.75 * (1 + a["a02"]),
        "v2o2": 2.25 * (1 + a["a11"]),
        "psi": 1.25 * a["a00"],
        "psi_v2": 4.375 * a["a00"] + 4.375 * a["b10"],
        "psi_o2": 4.375 * a["a00"] + 4.375 * a["b01"],
    }
    d = {}
    for k, (p, s) in _DEG.items():
        d[k] = rates[k] / (2 ** (p + s) * rho**s) - mom[k] * (p * lnT + s * lnR)
    out = {
        "dlnT": lnT,
        "dlnR": lnR,
        "dr": r_ * (lnR - lnT),
        "da20": d["v4"] * 4 / 15,
        "da02": d["o4"] * 4 / 15,
        "da11": d["v2o2"] * 4 / 9,
        "da00": d["psi"] * 4 / 5,
        "db10": (d["psi_v2"] - 3.5 * d["psi"]) * 8 / 35,
        "db01": (d["psi_o2"] - 3.5 * d["psi"]) * 8 / 35,
    }
    return {k: v for k, v in out.items() if k[1:] in coeffs or k in ("dlnT", "dlnR", "dr")}


MC_POINTS = ((0.7, 0.3, 0.4, 1.3), (0.9, -0.5, 0.2, 0.8), (0.5, 0.8, 2 / 3, 3.0))
MC_COEFFS = {"a20": 0.12, "a02": -0.08, "a11": 0.05, "a00": -0.1, "b10": 0.04, "b01": -0.03}
_RATE_NAMES = {1: ("v2", "o2", "v4", "o4", "v2o2", "psi"), 2: None, 3: None}


def _numeric(expr, values):
    return float(expr.subs(values))


def mc_evidence(levels=(1, 2, 3), points=MC_POINTS, samples=4_000_000, chunks=40, seed=1):
    """Rows (level, point, quantity, exact, mc, err, z) for the collision integrals of each level and,
    for the untruncated levels 2, 3, the closed equations."""
    rows = []
    for level in levels:
        terms, weight, order = so.closure(level)
        coeffs = {k: MC_COEFFS[k] for k in terms}
        names = ["v2", "o2"] + [so.MOMENT[t][1] for t in terms]
        for n_, (en, et, q_, r_) in enumerate(points):
            values = {eta_n: float(etas(en, et, q_)[0]), eta_t: float(etas(en, et, q_)[1]), q: q_, r: r_}
            values.update({so.COEFFICIENTS[k]: v for k, v in coeffs.items()})
            chunk = mc_rates(en, et, q_, r_, coeffs, weight == "product", seed + n_, samples, chunks)
            for k in names:
                exact = _numeric(so.collision_rate(k, level), values)
                mean, err = chunk[k].mean(), chunk[k].std(ddof=1) / np.sqrt(chunks)
                rows.append((level, (en, et, q_, r_), f"rate {k}", exact, mean, err, (exact - mean) / err))
            if order is None:
                ev = so.evolution(level)
                per_chunk = [
                    equations_from_rates({k: chunk[k][i] for k in chunk}, r_, q_, coeffs)
                    for i in range(chunks)
                ]
                for k in per_chunk[0]:
                    vals = np.array([p[k] for p in per_chunk])
                    exact = _numeric(ev[k], values)
                    mean, err = vals.mean(), vals.std(ddof=1) / np.sqrt(chunks)
                    rows.append((level, (en, et, q_, r_), k, exact, mean, err, (exact - mean) / err))
    return rows


# ---- reductions to published results ---------------------------------------------------------


def published_checks():
    """[(check, source, holds: bool, detail)] exact symbolic reductions of the closures."""
    e = sp.Symbol("alpha")
    out = []
    smooth = {eta_t: 0, eta_n: (1 + e) / 2}
    lev1 = so.evolution(1)
    a20_level1 = sp.solve(lev1["da20"].subs(smooth), so.a20)[0]
    vne = 16 * (1 - e) * (1 - 2 * e**2) / (81 - 17 * e + 30 * e**2 * (1 - e))
    out.append(
        (
            "level 1, eps_t = 1: steady a20",
            "van Noije & Ernst 1998, a2 (d = 3)",
            sp.simplify(a20_level1 - vne) == 0,
            str(sp.factor(a20_level1)),
        )
    )
    # tau = omega_E t, so the Maxwellian smooth cooling rate is (1 - alpha^2)/3 (the paper's A is 4/3 of
    # eq. 13's print, see roughgas/theory.py); the literature's corrections are ratios to it.
    zeta1 = sp.factor(-lev1["dlnT"].subs(smooth))
    out.append(
        (
            "level 1, eps_t = 1: -dlnT/dtau",
            "(1 - alpha^2)/3 (1 + 3 a2/16), van Noije & Ernst 1998",
            sp.simplify(zeta1 - (1 - e**2) / 3 * (1 + 3 * so.a20 / 16)) == 0,
            str(zeta1),
        )
    )
    zeta2 = sp.factor(-so.evolution(2)["dlnT"].subs(smooth))
    out.append(
        (
            "level 2, eps_t = 1: -dlnT/dtau",
            "(1 - alpha^2)/3 (1 + 3a2/16 + 9a2^2/1024), Brilliantov & Poeschel 2006",
            sp.simplify(zeta2 - (1 - e**2) / 3 * (1 + 3 * so.a20 / 32) ** 2) == 0,
            str(zeta2),
        )
    )
    coef, _ = derive()
    A, B, C = coef["A"], coef["B"], coef["C"]
    zero = {c: 0 for c in so.COEFFICIENTS.values()}
    for level in (1, 2, 3):
        ev = so.evolution(level)
        ok = sp.simplify(ev["dlnT"].subs(zero) - (-A + B * r)) == 0
        ok &= sp.simplify(ev["dlnR"].subs(zero) - (B / r - C)) == 0
        out.append(
            (
                f"level {level}, Maxwellian: dlnT, dlnR",
                "eqs. (12), (13); Huthmann & Zippelius 1997",
                bool(ok),
                "-A + B r, B/r - C",
            )
        )
        elastic = {eta_n: 1, eta_t: q / (1 + q), r: 1, **zero}
        rest = [k for k, v in ev.items() if sp.simplify(v.subs(elastic)) != 0]
        out.append(
            (
                f"level {level}, eps_n = 1, eps_t = -1: Maxwellian at r = 1 is a fixed point",
                "equilibrium of elastic perfectly rough spheres",
                not rest,
                ", ".join(rest) or "all rates 0",
            )
        )
    x = sp.Symbol("x")
    paper = so.evolution("paper")
    A0, B0, C0, A1, B1 = (coef[k] for k in ("A0", "B0", "C0", "A1", "B1"))
    dr88 = B - C * (1 - x / 2) * r + A * r - B * (1 - x / 2) * r**2
    dx92 = (
        -x * (A1 + B1 * r - 20 * (A + C) + 20 * B * (r + 1 / r) + 10 * x * (C - B * r)) - A0 - B0 * r - C0 / r
    ) / 20
    ok = sp.simplify(paper["dr"].subs(so.a00, 6 * x) - dr88) == 0
    ok &= sp.simplify(paper["da00"].subs(so.a00, 6 * x) / 6 - dx92) == 0
    out.append(
        ("a00-only, linear weight, untruncated = the paper", "eqs. (88), (92) with a00 = 6x", bool(ok), "")
    )
    return out


def skds_closure():
    """Level 1 at b = 0 (a00 dropped): the closure of Santos, Kremer & dos Santos (2011)."""
    return so.evolution(terms=("a20", "a02", "a11"), weight="linear", order=1)


# ---- the report ------------------------------------------------------------------------------


def _mc_json(samples):
    return [
        [lv, list(pt), k, exact, mean, err, z]
        for lv, pt, k, exact, mean, err, z in mc_evidence(samples=samples)
    ]


def _inputs():
    """What the Monte Carlo checks, by content: the closures' derivation and the numpy collision rule."""
    mods = (
        derivation.model,
        derivation.sonine,
        derivation.sonine_moments,
        roughgas.collision,
        roughgas.parameters,
    )
    return [Path(m.__file__) for m in mods] + [Path(__file__)]


def _breakdown(levels=(1, 2, 3), qs=(0.2, 0.4, 2 / 3)):
    """Where each level has a physical root, over eps_n x eps_t for several q (runtime, emitted code)."""
    en_axis, et_axis = np.round(np.linspace(0.5, 1.0, 11), 3), np.round(np.linspace(-0.95, 0.95, 39), 3)
    rows = []
    for q_ in qs:
        en, et = (g.ravel() for g in np.meshgrid(en_axis, et_axis, indexing="ij"))
        for lv in levels:
            ok = runtime.steady_state(en, et, np.full(en.size, q_), level=lv, missing="nan").physical
            for e in en_axis:
                sel = en == e
                bad = et[sel][~ok[sel]]
                rows.append(
                    {
                        "q": q_,
                        "level": lv,
                        "eps_n": float(e),
                        "roots": int(ok[sel].sum()),
                        "of": int(sel.sum()),
                        "no_root": f"{bad.min():.2f} … {bad.max():.2f}" if bad.size else "—",
                    }
                )
    return rows


def report(progress=print, full=False):
    """reports/sonine.{md,json}: the closures' ansatz, Monte Carlo evidence, published reductions and
    where each level has a physical root."""
    progress("  sonine: Monte Carlo of the collision integrals ...")
    mc, hit = cached(
        "sonine-mc", _inputs(), {"points": MC_POINTS, "coeffs": MC_COEFFS}, lambda: _mc_json(4_000_000), full
    )
    progress("  sonine: " + ("unchanged inputs, cached Monte Carlo" if hit else "Monte Carlo computed"))
    rep = Report(
        "sonine",
        "Beyond the paper: Sonine closures",
        intro=(
            "Generated by `make validate` (`python -m verification sonine`), from derivation/sonine.py. The"
            " ansatz"
            " f = f_M [1 + a20 S2(c²) + a02 S2(w²) + a11 S1(c²)S1(w²) + a00 Ψ + b10 Ψ(c² − 7/2) + b01 Ψ(w² −"
            " 7/2)],"
            " c = v/√(2T/m), w = ω/√(2R/I), Ψ = (c·w)² − c²w²/3, S1(x) = 3/2 − x, S2(x) = x²/2 − 5x/2 + 15/8."
            " Every term is Maxwell-orthogonal to 1, c², w² and the others, so each coefficient is one"
            " moment:"
            " a20 = (4/15)⟨c⁴⟩ − 1, a02 = (4/15)⟨w⁴⟩ − 1, a11 = (4/9)⟨c²w²⟩ − 1 (Santos, Kremer and dos"
            " Santos"
            " 2011), a00 = (4/5)⟨Ψ⟩, b10 = (8/35)⟨Ψ(c² − 7/2)⟩, b01 = (8/35)⟨Ψ(w² − 7/2)⟩.\n\n"
            "Levels: 1 linear in the coefficients (weight 1 + Φ(1) + Φ(2), equations linearised, the"
            " published"
            " baseline); 2 the exact moment equations of the same ansatz (product weight, nothing truncated);"
            " 3 as 2 with b10, b01. The paper is a00 only, linear weight, untruncated: **a00 = 6x exactly**"
            " (b v²ω² P2(cos θ) = 6x Ψ identically), so its eqs. (88), (92) are reproduced (check below)."
            " Exact Maxwellian averages of the ansatz: ⟨cos²θ⟩ = 1/3 + (a00 − b10 − b01)/5 and"
            " ⟨(c·w)²⟩ = (3/4)(1 + a11) + (5/4) a00."
        ),
    )
    t = rep.table(
        "monte_carlo",
        "Monte Carlo of each level's collision integrals and closed equations",
        [
            ("level", "level", "d"),
            ("point", "(ε_n, ε_t, q, r)", ""),
            ("quantity", "quantity", ""),
            ("exact", "exact", ".6g"),
            ("mc", "MC", ".6g"),
            ("err", "±σ", ".2g"),
            ("z", "z", "+.2f"),
        ],
        note=f"4·10⁶ collision-weighted pairs per point; coefficients {MC_COEFFS}.",
    )
    for lv, pt, k, exact, mean, err, z in mc:
        t.add(
            level=lv,
            point=str(tuple(round(v, 3) for v in pt)),
            quantity=k,
            exact=exact,
            mc=mean,
            err=err,
            z=z,
        )
    for lv in (1, 2, 3):
        zmax = max(abs(row[6]) for row in mc if row[0] == lv)
        rep.check(
            f"level {lv}: every Monte Carlo collision integral within 4 sigma",
            zmax < 4,
            f"max |z| = {zmax:.2f}",
        )
    t = rep.table(
        "published",
        "Exact reductions to published results",
        [("check", "check", ""), ("source", "source", ""), ("holds", "holds", ""), ("detail", "detail", "")],
        note=(
            "The printed equations of Santos, Kremer and dos Santos (2011), Vega Reyes et al. (2014) and"
            " Megías and Santos (2023) were not available to us (abstracts only): their coefficients are"
            " not checked term by term. Level 1 with a00 dropped is their closure (skds_closure)."
        ),
    )
    for check, source, holds, detail in published_checks():
        t.add(
            check=check,
            source=source,
            holds="yes" if holds else "**no**",
            detail=f"`{detail}`" if detail else "",
        )
        rep.check(check, holds)
    progress("  sonine: where the levels have a physical root ...")
    rep.table(
        "breakdown",
        "Where each level has a physical steady state (runtime, ε_t on 39 points in [−0.95, 0.95])",
        [
            ("q", "q", ".3g"),
            ("level", "level", "d"),
            ("eps_n", "ε_n", "g"),
            ("roots", "roots", "d"),
            ("of", "of", "d"),
            ("no_root", "ε_t without a root", ""),
        ],
        note=(
            "Without a physical root the rotational fourth moment does not relax (d(da02/dτ)/da02 ≥ 0 at"
            " level 1), near the smooth limit ε_t → +1 and at strong inelasticity with moderate roughness."
            " That is where the Maxwell-like spin dynamics has a Kesten tail with exponent s ≤ 2 (no finite"
            " ⟨w⁴⟩; map and DSMC below); the true tail is cut off where a large spin kicks its own velocity,"
            " so a02 is finite but made of the far tail. Near perfectly rough spheres (ε_t → −1) every level"
            " is well behaved."
        ),
    ).rows.extend(_breakdown())
    progress("  sonine: the spin distribution on the smooth side (DSMC, cached) ...")
    tails = spin_tail.add_sections(rep, progress, full)
    smooth_route.add_sections(rep, progress, full, tails)
    quasi_smooth_limit.add_sections(rep, progress, full)
    return rep
