"""Scenes: validation errors name the key, plans hold only what a scene calls for, runs write
results.json, CSV tables and a PNG."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from roughgas import plan, runner, scene

ROOT = Path(__file__).resolve().parent.parent
FIGS = sorted((ROOT / "scenes").glob("fig*.toml"))


def test_every_figure_has_a_scene():
    assert [p.name[:5] for p in FIGS] == [f"fig{i:02d}" for i in range(1, 11)]
    for p in FIGS:
        assert plan.make(scene.load(p))["steps"]


@pytest.mark.parametrize("num", [1, 4, 5, 6, 9])
def test_theory_only_figures_plan_no_dsmc(num):
    (path,) = [p for p in FIGS if p.name.startswith(f"fig{num:02d}")]
    kinds = {s["kind"] for s in plan.make(scene.load(path))["steps"]}
    assert "dsmc" not in kinds and kinds <= {"theory", "ode"}


def test_plan_is_minimal():
    base = {"gas": {"eps_n": 0.9, "eps_t": [0.0, 0.5], "q": 0.4}, "observe": {"steady": ["cos2"]}}
    steps = plan.make(scene.parse(base))["steps"]
    assert [s["kind"] for s in steps] == ["theory"] and steps[0]["points"] == 2  # one vectorised call
    with_dsmc = {**base, "dsmc": {"eps_t": 0.5, "particles": 1000, "tau": 2}}
    kinds = [s["kind"] for s in plan.make(scene.parse(with_dsmc))["steps"]]
    assert kinds == ["theory", "dsmc"]  # steady only: no series, no histograms
    hist = {**with_dsmc, "observe": {"histograms": True}}
    assert [s["kind"] for s in plan.make(scene.parse(hist))["steps"]] == ["dsmc", "histogram"]


@pytest.mark.parametrize(
    "data,key",
    [
        ({"gass": {}}, "gass"),
        ({"gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4}, "observe": {"stedy": ["cos2"]}}, "observe.stedy"),
        ({"gas": {"eps_n": 1.9, "eps_t": 0.5, "q": 0.4}, "observe": {"steady": ["cos2"]}}, "gas.eps_n"),
        ({"gas": {"eps_n": 0.9, "eps_t": 0.5}, "observe": {"steady": ["cos2"]}}, "gas.q"),
        ({"gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4}, "observe": {"steady": ["cos3"]}}, "observe.steady"),
        (
            {"gas": {"eps_n": 0.9, "eps_t": {"from": 0, "to": 1}, "q": 0.4}, "observe": {"steady": ["r"]}},
            "gas.eps_t",
        ),
        (
            {"gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4}, "observe": {"histograms": True}},
            "observe.histograms",
        ),
        (
            {
                "gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4},
                "observe": {"steady": ["r"]},
                "dsmc": {"tau": 5, "discard": 9},
            },
            "dsmc.discard",
        ),
        (
            {
                "gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4},
                "observe": {"steady": ["r"]},
                "theory": {"methods": ["newton"]},
            },
            "theory.methods",
        ),
    ],
)
def test_typos_get_clear_errors(data, key):
    with pytest.raises(scene.SceneError, match=key.replace(".", r"\.")):
        scene.parse(data)


def test_user_scene_runs(tmp_path):
    text = """
title = "user scene"
[gas]
eps_n = 0.9
eps_t = [0.0, 0.5]
q = 0.4
[initial]
r0 = "steady"
[observe]
steady = ["cos2", "r"]
[theory]
methods = ["linear", "exact"]
[dsmc]
eps_t = 0.0
particles = 20000
tau = 6
discard = 2
[plot]
kind = "lines"
"""
    path = tmp_path / "mine.toml"
    path.write_text(text)
    res = runner.run(scene.load(path), tmp_path / "out", progress=False)
    assert set(res["tables"]) == {"steady", "dsmc_steady"}
    saved = json.loads((tmp_path / "out" / "results.json").read_text())
    assert saved["plan"]["steps"][0]["kind"] == "theory"
    assert (tmp_path / "out" / "steady.csv").is_file() and (tmp_path / "out" / "mine.png").is_file()


def test_cli_plan_json_and_typo_exit_code(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "roughgas", "plan", str(FIGS[1]), "--json"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    pl = json.loads(out.stdout)
    assert all({"kind", "what", "predicted_seconds"} <= set(s) for s in pl["steps"])
    bad = tmp_path / "bad.toml"
    bad.write_text('[gas]\neps_n = 0.9\neps_t = 0.5\nq = 0.4\n[observe]\nstedy = ["r"]\n')
    out = subprocess.run(
        [sys.executable, "-m", "roughgas", "plan", str(bad)], cwd=ROOT, capture_output=True, text=True
    )
    assert out.returncode == 2 and "observe.stedy" in out.stderr


ACC = {
    "gas": {"eps_n": 0.9, "eps_t": 0.0, "q": 0.4},
    "observe": {"steady": ["cos2"]},
    "dsmc": {"discard": 10},
}


def test_accuracy_target_chooses_n_and_window():
    sc = scene.parse({**ACC, "accuracy": {"cos2_stderr": 1e-4}})
    pl = plan.make(sc)
    ch = pl["chosen"]
    # the cost model's own promise: c / sqrt(N tau_avg) meets the target
    assert plan.STDERR_C["cos2"] / (ch["particles"] * ch["tau_avg"]) ** 0.5 <= 1e-4 * 1.0001
    dsmc_step = [s for s in pl["steps"] if s["kind"] == "dsmc"][0]
    assert dsmc_step["particles"] == ch["particles"] and dsmc_step["predicted_seconds"] > 0


def test_unreachable_target_is_refused_before_running(tmp_path):
    with pytest.raises(plan.PlanError, match="max_seconds"):
        plan.make(scene.parse({**ACC, "accuracy": {"cos2_stderr": 1e-7, "max_seconds": 10}}))
    path = tmp_path / "hard.toml"
    path.write_text(
        '[gas]\neps_n = 0.9\neps_t = 0.0\nq = 0.4\n[observe]\nsteady = ["cos2"]\n[dsmc]\n'
        "discard = 10\n[accuracy]\ncos2_stderr = 1e-7\nmax_seconds = 10\n"
    )
    out = subprocess.run(
        [sys.executable, "-m", "roughgas", "plan", str(path), "--json"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2 and "max_seconds" in out.stderr


def test_accuracy_needs_dsmc():
    with pytest.raises(scene.SceneError, match="accuracy.cos2_stderr"):
        scene.parse({"gas": ACC["gas"], "observe": ACC["observe"], "accuracy": {"cos2_stderr": 1e-4}})
