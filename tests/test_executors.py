"""Simulation steps on any executor: serial, a process pool and a real Dask LocalCluster give the
same tables; finished steps are stored and reused; a killed run resumes without redoing them; a
failed step is reported, never dropped.

Every run here is planned with the fixed cost model of conftest.py (`plan_of`): the tables and the
step keys do not depend on the cost model, and on a busy machine an implicit calibration is not
cached, so planning with this machine's model would calibrate again (~40 s) at every run."""

import json
import os
import pickle
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from roughgas.scenes import cost, executors, plan, runner, scene
from roughgas.sim import registry

ROOT = Path(__file__).resolve().parent.parent
SCENE = {
    "title": "executor test",
    "gas": {"eps_n": [0.7, 0.9], "eps_t": [-0.5, 0.0], "q": 0.4},
    "initial": {"r0": "steady"},
    "observe": {"steady": ["cos2", "r"]},
    "dsmc": {"particles": 3001, "tau": 40, "discard": 10},
}
POINTS = len(SCENE["gas"]["eps_n"]) * len(SCENE["gas"]["eps_t"])  # one DSMC step each


def _tables(out):
    return json.loads((Path(out) / "results.json").read_text())["tables"]


@pytest.fixture(scope="module")
def plan_of(fixed_cost):
    """The plan of a scene, priced by the fixed cost model: no calibration of this machine."""
    return lambda sc: runner.make_plan(sc, cost=fixed_cost)


@pytest.fixture(scope="module")
def serial(tmp_path_factory, plan_of):
    out = tmp_path_factory.mktemp("serial")
    sc = scene.parse(SCENE)
    runner.run(sc, out, progress=False, plan=plan_of(sc))
    return out


def test_process_pool_gives_identical_tables(serial, tmp_path, plan_of):
    pool = executors.process_pool(2, threads=1)
    sc = scene.parse(SCENE)
    try:
        runner.run(sc, tmp_path, progress=False, plan=plan_of(sc), executor=pool, threads=1)
    finally:
        pool.shutdown()
    assert _tables(tmp_path) == _tables(serial)


def test_dask_local_cluster_gives_identical_tables(serial, tmp_path, plan_of):
    pytest.importorskip("dask.distributed")
    ex, close, n, threads = executors.make(workers=2, dask="local")
    sc = scene.parse(SCENE)
    try:
        assert n == 2
        runner.run(sc, tmp_path, progress=False, plan=plan_of(sc), executor=ex, threads=threads)
    finally:
        close()
    assert _tables(tmp_path) == _tables(serial)


def test_finished_steps_are_reused_and_changed_steps_rerun(serial, tmp_path, plan_of):
    sc, out = scene.parse(SCENE), tmp_path / "again"
    shutil.copytree(serial, out)
    res = runner.run(sc, out, progress=False, plan=plan_of(sc))  # everything stored: nothing runs again
    assert all(t["reused"] for t in res["timings"] if t["kind"] == "dsmc")
    assert _tables(out) == _tables(serial)
    changed = scene.parse({**SCENE, "dsmc": {**SCENE["dsmc"], "eps_t": [-0.5, 0.3]}})
    res = runner.run(changed, out, progress=False, plan=plan_of(changed))
    reused = [t["reused"] for t in res["timings"] if t["kind"] == "dsmc"]
    per_eps_t = len(SCENE["gas"]["eps_n"])
    assert sorted(reused) == [False] * per_eps_t + [True] * per_eps_t  # eps_t = 0.3 is new at every eps_n
    fresh = runner.run(sc, out, progress=False, plan=plan_of(sc), fresh=True)
    assert not any(t["reused"] for t in fresh["timings"])


KILL_SCENE = {**SCENE, "dsmc": {**SCENE["dsmc"], "tau": 1500}}  # four steps of about 0.5 s
EXECUTOR_CODE = {
    "serial": "ex, threads = None, None",
    "pool": "ex, threads = executors.process_pool(2, 1), 1",
    "dask": "ex, _, _, threads = executors.make(workers=2, dask='local')",
}


@pytest.fixture(scope="module")
def kill_serial(tmp_path_factory, plan_of):
    out = tmp_path_factory.mktemp("kill-serial")
    sc = scene.parse(KILL_SCENE)
    runner.run(sc, out, progress=False, plan=plan_of(sc))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("mode", sorted(EXECUTOR_CODE))
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL], ids=["ctrl-c", "sigkill"])
def test_an_interrupted_run_keeps_its_finished_steps(kill_serial, tmp_path, mode, sig, plan_of):
    """Every executor, serial included, stores each step the moment it finishes: a run stopped by
    Ctrl-C or SIGKILL after its first step keeps it, and the resumed run equals a serial one."""
    if mode == "dask":
        pytest.importorskip("dask.distributed")
    sc = scene.parse(KILL_SCENE)
    plan_file = tmp_path.parent / f"{tmp_path.name}.plan.pickle"  # outside the run's folder
    plan_file.write_bytes(pickle.dumps(plan_of(sc)))
    code = (
        "import json, pickle, sys\nfrom roughgas.scenes import executors, runner, scene\n"
        f"sc = scene.parse(json.loads({json.dumps(json.dumps(KILL_SCENE))}))\n"
        f"{EXECUTOR_CODE[mode]}\n"
        "with open(sys.argv[2], 'rb') as fh:\n    pl = pickle.load(fh)\n"
        "runner.run(sc, sys.argv[1], progress=False, plan=pl, executor=ex, threads=threads)\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code, str(tmp_path), str(plan_file)],
        cwd=ROOT,
        start_new_session=True,
        stderr=subprocess.DEVNULL,
    )
    steps = tmp_path / "steps"
    deadline = time.time() + 180
    while time.time() < deadline and proc.poll() is None and len(list(steps.glob("*.json"))) < 1:
        time.sleep(0.02)
    os.killpg(proc.pid, sig)
    proc.wait(timeout=60)
    if sig == signal.SIGINT:  # let a Dask cluster's processes go
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    finished = {p.name for p in steps.glob("*.json")}
    assert len(finished) >= 1, "no step was stored before the interruption"
    assert not (tmp_path / "results.json").exists(), "the run finished before it was interrupted"
    res = runner.run(sc, tmp_path, progress=False, plan=plan_of(sc))
    reused = sum(t["reused"] for t in res["timings"])
    assert reused >= len(finished) and _tables(tmp_path) == _tables(kill_serial)


@pytest.mark.slow
def test_dask_retries_the_step_of_a_killed_worker(kill_serial, tmp_path, plan_of):
    """A worker killed while it runs a step: Dask reruns the step elsewhere, nothing is dropped, and
    the tables are those of a serial run (kill_serial's)."""
    pytest.importorskip("dask.distributed")
    import threading

    long = scene.parse(KILL_SCENE)  # steps of about 0.5 s
    client = executors.dask_client("local", 2)
    killed, done = [], []
    try:
        client.run(executors.set_threads, 1)
        ex = client.get_executor()
        pl = plan_of(long)
        job = threading.Thread(
            target=lambda: done.append(
                runner.run(long, tmp_path / "dask", progress=False, plan=pl, executor=ex, threads=1)
            )
        )
        job.start()
        deadline = time.time() + 120
        while not killed and time.time() < deadline and job.is_alive():
            busy = [w for w, tasks in client.processing().items() if tasks]
            if busy:
                pid = client.run(os.getpid, workers=[busy[0]])[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            time.sleep(0.05)
        job.join(timeout=180)
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()
    assert killed and done, "no worker was killed mid-step, or the run did not finish"
    assert _tables(tmp_path / "dask") == _tables(kill_serial)


def test_a_failed_step_is_reported_and_the_others_kept(tmp_path, monkeypatch, plan_of):
    sc = scene.parse(SCENE)
    first = next(s for s in plan_of(sc).steps if s.kind == "dsmc")
    eng = registry.get("dsmc")
    real = eng.execute

    def flaky(step):
        if step.key == first.key:
            raise RuntimeError("worker lost")
        return real(step)

    monkeypatch.setattr(eng, "execute", flaky)
    with pytest.raises(runner.RunError, match=f"(?s)1 of {POINTS} simulation steps failed.*worker lost"):
        runner.run(sc, tmp_path, progress=False, plan=plan_of(sc))
    assert len(list((tmp_path / "steps").glob("*.json"))) == POINTS - 1


def test_plan_predicts_wall_time_for_workers():
    five = {"run": 5.0, "particle": 0.0, "sweep": 0.0, "particle_sweep": 0.0, "collision": 0.0}
    slow = cost.CostModel(1.0, 0.0, 0.0, {"dsmc": cost.EngineCost("dsmc", five, kernel=0.0, baseline=0.0)})
    pl = plan.make(scene.parse(SCENE), cost=slow)  # four 5 s steps: two workers pay off
    one, two = plan.schedule(pl, 1), plan.schedule(pl, 2)
    assert one["wall"] == pytest.approx(21.0, abs=0.1) and two["wall"] == pytest.approx(12.0, abs=0.1)
    assert two["critical_path"] == pytest.approx(6.0, abs=0.1) and one["total"] == pytest.approx(
        21.0, abs=0.1
    )
    done = {s.key for s in pl.steps if s.kind == "dsmc"}
    assert plan.schedule(pl, 2, done)["steps_to_run"] == 0


def test_dask_without_the_extra_is_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(executors.ExecutorError, match="distributed"):
        executors.make(dask="local")
