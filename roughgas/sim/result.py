"""The result base of every simulator: the keys that the DSMC and the MD both honour, each with
the same meaning in both.  A simulator's result adds only keys of its own.

``OBSERVABLES``
    The steady observables any simulator may offer: T and R of eq. (5) (relative to T(0)),
    r = R/T, ``<cos^2 theta>`` of eq. (4) (``"cos2"``), and the fourth cumulants.
``CUMULANTS``
    The fourth cumulants of Santos et al. (2011), ``"a20"``, ``"a02"``, ``"a11"``, and
    ``"cw2"`` = ``<(c.w)^2>`` (3/4 without correlation).
"""

from dataclasses import dataclass, field

import numpy as np

__all__ = ["CUMULANTS", "OBSERVABLES", "SimResult"]

# steady observables any simulator may offer: T and R (relative to T(0)), r = R/T, <cos^2 theta>,
# and the fourth cumulants of Santos et al. (2011) with <(c.w)^2>
OBSERVABLES = ("T", "R", "r", "cos2", "a20", "a02", "a11", "cw2")
CUMULANTS = ("a20", "a02", "a11", "cw2")


@dataclass(kw_only=True)
class SimResult:
    """The result of a simulation: means over tau in [discard, tau] with standard errors.

    tau is the paper's time, collisions per particle (omega_E t, eq. (12)); T and R are the
    temperatures of eq. (5), r = R/T, cos2 = ``<cos^2 theta>`` of eq. (4).  The standard errors
    come from the autocorrelation of the sampled series (roughgas.statistics.mean_error).  A
    simulator's result adds keys of its own (roughgas.dsmc.DSMCResult).

    Parameters
    ----------
    eps_n : float
        Normal coefficient of restitution, in [0, 1].
    eps_t : float
        Tangential coefficient of restitution, in [-1, 1].
    q : float
        Reduced moment of inertia, q > 0.
    particles : int
        Number of particles N.
    seed : int
        The seed of the run's random stream.
    tau : float
        The final tau reached (>= the requested one: the last step may overshoot).
    discard : float
        The transient left out of the means, in collisions per particle.
    step : float
        The tau between two sampling instants.
    r : float or None
        The steady mean of r = R/T; None if not observed.
    r_err : float or None
        Its standard error; None if not observed or fewer than 4 samples.
    cos2 : float or None
        The steady mean of ``<cos^2 theta>``; None if not observed.
    cos2_err : float or None
        Its standard error; None if not observed or fewer than 4 samples.
    collisions : int
        Collisions over the whole run.
    collisions_per_particle : float
        2 collisions / N: equals tau within the clock check.
    samples : int
        Sampling instants in the window [discard, tau].
    log_T : float
        The logarithm ln T(tau)/T(0).
    wall_s : float
        Wall seconds of the run.
    backend : str
        The simulator's backend (e.g. ``"numba"`` or ``"numpy"``).
    errors : dict, default {}
        Per observable: ``tau_int_samples``, ``effective_samples``, ``reliable``, ``method``
        (roughgas.statistics.MeanError.info).
    cumulants : dict or None, default None
        ``a20``, ``a02``, ``a11``, ``cw2`` and their ``*_err`` when observed.
    series : dict or None, default None
        Arrays of tau, T, R (relative to T(0)), r, cos2, ... at every sampling instant.
    histograms : dict or None, default None
        The f(``|cos theta|``) of the speed classes at the end (roughgas.sim.histograms).
    """

    eps_n: float
    eps_t: float
    q: float
    particles: int
    seed: int
    tau: float  # final tau reached (>= requested)
    discard: float
    step: float  # tau between two sampling instants
    r: float | None
    r_err: float | None
    cos2: float | None
    cos2_err: float | None
    collisions: int
    collisions_per_particle: float
    samples: int
    log_T: float
    wall_s: float
    backend: str
    errors: dict = field(default_factory=dict)
    cumulants: dict | None = None
    series: dict | None = None
    histograms: dict | None = None

    def as_dict(self):
        """Return the result as JSON-ready values.

        Returns
        -------
        dict
            Every field; the arrays of series and histograms become lists.
        """
        d = dict(self.__dict__)
        for k in ("series", "histograms"):
            if d[k] is not None:
                d[k] = {kk: (vv.tolist() if isinstance(vv, np.ndarray) else vv) for kk, vv in d[k].items()}
        return d
