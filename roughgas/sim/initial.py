"""The start of every simulation: Maxwellian velocities and spins (DSMC and MD alike)."""

import math

import numpy as np

__all__ = ["initial_state"]


def initial_state(rng, particles, q, r0=1.0, omega_zero=False):
    """Draw the Maxwellian start of a simulation: velocities with T = 1, spins with R = r0 T.

    Units m = a = 1, so I = q and the temperatures of eq. (5) are T = <v^2>/3 and
    R = q <omega^2>/3.  The velocities are shifted to zero total momentum and scaled to T = 1
    exactly; the spins are drawn with variance r0/q per component (R = r0 on average), or set
    to zero.  Both are isotropic and independent: <cos^2 theta> = 1/3 at the start, eq. (4).

    Parameters
    ----------
    rng : numpy.random.Generator
        The random stream.
    particles : int
        Number of particles N, at least 2.
    q : float
        Reduced moment of inertia, q > 0.
    r0 : float, default 1.0
        The initial R/T, >= 0.
    omega_zero : bool, default False
        Start without spin (omega = 0) instead.

    Returns
    -------
    v : numpy.ndarray
        Velocities, shape (N, 3), zero total momentum, T = 1.
    w : numpy.ndarray
        Angular velocities, shape (N, 3).

    Examples
    --------
    >>> import numpy as np
    >>> from roughgas.sim import initial_state
    >>> v, w = initial_state(np.random.default_rng(0), 1000, 0.4, r0=0.5)
    >>> round(float((v**2).sum() / 3000), 12), bool(np.allclose(v.sum(axis=0), 0.0))
    (1.0, True)
    """
    v = rng.normal(size=(particles, 3))
    v -= v.mean(axis=0)
    v /= np.sqrt(np.mean(np.einsum("ij,ij->i", v, v)) / 3.0)
    w = np.zeros((particles, 3)) if omega_zero else rng.normal(scale=math.sqrt(r0 / q), size=(particles, 3))
    return v, w
