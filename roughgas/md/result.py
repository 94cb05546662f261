"""MDResult: the shared keys of sim.SimResult plus the MD's own.

The driver fills the run's own fields; the observables' fields come from the closings of the
run's plugins (plugins.py) and keep their defaults when nothing observed them.
"""

from dataclasses import dataclass

from ..sim import SimResult


@dataclass(kw_only=True)
class MDResult(SimResult):
    """The result of an MD run: the keys of every simulator plus the MD's own.

    The shared keys are those of roughgas.sim.SimResult, with the same meaning as in the DSMC
    (samples = sampling steps in the window, step = tau between them); the MD adds its
    bookkeeping, its clocks and the fields of the observables it was asked for (plugins.py).
    Means and standard errors are over tau in [discard, tau], tau = 2 collisions / N.

    Parameters
    ----------
    eps_n : float
        Normal coefficient of restitution, in [0, 1].
    eps_t : float
        Tangential coefficient of restitution, in [-1, 1].
    q : float
        Reduced moment of inertia, q > 0.
    particles : int
        Number of particles N.
    seed : int
        The seed of the run's random stream.
    tau : float
        The final tau reached, counted as 2 collisions / N.
    discard : float
        The transient left out of the means, in collisions per particle.
    step : float
        The tau between two sampling steps.
    r : float or None
        The steady mean of r = R/T; None if not observed.
    r_err : float or None
        Its standard error; None if not observed or fewer than 4 samples.
    cos2 : float or None
        The steady mean of ``<cos^2 theta>``, eq. (4); None if not observed.
    cos2_err : float or None
        Its standard error; None if not observed or fewer than 4 samples.
    collisions : int
        Collisions over the whole run.
    collisions_per_particle : float
        2 collisions / N: tau itself (counted, not integrated).
    samples : int
        Sampling steps in the window [discard, tau].
    log_T : float
        The logarithm ln T(tau)/T(0) (the velocities are rescaled to T = 1 every sampling step).
    wall_s : float
        Wall seconds of the run.
    backend : str
        ``"numba"`` (the MD has no other).
    errors : dict, default {}
        Per observable: ``tau_int_samples``, ``effective_samples``, ``reliable``, ``method``
        (roughgas.statistics.MeanError.info).
    cumulants : dict or None, default None
        ``a20``, ``a02``, ``a11``, ``cw2`` and their ``*_err`` when observed.
    series : dict or None, default None
        Arrays ``tau``, ``T``, ``R`` (relative to T(0)), ``r``, ``cos2``, ``bulk`` and the
        observed cumulants, one value per sampling step from tau = 0, plus the observables' own columns.
    histograms : dict or None, default None
        The f(``|cos theta|``) of the speed classes at the end (roughgas.sim.histograms).
    intervals : int
        Sampling steps of the whole run.
    cell_list : int
        Cells of the cell list.
    packing : float
        Volume fraction N (4 pi/3) a^3 / V.
    box : float
        Side of the periodic cube, units of a.
    cell_side : float
        Side of a cell of the cell list, units of a.
    events : int
        Events processed (collisions, cell crossings, sampling).
    events_per_s : float
        Events per wall second of the loop.
    events_per_collision : float
        Events per collision.
    crossings : int
        Cell crossings.
    invalid_events : int
        Events found invalid when popped (their partner had moved).
    max_overlap : float
        Largest sigma - ``|r_ij|`` ever seen (<= 0: never overlapped), units of a.
    contact_error : float
        Largest ``||r_ij| - sigma|`` at a collision.
    tc_collisions : int
        Collisions made elastic by the TC model.
    t_c : float
        Contact duration of the TC model (simulation units: T = 1 at every rescale).
    melt : float
        Collisions per particle of the elastic melt before tau = 0.
    melt_s : float
        Wall seconds of the melt.
    g_cs : float
        Carnahan-Starling g2(2a).
    omega_E_cs : float
        16 sqrt(pi T0/m) n a^2 g2(2a) with the Carnahan-Starling g2.
    time : float or None
        Physical time, unit a (m/T0)^(1/2) (None if it overflows).
    log_time : float
        The logarithm of the physical time (finite where time overflows).
    tau_E : float
        Int omega_E dt with the Carnahan-Starling g2 (the Enskog clock).
    energy_drift : float or None
        Relative, conservative runs only.
    coarse_bulk_max : float or None, default None
        The largest coarse-box bulk ratio (None unless measured).
    g_contact : float or None, default None
        Enskog's g2(2a): g(r) of approaching pairs at contact ('g_contact').
    g_contact_err : float or None, default None
        Its standard error.
    g_collisions : float or None, default None
        The g2 that makes Enskog's omega_E equal the measured collision rate.
    g_collisions_err : float or None, default None
        Its standard error.
    omega_E : float or None, default None
        16 sqrt(pi T0/m) n a^2 g_contact at the initial temperature.
    pressure : float or None, default None
        P/(n T) from the collisional virial (observe 'pressure').
    pressure_err : float or None, default None
        Its standard error.
    spatial : dict or None, default None
        G_contact_all (all pairs), density_ratio, vortex_ratio, longitudinal_ratio, bulk (+ _err).
    chaos : dict or None, default None
        Chaos_gn (1 under molecular chaos), chaos_v12 (0 under it) (+ _err).
    """

    intervals: int  # sampling steps of the whole run
    cell_list: int  # cells of the cell list
    packing: float
    box: float  # side of the periodic cube, units of a
    cell_side: float
    events: int
    events_per_s: float
    events_per_collision: float
    crossings: int
    invalid_events: int
    max_overlap: float  # largest sigma - |r_ij| ever seen (<= 0: never overlapped), units of a
    contact_error: float  # largest ||r_ij| - sigma| at a collision
    tc_collisions: int  # collisions made elastic by the TC model
    t_c: float  # contact duration of the TC model (simulation units: T = 1 at every rescale)
    melt: float  # collisions per particle of the elastic melt before tau = 0
    melt_s: float
    g_cs: float  # Carnahan-Starling g2(2a)
    omega_E_cs: float  # 16 sqrt(pi T0/m) n a^2 g2(2a) with the Carnahan-Starling g2
    time: float | None  # physical time, unit a (m/T0)^(1/2) (None if it overflows)
    log_time: float
    tau_E: float  # int omega_E dt with the Carnahan-Starling g2 (the Enskog clock)
    energy_drift: float | None  # relative, conservative runs only
    # the observables' own fields (plugins.py)
    coarse_bulk_max: float | None = None  # the largest coarse-box bulk ratio (None unless measured)
    g_contact: float | None = None  # Enskog's g2(2a): g(r) of approaching pairs at contact ('g_contact')
    g_contact_err: float | None = None
    g_collisions: float | None = None  # the g2 that makes Enskog's omega_E equal the measured collision rate
    g_collisions_err: float | None = None
    omega_E: float | None = None  # 16 sqrt(pi T0/m) n a^2 g_contact at the initial temperature
    pressure: float | None = None  # p/(n T) from the collisional virial (observe 'pressure')
    pressure_err: float | None = None
    # g_contact_all (all pairs), density_ratio, vortex_ratio, longitudinal_ratio, bulk (+ _err)
    spatial: dict | None = None
    chaos: dict | None = None  # chaos_gn (1 under molecular chaos), chaos_v12 (0 under it) (+ _err)
