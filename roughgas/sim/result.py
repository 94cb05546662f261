"""The result base of every simulator: the keys that the DSMC and the MD both honour, each with
the same meaning in both.  A simulator's result adds only keys of its own."""

from dataclasses import dataclass, field

import numpy as np

# steady observables any simulator may offer: T and R (relative to T(0)), r = R/T, <cos^2 theta>,
# and the fourth cumulants of Santos et al. (2011) with <(c.w)^2>
OBSERVABLES = ("T", "R", "r", "cos2", "a20", "a02", "a11", "cw2")
CUMULANTS = ("a20", "a02", "a11", "cw2")


@dataclass(kw_only=True)
class SimResult:
    """Means over tau in [discard, tau] with standard errors (statistics.mean_error).

    tau is the paper's time, collisions per particle (omega_E t); samples = sampling instants in
    the window; log_T = ln T(tau)/T(0); errors: per observable, tau_int, effective samples, method;
    cumulants: a20, a02, a11, cw2 and their *_err, when observed; series: tau, T, R (relative to
    T(0)), r, cos2, ... at every sampling instant; histograms: f(|cos theta|) at the end.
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
        d = dict(self.__dict__)
        for k in ("series", "histograms"):
            if d[k] is not None:
                d[k] = {kk: (vv.tolist() if isinstance(vv, np.ndarray) else vv) for kk, vv in d[k].items()}
        return d
