"""Run-time invariants of the DSMC: a run that breaks one stops with a clear error.

Two invariants catch the class of bug where part of the gas stops exchanging particles with the
rest (an isolated cell keeps its bulk momentum while the gas cools, until that frozen flow
dominates T, the rescaling and the clock):

- **bulk flow**: the kinetic energy of the cells' centre-of-mass motion stays at its statistical
  size.  With zero total momentum, chi2 = sum_c M_c |V_c|^2 / T (T per velocity component) has
  dof = 3 (ncell - 1) and mean x dof.  A freshly mixed random subset has x = 1; collisions cool
  the relative motion but not the cell's centre of mass, and mixing BLOCKS blocks averages the
  excess away, so x settles at x* = (k - 1) / (k (1 - c) - 1) for a relative cooling c per sweep
  and k = BLOCKS (x* = 1/(1 - c) for a global permutation).
- **clock**: tau (the integral of omega_E dt) equals the measured collisions per particle.
"""

import math

import numpy as np

from ..sim import SelfCheckError  # noqa: F401 - raised here, defined on the shared floor

CLOCK_TOLERANCE = 0.02  # relative drift of collisions per particle against tau
CLOCK_Z = 6.0  # plus this many Poisson standard errors of the collision count
CLOCK_MIN_COLLISIONS = 2000


def bulk_chi2(cell_mom, bounds, T):
    """(chi2, dof) of the cells' centre-of-mass velocities; T is per velocity component."""
    ncell = len(bounds) - 1
    if ncell < 2 or T <= 0.0:
        return 0.0, 0
    m = np.diff(bounds).astype(float)
    s2 = np.einsum("ij,ij->i", cell_mom[:, :3], cell_mom[:, :3])
    ok = m > 0
    return float(np.sum(s2[ok] / m[ok]) / T), 3 * (int(ok.sum()) - 1)


def bulk_ratio_expected(cooling, blocks):
    """x*: the stationary chi2/dof for a relative cooling `cooling` per sweep."""
    c = min(max(cooling, -1.0), 0.99)
    if blocks is None:
        return 1.0 / (1.0 - c)
    den = blocks * (1.0 - c) - 1.0
    return math.inf if den <= 0 else (blocks - 1) / den


def bulk_limit(dof, cooling, blocks):
    """The largest chi2 accepted: twice its stationary mean plus ten standard deviations."""
    x = bulk_ratio_expected(cooling, blocks)
    return 2.0 * x * dof + 10.0 * x * math.sqrt(2.0 * dof) + 30.0


def check_bulk(chi2, dof, cooling, blocks, tau):
    if dof and chi2 > bulk_limit(dof, cooling, blocks):
        x = bulk_ratio_expected(cooling, blocks)
        raise SelfCheckError(
            f"bulk flow check failed at tau = {tau:.4g}: the cells' centre-of-mass energy is"
            f" {chi2 / dof:.3g} x its statistical size (expected about {x:.3g}; chi2 = {chi2:.4g} for"
            f" {dof} degrees of freedom). Part of the gas is not mixing with the rest, so its bulk flow"
            " does not dissipate; the result would be wrong."
        )


def clock_drift(collisions, particles, tau):
    """(relative drift of collisions per particle against tau, allowed drift)."""
    if collisions < CLOCK_MIN_COLLISIONS or tau <= 0:
        return 0.0, math.inf
    cpp = 2.0 * collisions / particles
    return abs(cpp / tau - 1.0), CLOCK_TOLERANCE + CLOCK_Z / math.sqrt(collisions)


def check_clock(collisions, particles, tau):
    drift, allowed = clock_drift(collisions, particles, tau)
    if drift > allowed:
        raise SelfCheckError(
            f"clock check failed at tau = {tau:.4g}: {2.0 * collisions / particles:.4g} collisions per"
            f" particle, a relative drift of {drift:.3g} (allowed {allowed:.3g}). tau no longer counts"
            " collisions, so T, the time step or the rescaling are wrong; the result would be wrong."
        )
