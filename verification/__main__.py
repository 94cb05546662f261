"""`python -m verification <report> [--out reports]`: write one report (md and json, atomically).

`python -m verification atlas [--workers N] [--dask ADDRESS] [--plan]` runs the HCS atlas
(verification/atlas.py) and writes its reports.
"""

import argparse
import importlib
import sys
import time

REPORTS = {
    "comparison": "verification.comparison_report",
    "stability": "verification.stability",
    "dsmc-validation": "verification.dsmc_validation",
    "verification": "verification.theory_vs_dsmc",
    "sonine": "verification.sonine_evidence",
    "accuracy": "verification.accuracy",
    "cost-pairs": "verification.cost_pairs",
    "finite-n": "verification.finite_n",
    "error-bars": "verification.error_bars",
}
COMMANDS = {"atlas": "verification.atlas"}  # commands with options of their own


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in COMMANDS:
        return importlib.import_module(COMMANDS[argv[0]]).main(argv[1:])
    p = argparse.ArgumentParser(prog="python -m verification", description=__doc__)
    p.add_argument("report", nargs="+", choices=sorted(REPORTS), help="which report(s) to write")
    p.add_argument("--out", default="reports", help="output folder (default: reports)")
    p.add_argument("--full", action="store_true", help="recompute cached results (make regenerate FULL=1)")
    args = p.parse_args(argv)
    failed = []
    for name in args.report:
        t0 = time.perf_counter()
        print(f"{name} ...", file=sys.stderr)
        module = importlib.import_module(REPORTS[name])
        kwargs = {"full": True} if args.full and "full" in module.report.__code__.co_varnames else {}
        rep = module.report(progress=lambda m: print(m, file=sys.stderr), **kwargs)
        md, _ = rep.write(args.out)
        print(f"wrote {md} ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)
        for criterion, ok, detail in rep.checks:
            if not ok:
                failed.append(f"{name}: {criterion} ({detail})")
    for f in failed:
        print(f"FAILED {f}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
