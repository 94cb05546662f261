"""Run-time invariants of the DSMC: a run that breaks one stops with a clear error.

Two invariants catch the class of bug where part of the gas stops exchanging particles with the
rest (an isolated cell keeps its bulk momentum while the gas cools, until that frozen flow
dominates T, the rescaling and the clock):

- **bulk flow**: the kinetic energy of the cells' centre-of-mass motion stays at its statistical
  size.  With zero total momentum, chi2 = sum_c M_c ``|V_c|^2`` / T (T per velocity component) has
  dof = 3 (ncell - 1) and mean x dof.  A freshly mixed random subset has x = 1; collisions cool
  the relative motion but not the cell's centre of mass, and mixing BLOCKS blocks averages the
  excess away, so x settles at x* = (k - 1) / (k (1 - c) - 1) for a relative cooling c per sweep
  and k = BLOCKS (x* = 1/(1 - c) for a global permutation).
- **clock**: tau (the integral of omega_E dt) equals the measured collisions per particle.

A failed check raises roughgas.sim.SelfCheckError (exported here too).  The clock's tolerance:

``CLOCK_TOLERANCE``
    The relative drift of collisions per particle against tau allowed, 0.02 ...
``CLOCK_Z``
    ... plus this many Poisson standard errors of the collision count, 6.
``CLOCK_MIN_COLLISIONS``
    The clock is checked from this many collisions on, 2000.
"""

import math

import numpy as np

from ..sim import SelfCheckError  # noqa: F401 - raised here, defined on the shared floor

__all__ = [
    "CLOCK_MIN_COLLISIONS",
    "CLOCK_TOLERANCE",
    "CLOCK_Z",
    "SelfCheckError",
    "bulk_chi2",
    "bulk_limit",
    "bulk_ratio_expected",
    "check_bulk",
    "check_clock",
    "clock_drift",
]

CLOCK_TOLERANCE = 0.02  # relative drift of collisions per particle against tau
CLOCK_Z = 6.0  # plus this many Poisson standard errors of the collision count
CLOCK_MIN_COLLISIONS = 2000


def bulk_chi2(cell_mom, bounds, T):
    """Return chi2 of the cells' centre-of-mass motion and its degrees of freedom.

    chi2 = sum_c M_c ``|V_c|^2`` / T over the non-empty cells, with zero total momentum
    dof = 3 (cells - 1); a freshly mixed gas has chi2/dof = 1.

    Parameters
    ----------
    cell_mom : numpy.ndarray
        Per-cell moments, shape (cells, MOMENTS); columns 0-2 are the cells' momenta.
    bounds : numpy.ndarray
        Cell bounds, cells + 1 indices.
    T : float
        The temperature per velocity component.

    Returns
    -------
    chi2 : float
        The cells' centre-of-mass energy over T; 0.0 for fewer than 2 cells or T <= 0.
    dof : int
        Its degrees of freedom; 0 for fewer than 2 cells or T <= 0.
    """
    ncell = len(bounds) - 1
    if ncell < 2 or T <= 0.0:
        return 0.0, 0
    m = np.diff(bounds).astype(float)
    s2 = np.einsum("ij,ij->i", cell_mom[:, :3], cell_mom[:, :3])
    ok = m > 0
    return float(np.sum(s2[ok] / m[ok]) / T), 3 * (int(ok.sum()) - 1)


def bulk_ratio_expected(cooling, blocks):
    """Return x*, the stationary chi2/dof of the bulk flow for a relative cooling per sweep.

    x* = (k - 1)/(k (1 - c) - 1) for mixing from k = blocks blocks, 1/(1 - c) for a global
    permutation (see the module docstring).

    Parameters
    ----------
    cooling : float
        The relative cooling c of T per sweep, clipped to [-1, 0.99].
    blocks : int or None
        The blocks each cell is mixed from (NumbaEngine); None for a global permutation.

    Returns
    -------
    float
        The ratio x* >= 0; inf where the mixing cannot keep up with the cooling.
    """
    c = min(max(cooling, -1.0), 0.99)
    if blocks is None:
        return 1.0 / (1.0 - c)
    den = blocks * (1.0 - c) - 1.0
    return math.inf if den <= 0 else (blocks - 1) / den


def bulk_limit(dof, cooling, blocks):
    """Return the largest chi2 of the bulk flow accepted: twice its stationary mean plus ten sigma.

    Parameters
    ----------
    dof : int
        The degrees of freedom of chi2.
    cooling : float
        The relative cooling of T per sweep.
    blocks : int or None
        The blocks each cell is mixed from; None for a global permutation.

    Returns
    -------
    float
        The limit 2 x* dof + 10 x* sqrt(2 dof) + 30.
    """
    x = bulk_ratio_expected(cooling, blocks)
    return 2.0 * x * dof + 10.0 * x * math.sqrt(2.0 * dof) + 30.0


def check_bulk(chi2, dof, cooling, blocks, tau):
    """Check that the cells' bulk flow stays at its statistical size.

    Parameters
    ----------
    chi2 : float
        The bulk chi2 of the sweep (`bulk_chi2`).
    dof : int
        Its degrees of freedom (0: nothing to check).
    cooling : float
        The relative cooling of T over the sweep.
    blocks : int or None
        The blocks each cell is mixed from; None for a global permutation.
    tau : float
        The time, for the message.

    Raises
    ------
    roughgas.sim.SelfCheckError
        If chi2 exceeds `bulk_limit`: part of the gas is not mixing with the rest.
    """
    if dof and chi2 > bulk_limit(dof, cooling, blocks):
        x = bulk_ratio_expected(cooling, blocks)
        raise SelfCheckError(
            f"bulk flow check failed at tau = {tau:.4g}: the cells' centre-of-mass energy is"
            f" {chi2 / dof:.3g} x its statistical size (expected about {x:.3g}; chi2 = {chi2:.4g} for"
            f" {dof} degrees of freedom). Part of the gas is not mixing with the rest, so its bulk flow"
            " does not dissipate; the result would be wrong."
        )


def clock_drift(collisions, particles, tau):
    """Return the drift of the DSMC's clock and the drift allowed.

    Parameters
    ----------
    collisions : int
        Collisions so far.
    particles : int
        Number of particles N.
    tau : float
        The integrated tau so far.

    Returns
    -------
    drift : float
        ``|2 collisions / (N tau) - 1|``; 0.0 below CLOCK_MIN_COLLISIONS or at tau <= 0.
    allowed : float
        CLOCK_TOLERANCE + CLOCK_Z / sqrt(collisions); inf where there is nothing to check.
    """
    if collisions < CLOCK_MIN_COLLISIONS or tau <= 0:
        return 0.0, math.inf
    cpp = 2.0 * collisions / particles
    return abs(cpp / tau - 1.0), CLOCK_TOLERANCE + CLOCK_Z / math.sqrt(collisions)


def check_clock(collisions, particles, tau):
    """Check that tau still counts collisions per particle.

    Parameters
    ----------
    collisions : int
        Collisions so far.
    particles : int
        Number of particles N.
    tau : float
        The integrated tau so far.

    Raises
    ------
    roughgas.sim.SelfCheckError
        If the drift of `clock_drift` exceeds the allowed drift.
    """
    drift, allowed = clock_drift(collisions, particles, tau)
    if drift > allowed:
        raise SelfCheckError(
            f"clock check failed at tau = {tau:.4g}: {2.0 * collisions / particles:.4g} collisions per"
            f" particle, a relative drift of {drift:.3g} (allowed {allowed:.3g}). tau no longer counts"
            " collisions, so T, the time step or the rescaling are wrong; the result would be wrong."
        )
