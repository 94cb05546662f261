"""The relaxation to the steady state: the paper's Riccati relaxation of x at fixed r, eqs. (97),
(97a) and (98), and the decay rates of the full linearised eqs. (88), (92).

Part of roughgas.theory, which re-exports `Relaxation`, `relaxation`, `RelaxationRates` and
`relaxation_rates` and documents them: no public API of its own (``__all__`` is empty).
"""

from dataclasses import dataclass

import numpy as np

import generated

from .fixed_point import log_r_inf, pq
from .result import _Result
from .routes import steady_state
from .scaled_coefficients import _scaled

__all__ = []


@dataclass(frozen=True)
class Relaxation(_Result):
    """The Riccati relaxation of x, eqs. (97)-(98): a0, a1, a2, tau_rel and x_inf.

    Returned by `relaxation`.  Arrays of the broadcast parameter shape (numpy scalars for a
    single point), read as attributes or as keys.

    Parameters
    ----------
    a0 : numpy.ndarray
        The constant a0 of dx/dtau = -a0 - a1 x - a2 x^2, eq. (97a).
    a1 : numpy.ndarray
        The linear coefficient a1 of eq. (97a).
    a2 : numpy.ndarray
        The quadratic coefficient a2 = (C - B r_inf)/2 of eq. (97a).
    tau_rel : numpy.ndarray
        The relaxation time 2/sqrt(a1^2 - 4 a0 a2) of the tanh(tau/tau_rel + phi) of eq. (98),
        in the time unit of the coefficients.
    x_inf : numpy.ndarray
        The stable root of a0 + a1 x + a2 x^2 = 0.
    log_r_inf : numpy.ndarray
        The logarithm of r_inf^(0) of eq. (93), at which eq. (97a) is evaluated.

    See Also
    --------
    relaxation : The function that computes it.

    Examples
    --------
    >>> from roughgas import theory
    >>> rel = theory.relaxation(0.9, 0.5, 0.4)
    >>> rel.keys()
    ['a0', 'a1', 'a2', 'tau_rel', 'x_inf', 'log_r_inf']
    >>> round(float(rel["tau_rel"]), 4)
    2.2786
    """

    a0: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    tau_rel: np.ndarray  # 2/sqrt(a1^2 - 4 a0 a2): the time in tanh(tau/tau_rel + phi) of eq. (98)
    x_inf: np.ndarray  # stable root of a0 + a1 x + a2 x^2 = 0
    log_r_inf: np.ndarray  # ln r_inf^(0)


def relaxation(eps_n, eps_t, q, *, coefficients="derived", one_minus_eps_t=None):
    """Compute a0, a1, a2 of eq. (97a) and the relaxation time of eq. (98).

    With r fixed at r_inf^(0) of eq. (93), eq. (92) becomes the Riccati equation (97),
    dx/dtau = -a0 - a1 x - a2 x^2, with a0, a1, a2 of eq. (97a); eq. (98) is its solution.
    The printed eq. (rel_time), tau_rel = (1/2) sqrt(a1^2 - 4 a0 a2), is a typo: eq. (98)
    solves eq. (97) with tau_rel = 2/sqrt(a1^2 - 4 a0 a2) (reports/comparison.md, eq:98 and
    eq:rel_time), which is what is returned.  Where a0 a2 > 0 the tanh of eq. (98) becomes a
    coth; tau_rel and x_inf are the same.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1] (1 elastic).
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1) (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules); the results have the
        broadcast shape (numpy scalars for a single point).
    coefficients : {"derived", "paper"}, default "derived"
        The coefficients A..B1 as derived (time tau = omega_E t) or as printed in the paper
        (time tau' = (4/3) omega_E t); rates and times are per unit of that time.
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in (0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.

    Returns
    -------
    Relaxation
        ``a0``, ``a1``, ``a2``, ``tau_rel``, ``x_inf`` and ``log_r_inf``, arrays of the
        broadcast shape (numpy scalars for a single point).

    Raises
    ------
    ValueError
        If any point has eps_t = 1 (smooth spheres have no steady state), or `coefficients`
        is not one of its choices;
        naming the parameter and its range where eps_n, eps_t, one_minus_eps_t or q is out of
        range, or the shapes where they do not broadcast.

    See Also
    --------
    relaxation_rates : The decay rates of the full linearised eqs. (88), (92).
    evolve : The full time evolution.

    Examples
    --------
    >>> from roughgas import theory
    >>> rel = theory.relaxation(0.9, 0.5, 0.4)
    >>> round(float(rel.tau_rel), 4), round(float(rel.x_inf), 5)
    (2.2786, -0.00306)
    >>> round(float(rel.a0), 5), round(float(rel.a1), 4), round(float(rel.a2), 4)
    (0.00269, 0.8783, 0.0949)
    """
    c, le, smooth, p = _scaled(eps_n, eps_t, q, coefficients, one_minus_eps_t, with_parameters=True)
    if np.any(smooth):
        raise ValueError("relaxation: eps_t = 1 (smooth spheres) has no steady state; use eps_t < 1")
    lr = log_r_inf(c, le)
    P, Q = pq(lr, le)
    a = generated.riccati_scaled(P, Q, **c)
    if coefficients == "derived":  # on the root a2 = (2C - A - Bh Q)/2 keeps its digits
        t2 = generated.two_c_minus_a(p["eta_n_bar"], p["eta_t"], p["q"])["value"]
        a["a2"] = generated.a2_on_root(t2, c["Bh"], Q)["a2"]
    sol = generated.riccati_solution(a["a0"], a["a1"], a["a2"])
    return Relaxation(
        a0=a["a0"][()],
        a1=a["a1"][()],
        a2=a["a2"][()],
        tau_rel=sol["tau_rel"][()],
        x_inf=sol["x_inf"][()],
        log_r_inf=np.asarray(lr)[()],
    )


@dataclass(frozen=True)
class RelaxationRates(_Result):
    """Decay rates of small deviations from the exact fixed point of eqs. (88), (92).

    Returned by `relaxation_rates`.  Arrays of the broadcast parameter shape (numpy scalars
    for a single point), read as attributes or as keys.

    Parameters
    ----------
    slow : numpy.ndarray
        The smaller decay rate, per unit of tau; ln r relaxes mostly with it.
    fast : numpy.ndarray
        The larger decay rate, per unit of tau; x and <cos^2 theta> relax mostly with it.
    log_r_inf : numpy.ndarray
        The logarithm of r_inf at the exact fixed point.
    x_inf : numpy.ndarray
        The correlation x_inf of eq. (89) at the exact fixed point.

    See Also
    --------
    relaxation_rates : The function that computes it.

    Examples
    --------
    >>> from roughgas import theory
    >>> rates = theory.relaxation_rates(0.9, [0.0, 0.5], 0.4)
    >>> rates.slow.round(4).tolist(), rates.fast.round(4).tolist()
    ([0.1567, 0.0553], [0.8748, 0.8784])
    """

    slow: np.ndarray  # smaller decay rate (per unit tau) of the linearised eqs. (88), (92)
    fast: np.ndarray  # larger decay rate
    log_r_inf: np.ndarray
    x_inf: np.ndarray


def relaxation_rates(eps_n, eps_t, q, *, coefficients="derived"):
    """Compute the decay rates of small deviations from the exact fixed point of eqs. (88), (92).

    The rates are minus the eigenvalues -slow, -fast of the Jacobian of (d ln r/dtau, dx/dtau),
    eqs. (88) and (92), in (ln r, x) at the exact fixed point (`steady_state` with
    method="exact"), by central differences of the generated rates.  Near the fixed point ln r
    and x relax as combinations of exp(-slow tau) and exp(-fast tau): r mostly with the slow
    rate, x (and <cos^2 theta>) mostly with the fast one.  A complex pair gives its real part
    twice.  Beyond the paper, which approximates r by r_inf (`relaxation`).

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1] (1 elastic).
    eps_t : float or array_like
        Tangential coefficient of restitution, in [-1, 1) (1 smooth, -1 perfectly rough).
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules); the results have the
        broadcast shape (numpy scalars for a single point).
    coefficients : {"derived", "paper"}, default "derived"
        The coefficients A..B1 as derived (time tau = omega_E t) or as printed in the paper
        (time tau' = (4/3) omega_E t); rates and times are per unit of that time.

    Returns
    -------
    RelaxationRates
        ``slow``, ``fast`` (per unit of tau), ``log_r_inf`` and ``x_inf``, arrays of the
        broadcast shape (numpy scalars for a single point).

    Raises
    ------
    ValueError
        If any point has eps_t = 1 (smooth spheres have no steady state), or `coefficients`
        is not one of its choices; naming the parameter and its range where eps_n, eps_t or q
        is out of range, or the shapes where they do not broadcast.
    RuntimeError
        If the Newton iteration for the exact fixed point does not converge.

    See Also
    --------
    relaxation : The paper's relaxation time of x at fixed r, eq. (98).

    Examples
    --------
    >>> from roughgas import theory
    >>> rates = theory.relaxation_rates(0.9, 0.5, 0.4)
    >>> round(float(rates.slow), 4), round(float(rates.fast), 4)
    (0.0553, 0.8784)
    """
    c, le, smooth = _scaled(eps_n, eps_t, q, coefficients, None)
    if np.any(smooth):
        raise ValueError("relaxation_rates: eps_t = 1 (smooth spheres) has no steady state; use eps_t < 1")
    ss = steady_state(eps_n, eps_t, q, method="exact", coefficients=coefficients)
    y = [np.asarray(ss.log_r, float), np.asarray(ss.x, float)]

    def rates(lr, x):
        P, Q = pq(lr, le)
        out = generated.scaled_rates(x, P, Q, **c)
        return np.asarray(out["dlnr"], float), np.asarray(out["dx"], float)

    jac = [[None, None], [None, None]]
    for j in range(2):
        h = 1e-6 * np.maximum(1.0, np.abs(y[j]))
        up = [y[k] + (h if k == j else 0.0) for k in range(2)]
        dn = [y[k] - (h if k == j else 0.0) for k in range(2)]
        fu, fd = rates(*up), rates(*dn)
        for i in range(2):
            jac[i][j] = (fu[i] - fd[i]) / (2.0 * h)
    tr = jac[0][0] + jac[1][1]
    det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0]
    disc = np.sqrt(np.maximum(tr * tr / 4.0 - det, 0.0))
    slow, fast = -(tr / 2.0 + disc), -(tr / 2.0 - disc)
    return RelaxationRates(slow=slow[()], fast=fast[()], log_r_inf=y[0][()], x_inf=y[1][()])
