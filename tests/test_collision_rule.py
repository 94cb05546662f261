"""Conservation laws of the collision rule, eq. (3), symbolic (derivation) and numeric (roughgas)."""

import numpy as np
import pytest
import sympy as sp

from derivation import model as M
from roughgas.collision import collide


def _zero(vec):
    return all(sp.simplify(sp.expand(c)) == 0 for c in vec)


def test_momentum_is_conserved():
    v1p, v2p, _, _ = M.POST
    assert _zero(v1p + v2p - M.v1 - M.v2)


def test_angular_momentum_about_contact_point():
    """Particle 1 sits at +a n from the contact point, particle 2 at -a n; each L is conserved."""
    v1p, v2p, w1p, w2p = M.POST
    n, a, m_, I = M.N_HAT, M.a, M.m, M.I_moment
    L1 = I * (w1p - M.w1) + m_ * a * M.cross(n, v1p - M.v1)
    L2 = I * (w2p - M.w2) - m_ * a * M.cross(n, v2p - M.v2)
    assert _zero(L1) and _zero(L2)


@pytest.mark.parametrize("eps_t", [-1, 1])
def test_energy_conserved_when_elastic(eps_t):
    energy = M.m / 2 * (M.dot(M.v1, M.v1) + M.dot(M.v2, M.v2))
    energy += M.I_moment / 2 * (M.dot(M.w1, M.w1) + M.dot(M.w2, M.w2))
    v1p, v2p, w1p, w2p = M.POST
    after = M.m / 2 * (M.dot(v1p, v1p) + M.dot(v2p, v2p))
    after += M.I_moment / 2 * (M.dot(w1p, w1p) + M.dot(w2p, w2p))
    eta = {M.eta_n: 1, M.eta_t: M.ETA[M.eta_t].subs(M.eps_t, eps_t)}
    assert sp.simplify(sp.expand((after - energy).subs(eta))) == 0


def test_smooth_spheres_keep_their_spin():
    _, _, w1p, w2p = M.POST
    assert _zero((w1p - M.w1).subs(M.eta_t, 0)) and _zero((w2p - M.w2).subs(M.eta_t, 0))


def test_restitution_of_contact_velocity():
    """eq. (2): n.g' = -eps_n n.g and n x g' = eps_t n x g."""
    g = M.contact_velocity(*M.PRE)
    gp = M.contact_velocity(*M.POST)
    sub = {M.eta_n: M.ETA[M.eta_n], M.eta_t: M.ETA[M.eta_t]}
    n = M.N_HAT
    assert sp.simplify((M.dot(n, gp) + M.eps_n * M.dot(n, g)).subs(sub)) == 0
    assert _zero((M.cross(n, gp) - M.eps_t * M.cross(n, g)).subs(sub))


def _random_states(rng, size):
    n = rng.normal(size=(size, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return [rng.normal(size=(size, 3)) for _ in range(4)], n


@pytest.mark.parametrize("eps_n,eps_t", [(1.0, 1.0), (1.0, -1.0), (0.7, 0.3)])
def test_numpy_rule_conserves(eps_n, eps_t):
    rng = np.random.default_rng(5)
    (v1, v2, w1, w2), n = _random_states(rng, 1000)
    q, a = 0.4, 1.0
    v1p, v2p, w1p, w2p = collide(v1, v2, w1, w2, n, eps_n, eps_t, q, a)
    np.testing.assert_allclose(v1p + v2p, v1 + v2, rtol=0, atol=1e-13)
    L1 = q * a**2 * (w1p - w1) + a * np.cross(n, v1p - v1)
    np.testing.assert_allclose(L1, 0, atol=1e-13)
    g = v1 - v2 + a * np.cross(n, w1 + w2)
    gp = v1p - v2p + a * np.cross(n, w1p + w2p)
    gn, gpn = np.sum(g * n, axis=1), np.sum(gp * n, axis=1)
    np.testing.assert_allclose(gpn, -eps_n * gn, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(np.cross(n, gp), eps_t * np.cross(n, g), rtol=1e-12, atol=1e-13)
    if eps_n == 1.0 and abs(eps_t) == 1.0:
        e0 = np.sum(v1**2 + v2**2, axis=1) + q * a**2 * np.sum(w1**2 + w2**2, axis=1)
        e1 = np.sum(v1p**2 + v2p**2, axis=1) + q * a**2 * np.sum(w1p**2 + w2p**2, axis=1)
        np.testing.assert_allclose(e1, e0, rtol=1e-13)
    if eps_t == 1.0:
        assert np.array_equal(w1p, w1) and np.array_equal(w2p, w2)
