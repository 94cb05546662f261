"""Event-driven molecular dynamics of rough inelastic hard spheres (Sec. IV of the paper).

from roughgas.md import simulate
res = simulate(0.8, 0.8, 0.4, particles=8000, packing=0.0146, tau=100, omega_zero=True, series=True)

Modules: arrays (aligned allocation), state (arrays and their layout), scheduler (event
calendar), cells (cell lists), dynamics (free streaming, contact times, the collision rule at
contact, rescaling), events (event types and the loop), initial (box, start lattice, melt,
memory), observables (what is measured), sampling and plugins (each observable a plugin, in the
manner of DynamO's output plugins), checks, result, driver.  Without numba the package still
imports (checks and result need none), and simulate() raises a ValueError saying so.
"""

from .checks import MDSelfCheckError
from .result import MDResult

try:
    import numba  # noqa: F401

    HAVE_NUMBA = True
except ImportError:  # the MD has no numpy fallback
    HAVE_NUMBA = False

if HAVE_NUMBA:
    from .driver import OBSERVABLES, simulate
else:
    from ..sim import OBSERVABLES as _SHARED

    OBSERVABLES = _SHARED + ("pressure", "g_contact", "density", "vortex", "chaos")  # = plugins.REGISTRY

    def simulate(*args, **kwargs):
        """Unavailable: the MD runs its event loop in numba."""
        raise ValueError("the MD needs numba: pip install 'roughgas[fast]'")


__all__ = ["HAVE_NUMBA", "OBSERVABLES", "MDResult", "MDSelfCheckError", "simulate"]
