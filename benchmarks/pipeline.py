"""The pipeline's own costs, measured side by side in one run: a warm `make regenerate` against
the derivation and emission alone (issue: regeneration that redoes only what changed), and a
scene of 8 DSMC points on 1 process, 2 local workers and a 2-worker Dask LocalCluster."""

import statistics
import sys
import tempfile
from pathlib import Path

from benchmarks.process import timed

PY = sys.executable
GAS = """[gas]
eps_n = [0.7, 0.9]
eps_t = [-0.8, -0.4, 0.0, 0.4]
q = 0.4
[initial]
r0 = "steady"
[observe]
steady = ["cos2", "r"]
"""
SCENES = {  # label: (scene text, what a step can use of the 2 cores by itself)
    "8 DSMC points, N = 100003, τ = 200": (
        GAS + "[dsmc]\nparticles = 100003\ntau = 200\ndiscard = 40\n",
        "both",
    ),
    "8 DSMC points, N = 4001, τ = 3000": (
        GAS + "[dsmc]\nparticles = 4001\ntau = 3000\ndiscard = 40\n",
        "both",
    ),
    "8 MD points, N = 2000, φ = 0.0146, τ = 300": (
        GAS + "[md]\nparticles = 2000\ntau = 300\ndiscard = 20\n",
        "one",
    ),
}


def regenerate(repeat=3):
    """Medians of (derivation + emission alone, warm regenerate), alternating, in fresh processes."""
    alone, warm = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeat):
            alone.append(timed([PY, "-m", "derivation", "emit", "--out", tmp]))
            warm.append(
                timed([PY, "-m", "derivation", "emit"]) + timed([PY, "-m", "verification", "comparison"])
            )
    return {"alone": statistics.median(alone), "warm": statistics.median(warm), "runs": repeat}


RUNS = (
    ("serial", []),
    ("2 workers", ["--workers", "2"]),
    ("Dask local, 2 workers", ["--dask", "local", "--workers", "2"]),
)


def executors():
    """Wall time of each scene, fresh each time: serial, --workers 2, --dask local."""
    out = {}
    # the workers' cost model (1 numba thread) is calibrated once per machine: not part of a run
    timed([PY, "-c", "from roughgas.scenes import cost; cost.load(threads=1)"])
    with tempfile.TemporaryDirectory() as tmp:
        for i, (name, (text, cores)) in enumerate(SCENES.items()):
            scene = Path(tmp) / f"bench{i}.toml"
            scene.write_text(text)
            base = [PY, "-m", "roughgas", "run", str(scene), "--fresh"]
            out[name] = {
                "cores": cores,
                **{
                    label: timed([*base, "--out", f"{tmp}/{i}-{label.split()[0]}", *extra])
                    for label, extra in RUNS
                },
            }
    return out


def run():
    print("  pipeline: regenerate ...", file=sys.stderr)
    reg = regenerate()
    print("  pipeline: executors ...", file=sys.stderr)
    return reg, executors()


def markdown(reg, ex):
    out = [
        "## Regeneration and executors",
        "",
        f"- `python -m derivation emit` alone (derivation + emission): {reg['alone']:.1f} s;"
        f" warm `make regenerate` (emission + the cached comparison report): {reg['warm']:.1f} s;"
        f" ratio {reg['warm'] / reg['alone']:.2f} (goal ≤ 1.2; medians of {reg['runs']} alternating runs).",
        "",
        "| scene | one step uses | serial | 2 workers | Dask local, 2 workers |",
        "|---|---|---|---|---|",
    ]
    for name, t in ex.items():
        cells = [f"{t[label]:.1f} s ({t['serial'] / t[label]:.2f}×)" for label, _ in RUNS]
        out.append(f"| {name} | {t['cores']} of the 2 cores | " + " | ".join(cells) + " |")
    out += [
        "",
        "Wall time of `python -m roughgas run --fresh` (start-up included), speed-up against serial in"
        " brackets."
        " A DSMC step already runs on both cores (numba threads over its cells, at N = 4001 too), so a"
        " second worker has little to fill; the single-threaded MD leaves a core idle, which a second"
        " worker fills once the steps outlast the workers' start-up (about 1 s each).",
    ]
    return "\n".join(out) + "\n"
