"""Command line: `python -m roughgas dsmc|md|plan|run|calibrate ...`.

Bad arguments (and a size that does not fit in memory, a run predicted to outlast --max-seconds,
or an unwritable --out) print a message naming the parameter and exit with code 2.  A simulation
whose run-time self-check fails prints the check's message and exits with code 3: it never prints
a normal-looking result.
"""

import argparse
import json
import sys
from importlib.metadata import PackageNotFoundError, version

from . import dsmc, md
from .scenes import cli as cli_scenes
from .scenes import cost
from .sim import Gas, SelfCheckError, registry


def _run_options(p, particles, step_help):
    """The options a DSMC and an MD run share."""
    p.add_argument("--eps-n", type=float, required=True, help="normal restitution, in [0, 1]")
    p.add_argument("--eps-t", type=float, required=True, help="tangential restitution, in [-1, 1]")
    p.add_argument("--q", type=float, default=0.4, help="I = q m a^2, q > 0 (default 0.4)")
    p.add_argument(
        "--particles", type=int, default=particles, help=f"number of particles (default {particles})"
    )
    p.add_argument("--tau", type=float, required=True, help="final time in collisions per particle")
    p.add_argument("--discard", type=float, default=0.0, help="transient left out of the averages")
    p.add_argument("--seed", type=int, default=0, help="random seed (one seed gives the same run)")
    p.add_argument("--r0", type=float, default=1.0, help="initial R/T (default 1)")
    p.add_argument("--omega-zero", action="store_true", help="start with omega = 0 (r0 = 0)")
    p.add_argument("--step", type=float, default=0.5, help=step_help)
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument(
        "--max-seconds",
        type=float,
        default=None,
        help="refuse (exit 2) a run predicted to take longer (needs a cached calibration)",
    )


def _dsmc_parser(sub):
    p = sub.add_parser(
        "dsmc",
        help="run a homogeneous DSMC of rough spheres",
        description="DSMC of rough inelastic spheres; averages over tau in [discard, tau].",
    )
    _run_options(p, 200_000, "tau per sweep, in (0, 2] (default 0.5); halve it to check the step bias")
    p.add_argument("--backend", default="auto", choices=["auto", "numba", "numpy"])
    return p


def _predict(name, args, **own):
    """Predicted seconds of the command's run on stderr, from a cached calibration (never a new
    one: that takes about 25 s; `python -m roughgas calibrate` makes it); --max-seconds refuses."""
    model = cost.load(engines=[name], calibrate=False, notify=False)
    if model is None:
        if args.max_seconds is not None:
            raise ValueError(
                "--max-seconds needs a cost calibration: run `python -m roughgas calibrate` once"
            )
        return
    step = registry.get(name).step_type(
        point=_gas(args),
        seed=args.seed,
        particles=args.particles,
        tau=args.tau,
        discard=args.discard,
        step=args.step,
        r0=args.r0,
        omega_zero=args.omega_zero,
        observe=("r", "cos2"),
        series=(),
        histogram=False,
        **own,
    )
    seconds = model.step_seconds(step, first=True) + model.process_seconds(figures=False)
    sys.stderr.write(f"predicted: {seconds:.3g} s on this machine\n")
    for n in model.notes:
        sys.stderr.write(f"  note: {n}\n")
    if args.max_seconds is not None and seconds > args.max_seconds:
        raise ValueError(f"the run is predicted to take {seconds:.3g} s > --max-seconds {args.max_seconds:g}")


def _run_dsmc(args):
    _check_gas(args)
    _predict("dsmc", args)
    res = dsmc.simulate(*_gas(args), **_run_args(args), backend=args.backend)
    return _report(res, args.json, DSMC_KEYS)


def _check_gas(args):
    Gas.of(*_gas(args))  # the parameter errors first, before any prediction


def _gas(args):
    return args.eps_n, args.eps_t, args.q


def _run_args(args):
    """The options the DSMC and the MD share (_run_options)."""
    keys = ("particles", "tau", "discard", "seed", "r0", "omega_zero", "step")
    return {k: getattr(args, k) for k in keys}


COMMON_KEYS = (
    "r",
    "r_err",
    "cos2",
    "cos2_err",
    "collisions",
    "collisions_per_particle",
    "tau",
    "wall_s",
    "particles",
    "seed",
    "backend",
)
DSMC_KEYS = (*COMMON_KEYS, "sweeps")
MD_KEYS = (*COMMON_KEYS, "g_contact", "g_contact_err", "events", "events_per_s", "max_overlap", "packing")


def _report(res, as_json, keys):
    """One JSON object on stdout (with the peak memory), or a table of the main keys."""
    import resource

    _warn_unreliable(res)
    out = res.as_dict()
    out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    if as_json:
        print(json.dumps(out))
    else:
        for k in keys:
            print(f"{k:>24}: {out[k]}")
    return 0


def _md_parser(sub):
    p = sub.add_parser(
        "md",
        help="run an event-driven MD of rough spheres",
        description="Event-driven MD of rough inelastic hard spheres in a periodic cube; averages over"
        " tau in [discard, tau] (tau = collisions per particle).",
    )
    _run_options(p, 8000, "tau between samples (default 0.5)")
    p.add_argument("--packing", type=float, default=0.0146, help="volume fraction (default 0.0146)")
    return p


def _warn_unreliable(res):
    for k, info in res.errors.items():
        if not info["reliable"]:
            eff = info["effective_samples"]
            if eff is None:
                sys.stderr.write(
                    f"warning: fewer than 4 samples of {k} in [discard, tau]: no error bar; lengthen --tau\n"
                )
                continue
            sys.stderr.write(
                f"warning: the window [discard, tau] holds only {eff:.3g} independent samples of {k}"
                f" (tau_int = {info['tau_int_samples'] * res.step:.3g} in tau): its error bar is uncertain;"
                " lengthen --tau\n"
            )


def _run_md(args):
    _check_gas(args)
    _predict("md", args, packing=args.packing)
    res = md.simulate(
        *_gas(args), **_run_args(args), packing=args.packing, observe=("r", "cos2", "g_contact")
    )
    return _report(res, args.json, MD_KEYS)


def _calibrate_parser(sub):
    p = sub.add_parser("calibrate", help="measure the simulators' costs on this machine (cached)")
    p.add_argument("--threads", type=cli_scenes.positive_int, default=None, help="numba threads")
    p.add_argument("--engines", nargs="*", default=None, help="simulators (default: all)")
    p.add_argument("--again", action="store_true", help="measure anew, replacing the cached calibration")


def _run_calibrate(args):
    names = args.engines or [e.name for e in registry.engines()]
    for n in names:
        registry.get(n)  # KeyError names the simulators
    model = cost.load(engines=names, threads=args.threads, store_busy=True, again=args.again)
    if model.busy:
        print(
            "the calibration was taken while the machine was busy: on a quiet machine run"
            " `python -m roughgas calibrate --again`",
            file=sys.stderr,
        )
    print(
        f"process: start-up {model.startup:.2f} s, figures {model.output:.2f} s"
        f" (cached in {cost.cache_dir()})"
    )
    for n, ec in model.engines.items():
        print(f"{n}: kernel load {ec.kernel:.2f} s, constants {ec.params}")
    return 0


def _version():
    try:
        return version("roughgas")
    except PackageNotFoundError:
        return "unknown (not installed)"


COMMANDS = {"dsmc": _run_dsmc, "md": _run_md, "calibrate": _run_calibrate}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m roughgas", description=__doc__)
    parser.add_argument("--version", action="version", version=f"roughgas {_version()}")
    sub = parser.add_subparsers(dest="command", required=True)
    _dsmc_parser(sub)
    _md_parser(sub)
    cli_scenes.add_parsers(sub)
    _calibrate_parser(sub)
    args = parser.parse_args(argv)
    try:
        return COMMANDS.get(args.command, cli_scenes.run)(args)
    except SelfCheckError as exc:
        parser.exit(3, f"{parser.prog} {args.command}: self-check failed: {exc}\n")
    except KeyError as exc:
        parser.exit(2, f"{parser.prog} {args.command}: error: {exc.args[0]}\n")
    except (ValueError, RuntimeError) as exc:
        code = 2 if isinstance(exc, ValueError) else 1
        parser.exit(code, f"{parser.prog} {args.command}: error: {exc}\n")
    except KeyboardInterrupt:
        parser.exit(130, f"{parser.prog} {args.command}: interrupted\n")
    return 2


if __name__ == "__main__":
    sys.exit(main())
