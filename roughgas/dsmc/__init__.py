"""Homogeneous DSMC of rough inelastic spheres: driver, backends (numba, numpy), kernels, checks;
engine.py implements the engine protocol of roughgas.sim for scenes.

from roughgas.dsmc import simulate
res = simulate(0.9, 0.5, 0.4, particles=100_000, tau=120, discard=40)
"""

from ..sim import OBSERVABLES, SelfCheckError
from .backends import HAVE_NUMBA, make_engine
from .driver import DSMCResult, simulate

__all__ = ["OBSERVABLES", "DSMCResult", "HAVE_NUMBA", "SelfCheckError", "make_engine", "simulate"]
