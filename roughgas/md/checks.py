"""Run-time invariants of the MD: a run that breaks one stops with MDSelfCheckError.

- **overlap**: no pair is ever closer than 2a - OVERLAP_TOL (checked at every collision, every
  prediction, and by a full pair scan at every sample that measures g(r) and at the end);
- **collapse**: at most TC_MAX of the collisions may be made elastic by the TC model, and a
  sampling interval may not take more than a fixed multiple of its expected events;
- **conservation**: for eps_n = 1, eps_t = +-1 the energy is conserved to ENERGY_TOL over the run;
  the total momentum stays zero to MOMENTUM_TOL (per sqrt(N T)), over the run for a conservative
  gas and over every sampling step for a dissipative one (which is boosted back to zero momentum
  at every rescale, as cooling would amplify the round-off momentum like T^(-1/2));
- **clock**: the event loop never goes back in time and always has a next event.
"""

import math

from ..sim import SelfCheckError

OVERLAP_TOL = 1e-10  # in units of a
TC_MAX = 0.01  # largest fraction of TC (elastic) collisions
ENERGY_TOL = 1e-10  # relative energy drift of a conservative run
MOMENTUM_TOL = 1e-9  # |P| / sqrt(N T)

OK, EVENT_CAP, NO_EVENTS, TIME_REVERSED = range(4)  # status codes of events.run


class MDSelfCheckError(SelfCheckError):
    """An MD invariant failed: the run stopped instead of returning a wrong result."""


def check_status(status, tau):
    if status == EVENT_CAP:
        raise MDSelfCheckError(
            f"collapse check failed at tau = {tau:.4g}: the interval took far more events than"
            " expected for its collisions (inelastic collapse or a particle stuck between crossings)"
        )
    if status == NO_EVENTS:
        raise MDSelfCheckError(f"no events left at tau = {tau:.4g}: every particle is at rest")
    if status == TIME_REVERSED:
        raise MDSelfCheckError(f"an event lay in the past at tau = {tau:.4g}: the calendar is corrupt")


def check_overlap(overlap, tau):
    if overlap > OVERLAP_TOL:
        raise MDSelfCheckError(
            f"overlap check failed at tau = {tau:.4g}: two spheres overlap by {overlap:.3g} a"
            f" (allowed {OVERLAP_TOL:g} a); a collision was missed or mis-timed"
        )


def check_collapse(tc, collisions, tau):
    if collisions and tc > TC_MAX * collisions:
        raise MDSelfCheckError(
            f"collapse check failed at tau = {tau:.4g}: {tc} of {collisions} collisions"
            f" ({tc / collisions:.2%}, allowed {TC_MAX:.0%}) came within t_c of the previous one and"
            " were made elastic by the TC model: the gas is undergoing inelastic collapse"
        )


def check_energy(energy, energy0, tau):
    drift = abs(energy / energy0 - 1.0)
    if drift > ENERGY_TOL:
        raise MDSelfCheckError(
            f"energy check failed at tau = {tau:.4g}: an elastic gas changed its energy by a relative"
            f" {drift:.3g} (allowed {ENERGY_TOL:g})"
        )
    return drift


def check_momentum(momentum, particles, T, tau):
    size = math.sqrt(float(momentum @ momentum) / (particles * max(T, 1e-300)))
    if size > MOMENTUM_TOL:
        raise MDSelfCheckError(
            f"momentum check failed at tau = {tau:.4g}: |P| = {size:.3g} sqrt(N T) (allowed {MOMENTUM_TOL:g})"
        )
    return size
