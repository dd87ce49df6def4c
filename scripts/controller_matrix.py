"""The online controller over a scenario matrix of its envelope, through the closed loop in C.

    python scripts/controller_matrix.py [--vehicles N] [--per-vehicle K] [--seed S] [--assist none|thruster]
                                        [--bound]

Prints one line per failing scenario and the share that holds every bar (tests/scenarios.py: the envelope,
the reference arrival times and the bars). The measured tables of docs/controller.md come from this script.
With --bound (CasADi), each scenario that fails with the thruster assisting also gets the foresight bound
(hugtot.verify.foresight: the earliest a controller knowing the disturbance in advance settles, the thruster
free to push and brake) over its reference: below the bar, physics leaves the bar open. A solve takes seconds,
and minutes where a swell of a few seconds asks for thousands of nodes over a long move.
"""
from __future__ import annotations

import argparse
import collections
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))

import scenarios  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicles", type=int, default=3, help="random vehicles beside the paper's")
    ap.add_argument("--per-vehicle", type=int, default=100, help="scenarios sampled per vehicle (0: all)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--assist", choices=("none", "thruster"), default="none")
    ap.add_argument("--moves", default="1,5,40,300,1000", help="move lengths, m, comma separated")
    ap.add_argument("--bound", action="store_true", help="the foresight bound of each failing assisted scenario "
                                                          "(needs CasADi: pip install 'hugtot[verify]')")
    args = ap.parse_args()
    moves = tuple(float(x) for x in args.moves.split(","))
    cases = scenarios.matrix(args.vehicles, args.seed, moves=moves, assist=args.assist,
                             per_vehicle=args.per_vehicle or None)
    with tempfile.TemporaryDirectory() as tmp:
        outcomes = scenarios.run(scenarios.exe(pathlib.Path(tmp)), cases)
    held = collections.Counter()
    total = collections.Counter()
    for sc, o in zip(cases, outcomes):
        ok, line = scenarios.verdict(sc, o)
        vehicle = sc.name.split(" ")[1]
        total[vehicle] += 1
        held[vehicle] += ok
        if not ok:
            print("FAIL", line + (bound(sc) if args.bound and sc.assist == "thruster" else ""))
    for vehicle in sorted(total, key=int):
        print(f"vehicle {vehicle}: {held[vehicle]}/{total[vehicle]} hold every bar")
    print(f"all: {sum(held.values())}/{sum(total.values())} (assist {args.assist})")
    return 0


def bound(sc) -> str:
    """The foresight bound over the scenario's reference, as a note to its line."""
    from hugtot import verify
    r = verify.foresight(sc.plant, sc.z0, sc.z_to, sc.dist.general, nominal=sc.nominal)
    ref, _ = scenarios.reference(sc)
    return f"; foresight bound {r.settle / ref:.3f} x reference ({r.status}, {r.nodes} nodes)"


if __name__ == "__main__":
    raise SystemExit(main())
