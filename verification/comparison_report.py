"""`make compare`: reports/comparison.md (for people) and reports/comparison.json (for tools).

Rows come from comparison.py and relation_checks.py; the Monte Carlo rows here estimate the rates
dT/dtau, dR/dtau, d<Delta>/dtau at b = 0 and their b-derivatives with the numpy collision rule.
Every Monte Carlo number (evidence()) keeps only the digits its error supports, so the reports'
bytes do not depend on the machine's SIMD paths (tests/test_bytes.py).
"""

import copy
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import sympy as sp

import roughgas.collision
import roughgas.parameters
from derivation import paper
from derivation.evolution import COEFFICIENT_NAMES, rates_in_x
from derivation.model import R, T, a, eta_values, m, x

from . import cache, montecarlo
from .comparison import (
    SAMPLES,
    Z_PASS,
    average_mc,
    average_rows,
    coefficient_rows,
    expansion_mc,
    intermediate_rows,
    mc_check,
    z_score,
)
from .relation_checks import relation_rows, riccati_check
from .tables import Report

MC_POINTS = (  # (eps_n, eps_t, q, r): smooth-ish, rough, very rough with small q
    (0.9, 0.5, 0.4, 1.0),
    (0.8, -0.5, 0.4, 0.7),
    (0.7, 0.0, 0.2, 2.0),
)
MC_SAMPLES = 4_000_000
ROUNDING = (
    "Monte Carlo numbers carry only the digits their error supports: σ to 2 significant digits, MC to"
    " the place of σ's second digit; z-scores and verdicts are drawn from these rounded numbers."
)
# The dispatch numpy's transcendental functions ran on (cache.runtime()) is machine-dependent, so it
# stays out of reports/ (whose bytes must not depend on the machine): it is stored with the cached
# result in .cache/verification/comparison-<key>.json ("runtime") and printed by `make compare`.
PROVENANCE = {
    "monte_carlo": {
        "rounding": ROUNDING,
        "samples": {"averages": SAMPLES, "expansions": SAMPLES, "rates": MC_SAMPLES},
    },
    "numpy_dispatch": "not recorded here (machine-dependent): see .cache/verification/comparison-*.json",
}
# Which coefficients each rate tests.
TESTS = {
    "dT/dtau": "A, B",
    "dR/dtau": "B, C",
    "dDelta/dtau": "A0, B0, C0",
    "d/db dT/dtau": "B and the factor (1 - x/2)",
    "d/db dR/dtau": "C and the factor (1 - x/2)",
    "d/db dDelta/dtau": "A1, B1",
}


def _printed_rates(coeffs, r_, q_):
    """Rates predicted by the printed eqs. (12), (14) for coefficient values (T = 1, R = r)."""
    TtRt = r_ / q_
    A, B, C, A0, B0, C0, A1, B1 = (coeffs[k] for k in COEFFICIENT_NAMES)
    return {
        "dT/dtau": -A + B * r_,
        "dR/dtau": B - C * r_,
        "dDelta/dtau": -1.5 * TtRt * (A0 + B0 * r_ + C0 / r_),
        "d/db dT/dtau": -B / 2 * r_ * TtRt,
        "d/db dR/dtau": C / 2 * r_ * TtRt,
        "d/db dDelta/dtau": -1.5 * TtRt**2 * (A1 + B1 * r_),
    }


def _derived_rates(sub, r_, q_):
    rates = rates_in_x()
    TtRt = r_ / q_
    out = {}
    for name, key in (("T", "dT/dtau"), ("R", "dR/dtau"), ("Delta", "dDelta/dtau")):
        e = rates[name].subs(sub)
        out[key] = float(e.subs(x, 0))
        out["d/db " + key] = float(sp.diff(e, x)) * TtRt
    return out


def _run_point(point, samples=MC_SAMPLES):
    return list(point), montecarlo.rates(*point, seed=7, samples=samples)


def rate_mc(samples=MC_SAMPLES, workers=2):
    """[(point, {quantity: (mc, stderr)})] at each point of MC_POINTS, rounded; workers=1 in process."""
    if workers == 1:
        return [_run_point(p, samples) for p in MC_POINTS]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(_run_point, MC_POINTS, [samples] * len(MC_POINTS)))


def rate_check(row, estimate):
    """A rate row's Monte Carlo numbers, z-scores (from the rounded numbers) and verdict."""
    val, err = estimate
    z = {k: z_score(val, err, row[k]) for k in ("derived", "paper", "paper_unit_corrected")}
    row.update(mc=val, stderr=err, z=z, supports=[k for k, zz in z.items() if abs(zz) < Z_PASS])
    return row


def monte_carlo_rows(workers=2, mc=None):
    """MC rows at each point of MC_POINTS, with derived and printed predictions and a verdict
    (mc: the estimates of rate_mc, computed if not given)."""
    rows = []
    for (en, et, qq, rr), values in rate_mc(workers=workers) if mc is None else mc:
        sub = {**eta_values(en, et, qq), m: 1, a: 1, T: 1, R: rr}
        num = {k: float(v.subs(sub)) for k, v in paper.COEFFICIENTS.items()}
        printed = _printed_rates(num, rr, qq)
        corrected = _printed_rates({k: 4 * v / 3 for k, v in num.items()}, rr, qq)
        derived = _derived_rates(sub, rr, qq)
        for quantity, estimate in values.items():
            row = {
                "quantity": quantity,
                "eps_n": en,
                "eps_t": et,
                "q": qq,
                "r": rr,
                "mc": None,
                "stderr": None,
                "derived": derived[quantity],
                "paper": printed[quantity],
                "paper_unit_corrected": corrected[quantity],
                "z": None,
                "supports": None,
                "tests": TESTS[quantity],
            }
            rows.append(rate_check(row, estimate))
    return rows


def _attach_mc(rows, mc):
    """Give each coefficient row the Monte Carlo verdicts of the rates that test it."""
    for row in rows:
        if row["kind"] != "coefficient":
            continue
        name = row["id"].split(":")[1]
        tests = [m for m in mc if name in m["tests"].replace(",", " ").split()]
        row["monte_carlo"] = [
            {
                "quantity": m["quantity"],
                "eps_n": m["eps_n"],
                "eps_t": m["eps_t"],
                "q": m["q"],
                "r": m["r"],
                "z": m["z"],
                "supports": m["supports"],
            }
            for m in tests
        ]


def evidence(scale=1.0, workers=2):
    """Every Monte Carlo number of the comparison, rounded (montecarlo.significant), with `scale`
    times the report's samples: {"averages": {id: (mc, stderr)}, "expansions": ..., "rates": ...}."""
    n = int(SAMPLES * scale)
    return {
        "averages": average_mc(samples=n),
        "expansions": expansion_mc(samples=n),
        "rates": rate_mc(int(MC_SAMPLES * scale), workers),
    }


def evidence_of(data):
    """The Monte Carlo evidence a built comparison holds (what with_evidence replaces)."""
    checks = {r["id"]: r["monte_carlo"] for r in data["rows"] if isinstance(r.get("monte_carlo"), dict)}
    kinds = {r["id"]: r["kind"] for r in data["rows"]}
    out = {"averages": {}, "expansions": {}, "rates": []}
    for rid, c in checks.items():
        out["averages" if kinds[rid] == "average" else "expansions"][rid] = (c["mc"], c["stderr"])
    for r in data["monte_carlo"]:
        point = [r["eps_n"], r["eps_t"], r["q"], r["r"]]
        if not out["rates"] or out["rates"][-1][0] != point:
            out["rates"].append((point, {}))
        out["rates"][-1][1][r["quantity"]] = (r["mc"], r["stderr"])
    return out


def with_evidence(data, ev):
    """A built comparison with other Monte Carlo numbers: the verdicts redrawn from the stored
    predictions, without sympy (tests/test_bytes.py renders it)."""
    data = copy.deepcopy({k: data[k] for k in ("rows", "monte_carlo")})
    mc = {**ev["averages"], **ev["expansions"]}
    for row in data["rows"]:
        c = row.get("monte_carlo")
        if isinstance(c, dict):
            point = {k: c[k] for k in ("Ttilde", "Rtilde", "eps_n", "eps_t", "q") if k in c}
            row["monte_carlo"] = mc_check(mc[row["id"]], c["derived_value"], c["paper_value"], point)
    values = [(tuple(p), q, e) for p, by_quantity in ev["rates"] for q, e in by_quantity.items()]
    for row, (point, quantity, estimate) in zip(data["monte_carlo"], values, strict=True):
        assert (row["eps_n"], row["eps_t"], row["q"], row["r"], row["quantity"]) == (*point, quantity)
        rate_check(row, estimate)
    _attach_mc(data["rows"], data["monte_carlo"])
    return data


def build(ev=None):
    """All rows and Monte Carlo rows; ev: the Monte Carlo evidence, computed if not given."""
    ev = evidence() if ev is None else ev
    rows = (
        average_rows(mc=ev["averages"])
        + intermediate_rows(mc=ev["expansions"])
        + coefficient_rows()
        + relation_rows()
    )
    mc = monte_carlo_rows(mc=ev["rates"])
    _attach_mc(rows, mc)
    riccati_check(rows)
    return {"rows": rows, "monte_carlo": mc}


def _cell(s, limit=140):
    s = str(s).replace("|", "\\|").replace("\n", " ")
    return s if len(s) <= limit else s[: limit - 1] + "…"


def _numeric(r):
    """The numeric-check cell of a row."""
    chk = r.get("monte_carlo")
    if r["kind"] == "coefficient":
        ok = sum("derived" in m["supports"] for m in chk)
        return f"MC: {ok}/{len(chk)} rates support derived (see Monte Carlo table)"
    if chk:
        return (
            f"MC {montecarlo.text(chk['mc'], chk['stderr'])}; z(derived) = {chk['z_derived']:.2f},"
            f" z(paper) = {chk['z_paper']:.2f} → {chk['supports']}"
        )
    c = r.get("numeric_check")
    if r["id"] == "eq:rel_time":
        return (
            f"eq. (97) integrated: decay rate {c['measured_decay_rate']:.6g};"
            f" derived 2/τ_rel = {c['2/tau_rel_derived']:.6g}, printed {c['2/tau_rel_printed']:.6g}"
        )
    if c:
        return (
            f"{c['states']} random collisions: max rel. dev. derived {c['max_rel_dev_derived']:.1e},"
            f" paper {c['max_rel_dev_paper']:.1e}"
        )
    return ""


def _verdict(r):
    if r["kind"] == "coefficient" and r.get("match_in_paper_unit"):
        return "differ by 4/3 (time unit)"
    return "agree" if r["match"] else "**differ**"


SECTIONS = (
    ("average", "Tabulated averages, eqs. (43)–(85), Sec. A.2"),
    ("intermediate", "Intermediate expansions, eqs. (38)–(42), (86), (87)"),
    ("coefficient", "Coefficients, eqs. (13), (15)–(18)"),
    ("relation", "Relations"),
    ("claim", "Claims"),
)


def render(data):
    """The Report of a built comparison (rows and Monte Carlo rows; a cached result's runtime aside)."""
    rows, mc = data["rows"], data["monte_carlo"]
    bad = [r for r in rows if not r["match"]]
    rep = Report(
        "comparison",
        "Derived against printed: Kranz, Brilliantov, Pöschel, Zippelius",
        intro=(
            "Generated by `make regenerate` (`python -m verification comparison`). Do not edit.\n\n"
            f"{len(rows)} rows, {len(rows) - len(bad)} agree, {len(bad)} differ."
        ),
        data={"rows": rows, "monte_carlo": mc, "provenance": PROVENANCE},
    )
    lines = ["## Where the printed paper differs", ""]
    for r in bad:
        lines.append(f"- **{r['id']}** ({r['kind']}): {r['note']}")
        lines.append(f"  - exact difference (derived − printed): `{_cell(r['difference'], 400)}`")
    lines += [
        "",
        "Symbols: `nutilde` = ν√(T/mπ), `Ttilde` = T/m, `Rtilde` = R/I; time τ = ω_E t with"
        " ω_E = 16(πT/m)^{1/2} n a² g₂(2a) as the paper states. Relations use abstract A…B1.",
    ]
    rep.text("\n".join(lines))
    cols = [
        ("id", "id", ""),
        ("paper", "paper", ""),
        ("derived", "derived", ""),
        ("verdict", "verdict", ""),
        ("numeric", "numeric check", ""),
    ]
    for kind, title in SECTIONS:
        t = rep.table(kind, title, cols)
        for r in (r for r in rows if r["kind"] == kind):
            t.add(
                id=r["id"],
                paper=f"`{_cell(r['paper'])}`",
                derived=f"`{_cell(r['derived'])}`",
                verdict=_verdict(r),
                numeric=_numeric(r),
            )
    t = rep.table(
        "monte_carlo",
        "Monte Carlo of the evolution rates",
        [
            ("quantity", "quantity", ""),
            ("eps_n", "ε_n", "g"),
            ("eps_t", "ε_t", "g"),
            ("q", "q", "g"),
            ("r", "r", "g"),
            ("mc", "MC ± σ", ""),
            ("derived", "derived", ".6g"),
            ("paper", "paper", ".6g"),
            ("paper_unit_corrected", "paper ×4/3", ".6g"),
            ("supports", "within 4σ", ""),
            ("tests", "tests", ""),
        ],
        note=(
            f"{MC_SAMPLES:.0e} collision-weighted pairs per point, numpy collision rule, units m = a = T = 1,"
            " R = r. 'paper ×4/3' uses the printed coefficients in the stated unit τ = ω_E t. " + ROUNDING
        ),
    )
    for r in mc:
        cells = {k: r[k] for k, *_ in t.columns}
        cells.update(mc=montecarlo.text(r["mc"], r["stderr"]), supports=", ".join(r["supports"]) or "none")
        t.add(**cells)
    rep.check(
        "every Monte Carlo rate supports the derived value", all("derived" in r["supports"] for r in mc)
    )
    avg = [r["monte_carlo"] for r in rows if r["kind"] == "average" and r.get("monte_carlo")]
    rep.check(
        f"every tabulated average agrees with Monte Carlo within {Z_PASS:g} sigma",
        all(abs(c["z_derived"]) < Z_PASS for c in avg),
        f"{len(avg)} averages",
    )
    return rep


def _inputs():
    """What the comparison checks, by content: the emitted formulas, the derivation that produced
    them and the printed ones (derivation/, the Sonine closures aside), and the checking code."""
    here = Path(__file__).resolve().parent
    gen = sorted((here.parent / "generated").glob("*.py"))
    der = sorted(p for p in (here.parent / "derivation").glob("*.py") if not p.name.startswith("sonine"))
    code = [
        here / f for f in ("comparison.py", "relation_checks.py", "montecarlo.py", "comparison_report.py")
    ]
    return [*gen, *der, *code, Path(roughgas.collision.__file__), Path(roughgas.parameters.__file__)]


def _settings():
    return {"mc_points": MC_POINTS, "mc_samples": MC_SAMPLES}


def _dispatch(runtime):
    if not runtime:
        return "Monte Carlo taken from the given evidence"
    simd = runtime["simd_extensions"]
    return (
        f"Monte Carlo computed with numpy {runtime['numpy_version']}, SIMD baseline"
        f" {' '.join(simd['baseline'])}, dispatched {' '.join(simd['found']) or 'none'}"
    )


def report(progress=print, full=False, evidence=None):
    """reports/comparison.{md,json}; the rows and Monte Carlo evidence are cached by content.

    Where nothing is cached, evidence (as evidence_of gives it) replaces the Monte Carlo run and the
    result is not cached: tests/test_generated.py checks the committed report that way.
    """
    inputs, settings = _inputs(), _settings()
    data = None if full else cache.lookup("comparison", inputs, settings)
    how = "unchanged inputs, cached results"
    if data is None and evidence is not None:
        data, how = build(evidence), "computed from the given Monte Carlo evidence"
    elif data is None:
        data, how = {**build(), "runtime": cache.runtime()}, "computed"
        cache.store("comparison", inputs, settings, data)
    progress(f"  comparison: {how}; {_dispatch(data.get('runtime'))}")
    return render(data)
