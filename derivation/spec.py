"""What is emitted into generated/, as data: one Spec per function (name, arguments, outputs,
docstring, paper equation, module).  emit.py renders these and nothing else.

A new formula: derive it, add a Spec here, `make regenerate`.  Outputs are built lazily, so
reading the spec costs nothing until a file is rendered.

The emitted docstrings are numpydoc: the summary and extended summary come from the Spec, the
Parameters section from ARGUMENTS (one description per argument name, shared by every function
that takes it), the Returns section from Spec.returns, else OUTPUTS, else ARGUMENTS (an output
named like an argument means the same), the See Also section from Spec.see_also and the
summaries of the functions it names.  The emitter refuses an argument or output without a
description.  Descriptions are reST (no ``|``, no trailing ``_``) and start with a capital
letter or a non-letter.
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
    summary: str  # one line, imperative mood, ends with a period (numpydoc SS01-SS06)
    doc: str  # extended summary; the emitter appends "Paper: <equation>."
    equation: str
    module: str = "formulas"
    prelude: dict = field(default_factory=dict)
    returns: dict = field(default_factory=dict)  # {output: meaning} where OUTPUTS/ARGUMENTS do not fit
    see_also: tuple = ()  # names of other emitted functions


ARGUMENT_TYPE = "float or ndarray"  # every emitted function broadcasts over all its arguments

_SOURCE = "source term A0 + B0 r + C0/r"
_COEFF_14 = "Coefficient {} of eqs. (15)-(18), in the {} of eq. (14) for the correlation b."
_SCALED = "Scaled coefficient {0}h = {0}/eta_t^2, finite at eta_t = 0."
_SONINE = "Sonine coefficient of {}, {} (c = v/sqrt(2T/m), w = omega/sqrt(2R/I))."

# {argument name: meaning, units, range, paper equation}: each written once, for every function
ARGUMENTS = {
    "eps_n": "Normal coefficient of restitution, in [0, 1].",
    "one_minus_eps_t": "1 - eps_t, in [0, 2] (eps_t the tangential coefficient of restitution, in [-1, 1]);"
    " exact in float64 near the smooth limit eps_t -> 1.",
    "one_plus_eps_t": "1 + eps_t, in [0, 2]; exact in float64 near eps_t -> -1.",
    "q": "Reduced moment of inertia, I = q m a^2, q > 0 (2/5 for homogeneous spheres).",
    "eta_n": "(1 + eps_n)/2, in [1/2, 1], eq. (def_etaeta).",
    "eta_t": "(q/(1 + q)) (1 - eps_t)/2, in [0, q/(1 + q)], eq. (def_etaeta).",
    "eta_n_bar": "1 - eta_n = (1 - eps_n)/2, in [0, 1/2], computed exactly (eta_forms).",
    "eta_t_bar": "1 - eta_t, in [1/(1 + q), 1], computed exactly (eta_forms).",
    "y_bar": "1 - eta_t/q, in [q/(1 + q), 1], computed exactly (eta_forms).",
    "eta_t2": "The square eta_t^2 > 0 that scales the B-type coefficients.",
    "r": "Temperature ratio r = R/T > 0 (rotational over translational).",
    "x": "Spin-velocity correlation x = b T R/(q m^2 a^2), eq. (89); <cos^2 theta> = 1/3 + (6/5) x.",
    "cos2": "<cos^2 theta>, theta the angle between velocity and angular velocity, in [0, 1].",
    "P": "Scaled ratio P = r eta_t^2, finite in the smooth limit.",
    "Q": "Scaled inverse ratio Q = eta_t^2/r.",
    "A": "Coefficient A of eq. (13), in (1/T) dT/dtau = -A + B r (1 - x/2), eq. (12).",
    "B": "Coefficient B of eq. (13), in both rates of eq. (12): -A + B r (1 - x/2) and B/r - C (1 - x/2).",
    "C": "Coefficient C of eq. (13), in (1/R) dR/dtau = B/r - C (1 - x/2), eq. (12).",
    "A0": _COEFF_14.format("A0", _SOURCE),
    "B0": _COEFF_14.format("B0", _SOURCE),
    "C0": _COEFF_14.format("C0", _SOURCE),
    "A1": _COEFF_14.format("A1", "decay rate A1 + B1 r"),
    "B1": _COEFF_14.format("B1", "decay rate A1 + B1 r"),
    "Bh": _SCALED.format("B"),
    "B0h": _SCALED.format("B0"),
    "B1h": _SCALED.format("B1"),
    "C0h": _SCALED.format("C0"),
    "two_c_minus_a": "2C - A, from two_c_minus_a (exact where it cancels).",
    "a0": "Coefficient a0 of the Riccati equation dx/dtau = -a0 - a1 x - a2 x^2, eq. (97a).",
    "a1": "Coefficient a1 of the Riccati equation dx/dtau = -a0 - a1 x - a2 x^2, eq. (97a).",
    "a2": "Coefficient a2 of the Riccati equation dx/dtau = -a0 - a1 x - a2 x^2, eq. (97a).",
    "a20": _SONINE.format("S2(c^2)", "a20 = (4/15)<c^4> - 1"),
    "a02": _SONINE.format("S2(w^2)", "a02 = (4/15)<w^4> - 1"),
    "a11": _SONINE.format("S1(c^2) S1(w^2)", "a11 = (4/9)<c^2 w^2> - 1"),
    "a00": _SONINE.format(
        "Psi = (c.w)^2 - c^2 w^2/3", "a00 = (4/5)<Psi>; the paper's ansatz (8) is a00 = 6x"
    ),
    "b10": _SONINE.format("Psi (c^2 - 7/2)", "b10 = (8/35)<Psi (c^2 - 7/2)>"),
    "b01": _SONINE.format("Psi (w^2 - 7/2)", "b01 = (8/35)<Psi (w^2 - 7/2)>"),
}

# {output name: meaning} for outputs that are not arguments of the same meaning
OUTPUTS = {
    "dlnT": "(1/T) dT/dtau, the logarithmic rate of the translational temperature.",
    "dlnR": "(1/R) dR/dtau, the logarithmic rate of the rotational temperature.",
    "dlnr": "(1/r) dr/dtau = (1/R) dR/dtau - (1/T) dT/dtau, eq. (88).",
    "dr": "dr/dtau, eq. (88).",
    "dx": "dx/dtau, eq. (92).",
    "tau_rel": "Relaxation time 2/D of x, in units of tau.",
    "x_inf": "Steady state -2 a0/(a1 + D) of x, the stable root.",
    "D": "Discriminant root D = sqrt(a1^2 - 4 a0 a2).",
    "K0": "The limit eps_t -> 1 of <cos^2 theta>_inf - 1/3 of the linear theory, eq. (20).",
    "log_eta_t": "ln eta_t, finite wherever 1 - eps_t > 0 (no underflow of eta_t).",
    "cw2": "<(c.w)^2> of the reduced velocities c = v/sqrt(2T/m), w = omega/sqrt(2R/I).",
    **{f"d{k}": f"d{k}/dtau, the rate of the Sonine coefficient {k}." for k in so.BASE + ("b10", "b01")},
}

_R_INF = {"r": "Steady temperature ratio r_inf^(0) = R/T of the linear theory, eq. (93)."}
_X_INF = {"x": "Steady correlation x_inf^(0), eq. (94)."}
_X_START = {"x": "Correlation x(0+) = -C0/(20 B) right after a spin-free start."}

# module docstrings of generated/: (summary, extended summary)
MODULES = {
    "formulas": (
        "Formula kernels of the paper's theory, derived again from the collision rule.",
        "The coefficients A..B1 of eqs. (13), (15)-(18) in the time unit tau = omega_E t (4/3 of"
        " the printed ones; A1 also corrects a printed typo), the relations that follow from the"
        " evolution equations (12), (14), and forms of them that stay accurate at the singular"
        " edges (exact complements 1 - eps_t, 1 + eps_t; scaled variables P = r eta_t^2,"
        " Q = eta_t^2/r, Bh = B/eta_t^2 near the smooth limit).",
    ),
    "sonine": (
        "Sonine closures of the homogeneous cooling state, levels 1-3 (beyond the paper).",
        "Ansatz, with reduced velocities c = v/sqrt(2T/m) and w = omega/sqrt(2R/I):"
        " f = f_M [1 + a20 S2(c^2) + a02 S2(w^2) + a11 S1(c^2) S1(w^2) + a00 Psi"
        " + b10 Psi (c^2 - 7/2) + b01 Psi (w^2 - 7/2)], with S1(x) = 3/2 - x,"
        " S2(x) = x^2/2 - 5x/2 + 15/8 and Psi = (c.w)^2 - c^2 w^2/3.  Level 1 is linear in the"
        " coefficients (the published baseline), level 2 the exact moment equations of the same"
        " ansatz, level 3 level 2 with b10 and b01.  Derived in derivation/sonine.py; time is the"
        " paper's tau = omega_E t.",
    ),
    "paper_formulas": (
        "The coefficients exactly as printed in the paper, typos included.",
        "For comparison with the derivation (generated.formulas), and for coefficients='paper'"
        " in roughgas.theory; the printed time unit is tau' = (4/3) omega_E t.",
    ),
}
PACKAGE = (
    "Generated formulas of the rough-sphere theory (numpy only; importable without sympy).",
    "Formula kernels emitted from derivation/spec.py: they take eta's, exact complements or"
    " coefficient values and do not validate their inputs.  The validated public API is"
    " roughgas.theory (coefficients, steady_state, relaxation, evolve) and roughgas.parameters."
    "  Every function broadcasts over its arguments (floats or numpy arrays) and returns a dict of"
    " its outputs by name.",
)
CONSTANTS = {"COEFFICIENT_NAMES": COEFFICIENT_NAMES}  # emitted into generated/__init__.py
CONSTANT_DOCS = {
    "COEFFICIENT_NAMES": "The names of the coefficients of eqs. (13), (15)-(18), in the paper's order."
}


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
            "Evaluate the derived coefficients A, B, C, A0, B0, C0, A1, B1.",
            "Derived from the collision rule in the time unit tau = omega_E t (4/3 of the printed"
            " coefficients; A1 also without the printed typo), as Horner forms in (eta_t, eta_t/q, eta_n).",
            "eqs. (13), (15)-(18)",
            prelude={Y: eta_t / q},
            see_also=("paper_coefficients_eta", "coefficient_forms"),
        ),
        Spec(
            "log_rates",
            (r, x, *cs[:3]),
            lambda: {"dlnT": rel.LOG_RATE_T, "dlnR": rel.LOG_RATE_R},
            "Compute the logarithmic rates of the translational and rotational temperatures.",
            "(1/T) dT/dtau = -A + B r (1 - x/2) and (1/R) dR/dtau = B/r - C (1 - x/2), with r = R/T"
            " and x of eq. (89).",
            "eq. (12)",
            see_also=("rhs_rx", "scaled_rates"),
        ),
        Spec(
            "rhs_rx",
            (r, x, *cs),
            lambda: {"dr": rel.r_rate(), "dx": rel.x_rate()},
            "Compute the right-hand sides dr/dtau and dx/dtau of the closed (r, x) system.",
            "Eq. (88) for the temperature ratio r = R/T and eq. (92) for the correlation x, the x^2"
            " term kept.",
            "eqs. (88), (92)",
            see_also=("log_rates", "scaled_rates"),
        ),
        Spec(
            "r_inf_linear",
            cs[:3],
            lambda: {"r": rel.r_inf_stable()},
            "Compute the steady temperature ratio r_inf^(0) of the linear theory.",
            "The positive root of B r^2 - (A - C) r - B = 0 (eq. (88) at x = 0) in a form free of"
            " cancellation: with u = (A - C)/(2 B), r = abs(u) + sqrt(1 + u^2) for u >= 0 and its"
            " inverse for u < 0.",
            "eq. (93)",
            returns=_R_INF,
            see_also=("u_scaled", "x_inf_linear"),
        ),
        Spec(
            "x_inf_linear",
            (r, *cs),
            lambda: {"x": rel.x_inf_on_root()},
            "Compute the steady correlation x_inf^(0) of the linear theory at r = r_inf^(0).",
            "The value -(A0 + B0 r + C0/r)/(A1 + B1 r - 40 C + 40 B/r) of eq. (94), with A eliminated"
            " by the root condition (95): valid only at r = r_inf^(0).",
            "eqs. (94)-(95)",
            returns=_X_INF,
            see_also=("r_inf_linear", "x_inf_scaled"),
        ),
        Spec(
            "cos2_of_x",
            (x,),
            lambda: {"cos2": rel.cos2_of_x()},
            "Convert the correlation x into <cos^2 theta>.",
            "The relation <cos^2 theta> = 1/3 + (6/5) x of eqs. (11) and (89).",
            "eqs. (11), (89), (96)",
            see_also=("x_of_cos2",),
        ),
        Spec(
            "x_of_cos2",
            (COS2,),
            lambda: {"x": sp.solve(rel.cos2_of_x() - COS2, rel.x)[0]},
            "Convert <cos^2 theta> into the correlation x.",
            "The relation x = (5/6)(<cos^2 theta> - 1/3), the inverse of cos2_of_x.",
            "eq. (89)",
            see_also=("cos2_of_x",),
        ),
        Spec(
            "riccati",
            (r, *cs),
            rel.riccati,
            "Compute the coefficients a0, a1, a2 of the Riccati equation for x at fixed r.",
            "Eq. (92) ordered in powers of x at fixed r: dx/dtau = -a0 - a1 x - a2 x^2.",
            "eqs. (97), (97a)",
            see_also=("riccati_solution", "riccati_scaled"),
        ),
        Spec(
            "riccati_solution",
            (rel.a0, rel.a1, rel.a2),
            rel.riccati_stable,
            "Solve the Riccati equation for its relaxation time and stable steady state.",
            "With D = sqrt(a1^2 - 4 a0 a2): tau_rel = 2/D, and x_inf = -2 a0/(a1 + D), the stable root"
            " written without cancellation as a2 -> 0.  This is the solution of eq. (97); the printed"
            " relaxation time D/2 of eq. (rel_time) is a typo.",
            "eqs. (98), (rel_time)",
            see_also=("riccati", "riccati_scaled"),
        ),
        Spec(
            "x_regular_start",
            cs,
            lambda: {"x": rel.x_regular_start()},
            "Compute the correlation x(0+) right after a spin-free start r(0) = 0.",
            "As r -> 0, eq. (92) behaves as -(B x + C0/20)/r, whose only regular solution starts at"
            " x = -C0/(20 B); meanwhile r grows as B tau, eq. (88).",
            "eq. (92)",
            returns=_X_START,
            see_also=("x_start_scaled",),
        ),
        Spec(
            "smooth_limit_K0",
            (eps_n,),
            lambda: {"K0": rel.smooth_limit_K0()},
            "Compute K0, the smooth limit of <cos^2 theta>_inf - 1/3 in the linear theory.",
            "The limit eps_t -> 1 of <cos^2 theta>_inf - 1/3 from eq. (96) with the derived"
            " coefficients, a function of eps_n only.",
            "eq. (20)",
            see_also=("smooth_limit_K0_exact",),
        ),
        Spec(
            "smooth_limit_K0_exact",
            (eps_n,),
            lambda: {"K0": rel.smooth_limit_exact()},
            "Compute K0 from the exact fixed point instead of the linear one.",
            "The same limit eps_t -> 1 of <cos^2 theta>_inf - 1/3, for the fixed point of the full"
            " eqs. (88) = (92) = 0 (the root continuous with the linear K0).",
            "eqs. (20), (88), (92)",
            returns={"K0": "The limit eps_t -> 1 of <cos^2 theta>_inf - 1/3 at the exact fixed point."},
            see_also=("smooth_limit_K0",),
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
            "Map the coefficients of restitution to eta_n and eta_t.",
            "The one eps -> eta map, eta_n = (1 + eps_n)/2 and eta_t = q (1 - eps_t)/(2 (1 + q)),"
            " from eps_n, 1 - eps_t and q.",
            "eq. (def_etaeta)",
            see_also=("eta_forms",),
        ),
        Spec(
            "eta_forms",
            (eps_n, d, s, q),
            sc.eta_forms,
            "Map the coefficients of restitution to the eta's, their exact complements and ln eta_t.",
            "The one eps -> eta map: eta_n, eta_t, 1 - eta_n, 1 - eta_t, 1 - eta_t/q and ln eta_t from"
            " eps_n, 1 - eps_t, 1 + eps_t and q, written so that no small quantity is a difference of"
            " large ones.",
            "eq. (def_etaeta)",
            see_also=("etas", "coefficient_forms"),
        ),
        Spec(
            "coefficient_forms",
            (sc.eta_n_bar, eta_t, sc.eta_t_bar, sc.y_bar, q),
            lambda: {k: forms()[k] for k in sc.SCALED_NAMES},
            "Evaluate the coefficients from exact complements, scaled to stay finite at the edges.",
            "A, C, A0, A1 and the scaled Bh = B/eta_t^2, B0h, B1h, C0h (time unit tau = omega_E t),"
            " from the complements eta_n_bar = 1 - eta_n, eta_t_bar = 1 - eta_t and y_bar = 1 - eta_t/q"
            " of eta_forms: accurate near the elastic and smooth limits and for extreme q.",
            "eqs. (13), (15)-(18)",
            prelude={sc.y: eta_t / q},
            see_also=("eta_forms", "coefficients_eta", "unscaled"),
        ),
        Spec(
            "two_c_minus_a",
            (sc.eta_n_bar, eta_t, q),
            lambda: {"value": forms()["2C-A"]},
            "Evaluate 2C - A as one polynomial.",
            "Exact where a2 = (C - B r)/2 -> 0, so where 2C and A nearly cancel; the input of a2_on_root.",
            "eqs. (13), (97a)",
            prelude={sc.y: eta_t / q},
            returns={"value": "2C - A."},
            see_also=("a2_on_root",),
        ),
        Spec(
            "a2_on_root",
            (sc.TWO_C_MINUS_A, sc.Bh, Q),
            lambda: {"a2": rs()["a2_root"]},
            "Compute the Riccati coefficient a2 at r = r_inf^(0) without cancellation.",
            "a2 = (C - B r)/2 of eq. (97a) with B r = A - C + B/r from eq. (95): (2C - A - Bh Q)/2.",
            "eqs. (95), (97a)",
            returns={"a2": "Coefficient a2 of the Riccati equation at r = r_inf^(0)."},
            see_also=("two_c_minus_a", "riccati_scaled"),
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
            "Convert the scaled coefficients Bh, B0h, B1h, C0h back to B, B0, B1, C0.",
            "B = Bh eta_t^2, and likewise B0, B1 and C0.",
            "eqs. (13), (15)-(18)",
            see_also=("scale_b_type", "coefficient_forms"),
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
            "Scale the B-type coefficients B, B0, B1, C0 by 1/eta_t^2.",
            "Bh = B/eta_t^2, and likewise B0h, B1h and C0h, from unscaled coefficients (e.g. the"
            " printed ones): the inverse of unscaled.",
            "eqs. (13), (15)-(18)",
            see_also=("unscaled",),
        ),
        Spec(
            "scaled_rates",
            (rel.x, P, Q, *sa),
            lambda: {k: rs()[k] for k in ("dlnT", "dlnR", "dlnr", "dx")},
            "Compute d ln T, d ln R, d ln r and dx per dtau in scaled variables.",
            "Eqs. (12), (88) and (92) with P = r eta_t^2, Q = eta_t^2/r and the scaled B-type"
            " coefficients: only finite quantities, even where r_inf ~ eta_t^-2 leaves the float64"
            " range.",
            "eqs. (12), (88), (92)",
            see_also=("log_rates", "rhs_rx"),
        ),
        Spec(
            "x_inf_scaled",
            (P, Q, *sa),
            lambda: {"x": rs()["x_inf"]},
            "Compute the steady correlation x_inf^(0) at r = r_inf^(0) in scaled variables.",
            "Eq. (94) after eq. (95), with P = r eta_t^2 and Q = eta_t^2/r.",
            "eq. (94)",
            returns=_X_INF,
            see_also=("x_inf_linear",),
        ),
        Spec(
            "riccati_scaled",
            (P, Q, *sa),
            lambda: rs()["riccati"],
            "Compute the Riccati coefficients a0, a1, a2 in scaled variables.",
            "Eq. (97a) with P = r eta_t^2, Q = eta_t^2/r and the scaled B-type coefficients.",
            "eq. (97a)",
            see_also=("riccati", "a2_on_root", "riccati_solution"),
        ),
        Spec(
            "x_start_scaled",
            (sc.Bh, sc.C0h),
            lambda: {"x": rs()["x_start"]},
            "Compute x(0+) for a spin-free start from the scaled coefficients.",
            "x(0+) = -C0/(20 B) = -C0h/(20 Bh), for r(0) = 0.",
            "eq. (92)",
            returns=_X_START,
            see_also=("x_regular_start",),
        ),
        Spec(
            "u_scaled",
            (sc.UNSCALED["A"], sc.UNSCALED["C"], sc.Bh),
            lambda: {"u": rs()["u"]},
            "Compute u eta_t^2, where u = (A - C)/(2 B) fixes r_inf^(0).",
            "r_inf^(0) = u + sqrt(1 + u^2) = exp(asinh u); scaled by eta_t^2, u stays finite in the"
            " smooth limit.",
            "eq. (93)",
            returns={"u": "The product u eta_t^2 = (A - C)/(2 Bh)."},
            see_also=("r_inf_linear",),
        ),
    ]


LEVELS = {
    1: "linear in the coefficients (collision weight 1 + Phi(1) + Phi(2), equations linearised), the"
    " published baseline",
    2: "the exact moment equations of the ansatz (weight [1 + Phi(1)][1 + Phi(2)], no truncation)",
    3: "level 2 with b10 and b01 added, so <cos^2 theta> and <(c.w)^2> are no longer tied to one number",
}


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
                f"Compute the rates of the Sonine closure of level {level}.",
                f"d ln T, d ln R and d(coefficient) per dtau for the coefficients {', '.join(terms)},"
                f" from the collision rule and the ansatz of derivation/sonine.py: {LEVELS[level]}.",
                "eq. (3) with the Sonine ansatz",
                module="sonine",
                see_also=(*(f"sonine{k}_rates" for k in (1, 2, 3) if k != level), "sonine_moments"),
            )
        )
    all_terms = so.BASE + ("b10", "b01")
    out.append(
        Spec(
            "sonine_moments",
            tuple(so.COEFFICIENTS[t] for t in all_terms),
            lambda: {"cos2": so.cos2(all_terms), "cw2": so.cw2(all_terms)},
            "Compute <cos^2 theta> and <(c.w)^2> of the Sonine ansatz.",
            "Exact Maxwellian averages, linear in the coefficients (b10 = b01 = 0 below level 3).",
            "eqs. (4), (11) with the Sonine ansatz",
            module="sonine",
            see_also=("sonine3_rates", "cos2_of_x"),
        )
    )
    out.append(
        Spec(
            "sonine1_a02_self_rate",
            (eta_n, eta_t, q, rel.r),
            lambda: {"rate": so.coefficient_form(1)["da02"][(0, 1, 0, 0)]},
            "Compute d(da02/dtau)/da02 of the level-1 Sonine closure.",
            "Where it turns positive the w^4 moment stops relaxing (an algebraic tail in w; no"
            " polynomial closure has a physical root there).",
            "eq. (3) with the Sonine ansatz",
            module="sonine",
            returns={"rate": "The self-rate d(da02/dtau)/da02; positive where a02 runs away."},
            see_also=("sonine1_rates",),
        )
    )
    return out


def specs():
    """Every emitted function, in file order."""
    paper = Spec(
        "paper_coefficients_eta",
        (eta_n, eta_t, q),
        _paper_coefficients,
        "Evaluate the coefficients A, B, C, A0, B0, C0, A1, B1 exactly as printed.",
        "Typos included, in the printed time unit tau' = (4/3) omega_E t: for comparison with the"
        " derivation.",
        "eqs. (13), (15)-(18)",
        module="paper_formulas",
        see_also=("coefficients_eta",),
    )
    return [*_relations(), *_accurate(), *_sonine(), paper]
