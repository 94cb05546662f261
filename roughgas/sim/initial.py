"""The start of every simulation: Maxwellian velocities and spins (DSMC and MD alike)."""

import math

import numpy as np


def initial_state(rng, particles, q, r0=1.0, omega_zero=False):
    """v ~ Maxwell with T = 1 and zero momentum; omega ~ Maxwell with R = r0 T (I = q), or 0."""
    v = rng.normal(size=(particles, 3))
    v -= v.mean(axis=0)
    v /= np.sqrt(np.mean(np.einsum("ij,ij->i", v, v)) / 3.0)
    w = np.zeros((particles, 3)) if omega_zero else rng.normal(scale=math.sqrt(r0 / q), size=(particles, 3))
    return v, w
