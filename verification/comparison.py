"""Derived against printed: the appendix averages, the intermediate expansions and the coefficients.

Each row is {"id", "kind", "paper", "derived", "match", "difference", "note", ...} and carries an
independent numeric verdict (Monte Carlo, or a pointwise check with the numpy collision rule).
"""

import numpy as np
import sympy as sp

from derivation import paper
from derivation.averages import average, table
from derivation.evolution import derive
from derivation.model import (
    COMPONENTS,
    PRE,
    Rtilde,
    Ttilde,
    a,
    contact_velocity,
    dot,
    eta_values,
    gain,
    m,
    momentum_transfer,
    nutilde,
    pair_R,
    pair_T,
    q,
    v1,
    v2,
    w1,
    w2,
)
from derivation.moments import collision_average, weight
from derivation.observables import OBSERVABLES, TABLE

from . import montecarlo

MC_POINT = {"Ttilde": 1.2, "Rtilde": 0.8}
EXPANSION_POINT = {"eps_n": 0.8, "eps_t": 0.2, "q": 0.4}
Z_PASS = 4.0
SAMPLES = 2_000_000  # collision-weighted pairs of each Monte Carlo estimate of averages and expansions


def _s(expr):
    return sp.sstr(expr)


def _numeric_fn(expr):
    f = sp.lambdify(COMPONENTS, expr, "numpy")
    return lambda v, V, w, W: f(*v.T, *V.T, *w.T, *W.T) * np.ones(len(v))


def z_score(mc, err, value):
    """(mc - value)/err from the rounded Monte Carlo numbers (montecarlo.significant), to 2 decimals,
    so that it and the verdicts drawn from it are as machine-independent as they are."""
    return round((mc - value) / err, 2)


def mc_check(estimate, derived, printed, point):
    """The Monte Carlo check of a row: the rounded (mc, stderr), the two predictions at the point,
    their z-scores and which of them lie within Z_PASS."""
    mc, err = estimate
    zd, zp = z_score(mc, err, derived), z_score(mc, err, printed)
    ok_d, ok_p = abs(zd) < Z_PASS, abs(zp) < Z_PASS
    supports = {(True, True): "both", (True, False): "derived", (False, True): "paper"}
    return {
        "mc": mc,
        "stderr": err,
        "derived_value": derived,
        "paper_value": printed,
        "z_derived": zd,
        "z_paper": zp,
        "supports": supports.get((ok_d, ok_p), "neither"),
        **point,
    }


def average_mc(seed=11, samples=SAMPLES):
    """Monte Carlo of every tabulated average at MC_POINT: {id: (mc, stderr)}, rounded."""
    obs = {name: _numeric_fn(OBSERVABLES[name]) for name, _ in TABLE.values()}
    weights = {kind: _numeric_fn(weight(kind)) for _, kind in TABLE.values()}

    def batch(*pair):
        wts = {kind: f(*pair) for kind, f in weights.items()}
        return {rid: obs[name](*pair) * wts[kind] for rid, (name, kind) in TABLE.items()}

    return montecarlo.estimate(batch, -1.0, MC_POINT["Ttilde"], MC_POINT["Rtilde"], seed, samples)


def average_rows(seed=11, samples=SAMPLES, mc=None):
    """One row per tabulated average, eqs. (43)-(85) and Sec. A.2, with a Monte Carlo check
    (mc: the estimates of average_mc, computed if not given)."""
    derived = table()
    mc = average_mc(seed, samples) if mc is None else mc
    at = {nutilde: 1, Ttilde: MC_POINT["Ttilde"], Rtilde: MC_POINT["Rtilde"]}
    rows = []
    for rid, (name, kind) in TABLE.items():
        d, p = derived[rid], paper.AVERAGES[rid]
        diff = sp.simplify(d - p)
        note = f"<{name}>^({kind})"
        if diff != 0:
            note += f"; printed value is {sp.simplify(p / d)} x the derived one: typo."
            if rid == "sec:A.2":
                note += (
                    " Not carried: eq. (12)'s factor (1 - x/2) needs the derived value; the"
                    " printed one would give (1 - x)."
                )
        check = mc_check(mc[rid], float(d.subs(at)), float(p.subs(at)), MC_POINT)
        rows.append(
            {
                "id": rid,
                "kind": "average",
                "paper": _s(p),
                "derived": _s(d),
                "match": diff == 0,
                "difference": _s(diff),
                "note": note,
                "monte_carlo": check,
            }
        )
    return rows


def _delta_a(vel):
    return dot(vel[0], vel[2]) ** 2 + dot(vel[1], vel[3]) ** 2


def _delta_b(vel):
    return dot(vel[0], vel[0]) * dot(vel[2], vel[2]) + dot(vel[1], vel[1]) * dot(vel[3], vel[3])


def _params(point):
    en, et, qq = point["eps_n"], point["eps_t"], point["q"]
    return {**eta_values(en, et, qq), a: 1, m: 1}


def expansion_mc(seed=12, samples=SAMPLES):
    """Monte Carlo of <(b12 - 1)Delta_A,B> of eqs. (39)-(42) at EXPANSION_POINT: {id: (mc, stderr)}."""
    pt = EXPANSION_POINT
    weights = {kind: _numeric_fn(weight(kind)) for _, kind, _ in paper.EXPANSIONS.values()}

    def batch(*pair):
        ch = montecarlo.changes(*pair, pt["eps_n"], pt["eps_t"], pt["q"])
        wts = {kind: f(*pair) for kind, f in weights.items()}
        return {rid: wts[kind] * ch[obs] for rid, (obs, kind, _) in paper.EXPANSIONS.items()}

    return montecarlo.estimate(batch, -1.0, 1.0, 1.0, seed, samples)


def _expansion_rows(seed=12, samples=SAMPLES, mc=None):
    """eqs. (39)-(42): direct average of (b12 - 1)Delta_A,B against the printed combination."""
    pt = EXPANSION_POINT
    sub = {**_params(pt), nutilde: 1, Ttilde: 1, Rtilde: 1}
    mc = expansion_mc(seed, samples) if mc is None else mc
    rows = []
    for rid, (obs, kind, combo) in paper.EXPANSIONS.items():
        lhs = collision_average(gain(_delta_a if obs == "Delta_A" else _delta_b), kind)
        rhs = sp.expand(sum(c * average(nm, kind) for nm, c in combo.items()))
        diff = sp.factor(sp.simplify(lhs - rhs))
        printed = " + ".join(f"({_s(c)})*<{nm}>^({kind})" for nm, c in combo.items())
        note = f"<(b12-1){obs}>^({kind}); printed expansion: {printed}."
        if rid.endswith("even"):
            note += " Claim in the text: same form as the order-0 expansion."
        if diff != 0:
            note += (
                (
                    " Exactly explained by a sign typo in the coefficient of"
                    " <[(nxv).w][(nxW).V]>^odd: printed 8 eta_t^2/q, derived -8 eta_t^2/q."
                    " Carried into A1 (see coef:A1)."
                )
                if rid == "eq:42"
                else ""
            )
        check = mc_check(mc[rid], float(lhs.subs(sub)), float(rhs.subs(sub)), pt)
        rows.append(
            {
                "id": rid,
                "kind": "intermediate",
                "paper": _s(rhs),
                "derived": _s(lhs),
                "match": diff == 0,
                "difference": _s(diff),
                "note": note,
                "monte_carlo": check,
            }
        )
    return rows


def _pointwise(derived, printed, numeric, seed=13, size=1000):
    """Max |expr - numpy collision| over random states for polynomial identities."""
    pt = EXPANSION_POINT
    sub = _params(pt)
    fd, fp = _numeric_fn(derived.subs(sub)), _numeric_fn(printed.subs(sub))
    rng = np.random.default_rng(seed)
    pair = tuple(rng.normal(size=(size, 3)) for _ in range(4))
    ref = numeric(pair)
    scale = np.max(np.abs(ref))
    return {
        "states": size,
        **pt,
        "max_rel_dev_derived": float(np.max(np.abs(fd(*pair) - ref)) / scale),
        "max_rel_dev_paper": float(np.max(np.abs(fp(*pair) - ref)) / scale),
    }


def _identity_rows():
    """eqs. (38), (86), (87): polynomial identities of the collision rule."""
    pt = EXPANSION_POINT
    delta = momentum_transfer(contact_velocity(v1, v2, w1, w2))
    generic = dict(zip(paper.delta, delta))
    d38 = sp.expand(gain(_delta_a))
    p38 = sp.expand(paper.EQ38.subs(generic))
    d86 = sp.expand(3 / (4 * m) * gain(pair_T))
    d87 = sp.expand(3 / (4 * m) * gain(pair_R))

    def num(key, factor):
        return lambda p: factor * montecarlo.changes(*p, pt["eps_n"], pt["eps_t"], pt["q"])[key]

    items = [
        ("eq:38", d38, p38, num("Delta_A", 1.0), "(b12-1)Delta_A as a polynomial identity"),
        ("eq:86", d86, paper.EQ86, num("T", 0.75), "(3/4m)(b12-1)T, pair part (m/3)(v1^2+v2^2)"),
        ("eq:87", d87, paper.EQ87, num("R", 0.75), "(3/4m)(b12-1)R, pair part (I/3)(w1^2+w2^2)"),
    ]
    rows = []
    for rid, d, p, numeric, what in items:
        diff = sp.factor(sp.expand(d - p))
        note = what + "."
        if rid == "eq:38":
            generic_diff = sp.expand(_eq38_generic() - paper.EQ38)
            note += f" Also holds for a generic delta vector: {generic_diff == 0}."
        if rid == "eq:87" and diff != 0:
            note += (
                " Sign typo: the printed (eta_t/q + 1) and (2 eta_t/q + 1) should be"
                " (eta_t/q - 1) and (2 eta_t/q - 1). Not carried: eq. (13)'s C agrees."
            )
        rows.append(
            {
                "id": rid,
                "kind": "intermediate",
                "paper": _s(p),
                "derived": _s(d),
                "match": diff == 0,
                "difference": _s(diff),
                "note": note,
                "numeric_check": _pointwise(d, p, numeric),
            }
        )
    return rows


def _eq38_generic():
    d = paper.delta
    s = d.cross(sp.Matrix([0, 0, 1])) * -1 / (q * a)  # n x delta
    post = (v1 - d, v2 + d, w1 + s, w2 + s)
    return sp.expand(_delta_a(post) - _delta_a(PRE))


def intermediate_rows(mc=None):
    """Rows for eqs. (38)-(42), (86), (87) (mc: the estimates of expansion_mc, computed if not given)."""
    identities = _identity_rows()
    return identities[:1] + _expansion_rows(mc=mc) + identities[1:]


def coefficient_rows():
    """One row per coefficient of eqs. (13), (15)-(18)."""
    derived, _ = derive()
    rows = []
    for k, d in derived.items():
        p = paper.COEFFICIENTS[k]
        diff = sp.factor(sp.simplify(d - p))
        unit = sp.factor(sp.simplify(sp.Rational(3, 4) * d - p))
        note = "Derived in the stated unit tau = omega_E t. "
        if unit == 0:
            note += (
                "Derived = (4/3) x printed exactly: a time-unit convention. The printed"
                " coefficients use tau' = (4/3) omega_E t; in that unit they agree."
            )
            cause = "convention"
        else:
            note += (
                f"Beyond the 4/3 time unit, (3/4) derived - printed = {_s(unit)}: carried"
                " from the sign typo in eq. (42). In the paper's unit the term"
                " (1/3)(eta_t^2/q)(24 eta_t/q - 37) should read (1/3)(eta_t^2/q)(24 eta_t/q - 57)."
            )
            cause = "carried"
        rows.append(
            {
                "id": f"coef:{k}",
                "kind": "coefficient",
                "paper": _s(p),
                "derived": _s(d),
                "match": diff == 0,
                "difference": _s(diff),
                "note": note,
                "cause": cause,
                "match_in_paper_unit": unit == 0,
                "derived_in_paper_unit": _s(sp.factor(sp.Rational(3, 4) * d)),
            }
        )
    return rows
