"""The Gaussian-moment engine against textbook moments and one-dimensional integrals."""

import pytest
import sympy as sp

from derivation.model import N_HAT, Rtilde, Ttilde, V, W, cross, dot, nutilde, v, w
from derivation.moments import collision_average, gaussian_average, weight, weighted_moment


def test_textbook_gaussian_moments():
    # Isserlis: E[x^4] = 3 s^2, E[|v|^4] = 15 s^2, E[(v.w)^2] = 3 s_v s_w, odd moments vanish.
    assert gaussian_average(v[0] ** 4) == 3 * Ttilde**2
    assert sp.expand(gaussian_average(dot(v, v) ** 2) - 15 * Ttilde**2) == 0
    assert sp.expand(gaussian_average(dot(v, w) ** 2) - 3 * Ttilde * Rtilde) == 0
    assert gaussian_average(v[0] ** 3 * W[1] ** 2) == 0
    # (V.W) given W is N(0, Ttilde W^2): E = 3 Ttilde^2 E[W^4] = 45 Ttilde^2 Rtilde^2
    assert sp.expand(gaussian_average(dot(V, W) ** 4) - 45 * Ttilde**2 * Rtilde**2) == 0


@pytest.mark.parametrize("k", range(7))
def test_weighted_moment_against_integral(k):
    """nu sqrt2 E[v_z^(k+1) Theta(-v_z)] by direct 1-D integration, nu = nutilde sqrt(pi/Ttilde)."""
    z = sp.Symbol("z", real=True)
    s = sp.sqrt(Ttilde)
    density = sp.exp(-(z**2) / (2 * Ttilde)) / sp.sqrt(2 * sp.pi * Ttilde)
    integral = sp.integrate(z ** (k + 1) * density, (z, -sp.oo, 0))
    expected = nutilde * sp.sqrt(sp.pi) / s * sp.sqrt(2) * integral
    assert sp.simplify(weighted_moment(k) - expected) == 0


def test_collision_averages_by_hand():
    # <1>^(0) = -nutilde (the collision frequency), <(n.v)^2>^(0) = -2 nutilde Ttilde
    assert collision_average(sp.Integer(1)) == -nutilde
    assert sp.expand(collision_average(v[2] ** 2) + 2 * nutilde * Ttilde) == 0
    # (nxW)^2 is independent of v: weight -nutilde times E[(nxW)^2] = 2 Rtilde
    nxW = cross(N_HAT, W)
    assert sp.expand(collision_average(dot(nxW, nxW)) + 2 * nutilde * Rtilde) == 0


def test_first_order_weight_splits_into_even_and_odd():
    assert sp.expand(weight("first") - weight("even") - weight("odd")) == 0


def test_first_order_average_vanishes_without_spin():
    # The P2 weight averages to zero over omega for any F(v, V): eq. (35) adds nothing.
    assert collision_average(dot(v, v) * dot(V, V), "first") == 0


def test_unknown_kind_is_rejected():
    with pytest.raises(ValueError, match="average kind"):
        weight("second")
