"""What is emitted into generated/, as data: one Spec per function (name, arguments, outputs,
docstring, paper equation, module).  emit.py renders these and nothing else.

A new formula: derive it, add a Spec here, `make regenerate`.  Outputs are built lazily, so
reading the spec costs nothing until a file is rendered.
"""

from dataclasses import dataclass, field

import sympy as sp

from . import paper
from . import relations as rel
from . import scaling as sc
from . import sonine as so
from .evolution import COEFFICIENT_NAMES, derive
from .model import eps_n, eta_n, eta_t, q

Y = sp.Symbol("y", positive=True)  # eta_t / q, the paper's recurring ratio
COS2 = sp.Symbol("cos2", real=True)


@dataclass(frozen=True)
class Spec:
    name: str
    args: tuple
    outputs: object  # () -> {key: expr}
    doc: str
    equation: str
    module: str = "formulas"
    prelude: dict = field(default_factory=dict)


def _cs():
    return tuple(rel.COEFF_SYMBOLS[k] for k in COEFFICIENT_NAMES)


def _scaled_args():
    u = sc.UNSCALED
    return (u["A"], u["C"], u["A0"], u["A1"], sc.Bh, sc.B0h, sc.B1h, sc.C0h)


def horner_forms(coefficients):
    """Each coefficient as content x Horner polynomial in (eta_t, y = eta_t/q, eta_n), checked equal."""
    out = {}
    for k, expr in coefficients.items():
        num, den = sp.fraction(sp.cancel(expr.subs(q, eta_t / Y)))
        if den.free_symbols:
            raise ValueError(f"coefficient {k} is not polynomial in eta_n, eta_t, eta_t/q")
        content, prim = sp.Poly(sp.expand(num), eta_t, Y, eta_n).primitive()
        form = content / den * sp.horner(prim.as_expr(), eta_t, Y, eta_n)
        if sp.cancel(form.subs(Y, eta_t / q) - expr) != 0:
            raise ValueError(f"Horner form of {k} differs from the derivation")
        out[k] = form
    return out


def _paper_coefficients():
    return paper.COEFFICIENTS


def _relations():
    r, x, cs = rel.r, rel.x, _cs()
    return [
        Spec(
            "coefficients_eta",
            (eta_n, eta_t, q),
            lambda: horner_forms(derive()[0]),
            "Derived A, B, C, A0, B0, C0, A1, B1 in tau = omega_E t, Horner forms in (eta_t, eta_t/q,"
            " eta_n).",
            "eqs. (13), (15)-(18)",
            prelude={Y: eta_t / q},
        ),
        Spec(
            "log_rates",
            (r, x, *cs[:3]),
            lambda: {"dlnT": rel.LOG_RATE_T, "dlnR": rel.LOG_RATE_R},
            "(1/T) dT/dtau and (1/R) dR/dtau with r = R/T and x of eq. (89).",
            "eq. (12)",
        ),
        Spec(
            "rhs_rx",
            (r, x, *cs),
            lambda: {"dr": rel.r_rate(), "dx": rel.x_rate()},
            "dr/dtau and dx/dtau.",
            "eqs. (88), (92)",
        ),
        Spec(
            "r_inf_linear",
            cs[:3],
            lambda: {"r": rel.r_inf_stable()},
            "r_inf^(0) in a form free of cancellation (hypot, both signs of A - C).",
            "eq. (93)",
        ),
        Spec(
            "x_inf_linear",
            (r, *cs),
            lambda: {"x": rel.x_inf_on_root()},
            "x_inf^(0) at r = r_inf^(0); valid only on that root.",
            "eqs. (94)-(95)",
        ),
        Spec(
            "cos2_of_x",
            (x,),
            lambda: {"cos2": rel.cos2_of_x()},
            "<cos^2 theta> = 1/3 + (6/5) x.",
            "eqs. (11), (89), (96)",
        ),
        Spec(
            "x_of_cos2",
            (COS2,),
            lambda: {"x": sp.solve(rel.cos2_of_x() - COS2, rel.x)[0]},
            "x = (5/6)(<cos^2 theta> - 1/3), the inverse of cos2_of_x.",
            "eq. (89)",
        ),
        Spec(
            "riccati",
            (r, *cs),
            rel.riccati,
            "a0, a1, a2 of dx/dtau = -a0 - a1 x - a2 x^2 at fixed r.",
            "eqs. (97), (97a)",
        ),
        Spec(
            "riccati_solution",
            (rel.a0, rel.a1, rel.a2),
            rel.riccati_stable,
            "tau_rel = 2/D and x_inf = -2 a0/(a1 + D), D = sqrt(a1^2 - 4 a0 a2): the solution of eq. (97);"
            " the printed (rel_time) D/2 is a typo.",
            "eqs. (98), (rel_time)",
        ),
        Spec(
            "x_regular_start",
            cs,
            lambda: {"x": rel.x_regular_start()},
            "x(0+) for a spin-free start r(0) = 0: the regular solution of eq. (92).",
            "eq. (92)",
        ),
        Spec(
            "smooth_limit_K0",
            (eps_n,),
            lambda: {"K0": rel.smooth_limit_K0()},
            "K0 = lim_{eps_t->1} <cos^2>_inf - 1/3 of the linear theory.",
            "eq. (20)",
        ),
        Spec(
            "smooth_limit_K0_exact",
            (eps_n,),
            lambda: {"K0": rel.smooth_limit_exact()},
            "The same limit of the exact fixed point of eqs. (88) = (92) = 0.",
            "eqs. (20), (88), (92)",
        ),
    ]


def _accurate():
    """Forms that stay accurate at the singular edges (derivation/scaling.py)."""
    forms, rs = sc.coefficient_forms, sc.scaled_relations
    P, Q, sa = sc.P, sc.Q, _scaled_args()
    d, s = sc.one_minus_eps_t, sc.one_plus_eps_t
    return [
        Spec(
            "etas",
            (eps_n, d, q),
            lambda: {k: sc.eta_forms()[k] for k in ("eta_n", "eta_t")},
            "eta_n and eta_t from eps_n, 1 - eps_t and q: the one eps -> eta map.",
            "eq. (def_etaeta)",
        ),
        Spec(
            "eta_forms",
            (eps_n, d, s, q),
            sc.eta_forms,
            "eta_n, eta_t, 1 - eta_n, 1 - eta_t, 1 - eta_t/q and ln eta_t from eps_n, 1 - eps_t, 1 + eps_t,"
            " q:"
            " the one eps -> eta map, with exact complements.",
            "eq. (def_etaeta)",
        ),
        Spec(
            "coefficient_forms",
            (sc.eta_n_bar, eta_t, sc.eta_t_bar, sc.y_bar, q),
            lambda: {k: forms()[k] for k in sc.SCALED_NAMES},
            "A, C, A0, A1 and Bh = B/eta_t^2, B0h, B1h, C0h from exact complements eta_n_bar = 1 - eta_n,"
            " eta_t_bar = 1 - eta_t, y_bar = 1 - eta_t/q.",
            "eqs. (13), (15)-(18)",
            prelude={sc.y: eta_t / q},
        ),
        Spec(
            "two_c_minus_a",
            (sc.eta_n_bar, eta_t, q),
            lambda: {"value": forms()["2C-A"]},
            "2C - A as one polynomial (exact where a2 = (C - B r)/2 -> 0).",
            "eqs. (13), (97a)",
            prelude={sc.y: eta_t / q},
        ),
        Spec(
            "a2_on_root",
            (sc.TWO_C_MINUS_A, sc.Bh, Q),
            lambda: {"a2": rs()["a2_root"]},
            "a2 at r = r_inf^(0), (2C - A - Bh Q)/2, no cancellation.",
            "eqs. (95), (97a)",
        ),
        Spec(
            "unscaled",
            (eta_t, sc.Bh, sc.B0h, sc.B1h, sc.C0h),
            lambda: {
                "B": sc.Bh * eta_t**2,
                "B0": sc.B0h * eta_t**2,
                "B1": sc.B1h * eta_t**2,
                "C0": sc.C0h * eta_t**2,
            },
            "B, B0, B1, C0 from their scaled forms (Bh = B/eta_t^2, ...).",
            "eqs. (13), (15)-(18)",
        ),
        Spec(
            "scale_b_type",
            (sc.e2, rel.B, rel.B0, rel.B1, rel.C0),
            lambda: {
                "Bh": rel.B / sc.e2,
                "B0h": rel.B0 / sc.e2,
                "B1h": rel.B1 / sc.e2,
                "C0h": rel.C0 / sc.e2,
            },
            "Bh = B/eta_t^2, B0h, B1h, C0h from unscaled coefficients (e.g. the printed ones).",
            "eqs. (13), (15)-(18)",
        ),
        Spec(
            "scaled_rates",
            (rel.x, P, Q, *sa),
            lambda: {k: rs()[k] for k in ("dlnT", "dlnR", "dlnr", "dx")},
            "d ln T, d ln R, d ln r, dx per dtau, with P = r eta_t^2, Q = eta_t^2/r.",
            "eqs. (12), (88), (92)",
        ),
        Spec(
            "x_inf_scaled",
            (P, Q, *sa),
            lambda: {"x": rs()["x_inf"]},
            "x_inf^(0) at r = r_inf^(0), with P = r eta_t^2, Q = eta_t^2/r.",
            "eq. (94)",
        ),
        Spec(
            "riccati_scaled",
            (P, Q, *sa),
            lambda: rs()["riccati"],
            "a0, a1, a2 with P = r eta_t^2, Q = eta_t^2/r.",
            "eq. (97a)",
        ),
        Spec(
            "x_start_scaled",
            (sc.Bh, sc.C0h),
            lambda: {"x": rs()["x_start"]},
            "x(0+) for r(0) = 0, -C0/(20 B), in scaled coefficients.",
            "eq. (92)",
        ),
        Spec(
            "u_scaled",
            (sc.UNSCALED["A"], sc.UNSCALED["C"], sc.Bh),
            lambda: {"u": rs()["u"]},
            "u eta_t^2 with u = (A - C)/(2 B); r_inf^(0) = exp(asinh u).",
            "eq. (93)",
        ),
    ]


def _sonine_rates(level):
    ev = so.evolution(level)
    return {k: v for k, v in ev.items() if k != "dr"}


def _sonine():
    """The Sonine closures of derivation/sonine.py (levels 1-3), module generated/sonine.py."""
    out = []
    for level in (1, 2, 3):
        terms = so.closure(level)[0]
        out.append(
            Spec(
                f"sonine{level}_rates",
                (eta_n, eta_t, q, *so.unknowns(level)),
                lambda level=level: _sonine_rates(level),
                f"d ln T, d ln R and d(coefficient) per dtau of the Sonine closure level {level}"
                f" ({', '.join(terms)}), from the collision rule and the ansatz of derivation/sonine.py.",
                "eq. (3) with the Sonine ansatz",
                module="sonine",
            )
        )
    all_terms = so.BASE + ("b10", "b01")
    out.append(
        Spec(
            "sonine_moments",
            tuple(so.COEFFICIENTS[t] for t in all_terms),
            lambda: {"cos2": so.cos2(all_terms), "cw2": so.cw2(all_terms)},
            "<cos^2 theta> and <(c.w)^2> of the ansatz, exact Maxwellian averages (b10 = b01 = 0 below level"
            " 3).",
            "eqs. (4), (11) with the Sonine ansatz",
            module="sonine",
        )
    )
    out.append(
        Spec(
            "sonine1_a02_self_rate",
            (eta_n, eta_t, q, rel.r),
            lambda: {"rate": so.coefficient_form(1)["da02"][(0, 1, 0, 0)]},
            "d(da02/dtau)/da02 of level 1: where it turns positive the w^4 moment stops relaxing"
            " (an algebraic tail in w; no polynomial closure has a physical root there).",
            "eq. (3) with the Sonine ansatz",
            module="sonine",
        )
    )
    return out


def specs():
    """Every emitted function, in file order."""
    paper = Spec(
        "paper_coefficients_eta",
        (eta_n, eta_t, q),
        _paper_coefficients,
        "The printed A..B1, exactly as printed (typos included).",
        "eqs. (13), (15)-(18)",
        module="paper_formulas",
    )
    return [*_relations(), *_accurate(), *_sonine(), paper]


CONSTANTS = {"COEFFICIENT_NAMES": COEFFICIENT_NAMES}  # emitted into generated/__init__.py
