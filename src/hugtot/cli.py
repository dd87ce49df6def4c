"""The hugtot command line. Bad input: one line on stderr and exit status 2, never a traceback."""
from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys

from .errors import HugtotError
from .vehicle import PAPER_VEHICLE, PARAMETERS, Vehicle


class UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse would print the usage too)
        raise UsageError(message)


def _finite(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"not finite: {text!r}")
    return v


def _add_vehicle_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--vehicle", default="paper", metavar="paper|FILE.toml",
                   help="the paper's vehicle (default) or a TOML file with a [vehicle] table of a, b, f_max, f_min, "
                        "c_up, c_down (SI units)")
    for name, (desc, _) in PARAMETERS.items():
        p.add_argument("--" + name.replace("_", "-"), dest=name, type=_finite, metavar="X",
                       help=f"override {desc}")


def vehicle_from_args(args) -> Vehicle:
    base = PAPER_VEHICLE if args.vehicle == "paper" else Vehicle.from_toml(args.vehicle)
    return base.replace(**{k: getattr(args, k) for k in PARAMETERS})


def _table(traj) -> str:
    unit = {"t": "s", "z": "m", "w": "m/s"}
    rows = [("regime", traj.regime, ""), ("direction", {1: "descent", -1: "ascent", 0: "none"}[traj.direction], "")]
    labels = {"t1": "end of buoyancy ramp-up", "t2": "end of segment 2 (eq. 49)", "t3": "buoyancy reversal",
              "t4": "neutral buoyancy, thruster on", "t5": "arrival", "z1": "depth at t1", "z3": "reversal depth",
              "z4": "depth at t4", "w1": "velocity at t1", "w3": "velocity at t3", "w4": "velocity at t4"}
    if traj.method != "paper":
        del labels["t2"]
    for key, label in labels.items():
        rows.append((f"{key}  {label}", f"{getattr(traj, key):.6f}", unit[key[0]]))
    rows.append(("peak buoyancy force", f"{traj.peak_force:.6f}", "N"))
    if traj.method == "paper":
        rows.append(("stop under exact dynamics", f"{traj.z5_exact_dynamics:.6f}", "m"))
        rows.append(("  at", f"{traj.t5_exact_dynamics:.6f}", "s"))
    width = max(len(r[0]) for r in rows)
    head = f"hugtot plan {traj.z0:g} m -> {traj.z5:g} m ({traj.method} method, {traj.backend} backend)"
    return "\n".join([head] + [f"  {a:<{width}}  {b:>14} {c}" for a, b, c in rows])


def cmd_plan(args) -> int:
    from .planner import plan

    v = vehicle_from_args(args)
    if args.csv and not (args.dt > 0 and math.isfinite(args.dt)):
        raise UsageError(f"--dt must be a finite time step > 0 s (got {args.dt})")
    traj = plan(v, args.z_from, args.z_to, method=args.method, backend=args.backend)
    if args.json:
        print(json.dumps(traj.as_dict()))
    else:
        print(_table(traj))
    if args.csv:
        import numpy as np

        t = np.arange(0.0, traj.t5 + args.dt, args.dt)
        s = traj.sample(t)
        data = np.column_stack([t, s.z, s.w, s.w_dot, s.f_buoyancy, s.f_thrust])
        np.savetxt(args.csv, data, delimiter=",", fmt="%.12g", comments="",
                   header="t_s,z_m,w_m_per_s,w_dot_m_per_s2,f_buoyancy_N,f_thrust_N")
    if args.plot:
        from . import figures

        figures.plan_figure(traj, args.plot)
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="hugtot", description="Exact time-optimal depth control of hybrid underwater gliders (SI units).")
    sub = ap.add_subparsers(dest="cmd", required=True, parser_class=_Parser)
    p = sub.add_parser("plan", help="plan the time-optimal move between two depths")
    p.add_argument("--from", dest="z_from", type=_finite, required=True, metavar="Z0", help="start depth, m (down positive)")
    p.add_argument("--to", dest="z_to", type=_finite, required=True, metavar="Z5", help="target depth, m (down positive)")
    _add_vehicle_options(p)
    p.add_argument("--method", choices=("exact", "paper"), default="exact",
                   help="exact closed form (default) or the paper's approximate recipe")
    p.add_argument("--backend", choices=("numpy", "c"), default="numpy", help="generated Python (default) or C")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument("--csv", type=pathlib.Path, metavar="FILE", help="write the sampled trajectory (t, z, w, w_dot, forces)")
    p.add_argument("--dt", type=_finite, default=0.1, metavar="DT", help="sampling step of --csv, s (default 0.1)")
    p.add_argument("--plot", type=pathlib.Path, metavar="FILE.png", help="draw force, depth, velocity, acceleration")
    p.set_defaults(func=cmd_plan)
    return ap


def main(argv=None) -> int:
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except UsageError as exc:
        print(f"hugtot: error: {exc}", file=sys.stderr)
        return 2
    except (HugtotError, ValueError, OSError, NotImplementedError) as exc:
        print(f"hugtot: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
