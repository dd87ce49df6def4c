"""Command line of the derivations: check | audit [--out FILE] | derive [--out DIR] [--check]."""
from __future__ import annotations

import argparse
import pathlib
import sys


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m derivations", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("check", help="run every substitution and 30-digit check")
    au = sub.add_parser("audit", help="print the LaTeX audit (or write it with --out)")
    au.add_argument("--out", type=pathlib.Path)
    de = sub.add_parser("derive", help="regenerate generated/ (or another directory)")
    de.add_argument("--out", type=pathlib.Path, default=None)
    de.add_argument("--check", action="store_true", help="compare with generated/ instead of writing")
    args = ap.parse_args(argv)
    from .common import DerivationError
    try:
        if args.cmd == "check":
            from . import common, pipeline
            pipeline.derive_all()
            print(f"{len(set(common.checks_done()))} checks passed")
        elif args.cmd == "audit":
            from . import audit
            text = audit.document()
            if args.out:
                args.out.parent.mkdir(parents=True, exist_ok=True)
                args.out.write_text(text)
                print(f"wrote {args.out}")
            else:
                sys.stdout.write(text)
        elif args.cmd == "derive":
            from . import emit
            return emit.main(args.out, args.check)
    except DerivationError as exc:
        print(f"derivation failed: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
