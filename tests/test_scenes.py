"""Scenes: validation errors name the key, plans hold only what a scene calls for, runs write
results.json, CSV tables and a PNG."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from roughgas.scenes import budget, cost, plan, runner, scene, tables
from roughgas.sim import registry

ROOT = Path(__file__).resolve().parent.parent
FIGS = sorted((ROOT / "scenes").glob("fig*.toml"))


@pytest.fixture
def FIXED(fixed_cost):  # noqa: N802 - reads as the constant it is
    return fixed_cost


def test_every_figure_has_a_scene():
    paper = [f"fig{i:02d}" for i in range(1, 11)]  # fig11 on: beyond the paper
    assert [p.name[:5] for p in FIGS][:10] == paper


@pytest.mark.parametrize("path", FIGS, ids=[p.stem for p in FIGS])
def test_every_scene_plans(path, FIXED):
    assert plan.make(scene.load(path), cost=FIXED).steps


@pytest.mark.parametrize("num", [1, 4, 5, 6, 9])
def test_theory_only_figures_plan_no_dsmc(num):
    (path,) = [p for p in FIGS if p.name.startswith(f"fig{num:02d}")]
    kinds = {s.kind for s in plan.make(scene.load(path)).steps}
    assert "dsmc" not in kinds and kinds <= {"theory", "ode"}


def test_plan_is_minimal(FIXED):
    base = {"gas": {"eps_n": 0.9, "eps_t": [0.0, 0.5], "q": 0.4}, "observe": {"steady": ["cos2"]}}
    steps = plan.make(scene.parse(base)).steps
    (theory,) = steps
    assert theory.kind == "theory" and len(theory.points) == len(base["gas"]["eps_t"])  # one vectorised call
    with_dsmc = {**base, "dsmc": {"eps_t": 0.5, "particles": 1000, "tau": 2}}
    steps = plan.make(scene.parse(with_dsmc), cost=FIXED).steps
    assert [s.kind for s in steps] == ["theory", "dsmc"]  # steady only: no series, no histograms
    assert steps[1].series == () and not steps[1].histogram and steps[1].observe == ("cos2",)
    hist = {**with_dsmc, "observe": {"histograms": True}}
    (only,) = plan.make(scene.parse(hist), cost=FIXED).steps
    assert only.kind == "dsmc" and only.histogram and only.observe == ()


def test_seeds_are_independent_steps_with_stable_keys(FIXED):
    data = {
        "gas": {"eps_n": 0.9, "eps_t": [0.0, 0.5], "q": 0.4},
        "observe": {"steady": ["r"]},
        "dsmc": {"particles": 1000, "tau": 30, "seeds": 3},
    }
    steps = [s for s in plan.make(scene.parse(data), cost=FIXED).steps if s.kind == "dsmc"]
    runs = len(data["gas"]["eps_t"]) * data["dsmc"]["seeds"]  # grid points times seeds
    assert len(steps) == runs and len({s.key for s in steps}) == runs
    again = [s for s in plan.make(scene.parse(data), cost=FIXED).steps if s.kind == "dsmc"]
    assert [s.key for s in steps] == [s.key for s in again]
    assert len({s.random_seed for s in steps}) == runs


def test_quick_is_a_transform_of_the_plan(FIXED):
    data = {
        "gas": {"eps_n": 0.9, "eps_t": 0.0, "q": 0.4},
        "observe": {"steady": ["cos2"]},
        "dsmc": {"particles": 400_000, "tau": 100},
        "accuracy": {"cos2_stderr": 1e-5},
    }
    sc = scene.parse(data)
    full = plan.make(sc, cost=FIXED)
    fast = plan.quick(full, cost=FIXED)
    (big,), (small,) = ([s for s in p.steps if s.kind == "dsmc"] for p in (full, fast))
    cap = registry.get("dsmc").quick_particles
    assert big.particles > cap and small.particles == cap
    assert small.budget[0].stderr > big.budget[0].stderr and small.predicted_seconds < big.predicted_seconds
    assert any(w.startswith("quick:") for w in fast.warnings) and not full.warnings
    assert plan.make(sc, cost=FIXED) == full  # planning changed nothing it was given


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
tau = 30
[plot]
kind = "lines"
"""
    path = tmp_path / "mine.toml"
    path.write_text(text)
    res = runner.run(scene.load(path), tmp_path / "out", progress=False)
    assert set(res["tables"]) == {"steady", "dsmc_steady"}
    assert "wall_s" not in (tmp_path / "out" / "results.json").read_text()  # no machine-dependent bytes
    saved = json.loads((tmp_path / "out" / "results.json").read_text())
    assert saved["plan"]["steps"][0]["kind"] == "theory"
    dsmc_steady = saved["tables"]["dsmc_steady"]
    (row,) = [dict(zip(dsmc_steady["columns"], r)) for r in dsmc_steady["rows"]]  # one point, one seed
    assert row["discard"] >= 10 and row["r_bias"] is not None and row["r_err"] > 0
    assert (tmp_path / "out" / "steady.csv").is_file() and (tmp_path / "out" / "mine.png").is_file()
    assert not list((tmp_path / "out").glob(".*.tmp"))  # atomic writes leave no temporaries


def test_unwritable_out_exits_2_before_running(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    out = subprocess.run(
        [sys.executable, "-m", "roughgas", "run", str(FIGS[0]), "--out", str(blocker / "sub")],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2 and "--out" in out.stderr and "Traceback" not in out.stderr, out.stderr


def test_cli_plan_json_and_typo_exit_code(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "roughgas", "plan", str(FIGS[1]), "--json"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    pl = json.loads(out.stdout)
    assert all({"kind", "what", "predicted_seconds"} <= set(s) for s in pl["steps"])
    assert pl["startup_seconds"] > 0 and pl["predicted_seconds"] > pl["startup_seconds"]
    bad = tmp_path / "bad.toml"
    bad.write_text('[gas]\neps_n = 0.9\neps_t = 0.5\nq = 0.4\n[observe]\nstedy = ["r"]\n')
    out = subprocess.run(
        [sys.executable, "-m", "roughgas", "plan", str(bad)], cwd=ROOT, capture_output=True, text=True
    )
    assert out.returncode == 2 and "observe.stedy" in out.stderr


ACC = {
    "gas": {"eps_n": 0.9, "eps_t": 0.0, "q": 0.4},
    "observe": {"steady": ["cos2"]},
    "dsmc": {},
}


def test_accuracy_target_chooses_n_window_and_discard(FIXED):
    sc = scene.parse({**ACC, "accuracy": {"cos2_stderr": 1e-4}})
    pl = plan.make(sc, cost=FIXED)
    (st,) = [s for s in pl.steps if s.kind == "dsmc"]
    (b,) = st.budget
    assert b.stderr <= 1e-4 * 1.0001 and b.bias <= budget.BIAS_SHARE * 1e-4 and b.reliable
    assert dict(st.target) == {"cos2": 1e-4} and st.public()["window"] == pytest.approx(st.tau - st.discard)


def test_slow_transient_gets_a_long_enough_discard(FIXED):
    """The issue's case: (0.7, 0.5, 2/5) from r0 = "steady" relaxes slowly.  Averaging over
    [0, 20] left r 17 sigma off; the planner's discard keeps the bias below a quarter of the target,
    and an explicit short discard is warned about."""
    data = {
        "gas": {"eps_n": 0.7, "eps_t": 0.5, "q": 0.4},
        "initial": {"r0": "steady"},
        "observe": {"steady": ["cos2", "r"]},
        "dsmc": {},
        "accuracy": {"cos2_stderr": 2.5e-4},
    }
    (st,) = [s for s in plan.make(scene.parse(data), cost=FIXED).steps if s.kind == "dsmc"]
    assert st.discard > 20
    for b in st.budget:
        limit = 2.5e-4 if b.quantity == "cos2" else b.stderr
        assert b.bias <= budget.BIAS_SHARE * limit * 1.0001, b
    short = {**data, "dsmc": {"particles": 100_000, "tau": 20, "discard": 0}, "accuracy": {}}
    pl = plan.make(scene.parse(short), cost=FIXED)
    assert any("transient bias" in w and " in r" in w for w in pl.warnings), pl.warnings


def test_unreachable_target_is_refused_before_running(tmp_path, FIXED):
    with pytest.raises(plan.PlanError, match="max_seconds"):
        plan.make(scene.parse({**ACC, "accuracy": {"cos2_stderr": 1e-7, "max_seconds": 10}}), cost=FIXED)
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


@pytest.mark.parametrize(
    "plot,observe,key",
    [
        ({"kind": "series"}, {"steady": ["cos2"]}, "plot.kind"),
        ({"kind": "map"}, {"steady": ["cos2"]}, "plot.kind"),
        ({"kind": "lines", "y": "r"}, {"steady": ["cos2"]}, "plot.y"),
        ({"kind": "coefficients"}, {"steady": ["cos2"]}, "plot.kind"),
    ],
)
def test_plot_kind_must_fit_the_scene(plot, observe, key):
    with pytest.raises(scene.SceneError, match=key.replace(".", r"\.")):
        scene.parse({"gas": ACC["gas"], "observe": observe, "plot": plot})


def test_md_runs_only_when_asked_for(tmp_path, FIXED):
    base = {"gas": {"eps_n": 0.9, "eps_t": 0.0, "q": 0.4}, "observe": {"steady": ["cos2", "r"]}}
    assert "md" not in {s.kind for s in plan.make(scene.parse(base), cost=FIXED).steps}
    spatial = {**base, "observe": {**base["observe"], "spatial": ["g_contact", "chaos"]}}
    steps = [s for s in plan.make(scene.parse(spatial), cost=FIXED).steps if s.kind == "md"]
    assert len(steps) == 1 and steps[0].packing == 0.0146 and steps[0].spatial == ("g_contact", "chaos")
    small = {**spatial, "md": {"particles": 601, "packing": [0.05, 0.1], "tau": 6, "discard": 2}}
    res = runner.run(scene.parse(small), tmp_path, progress=False)
    md = tables.columns(res, "md_steady")
    assert list(md["packing"]) == small["md"]["packing"]
    assert all(md["g_contact"] > 1.0) and all(md["chaos_gn"] > 0)
    with pytest.raises(scene.SceneError, match="md.packing"):
        scene.parse({**small, "md": {"packing": 0.7}})


def test_busy_machine_detector_counts_others_not_ourselves():
    """Readings (machine busy CPU s, our CPU s): our own work never counts, others' does."""
    cores = __import__("os").cpu_count() or 1
    ours_only = cost.others_busy((100.0, 10.0), 1.0, share=0.2, after=(101.0, 11.0))
    others = cost.others_busy((100.0, 10.0), 1.0, share=0.2, after=(100.0 + 0.5 * cores, 10.0))
    assert not ours_only and others


@pytest.mark.skipif(cost.cpu_seconds() is None, reason="needs /proc/stat")
def test_busy_machine_detector_sees_a_spinning_process():
    """A spinning child is seen as busy (a machine loaded by others only makes it busier)."""
    import subprocess
    import sys
    import time

    spinner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.3)
        before, t0 = cost.cpu_seconds(), time.perf_counter()
        time.sleep(0.8)
        core = 1.0 / (__import__("os").cpu_count() or 1)
        assert cost.others_busy(before, time.perf_counter() - t0, share=0.5 * core)
    finally:
        spinner.kill()
        spinner.wait()
