"""`make stability`: every public numeric function against mpmath over the hard cases.

Writes reports/stability.md (+ .json).  Tolerances: rtol 1e-12 unless stated per function.
"""

import math
from functools import cache

import mpmath as mp
import numpy as np
import sympy as sp

import generated
from derivation import relations as rel
from derivation import scaling as sc
from derivation import sonine as so
from derivation.model import eta_n as eta_n_sym
from derivation.model import eta_t as eta_t_sym
from derivation.model import q as q_sym
from roughgas import coefficients, parameters, sonine, theory

from . import reference as ref
from .tables import Report

RTOL = 1e-12
TINY = float(np.finfo(float).tiny)  # below: subnormal or zero, relative digits undefined


def cases():
    """(category, label, eps_n, eps_t, q, one_minus_eps_t)."""
    out = []
    for d in (1e-1, 1e-3, 1e-6, 1e-9, 1e-12, 1e-15):
        out.append(("eps_t -> 1 (float eps_t)", f"1-eps_t={d:g}", 0.9, 1.0 - d, 0.4, None))
    for d in (1e-20, 1e-50, 1e-100, 1e-154, 1e-200, 1e-300):
        out.append(("eps_t -> 1 (one_minus_eps_t)", f"1-eps_t={d:g}", 0.9, None, 0.4, d))
    for e in (-1.0, -1.0 + 1e-12, -0.999, 0.0):
        out.append(("eps_t -> -1, eps_t = 0", f"eps_t={e!r}", 0.9, e, 0.4, None))
    for en in (0.0, 1e-12, 1 - 1e-6, 1 - 1e-12, 1.0):
        out.append(("eps_n -> 0, 1", f"eps_n={en!r}", en, 0.5, 0.4, None))
    for en, d, qq in (
        (1.0, 1e-6, 0.4),
        (1.0, 1e-6, 2.0),
        (1 - 1e-9, 1e-9, 0.4),
        (1.0, 1e-100, 0.4),
        (1.0, 1e-100, 2.0),
        (1 - 1e-12, 1e-200, 0.4),
    ):
        label = f"eps_n={en!r}, 1-eps_t={d:g}, q={qq:g}"
        out.append(("eps_n -> 1 with eps_t -> 1", label, en, None, qq, d))
    for qq in (1e-6, 1e-3, 1e3, 1e6):
        out.append(("extreme q", f"q={qq:g}", 0.9, 0.5, qq, None))
        out.append(("extreme q", f"q={qq:g}, eps_t=-1", 0.9, -1.0, qq, None))
        out.append(("extreme q", f"q={qq:g}, 1-eps_t=1e-30", 0.9, None, qq, 1e-30))
    return out


def _rel(got, want):
    want = mp.mpf(want)
    if abs(want) < TINY:
        return None  # underflow territory, reported separately
    return float(abs(mp.mpf(float(got)) - want) / abs(want))


def _max(vals):
    vals = [v for v in vals if v is not None]
    return max(vals) if vals else 0.0


def evaluate(case):
    """{function: (max rel error, note)} for one hard case."""
    _, _, en, et, qq, omt = case
    out = {}
    c = coefficients.derived(en, et, qq, one_minus_eps_t=omt)
    cr = ref.coefficients(en, et, qq, omt)
    errs = {k: _rel(c[k], cr[k]) for k in c}
    under = sorted(k for k, v in errs.items() if v is None)
    out["coefficients"] = (_max(errs.values()), f"underflow: {', '.join(under)}" if under else "")
    cs, _p = coefficients.scaled(en, et, qq, one_minus_eps_t=omt)
    with mp.workdps(ref.DPS):
        e2 = ref.etas(en, et, qq, omt)[1] ** 2
        want = {
            "A": cr["A"],
            "C": cr["C"],
            "A0": cr["A0"],
            "A1": cr["A1"],
            "Bh": cr["B"] / e2,
            "B0h": cr["B0"] / e2,
            "B1h": cr["B1"] / e2,
            "C0h": cr["C0"] / e2,
        }
    out["scaled_coefficients"] = (_max(_rel(cs[k], want[k]) for k in want), "")
    for method in ("linear", "exact"):
        s = theory.steady_state(en, et, qq, one_minus_eps_t=omt, method=method)
        if method == "linear":
            sr = ref.steady_linear(en, et, qq, omt)
        else:
            sr = ref.steady_exact(en, et, qq, mp.exp(mp.mpf(float(s.log_r))), omt)
        lr_err = float(abs(mp.mpf(float(s.log_r)) - mp.log(sr["r"])) / max(1, abs(mp.log(sr["r"]))))
        err = {"log_r": lr_err, "x": _rel(s.x, sr["x"]), "cos2": _rel(s.cos2, sr["cos2"])}
        note = ""
        if float(s.log_r) < math.log(np.finfo(float).max):
            err["r"] = _rel(s.r, sr["r"])
        else:
            try:
                _ = s.r
                note = "r overflow not reported"
            except ValueError:
                note = "r beyond float64: .r raises, .log_r given"
        out[f"steady_state[{method}]"] = (_max(err.values()), note, err)
    r = theory.relaxation(en, et, qq, one_minus_eps_t=omt)
    rr = ref.relaxation(en, et, qq, omt)
    err = {k: _rel(getattr(r, k), rr[k]) for k in ("a0", "a1", "a2", "tau_rel", "x_inf")}
    out["relaxation"] = (_max(err.values()), "", err)
    return out


def smooth_limit_rows():
    rows = []
    for method in ("linear", "exact"):
        errs = []
        for en in np.concatenate([np.linspace(0, 1, 11), [1e-12, 1 - 1e-12]]):
            got = float(theory.smooth_limit(en, method=method))
            want = ref.smooth_limit(en, exact=method == "exact")
            errs.append(abs(got - float(want)) if abs(want) < 1e-12 else _rel(got, want))
        rows.append((f"smooth_limit[{method}]", max(errs)))
    return rows


def _mp_rhs(en, et, qq, omt, correlations=True):
    """The scaled right-hand side of (ln T, ln r, x), eqs. (12), (88), (92), in mpmath."""
    rel_s = sc.scaled_relations()
    args = [
        sp.Symbol("x", real=True),
        sc.P,
        sc.Q,
        *[sp.Symbol(n, real=True) for n in ("A", "C", "A0", "A1")],
        sc.Bh,
        sc.B0h,
        sc.B1h,
        sc.C0h,
    ]
    args[0] = rel.x
    args[3:7] = [rel.A, rel.C, rel.A0, rel.A1]
    fns = {k: sp.lambdify(args, rel_s[k], "mpmath") for k in ("dlnT", "dlnr", "dx")}
    with mp.workdps(ref.DPS):
        cr = ref.coefficients(en, et, qq, omt)
        e2 = ref.etas(en, et, qq, omt)[1] ** 2
        cv = [cr["A"], cr["C"], cr["A0"], cr["A1"], cr["B"] / e2, cr["B0"] / e2, cr["B1"] / e2, cr["C0"] / e2]

    def f(t, y):
        lnT, lnr, x = y
        x = x if correlations else 0
        P, Q = mp.exp(lnr) * e2, e2 / mp.exp(lnr)
        return [
            fns["dlnT"](x, P, Q, *cv),
            fns["dlnr"](x, P, Q, *cv),
            fns["dx"](x, P, Q, *cv) if correlations else 0,
        ]

    return f


def evolve_rows():
    """evolve against an mpmath Taylor-series solution (mp.odefun, 25 digits) to tau = 10 (ln T,
    ln r and cos2), and ln T at tau = 1e6 against the exact steady decay rate; bound rtol 1e-8."""
    rows = []
    for label, en, et, qq, omt, r0 in (
        ("generic", 0.9, 0.5, 0.4, None, 1.0),
        ("near-smooth 1-eps_t=1e-12", 0.9, None, 0.4, 1e-12, 1.0),
        ("elastic, rough", 1.0, -0.5, 0.4, None, 2.0),
        ("near-smooth 1-eps_t=1e-200", 0.9, None, 0.4, 1e-200, 1e3),
    ):
        taus = [1.0, 5.0, 10.0]
        ev = theory.evolve(en, et, qq, r0=r0, tau=taus, one_minus_eps_t=omt, rtol=1e-11, atol=1e-14)
        with mp.workdps(25):
            sol = mp.odefun(_mp_rhs(en, et, qq, omt), 0, [mp.mpf(0), mp.log(mp.mpf(r0)), mp.mpf(0)])
            want = [sol(mp.mpf(t)) for t in taus]
        err = max(
            max(
                abs(float(ev.log_T[i]) - float(w[0])) / max(1, abs(float(w[0]))),
                abs(float(np.log(ev.r[i])) - float(w[1])) / max(1, abs(float(w[1]))),
                abs(float(ev.cos2[i]) - (1 / 3 + 1.2 * float(w[2]))) / (1 / 3 + 1.2 * float(w[2])),
            )
            for i, w in enumerate(want)
        )
        rows.append((f"evolve[{label}] tau <= 10", err, ev.nfev))
    # long times: ln T(1e6) = ln T(tau1) + rate (1e6 - tau1) once r, x are stationary
    en, et, qq = 0.9, 0.5, 0.4
    ev = theory.evolve(en, et, qq, r0=1.0, tau=[400.0, 1e6], rtol=1e-11, atol=1e-14, method="LSODA")
    s = ref.steady_exact(en, et, qq, mp.mpf(float(ev.r[0])))

    c = coefficients.derived(en, et, qq)
    lr = generated.log_rates(float(s["r"]), float(s["x"]), c["A"], c["B"], c["C"])["dlnT"]
    want = float(ev.log_T[0]) + float(lr) * (1e6 - 400.0)
    rows.append(("evolve[tau = 1e6] ln T", abs(float(ev.log_T[1]) - want) / abs(want), ev.nfev))
    return rows


@cache
def _sonine_residual(level):
    args = [eta_n_sym, eta_t_sym, q_sym, *so.unknowns(level)]
    return sp.lambdify(args, so.steady_residual(level), "mpmath")


def sonine_rows(levels=(1, 2, 3), dps=30):
    """Each Sonine level at the eps-box hard cases: the float64 root against an mpmath root of the
    same equations (findroot at dps digits from the float root), or 'no physical root'."""
    rows = []
    for cat, label, en, et, qq, _ in cases():
        if et is None or et == 1.0:
            continue  # one_minus_eps_t inputs: the closures are emitted in eta (no root near smooth)
        for level in levels:
            ss = sonine.steady_state(en, et, qq, level=level, missing="nan")
            if not bool(ss.physical):
                rows.append((cat, label, level, None, "no physical root"))
                continue
            f = _sonine_residual(level)
            with mp.workdps(dps):
                e = [mp.mpf(float(v)) for v in parameters.etas(en, et, qq)]
                y0 = [mp.mpf(float(ss.r))] + [mp.mpf(float(ss[t])) for t in sonine.TERMS[level]]
                root = mp.findroot(lambda *y, e=e, f=f: f(*e, *y), y0)
                err = max(
                    float(abs(mp.mpf(float(ss.r)) - root[0]) / root[0]),
                    float(
                        abs(
                            mp.mpf(float(ss.cos2))
                            - (mp.mpf(1) / 3 + (root[4] - (root[5] + root[6] if level == 3 else 0)) / 5)
                        )
                    ),
                )
            rows.append((cat, label, level, err, ""))
    return rows


BOUNDS = {
    "relaxation": (
        1e-9,
        "a2 alone: where a2 -> 0 (eps_n = 1, q = 2, eps_t -> 1) its own Horner coefficient"
        " 8/3 - 4q/3 vanishes and rounds; tau_rel and x_inf keep 1e-14",
    )
}


def _results():
    out = {"cases": [], "smooth_limit": smooth_limit_rows(), "evolve": evolve_rows(), "sonine": sonine_rows()}
    for case in cases():
        res = evaluate(case)
        out["cases"].append(
            {
                "category": case[0],
                "label": case[1],
                "results": {k: {"max_rel": v[0], "note": v[1]} for k, v in res.items()},
            }
        )
    return out


def report(progress=print):
    """reports/stability.{md,json}: every public numeric function against mpmath."""
    progress("  stability: float64 against mpmath over the hard cases ...")
    data = _results()
    funcs = list(data["cases"][0]["results"])
    cats = list(dict.fromkeys(c["category"] for c in data["cases"]))
    rep = Report(
        "stability",
        "Numerical stability against mpmath",
        intro=(
            "Generated by `make stability` (`python -m verification stability`). Reference: the derivation's"
            f" sympy expressions evaluated with mpmath at {ref.DPS} digits from the exact float64 inputs."
            f" Tolerance rtol {RTOL:g} unless stated. ln r is compared with rtol relative to max(1, |ln r|)."
        ),
        data=data,
    )
    t = rep.table(
        "functions",
        "",
        [("function", "function", ""), *[(c, c, ".1e") for c in cats], ("verdict", "verdict", "")],
    )
    for f in funcs:
        worst = {
            c: max(x["results"][f]["max_rel"] for x in data["cases"] if x["category"] == c) for c in cats
        }
        notes = sorted({x["results"][f]["note"] for x in data["cases"] if x["results"][f]["note"]})
        bound, why = BOUNDS.get(f, (RTOL, ""))
        ok = rep.check(f"{f} within its bound {bound:g}", all(w <= bound for w in worst.values()))
        verdict = ("ok" if ok else "**fails**") + (f" (bound {bound:g}: {why})" if why else "")
        t.add(function=f, verdict=verdict + ("; " + "; ".join(notes) if notes else ""), **worst)
    t = rep.table(
        "smooth_limit",
        "Smooth limit K⁽⁰⁾",
        [("name", "function", ""), ("err", "max error", ".1e"), ("verdict", "verdict", "")],
    )
    for name, err in data["smooth_limit"]:
        t.add(
            name=name,
            err=err,
            verdict="ok" if rep.check(f"{name} within {RTOL:g}", err <= RTOL) else "**fails**",
        )
    t = rep.table(
        "evolve",
        "Time evolution",
        [
            ("name", "case", ""),
            ("err", "max error", ".1e"),
            ("nfev", "solver evaluations", "d"),
            ("verdict", "verdict", ""),
        ],
        note=(
            "Bound rtol 1e-8: the integrator (LSODA) runs at rtol 1e-11 here (default 1e-9), so the ODE"
            " tolerance, not float64, limits the digits. Reference: mpmath Taylor integration (mp.odefun, 25"
            " digits); at τ = 1e6 the exact steady decay rate of ln T."
        ),
    )
    for name, err, nfev in data["evolve"]:
        ok = rep.check(f"{name} within 1e-8", err <= 1e-8)
        t.add(name=name, err=err, nfev=nfev, verdict="ok" if ok else "**fails**")
    t = rep.table(
        "sonine",
        "Sonine closures (levels 1-3) at the hard cases",
        [
            ("cat", "category", ""),
            ("label", "case", ""),
            ("level", "level", "d"),
            ("err", "max error of r, cos²", ".1e"),
            ("verdict", "verdict", ""),
        ],
        note=(
            "Against an mpmath root (30 digits) of the same closed equations. The closures are emitted in"
            " η and have no physical root near the smooth limit (reports/sonine.md): reported, never a"
            " silent NaN."
        ),
    )
    for cat, label, level, err, note in data["sonine"]:
        ok = err is None or rep.check(f"Sonine level {level} at {label} within 1e-9", err <= 1e-9)
        t.add(cat=cat, label=label, level=level, err=err, verdict=note or ("ok" if ok else "**fails**"))
    t = rep.table(
        "cases",
        "Per case",
        [("category", "category", ""), ("label", "case", ""), *[(f, f, ".1e") for f in funcs]],
    )
    for c in data["cases"]:
        t.add(category=c["category"], label=c["label"], **{f: c["results"][f]["max_rel"] for f in funcs})
    rep.text(
        "Public unscaled B, B0, B1, C0 are ~eta_t^2 and underflow for 1 - eps_t below ~1e-154: they are then"
        " excluded from the relative check (listed as underflow); the scaled coefficients"
        " (Bh = B/eta_t^2, ...) that the theory uses keep full precision."
    )
    return rep
