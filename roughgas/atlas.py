"""The interpolated route (beyond the paper): the HCS atlas of DSMC steady states, interpolated.

The atlas (roughgas/data/atlas.json, written by ``python -m verification atlas``) holds DSMC
steady states of r, <cos^2 theta> and the fourth cumulants, with total errors, at 490 points of
the box eps_n in [0.5, 0.99], eps_t in [-0.95, 0.95], q in [0.1, 1].  Between the points each
quantity is interpolated by Gaussian-process regression (kriging) in (eps_n, eps_t, q/(1 + q))
with a Matern-5/2 kernel, the nodes' DSMC errors as their noise and a linear mean:

- <cos^2 theta> as the DSMC's correction to the exact fixed point of eqs. (88) = (92) = 0,
  cos2_DSMC - cos2_exact;
- r through u = sinh(ln r) = (r - 1/r)/2, the variable of eq. (93), as the shift
  eta_t^2 (u_DSMC - u_exact) (`r_of_shift`): finite at the smooth limit (r ~ eta_t^-2) and
  smooth across the narrow band of eps_t where r turns from below 1 to ~eta_t^-2, where
  ln(r_DSMC / r_exact) has a sharp dip;
- the cumulants a20, a02, a11 and <(c.w)^2> as the DSMC's values themselves.

The predicted error is the regression's posterior standard deviation: the nodes' DSMC errors
carried through the interpolation plus the interpolation's own uncertainty, calibrated by
leave-one-out (verification/atlas_loo.py, reports/atlas.md).  `model_error` gives the model
error of every theory route against this interpolated DSMC, for the planner.
"""

import functools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import sonine
from .atlas_fields import baseline, coords, linear_route, r_of_shift, training
from .kriging import Regression

__all__ = ["BOX", "DATA", "Atlas", "AtlasSteady", "ModelError", "ROUTES", "inside", "load", "model_error"]
__all__ += ["steady_state"]

DATA = Path(__file__).resolve().parent / "data" / "atlas.json"
BOX = {"eps_n": (0.5, 0.99), "eps_t": (-0.95, 0.95), "q": (0.1, 1.0)}
ROUTES = ("linear", "exact", "sonine1", "sonine2", "sonine3", "atlas")
# Kernel hyperparameters per quantity: (amplitude, length in eps_n, in eps_t, in q/(1 + q)),
# maximum likelihood on the atlas (verification/atlas_loo.py `fit` checks them).
HYPER = {
    "cos2": (0.00369, 0.695, 0.981, 0.751),
    "u": (0.00162, 0.558, 0.982, 0.439),
    "a20": (0.0549, 0.531, 0.849, 0.944),
    "a02": (0.307, 0.0836, 0.189, 0.152),
    "a11": (0.0352, 0.187, 0.394, 0.292),
    "cw2": (0.0373, 0.372, 0.74, 0.514),
}
CHUNK = 2000  # query points per block (the kernel matrix is CHUNK x nodes)
RELIABLE_WEIGHT = 0.2  # a02 is reliable where every node weighing this share of the heaviest is
_TOL = 1e-12
_BOX_WORDS = "the atlas box: eps_n in [0.5, 0.99], eps_t in [-0.95, 0.95], q in [0.1, 1]"


def inside(eps_n, eps_t, q):
    """Tell where parameter points lie inside the atlas box.

    Parameters
    ----------
    eps_n, eps_t, q : float or array_like
        Coefficients of restitution and the reduced moment of inertia; they broadcast.

    Returns
    -------
    numpy.ndarray
        Boolean of the broadcast shape: True inside `BOX` (NaN is outside).

    Examples
    --------
    >>> from roughgas import atlas
    >>> atlas.inside([0.4, 0.9], 0.0, 0.4).tolist()
    [False, True]
    """
    arrays = np.broadcast_arrays(*(np.asarray(v, float) for v in (eps_n, eps_t, q)))
    ok = np.ones(arrays[0].shape, bool)
    for v, (lo, hi) in zip(arrays, BOX.values()):
        ok &= (v >= lo - _TOL) & (v <= hi + _TOL)
    return ok


def _check(eps_n, eps_t, q):
    """The broadcast, flattened points and their shape; ValueError outside the box."""
    try:
        arrays = np.broadcast_arrays(*(np.asarray(v, float) for v in (eps_n, eps_t, q)))
    except ValueError as e:
        raise ValueError(f"eps_n, eps_t and q do not broadcast: {e}") from None
    for name, v in zip(BOX, arrays):
        lo, hi = BOX[name]
        bad = ~((v >= lo - _TOL) & (v <= hi + _TOL))
        if np.any(bad):
            raise ValueError(f"{name} must be in [{lo:g}, {hi:g}] ({_BOX_WORDS}); got {v[bad].ravel()[0]!r}")
    return [a.ravel() for a in arrays], arrays[0].shape


@dataclass(frozen=True)
class AtlasSteady:
    """The steady state of the interpolated route (beyond the paper), with its errors.

    Returned by `steady_state` (and ``roughgas.theory.steady_state(method="atlas")``).  Arrays
    of the broadcast parameter shape (numpy scalars for a single point); every ``*_err`` is one
    standard deviation of the interpolated DSMC value (the DSMC's error and the interpolation's).

    Parameters
    ----------
    r, r_err : numpy.ndarray
        The temperature ratio r = R/T and its error (absolute).
    cos2, cos2_err : numpy.ndarray
        The correlation <cos^2 theta> and its error.
    a20, a20_err, a11, a11_err, a02, a02_err : numpy.ndarray
        The fourth cumulants of the velocities, the mixed one and that of the angular velocities,
        with errors.
    cw2, cw2_err : numpy.ndarray
        The moment <(c.w)^2> of the reduced velocities, with its error.
    a02_reliable : numpy.ndarray
        Boolean: a02's error is trustworthy: every node the point leans on (weight in the
        interpolation at least RELIABLE_WEIGHT of the heaviest) had agreeing seeds.

    Examples
    --------
    >>> from roughgas import atlas
    >>> ss = atlas.steady_state(0.9, [0.0, 0.5], 0.4)  # doctest: +SKIP
    >>> ss.cos2.shape  # doctest: +SKIP
    (2,)
    """

    r: np.ndarray
    r_err: np.ndarray
    cos2: np.ndarray
    cos2_err: np.ndarray
    a20: np.ndarray
    a20_err: np.ndarray
    a11: np.ndarray
    a11_err: np.ndarray
    a02: np.ndarray
    a02_err: np.ndarray
    cw2: np.ndarray
    cw2_err: np.ndarray
    a02_reliable: np.ndarray


@dataclass(frozen=True)
class ModelError:
    """The model error of a theory route against the interpolated DSMC (beyond the paper).

    Returned by `model_error`.  Arrays of the broadcast parameter shape (numpy scalars for a
    single point); +inf (with zero error) where a Sonine level has no physical root.

    Parameters
    ----------
    cos2 : numpy.ndarray
        The miss ``|route - DSMC|`` of <cos^2 theta> (absolute).
    cos2_err : numpy.ndarray
        Its uncertainty (one standard deviation: the DSMC's error and the interpolation's).
    r : numpy.ndarray
        The miss ``|route - DSMC| / DSMC`` of r (relative).
    r_err : numpy.ndarray
        Its uncertainty (relative).
    """

    cos2: np.ndarray
    cos2_err: np.ndarray
    r: np.ndarray
    r_err: np.ndarray


class Atlas:
    """The interpolated route on one atlas: the data of roughgas/data/atlas.json, or a subset.

    Parameters
    ----------
    data : dict
        The decoded data file (``columns``, ``points``, ...).
    keep : array_like of bool, optional
        Which points to build on (default all): a leave-one-out check rebuilds without some.
    hyper : dict, optional
        Kernel hyperparameters per quantity (default `HYPER`).
    """

    def __init__(self, data, keep=None, hyper=None):
        self.data = data
        self.hyper = dict(HYPER if hyper is None else hyper)
        self.nodes, self.used, self.training = training(data, keep)
        self.processes = {k: Regression(*v, self.hyper[k]) for k, v in self.training.items()}

    def steady_state(self, eps_n, eps_t, q):
        """Compute the interpolated steady state at points of the box (see `steady_state`).

        Parameters
        ----------
        eps_n, eps_t, q : float or array_like
            The points, inside `BOX`; they broadcast.

        Returns
        -------
        AtlasSteady
            The values with their errors, of the broadcast shape.
        """
        (en, et, qq), shape = _check(eps_n, eps_t, q)
        parts = [
            self._predict(*(v[i : i + CHUNK] for v in (en, et, qq))) for i in range(0, max(en.size, 1), CHUNK)
        ]
        out = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        return AtlasSteady(**{k: np.reshape(v, shape)[()] for k, v in out.items()})

    def _predict(self, en, et, qq):
        """{field of AtlasSteady: flat array} at flat points inside the box."""
        lr_ex, c_ex, e2 = baseline(en, et, qq)
        x = coords(en, et, qq)
        out = {}
        for k, proc in self.processes.items():
            if k == "a02":
                mean, sd, w = proc.predict(x, weights=True)
                big = np.abs(w) >= RELIABLE_WEIGHT * np.abs(w).max(axis=1, keepdims=True)
                unreliable = ~self.nodes["a02_reliable"][self.used["a02"]]
                out["a02_reliable"] = ~np.any(big & unreliable[None, :], axis=1)
            else:
                mean, sd = proc.predict(x)
            out[k], out[f"{k}_err"] = mean, sd
        out["cos2"] = out["cos2"] + c_ex
        out["r"], rel = r_of_shift(out.pop("u"), out.pop("u_err"), lr_ex, e2)
        out["r_err"] = out["r"] * rel
        return out

    def model_error(self, route, eps_n, eps_t, q):
        """Compute the model error of a route at points of the box (see `model_error`).

        Parameters
        ----------
        route : {"linear", "exact", "sonine1", "sonine2", "sonine3", "atlas"}
            The theory route.
        eps_n, eps_t, q : float or array_like
            The points, inside `BOX`; they broadcast.

        Returns
        -------
        ModelError
            The errors cos2, cos2_err, r, r_err, of the broadcast shape.
        """
        if route not in ROUTES:
            raise ValueError(f"route must be one of {', '.join(map(repr, ROUTES))}; got {route!r}")
        (en, et, qq), shape = _check(eps_n, eps_t, q)
        at = self.steady_state(en, et, qq)
        rel = at.r_err / at.r
        if route == "atlas":
            out = (at.cos2_err, np.zeros_like(rel), rel, np.zeros_like(rel))
        else:
            if route.startswith("sonine"):
                ss = sonine.steady_state(en, et, qq, level=int(route[-1]), missing="nan")
                ok, lr, cos2 = np.asarray(ss.physical, bool), ss.log_r, ss.cos2
            else:
                lr, cos2 = (baseline if route == "exact" else linear_route)(en, et, qq)[:2]
                ok = np.ones(en.shape, bool)
            ratio = np.exp(np.where(ok, lr, 0.0)) / at.r
            out = (
                np.where(ok, np.abs(np.where(ok, cos2, 0.0) - at.cos2), np.inf),
                np.where(ok, at.cos2_err, 0.0),
                np.where(ok, np.abs(ratio - 1.0), np.inf),
                np.where(ok, ratio * rel, 0.0),
            )
        return ModelError(*(np.reshape(v, shape)[()] for v in out))


@functools.cache
def load(path=None):
    """Load an atlas data file and build its interpolant (once per path).

    Parameters
    ----------
    path : str or pathlib.Path, optional
        The data file; default `DATA`, roughgas/data/atlas.json.

    Returns
    -------
    Atlas
        The interpolated route on that atlas.

    Raises
    ------
    FileNotFoundError
        If the file is missing (``python -m verification atlas`` writes it).
    """
    p = Path(DATA if path is None else path)
    if not p.is_file():
        raise FileNotFoundError(
            f"the atlas data file {p} is missing; `python -m verification atlas` writes it"
        )
    return Atlas(json.loads(p.read_text()))


def steady_state(eps_n, eps_t, q):
    """Compute the steady state of the interpolated route (beyond the paper), with errors.

    The DSMC atlas interpolated by Gaussian-process regression (see the module's description):
    <cos^2 theta> as the DSMC's correction to the exact fixed point of eqs. (88) = (92) = 0, r as
    the shift of u = sinh(ln r) (eq. (93)'s variable; `r_of_shift`), and the cumulants a20, a02,
    a11 and <(c.w)^2> themselves.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0.5, 0.99].
    eps_t : float or array_like
        Tangential coefficient of restitution, in [-0.95, 0.95].
    q : float or array_like
        Reduced moment of inertia, in [0.1, 1] (I = q m a^2).  eps_n, eps_t and q broadcast
        against each other; the results have the broadcast shape (numpy scalars for one point).

    Returns
    -------
    AtlasSteady
        The values r, cos2, a20, a11, a02, cw2 with their errors (one standard deviation, the DSMC's and
        the interpolation's), and ``a02_reliable``.

    Raises
    ------
    ValueError
        Naming the parameter and the box where a point lies outside the box (or is NaN), or
        the shapes where they do not broadcast.
    FileNotFoundError
        If the atlas data file is missing.

    Examples
    --------
    >>> from roughgas import atlas
    >>> ss = atlas.steady_state(0.9, 0.5, 0.4)  # doctest: +SKIP
    >>> float(ss.cos2_err) < 3e-4  # doctest: +SKIP
    True
    """
    return load().steady_state(eps_n, eps_t, q)


def model_error(route, eps_n, eps_t, q):
    """Compute the model error of a theory route against the interpolated DSMC (beyond the paper).

    cos2 = ``|route - DSMC|`` of <cos^2 theta> and r = ``|route - DSMC| / DSMC`` of r, with the
    route evaluated at the point itself and the DSMC interpolated (`steady_state`); the errors
    are those of the interpolated DSMC.  For route="atlas" the model error is the interpolated
    route's own predicted error (cos2_err and r_err zero).  Where a Sonine level has no
    physical root at the point the error is +inf.

    Parameters
    ----------
    route : {"linear", "exact", "sonine1", "sonine2", "sonine3", "atlas"}
        The paper's linear route (eqs. (93)-(96)), the exact fixed point (eqs. (88) = (92) = 0),
        both with the derived coefficients; a Sonine closure level; or the atlas itself.
    eps_n, eps_t, q : float or array_like
        The points, inside `BOX`; they broadcast.

    Returns
    -------
    ModelError
        The errors cos2, cos2_err, r, r_err of the broadcast shape (numpy scalars for one point).

    Raises
    ------
    ValueError
        If `route` is not one of its choices, or a point lies outside the box (naming it).
    FileNotFoundError
        If the atlas data file is missing.

    Examples
    --------
    >>> from roughgas import atlas
    >>> me = atlas.model_error("linear", 0.9, 0.5, 0.4)  # doctest: +SKIP
    >>> bool(me.cos2 < 1e-2)  # doctest: +SKIP
    True
    """
    return load().model_error(route, eps_n, eps_t, q)
