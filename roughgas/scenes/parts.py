"""The typed sections of a validated scene: Grid, Initial, Series, Observe, Theory, Accuracy (with
its standard-error and error targets), Plot, and the Scene that holds them, all immutable.

Part of roughgas.scenes.scene, which re-exports these classes and documents them: no public API
of its own (``__all__`` is empty).
"""

import math
from dataclasses import dataclass

import numpy as np

__all__ = []


@dataclass(frozen=True)
class Grid:
    """The points of a scene: the outer product eps_n x eps_t x q.

    Parameters
    ----------
    eps_n : tuple of float
        Normal coefficients of restitution, each in [0, 1].
    eps_t : tuple of float
        Tangential coefficients of restitution, each in [-1, 1].
    q : tuple of float
        Reduced moments of inertia, each > 0.
    """

    eps_n: tuple
    eps_t: tuple
    q: tuple

    def arrays(self):
        """Return the grid as three flat arrays, eps_n varying slowest (ij order).

        Returns
        -------
        eps_n : numpy.ndarray
            One value per point.
        eps_t : numpy.ndarray
            One value per point.
        q : numpy.ndarray
            One value per point.
        """
        en, et, q = np.meshgrid(self.eps_n, self.eps_t, self.q, indexing="ij")
        return en.ravel(), et.ravel(), q.ravel()

    def points(self):
        """Return the points of the grid, in the order of `arrays`.

        Returns
        -------
        list of tuple
            (eps_n, eps_t, q) per point, as floats.
        """
        return [tuple(map(float, p)) for p in zip(*self.arrays())]

    def __len__(self):
        return len(self.eps_n) * len(self.eps_t) * len(self.q)


@dataclass(frozen=True)
class Initial:
    """The start of a scene's time evolution and simulations, the [initial] section.

    Parameters
    ----------
    r0 : float or str
        R/T at tau = 0, >= 0, or ``"steady"``: the exact theory's r_inf at each point; 0 with
        omega_zero.
    omega_zero : bool
        Start without spin.
    cos2_0 : float
        ``<cos^2 theta>`` at tau = 0 of the theory's evolution, in [0, 1] (1/3: uncorrelated;
        the simulations always start uncorrelated).
    """

    r0: float | str  # R/T at tau = 0, or "steady" (the exact theory's r_inf)
    omega_zero: bool
    cos2_0: float


@dataclass(frozen=True)
class Series:
    """What observe.series asks for: the times and quantities of the time evolution.

    Parameters
    ----------
    tau : tuple of float
        The times, in collisions per particle, each >= 0.
    quantities : tuple of str
        From SERIES: ``"r"``, ``"cos2"``, ``"T"``, ``"R"``.
    """

    tau: tuple
    quantities: tuple


@dataclass(frozen=True)
class Observe:
    """What a scene observes, the [observe] section.

    Parameters
    ----------
    steady : tuple of str
        Steady-state quantities, from STEADY: ``"cos2"``, ``"r"``, ``"x"`` and the
        simulations' cumulants ``"a20"``, ``"a02"``, ``"a11"``, ``"cw2"``.
    coefficients : bool
        The coefficients A ... B1 of eqs. (13), (15)-(18).
    relaxation : bool
        The relaxation a0, a1, a2, tau_rel of eqs. (97a), (rel_time).
    series : Series or None
        The time evolution, or None.
    histograms : bool
        The f(``|cos theta|``) of the speed classes (a simulation measures it).
    spatial : tuple of str, default ()
        Observables only some simulator shows (`spatial_choices`).
    """

    steady: tuple
    coefficients: bool
    relaxation: bool
    series: Series | None
    histograms: bool
    spatial: tuple = ()


@dataclass(frozen=True)
class Theory:
    """The theory a scene computes, the [theory] section.

    Parameters
    ----------
    methods : tuple of str
        Steady-state routes, from METHODS.
    coefficients : tuple of str
        ``"derived"`` (the coefficients derived again) and/or ``"paper"`` (as printed).
    correlations : tuple of bool
        For the time evolution: with (True) and/or without (False) the spin-velocity
        correlation.
    explicit : bool, default False
        Whether the scene lists theory.methods itself (its sources then win over the
        planner's choice for an error target, `Accuracy`).
    """

    methods: tuple
    coefficients: tuple
    correlations: tuple
    explicit: bool = False


@dataclass(frozen=True)
class Accuracy:
    """The accuracy a scene asks for, the [accuracy] section.

    Parameters
    ----------
    ode_rtol : float
        Relative tolerance of the time evolution's ODE solver, in [1e-13, 1e-2].
    cos2_stderr : float or None, default None
        Standard-error target of the steady cos2 of a simulation that takes targets, in
        [1e-9, 1].
    r_stderr : float or None, default None
        Standard-error target of the steady r, in [1e-9, 1].
    max_seconds : float or None, default None
        Refuse plans predicted to take longer, in [1e-3, 1e7] seconds.
    r_rel_stderr : float or None, default None
        Relative standard-error target of the steady r (a fraction of r), in [1e-9, 1]; r
        reaches 10^3 near the smooth limit, where an absolute target cannot be written.
    cos2_error : float or None, default None
        Target of the error of the answer itself, model error included: the absolute error
        of the steady cos2, in [1e-6, 1].  The planner picks per point the cheapest source
        that meets it (roughgas.scenes.routing): a theory route whose model error (from the
        atlas) meets it, else the DSMC at the target.  A scene that names its sources (an
        explicit theory.methods or a simulation section) keeps them: they win, nothing is
        routed, and the plan warns that the target only applies to a routed scene.
    r_error : float or None, default None
        The same for the steady r, relative to r, in [1e-6, 1].
    """

    ode_rtol: float
    cos2_stderr: float | None = None
    r_stderr: float | None = None
    max_seconds: float | None = None
    r_rel_stderr: float | None = None
    cos2_error: float | None = None
    r_error: float | None = None

    def targets(self, r_inf=None):
        """Return the standard-error targets that are set.

        Parameters
        ----------
        r_inf : float or None, default None
            The point's steady r, which turns ``r_rel_stderr`` into an absolute target (None:
            the relative target is left out).

        Returns
        -------
        dict
            {"cos2": stderr, "r": stderr}, only the targets that are set; for r the smaller
            of ``r_stderr`` and ``r_rel_stderr * r_inf``.
        """
        out = {k: v for k, v in (("cos2", self.cos2_stderr), ("r", self.r_stderr)) if v is not None}
        if self.r_rel_stderr is not None and r_inf is not None:
            out["r"] = min(out.get("r", math.inf), self.r_rel_stderr * r_inf)
        return out

    def asked(self):
        """Return the standard-error targets as written in the scene.

        Returns
        -------
        dict
            {key: value} of the keys ``cos2_stderr``, ``r_stderr``, ``r_rel_stderr`` that are set.
        """
        keys = ("cos2_stderr", "r_stderr", "r_rel_stderr")
        return {k: getattr(self, k) for k in keys if getattr(self, k) is not None}

    def errors(self):
        """Return the error targets of the answer that are set.

        Returns
        -------
        dict
            {"cos2": absolute error, "r": error relative to r}, only the targets set.
        """
        pairs = (("cos2", self.cos2_error), ("r", self.r_error))
        return {k: v for k, v in pairs if v is not None}


@dataclass(frozen=True)
class Plot:
    """The figure of a scene, the [plot] section.

    Parameters
    ----------
    kind : str
        From PLOTS; by default the first of the scene's observables that has a plot.
    x : str
        The x axis, ``"eps_t"`` by default.
    y : str
        The quantity plotted (for ``"lines"``: from THEORY_STEADY or ``"tau_rel"``).
    by : str
        The parameter that tells the curves apart, ``"eps_n"`` by default.
    """

    kind: str
    x: str
    y: str
    by: str


@dataclass(frozen=True)
class Scene:
    """A validated scene: everything the planner needs, immutable.

    Build it with `parse` or `load`.

    Parameters
    ----------
    title : str
        The title (default: the file's stem).
    path : str
        The scene file (``"<scene>"`` for a dictionary).
    grid : Grid
        The points of [gas].
    initial : Initial
        The start.
    observe : Observe
        What to observe.
    theory : Theory
        The theory to compute.
    sims : tuple of roughgas.sim.Section
        One section per simulator the scene calls for, in registry order.
    accuracy : Accuracy
        The accuracy asked for.
    plot : Plot
        The figure.
    note : str, default ""
        A note shown with the figure.
    """

    title: str
    path: str
    grid: Grid
    initial: Initial
    observe: Observe
    theory: Theory
    sims: tuple  # sim.Section per simulator the scene calls for, in registry order
    accuracy: Accuracy
    plot: Plot
    note: str = ""

    def section(self, name):
        """Return the simulation section of a simulator.

        Parameters
        ----------
        name : str
            The simulator's name, e.g. ``"dsmc"``.

        Returns
        -------
        roughgas.sim.Section or None
            Its section, or None if the scene does not call for it.
        """
        return next((s for s in self.sims if s.engine == name), None)
