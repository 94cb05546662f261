"""Gaussian-process regression (kriging) with known noise: the interpolant of roughgas.atlas.

A Matern-5/2 kernel with one length per coordinate, a linear mean fitted by weighted least
squares, the nodes' errors as their noise; the posterior mean and standard deviation at new
points, the log marginal likelihood (for the hyperparameters) and the closed-form leave-one-out
(Rasmussen and Williams, Gaussian Processes for Machine Learning, eq. (5.12)).

No public API (``__all__`` is empty): `roughgas.atlas` builds one `Regression` per quantity.
"""

import numpy as np
from scipy.linalg import cho_factor, cho_solve, solve_triangular

__all__ = []


def matern52(a, b, amplitude):
    """The Matern-5/2 kernel matrix between point sets a (m, d) and b (n, d), in scaled units."""
    d = np.sqrt(np.maximum(((a[:, None, :] - b[None, :, :]) ** 2).sum(-1), 0.0)) * np.sqrt(5.0)
    return amplitude**2 * (1.0 + d + d**2 / 3.0) * np.exp(-d)


def _design(x):
    """The linear mean's design matrix: 1 and the coordinates."""
    return np.column_stack([np.ones(len(x)), x])


class Regression:
    """Gaussian-process regression of one quantity: linear mean, Matern-5/2 kernel, known noise.

    Parameters
    ----------
    x : numpy.ndarray
        The nodes, (n, d).
    y : numpy.ndarray
        The values at the nodes, (n,).
    noise : numpy.ndarray
        Their errors (one standard deviation), (n,).
    hyper : sequence of float
        The kernel's amplitude, then one length per coordinate.
    """

    def __init__(self, x, y, noise, hyper):
        amp, *scale = hyper
        self.amp, self.scale = amp, np.asarray(scale)
        self.x = x / self.scale
        w = 1.0 / noise**2
        d = _design(self.x)
        self.beta = np.linalg.solve(d.T @ (d * w[:, None]), d.T @ (w * y))
        self.chol = cho_factor(matern52(self.x, self.x, amp) + np.diag(noise**2), lower=True)
        self.alpha = cho_solve(self.chol, y - d @ self.beta)
        self.y, self.noise = y, noise

    def predict(self, x, weights=False):
        """Mean and standard deviation at points x (unscaled coordinates); optionally the weights."""
        xs = x / self.scale
        ks = matern52(xs, self.x, self.amp)
        mean = _design(xs) @ self.beta + ks @ self.alpha
        v = solve_triangular(self.chol[0], ks.T, lower=True)
        sd = np.sqrt(np.maximum(self.amp**2 - (v**2).sum(0), 0.0))
        if weights:
            return mean, sd, cho_solve(self.chol, ks.T).T
        return mean, sd

    def log_likelihood(self):
        """The log marginal likelihood of the nodes (the mean held at its fit)."""
        r = self.y - _design(self.x) @ self.beta
        return -0.5 * r @ self.alpha - np.log(np.diag(self.chol[0])).sum() - 0.5 * len(r) * np.log(2 * np.pi)

    def leave_one_out(self):
        """Held-out mean and predictive sd (including the node's own noise) at every node."""
        kinv = cho_solve(self.chol, np.eye(len(self.y)))
        diag = np.diag(kinv)
        return self.y - self.alpha / diag, np.sqrt(1.0 / diag)
