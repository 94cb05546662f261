"""Total error of a simulated steady mean: its standard error plus the transient left in it.

Statistical error.  An instantaneous DSMC estimate of r = R/T over N Maxwellian particles has
variance (4/3) r^2 / N (var(v^2)/<v^2>^2 = 2/3 for T and for R), and one of cos^2 theta has
(4/45)/N (the variance of cos^2 of an isotropic angle).  These fluctuations relax with the
theory's rates (theory.relaxation_rates): r with the slow one, cos2 with the fast one, so the
integrated autocorrelation time is 2/lambda and::

    stderr^2 = variance_1 (2 / lambda) / (N tau_avg).

Transient.  From its start the gas relaxes to the DSMC's steady state.  The theory predicts the
deterministic part (theory.evolve from the DSMC's start, which has no spin-velocity correlation),
but the DSMC's steady state differs from the theory's by the model error (reports/verification.md:
r_inf within 1-8 %, ``|cos2 - 1/3|`` within 60 %), so an allowance of that size decays on top with the
slow rate.  The bias of a mean over [discard, discard + tau_avg] is the average of both; the
planner chooses the discard that keeps it below BIAS_SHARE of the standard error.  The fourth
cumulants, which the theory does not model, relax within a few collisions: MIN_DISCARD covers them.

The constants of the budget:

``QUANTITIES``
    The budgeted steady means, ``("r", "cos2")``.
``BIAS_SHARE``
    The transient bias stays below this fraction of the standard error, 0.25.
``MIN_DISCARD``
    The least discard, 10 collisions per particle (the fourth cumulants relax within a few).
``MODEL_R``
    The relative allowance for r_inf(DSMC) - r_inf(theory), 0.15.
``MODEL_COS2``, ``MODEL_COS2_FLOOR``
    The relative allowance for the correlation ``|cos2 - 1/3|``, 0.6, plus 5e-4.
``RELIABLE_TIMES``
    A window of this many correlation times gives a reliable error bar, 20.
``FINITE_N_COS2``, ``FINITE_N_R``
    The finite-N bias bounds: ``|cos2(N) - cos2(inf)| <= FINITE_N_COS2 / N`` and
    ``|r(N) - r(inf)| <= FINITE_N_R r / (N sqrt(slow))`` for N particles per run, slow the
    slow relaxation rate (bounds of fits of c / N, ``python -m verification finite-n``,
    reports/finite-n.md: the r bias grows toward the smooth side as 1 / sqrt(slow)).
``FINITE_N_SHARE``
    A standard-error target chooses N so that the finite-N bias is at most this fraction of
    it, 1/3.

Finite N.  The DSMC samples the Boltzmann equation as N -> infinity; at N particles per run
its steady means carry a bias of order 1/N, bounded by FINITE_N_COS2 and FINITE_N_R (an
empirical bound: measured at points down to slow = 4e-4).  It is
the third term of the total error, and a target sets N >= (bound / target) / FINITE_N_SHARE.
"""

import math
from dataclasses import dataclass

import numpy as np

from .. import theory

__all__ = [
    "relaxation",
    "Relaxation",
    "stderr",
    "transient_bias",
    "choose_discard",
    "budgets",
    "Budget",
    "QUANTITIES",
    "BIAS_SHARE",
    "MIN_DISCARD",
    "MODEL_R",
    "MODEL_COS2",
    "MODEL_COS2_FLOOR",
    "RELIABLE_TIMES",
    "FINITE_N_COS2",
    "FINITE_N_R",
    "FINITE_N_SHARE",
    "finite_n_bias",
    "finite_n_particles",
]

QUANTITIES = ("r", "cos2")
BIAS_SHARE = 0.25  # the transient bias stays below this fraction of the statistical error
MIN_DISCARD = 10.0  # collisions per particle: the fourth cumulants relax within a few
MODEL_R = 0.15  # relative allowance for r_inf(DSMC) - r_inf(theory)
MODEL_COS2 = 0.6  # relative allowance for the correlation |cos2 - 1/3|
MODEL_COS2_FLOOR = 5e-4
RELIABLE_TIMES = 20.0  # a window of this many correlation times gives a reliable error bar
FINITE_N_COS2 = 0.2  # |cos2(N) - cos2(inf)| <= FINITE_N_COS2 / N (reports/finite-n.md)
FINITE_N_R = 2.1  # |r(N) - r(inf)| / r <= FINITE_N_R / (N sqrt(slow))
FINITE_N_SHARE = 1.0 / 3.0  # a target keeps the finite-N bias below this fraction of it


@dataclass(frozen=True)
class Relaxation:
    """What the theory says about one DSMC point: steady values, rates and the start's transient.

    Made by `relaxation` from roughgas.theory (the exact steady state, the relaxation rates and
    the evolution from the DSMC's uncorrelated start).

    Parameters
    ----------
    point : tuple of float
        (eps_n, eps_t, q), rough (eps_t < 1).
    r_inf : float
        The steady R/T of the exact theory.
    cos2_inf : float
        The steady ``<cos^2 theta>`` of the exact theory.
    slow : float
        The slow relaxation rate (of r), per collision per particle.
    fast : float
        The fast relaxation rate (of cos2), per collision per particle.
    r0 : float
        The DSMC's initial R/T.
    grid : tuple of float, default ()
        The tau grid of the deterministic transient.
    transient : dict or None, default None
        Quantity -> y_theory(tau) - y_inf on the grid, for ``"r"`` and ``"cos2"``.
    """

    point: tuple
    r_inf: float
    cos2_inf: float
    slow: float
    fast: float
    r0: float  # the DSMC's initial R/T
    grid: tuple = ()  # tau grid of the deterministic transient
    transient: dict | None = None  # quantity -> y_theory(tau) - y_inf on grid

    def rate(self, quantity):
        """Return the relaxation rate of a quantity's fluctuations.

        Parameters
        ----------
        quantity : str
            ``"r"`` (the slow rate) or ``"cos2"`` (the fast one).

        Returns
        -------
        float
            The rate, per collision per particle.
        """
        return self.slow if quantity == "r" else self.fast

    def tau_int(self, quantity):
        """Return the integrated autocorrelation time of a quantity's fluctuations.

        Parameters
        ----------
        quantity : str
            ``"r"`` or ``"cos2"``.

        Returns
        -------
        float
            The time 2 / rate, in collisions per particle.
        """
        return 2.0 / self.rate(quantity)

    def reliable_window(self):
        """Return the shortest window that gives both quantities a reliable error bar.

        Returns
        -------
        float
            RELIABLE_TIMES times the longer integrated autocorrelation time, in tau.
        """
        return RELIABLE_TIMES * max(self.tau_int(k) for k in QUANTITIES)

    def allowance(self, quantity):
        """Return the allowance for the model error of the theory's steady value.

        Parameters
        ----------
        quantity : str
            ``"r"`` or ``"cos2"``.

        Returns
        -------
        float
            MODEL_R r_inf for r; MODEL_COS2 ``|cos2_inf - 1/3|`` + MODEL_COS2_FLOOR for cos2.
        """
        if quantity == "r":
            return MODEL_R * self.r_inf
        return MODEL_COS2 * abs(self.cos2_inf - 1.0 / 3.0) + MODEL_COS2_FLOOR


def relaxation(point, r0, horizon=2000.0):
    """Compute what the theory says about a DSMC point started at R/T = r0 without correlation.

    The exact steady state and relaxation rates (roughgas.theory), and the deterministic
    transient of r and cos2 from the uncorrelated start (roughgas.theory.evolve, eqs. (88),
    (92)) on a geometric grid up to 40 slow relaxation times (at most `horizon`).

    Parameters
    ----------
    point : tuple of float
        (eps_n, eps_t, q).
    r0 : float
        The initial R/T, >= 0.
    horizon : float, default 2000.0
        The longest tau of the transient's grid.

    Returns
    -------
    Relaxation or None
        The relaxation; None for smooth spheres (eps_t = 1: no steady r).
    """
    if point[1] >= 1.0:
        return None
    rates = theory.relaxation_rates(*point)
    ss = theory.steady_state(*point, method="exact")
    r_inf, cos2_inf = float(ss.r), float(ss.cos2)
    slow, fast = float(rates.slow), float(rates.fast)
    grid = np.concatenate([[0.0], np.geomspace(1e-3, min(horizon, 40.0 / slow), 400)])
    ev = theory.evolve(*point, r0=r0, tau=grid, rtol=1e-6, atol=1e-9)
    transient = {"r": ev.r - r_inf, "cos2": ev.cos2 - cos2_inf}
    return Relaxation(point, r_inf, cos2_inf, slow, fast, r0, tuple(grid), transient)


def _mean_over(grid, y, lo, hi):
    """Mean of the tabulated y over [lo, hi] (trapezoid, zero beyond the grid)."""
    g = np.asarray(grid)
    t = np.unique(np.clip(np.concatenate([g, [lo, hi]]), lo, hi))
    vals = np.interp(t, g, y, right=0.0)
    return float(np.trapezoid(vals, t) / (hi - lo)) if hi > lo else float(vals[0])


def transient_bias(rel, quantity, discard, window):
    """Bound the transient bias of a steady mean over [discard, discard + window].

    The mean of the theory's deterministic transient over the window plus the model
    allowance decaying with the slow rate, averaged over the window.

    Parameters
    ----------
    rel : Relaxation
        The point's relaxation.
    quantity : str
        ``"r"`` or ``"cos2"``.
    discard : float
        The transient left out, >= 0.
    window : float
        The averaging window, > 0.

    Returns
    -------
    float
        The bound on the absolute bias, >= 0.
    """
    det = abs(_mean_over(rel.grid, rel.transient[quantity], discard, discard + window))
    model = rel.allowance(quantity) * math.exp(-rel.slow * discard)
    model *= -math.expm1(-rel.slow * window) / (rel.slow * window)
    return det + model


def stderr(rel, quantity, particles, window):
    """Predict the standard error of a steady mean over a window with N particles.

    stderr^2 = variance_1 tau_int / (N window), with variance_1 = (4/3) r_inf^2 for r and
    4/45 for cos2 (the module docstring).

    Parameters
    ----------
    rel : Relaxation
        The point's relaxation.
    quantity : str
        ``"r"`` or ``"cos2"``.
    particles : int or float
        Particles over all seeds, > 0.
    window : float
        The averaging window, > 0.

    Returns
    -------
    float
        The predicted standard error.
    """
    var1 = 4.0 / 3.0 * rel.r_inf**2 if quantity == "r" else 4.0 / 45.0
    return math.sqrt(var1 * rel.tau_int(quantity) / (particles * window))


def finite_n_bias(rel, quantity, particles):
    """Bound the finite-N bias of a steady mean of one run of N particles.

    Parameters
    ----------
    rel : Relaxation
        The point's relaxation (its r_inf and slow rate scale the bound of r).
    quantity : str
        ``"r"`` or ``"cos2"``.
    particles : int or float
        Particles of the run (per seed), > 0.

    Returns
    -------
    float
        FINITE_N_COS2 / N for cos2, FINITE_N_R r_inf / (N sqrt(slow)) for r.
    """
    if quantity == "r":
        return FINITE_N_R * rel.r_inf / (particles * math.sqrt(rel.slow))
    return FINITE_N_COS2 / particles


def finite_n_particles(rel, targets):
    """Return the least N per run whose finite-N bias is within FINITE_N_SHARE of every target.

    Parameters
    ----------
    rel : Relaxation
        The point's relaxation.
    targets : dict
        Quantity -> the standard-error target.

    Returns
    -------
    int
        The least N (0 without targets).
    """
    need = [finite_n_bias(rel, k, 1.0) / (FINITE_N_SHARE * t) for k, t in targets.items()]
    return math.ceil(max(need, default=0.0))


def choose_discard(rel, quantities, particles, window, budget=None):
    """Choose the shortest discard whose transient bias stays within BIAS_SHARE of the error.

    Doubling from MIN_DISCARD, then bisection.

    Parameters
    ----------
    rel : Relaxation or None
        The point's relaxation; None: MIN_DISCARD.
    quantities : tuple of str
        The budgeted quantities (of QUANTITIES).
    particles : int or float
        Particles over all seeds.
    window : float
        The averaging window.
    budget : dict or None, default None
        Quantity -> the standard error to measure the bias against (None: the predicted
        `stderr`; the planner passes the targets).

    Returns
    -------
    float
        The discard, >= MIN_DISCARD.

    Raises
    ------
    ValueError
        If no discard up to 1e7 keeps the bias within budget.
    """
    if rel is None:
        return MIN_DISCARD
    tol = {k: BIAS_SHARE * (budget or {}).get(k, stderr(rel, k, particles, window)) for k in quantities}
    lo, hi = MIN_DISCARD, MIN_DISCARD
    while any(transient_bias(rel, k, hi, window) > tol[k] for k in quantities):
        lo, hi = hi, 2.0 * hi
        if hi > 1e7:
            raise ValueError("no discard keeps the transient bias within budget")
    if hi == MIN_DISCARD:
        return MIN_DISCARD
    for _ in range(40):  # bisection
        mid = 0.5 * (lo + hi)
        if any(transient_bias(rel, k, mid, window) > tol[k] for k in quantities):
            lo = mid
        else:
            hi = mid
    return hi


@dataclass(frozen=True)
class Budget:
    """The error budget of one steady quantity of one simulation run.

    Parameters
    ----------
    quantity : str
        ``"r"`` or ``"cos2"``.
    stderr : float
        The predicted standard error (`stderr`).
    bias : float
        The bound on the transient bias (`transient_bias`).
    discard : float
        The discard, in collisions per particle.
    window : float
        The averaging window.
    reliable : bool
        Whether the window holds >= RELIABLE_TIMES correlation times.
    finite_n : float, default 0.0
        The bound on the finite-N bias of one run (`finite_n_bias`).
    """

    quantity: str
    stderr: float
    bias: float
    discard: float
    window: float
    reliable: bool  # the window holds >= RELIABLE_TIMES correlation times
    finite_n: float = 0.0  # the bound on the finite-N bias of one run

    @property
    def total(self):
        """The total error: the standard error and both biases added in quadrature."""
        return math.sqrt(self.stderr**2 + self.bias**2 + self.finite_n**2)

    def as_dict(self):
        """Return the budget as JSON-ready values.

        Returns
        -------
        dict
            Every field and ``total``.
        """
        return {**self.__dict__, "total": self.total}


def budgets(rel, quantities, particles, discard, window, per_run=None):
    """Return the error budgets of a run's steady quantities.

    Parameters
    ----------
    rel : Relaxation or None
        The point's relaxation; None: no budget.
    quantities : tuple of str
        The budgeted quantities.
    particles : int or float
        Particles over all seeds.
    discard : float
        The discard.
    window : float
        The averaging window.
    per_run : int or float or None, default None
        Particles of one run, for the finite-N bias (None: `particles`).

    Returns
    -------
    dict
        Quantity -> Budget; {} without a relaxation.
    """
    if rel is None:
        return {}
    out = {}
    for k in quantities:
        out[k] = Budget(
            quantity=k,
            stderr=stderr(rel, k, particles, window),
            bias=transient_bias(rel, k, discard, window),
            discard=discard,
            window=window,
            reliable=window >= RELIABLE_TIMES * rel.tau_int(k),
            finite_n=finite_n_bias(rel, k, per_run or particles),
        )
    return out
