"""The online controller over a scenario matrix of its envelope, through the closed loop in C.

    python scripts/controller_matrix.py [--vehicles N] [--per-vehicle K] [--seed S] [--assist none|thruster]
                                        [--bound]

Prints one line per failing scenario and the share that holds every bar (tests/scenarios.py: the envelope,
the reference arrival times and the bars). The measured tables of docs/controller.md come from this script.
With --bound (CasADi), each failing scenario also gets the foresight bound (hugtot.verify.foresight: the
earliest a controller knowing the disturbance in advance was found to settle within the overshoot bar; with
the thruster assisting, the thruster free to push and brake; buoyancy first, its thrust before it first comes
within the cruise zone within the verdict's impulse) over its reference: below the bar, the bar is open to
physics; above it, no control was found to hold the bar (as far as IPOPT's local optimum goes), and the run is
judged again against the bound. Buoyancy first, a scenario with a step also gets the causal bound
(hugtot.verify.causal_bound) with its twin without the step: the least ratio found for one controller, blind to
the step until it comes, in both. A solve takes seconds, and minutes where a swell of a few seconds asks for
thousands of nodes over a long move.
"""
from __future__ import annotations

import argparse
import collections
import dataclasses
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))

import scenarios  # noqa: E402
from hugtot import ParameterError, montecarlo  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicles", type=int, default=3, help="random vehicles beside the paper's")
    ap.add_argument("--per-vehicle", type=int, default=100, help="scenarios sampled per vehicle (0: all)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--assist", choices=("none", "thruster"), default="none")
    ap.add_argument("--moves", default="1,5,40,300,1000", help="move lengths, m, comma separated")
    ap.add_argument("--bound", action="store_true", help="the foresight bound of each failing scenario "
                                                          "(needs CasADi: pip install 'hugtot[verify]')")
    args = ap.parse_args()
    moves = tuple(float(x) for x in args.moves.split(","))
    cases = scenarios.matrix(args.vehicles, args.seed, moves=moves, assist=args.assist,
                             per_vehicle=args.per_vehicle or None)
    with tempfile.TemporaryDirectory() as tmp:
        outcomes = scenarios.run(scenarios.exe(pathlib.Path(tmp)), cases)
    held = collections.Counter()
    total = collections.Counter()
    closed, held_closed = 0, 0
    for sc, o in zip(cases, outcomes):
        ok, line = scenarios.verdict(sc, o)
        vehicle = sc.name.split(" ")[1]
        total[vehicle] += 1
        held[vehicle] += ok
        if not ok:
            if args.bound:
                note, t_bound = bound(sc)
                line += note
                ref, _ = scenarios.reference(sc)
                if t_bound is not None and t_bound > montecarlo.BARS[sc.assist] * ref:
                    # physics closes the bar: the run judged against the bound instead of the reference
                    closed += 1
                    floor, _ = scenarios.cruise_floor(sc) if sc.assist == "none" else (0.0, "")
                    ratio = o.settle / t_bound if o.settle is not None else None
                    against = montecarlo.holds(sc.assist, o.code, ratio, o.final, o.overshoot, not o.violation,
                                               o.cruise_impulse, floor)
                    held_closed += against
                    line += f"; physics closes the bar: {'holds' if against else 'misses'} it against the bound"
            print("FAIL", line, flush=True)
    for vehicle in sorted(total, key=int):
        print(f"vehicle {vehicle}: {held[vehicle]}/{total[vehicle]} hold every bar")
    if args.bound:
        print(f"physics closes the bar of {closed} failing scenarios; {held_closed} of them hold it against the bound")
    print(f"all: {sum(held.values())}/{sum(total.values())} (assist {args.assist})")
    return 0


def bound(sc) -> tuple[str, float]:
    """The foresight bound (and buoyancy first, for a step, the causal bound) over the reference, as a note to
    the scenario's line, and when the bound's depth comes within the band for good (s; None unless solved)."""
    from hugtot import verify
    ref, _ = scenarios.reference(sc)
    kw = dict(nominal=sc.nominal, overshoot=montecarlo.OVERSHOOT_MAX)
    if sc.assist == "none":
        floor, _ = scenarios.cruise_floor(sc)
        kw.update(cruise_zone=montecarlo.cruise_zone(sc.z0, sc.z_to), cruise_impulse=montecarlo.cruise_allowance(floor))
    r = verify.foresight(sc.plant, sc.z0, sc.z_to, sc.dist.general, **kw)
    note = f"; foresight bound {r.entered / ref:.3f} x reference ({r.status}, {r.nodes} nodes)"
    if sc.assist == "none" and sc.dist.step != 0.0:
        twin = dataclasses.replace(sc, dist=dataclasses.replace(sc.dist, step=0.0, t_step=0.0))
        ref_twin, _ = scenarios.reference(twin)
        impulse = kw.pop("cruise_impulse")
        try:
            cb = verify.causal_bound(sc.plant, sc.z0, sc.z_to, (twin.dist.general, sc.dist.general), (ref_twin, ref),
                                     sc.dist.t_step, cruise_impulses=(impulse, impulse), **kw)
            note += f"; causal bound with its twin without the step {cb.ratio:.3f} ({cb.status})"
        except ParameterError as exc:  # a step after the vehicle can reach the zone: no shared cruise to bound
            note += f"; no causal bound ({exc})"
    return note, (r.entered if r.status == "solved" else None)


if __name__ == "__main__":
    raise SystemExit(main())
