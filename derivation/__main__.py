"""`python -m derivation [emit|compare|check|all] [--out DIR]`.

emit     write generated/ from the derivation (default)
compare  write reports/comparison.md and reports/comparison.json
check      exit 1 if the committed generated/ differs from a fresh regeneration
all        emit, then compare
stability  every public numeric function against mpmath: reports/stability.md
"""

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None):
    p = argparse.ArgumentParser(
        prog="python -m derivation", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument(
        "command", nargs="?", default="emit", choices=["emit", "compare", "check", "all", "stability"]
    )
    p.add_argument("--out", type=Path, default=None, help="output folder (default generated/ or reports/)")
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    if args.command in ("emit", "all"):
        from . import emit

        out = args.out if args.out and args.command == "emit" else ROOT / "generated"
        names = emit.write(out)
        print(f"wrote {', '.join(names)} to {out} ({time.perf_counter() - t0:.1f} s)", file=sys.stderr)
    if args.command in ("compare", "all"):
        from . import report

        out = args.out if args.out and args.command == "compare" else ROOT / "reports"
        rep = report.write(out)
        bad = [r["id"] for r in rep["rows"] if not r["match"]]
        print(
            f"wrote comparison.md/.json to {out}: {len(rep['rows'])} rows, differ: {', '.join(bad)}"
            f" ({time.perf_counter() - t0:.1f} s)",
            file=sys.stderr,
        )
    if args.command == "stability":
        from . import stability

        out = args.out or ROOT / "reports"
        stability.run(out)
        print(f"wrote stability.md/.json to {out} ({time.perf_counter() - t0:.1f} s)", file=sys.stderr)
    if args.command == "check":
        from . import emit

        out = args.out or ROOT / "generated"
        bad = emit.stale(out)
        if bad:
            print(
                f"generated/ is stale: {', '.join(bad)} differ from a fresh regeneration; "
                "run `make regenerate` and commit generated/",
                file=sys.stderr,
            )
            return 1
        print(f"generated/ is up to date ({time.perf_counter() - t0:.1f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
