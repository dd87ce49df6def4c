"""The hugtot command line, for people and for scripts. SI units: m (depth, positive down), s, m/s, N, N/s, kg.

The same conventions hold for every subcommand:

* ``--from`` is the start depth and defaults to 0 m; ``--to`` is the target depth. Depths and moves lie in
  the planner's tested range: depths within +-11000 m (the deepest ocean), a move 0 m or 1 nm to 11000 m.
* ``--json`` prints one JSON object on stdout instead of the table; NaN and Infinity are never printed
  (a result that is not finite is an error).
* ``--out FILE`` writes the command's data as CSV, ``--plot FILE`` its figure as PNG; ``-`` is stdout, which
  then carries nothing else. Commands that write many files (``figures``, ``export-c``) take a directory.
* Exit status: 0 done; 1 a definite negative answer (``size``: no value in the tested range gives the
  deadline, or every value does; ``verify``: a numerical solution beat the closed form); 2 bad input or a
  failure, with one line on stderr and never a traceback. A pipe closed early (``| head``) ends quietly, 0.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import pathlib
import re
import sys

from . import __version__
from .errors import HugtotError, ParameterError
from .montecarlo import DEFAULT_ERRORS
from .vehicle import PAPER_VEHICLE, PARAMETERS, TESTED_RANGE, Vehicle

DEPTH_LIMIT = TESTED_RANGE["depth"][1]  # m: the deepest ocean
MIN_MOVE = TESTED_RANGE["distance"][0]  # m: the planner's shortest move (a nanometre)
MAX_ROWS = 1_000_000  # rows of `plan --out` (about 80 MB of CSV)
MAX_GRID = 1000  # points per axis of `sweep`
STDOUT = "-"


class UsageError(Exception):
    pass


class ResultError(HugtotError):
    """A result that is not finite: never printed."""


class _Exit(Exception):
    def __init__(self, status):
        self.status = status


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors, no sys.exit, and negative numbers in any notation taken as values."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse takes "-1e4" for an option (its pattern knows only -1 and -1.5): --f-min -1e4 must work
        # and so must a range that starts below zero: --f-max-error -0.1:0.05
        num = r"(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?"
        self._negative_number_matcher = re.compile(rf"^-{num}(:-?{num})?$|^-(inf|infinity|nan)$", re.I)

    def error(self, message):  # one line, exit 2 (argparse would print the usage too)
        raise UsageError(message)

    def exit(self, status=0, message=None):  # --help, --version: printed already
        if message:
            sys.stderr.write(message)
        raise _Exit(status)


# ----------------------------------------------------------------------------------------------- argument types
def _finite(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"not finite: {text!r}")
    return v


def _depth(text: str) -> float:
    v = _finite(text)
    if not abs(v) <= DEPTH_LIMIT:
        raise argparse.ArgumentTypeError(f"a depth must lie within +-{DEPTH_LIMIT:g} m (the tested range): {text!r}")
    return v


def _range(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a range A:B: {text!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise argparse.ArgumentTypeError(f"need finite 0 < A < B: {text!r}")
    return lo, hi


def _grid_points(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if not 2 <= n <= MAX_GRID:
        raise argparse.ArgumentTypeError(f"must be an integer from 2 to {MAX_GRID}: {text!r}")
    return n


# ----------------------------------------------------------------------------------------------- checks
def check_move(z_from: float, z_to: float) -> None:
    """A move of 0 m, or of MIN_MOVE up to the planner's tested distance."""
    hi = TESTED_RANGE["distance"][1]
    d = abs(z_to - z_from)
    if d != 0.0 and not MIN_MOVE <= d <= hi:
        raise ParameterError("--to", f"equal to --from or {MIN_MOVE:g} to {hi:g} m away from it; it is {d:.6g} m away",
                             z_to)


def require_finite(values: dict, what: str) -> dict:
    """values, if every number in it is finite (None is allowed: an empty window); else ResultError."""
    for key, val in values.items():
        if isinstance(val, float) and not math.isfinite(val):
            raise ResultError(f"{what}: {key} = {val} is not finite (the input is beyond what hugtot can compute)")
    return values


# ----------------------------------------------------------------------------------------------- output
def _stdout_users(args) -> list[str]:
    users = [f"--{k}" for k in ("out", "plot") if getattr(args, k, None) == STDOUT]
    return users + (["--json"] if getattr(args, "json", False) and users else [])


def _check_outputs(args) -> None:
    users = _stdout_users(args)
    if len(users) > 1:
        raise UsageError(f"{' and '.join(users)} cannot share stdout: give a file to all but one of them")
    for opt, wrong, right in (("out", ".png", "--plot"), ("plot", ".csv", "--out")):
        path = getattr(args, opt, None)
        if path and path != STDOUT and path.lower().endswith(wrong):
            raise UsageError(f"--{opt} writes {'CSV data' if opt == 'out' else 'a PNG figure'}; "
                             f"for {path!r} use {right}")


def _summary_to_stdout(args) -> bool:
    """The table or JSON goes to stdout unless --out - or --plot - has it."""
    return not _stdout_users(args)


@contextlib.contextmanager
def _text_out(path: str):
    if path == STDOUT:
        yield sys.stdout
        sys.stdout.flush()
    else:
        with open(path, "w", newline="") as fh:
            yield fh


def _write_csv(path: str, header: str, columns) -> None:
    import numpy as np

    with _text_out(path) as fh:
        np.savetxt(fh, np.column_stack(columns), delimiter=",", fmt="%.17g", comments="", header=header)


def _print_json(obj) -> None:
    print(json.dumps(obj, allow_nan=False))


# ----------------------------------------------------------------------------------------------- vehicle
def _add_vehicle_options(p: argparse.ArgumentParser, skip=()) -> None:
    p.add_argument("--vehicle", default="paper", metavar="paper|FILE.toml",
                   help="the paper's vehicle (default) or a TOML file with a [vehicle] table: a, b, f_max, f_min, "
                        "c_up, c_down (SI units) and optional name, notes (see examples/vehicles/paper.toml)")
    for name, (desc, _) in PARAMETERS.items():
        if name in skip:
            continue
        p.add_argument("--" + name.replace("_", "-"), dest=name, type=_finite, metavar="X",
                       help=f"override {desc}")


def vehicle_from_args(args) -> Vehicle:
    base = PAPER_VEHICLE if args.vehicle == "paper" else Vehicle.from_toml(args.vehicle)
    return base.replace(**{k: getattr(args, k, None) for k in PARAMETERS})  # Vehicle() enforces the range


def _add_move_options(p: argparse.ArgumentParser, to_default=None) -> None:
    p.add_argument("--from", dest="z_from", type=_depth, default=0.0, metavar="Z0",
                   help="start depth, m, positive down (default 0)")
    if to_default is None:
        p.add_argument("--to", dest="z_to", type=_depth, required=True, metavar="Z5",
                       help="target depth, m, positive down")
    else:
        p.add_argument("--to", dest="z_to", type=_depth, default=to_default, metavar="Z5",
                       help=f"target depth, m, positive down (default {to_default:g})")


def _add_json(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--json", action="store_true", help=f"print {what} as one JSON object instead of the table")


def _add_out(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--out", metavar="FILE.csv", help=f"write {what} as CSV ('-': stdout)")
    p.add_argument("--csv", dest="out", help=argparse.SUPPRESS)  # the earlier name of --out


def _add_plot(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--plot", metavar="FILE.png", help=f"draw {what} as a PNG figure ('-': stdout)")


# ----------------------------------------------------------------------------------------------- plan
PLAN_LABELS = {"t1": "end of buoyancy ramp-up", "t2": "end of segment 2 (eq. 49)", "t3": "buoyancy reversal",
               "t4": "neutral buoyancy, thruster on", "t5": "arrival", "z1": "depth at t1", "z3": "reversal depth",
               "z4": "depth at t4", "w1": "velocity at t1", "w3": "velocity at t3", "w4": "velocity at t4"}


def _table(traj) -> str:
    unit = {"t": "s", "z": "m", "w": "m/s"}
    rows = [("regime", traj.regime, ""), ("direction", {1: "descent", -1: "ascent", 0: "none"}[traj.direction], "")]
    for key, label in PLAN_LABELS.items():
        if key == "t2" and traj.method != "paper":
            continue
        rows.append((f"{key}  {label}", f"{getattr(traj, key):.6f}", unit[key[0]]))
    rows.append(("peak buoyancy force", f"{traj.peak_force:.6f}", "N"))
    if traj.method == "paper":
        rows.append(("stop under exact dynamics", f"{traj.z5_exact_dynamics:.6f}", "m"))
        rows.append(("  at", f"{traj.t5_exact_dynamics:.6f}", "s"))
    width = max(len(r[0]) for r in rows)
    name = f", vehicle {traj.vehicle.name!r}" if traj.vehicle.name else ""
    head = f"hugtot plan {traj.z0:g} m -> {traj.z5:g} m ({traj.method} method, {traj.backend} backend{name})"
    return "\n".join([head] + [f"  {a:<{width}}  {b:>14} {c}".rstrip() for a, b, c in rows])


def cmd_plan(args) -> int:
    from .planner import plan

    v = vehicle_from_args(args)
    check_move(args.z_from, args.z_to)
    if not args.dt > 0:
        raise ParameterError("--dt", "a sampling step > 0 s", args.dt)
    traj = plan(v, args.z_from, args.z_to, method=args.method, backend=args.backend)
    result = require_finite({**traj.as_dict(), "t5_exact_dynamics": traj.t5_exact_dynamics}, "the plan")
    if args.out and (traj.t5 + args.dt) / args.dt > MAX_ROWS:
        raise ParameterError("--dt", f"at least t5 / {MAX_ROWS:,} = {traj.t5 / MAX_ROWS:.6g} s (at most {MAX_ROWS:,} "
                                     f"rows)", args.dt)
    if _summary_to_stdout(args):
        if args.json:
            del result["t5_exact_dynamics"]
            _print_json(result)
        else:
            print(_table(traj))
    if args.out:
        import numpy as np

        t = np.arange(0.0, traj.t5 + args.dt, args.dt)
        _write_csv(args.out, "t_s,z_m,w_m_per_s,w_dot_m_per_s2,f_buoyancy_N,f_thrust_N", [t, *traj.sample(t)])
    if args.plot:
        from . import figures

        figures.plan_figure(traj, args.plot)
    return 0


# ----------------------------------------------------------------------------------------------- simulate
SIM_UNITS = {"max_abs_ez": "m", "max_abs_ew": "m/s", "max_abs_ea": "m/s^2", "buoyancy_hold_min": "N",
             "buoyancy_hold_max": "N", "thrust_after_min": "N", "thrust_after_max": "N", "final_z": "m",
             "settle_time": "s", "thruster_impulse": "N s", "buoyancy_saturated_s": "s", "buoyancy_slew_s": "s",
             "thrust_saturated_s": "s", "replans": "", "overshoot": "m", "cruise_thruster_impulse": "N s"}
SIM_COLUMNS = (("t", "t_s"), ("z", "z_m"), ("w", "w_m_per_s"), ("w_dot", "w_dot_m_per_s2"), ("z_d", "z_d_m"),
               ("w_d", "w_d_m_per_s"), ("w_dot_d", "w_dot_d_m_per_s2"), ("f_buoyancy_cmd", "f_buoyancy_cmd_N"),
               ("f_thrust_cmd", "f_thrust_cmd_N"), ("f_buoyancy", "f_buoyancy_N"), ("f_thrust", "f_thrust_N"),
               ("d", "d_N"), ("s", "s_m_per_s"))


def cmd_simulate(args) -> int:
    from .closed_loop import METRIC_KEYS, Gains, simulate
    from .planner import plan

    v = vehicle_from_args(args)
    check_move(args.z_from, args.z_to)
    gains = Gains(lam=args.lam, phi=args.phi, D=args.D, eta=args.eta)
    traj = plan(v, args.z_from, args.z_to, method=args.method)
    try:  # the true plant: the nominal vehicle, with the --plant-* values given
        plant = v.replace(**{k: getattr(args, "plant_" + k) for k in PARAMETERS})
    except ParameterError as e:
        raise ParameterError("--plant-" + e.parameter.replace("_", "-"), e.valid, e.value) from None
    res = simulate(v, traj, gains=gains, disturbance=args.disturbance, actuators=args.actuators, t_end=args.t_end,
                   dt=args.dt, replan_every=args.replan_every, replan_policy=args.replan_policy, plant=plant,
                   assist=args.assist, controller=args.controller)
    result = require_finite({**{k: res.metrics[k] for k in METRIC_KEYS}, **res.limits}, "the simulation")
    online = res.mode is not None
    if _summary_to_stdout(args):
        if args.json:
            _print_json(result)
        else:
            how = f"online controller, assist {args.assist}" if online else "SMC"
            print(f"hugtot simulate {traj.z0:g} m -> {traj.z5:g} m ({args.method} plan, {args.actuators} actuators, "
                  f"{how})")
            for k, val in result.items():
                shown = "n/a" if val is None else f"{val:.6g}"
                print(f"  {k:<24} {shown:>14} {SIM_UNITS[k]}")
    if args.out:
        # the online controller has no sliding variable; it has a mode and a disturbance estimate instead
        cols = [c for c in SIM_COLUMNS if not (online and c[0] == "s")]
        data = [getattr(res, c) for c, _ in cols]
        if online:
            from .controller import MODES

            code = {name: k for k, name in MODES.items()}
            cols += [("mode", "mode_" + "_".join(f"{k}{MODES[k]}" for k in sorted(MODES))), ("d_hat", "d_hat_N")]
            data += [[code[m] for m in res.mode], res.d_hat]
        _write_csv(args.out, ",".join(h for _, h in cols), data)
    if args.plot:
        from . import figures

        figures.simulation_figure(res, traj, args.plot, f"{args.actuators} actuators, disturbance "
                                                        f"{args.disturbance or '0'} N", phi=gains.phi)
    return 0


# ----------------------------------------------------------------------------------------------- verify
def cmd_verify(args) -> int:
    from . import verify
    from .planner import plan

    v = vehicle_from_args(args)
    check_move(args.z_from, args.z_to)
    ref = plan(v, args.z_from, args.z_to)
    closed = require_finite({"t3": ref.t3, "t4": ref.t4, "t5": ref.t5}, "the closed form")
    runs = []
    for n in args.nodes:
        r = verify.solve(v, args.z_from, args.z_to, n)
        row = {"nodes": n, "status": r.status, "t_numeric": r.t_numeric, "difference": r.difference,
               "t3_numeric": r.t3_numeric, "t4_numeric": r.t4_numeric, "solve_seconds": r.solve_seconds}
        if r.status == "solved":
            require_finite(row, f"the numerical solution with N = {n}")
        else:  # the last iterate of a failed solve is no result: shown as n/a
            row.update({k: None for k, x in row.items() if isinstance(x, float) and not math.isfinite(x)})
        runs.append(row)
    faster = any(r["status"] == "solved" and r["difference"] < -1e-6 for r in runs)
    if args.json:
        _print_json({"z_from": args.z_from, "z_to": args.z_to, "closed_form": closed, "runs": runs,
                     "faster_than_closed_form": faster})
    else:
        fmt = lambda x, spec: "n/a" if x is None else format(x, spec)  # noqa: E731
        print(f"hugtot verify {args.z_from:g} m -> {args.z_to:g} m: CasADi + IPOPT, RK4 multiple shooting "
              f"(N in the buoyancy phase, N/4 in the thruster phase)")
        print(f"  closed form: t3 = {ref.t3:.6f} s, t4 = {ref.t4:.6f} s, t5 = {ref.t5:.9f} s")
        print(f"  {'N':>6} {'T numeric (s)':>16} {'T - t5 (s)':>12} {'t3 numeric':>12} {'t4 numeric':>12} "
              f"{'solve (s)':>10}")
        for r in runs:
            flag = "" if r["status"] == "solved" else f"  ({r['status']})"
            print(f"  {r['nodes']:>6} {fmt(r['t_numeric'], '16.9f')} {fmt(r['difference'], '12.3e')} "
                  f"{fmt(r['t3_numeric'], '12.6f')} {fmt(r['t4_numeric'], '12.6f')} {fmt(r['solve_seconds'], '10.2f')}"
                  f"{flag}")
    if faster:
        print("hugtot: a numerical solution is faster than the closed form: the policy would not be optimal",
              file=sys.stderr)
        return 1
    return 0


# ----------------------------------------------------------------------------------------------- size
def cmd_size(args) -> int:
    from .sizing import VARY, size

    v = vehicle_from_args(args)
    check_move(args.z_from, args.z_to)
    r = size(v, args.z_from, args.z_to, args.deadline, args.vary)
    unit = VARY[args.vary].split(", ")[-1].split(" ")[0]
    lo, hi = r.searched
    result = require_finite({"vary": args.vary, "unit": unit, "status": r.status, "value": r.value,
                             "arrival": r.arrival, "deadline": args.deadline, "searched": None,
                             "best_arrival": r.best_arrival, "slowest_arrival": r.slowest_arrival,
                             "searched_low": lo, "searched_high": hi}, "the sizing")
    result["searched"] = [result.pop("searched_low"), result.pop("searched_high")]
    move = f"{args.z_from:g} m -> {args.z_to:g} m by {args.deadline:g} s"
    span = f"the tested range {lo:.6g}..{hi:.6g} {unit}"
    if args.json:
        _print_json(result)
    elif r.status == "found":
        print(f"smallest {args.vary} for {move}: {r.value:.6g} {unit} (arrival {r.arrival:.6f} s), searched in {span}")
    elif r.status == "none":
        print(f"no {args.vary} in {span} gives {move}: the fastest arrival, at {hi:.6g} {unit}, is "
              f"{r.best_arrival:.6f} s")
    else:
        print(f"every {args.vary} in {span} gives {move}: even {lo:.6g} {unit} arrives at {r.slowest_arrival:.6f} s; "
              f"the smallest sufficient value lies below the tested range")
    return 0 if r.status == "found" else 1


# ----------------------------------------------------------------------------------------------- sweep
def cmd_sweep(args) -> int:
    import numpy as np

    from .planner import plan
    from .sizing import sweep, sweep_figure

    v = vehicle_from_args(args)
    check_move(args.z_from, args.z_to)
    if args.deadline is not None and not args.deadline > 0:
        raise ParameterError("--deadline", "an arrival time > 0 s", args.deadline)
    F, T, t5 = sweep(v, args.z_from, args.z_to, np.geomspace(*args.f_max_range, args.n),
                     np.geomspace(*args.ramp_time, args.n))
    if not np.all(np.isfinite(t5)):
        raise ResultError("the sweep: an arrival time is not finite")
    own = plan(v, args.z_from, args.z_to).t5
    result = {"z_from": args.z_from, "z_to": args.z_to, "f_max": list(args.f_max_range),
              "ramp_time": list(args.ramp_time), "n": args.n, "t5_min": float(t5.min()), "t5_max": float(t5.max()),
              "vehicle_t5": own, "deadline": args.deadline,
              "deadline_met_at": None if args.deadline is None else int(np.count_nonzero(t5 <= args.deadline))}
    if _summary_to_stdout(args):
        if args.json:
            _print_json(result)
        else:
            print(f"hugtot sweep {args.z_from:g} m -> {args.z_to:g} m over f_max {args.f_max_range[0]:g}..."
                  f"{args.f_max_range[1]:g} N and ramp time {args.ramp_time[0]:g}...{args.ramp_time[1]:g} s "
                  f"({args.n} x {args.n} plans, log-spaced)")
            print(f"  arrival t5 from {t5.min():.6f} s to {t5.max():.6f} s; this vehicle: {own:.6f} s")
            if args.deadline is not None:
                print(f"  deadline {args.deadline:g} s met at {result['deadline_met_at']} of {t5.size} grid points")
    if args.out:
        _write_csv(args.out, "f_max_N,ramp_time_s,c_N_per_s,t5_s", [F.ravel(), T.ravel(), (F / T).ravel(), t5.ravel()])
    if args.plot:
        sweep_figure(v, args.z_from, args.z_to, F, T, t5, args.plot, deadline=args.deadline)
    return 0


# ----------------------------------------------------------------------------------------------- campaign
def _error_text(lo: float, hi: float) -> str:
    return f"{100 * lo:+g}..{100 * hi:+g} %"


CAMPAIGN_OPTIONS = {k: "--" + k.replace("_", "-") for k in ("a_error", "b_error", "f_max_error", "rate_error",
                                                              "disturbance_bound", "dt", "t_end", "runs", "seed",
                                                              "workers")} | {"z_from": "--from", "z_to": "--to"}


def cmd_campaign(args) -> int:
    from .montecarlo import BARS, campaign

    v = vehicle_from_args(args)
    check_move(args.z_from, args.z_to)
    try:
        res = campaign(v, args.z_from, args.z_to, runs=args.runs, seed=args.seed, assist=args.assist,
                       a_error=args.a_error, b_error=args.b_error, f_max_error=args.f_max_error,
                       rate_error=args.rate_error, disturbance_bound=args.disturbance_bound, dt=args.dt,
                       t_end=args.t_end, workers=args.workers, progress=args.progress)
    except ParameterError as e:  # the API's names, as the options that set them
        if e.parameter in CAMPAIGN_OPTIONS:
            raise ParameterError(CAMPAIGN_OPTIONS[e.parameter], e.valid, e.value) from None
        raise
    s = res.summary
    if _summary_to_stdout(args):
        if args.json:
            print(res.to_json())
        else:
            d = s["dispersions"]
            print(f"hugtot campaign {args.z_from:g} m -> {args.z_to:g} m: {s['runs']} runs, seed {s['seed']}, assist "
                  f"{s['assist']}, vehicle {v.name or 'custom'} ({res.elapsed:.1f} s)")
            print(f"  dispersions   a {_error_text(*d['a_error'])}, b {_error_text(*d['b_error'])}, f_max "
                  f"{_error_text(*d['f_max_error'])}, rates {_error_text(*d['rate_error'])}, |d| <= "
                  f"{d['disturbance_bound']:.6g} N")
            print(f"  settled       {100 * s['settled_share']:6.2f} %   within 1 cm from a time on to the end")
            print(f"  hold the bars {100 * s['holds_share']:6.2f} %   settle <= {BARS[s['assist']]:g} x reference, "
                  "overshoot <= 2 cm, final <= 5 mm" + (", cruise thrust <= 0.05 N s" if s["assist"] == "none" else ""))
            if s["failed_runs"]:
                from .montecarlo import failure_message

                codes = sorted({r["code"] for r in res.runs if r["code"]})
                print(f"  failed        {s['failed_runs']} run(s): " + "; ".join(f"code {c}, {failure_message(c)}"
                                                                         for c in codes))
            print(f"  {'':<26} {'p50':>11} {'p95':>11} {'max':>11}")
            for key, label, unit in (("settle_ratio", "settle time / reference", "1"), ("overshoot", "overshoot", "m"),
                                     ("thruster_impulse", "thruster impulse", "N s"),
                                     ("cruise_thruster_impulse", "  of it in the cruise", "N s")):
                st = s[key]
                row = " ".join(f"{st[q]:11.5g}" for q in ("p50", "p95", "max")) if st else f"{'n/a':>11}"
                print(f"  {label:<26} {row} {unit}")
            w = s["worst"]
            how = "never settles" if w["settle_time"] is None else (
                f"settles at {w['settle_time']:.2f} s = {w['settle_ratio']:.4f} x its reference "
                f"{w['reference_t5']:.2f} s")
            print(f"  worst run     {w['run']}: {how}, overshoot {w['overshoot']:.4g} m; disturbance "
                  f"{w['disturbance']} N")
    if args.out:
        with _text_out(args.out) as fh:
            res.write_csv(fh)
    if args.plot:
        paths = res.plot(args.plot)
        if _summary_to_stdout(args) and not args.json:
            print(f"  wrote {', '.join(p.name for p in paths)} to {args.plot}/")
    return 0


def _fraction_or_range(text: str):
    from .montecarlo import error_range

    try:
        return error_range("error", text)
    except ParameterError as exc:
        raise argparse.ArgumentTypeError(f"{exc.valid}: {text!r}") from None


def _count(lo: int, hi: int):
    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if not lo <= n <= hi:
            raise argparse.ArgumentTypeError(f"must be an integer from {lo:,} to {hi:,}: {text!r}")
        return n

    return parse


# ----------------------------------------------------------------------------------------------- files
def cmd_figures(args) -> int:
    from . import figures

    v = vehicle_from_args(args)
    check_move(args.z_from, args.z_to)
    paths = figures.paper_figures(args.dir, v, args.z_from, args.z_to)
    if args.json:
        _print_json({"dir": str(args.dir), "files": [str(p) for p in paths]})
    else:
        print(f"wrote {len(paths)} figures to {args.dir}/: " + ", ".join(p.name for p in paths))
    return 0


def cmd_export_c(args) -> int:
    from . import ckit

    if args.dir == STDOUT:
        if args.json:
            raise UsageError("export-c - writes a tar archive to stdout: --json cannot share it")
        ckit.write_tar(sys.stdout.buffer)
        return 0
    paths = ckit.export(args.dir)
    if args.json:
        _print_json({"dir": str(args.dir), "files": [p.relative_to(args.dir).as_posix() for p in paths]})
    else:
        print(f"wrote the C kit ({len(paths)} files) to {args.dir}/; build it with: cmake -S {args.dir} -B build && "
              f"cmake --build build")
    return 0


# ----------------------------------------------------------------------------------------------- parser
def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="hugtot", description="Exact time-optimal depth control of hybrid underwater gliders. SI units: "
                                            "m (depth, positive down), s, m/s, N, N/s, kg, kg/m.",
                 epilog="--from defaults to 0 m everywhere; --json prints one JSON object; --out FILE writes CSV "
                        "data and --plot FILE a PNG figure, '-' meaning stdout. Exit status 0 done, 1 a negative "
                        "answer (size, verify), 2 bad input (one line on stderr).")
    ap.add_argument("--version", action="version", version=f"hugtot {__version__}")
    sub = ap.add_subparsers(dest="cmd", metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser("plan", help="plan the time-optimal move between two depths")
    _add_move_options(p)
    p.add_argument("--method", choices=("exact", "paper"), default="exact",
                   help="exact closed form (default) or the paper's approximate recipe")
    p.add_argument("--backend", choices=("numpy", "c"), default="numpy", help="generated Python (default) or C")
    _add_json(p, "the plan")
    _add_out(p, "the sampled plan (t, z, w, w_dot, forces)")
    p.add_argument("--dt", type=_finite, default=0.1, metavar="DT", help="sampling step of --out, s (default 0.1)")
    _add_plot(p, "force, depth, velocity and acceleration (the paper's Figure 2)")
    _add_vehicle_options(p)
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("simulate", help="the move in closed loop: the paper's SMC tracking the plan (ideal actuators), "
                                        "or the online controller against a true plant (limited actuators)")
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
    p.add_argument("--t-end", dest="t_end", type=_finite, metavar="T",
                   help="end of the simulation, s (default t5 + max(10 s, 20 %%))")
    p.add_argument("--dt", type=_finite, default=0.01,
                   help="integration step, s (default 0.01; at most 1,000,000 steps, and within RK4's stability "
                        "limit for the gains)")
    p.add_argument("--controller", choices=("smc", "online"),
                   help="the paper's SMC tracking the plan, or hugtot's online controller replanning every step "
                        "(default: online with limited actuators, smc with ideal ones)")
    p.add_argument("--assist", choices=("none", "thruster"), default="none",
                   help="online controller: the thruster only brakes and holds at the end (none, default), or "
                        "also takes the disturbance against the move (thruster)")
    for name, (desc, _) in PARAMETERS.items():
        p.add_argument("--plant-" + name.replace("_", "-"), dest="plant_" + name, type=_finite, metavar="X",
                       help=f"the true plant's {desc} (default: the nominal vehicle's)")
    p.add_argument("--replan-every", type=_finite, metavar="T",
                   help="replan from the measured state every T s (T >= dt)")
    p.add_argument("--replan-policy", choices=("no_later", "always"), default="no_later",
                   help="take only replans that do not delay the arrival (default), or every replan")
    _add_json(p, "the metrics")
    _add_out(p, "the time series (state, reference, commands, forces, disturbance, s)")
    _add_plot(p, "tracking, errors, the inputs with their limits, the disturbance and s")
    _add_vehicle_options(p)
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("verify", help="solve the minimum-time problem numerically (CasADi) beside the closed form")
    _add_move_options(p)
    p.add_argument("--nodes", type=int, nargs="+", default=[50, 100, 200, 400], metavar="N",
                   help="shooting intervals in the buoyancy phase (default 50 100 200 400)")
    _add_json(p, "the closed form and the numerical solutions")
    _add_vehicle_options(p)
    p.set_defaults(func=cmd_verify)

    p = sub.add_parser("size", help="smallest f_max, buoyancy rate or thruster force that meets a deadline")
    _add_move_options(p)
    p.add_argument("--deadline", type=_finite, required=True, metavar="T", help="arrival deadline, s")
    p.add_argument("--vary", choices=("f_max", "c", "f_min"), required=True,
                   help="f_max (N), c (N/s, sets c_up = c_down) or f_min (its magnitude, N); searched inside the "
                        "tested range only")
    _add_json(p, "the answer")
    _add_vehicle_options(p)
    p.set_defaults(func=cmd_size)

    p = sub.add_parser("sweep", help="arrival time over a grid of f_max and ramp time, with the deadline's contour")
    _add_move_options(p)
    p.add_argument("--f-max", dest="f_max_range", type=_range, required=True, metavar="A:B",
                   help="range of the largest net buoyancy force, N (inside 0.01:10000)")
    p.add_argument("--ramp-time", type=_range, required=True, metavar="C:D",
                   help="range of the buoyancy ramp time f_max/c, s, with c_up = c_down = c (inside 0.1:3600)")
    p.add_argument("--n", type=_grid_points, default=60, help=f"grid points per axis, 2 to {MAX_GRID} (default 60)")
    p.add_argument("--deadline", type=_finite, metavar="T", help="draw and label the contour of this arrival time, s")
    _add_json(p, "a summary")
    _add_out(p, "the grid (f_max, ramp time, c, t5)")
    _add_plot(p, "the contours of t5 with the deadline and the vehicle")
    _add_vehicle_options(p, skip=("f_max", "c_up", "c_down"))  # those are the swept axes
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("campaign", help="Monte Carlo: the online controller in closed loop over drawn model errors "
                                        "and disturbances, summarised")
    _add_move_options(p)
    p.add_argument("--runs", type=_count(1, 1_000_000), default=1000, help="closed-loop runs (default 1000)")
    p.add_argument("--seed", type=_count(0, 2**63 - 1), default=0, help="seed of the draws (default 0); run i draws "
                                                                       "from (seed, i)")
    for opt, key, what in (("--a-error", "a", "mass plus added mass a"), ("--b-error", "b", "heave damping b"),
                           ("--f-max-error", "f_max", "engine's largest force f_max"),
                           ("--rate-error", "rates", "engine's rates c_up, c_down (each drawn)")):
        lo, hi = DEFAULT_ERRORS[key]
        p.add_argument(opt, dest=opt[2:].replace("-", "_"), type=_fraction_or_range, default=(lo, hi), metavar="E|LO:HI",
                       help=f"relative error of the true {what}: E for -E..+E or LO:HI, as fractions (default "
                            f"{lo:g}:{hi:g})")
    p.add_argument("--disturbance-bound", type=_finite, metavar="D",
                   help="bound on |d(t)|, N: a current, a step and 1-3 sinusoids of period 2-200 s share it (default "
                        "10 %% of f_max)")
    p.add_argument("--assist", choices=("none", "thruster"), default="none",
                   help="buoyancy first (none, default) or the thruster also taking the disturbance (thruster)")
    p.add_argument("--dt", type=_finite, default=0.01, help="control and integration step, s (default 0.01)")
    p.add_argument("--t-end", dest="t_end", type=_finite, metavar="T",
                   help="length of every run, s (default 1.5 x its reference arrival + 30 s)")
    p.add_argument("--workers", type=_count(0, 1024), default=1, help="processes, 0 for one per core (default 1)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="a progress bar on stderr (default: on a terminal)")
    p.add_argument("--json", action="store_true", help="print the summary and every run's record as one JSON object")
    _add_out(p, "one row per run (plant, disturbance, settle time and ratio, overshoot, impulses)")
    p.add_argument("--plot", metavar="DIR", help="write the settle ratio's histogram, its scatter against each "
                                                  "dispersion and the worst run's time series (PNG) into DIR")
    _add_vehicle_options(p)
    p.set_defaults(func=cmd_campaign)

    p = sub.add_parser("figures", help="write the paper's figures (2, 5-10) and the exact-vs-paper comparison")
    p.add_argument("dir", type=pathlib.Path, metavar="DIR", help="output directory (created if needed)")
    _add_move_options(p, to_default=40.0)
    _add_json(p, "the files written")
    _add_vehicle_options(p)
    p.set_defaults(func=cmd_figures)

    p = sub.add_parser("export-c", help="copy the C kit (header, sources, CMake files, example) into a directory")
    p.add_argument("dir", metavar="DIR", help="output directory (created if needed), or '-' for a tar archive on stdout")
    _add_json(p, "the files written")
    p.set_defaults(func=cmd_export_c)
    return ap


def _run(argv) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv:
        parser.print_help()
        return 0
    args = parser.parse_args(argv)
    if args.cmd is None:  # only global options, e.g. `hugtot --json`
        raise UsageError("a command is needed: " + ", ".join(parser._subparsers._group_actions[0].choices))
    _check_outputs(args)
    import numpy as np

    with np.errstate(all="ignore"):  # a run going bad ends in one error line, not in numpy's warnings
        return args.func(args)


def main(argv=None) -> int:
    try:
        status = _run(argv)
        sys.stdout.flush()
        return status
    except _Exit as exc:
        return exc.status
    except BrokenPipeError:
        # the reader went away (`| head`): nothing more to say; keep the interpreter's final flush quiet too
        with contextlib.suppress(OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("hugtot: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the command line never shows a traceback
        if os.environ.get("HUGTOT_DEBUG"):
            raise
        known = isinstance(exc, (UsageError, HugtotError, ValueError, OSError, ArithmeticError, MemoryError))
        text = " ".join(str(exc).split()) or type(exc).__name__
        print(f"hugtot: error: {text}" if known else f"hugtot: internal error: {type(exc).__name__}: {text}",
              file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
