"""Memory of a DSMC run, estimated before anything is allocated.

``BASE_BYTES`` and `available_bytes` are roughgas.sim.memory's, exported here too.
"""

from ..sim.memory import BASE_BYTES, available_bytes

__all__ = ["BASE_BYTES", "available_bytes", "check_memory", "estimate_bytes"]

BYTES_PER_PARTICLE = 96  # v, w and their mixing buffers: 4 x 3 float64
INIT_BYTES_PER_PARTICLE = 40  # temporaries of the initial state (one N x 3 draw, |v|^2)
HISTOGRAM_BYTES_PER_PARTICLE = 64  # |v|, |omega|, cos, masks at the end


def estimate_bytes(particles, histogram=False):
    """Estimate the peak bytes of a DSMC run of N particles.

    BASE_BYTES plus 136 bytes per particle (v, w, their mixing buffers and the temporaries of
    the start), 64 more with histograms; measured as the peak RSS (reports/bench.md).

    Parameters
    ----------
    particles : int
        Number of particles N, >= 0.
    histogram : bool, default False
        Whether the run measures f(``|cos theta|``) at the end.

    Returns
    -------
    int
        The peak bytes.
    """
    per = BYTES_PER_PARTICLE + INIT_BYTES_PER_PARTICLE + (HISTOGRAM_BYTES_PER_PARTICLE if histogram else 0)
    return BASE_BYTES + per * int(particles)


def check_memory(particles, histogram=False, available=None):
    """Check that a DSMC run of N particles fits in the available memory.

    A run may use up to 90 % of it.

    Parameters
    ----------
    particles : int
        Number of particles N.
    histogram : bool, default False
        Whether the run measures histograms.
    available : int or None, default None
        The available bytes (None: `available_bytes`; unknown memory is not checked).

    Raises
    ------
    ValueError
        Naming particles, with the memory needed and about how many particles fit.
    """
    need = estimate_bytes(particles, histogram)
    have = available_bytes() if available is None else available
    if have is not None and need > 0.9 * have:
        per = estimate_bytes(2, histogram) - BASE_BYTES
        most = max(2, int((0.9 * have - BASE_BYTES) / (per / 2)))
        raise ValueError(
            f"particles = {particles} needs about {need / 2**30:.1f} GiB, more than the"
            f" {have / 2**30:.1f} GiB available; at most about {most:.3g} particles fit"
        )
