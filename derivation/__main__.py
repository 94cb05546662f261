"""`python -m derivation [emit|check] [--out DIR]`.

emit   derive and write generated/ (default)
check  exit 1 if the committed generated/ differs, byte for byte, from a fresh rendering

Reports (the comparison with the paper, stability, ...) are `python -m verification <report>`.
"""

import argparse
import sys
import time
from pathlib import Path

from . import emit

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None):
    p = argparse.ArgumentParser(
        prog="python -m derivation", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("command", nargs="?", default="emit", choices=["emit", "check"])
    p.add_argument("--out", type=Path, default=ROOT / "generated", help="output folder (default generated/)")
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    if args.command == "emit":
        names = emit.write(args.out)
        print(f"wrote {', '.join(names)} to {args.out} ({time.perf_counter() - t0:.1f} s)", file=sys.stderr)
        return 0
    bad = emit.stale(args.out)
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
