"""Command line: `python -m roughgas dsmc|md|plan|run ...`.

Bad arguments (and a size that does not fit in memory, or an unwritable --out) print a message
naming the parameter and exit with code 2.  A simulation whose run-time self-check fails prints
the check's message and exits with code 3: it never prints a normal-looking result.
"""

import argparse
import json
import sys

from . import cli_scenes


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


def _dsmc_parser(sub):
    p = sub.add_parser(
        "dsmc",
        help="run a homogeneous DSMC of rough spheres",
        description="DSMC of rough inelastic spheres; averages over tau in [discard, tau].",
    )
    _run_options(p, 200_000, "tau per sweep, in (0, 2] (default 0.5); halve it to check the step bias")
    p.add_argument("--backend", default="auto", choices=["auto", "numba", "numpy"])
    return p


def _run_dsmc(args):
    from .dsmc import simulate

    res = simulate(*_gas(args), **_run_args(args), backend=args.backend)
    return _report(res, args.json, DSMC_KEYS)


def _gas(args):
    return args.eps_n, args.eps_t, args.q


def _run_args(args):
    """The options the DSMC and the MD share (_run_options)."""
    keys = ("particles", "tau", "discard", "seed", "r0", "omega_zero", "step")
    return {k: getattr(args, k) for k in keys}


COMMON_KEYS = ("r", "r_err", "cos2", "cos2_err", "collisions", "tau", "wall_s", "particles", "seed")
DSMC_KEYS = (*COMMON_KEYS, "collisions_per_particle", "sweeps", "backend")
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
    from .md import simulate

    res = simulate(*_gas(args), **_run_args(args), packing=args.packing, observe=("r", "cos2", "g_contact"))
    return _report(res, args.json, MD_KEYS)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m roughgas", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    _dsmc_parser(sub)
    _md_parser(sub)
    cli_scenes.add_parsers(sub)
    args = parser.parse_args(argv)
    from .dsmc import SelfCheckError

    try:
        if args.command == "dsmc":
            return _run_dsmc(args)
        if args.command == "md":
            return _run_md(args)
        return cli_scenes.run(args)
    except SelfCheckError as exc:
        parser.exit(3, f"{parser.prog} {args.command}: self-check failed: {exc}\n")
    except (ValueError, RuntimeError) as exc:
        code = 2 if isinstance(exc, ValueError) else 1
        parser.exit(code, f"{parser.prog} {args.command}: error: {exc}\n")
    except KeyboardInterrupt:
        parser.exit(130, f"{parser.prog} {args.command}: interrupted\n")
    return 2


if __name__ == "__main__":
    sys.exit(main())
