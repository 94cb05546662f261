"""The simulators' shared floor: the Gas (validated once), the result base, the start, the
histograms, the self-check error, and the engine protocol with its registry.

Every simulator (the DSMC of roughgas.dsmc, the MD of roughgas.md) builds on these: a `Gas` of
eqs. (def_etaeta), Maxwellian starts (`initial_state`), the f(``|cos theta|``) classes of
eq. (angular_dist) (`histograms`) and a `SimResult` with the same keys and meaning in all of
them.  The scene workflow knows a simulator only through `Engine`, its `SimStep` and the
`Section` it validates (roughgas.sim.protocol, found by roughgas.sim.registry).

The constants it exports:

``OBSERVABLES``
    The steady observables a simulator may offer: ``"T"``, ``"R"`` (relative to T(0)), ``"r"``
    (R/T), ``"cos2"`` (eq. (4)) and the fourth cumulants ``CUMULANTS``.
``CUMULANTS``
    ``"a20"``, ``"a02"``, ``"a11"``, ``"cw2"``: the fourth cumulants of Santos et al. (2011) and
    ``<(c.w)^2>``.
``SHARED_KEYS``
    The keys of every simulation section of a scene, beside the engine's own: ``eps_n``,
    ``eps_t``, ``q``, ``particles``, ``tau``, ``discard``, ``seeds``, ``step``.
"""

from .checks import SelfCheckError
from .gas import Gas
from .histograms import histograms
from .initial import initial_state
from .protocol import SHARED_KEYS, Engine, Section, SimStep
from .result import CUMULANTS, OBSERVABLES, SimResult

__all__ = [
    "Gas",
    "SimResult",
    "initial_state",
    "histograms",
    "SelfCheckError",
    "Engine",
    "SimStep",
    "Section",
    "OBSERVABLES",
    "CUMULANTS",
    "SHARED_KEYS",
]
