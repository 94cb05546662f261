"""Relations that follow from the evolution equations, derived here independently of the paper.

Paper equations: (88), (92) (the x, r form), (93)-(96) (linear steady state), (97)/(97a) (Riccati
equation for x), (98) and (rel_time) (its solution), (20) (smooth limit), (11) (cos^2 and b).
Once derive() has shown that the derived rates take the forms (12) and (14) exactly, the relations
are derived in abstract coefficient symbols A..B1.
"""

from functools import cache

import sympy as sp

from .evolution import derive
from .model import ETA, R, T, a, b, eps_n, eta_n, eta_t, m, q

A, B, C, A0, B0, C0, A1, B1 = sp.symbols("A B C A0 B0 C0 A1 B1", real=True)
r, x, tau = sp.symbols("r x tau", real=True)
a0, a1, a2 = sp.symbols("a0 a1 a2", real=True)
COEFF_SYMBOLS = {"A": A, "B": B, "C": C, "A0": A0, "B0": B0, "C0": C0, "A1": A1, "B1": B1}

LOG_RATE_T = -A + B * (1 - x / 2) * r  # (1/T) dT/dtau, form (12), R = r T
LOG_RATE_R = B / r - C * (1 - x / 2)  # (1/R) dR/dtau


def r_rate():
    """dr/dtau = r [(1/R) dR/dtau - (1/T) dT/dtau], eq. (88)."""
    return sp.expand(r * (LOG_RATE_R - LOG_RATE_T))


def x_rate():
    """dx/dtau from form (14): x = b Tt Rt, so x'/x = b'/b + T'/T + R'/R, eq. (92).

    With 20 b' = -b [A1 + B1 r + 40 (T'/T + R'/R)] - (A0 + B0 r + C0/r)/(Tt Rt):
    20 x' = -x [A1 + B1 r + 20 (T'/T + R'/R)] - (A0 + B0 r + C0/r).
    """
    log_sum = LOG_RATE_T + LOG_RATE_R
    return sp.expand((-x * (A1 + B1 * r + 20 * log_sum) - (A0 + B0 * r + C0 / r)) / 20)


def r_inf():
    """The positive root of dr/dtau = 0 at x = 0, eq. (93); B > 0."""
    return ((A - C) + sp.sqrt((A - C) ** 2 + 4 * B**2)) / (2 * B)


def x_inf_linear():
    """x_inf^(0): dx/dtau = 0 without the x^2 term, at r = r_inf^(0), eq. (94) before using (95)."""
    lin = sp.Poly(x_rate(), x)
    return sp.simplify(-lin.coeff_monomial(1) / lin.coeff_monomial(x))


def x_inf_on_root():
    """x_inf^(0) of eq. (94) after eq. (95): -(A0 + B0 r + C0/r)/(A1 + B1 r - 40 C + 40 B/r).

    Derived from x_inf_linear() by eliminating A with the root condition A = C + B (r - 1/r);
    numerically preferable near the smooth limit (no B r^2 - A r cancellation).
    """
    return sp.factor(sp.simplify(x_inf_linear().subs(A, C + B * (r - 1 / r))))


def cos2_of_x():
    """<cos^2 theta> = 1/3 + (6/5) x, from eqs. (11) and (89)."""
    return sp.Rational(1, 3) + sp.Rational(6, 5) * x


def riccati():
    """a0, a1, a2 of dx/dtau = -a0 - a1 x - a2 x^2, eqs. (97), (97a)."""
    p = sp.Poly(-x_rate(), x)
    return {k: sp.expand(p.coeff_monomial(x**i)) for i, k in enumerate(("a0", "a1", "a2"))}


def riccati_solution():
    """The solution of eq. (97) with x(0) = 0, and its relaxation time; cf. eqs. (98), (rel_time).

    x(tau) = -a1/(2 a2) + D/(2 a2) tanh(D tau/2 + phi), D = sqrt(a1^2 - 4 a0 a2), tanh phi = a1/D.
    Hence x_inf = (D - a1)/(2 a2) and 1 - tanh(...) ~ 2 exp(-D tau): tau_rel = 2/D in the
    printed form tanh(tau/tau_rel + phi).
    """
    D = sp.sqrt(a1**2 - 4 * a0 * a2)
    phi = sp.atanh(a1 / D)
    sol = -a1 / (2 * a2) + D / (2 * a2) * sp.tanh(D * tau / 2 + phi)
    return {"x": sol, "x_inf": (D - a1) / (2 * a2), "tau_rel": 2 / D}


def substitute(expr, coefficients):
    """Replace the abstract symbols A..B1 by coefficient expressions."""
    return expr.subs({COEFF_SYMBOLS[k]: v for k, v in coefficients.items()})


@cache
def smooth_limit_K0():
    """K0 = lim_{eps_t -> 1} <cos^2>_inf - 1/3 from eq. (96) with the derived coefficients, eq. (20)."""
    coeffs, _ = derive()
    return smooth_limit(coeffs)


def smooth_limit(coeffs):
    """lim_{eta_t -> 0} of the linear <cos^2>_inf - 1/3, eqs. (93), (94), (96), for given coefficients.

    r_inf ~ (A - C)/B -> infinity as eta_t^-2; substitute r = rho/eta_t^2 and expand.
    """
    rho = sp.Symbol("rho", positive=True)
    s = sp.Symbol("s", positive=True)
    x0 = substitute(x_inf_linear(), coeffs)
    ratio = sp.limit(substitute((A - C) / B, coeffs) * eta_t**2, eta_t, 0)
    lead = sp.simplify(x0.subs(r, rho / s**2).subs(eta_t, s))
    k0 = sp.limit(lead.subs(rho, ratio), s, 0, "+")
    return sp.factor(sp.simplify(sp.Rational(6, 5) * k0.subs(eta_n, ETA[eta_n])))


def b_rate():
    """db/dtau from x = b T R/(q m^2 a^2): b' = (x' - x (T'/T + R'/R)) (q m^2 a^2)/(T R), eq. (14).

    Returned in T, R, b, q, m, a (abstract coefficients), with the x^2 term of eq. (92) kept.
    """
    scale = T * R / (q * m**2 * a**2)
    log_sum = (LOG_RATE_T + LOG_RATE_R).subs({x: b * scale, r: R / T})
    xdot = x_rate().subs({x: b * scale, r: R / T})
    return sp.simplify((xdot - b * scale * log_sum) / scale)


def r_inf_stable():
    """Eq. (93) without cancellation: with u = (A - C)/(2B) and s = |u| + sqrt(1 + u^2) >= 1,
    r = s for u >= 0 and r = 1/s for u < 0 (the roots of B r^2 - (A - C) r - B multiply to -1)."""
    u = (A - C) / (2 * B)
    s = sp.Abs(u) + sp.sqrt(1 + u**2)
    up, un = sp.Symbol("u", positive=True), sp.Symbol("u", negative=True)
    for branch, uu in ((s, up), (1 / s, un)):
        root = uu + sp.sqrt(1 + uu**2)
        assert sp.cancel(sp.expand(branch.subs({A: C + 2 * B * uu}) - root)) == 0
    return sp.Piecewise((s, u >= 0), (1 / s, True))


def riccati_stable():
    """tau_rel = 2/D and x_inf = -2 a0/(a1 + D) = (D - a1)/(2 a2) (no cancellation as a2 -> 0)."""
    D = sp.sqrt(a1**2 - 4 * a0 * a2)
    stable = -2 * a0 / (a1 + D)
    assert sp.simplify(stable - riccati_solution()["x_inf"]) == 0
    return {"tau_rel": 2 / D, "x_inf": stable, "D": D}


def x_regular_start():
    """x(0+) for a spin-free start, r(0) = 0: eq. (92) ~ -(B x + C0/20)/r as r -> 0, whose only
    regular solution starts at x = -C0/(20 B); meanwhile r ~ B tau, from eq. (88)."""
    residue = sp.limit(r * x_rate(), r, 0)
    (sol,) = sp.solve(residue, x)
    return sp.simplify(sol)


@cache
def smooth_limit_exact():
    """K0 of the full nonlinear fixed point, eqs. (88) = (92) = 0, as eps_t -> 1.

    With y = B r held fixed, eta_t -> 0 reduces eq. (88) to A y = (1 - x/2) y^2 and eq. (92) to a
    quadratic in x; the root continuous with the linear K0 is taken (rationalised form).
    """
    coeffs, _ = derive()
    y = sp.Symbol("y", positive=True)
    lim = {}
    for name, expr in (("r", r_rate() * B), ("x", x_rate())):
        e = substitute(expr.subs(r, y / B), coeffs)
        lim[name] = sp.factor(sp.cancel(sp.together(e)).subs(eta_t, 0))
    (y_of_x,) = sp.solve(lim["r"], y)
    quad = sp.Poly(sp.numer(sp.together(lim["x"].subs(y, y_of_x))), x)
    if quad.degree() != 2:
        raise ValueError(f"smooth limit: expected a quadratic in x, got degree {quad.degree()}")
    c2, c1, c0 = (sp.factor(c.subs(eta_n, ETA[eta_n])) for c in quad.all_coeffs())
    grid = [sp.Rational(k, 10) for k in range(11)]
    signs = {sp.sign(c1.subs(eps_n, e)) for e in grid}
    if len(signs) != 1:
        raise ValueError("smooth limit: the linear coefficient changes sign on eps_n in [0, 1]")
    x_exact = -2 * c0 / (c1 + signs.pop() * sp.sqrt(sp.expand(c1**2 - 4 * c2 * c0)))
    assert sp.simplify(sp.Rational(6, 5) * (-c0 / c1) - smooth_limit_K0()) == 0, "must equal eq. (20)"
    return sp.Rational(6, 5) * x_exact
