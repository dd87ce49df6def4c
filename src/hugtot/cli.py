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


def _add_vehicle_options(p: argparse.ArgumentParser, skip=()) -> None:
    p.add_argument("--vehicle", default="paper", metavar="paper|FILE.toml",
                   help="the paper's vehicle (default) or a TOML file with a [vehicle] table of a, b, f_max, f_min, "
                        "c_up, c_down (SI units)")
    for name, (desc, _) in PARAMETERS.items():
        if name in skip:
            continue
        p.add_argument("--" + name.replace("_", "-"), dest=name, type=_finite, metavar="X",
                       help=f"override {desc}")


def vehicle_from_args(args) -> Vehicle:
    base = PAPER_VEHICLE if args.vehicle == "paper" else Vehicle.from_toml(args.vehicle)
    return base.replace(**{k: getattr(args, k, None) for k in PARAMETERS})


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


def cmd_simulate(args) -> int:
    from .planner import plan
    from .closed_loop import METRIC_KEYS, Gains, simulate

    v = vehicle_from_args(args)
    gains = Gains(lam=args.lam, phi=args.phi, D=args.D, eta=args.eta)
    traj = plan(v, args.z_from, args.z_to, method=args.method)
    res = simulate(v, traj, gains=gains, disturbance=args.disturbance, actuators=args.actuators, t_end=args.t_end,
                   dt=args.dt, replan_every=args.replan_every, replan_policy=args.replan_policy)
    m = res.metrics
    if args.json:
        print(json.dumps({k: m[k] for k in METRIC_KEYS}))
    else:
        units = {"max_abs_ez": "m", "max_abs_ew": "m/s", "max_abs_ea": "m/s^2", "buoyancy_hold_min": "N",
                 "buoyancy_hold_max": "N", "thrust_after_min": "N", "thrust_after_max": "N", "final_z": "m",
                 "settle_time": "s", "thruster_impulse": "N s"}
        print(f"hugtot simulate {traj.z0:g} m -> {traj.z5:g} m ({args.method} plan, {args.actuators} actuators)")
        for k in METRIC_KEYS:
            val = "n/a" if m[k] is None else f"{m[k]:.6g}"
            print(f"  {k:<20} {val:>14} {units[k]}")
        for k, val in res.limits.items():
            print(f"  {k:<20} {val:>14.6g} {'' if k == 'replans' else 's'}")
    if args.csv:
        import numpy as np

        cols = ("t", "z", "w", "w_dot", "z_d", "w_d", "w_dot_d", "f_buoyancy_cmd", "f_thrust_cmd", "f_buoyancy",
                "f_thrust", "d", "s")
        head = ("t_s,z_m,w_m_per_s,w_dot_m_per_s2,z_d_m,w_d_m_per_s,w_dot_d_m_per_s2,f_buoyancy_cmd_N,"
                "f_thrust_cmd_N,f_buoyancy_N,f_thrust_N,d_N,s_m_per_s")
        np.savetxt(args.csv, np.column_stack([getattr(res, c) for c in cols]), delimiter=",", fmt="%.12g",
                   comments="", header=head)
    if args.plot:
        from . import figures

        for p in figures.tracking_figures(res, traj, args.plot, "", (5, 6, 7), f"({args.actuators} actuators)"):
            print(f"wrote {p}")
    return 0


def cmd_figures(args) -> int:
    from . import figures

    v = vehicle_from_args(args)
    paths = figures.paper_figures(args.out, v, args.z_from, args.z_to)
    print(f"wrote {len(paths)} figures to {args.out}/: " + ", ".join(p.name for p in paths))
    return 0


def cmd_verify(args) -> int:
    from . import verify
    from .planner import plan

    v = vehicle_from_args(args)
    ref = plan(v, args.z_from, args.z_to)
    print(f"hugtot verify {args.z_from:g} m -> {args.z_to:g} m: CasADi + IPOPT, RK4 multiple shooting "
          f"(N in the buoyancy phase, N/4 in the thruster phase)")
    print(f"  closed form: t3 = {ref.t3:.6f} s, t4 = {ref.t4:.6f} s, t5 = {ref.t5:.9f} s")
    print(f"  {'N':>6} {'T numeric (s)':>16} {'T - t5 (s)':>12} {'t3 numeric':>12} {'t4 numeric':>12} {'solve (s)':>10}")
    faster = False
    for n in args.nodes:
        r = verify.solve(v, args.z_from, args.z_to, n)
        flag = "" if r.status == "solved" else f"  ({r.status})"
        print(f"  {n:>6} {r.t_numeric:>16.9f} {r.difference:>12.3e} {r.t3_numeric:>12.6f} {r.t4_numeric:>12.6f} "
              f"{r.solve_seconds:>10.2f}{flag}")
        faster |= r.status == "solved" and r.difference < -1e-6
    if faster:
        print("  a numerical solution is faster than the closed form: the policy would not be optimal", file=sys.stderr)
        return 1
    return 0


def _range(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a range A:B: {text!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise argparse.ArgumentTypeError(f"need finite 0 < A < B: {text!r}")
    return lo, hi


def cmd_size(args) -> int:
    from .sizing import VARY, size

    v = vehicle_from_args(args)
    r = size(v, args.z_from, args.z_to, args.deadline, args.vary)
    unit = VARY[args.vary].split(", ")[-1].split(" ")[0]
    if r.value is None:
        print(f"no {args.vary} reaches {args.z_to:g} m by {args.deadline:g} s: the fastest arrival over "
              f"{r.searched[0]:.3g}..{r.searched[1]:.3g} {unit} is {r.best_arrival:.6f} s")
        return 1
    print(f"smallest {args.vary} for {args.z_from:g} m -> {args.z_to:g} m by {args.deadline:g} s: "
          f"{r.value:.6g} {unit} (arrival {r.arrival:.6f} s)")
    return 0


def cmd_sweep(args) -> int:
    import numpy as np

    from .sizing import sweep_figure

    v = vehicle_from_args(args)
    F = np.linspace(*args.f_max_range, args.n)
    T = np.linspace(*args.ramp_time, args.n)
    path = sweep_figure(v, args.z_from, args.z_to, F, T, args.out, deadline=args.deadline)
    print(f"wrote {path}")
    return 0


def _add_move_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--from", dest="z_from", type=_finite, required=True, metavar="Z0", help="start depth, m (down positive)")
    p.add_argument("--to", dest="z_to", type=_finite, required=True, metavar="Z5", help="target depth, m (down positive)")
    _add_vehicle_options(p)


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="hugtot", description="Exact time-optimal depth control of hybrid underwater gliders (SI units).")
    sub = ap.add_subparsers(dest="cmd", required=True, parser_class=_Parser)
    p = sub.add_parser("plan", help="plan the time-optimal move between two depths")
    _add_move_options(p)
    p.add_argument("--method", choices=("exact", "paper"), default="exact",
                   help="exact closed form (default) or the paper's approximate recipe")
    p.add_argument("--backend", choices=("numpy", "c"), default="numpy", help="generated Python (default) or C")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument("--csv", type=pathlib.Path, metavar="FILE", help="write the sampled trajectory (t, z, w, w_dot, forces)")
    p.add_argument("--dt", type=_finite, default=0.1, metavar="DT", help="sampling step of --csv, s (default 0.1)")
    p.add_argument("--plot", type=pathlib.Path, metavar="FILE.png", help="draw force, depth, velocity, acceleration")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("simulate", help="track the plan with the sliding mode controller in closed loop")
    _add_move_options(p)
    p.add_argument("--method", choices=("exact", "paper"), default="exact", help="which plan to track")
    p.add_argument("--disturbance", metavar="EXPR", help="disturbance force in N as an expression of t in s, "
                                                          "e.g. '0.2*sin(2*t/pi)' (the paper's Simulation 2)")
    p.add_argument("--actuators", choices=("ideal", "limited"), default="ideal",
                   help="ideal as in the paper, or with saturation and the buoyancy engine's rate limits")
    p.add_argument("--lambda", dest="lam", type=_finite, default=2.0, metavar="L", help="SMC lambda, 1/s (default 2)")
    p.add_argument("--phi", type=_finite, default=0.1, help="SMC boundary layer, m/s (default 0.1)")
    p.add_argument("--D", type=_finite, default=2.0, help="disturbance bound in the SMC gain, N (default 2)")
    p.add_argument("--eta", type=_finite, default=0.01, help="SMC reaching margin, m/s^2 (default 0.01)")
    p.add_argument("--t-end", dest="t_end", type=_finite, metavar="T", help="end of the simulation, s "
                                                                             "(default t5 + max(10 s, 20 %%))")
    p.add_argument("--dt", type=_finite, default=0.01, help="integration step, s (default 0.01)")
    p.add_argument("--replan-every", type=_finite, metavar="T", help="replan from the measured state every T s")
    p.add_argument("--replan-policy", choices=("no_later", "always"), default="no_later",
                   help="take only replans that do not delay the arrival (default), or every replan")
    p.add_argument("--json", action="store_true", help="print the metrics as one JSON object")
    p.add_argument("--csv", type=pathlib.Path, metavar="FILE", help="write the time series")
    p.add_argument("--plot", type=pathlib.Path, metavar="DIR", help="write tracking, error and input figures")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("verify", help="solve the minimum-time problem numerically (CasADi) beside the closed form")
    _add_move_options(p)
    p.add_argument("--nodes", type=int, nargs="+", default=[50, 100, 200, 400], metavar="N",
                   help="shooting intervals in the buoyancy phase (default 50 100 200 400)")
    p.set_defaults(func=cmd_verify)

    p = sub.add_parser("size", help="smallest f_max, buoyancy rate or thruster force that meets a deadline")
    p.add_argument("--from", dest="z_from", type=_finite, default=0.0, metavar="Z0", help="start depth, m (default 0)")
    p.add_argument("--to", dest="z_to", type=_finite, required=True, metavar="Z5", help="target depth, m")
    p.add_argument("--deadline", type=_finite, required=True, metavar="T", help="arrival deadline, s")
    p.add_argument("--vary", choices=("f_max", "c", "f_min"), required=True,
                   help="f_max (N), c (N/s, sets c_up = c_down) or f_min (its magnitude, N)")
    _add_vehicle_options(p)
    p.set_defaults(func=cmd_size)

    p = sub.add_parser("sweep", help="contour plot of the arrival time over f_max and ramp time")
    p.add_argument("--from", dest="z_from", type=_finite, default=0.0, metavar="Z0", help="start depth, m (default 0)")
    p.add_argument("--to", dest="z_to", type=_finite, required=True, metavar="Z5", help="target depth, m")
    p.add_argument("--f-max", dest="f_max_range", type=_range, required=True, metavar="A:B",
                   help="range of the largest net buoyancy force, N")
    p.add_argument("--ramp-time", type=_range, required=True, metavar="C:D",
                   help="range of the buoyancy ramp time f_max/c, s (c_up = c_down = c)")
    p.add_argument("--n", type=int, default=60, help="grid points per axis (default 60)")
    p.add_argument("--deadline", type=_finite, metavar="T", help="draw the contour of this arrival time, s")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="FILE.png", help="output figure")
    _add_vehicle_options(p, skip=("f_max", "c_up", "c_down"))  # those are the swept axes
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("figures", help="write the paper's figures (2, 5-10) and the exact-vs-paper comparison")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR", help="output directory")
    p.add_argument("--from", dest="z_from", type=_finite, default=0.0, metavar="Z0", help="start depth, m (default 0)")
    p.add_argument("--to", dest="z_to", type=_finite, default=40.0, metavar="Z5", help="target depth, m (default 40)")
    _add_vehicle_options(p)
    p.set_defaults(func=cmd_figures)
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
