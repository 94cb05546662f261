"""Event-driven MD: the shared collision kernel at contact, the calendar, exact event handling
(brute-force overlap checks event by event), rescaling and renumbering invariance, conservation,
equilibration, a first MD-DSMC comparison, the CLI and bad input.  The long validations are in
test_md_validation.py (make validate).

Tolerances of statistical tests are multiples (Z) of standard errors measured by
statistics.mean_error or from independent seeds."""

import ast
import copy
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from roughgas import collision, dsmc, md, sim
from roughgas.sim import Gas, initial_state

pytestmark = pytest.mark.skipif(not md.HAVE_NUMBA, reason="the MD needs numba")

if md.HAVE_NUMBA:
    from numba import njit

    from roughgas.md import cells, dynamics, events, initial, observables, plugins, sampling, scheduler, state

Z = 4.0
ROOT = Path(__file__).resolve().parent.parent


def _gas(n, phi, eps_n=0.8, eps_t=0.5, q=0.4, seed=0, cell=None):
    """A started State (positions by RSA or lattice, Maxwellian v and omega, calendar built)."""
    rng = np.random.default_rng(seed)
    s = initial.build(rng, n, phi, Gas.of(eps_n, eps_t, q), eps_t != 1.0, cell)
    v, w = initial_state(rng, n, q)
    initial.set_velocities(s, v, w)
    return s


def _min_distance(s):
    r = state.positions(s)
    d = r[:, None, :] - r[None, :, :]
    d -= s.prm[state.P_BOX] * np.round(d / s.prm[state.P_BOX])
    d2 = np.einsum("ijk,ijk->ij", d, d)
    np.fill_diagonal(d2, np.inf)
    return math.sqrt(d2.min())


def test_md_compiles_the_dsmc_collision_rule():
    """'Share one kernel': the MD's compiled collision is collision.collide_pair itself."""
    assert dynamics._collide.py_func is collision.collide_pair


@pytest.mark.parametrize("eps_n,eps_t", [(0.7, 0.3), (1.0, -1.0), (0.9, 1.0), (0.5, -0.6)])
def test_collision_at_contact(eps_n, eps_t):
    """At a real contact: momentum and angular momentum about the contact point are conserved
    for each particle, eq. (2) holds for the contact velocity, and the virial is sigma n.dv_i."""
    q = 0.4
    rng = np.random.default_rng(3)
    s = state.allocate(
        2, 50.0, 10, Gas.of(eps_n, eps_t, q).eta_n, Gas.of(eps_n, eps_t, q).eta_t, 1 / q, 0.0, True
    )
    for _ in range(20):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        s.p[:] = 0.0
        s.p[1, :3] = 20.0
        s.p[0, :3] = s.p[1, :3] + 2.0 * n
        s.p[:, state.T_LAST] = -np.inf
        v, w = rng.normal(size=(2, 3)), rng.normal(size=(2, 3))
        s.p[:, 4:7], s.w[:] = v, w
        s.acc[:] = 0.0
        s.acc[state.A_V2], s.acc[state.A_SQT] = np.sum(v * v), 1.0
        rc = 0.5 * (s.p[0, :3] + s.p[1, :3])
        lever = s.p[:2, :3] - rc
        L0 = q * w + np.cross(lever, v)
        g0 = v[0] - v[1] + np.cross(n, w[0] + w[1])
        keep = state.KEEP_VIRIAL | state.KEEP_CHAOS
        dynamics.collide(s.p, state.velocities(s), s.w, 0, 1, 0.0, s.prm, True, keep, s.acc)
        v1, w1 = state.velocities(s), s.w
        np.testing.assert_allclose(v1.sum(axis=0), v.sum(axis=0), atol=1e-14)
        np.testing.assert_allclose(q * w1 + np.cross(lever, v1), L0, atol=1e-13)
        g1 = v1[0] - v1[1] + np.cross(n, w1[0] + w1[1])
        assert g1 @ n == pytest.approx(-eps_n * (g0 @ n), abs=1e-13)
        np.testing.assert_allclose(np.cross(g1, n), eps_t * np.cross(g0, n), atol=1e-13)
        assert s.acc[state.A_VIRIAL] == pytest.approx(2.0 * n @ (v1[0] - v[0]), abs=1e-13)


def test_calendar_finds_the_earliest_event():
    rng = np.random.default_rng(0)
    for n in (1, 7, 8, 9, 64, 513, 4097):
        tk, ti, off = scheduler.allocate(n)
        keys = rng.random(n)
        tk[:n] = keys
        scheduler.build(tk, ti, off)
        for _ in range(200):
            i = int(rng.integers(n))
            keys[i] = rng.random() if rng.random() < 0.9 else np.inf
            scheduler.update(tk, ti, off, i, keys[i])
            who, t = scheduler.top(tk, ti)
            assert t == keys.min() and (np.isinf(t) or keys[who] == t)


@pytest.mark.parametrize(
    "n,phi,cell,eps",
    [
        (150, 0.2, None, (0.7, 0.3)),
        (97, 0.05, None, (1.0, -1.0)),
        (31, 0.1, 3.6, (0.9, 0.5)),
        (211, 0.3, None, (0.5, 1.0)),
    ],
)
def test_no_overlap_event_by_event(n, phi, cell, eps):
    """After every single event no pair is closer than 2a - 1e-10 a, and time never goes back.
    (31, 0.1, 3.6) has 3 cells per side, where every neighbour cell is reached across the box."""
    s = _gas(n, phi, *eps, seed=n, cell=cell)
    if cell is not None:
        assert s.iprm[state.I_NC] == 3
    last = 0.0
    for _ in range(3000):
        assert events.run(s, int(s.tally[state.T_COLL]) + 10, 1) in (md.checks.OK, md.checks.EVENT_CAP)
        assert _min_distance(s) > 2.0 - 1e-10
        assert s.acc[state.A_NOW] >= last
        last = s.acc[state.A_NOW]
    assert s.tally[state.T_COLL] > 300 and s.tally[state.T_CROSS] > 300 and s.acc[state.A_OVERLAP] < 1e-10


def _run_collisions(s, k):
    assert events.run(s, int(s.tally[state.T_COLL]) + k, 10**8) == md.checks.OK


@pytest.mark.parametrize("boost", [False, True])
def test_rescaling_changes_nothing_but_the_clock(boost):
    """v <- 3 v (pending times / 3) gives the same trajectory 3 times faster; a boost v <- v - u
    (crossings recomputed) gives it in the moving frame."""
    a = _gas(300, 0.1, seed=5)
    _run_collisions(a, 200)
    b = copy.deepcopy(a)
    u = np.array([0.3, -0.2, 0.1]) if boost else np.zeros(3)
    dynamics.rebase(a.p, a.w, a.ev, a.ints, a.tk, a.acc, a.prm, 1.0, np.zeros(3))
    dynamics.rebase(b.p, b.w, b.ev, b.ints, b.tk, b.acc, b.prm, 3.0, u)
    scheduler.build(b.tk, b.ti, b.toff)
    _run_collisions(a, 600)
    _run_collisions(b, 600)
    t = a.acc[state.A_NOW]
    assert b.acc[state.A_NOW] == pytest.approx(t / 3.0, rel=1e-9)
    box = a.prm[state.P_BOX]
    d = state.positions(b) - (state.positions(a) - u * t)
    np.testing.assert_allclose(d - box * np.round(d / box), 0.0, atol=1e-8)
    np.testing.assert_allclose(state.velocities(b), 3.0 * (state.velocities(a) - u), rtol=1e-9, atol=1e-9)


def test_renumbering_changes_nothing():
    a = _gas(400, 0.05, seed=6)
    _run_collisions(a, 300)
    b = copy.deepcopy(a)
    initial.renumber(b)
    assert not np.array_equal(a.p, b.p)
    _run_collisions(a, 800)
    _run_collisions(b, 800)
    key = np.lexsort(state.positions(a).T[::-1])
    kb = np.lexsort(state.positions(b).T[::-1])
    np.testing.assert_allclose(state.positions(b)[kb], state.positions(a)[key], atol=1e-8)
    np.testing.assert_allclose(state.velocities(b)[kb], state.velocities(a)[key], atol=1e-8)


def test_overlaps_are_detected():
    """An overlapping approaching pair is collided at once and its overlap recorded; the pair
    scan reports the smallest distance; the checks raise."""
    s = _gas(200, 0.05, seed=7)
    p = s.p
    p[1, :3] = p[0, :3] + np.array([1.9, 0.0, 0.0])
    p[1, 4:7], p[0, 4:7] = [-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]
    cells.fill(p, s.ints, s.head, s.nxt, s.prv, s.prm, int(s.iprm[state.I_NC]))
    events.predict_all(s)
    assert s.acc[state.A_OVERLAP] == pytest.approx(0.1, rel=1e-9)
    assert s.ev[0, state.E_COLL] == s.acc[state.A_NOW]
    box, nc = s.prm[state.P_BOX], int(s.iprm[state.I_NC])
    _, _, _, dmin = observables.pair_histogram(
        state.positions(s, wrapped=False), state.velocities(s), s, nc, box, 2.0
    )
    assert dmin == pytest.approx(1.9, rel=1e-9)
    with pytest.raises(md.MDSelfCheckError, match="overlap"):
        md.checks.check_overlap(2.0 - dmin, 0.0)


def test_conservation_over_a_million_events():
    """Elastic rough spheres: energy and momentum conserved to round-off over 1e6 events."""
    res = md.simulate(1.0, -1.0, 0.4, particles=1999, packing=0.1, tau=300, seed=1, melt=0.0)
    assert res.events >= 10**6
    assert res.energy_drift < 1e-12
    assert res.max_overlap < 1e-10 and res.tc_collisions == 0


def test_elastic_rough_gas_equilibrates():
    """eps_n = 1, eps_t = -1: equipartition r = 1 from r0 = 0.2 and no spin-velocity correlation."""
    res = md.simulate(1.0, -1.0, 0.4, particles=3001, packing=0.05, tau=40, discard=20, seed=2, r0=0.2)
    assert abs(res.r - 1.0) < Z * res.r_err + 1e-3, (res.r, res.r_err)
    assert abs(res.cos2 - 1 / 3) < Z * res.cos2_err, (res.cos2, res.cos2_err)


def test_elastic_smooth_gas_keeps_its_spin():
    """eps_n = 1, eps_t = 1: R and T are both conserved, so r stays at its initial value (1 up to
    the sampling error sqrt(2/(3N)) of the Maxwellian draw), and cos^2 theta averages to 1/3."""
    n = 3001
    res = md.simulate(1.0, 1.0, 0.4, particles=n, packing=0.05, tau=20, discard=5, seed=2, series=True)
    assert np.ptp(res.series["r"]) < 1e-12 and res.energy_drift < 1e-12
    assert abs(res.r - 1.0) < Z * math.sqrt(2.0 / (3 * n))
    assert abs(res.cos2 - 1 / 3) < Z * res.cos2_err, (res.cos2, res.cos2_err)


def test_collision_rate_and_pressure_near_enskog():
    """Elastic gas at packing 0.1: collision frequency and virial pressure against
    Carnahan-Starling within Z standard errors plus 1 % (the validation is tighter)."""
    phi = 0.1
    res = md.simulate(
        1.0, -1.0, 0.4, particles=2003, packing=phi, tau=30, discard=5, seed=3, observe=("pressure",)
    )
    g, z = observables.g_carnahan_starling(phi), observables.z_carnahan_starling(phi)
    assert abs(res.g_collisions / g - 1) < 0.01 + Z * res.g_collisions_err / g
    assert abs(res.pressure / z - 1) < 0.01 + Z * res.pressure_err / z


def test_md_agrees_with_dsmc_at_low_density():
    """One point of the low-density comparison (the validation has more)."""
    args = dict(tau=40, discard=10)
    m = md.simulate(0.8, 0.3, 0.4, particles=4001, packing=0.005, seed=4, **args)
    d = dsmc.simulate(0.8, 0.3, 0.4, particles=200_000, seed=4, **args)
    for k in ("r", "cos2"):
        a, ea, b, eb = getattr(m, k), getattr(m, k + "_err"), getattr(d, k), getattr(d, k + "_err")
        assert abs(a - b) < Z * math.hypot(ea, eb), (k, a, ea, b, eb)


def test_same_seed_same_run():
    kw = dict(particles=1001, packing=0.05, tau=5, seed=9, observe=("r", "cos2", "g_contact"))
    a, b = md.simulate(0.9, 0.5, 0.4, **kw), md.simulate(0.9, 0.5, 0.4, **kw)
    assert (a.r, a.cos2, a.events, a.g_contact) == (b.r, b.cos2, b.events, b.g_contact)


def test_series_histograms_and_spatial_observables():
    res = md.simulate(
        0.8,
        0.8,
        0.4,
        particles=3000,
        packing=0.02,
        tau=6,
        seed=1,
        omega_zero=True,
        series=True,
        histogram=True,
        observe=md.OBSERVABLES,
    )
    s = res.series
    assert len(s["tau"]) == res.intervals + 1 and s["r"][0] == 0.0 and s["r"][-1] > 0
    assert all(len(v) == len(s["tau"]) for v in s.values())
    assert np.all(np.diff(s["t"]) > 0) and s["T"][-1] < 1.0 and s["T"][0] == pytest.approx(1.0)
    assert np.mean(s["cos2"][1:5]) < 1 / 3  # tennis-ball start (Fig. 7)
    h = res.histograms
    assert float(h["all"] @ np.diff(h["edges"])) == pytest.approx(1.0, rel=1e-12)
    # from omega = 0, particles not yet hit have no angle and are left out of the early snapshots
    assert 0.5 * 3000 * h["snapshots"] < h["all_count"] <= 3000 * h["snapshots"] and h["snapshots"] >= 1
    for k in ("density_ratio", "vortex_ratio", "longitudinal_ratio", "bulk"):
        assert res.spatial[k] > 0
    assert res.g_contact > 0 and res.chaos["chaos_gn"] > 0
    assert res.tau_E > 0 and res.omega_E > 0 and res.time > 0


def test_cli_md_json(capsys):
    """In this process (the subprocess path of --json is test_cli.test_json_output's)."""
    from roughgas.__main__ import main  # here: the CLI's imports fail this test, not the module

    args = ["md", "--eps-n", "0.9", "--eps-t", "0.5", "--particles", "2001", "--packing", "0.02"]
    assert main([*args, "--tau", "3", "--seed", "1", "--json"]) == 0
    (line,) = capsys.readouterr().out.strip().splitlines()
    res = json.loads(line)
    shared = set(sim.SimResult.__dataclass_fields__)  # the keys both simulators honour
    assert shared <= set(res), shared - set(res)
    assert not {"sweeps", "truncated_pairs", "clock_drift", "bulk_ratio_max"} & set(res)  # the DSMC's own
    for k in ("events", "events_per_s", "g_contact", "max_overlap", "packing"):
        assert res[k] is not None, k
    assert res["packing"] == 0.02 and res["max_overlap"] < 1e-10 and res["tau"] >= 3


@pytest.mark.parametrize(
    "args,word",
    [
        (["--packing", "0.6"], "packing"),
        (["--particles", "3", "--packing", "0.1"], "particles"),
        (["--eps-t", "1.5"], "eps_t"),
    ],
)
def test_cli_bad_arguments_exit_2(args, word, cli_exit):
    code, out, err = cli_exit("md", "--eps-n", "0.9", "--eps-t", "0.5", "--tau", "1", *args)
    assert code == 2 and word in err and out == "", err


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"particles": 1}, "particles"),
        ({"packing": 0.0}, "packing"),
        ({"packing": 0.5}, "packing"),
        ({"tau": -1.0}, "tau"),
        ({"discard": 5.0, "tau": 2.0}, "discard"),
        ({"observe": ("x",)}, "observe"),
        ({"r0": -1.0}, "r0"),
        ({"cell": 1.0}, "cell"),
        ({"melt": -1.0}, "melt"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"particles": 1000, "packing": 0.05, "tau": 1.0, **kwargs}
    with pytest.raises(ValueError, match=match):
        md.simulate(0.9, 0.5, 0.4, **args)


def test_inelastic_collapse_is_reported():
    """Sticky dense spheres (eps_n = 0) collapse at once; the TC model keeps them apart, and the run
    stops with a self-check error instead of returning a TC-dominated result.  A dilute
    dissipative gas needs no TC collision at all."""
    with pytest.raises(md.MDSelfCheckError, match="collapse"):
        md.simulate(0.0, 1.0, 0.4, particles=500, packing=0.3, tau=200, seed=1)
    res = md.simulate(0.7, 0.5, 0.4, particles=2000, packing=0.0146, tau=20, seed=1)
    assert res.tc_collisions == 0 and res.t_c > 0


def test_contact_value_of_approaching_pairs():
    """Enskog's g2(2a) is the contact value of approaching pairs: it matches the collision rate.
    Separating pairs of an inelastic gas leave contact eps_n times slower, so g(2a) of all pairs
    is larger (the limit at contact is (1 + 1/eps_n)/2 times g2(2a))."""
    res = md.simulate(
        0.5, 1.0, 0.4, particles=10007, packing=0.01, tau=30, discard=5, seed=1, observe=("g_contact",)
    )
    g_all, e_all = res.spatial["g_contact_all"], res.spatial["g_contact_all_err"]
    assert abs(res.g_contact - res.g_collisions) < Z * math.hypot(res.g_contact_err, res.g_collisions_err)
    assert g_all - res.g_contact > Z * math.hypot(e_all, res.g_contact_err)
    assert g_all / res.g_contact < 1.5 + Z * e_all


def test_observables_are_the_registered_plugins():
    """Every observe name is a plugin in the registry; the public tuple is unchanged."""
    assert md.OBSERVABLES == sim.OBSERVABLES + ("pressure", "g_contact", "density", "vortex", "chaos")
    assert md.OBSERVABLES == tuple(plugins.REGISTRY)
    for cls in (*plugins.REGISTRY.values(), *plugins.ALWAYS, *plugins.FLAGS.values()):
        assert issubclass(cls, sampling.Plugin)


@pytest.mark.parametrize(
    "observe,keeps",
    [
        (("r", "cos2"), 0),
        (sim.CUMULANTS + ("g_contact", "density", "vortex"), 0),
        (("pressure",), 1),
        (("chaos", "r"), 2),
        (md.OBSERVABLES, 3),
    ],
)
def test_the_kernel_keeps_only_the_sums_asked_for(observe, keeps):
    """The per-collision sums (virial; |n.v_ij| and v_i.v_j) are kept only for a plugin that reads
    them; without the bit their accumulators stay exactly 0."""
    assert (state.KEEP_VIRIAL, state.KEEP_CHAOS) == (1, 2)
    obs = sampling.Observers(plugins.build(observe, series=True, histogram=True), True)
    assert obs.keeps == keeps
    s = _gas(300, 0.1, seed=12)
    s.iprm[state.I_KEEP] = obs.keeps
    _run_collisions(s, 300)
    assert (s.acc[state.A_VIRIAL] != 0) == bool(keeps & state.KEEP_VIRIAL)
    assert (s.acc[state.A_GN] != 0) == (s.acc[state.A_V12] != 0) == bool(keeps & state.KEEP_CHAOS)


def test_a_new_observable_is_one_plugin(monkeypatch):
    """A plugin class plus its name in the registry: the loop samples it, the kernel keeps the sum
    it asked for, and its closing lands in the result."""

    class Virial(sampling.Plugin):
        keeps = state.KEEP_VIRIAL

        def sample(self, snap):
            self.put(snap, "virial_sum", snap.sums["virial"])

        def close(self, run, stats):
            return {"spatial": {"virial_sum": stats.mean("virial_sum")}}

    monkeypatch.setitem(plugins.REGISTRY, "virial_sum", Virial)
    res = md.simulate(
        0.9, 0.5, 0.4, particles=500, packing=0.1, tau=4, discard=1, observe=("r", "virial_sum")
    )
    assert res.spatial["virial_sum"] > 0 and res.errors["virial_sum"]["effective_samples"] > 0
    assert res.pressure is None and "pressure" not in res.errors and res.r is not None


def test_borrowed_views_are_the_arrays():
    """events.borrow (numba.extending.intrinsic, no private numba module): a view with the array's data,
    shape and strides, through which writes land in the array, for any layout."""

    @njit
    def through(a):
        b = events.borrow(a)
        b[1, 1] = -1.0
        return b.shape[0], b.shape[1], b.strides[0], b.sum()

    base = np.arange(24.0).reshape(6, 4)
    for a in (base.copy(), base[:, 1:3], base[::2]):
        want = a.copy()
        want[1, 1] = -1.0
        assert through(a) == (a.shape[0], a.shape[1], a.strides[0], want.sum())
        np.testing.assert_array_equal(a, want)


def _is_own(node):
    """An import of one of our own modules (relative, or of roughgas)."""
    if isinstance(node, ast.ImportFrom):
        return node.level > 0 or (node.module or "").startswith("roughgas")
    return isinstance(node, ast.Import) and any(a.name.startswith("roughgas") for a in node.names)


def _own_imports(path):
    """(the md modules it imports, anywhere; the imports of our own modules inside functions)."""
    tree = ast.parse(path.read_text())
    names = {p.stem for p in path.parent.glob("*.py")}
    functions = [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
    local = [f"{path.name}:{sub.lineno}" for f in functions for sub in ast.walk(f) if _is_own(sub)]
    top = set()
    for sub in (s for node in tree.body for s in ast.walk(node)):
        if isinstance(sub, ast.ImportFrom) and sub.level == 1:
            if sub.module:
                top.add(sub.module.split(".")[0])
            else:
                top |= {a.name if a.name in names else "__init__" for a in sub.names}
    return top, local


def test_md_has_no_import_cycles_and_no_local_imports():
    folder = ROOT / "roughgas" / "md"
    graph, local = {}, []
    for path in sorted(folder.glob("*.py")):
        graph[path.stem], found = _own_imports(path)
        local += found
    assert not local, f"function-local imports of our own modules: {local}"
    done, stack = set(), []

    def visit(m):
        assert m not in stack, f"import cycle: {' -> '.join(stack[stack.index(m) :] + [m])}"
        if m not in done:
            stack.append(m)
            for dep in sorted(graph.get(m, ())):
                visit(dep)
            stack.pop()
            done.add(m)

    for m in graph:
        visit(m)


def test_md_imports_without_numba():
    """Without numba the package imports, names its observables and its errors, and simulate()
    says what is missing."""
    code = (
        "import sys; sys.modules['numba'] = None\n"
        "from roughgas import md, sim\n"
        "assert not md.HAVE_NUMBA and issubclass(md.MDSelfCheckError, sim.SelfCheckError)\n"
        "try:\n    md.simulate(0.9, 0.5, 0.4, particles=100, packing=0.1, tau=1)\n"
        "except ValueError as e:\n    print(' '.join(md.OBSERVABLES), '|', e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    names, message = out.stdout.strip().split(" | ")
    assert tuple(names.split()) == md.OBSERVABLES and "numba" in message
