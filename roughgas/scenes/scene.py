"""Declarative scenes (TOML): the gas, the start, what to observe, the sources, the accuracy.

A scene file has these sections and keys (the scene TOML reference of the docs is generated from
this table, the constants below and the simulators' registry)::

    title = "..."
    [gas]        eps_n, eps_t, q: a number, a list, or {from, to, num[, log]}; they form a grid
    [initial]    r0 (number or "steady"), omega_zero (bool), cos2_0
    [observe]    steady = ["cos2", "r", "x"], coefficients = true, relaxation = true,
                 series = {tau = [...] or {from, to, num, log}, quantities = [...]}, histograms = true
    [theory]     methods = ["linear", "exact", "sonine1", "sonine2", "sonine3"],
                 coefficients = ["derived", "paper"], correlations = [true, false]
    [<simulator>]  one section per simulator (roughgas.sim.registry: [dsmc], [md], ...), with the
                 shared keys particles, tau, discard, seeds, step (eps_n/eps_t/q override the gas:
                 fewer points; without discard the planner chooses it from the theory's
                 relaxation) and the simulator's own keys (the MD's packing: a list sweeps it);
                 observe.spatial = ["g_contact", "pressure", "density", "vortex", "chaos"] asks for
                 what only the MD shows (and adds an MD with its defaults if there is no [md])
    [accuracy]   ode_rtol; cos2_stderr, r_stderr, r_rel_stderr (standard errors, the last
                 relative to r, of a simulation that takes targets, the DSMC: the planner
                 chooses N, the window and the discard); cos2_error, r_error (the error of
                 the answer itself, model error included, absolute for cos2 and relative for
                 r: the planner picks the source per point, roughgas.scenes.routing) and
                 max_seconds (refuse plans that cost more)
    [plot]       kind = "lines" | "map" | "map_r" | "series" | "coefficients" | "histogram" | "ratio",
                 x, y, by

Every validation error names the offending key and says what is allowed.  A Scene is immutable.

The module is the public face of the scene stage's modules: what a scene file may hold
(schema.py), the typed sections of a validated scene (parts.py) and the reading of a scene into
them (parser.py).  Everything is documented and imported from here.

The allowed values:

``STATIC_SECTIONS``
    The sections beside the simulators' ({section: keys}, None for a top-level key);
    `sections` adds one per registered simulator, and so does ``SECTIONS``, read like a
    constant.
``THEORY_STEADY``
    The steady quantities every theory route gives: ``"cos2"``, ``"r"``, ``"x"``.
``STEADY``
    observe.steady: ``"cos2"``, ``"r"``, ``"x"`` (x of eq. (89)), and the fourth cumulants
    ``"a20"``, ``"a02"``, ``"a11"``, ``"cw2"`` that only a simulation measures (its
    ``<engine>_cumulants`` table).
``METHODS``
    theory.methods: ``"linear"``, ``"exact"`` (the paper's routes), ``"sonine1"`` ..
    ``"sonine3"`` (the Sonine closure of that level) and ``"atlas"`` (the DSMC atlas,
    interpolated: roughgas.atlas).
``SERIES``
    observe.series.quantities: ``"r"``, ``"cos2"``, ``"T"``, ``"R"``.
``PLOTS``
    plot.kind: ``"lines"``, ``"map"``, ``"map_r"``, ``"series"``, ``"coefficients"``,
    ``"histogram"``, ``"ratio"``, ``"packing"``.
"""

from .parser import load, parse
from .parts import Accuracy, Grid, Initial, Observe, Plot, Scene, Series, Theory
from .schema import (
    METHODS,
    PLOTS,
    SERIES,
    STATIC_SECTIONS,
    STEADY,
    THEORY_STEADY,
    SceneError,
    sections,
    spatial_choices,
)

__all__ = [
    "parse",
    "load",
    "Scene",
    "Grid",
    "Initial",
    "Observe",
    "Series",
    "Theory",
    "Accuracy",
    "Plot",
    "SceneError",
    "sections",
    "spatial_choices",
    "STATIC_SECTIONS",
    "STEADY",
    "THEORY_STEADY",
    "METHODS",
    "SERIES",
    "PLOTS",
]


def __getattr__(name):  # SECTIONS, read like a constant, includes the registered simulators
    if name == "SECTIONS":
        return sections()
    raise AttributeError(name)


# doctest (tests/test_docs.py) finds the Examples of the names defined in the stage modules here
__test__ = {name: globals()[name] for name in __all__ if callable(globals()[name])}
