"""The interpolated route, roughgas.atlas (method="atlas"): held-out points of the committed atlas
are predicted within HELD_OUT_SIGMAS of their predicted errors, bad input raises, the shapes
broadcast, a Sonine level without a root has an infinite model error, and the theory facade
gives the same result."""

import json

import numpy as np
import pytest

from roughgas import atlas, atlas_fields, sonine, theory

if not atlas.DATA.is_file():
    pytest.skip(
        f"the atlas data file {atlas.DATA} is missing (python -m verification atlas)", allow_module_level=True
    )

HELD_OUT_SIGMAS = 4.0  # a held-out point lies within this many predicted errors (DSMC's included)
HELD_OUT = [(0.7, -0.5, 0.4), (0.8, 0.2, 0.2), (0.6, 0.7, 2 / 3), (0.9, -0.3, 0.3), (0.99, 0.0, 0.4)]
NO_ROOT = (0.9, 0.95, 0.4)  # sonine level 1 has no physical root here (near the smooth limit)


@pytest.fixture(scope="module")
def data():
    return json.loads(atlas.DATA.read_text())


@pytest.fixture(scope="module")
def held_out(data):
    pts = np.array(data["points"], float)
    col = {c: i for i, c in enumerate(data["columns"])}
    idx = [int(np.argmin(np.abs(pts[:, :3] - p).sum(1))) for p in HELD_OUT]
    assert np.allclose(pts[idx, :3], HELD_OUT), "the held-out points are atlas points"
    keep = np.ones(len(pts), bool)
    keep[idx] = False
    return pts[idx], col, atlas.Atlas(data, keep=keep)


def test_held_out_points_within_their_errors(held_out):
    held, col, at = held_out
    v = {c: held[:, i] for c, i in col.items()}
    ss = at.steady_state(v["eps_n"], v["eps_t"], v["q"])
    for k in ("cos2", "r", "a20", "a11", "cw2"):
        sigma = np.hypot(getattr(ss, f"{k}_err"), v[f"{k}_total"])
        assert np.all(np.abs(getattr(ss, k) - v[k]) <= HELD_OUT_SIGMAS * sigma), k


def test_rebuilt_held_out_equals_closed_form_leave_one_out(data, held_out):
    """Rebuilding without a point gives the regression's closed-form leave-one-out there."""
    held, col, at = held_out
    full = atlas.load()
    mean, _ = full.processes["cos2"].leave_one_out()
    pts = np.array(data["points"], float)
    idx = [int(np.argmin(np.abs(pts[:, :3] - p[:3]).sum(1))) for p in held]
    ss = at.steady_state(held[:, 0], held[:, 1], held[:, 2])
    exact_cos2 = atlas_fields.baseline(held[:, 0], held[:, 1], held[:, 2])[1]
    # the linear mean is refitted without the points: agreement to a small share of the error
    assert np.allclose(ss.cos2 - exact_cos2, mean[idx], atol=0.2 * float(ss.cos2_err.min()))


def test_outside_the_box_and_bad_route_raise():
    for bad, name in (((0.4, 0.0, 0.4), "eps_n"), ((0.9, 0.97, 0.4), "eps_t"), ((0.9, 0.0, 1.5), "q")):
        with pytest.raises(ValueError, match=rf"{name} must be in .*atlas box: eps_n in \[0.5, 0.99\]"):
            atlas.steady_state(*bad)
        with pytest.raises(ValueError, match=name):
            atlas.model_error("exact", *bad)
    with pytest.raises(ValueError, match="eps_t must be in"):
        atlas.steady_state(0.9, np.nan, 0.4)
    with pytest.raises(ValueError, match="'linear', 'exact', 'sonine1'.*'atlas'"):
        atlas.model_error("paper", 0.9, 0.0, 0.4)
    with pytest.raises(ValueError, match="one_minus_eps_t"):
        theory.steady_state(0.9, None, 0.4, method="atlas", one_minus_eps_t=0.1)
    with pytest.raises(FileNotFoundError, match="verification atlas"):
        atlas.load("/nonexistent/atlas.json")
    assert atlas.inside([0.4, 0.9, 0.9], [0.0, 0.0, 0.96], 0.4).tolist() == [False, True, False]


def test_vectorised_shapes():
    ss = atlas.steady_state([[0.6], [0.9]], [-0.5, 0.0, 0.5], 0.4)
    assert ss.cos2.shape == ss.r_err.shape == ss.a02_reliable.shape == (2, 3)
    assert ss.a02_reliable.dtype == bool
    one = atlas.steady_state(0.9, 0.0, 0.4)
    assert np.ndim(one.cos2) == 0 and np.ndim(one.a02_err) == 0
    assert np.isclose(float(one.cos2), ss.cos2[1, 1], rtol=0, atol=1e-14)
    me = atlas.model_error("linear", 0.9, [-0.5, 0.0, 0.5], [[0.2], [0.5]])
    assert me.cos2.shape == me.r_err.shape == (2, 3)
    assert np.all(np.isfinite(me.cos2)) and np.all(me.cos2_err > 0)


def test_model_error_infinite_without_a_sonine_root():
    assert not bool(sonine.steady_state(*NO_ROOT, level=1, missing="nan").physical)
    me = atlas.model_error("sonine1", [NO_ROOT[0], 0.9], [NO_ROOT[1], 0.0], 0.4)
    assert np.isinf(me.cos2[0]) and np.isinf(me.r[0]) and me.cos2_err[0] == 0
    assert np.isfinite(me.cos2[1]) and np.isfinite(me.r[1])


def test_model_error_of_the_atlas_is_its_own_error():
    ss = atlas.steady_state(0.8, 0.3, 0.5)
    me = atlas.model_error("atlas", 0.8, 0.3, 0.5)
    assert float(me.cos2) == float(ss.cos2_err) and float(me.r) == pytest.approx(float(ss.r_err / ss.r))
    assert float(me.cos2_err) == 0.0


def test_theory_facade_is_the_atlas():
    a = atlas.steady_state(0.85, [-0.2, 0.4], 0.3)
    t = theory.steady_state(0.85, [-0.2, 0.4], 0.3, method="atlas")
    assert type(t) is atlas.AtlasSteady
    for k in ("r", "r_err", "cos2", "cos2_err", "a20", "a02", "a02_reliable"):
        np.testing.assert_array_equal(getattr(t, k), getattr(a, k))


def test_baseline_is_the_exact_route():
    lr, cos2, _ = atlas_fields.baseline(np.array([0.6, 0.9]), np.array([-0.3, 0.8]), np.array([0.2, 1.0]))
    ex = theory.steady_state([0.6, 0.9], [-0.3, 0.8], [0.2, 1.0], method="exact")
    np.testing.assert_allclose(lr, ex.log_r, rtol=0, atol=1e-13)
    np.testing.assert_allclose(cos2, ex.cos2, rtol=0, atol=1e-15)
