"""verification/atlas.py collect(): a refined block's record replaces the first build's record of
the same point, the other points keep theirs, and every refined point is its own block at tighter
targets."""

from roughgas.sim import CUMULANTS
from roughgas.sim.rows import CUMULANT_COLUMNS
from verification import atlas

STEADY = ("eps_n", "eps_t", "q", "seed", "particles", "r", "r_err", "cos2", "cos2_err")


def _result(points, r):
    """A runner result of two seeds per point, every r equal to `r`."""
    steady, cums, steps = [], [], []
    budget = {k: {"bias": 0.0, "finite_n": 0.0, "discard": 10.0, "window": 100.0} for k in ("r", "cos2")}
    for p in points:
        for seed in (0, 1):
            steady.append([*p, seed, 20000, r, 0.01, 0.33, 1e-4])
            cums.append([*p, seed, *[0.01] * len(CUMULANT_COLUMNS)])
            steps.append({"kind": "dsmc", "point": list(p), "seed": seed, "budget": budget})
    return {
        "tables": {
            "dsmc_steady": {"columns": list(STEADY), "rows": steady},
            "dsmc_cumulants": {"columns": ["eps_n", "eps_t", "q", "seed", *CUMULANT_COLUMNS], "rows": cums},
        },
        "plan": {"steps": steps},
    }


def test_a_refined_record_replaces_the_first():
    a, b = (0.7, 0.6, 0.1), (0.7, 0.5, 0.1)
    recs = atlas.collect({"q-nodes": _result([a, b], 1.0), "refined-en0.7-et0.6-q0.1": _result([a], 2.0)})
    got = {(r["eps_n"], r["eps_t"], r["q"]): r for r in recs}
    assert len(recs) == 2 and got[a]["r"] == 2.0 and got[a]["block"].startswith("refined-")
    assert got[b]["r"] == 1.0 and got[b]["block"] == "q-nodes"
    assert all(k in got[a] for k in CUMULANTS)


def test_every_refined_point_is_a_block_at_tighter_targets():
    refined = [b for b in atlas.BLOCKS if b.startswith("refined-")]
    assert len(refined) == len(atlas.REFINED)
    for b in refined:
        acc = atlas.block_scene(b).accuracy.asked()
        assert 0 < acc["cos2_stderr"] < atlas.TARGETS["cos2_stderr"]
        assert 0 < acc["r_rel_stderr"] < atlas.TARGETS["r_rel_stderr"]
