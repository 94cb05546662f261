"""MDResult: the shared keys of sim.SimResult plus the MD's own.

The driver fills the run's own fields; the observables' fields come from the closings of the
run's plugins (plugins.py) and keep their defaults when nothing observed them.
"""

from dataclasses import dataclass

from ..sim import SimResult


@dataclass(kw_only=True)
class MDResult(SimResult):
    """The shared keys (sim.SimResult; samples = sampling steps in the window, step = tau between
    them, backend = "numba") plus the MD's own."""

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
