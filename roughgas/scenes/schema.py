"""What a scene file may hold: its sections and their keys (one section per registered
simulator), the allowed values of the keys that take a choice, and the error an invalid scene
raises.

Part of roughgas.scenes.scene, which re-exports these names and documents them (the table of
sections and the allowed values are in its docstring): no public API of its own (``__all__`` is
empty).
"""

from ..sim import CUMULANTS, SHARED_KEYS, registry

__all__ = []

STATIC_SECTIONS = {
    "title": None,
    "figure": None,
    "note": None,
    "gas": {"eps_n", "eps_t", "q"},
    "initial": {"r0", "omega_zero", "cos2_0"},
    "observe": {"steady", "coefficients", "relaxation", "series", "histograms", "spatial"},
    "theory": {"methods", "coefficients", "correlations"},
    "accuracy": {
        "ode_rtol",
        "cos2_stderr",
        "r_stderr",
        "r_rel_stderr",
        "cos2_error",
        "r_error",
        "max_seconds",
    },
    "plot": {"kind", "x", "y", "by"},
}
THEORY_STEADY = ("cos2", "r", "x")  # what every theory route gives
STEADY = (*THEORY_STEADY, *CUMULANTS)
# sonineL: the Sonine closure level L; atlas: the DSMC atlas, interpolated
METHODS = ("linear", "exact", "sonine1", "sonine2", "sonine3", "atlas")
SERIES = ("r", "cos2", "T", "R")
PLOTS = ("lines", "map", "map_r", "series", "coefficients", "histogram", "ratio", "packing")


class SceneError(ValueError):
    """A scene file is invalid: the message names the key and what is allowed.

    A ValueError, so ``python -m roughgas plan|run`` exits with status 2.
    """

    # its public home: tracebacks and the docs name it roughgas.scenes.scene.SceneError
    __module__ = "roughgas.scenes.scene"


def sections():
    """Return every section a scene may have, with its keys.

    The fixed sections (STATIC_SECTIONS) and one per registered simulator, with the shared
    keys (roughgas.sim.SHARED_KEYS) and the simulator's own.

    Returns
    -------
    dict
        {section: set of keys}, None for a top-level key (title, figure, note).

    Examples
    --------
    >>> from roughgas.scenes import scene
    >>> sorted(scene.sections()["gas"])
    ['eps_n', 'eps_t', 'q']
    >>> {"particles", "tau", "discard"} <= scene.sections()["dsmc"]
    True
    """
    out = dict(STATIC_SECTIONS)
    for eng in registry.engines():
        out[eng.name] = set(SHARED_KEYS) | set(eng.keys)
    return out


def spatial_choices():
    """Return the values observe.spatial allows: the observables only some simulator shows.

    Returns
    -------
    tuple of str
        Every registered engine's ``extra_observe`` (the MD's g_contact, pressure, ...).
    """
    return tuple(k for eng in registry.engines() for k in eng.extra_observe)
