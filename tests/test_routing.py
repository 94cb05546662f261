"""The planner picks the route (roughgas/scenes/routing.py): per point the cheapest theory route
whose model error + 2 x its uncertainty meets the scene's error target, the DSMC at the target
where none does and outside the atlas's box; explicit sources win; the keys are validated; the
plan shows route, error and cost per point; the answer table merges the picks.

Most tests route against a fake atlas (FakeAtlas: model errors chosen per eps_t), so that they
test the planner's rule and not the atlas's numbers."""

import json
import math
import os
import types
from argparse import Namespace
from collections import namedtuple
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from roughgas import atlas
from roughgas.scenes import cli, cost, plan, routing, runner, scene, tables

ModelError = namedtuple("ModelError", "cos2 cos2_err r r_err")
BOX = {"eps_n": (0.5, 0.99), "eps_t": (-0.95, 0.95), "q": (0.1, 1.0)}
# the fake atlas's cos2 model error per route and eps_t (any eps_n, q in the box); uncertainty 1/10
FAKE = {
    "linear": {0.0: 2e-3, -0.5: 3e-2, 0.5: 3e-2},
    "exact": {0.0: 2e-3, -0.5: 3e-2, 0.5: 3e-2},
    "sonine1": {0.0: 5e-4, -0.5: 2e-2, 0.5: math.inf},  # inf: no physical root
    "sonine2": {0.0: 5e-4, -0.5: 4e-3, 0.5: math.inf},
    "sonine3": {0.0: 5e-4, -0.5: 6e-3, 0.5: 2e-2},
    "atlas": {0.0: 2e-4, -0.5: 2e-4, 0.5: 2e-2},
}
THEORY_POINT, SONINE_POINT, DSMC_POINT, OUTSIDE = (
    (0.9, 0.0, 0.4),
    (0.9, -0.5, 0.4),
    (0.9, 0.5, 0.4),
    (0.3, 0.0, 0.4),
)


def _inside(en, et, q):
    ok = np.ones(np.broadcast(en, et, q).shape, bool)
    for v, (lo, hi) in zip(np.broadcast_arrays(en, et, q), BOX.values()):
        ok &= (v >= lo) & (v <= hi)
    return ok


def _model_error(route, en, et, q):
    if not np.all(_inside(en, et, q)):
        raise ValueError("outside the atlas's box")
    c = np.array([FAKE[route].get(round(float(t), 6), 1.0) for t in np.atleast_1d(et)])
    return ModelError(c, 0.1 * c, 10 * c, c)


@pytest.fixture
def fake_atlas(monkeypatch):
    atlas = types.SimpleNamespace(BOX=BOX, inside=_inside, model_error=_model_error)
    monkeypatch.setattr(routing, "atlas", atlas)
    return atlas


def _scene(points, **accuracy):
    en, et, q = zip(*points)
    assert len(set(q)) == 1
    return scene.parse(
        {
            "gas": {"eps_n": sorted(set(en)), "eps_t": sorted(set(et)), "q": q[0]},
            "observe": {"steady": ["cos2", "r"]},
            "accuracy": accuracy or {"cos2_error": 1e-2},
        }
    )


def _picks(pl):
    return {pk.point: pk for pk in pl.routes}


def test_a_cos2_error_target_plans_a_mix_of_routes(fake_atlas, fixed_cost):
    """At 1e-2: linear where it suffices, sonine2 where only Sonine does, DSMC where nothing does
    and outside the box (with a warning)."""
    sc = _scene([THEORY_POINT, SONINE_POINT, DSMC_POINT, OUTSIDE])
    pl = plan.make(sc, cost=fixed_cost)
    picks = _picks(pl)
    assert picks[THEORY_POINT].route == "linear" and picks[SONINE_POINT].route == "sonine2"
    assert picks[DSMC_POINT].route == "dsmc" and "no theory route" in picks[DSMC_POINT].note
    assert picks[OUTSIDE].route == "dsmc" and "outside the atlas's box" in picks[OUTSIDE].note
    assert any("outside the atlas's box" in w and str(OUTSIDE) in w for w in pl.warnings)
    # only the points nothing cheaper answers are simulated, at the target / 1.2
    sims = pl.simulations()
    assert {s.point for s in sims} == {DSMC_POINT, OUTSIDE} | {p for p in picks if p[0] == 0.3}
    assert all(dict(s.target)["cos2"] == pytest.approx(1e-2 / routing.DSMC_MARGIN) for s in sims)
    for pk in pl.routes:
        assert dict(pk.predicted_error)["cos2"] <= 1e-2 and pk.predicted_seconds > 0
    steady = {s.method: s.points for s in pl.steps if s.kind == "theory"}
    assert steady == {"linear": (THEORY_POINT,), "sonine2": (SONINE_POINT,)}
    # a run plans again: the route choice, measured while planning, is in the prediction
    assert pl.planning_seconds > 0 and pl.public()["planning_seconds"] == pl.planning_seconds
    steps = sum(s.predicted_seconds for s in pl.steps)
    assert pl.predicted_seconds == pytest.approx(pl.startup_seconds + pl.planning_seconds + steps)
    assert plan.schedule(pl)["total"] >= pl.planning_seconds + steps
    longer = replace(pl, planning_seconds=pl.planning_seconds + 100.0)  # once, in the main process
    for workers in (1, 2):
        assert plan.schedule(longer, workers)["wall"] == pytest.approx(
            plan.schedule(pl, workers)["wall"] + 100.0
        )


@pytest.mark.parametrize(
    "target,route",
    [(2.41e-3, "linear"), (2.39e-3, "sonine1"), (6.01e-4, "sonine1"), (5.99e-4, "atlas"), (2.39e-4, "dsmc")],
)
def test_a_route_meets_the_target_where_error_plus_two_uncertainties_is_below_it(
    fake_atlas, fixed_cost, target, route
):
    """linear at (0.9, 0, 0.4): 2e-3 +- 2e-4, bound 2.4e-3; sonine1: 6e-4; atlas: 2.4e-4."""
    (pk,) = plan.make(_scene([THEORY_POINT], cos2_error=target), cost=fixed_cost).routes
    assert pk.route == route
    if route != "dsmc":
        ((q, e, u),) = [m for m in pk.model_error if m[0] == "cos2"]
        assert e + routing.COVERAGE * u <= target


def test_an_r_target_is_relative_and_both_targets_must_be_met(fake_atlas, fixed_cost):
    """The fake's r error is 10 x its cos2 error (relative, uncertainty = the error)."""
    only_r = plan.make(_scene([THEORY_POINT], r_error=0.07), cost=fixed_cost).routes[0]
    assert only_r.route == "linear"  # 0.02 + 2 x 0.02 = 0.06 <= 0.07
    both = plan.make(_scene([THEORY_POINT], r_error=0.07, cos2_error=1e-3), cost=fixed_cost).routes[0]
    assert both.route == "sonine1"  # linear misses cos2 1e-3; sonine1 meets both (r: 0.015)


@pytest.mark.parametrize(
    "extra,named",
    [
        ({"theory": {"methods": ["linear", "sonine3"]}}, "theory.methods"),
        ({"dsmc": {"particles": 1000, "tau": 30}}, "[dsmc]"),
    ],
)
def test_explicit_sources_still_win(fake_atlas, fixed_cost, extra, named):
    data = {
        "gas": {"eps_n": 0.9, "eps_t": [0.0, 0.5], "q": 0.4},
        "observe": {"steady": ["cos2"]},
        "accuracy": {"cos2_error": 1e-2},
        **extra,
    }
    sc = scene.parse(data)
    pl = plan.make(sc, cost=fixed_cost)
    assert not routing.active(sc) and pl.routes == ()
    assert any(named in w and "win" in w for w in pl.warnings)
    if "theory" in extra:
        assert [s.method for s in pl.steps] == ["linear", "sonine3"]
    else:
        assert {s.point for s in pl.simulations()} == {(0.9, 0.0, 0.4), (0.9, 0.5, 0.4)}
        assert all(s.particles == 1000 for s in pl.simulations())


@pytest.mark.parametrize(
    "accuracy,observe,key",
    [
        ({"cos2_error": 0.0}, ["cos2"], "accuracy.cos2_error"),
        ({"cos2_error": 1e-7}, ["cos2"], "accuracy.cos2_error"),
        ({"cos2_error": 1.5}, ["cos2"], "accuracy.cos2_error"),
        ({"r_error": True}, ["r"], "accuracy.r_error"),
        ({"r_error": 1e-2}, ["cos2"], "accuracy.r_error"),
        ({"cos2_error": 1e-2}, ["r"], "accuracy.cos2_error"),
    ],
)
def test_error_targets_are_validated(accuracy, observe, key):
    data = {
        "gas": {"eps_n": 0.9, "eps_t": 0.0, "q": 0.4},
        "observe": {"steady": observe},
        "accuracy": accuracy,
    }
    with pytest.raises(scene.SceneError, match=rf"^{key}: ") as err:
        scene.parse(data)
    assert "[1e-06, 1]" in str(err.value) or "observe.steady" in str(err.value)


def test_plan_json_shows_route_model_error_and_cost_per_point(
    fake_atlas, fixed_cost, monkeypatch, capsys, tmp_path
):
    monkeypatch.setattr(cost, "load", lambda **kw: fixed_cost)
    path = tmp_path / "routed.toml"
    path.write_text(
        '[gas]\neps_n = 0.9\neps_t = [-0.5, 0.0, 0.5]\nq = 0.4\n[observe]\nsteady = ["cos2", "r"]\n'
        "[accuracy]\ncos2_error = 1e-2\n"
    )
    args = Namespace(command="plan", scene=str(path), quick=False, workers=None, dask=None, threads=None,
                     json=True, out=None)  # fmt: skip
    assert cli.run(args) == 0
    out = json.loads(capsys.readouterr().out)
    routes = {tuple(r["point"]): r for r in out["routes"]}
    assert [routes[p]["route"] for p in (SONINE_POINT, THEORY_POINT, DSMC_POINT)] == [
        "sonine2",
        "linear",
        "dsmc",
    ]
    linear = routes[THEORY_POINT]
    assert linear["model_error"]["cos2"] == {"error": 2e-3, "uncertainty": pytest.approx(2e-4)}
    assert linear["predicted_error"]["cos2"] == pytest.approx(2.4e-3) and linear["predicted_seconds"] > 0
    assert (
        routes[DSMC_POINT]["model_error"] == {} and 0 < routes[DSMC_POINT]["predicted_error"]["cos2"] <= 1e-2
    )
    args.json = False
    assert cli.run(args) == 0
    text = capsys.readouterr().out
    assert "routes: sonine2 at 1 point(s), linear at 1 point(s), dsmc at 1 point(s)" in text
    assert "model error 0.002 +- 0.0002, bound 0.0024" in text


def test_a_routed_run_writes_the_answer_table(fake_atlas, tmp_path):
    """Theory points only (nothing to simulate): the answer holds each point's route value."""
    sc = _scene([THEORY_POINT, SONINE_POINT])
    res = runner.run(sc, tmp_path)
    answer = tables.columns(res, "answer")
    assert list(answer["route"]) == ["sonine2", "linear"]
    steady = tables.columns(res, "steady")
    for i, m in enumerate(answer["route"]):
        (j,) = np.flatnonzero(steady["method"] == m)
        assert answer["cos2"][i] == steady["cos2"][j] and answer["r"][i] == pytest.approx(
            np.exp(steady["log_r"][j])
        )
    assert list(answer["cos2_error"]) == pytest.approx([4.8e-3, 2.4e-3])  # the bounds
    assert (tmp_path / "answer.csv").is_file()
    assert all(
        "predicted_seconds" not in r
        for r in json.loads((tmp_path / "results.json").read_text())["plan"]["routes"]
    )


def test_the_answer_of_a_simulated_point_is_its_seeds_mean_with_its_total_error(fake_atlas, fixed_cost):
    pl = plan.make(_scene([DSMC_POINT]), cost=fixed_cost)
    (step,) = pl.simulations()
    b = {x.quantity: x for x in step.budget}
    t = tables.Table("dsmc_steady")
    row = dict(particles=step.particles, tau=step.tau, discard=step.discard, collisions=1, seed=0)
    t.add(
        eps_n=0.9,
        eps_t=0.5,
        q=0.4,
        r=0.33,
        r_err=1e-3,
        r_bias=0.0,
        cos2=0.3284,
        cos2_err=1e-4,
        cos2_bias=0.0,
        **row,
    )
    (got,) = [dict(zip(tables.schema("answer"), r)) for r in routing.answer(pl, {"dsmc_steady": t}).rows]
    assert got["route"] == "dsmc" and got["cos2"] == 0.3284 and got["r"] == 0.33
    assert got["cos2_error"] == pytest.approx(math.hypot(1e-4, b["cos2"].bias, b["cos2"].finite_n), rel=1e-9)
    assert got["r_error"] == pytest.approx(math.hypot(1e-3, b["r"].bias, b["r"].finite_n) / 0.33, rel=1e-9)
    t.rows[0][t.columns.index("r")] = t.rows[0][t.columns.index("r_err")] = None  # r not observed
    (got,) = [dict(zip(tables.schema("answer"), r)) for r in routing.answer(pl, {"dsmc_steady": t}).rows]
    assert got["cos2"] == 0.3284 and math.isnan(got["r"]) and math.isnan(got["r_error"])


def test_quick_reprices_the_simulated_points(fake_atlas, fixed_cost):
    full = plan.make(_scene([DSMC_POINT], cos2_error=1e-5), cost=fixed_cost)
    fast = plan.quick(full, cost=fixed_cost)
    (a,), (b,) = full.routes, fast.routes
    assert full.simulations()[0].particles > fast.simulations()[0].particles
    assert b.predicted_seconds < a.predicted_seconds
    assert dict(b.predicted_error)["cos2"] > dict(a.predicted_error)["cos2"]


# The real atlas (roughgas/data/atlas.json): the points of issue 20's "done when", each chosen with
# a margin of 2 or more between the route's bound and the target (reports/atlas.md has the maps).
LINEAR_AT_1E3 = (0.5, 0.4, 0.4)  # linear: bound ~4e-4
SONINE3_AT_1E3 = (0.5, -0.7, 0.4)  # linear, exact ~4e-3, sonine1, sonine2 ~2.6e-3, sonine3 ~3e-4
OUTSIDE_EPS_N = (0.3, 0.4, 0.4)  # eps_n < 0.5


@pytest.fixture
def real_atlas(monkeypatch):
    """The packaged atlas, or the data file $ROUGHGAS_TEST_ATLAS names (e.g. one of a partial run)."""
    data = Path(os.environ.get("ROUGHGAS_TEST_ATLAS", atlas.DATA))
    if not data.is_file():
        pytest.skip(f"no atlas data file {data} (python -m verification atlas writes it)")
    monkeypatch.setattr(atlas, "DATA", data)
    return atlas


def _bound(route, point):
    me = atlas.model_error(route, *point)
    return float(me.cos2 + routing.COVERAGE * me.cos2_err)


def test_with_the_real_atlas_a_scene_plans_linear_sonine_and_dsmc_outside(real_atlas, fixed_cost):
    sc = scene.parse(
        {
            "gas": {"eps_n": [0.3, 0.5], "eps_t": [-0.7, 0.4], "q": 0.4},
            "observe": {"steady": ["cos2", "r"]},
            "accuracy": {"cos2_error": 1e-3},
        }
    )
    pl = plan.make(sc, cost=fixed_cost)
    picks = _picks(pl)
    assert picks[LINEAR_AT_1E3].route == "linear" and _bound("linear", LINEAR_AT_1E3) <= 0.5e-3
    assert picks[SONINE3_AT_1E3].route == "sonine3"
    assert min(_bound(r, SONINE3_AT_1E3) for r in ("linear", "exact", "sonine1", "sonine2")) >= 2e-3
    assert _bound("sonine3", SONINE3_AT_1E3) <= 0.5e-3
    assert picks[OUTSIDE_EPS_N].route == "dsmc" and "outside" in picks[OUTSIDE_EPS_N].note
    assert {s.point for s in pl.simulations()} == {(0.3, -0.7, 0.4), OUTSIDE_EPS_N}
    assert any("outside the atlas's box" in w for w in pl.warnings)


def test_with_the_real_atlas_a_target_below_its_own_error_simulates(real_atlas, fixed_cost):
    """At 1e-5 no route, not even the atlas (its own error ~3e-5 to 1e-4), meets the target."""
    (pk,) = plan.make(_scene([SONINE3_AT_1E3], cos2_error=1e-5), cost=fixed_cost).routes
    assert pk.route == "dsmc" and "no theory route" in pk.note
    assert min(_bound(r, SONINE3_AT_1E3) for r in routing.ROUTES) > 2e-5
    assert dict(pk.predicted_error)["cos2"] <= 1e-5
