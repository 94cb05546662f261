"""What the interpolated route interpolates (beyond the paper): the atlas's fields at its nodes.

The exact fixed point of eqs. (88) = (92) = 0 is the baseline: <cos^2 theta> is interpolated as
the DSMC's correction to it, r as the shift of u = sinh(ln r) (`r_of_shift`), the cumulants as
they are.  Shared by roughgas/atlas.py and verification/atlas_loo.py; the routes come from
`roughgas.fixed_point` and generated/, so that roughgas/theory.py can import roughgas.atlas.

No public API (``__all__`` is empty): a physicist calls `roughgas.atlas` instead.
"""

import numpy as np

import generated

from . import coefficients, fixed_point

__all__ = []

QUANTITIES = ("cos2", "u", "a20", "a02", "a11", "cw2")
A02_UNRELIABLE_NOISE = 3.0  # the noise of an unreliable node's a02 in the fit, in its stated errors


def baseline(en, et, q):
    """Compute ln r and <cos^2 theta> of the exact fixed point of eqs. (88) = (92) = 0, and eta_t^2.

    The route ``roughgas.theory.steady_state(method="exact")`` at rough points, the baseline of
    the interpolation (computed from `roughgas.fixed_point`, so that theory.py can import this
    module).

    Parameters
    ----------
    en, et, q : numpy.ndarray
        Points inside the box, of one shape.

    Returns
    -------
    log_r, cos2, eta_t2 : numpy.ndarray
        The exact route's ln r_inf and <cos^2 theta>_inf, and eta_t^2.
    """
    c, p = coefficients.scaled(en, et, q)
    lr, x = fixed_point.exact(c, p["log_eta_t"], fixed_point.log_r_inf(c, p["log_eta_t"]))
    return lr, generated.cos2_of_x(x)["cos2"], np.exp(2.0 * p["log_eta_t"])


def r_of_shift(shift, shift_err, log_r_exact, eta_t2):
    """Compute r and its relative error from the interpolated shift of u = sinh(ln r).

    The atlas interpolates r as ``shift`` = eta_t^2 (u_DSMC - u_exact) with u = sinh(ln r)
    = (r - 1/r)/2: u is the variable of eq. (93), r = u + sqrt(1 + u^2), and eta_t^2 u stays
    finite at the smooth limit; the shift is smooth where r itself turns from below 1 to
    ~eta_t^-2 within a few hundredths of eps_t (there ln(r_DSMC/r_exact) has a sharp dip).

    Parameters
    ----------
    shift, shift_err : numpy.ndarray
        The shift eta_t^2 (u_DSMC - u_exact) and its error.
    log_r_exact : numpy.ndarray
        The exact route's ln r.
    eta_t2 : numpy.ndarray
        The square of eta_t at the points.

    Returns
    -------
    r, r_rel_err : numpy.ndarray
        The ratio r = exp(asinh(u)) and its relative error, shift_err / (eta_t^2 cosh(ln r)).
    """
    u = np.sinh(log_r_exact) + shift / eta_t2
    lr = np.arcsinh(u)
    return np.exp(lr), shift_err / (eta_t2 * np.sqrt(1.0 + u**2))


def linear_route(en, et, q):
    """Compute ln r and <cos^2 theta> of the paper's linear route, eqs. (93)-(96).

    Parameters
    ----------
    en, et, q : numpy.ndarray
        Points inside the box, of one shape.

    Returns
    -------
    log_r, cos2 : numpy.ndarray
        The linear route's ln r_inf^(0), eq. (93), and <cos^2 theta>_inf, eq. (96).
    """
    c, p = coefficients.scaled(en, et, q)
    lr = fixed_point.log_r_inf(c, p["log_eta_t"])
    P, Q = fixed_point.pq(lr, p["log_eta_t"])
    return lr, generated.cos2_of_x(generated.x_inf_scaled(P, Q, **c)["x"])["cos2"]


def targets(nodes):
    """The interpolated quantities at the nodes and their noise: {name: (values, errors)}.

    cos2 as the DSMC's correction to the exact route, u as the shift of sinh(ln r) (see
    `r_of_shift`), the cumulants as they are (a02's noise inflated by A02_UNRELIABLE_NOISE
    where not reliable).

    Parameters
    ----------
    nodes : dict
        Arrays of the atlas's columns at the nodes (``a02_reliable`` boolean).

    Returns
    -------
    dict
        The values and one-sigma errors, {quantity: (values, errors)}, for the `QUANTITIES`.
    """
    n = nodes
    lr_ex, c_ex, e2 = baseline(n["eps_n"], n["eps_t"], n["q"])
    a02_noise = n["a02_total"] * np.where(n["a02_reliable"], 1.0, A02_UNRELIABLE_NOISE)
    return {
        "cos2": (n["cos2"] - c_ex, n["cos2_total"]),
        "u": (
            e2 * (np.sinh(np.log(n["r"])) - np.sinh(lr_ex)),
            e2 * np.cosh(np.log(n["r"])) * n["r_total"] / n["r"],
        ),
        "a20": (n["a20"], n["a20_total"]),
        "a02": (n["a02"], a02_noise),
        "a11": (n["a11"], n["a11_total"]),
        "cw2": (n["cw2"], n["cw2_total"]),
    }


def training(data, keep=None):
    """The nodes of an atlas and each quantity's training set.

    Parameters
    ----------
    data : dict
        The decoded data file.
    keep : array_like of bool, optional
        Which points to use (default all).

    Returns
    -------
    nodes : dict
        The columns at the kept points (``a02_reliable`` boolean).
    used : dict
        Per quantity, which nodes it uses: those with a finite value and a positive error.
    sets : dict
        Per quantity, its (coordinates, values, errors) at the nodes it uses.
    """
    pts = np.array(data["points"], float)
    keep = np.ones(len(pts), bool) if keep is None else np.asarray(keep, bool)
    n = {c: pts[keep, i] for i, c in enumerate(data["columns"])}
    n["a02_reliable"] = n["a02_reliable"] > 0.5
    x = coords(n["eps_n"], n["eps_t"], n["q"])
    used, sets = {}, {}
    for k, (y, e) in targets(n).items():
        used[k] = np.isfinite(y) & np.isfinite(e) & (e > 0)
        sets[k] = (x[used[k]], y[used[k]], e[used[k]])
    return n, used, sets


def coords(en, et, q):
    """The regression's coordinates: eps_n, eps_t and q/(1 + q)."""
    return np.column_stack([en, et, q / (1.0 + q)])
