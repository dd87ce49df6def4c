"""Command line of the derivations: check | audit [--out FILE] | derive [--out DIR] [--check]."""
from __future__ import annotations

import argparse
import pathlib
import sys


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m derivations", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("check", help="run every substitution and 30-digit check")
    au = sub.add_parser("audit", help="print the LaTeX audit (or write it with --out, and compile it with --pdf)")
    au.add_argument("--out", type=pathlib.Path)
    au.add_argument("--pdf", action="store_true", help="also compile --out with pdflatex (skipped, with a note, "
                                                        "where pdflatex is not installed)")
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
            if args.out:
                return _audit(audit, args.out, args.pdf)
            if args.pdf:
                ap.error("--pdf needs --out")
            sys.stdout.write(audit.document())
        elif args.cmd == "derive":
            from . import emit
            return emit.main(args.out, args.check)
    except DerivationError as exc:
        print(f"derivation failed: {exc}", file=sys.stderr)
        return 1
    return 0


def _audit(audit, out: pathlib.Path, pdf: bool) -> int:
    """Write the audit (and its figure), compile it if asked; say what was skipped and how to get it."""
    from .pdf import AuditBuildError
    try:
        done = audit.build(out, pdf=pdf)
    except AuditBuildError as exc:
        print(f"audit failed: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {done['tex']}" + (f" and {out.with_name(done['figure'])}" if done["figure"] else ""))
    rep = done["pdf"]
    if rep is not None:
        print(f"wrote {rep.pdf}: {rep.pages} pages, {rep.runs} pdflatex runs, widest overfull box "
              f"{rep.worst_overfull:.1f} pt")
    for what in done["skipped"]:
        print(f"skipped {what}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
