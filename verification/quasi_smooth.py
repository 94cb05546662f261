"""The quasi-smooth spin tail: a Kesten process for the spin of one particle (issue 22).

The collision rule, eq. (3), gives each spin
    w1' = w1 - eps P_n (w1 + w2) + (eps/a) n x v12,   eps = eta_t/q,   P_n = 1 - n n,
so for a spin far in the tail (|w1| >> |w2|, a|w1| >> |v12|) one collision multiplies w1^2 by
    A = |w1 - eps P_n w1|^2/|w1|^2 = 1 - eps (2 - eps) sin^2(theta),
theta the angle between n and w1 (isotropic: the collision frequency and n depend on the
velocities only), while between collisions the scaled w~^2 = (3/2) w^2/<w^2> grows as exp(zeta tau),
zeta = -dlnR/dtau = C (1 - x/2) - B/r the steady cooling rate (eq. (12)), one collision per particle
per unit tau.  A multiplicative process with mean-zero log drift at order eps and a log variance at
order eps^2 has a power-law tail (Kesten 1973), P(w~^2 > k) ~ k^-s, s the root of
    zeta s = 1 - <(1 - eps (2 - eps) sin^2 theta)^s>,         (Poisson collisions)
which for eps -> 0 (zeta -> 4 eps/3 (1 - eps)) tends to s = 13/8 independently of eps_n and q:
<w~^4>, hence a02, would then diverge.  Two effects cut the tail off: a spin w kicks its own velocity
by eta_t a n x w per collision, so for w~^2 >~ 1/lambda, lambda = eta_t^2 r/q (finite as eta_t -> 0
since r ~ 1/eta_t^2), the particle's collision rate grows with its spin and the tail steepens; and
the finite time it takes the log of a spin to diffuse, t_tail = 1/(0.7 eps^2) (drift^2/(2 variance)
of the log process, 26/15 eps^2 and 32/15 eps^2 per collision).

`tail_model` turns this into a spin marginal with a cutoff (the local-Kesten tail): the local exponent
s(x) solves zeta s = nu(x) (1 - <(1 - eps (2 - eps) sin^2 theta)^s>), nu(x) the hard-sphere collision
rate of a particle of reduced speed^2 c_th^2 + (2/3) lambda x (c_th Maxwellian) over the mean rate; the
survival function is the Maxwellian's up to where its log-slope reaches s(x), then exp(-int s(x)/x dx).
"""

import numpy as np
from scipy import stats as sps
from scipy.optimize import brentq
from scipy.special import erf

from roughgas import theory
from roughgas.parameters import etas

_U, _WU = np.polynomial.legendre.leggauss(64)
_U, _WU = (_U + 1) / 2, _WU / 2  # cos(theta) on [0, 1]


def tail_time(eps):
    """1/(0.7 eps^2): the relaxation time (collisions per particle) of the log-spin process."""
    return 1.0 / (0.7 * eps**2)


def kesten_root(zeta, eps):
    """The root s > 0 of zeta s = 1 - <(1 - eps (2 - eps) sin^2 theta)^s> (inf if none below 500)."""
    beta = eps * (2.0 - eps)

    def f(s):
        return zeta * s - (1.0 - float(np.sum(_WU * (1.0 - beta * (1.0 - _U**2)) ** s)))

    return float(brentq(f, 1e-6, 500.0)) if f(500.0) > 0 else float("inf")


def tail_exponent(eps_n, eps_t, q, r, cos2=1 / 3):
    """The Kesten exponent s of P(w~^2 > k) ~ k^-s at the steady r and <cos^2 theta> (no cutoff).

    zeta = C (1 - x/2) - B/r, eq. (12), x = (5/6)(cos2 - 1/3) (eq. 89).  Returns {"s", "zeta", "eps",
    "lambda"}: s = inf when the tail is lighter than any power; lambda = eta_t^2 r/q.
    """
    c = theory.coefficients(eps_n, eps_t, q)
    eta = float(etas(eps_n, eps_t, q)[1])
    eps = eta / q
    x = (cos2 - 1 / 3) * 5 / 6
    zeta = float(c["C"]) * (1 - x / 2) - float(c["B"]) / r
    return {"s": kesten_root(zeta, eps), "zeta": zeta, "eps": eps, "lambda": eta**2 * r / q}


_T, _WT = np.polynomial.laguerre.laggauss(40)
_WT = _WT * 2 / np.sqrt(np.pi) * np.sqrt(_T)  # c^2 = t of a Maxwellian reduced speed


def _nu_hs(c):
    """Hard-sphere collision rate of reduced speed c against a Maxwellian, over its mean."""
    c = np.maximum(c, 1e-12)
    return (np.exp(-(c**2)) / np.sqrt(np.pi) + (c + 1 / (2 * c)) * erf(c)) / (2 * np.sqrt(2 / np.pi))


def _local_s(x, zeta, beta, lam):
    nu = np.sum(_WT * _nu_hs(np.sqrt(_T + (2 / 3) * lam * x))) / np.sum(_WT)

    def f(s):
        return zeta * s - nu * (1 - float(np.sum(_WU * (1 - beta * (1 - _U**2)) ** s)))

    return brentq(f, 1e-6, 500.0) if f(500.0) > 0 else 500.0


def tail_model(eps_n, eps_t, q_, r_, cos2, kmax=1e4):
    """The local-Kesten spin marginal: (x grid, survival P(x), local exponent, a02, <x>)."""
    d = tail_exponent(eps_n, eps_t, q_, r_, cos2)
    beta = d["eps"] * (2 - d["eps"])
    xs = np.geomspace(0.05, kmax, 240)
    sl = np.array([_local_s(x, d["zeta"], beta, d["lambda"]) for x in xs])
    pm = sps.chi2.sf(2 * xs, 3)
    with np.errstate(divide="ignore", invalid="ignore"):
        s_max = np.where(pm > 0, xs * 2 * sps.chi2.pdf(2 * xs, 3) / pm, np.inf)
    j = int(np.argmax(s_max >= sl))
    integrand = sl[j:] / xs[j:]
    ln_p = np.log(np.maximum(pm, 1e-300))
    ln_p[j:] = np.log(pm[j]) - np.concatenate(
        [[0.0], np.cumsum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(xs[j:]))]
    )
    p = np.exp(ln_p)
    m1 = xs[0] + np.trapezoid(p, xs)
    m2 = np.trapezoid(2 * xs * p, xs)
    # <x^2>/<x>^2 over the Maxwellian's on the same grid (5/3 exactly): a02 = 0 where p is Maxwellian
    m1m, m2m = xs[0] + np.trapezoid(pm, xs), np.trapezoid(2 * xs * pm, xs)
    return xs, p, sl, (m2 / m1**2) / (m2m / m1m**2) - 1, m1


def tail_a02(eps_n, eps_t, q_, r_, cos2):
    return tail_model(eps_n, eps_t, q_, r_, cos2)[3]


def tail_fractions(eps_n, eps_t, q_, r_, cos2, ks):
    """P(w~^2 > k) of the tail model, w~^2 = (3/2) x/<x>."""
    xs, p, _, _, m1 = tail_model(eps_n, eps_t, q_, r_, cos2)
    return np.interp(np.asarray(ks) * m1 / 1.5, xs, p)
