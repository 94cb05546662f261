"""Derived against printed: the relations (11), (31), (12), (14), (88), (92)-(98), (20), (rel_time)
and the claims in the caption of Fig. 1; riccati_check integrates eq. (97) for the decay rate."""

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from derivation import paper
from derivation import relations as rel
from derivation.evolution import cos2_of_b, delta_of_b, derive, rates_in_x
from derivation.model import R, Rtilde, T, Ttilde, a, b, eps_t, eta_n, eta_t, eta_values, m, q, x

Bp = sp.Symbol("B", positive=True)
_ON_ROOT = {rel.A: rel.C + Bp * (rel.r - 1 / rel.r)}  # r = r_inf^(0): B r^2 - (A - C) r - B = 0


def _row(rid, printed, derived, diff, note, **extra):
    diff = sp.simplify(diff)
    return {
        "id": rid,
        "kind": "relation",
        "paper": sp.sstr(printed),
        "derived": sp.sstr(derived),
        "match": diff == 0,
        "difference": sp.sstr(diff),
        "note": note,
        **extra,
    }


_D = sp.Symbol("D", positive=True)  # sqrt(a1^2 - 4 a0 a2)


def _riccati_residual(x_of_tau, tau_rel_value):
    """dx/dtau + a0 + a1 x + a2 x^2 for the printed eq. (98), with a0 eliminated via D."""
    D = _D
    t = sp.Symbol("t")
    a0, a1, a2, tau = rel.a0, rel.a1, rel.a2, rel.tau
    x_inf = (D - a1) / (2 * a2)
    tr = paper.tau_rel
    arg = tau / tr + sp.atanh(a1 / D)
    xt = x_of_tau.subs({sp.Symbol("x_inf", real=True): x_inf})
    xt = xt.subs(sp.sqrt(a1**2 - 4 * a0 * a2), D).subs(sp.tanh(arg), t)
    dxdt = sp.diff(xt, t) * (1 - t**2) / tr
    res = dxdt + a0 + a1 * xt + a2 * xt**2
    res = res.subs(a0, (a1**2 - D**2) / (4 * a2)).subs(tr, tau_rel_value)
    return sp.simplify(sp.factor(res))


def relation_rows():
    coeffs, form = derive()
    rows = []
    paper_cos2 = sp.Rational(1, 3) + b * 6 * Ttilde * Rtilde / 5
    rows.append(
        _row(
            "eq:11",
            paper_cos2,
            cos2_of_b(),
            cos2_of_b() - paper_cos2,
            "<cos^2 theta> = 1/3 + (6/5) b T R/(q m^2 a^2), Gaussian moments.",
        )
    )
    paper_delta = 30 * b * Ttilde**2 * Rtilde**2
    rows.append(
        _row(
            "eq:31",
            paper_delta,
            delta_of_b(),
            delta_of_b() - paper_delta,
            "<Delta> = 30 b Ttilde^2 Rtilde^2 under the ansatz (8); fixes the 20 and 40 of eq. (14).",
        )
    )
    rows += _form_rows(coeffs, form)
    p88, d88 = paper.EQ88, rel.r_rate()
    rows.append(_row("eq:88", p88, d88, p88 - d88, "dr/dtau from eq. (12) with r = R/T."))
    p92, d92 = paper.EQ92, rel.x_rate()
    rows.append(
        _row(
            "eq:92",
            20 * p92,
            20 * d92,
            20 * (p92 - d92),
            "20 dx/dtau from eqs. (12), (14) with x = b T R/(q m^2 a^2); keeps the x^2 term.",
        )
    )
    p93, d93 = paper.EQ93.subs(rel.B, Bp), rel.r_inf().subs(rel.B, Bp)
    rows.append(_row("eq:93", p93, d93, p93 - d93, "Positive root of dr/dtau = 0 at x = 0 (B > 0)."))
    lhs95, rhs95 = paper.EQ95
    rows.append(
        _row(
            "eq:95",
            sp.Eq(lhs95, rhs95),
            sp.expand(rel.r * (lhs95 - rhs95)),
            (lhs95 - rhs95).subs(rel.B, Bp).subs(_ON_ROOT),
            "r (lhs - rhs) is the quadratic B r^2 - (A - C) r - B of eq. (93): zero on its root.",
        )
    )
    p94, d94 = paper.EQ94, rel.x_inf_linear()
    rows.append(
        _row(
            "eq:94",
            p94,
            d94,
            (p94 - d94).subs(rel.B, Bp).subs(_ON_ROOT),
            "x_inf^(0): eq. (92) = 0 without x^2, at r = r_inf^(0), using eq. (95).",
        )
    )
    p96, d96 = paper.EQ96, rel.cos2_of_x().subs(rel.x, rel.x_inf_linear())
    rows.append(
        _row(
            "eq:96",
            p96,
            d96,
            (p96 - d96).subs(rel.B, Bp).subs(_ON_ROOT),
            "<cos^2>_inf = 1/3 + (6/5) x_inf^(0).",
        )
    )
    d20 = rel.smooth_limit_K0()
    from_printed = rel.smooth_limit({k: v for k, v in paper.COEFFICIENTS.items()})
    rows.append(
        _row(
            "eq:20",
            paper.EQ20,
            d20,
            paper.EQ20 - d20,
            "lim eps_t -> 1 of eq. (96) with the derived coefficients; with the printed"
            f" coefficients the limit is {sp.sstr(from_printed)}. The A1 discrepancy is"
            " O(eta_t^2) and the 4/3 time unit cancels, so eq. (20) is unaffected.",
        )
    )
    keys = ("a0", "a1", "a2")
    d97 = sp.Tuple(*(rel.riccati()[k] for k in keys))
    p97 = sp.Tuple(*(paper.EQ97A[k] for k in keys))
    diff97 = sum(abs(sp.simplify(pp - dd)) for pp, dd in zip(p97, d97))
    rows.append(
        _row(
            "eq:97a",
            p97,
            d97,
            diff97,
            "(a0, a1, a2) of dx/dtau = -a0 - a1 x - a2 x^2 at r = r_inf, from eq. (92).",
        )
    )
    sol = rel.riccati_solution()
    printed_tau = paper.REL_TIME.subs(sp.sqrt(rel.a1**2 - 4 * rel.a0 * rel.a2), _D)
    res_printed = _riccati_residual(paper.EQ98, printed_tau)
    res_correct = _riccati_residual(paper.EQ98, 2 / _D)
    rows.append(
        _row(
            "eq:98",
            paper.EQ98,
            sol["x"],
            res_correct,
            "Residual of eq. (97) for the printed eq. (98), x(0) = 0. It vanishes when"
            " x_inf = (D - a1)/(2 a2) is the stable root of the quadratic (not the linear"
            " x_inf^(0)) and tau_rel = 2/D, D = sqrt(a1^2 - 4 a0 a2); with the printed"
            f" tau_rel = D/2 it is {sp.sstr(res_printed)} (t = tanh(tau/tau_rel + phi))."
            " Real phi needs |a1| < D, i.e. a0 a2 < 0; otherwise tanh becomes coth.",
            x_inf=sp.sstr(sol["x_inf"]),
        )
    )
    rows.append(
        _row(
            "eq:rel_time",
            paper.REL_TIME,
            sol["tau_rel"],
            paper.REL_TIME - sol["tau_rel"],
            "Typo: the printed (1/2) sqrt(a1^2 - 4 a0 a2) is a rate/2, not a time. Eq. (98)"
            " decays as exp(-D tau), so tau_rel = 2/D (and 1/D is the e-folding time).",
        )
    )
    rows.append(_claim_row(coeffs))
    return rows


def _form_rows(coeffs, form):
    """eqs. (12), (14): the derived rates against the printed forms with the derived coefficients."""
    rates = rates_in_x()
    c = {rel.COEFF_SYMBOLS[k]: v for k, v in coeffs.items()}
    A, B, C = rel.A, rel.B, rel.C
    p12 = sp.Tuple(-A * T + B * (1 - x / 2) * R, B * T - C * (1 - x / 2) * R)
    d12 = sp.Tuple(rates["T"], rates["R"])
    TtRt = T * R / (q * m**2 * a**2)
    r_ = R / T
    # d<Delta>/dtau implied by eq. (14) with <Delta> = 30 x Ttilde Rtilde, eq. (31)
    p14 = sp.Rational(3, 2) * TtRt * (-x * (rel.A1 + rel.B1 * r_) - (rel.A0 + rel.B0 * r_ + rel.C0 / r_))
    cases = (
        ("eq:12", p12, d12, [k for k in form if k.startswith(("dT", "dR", "same"))]),
        (
            "eq:14",
            sp.Tuple(p14),
            sp.Tuple(rates["Delta"]),
            [k for k in form if k.startswith(("b-eq", "<Delta>"))],
        ),
    )
    rows = []
    for rid, printed, derived, keys in cases:
        diff = sp.Tuple(*(sp.simplify(sp.expand(d - p.subs(c))) for p, d in zip(printed, derived)))
        ok = all(form[k] for k in keys) and all(e == 0 for e in diff)
        checks = "; ".join(f"{k}: {form[k]}" for k in keys)
        note = "Rates computed directly from the collision rule to first order in b, against the printed form"
        note += f" with the derived coefficients. {checks}."
        rows.append(
            {
                "id": rid,
                "kind": "relation",
                "paper": sp.sstr(printed),
                "derived": sp.sstr(derived),
                "match": ok,
                "difference": sp.sstr(diff),
                "note": note,
            }
        )
    return rows


def _claim_row(coeffs):
    """Fig. 1 caption: B1 < 0 for eps_t >~ 0.7; all coefficients of (15)-(18) but A0 vanish at eps_t -> 1."""
    fc = paper.FIG_CONSTS
    point = {eta_n: (1 + fc["eps_n"]) / 2, q: fc["q"]}
    et_of = q * (1 - eps_t) / (2 * (1 + q))
    b1 = sp.factor(coeffs["B1"].subs(eta_t, et_of).subs(point))
    roots = [r_ for r_ in sp.solve(sp.numer(sp.together(b1)), eps_t) if r_.is_real and -1 < r_ < 1]
    threshold = sp.nsimplify(max(roots))
    names = ("A0", "B0", "C0", "A1", "B1")
    nonzero = [k for k in names if sp.simplify(coeffs[k].subs(eta_t, 0)) != 0]
    printed_nonzero = [k for k in names if sp.simplify(paper.COEFFICIENTS[k].subs(eta_t, 0)) != 0]
    eps_grid = [sp.Rational(k, 100) for k in range(60, 100)]
    b1_min = min(float(b1.subs(eps_t, e)) for e in eps_grid)
    scale = max(
        abs(float(coeffs[k].subs(eta_t, et_of).subs(point).subs(eps_t, e))) for k in names for e in eps_grid
    )
    ok_sign = abs(float(threshold) - 0.7) < 0.05
    ok_limit = tuple(nonzero) == fc["nonvanishing_at_smooth_limit"]
    derived = (
        f"B1 < 0 for eps_t > {sp.sstr(threshold)} = {float(threshold):.4f} (min {b1_min:.2e},"
        f" vs max |coefficient| {scale:.2f} on [0.6, 1)); nonzero at eps_t = 1: {nonzero}"
    )
    return {
        "id": "fig:consts",
        "kind": "claim",
        "paper": "B1 slightly negative for eps_t >~ 0.7 (eps_n = 0.9, q = 2/5); all of A0..B1"
        " except A0 vanish as eps_t -> 1",
        "derived": derived,
        "match": ok_sign and ok_limit,
        "difference": f"sign change at {float(threshold):.4f}, not 0.7; non-vanishing: {nonzero}",
        "note": "B1 = (4/3) x printed, so its sign change is the same for both: 'slightly"
        " negative' holds, the threshold ~0.59 is looser than '>~ 0.7'. The limit"
        f" claim names the wrong coefficient: A0 vanishes (derived and printed), A1 does"
        f" not (printed formulas: non-vanishing {printed_nonzero}). Likely typo A0 -> A1.",
        "cause": "typo",
    }


def riccati_check(rows):
    """Measured decay rate of eq. (97), integrated numerically, against 2/D (derived) and D/2."""
    point = (0.8, 0.8, 0.4)
    coeffs, _ = derive()
    sub = eta_values(*point)
    c = {rel.COEFF_SYMBOLS[k]: float(v.subs(sub)) for k, v in coeffs.items()}
    r_inf = float(rel.r_inf().subs(c))
    a = {k: float(v.subs(c).subs(rel.r, r_inf)) for k, v in rel.riccati().items()}
    sol = solve_ivp(
        lambda t, y: -a["a0"] - a["a1"] * y - a["a2"] * y**2,
        (0, 40),
        [0.0],
        rtol=1e-12,
        atol=1e-15,
        dense_output=True,
    )
    x_inf = sol.sol(40.0)[0]
    d1, d2 = (abs(sol.sol(t)[0] - x_inf) for t in (4.0, 8.0))
    rate = float(f"{np.log(d1 / d2) / 4.0:.6g}")  # 6 digits: the last ones differ between machines
    D = float(np.sqrt(a["a1"] ** 2 - 4 * a["a0"] * a["a2"]))
    for row in rows:
        if row["id"] == "eq:rel_time":
            row["numeric_check"] = {
                "eps_n": point[0],
                "eps_t": point[1],
                "q": point[2],
                "measured_decay_rate": rate,
                "2/tau_rel_derived": D,
                "2/tau_rel_printed": 4 / D,
            }
