"""The engine protocol and the bugs it fixed: a third simulator is one folder (tests/toy/), each
simulator is planned and priced by its own model, per-step choices are reported per step,
targets are validated up front, stored steps carry a schema, and the CLI refuses bad options."""

import json
import os
import subprocess
import sys
from dataclasses import asdict, replace
from pathlib import Path

import pytest

from roughgas.scenes import calibration, cli, cost, execute, plan, runner, scene, tables
from roughgas.sim import registry

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from toy import engine as toy  # noqa: E402

TOY = {
    "title": "toy",
    "gas": {"eps_n": 0.9, "eps_t": [0.0, 0.5], "q": 0.4},
    "observe": {"steady": ["r", "cos2"]},
    "toy": {"particles": 2001, "tau": 6, "discard": 0, "spread": [1.0, 2.0], "seeds": 2},
}
# one run per point, spread and seed
TOY_RUNS = len(TOY["gas"]["eps_t"]) * len(TOY["toy"]["spread"]) * TOY["toy"]["seeds"]


@pytest.fixture
def toy_engine():
    registry.register(toy.ENGINE)
    yield toy.ENGINE
    registry.unregister("toy")


def test_a_third_simulator_plans_runs_resumes_and_prices_itself(toy_engine, tmp_path):
    sc = scene.parse(TOY)
    assert [s.engine for s in sc.sims] == ["toy"] and sc.section("toy").get("spread") == (1.0, 2.0)
    model = cost.load(engines=["toy"])  # calibrates the toy on this machine
    steps = plan.make(sc, cost=model).simulations()
    assert len(steps) == TOY_RUNS and {s.kind for s in steps} == {"toy"}
    assert all(
        s.predicted_seconds == pytest.approx(model.step_seconds(s, first=s is steps[0])) for s in steps
    )
    toy_engine.runs.clear()
    res = runner.run(sc, tmp_path, progress=False, plan=plan.make(sc, cost=model))
    table = res["tables"]["toy_steady"]
    rows = [dict(zip(table["columns"], r)) for r in table["rows"]]
    assert len(rows) == TOY_RUNS and len(toy_engine.runs) == TOY_RUNS
    for row in rows:
        assert abs(row["cos2"] - 1 / 3) < 5 * row["cos2_err"] + 1e-12  # free particles: no correlation
        assert abs(row["r"] - row["spread"]) < 5 * row["r_err"]
    toy_engine.runs.clear()
    again = runner.run(sc, tmp_path, progress=False, plan=plan.make(sc, cost=model))  # resumes
    assert toy_engine.runs == [] and again["tables"] == res["tables"]
    with pytest.raises(scene.SceneError, match=r"toy\.spread"):
        scene.parse({**TOY, "toy": {"spread": -1}})


def test_the_toy_section_is_read_from_toml_by_the_cli(tmp_path):
    """$ROUGHGAS_ENGINES names a simulator outside the package: the CLI plans its section."""
    path = tmp_path / "toy.toml"
    path.write_text(
        '[gas]\neps_n = 0.9\neps_t = 0.5\nq = 0.4\n[observe]\nsteady = ["cos2"]\n[toy]\ntau = 3\n'
    )
    env = {**os.environ, "ROUGHGAS_ENGINES": "toy.engine", "PYTHONPATH": str(ROOT / "tests")}
    out = subprocess.run(
        [sys.executable, "-m", "roughgas", "plan", str(path), "--json"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    kinds = [s["kind"] for s in json.loads(out.stdout)["steps"]]
    assert kinds == ["theory", "toy"]


def test_quick_caps_and_prices_each_simulator_by_its_own_model(fixed_cost):
    """The MD step is capped at the MD's quick size and priced with the MD model (it used to be
    taken for a DSMC step: N = 2e5 at 66.7 s became N = 1e5 at 0.17 s)."""
    data = {
        "gas": {"eps_n": 0.9, "eps_t": 0.0, "q": 0.4},
        "observe": {"steady": ["cos2"]},
        "dsmc": {"particles": 400_000, "tau": 50},
        "md": {"particles": 200_000, "tau": 50},
    }
    full = plan.make(scene.parse(data), cost=fixed_cost)
    fast = plan.quick(full, cost=fixed_cost)
    for s in fast.simulations():
        eng = registry.get(s.engine)
        assert s.particles == eng.quick_particles
        assert s.predicted_seconds == pytest.approx(fixed_cost.step_seconds(s, first=s.kernel_seconds > 0))
    md_full = next(s for s in full.simulations() if s.engine == "md")
    as_dsmc = registry.get("dsmc").seconds(fixed_cost.engines["dsmc"].params, md_full)
    assert md_full.predicted_seconds > 3 * as_dsmc  # an MD step costs what the MD model says


def test_the_chosen_n_window_and_discard_are_per_step(fixed_cost):
    data = {
        "gas": {"eps_n": 0.9, "eps_t": [-0.5, 0.0, 0.5], "q": 0.4},
        "observe": {"steady": ["cos2"]},
        "dsmc": {},
        "accuracy": {"cos2_stderr": 1e-4},
    }
    pl = plan.make(scene.parse(data), cost=fixed_cost)
    rows = [s for s in pl.public()["steps"] if s["kind"] == "dsmc"]
    assert len({r["particles"] for r in rows}) == len(data["gas"]["eps_t"])  # each point its own N
    for r in rows:
        assert r["target"] == {"cos2": 1e-4} and r["window"] == pytest.approx(r["tau"] - r["discard"])
    assert "chosen" not in pl.public()


@pytest.mark.parametrize("target", ["cos2_stderr", "r_stderr"])
def test_a_target_on_a_quantity_not_observed_is_refused_at_validation(target):
    data = {
        "gas": {"eps_n": 0.9, "eps_t": 0.0, "q": 0.4},
        "observe": {"series": {"tau": [1, 2]}},
        "dsmc": {},
        "accuracy": {target: 1e-3},
    }
    with pytest.raises(scene.SceneError, match=rf"accuracy\.{target}.*observe\.steady"):
        scene.parse(data)


def test_a_stored_step_of_another_schema_is_rerun_and_says_why(monkeypatch, tmp_path, capsys):
    data = {
        "gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4},
        "observe": {"steady": ["r"]},
        "dsmc": {"particles": 2001, "tau": 12, "discard": 2},
    }
    sc = scene.parse(data)
    runner.run(sc, tmp_path, progress=False)
    step_type = registry.get("dsmc").step_type
    monkeypatch.setattr(step_type, "SCHEMA", step_type.SCHEMA + 1)
    res = runner.run(sc, tmp_path, progress=False)
    assert not any(t["reused"] for t in res["timings"] if t["kind"] == "dsmc")
    assert "step schema" in capsys.readouterr().err


def test_step_keys_name_the_step_not_its_fields(fixed_cost):
    """A key is a hash of engine, point, variant and seed: adding a non-input field keeps it."""
    data = {"gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4}, "observe": {"steady": ["r"]}, "dsmc": {}}
    (s,) = plan.make(scene.parse(data), cost=fixed_cost).simulations()
    assert s.key == replace(s, particles=7, predicted_seconds=1.0).key
    assert s.key != replace(s, seed=1).key and "particles" in s.inputs()


def _cli(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "roughgas", *args], cwd=ROOT, capture_output=True, text=True, **kw
    )


@pytest.mark.parametrize("option", ["--workers", "--threads"])
def test_workers_below_one_exit_2(option):
    out = _cli("plan", "scenes/fig01-coefficients.toml", option, "0")
    assert out.returncode == 2 and option in out.stderr and "Traceback" not in out.stderr


def _cache(model, folder):
    """Write a model's parts where cost.load finds them (a fixed, not a measured, calibration)."""
    proc = {"startup": model.startup, "output": model.output, "baseline": model.baseline, "busy": False}
    calibration.store(folder / f"cost-process-{cost.machine_key('process')}.json", proc)
    for name, ec in model.engines.items():
        calibration.store(folder / f"cost-{name}-{cost.machine_key(name)}.json", asdict(ec))


def test_simulation_commands_predict_and_refuse_above_max_seconds(fixed_cost, tmp_path, monkeypatch):
    """With a cached calibration, `dsmc` and `md` say their predicted time and refuse a run over
    --max-seconds before it starts; without one they say how to make it."""
    common = ["--eps-n", "0.9", "--eps-t", "0.5", "--json"]
    env = {**os.environ, "ROUGHGAS_CACHE": str(tmp_path)}
    out = _cli("dsmc", *common, "--particles", "3001", "--tau", "2", "--max-seconds", "60", env=env)
    assert out.returncode == 2 and "roughgas calibrate" in out.stderr
    monkeypatch.setenv("ROUGHGAS_CACHE", str(tmp_path))
    _cache(fixed_cost, tmp_path)
    out = _cli("dsmc", *common, "--particles", "1000000", "--tau", "1e9", "--max-seconds", "60", env=env)
    assert out.returncode == 2 and "--max-seconds" in out.stderr and "predicted" in out.stderr
    out = _cli("dsmc", *common, "--particles", "3001", "--tau", "2", env=env)
    assert out.returncode == 0 and "predicted:" in out.stderr
    out = _cli("md", *common, "--particles", "2000000", "--tau", "1e6", "--max-seconds", "10", env=env)
    assert out.returncode == 2 and "--max-seconds" in out.stderr


def test_planning_happens_once_in_the_runner(monkeypatch, tmp_path):
    calls = []
    real = plan.make
    monkeypatch.setattr(plan, "make", lambda *a, **k: calls.append(1) or real(*a, **k))
    args = cli.argparse.Namespace(
        command="run",
        scene=str(ROOT / "scenes/fig06-tau_rel.toml"),
        quick=False,
        workers=None,
        dask=None,
        threads=None,
        out=str(tmp_path),
        fresh=False,
        format=("png",),
    )
    assert cli.run(args) == 0 and len(calls) == 1


def test_the_cost_model_rescales_when_the_machine_changed(fixed_cost):
    """A baseline 1.5x slower than at calibration scales every prediction by 1.5 and says so;
    within RESCALE_ABOVE nothing changes."""
    cal = replace(
        fixed_cost,
        baseline=0.02,
        engines={k: replace(v, baseline=0.02) for k, v in fixed_cost.engines.items()},
    )
    data = {"gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4}, "observe": {"steady": ["r"]}, "dsmc": {}}
    steady = cost._with_notes(replace(cal, now=0.021, now_threaded=0.021))
    (same,) = plan.make(scene.parse(data), cost=steady).simulations()
    slow_model = cost._with_notes(replace(cal, now=0.03, now_threaded=0.03))
    (slow,) = plan.make(scene.parse(data), cost=slow_model).simulations()
    assert slow.predicted_seconds == pytest.approx(1.5 * same.predicted_seconds)
    assert any("1.50x" in n for n in slow_model.notes) and not steady.notes


def test_threaded_steps_follow_the_threaded_baseline(fixed_cost):
    """Another process on a core slows the DSMC's parallel kernels but not a serial workload:
    a threaded baseline 2x slower scales the DSMC's steps (not its kernel load, the process or
    the serial MD) by 2, and the note names the threaded baseline."""
    cal = replace(
        fixed_cost,
        baseline=0.02,
        engines={k: replace(v, baseline=0.02) for k, v in fixed_cost.engines.items()},
    )
    steady = cost._with_notes(replace(cal, now=0.02, now_threaded=0.02))
    busy = cost._with_notes(replace(cal, now=0.02, now_threaded=0.04))
    data = {"gas": {"eps_n": 0.9, "eps_t": 0.5, "q": 0.4}, "observe": {"steady": ["r"]}, "dsmc": {}, "md": {}}
    a = {s.engine: s for s in plan.make(scene.parse(data), cost=steady).simulations()}
    b = {s.engine: s for s in plan.make(scene.parse(data), cost=busy).simulations()}
    assert b["md"].predicted_seconds == pytest.approx(a["md"].predicted_seconds)
    k = a["dsmc"].kernel_seconds
    assert k > 0 and b["dsmc"].kernel_seconds == pytest.approx(k)
    assert b["dsmc"].predicted_seconds - k == pytest.approx(2 * (a["dsmc"].predicted_seconds - k))
    assert busy.process_seconds() == pytest.approx(steady.process_seconds())
    assert [n for n in busy.notes if "threaded baseline 2.00x" in n and "dsmc" in n]
    assert not any("md costs" in n for n in busy.notes) and not steady.notes
    assert not any("upper bounds" in n for n in busy.notes)
    overloaded = cost._with_notes(replace(cal, now=0.02, now_threaded=0.02 * (cost.OVERLOADED + 1)))
    assert any("dsmc steps" in n and "upper bounds" in n for n in overloaded.notes)


def test_the_threaded_baseline_restores_the_threads():
    """threaded_seconds runs on the threads asked for and leaves the process's setting as it was."""
    from roughgas.scenes.baseline import threaded_seconds
    from roughgas.sim.threads import get_threads

    before = get_threads()
    assert threaded_seconds(threads=1, repeats=1) > 0 and get_threads() == before


def test_the_planner_can_choose_a_theory_route_per_point(tmp_path):
    """route_steps: each method answers only its own points, still one vectorised call each."""
    a, b = (0.9, -0.5, 0.4), (0.9, 0.9, 0.4)
    steps = plan.route_steps({"linear": [a], "sonine3": [b], "exact": []})
    assert [(s.method, s.points) for s in steps] == [("linear", (a,)), ("sonine3", (b,))]
    cols = tables.schema("steady")
    rows = [dict(zip(cols, r)) for s in steps for r in execute.execute(s)["steady"]]
    assert [(r["eps_t"], r["method"]) for r in rows] == [(-0.5, "linear"), (0.9, "sonine3")]
