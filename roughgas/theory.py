"""Theory numerics on the generated formulas: steady state, smooth limit, relaxation, time evolution.

No coefficient or relation is typed here: everything comes from generated/ (derived by
`python -m derivation`).  Time is tau = omega_E t with omega_E as the paper defines it; the
paper's printed coefficients (coefficients="paper") correspond to tau' = (4/3) omega_E t.

Smooth spheres, eps_t = 1 exactly: rotation decouples, r has no steady state and <cos^2 theta>
relaxes to 1/3.  steady_state() then reports r = inf, x = 0, cos2 = 1/3 (the paper's isolated
point); the limit eps_t -> 1 of the rough theory is smooth_limit() (K0, eq. 20).

The public face of the theory's stages, each its own module: the coefficients of the chosen
source (scaled_coefficients.py), the steady state by every route (routes.py), the relaxation to
it (relaxation.py) and the time evolution (evolution.py).  Everything is documented and imported
from here.
"""

from .evolution import Evolution, evolve
from .relaxation import Relaxation, RelaxationRates, relaxation, relaxation_rates
from .routes import SteadyState, smooth_limit, steady_state
from .scaled_coefficients import coefficients

__all__ = [
    "Evolution",
    "Relaxation",
    "RelaxationRates",
    "SteadyState",
    "coefficients",
    "evolve",
    "relaxation",
    "relaxation_rates",
    "smooth_limit",
    "steady_state",
]

# doctest (tests/test_docs.py) finds the Examples of the names defined in the stage modules here
__test__ = {name: globals()[name] for name in __all__}
