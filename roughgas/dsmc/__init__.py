"""Homogeneous DSMC of rough inelastic spheres: driver, backends (numba, numpy), kernels, checks;
engine.py implements the engine protocol of roughgas.sim for scenes.

Direct simulation Monte Carlo of the paper's Sec. IV (sec:simulations) under molecular chaos,
with the collision rule of eqs. (1)-(3), (def_delta).  Start with `simulate` (not executed
here)::

    from roughgas.dsmc import simulate
    res = simulate(0.9, 0.5, 0.4, particles=100_000, tau=120, discard=40)

Besides `simulate`, its `DSMCResult` and `make_engine`, the package exports:

``OBSERVABLES``
    The steady observables of roughgas.sim (``"T"``, ``"R"``, ``"r"``, ``"cos2"`` and the
    fourth cumulants); the DSMC computes ``"r"``, ``"cos2"`` and the cumulants as steady means.
``HAVE_NUMBA``
    Whether numba is installed: the ``"numba"`` backend; otherwise only the numpy fallback.
``SelfCheckError``
    roughgas.sim.SelfCheckError, raised when a run-time invariant fails.
"""

from ..sim import OBSERVABLES, SelfCheckError
from .backends import HAVE_NUMBA, make_engine
from .driver import DSMCResult, simulate

__all__ = ["simulate", "DSMCResult", "make_engine", "HAVE_NUMBA", "OBSERVABLES", "SelfCheckError"]
