"""The simulators' shared floor: the Gas (validated once), the result base, the start, the
histograms, the self-check error, and the engine protocol with its registry."""

from .checks import SelfCheckError
from .gas import Gas
from .histograms import histograms
from .initial import initial_state
from .protocol import SHARED_KEYS, Engine, Section, SimStep
from .result import CUMULANTS, OBSERVABLES, SimResult

__all__ = [
    "CUMULANTS",
    "OBSERVABLES",
    "SHARED_KEYS",
    "Engine",
    "Gas",
    "Section",
    "SelfCheckError",
    "SimResult",
    "SimStep",
    "histograms",
    "initial_state",
]
