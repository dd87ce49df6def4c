"""make bench: the cost of every way to plan and sample a move, of a step of the online controller and of a
campaign's closed-loop run against a hugtot.simulate call, measured side by side in one run.

Prints markdown tables and writes build/bench.json. All planners are timed on the same seeded
moves of the paper vehicle: 1,000 moves of 5-305 m (both regimes), and hold (40-400 m) and peak
(1-10 m) moves apart. The C planner is timed from C (a driver compiled here with -O2), and so is
one libm call (the mean of exp, log and atan on varied arguments), the unit of the "libm calls"
column. The scipy row is what a user would write instead: shooting with solve_ivp (rtol 1e-10)
and brentq on the hold time. Timings are the best of several repetitions (the least disturbed by
the other work of a shared machine); ratios are taken within this run only.
"""
from __future__ import annotations

import json
import os
import pathlib
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import hugtot
import hugtot_gen
from hugtot import PAPER_VEHICLE

ROOT = pathlib.Path(__file__).resolve().parent.parent
C_DIR = ROOT / "generated" / "c"
MOVES = {"5-305 m (both regimes)": (5.0, 305.0), "hold, 40-400 m": (40.0, 400.0), "peak, 1-10 m": (1.0, 10.0)}

C_BENCH = r"""
#define _POSIX_C_SOURCE 199309L
#include "hugtot.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec; }
int main(int argc, char **argv) {
    hugtot_vehicle v = {50.5, 10.0, 3.43, -10.0, 0.1715, 0.1715};
    hugtot_trajectory p; hugtot_state s;
    const int n = 1000;
    int r, i; double sink = 0.0, t0, best = 1e30, best_libm = 1e30, best_sample = 1e30;
    double lo = atof(argv[1]), hi = atof(argv[2]);
    volatile double x0 = 0.3;
    (void)argc;
    for (r = 0; r < 301; ++r) {
        t0 = now();
        for (i = 0; i < n; ++i) { hugtot_plan(&v, 0.0, lo + (hi - lo) * i / (n - 1), &p); sink += p.t5; }
        if ((now() - t0) / n < best) best = (now() - t0) / n;
        t0 = now();
        for (i = 0; i < n; ++i) { const double x = x0 + 1e-3 * i; sink += exp(x) + log(x) + atan(x); }
        if ((now() - t0) / (3 * n) < best_libm) best_libm = (now() - t0) / (3 * n);
    }
    hugtot_plan(&v, 0.0, 40.0, &p);
    for (r = 0; r < 21; ++r) {
        t0 = now();
        for (i = 0; i < 100000; ++i) { hugtot_sample(&v, &p, 87.7 * i / 1e5, &s); sink += s.z; }
        if ((now() - t0) / 1e5 < best_sample) best_sample = (now() - t0) / 1e5;
    }
    printf("%.4f %.4f %.1f %g\n", best / 1e3, best_libm / 1e3, 1e9 / best_sample, sink * 0);
    return 0;
}
"""


C_CONTROLLER_BENCH = r"""
#define _POSIX_C_SOURCE 199309L
#include "hugtot.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec; }
static int cmp(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y); }
static double times[12000];
/* the online controller in a closed loop (the paper's dive 0 -> 40 m under its Simulation 2 swell, a limited
 * engine, an Euler plant): each hugtot_controller_step timed alone; the best mean of five runs, and the 99.9th
 * percentile and the slowest step of that run (the slowest is mostly the machine's other work) */
int main(int argc, char **argv) {
    hugtot_vehicle v = {50.5, 10.0, 3.43, -10.0, 0.1715, 0.1715};
    int assist = argc > 1 ? atoi(argv[1]) : HUGTOT_ASSIST_NONE;
    hugtot_smc_gains g = {2.0, 0.1, 2.0, 0.01};
    hugtot_controller c;
    hugtot_state m = {0.0, 0.0, 0.0, 0.0, 0.0};
    double total = 0.0, best_mean = 1e30, p999 = 0.0, worst = 0.0, sink = 0.0;
    int r; long k, n = 12000;
    for (r = 0; r < 5; ++r) {
        double z = 0.0, w = 0.0, fb = 0.0, dt = 0.01;
        total = 0.0;
        hugtot_controller_init(&c, &v, &g, 40.0, assist);
        for (k = 0; k < n; ++k) {
            double fbc, ftc, t0, el, t = k * dt, up, d = 0.2 * sin(2.0 * t / 3.141592653589793);
            m.z = z; m.w = w; m.f_buoyancy = fb;
            t0 = now();
            hugtot_controller_step(&c, t, &m, &fbc, &ftc);
            el = now() - t0;
            total += el;
            times[k] = el;
            up = fmin(fmax(fbc - fb, -v.c_down * dt), v.c_up * dt);
            fb = fmin(fmax(fb + up, -v.f_max), v.f_max);
            w += dt * (fb + ftc + d - v.b * fabs(w) * w) / v.a;
            z += dt * w;
            sink += fbc;
        }
        if (total / n < best_mean) {
            best_mean = total / n;
            qsort(times, (size_t)n, sizeof times[0], cmp);
            p999 = times[(n * 999) / 1000];
            worst = times[n - 1];
        }
    }
    printf("%.4f %.4f %.4f %g\n", best_mean / 1e3, p999 / 1e3, worst / 1e3, sink * 0);
    return 0;
}
"""


def run_c(source: str, *args) -> list[float]:
    """Compile a bench driver with the generated C (-O2) and run it: the numbers it prints."""
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp) / "bench.c"
        src.write_text(source)
        exe = pathlib.Path(tmp) / "bench"
        subprocess.run(["gcc", "-std=c99", "-O2", "-I", str(C_DIR), str(src), str(C_DIR / "hugtot.c"), "-o", str(exe),
                        "-lm"], check=True)
        out = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, check=True).stdout.split()
    return [float(x) for x in out]


def c_controller_from_c(assist: int = hugtot_gen.ASSIST_NONE):
    """(mean, 99.9th percentile, slowest) microseconds of one hugtot_controller_step, from C (assist: 0 buoyancy
    first, 1 the thruster assisting, whose cruise steps plan twice: from the measured state and the schedule)."""
    return tuple(run_c(C_CONTROLLER_BENCH, assist)[:3])


def python_controller(backend):
    """(mean, 99.9th percentile, slowest) microseconds of one hugtot.Controller.step along a simulated dive (the
    same measurements replayed into a fresh controller; the replay of the best mean of three)."""
    v = PAPER_VEHICLE
    r = hugtot.simulate(v, hugtot.plan(v, 0.0, 40.0), disturbance="0.2*sin(2*t/pi)", actuators="limited",
                        t_end=120.0, backend=backend)
    best = None
    for _ in range(3):
        ctl = hugtot.Controller(v, 40.0, backend=backend)
        times = []
        for t, z, w, fb in zip(r.t.tolist(), r.z.tolist(), r.w.tolist(), r.f_buoyancy.tolist()):
            t0 = time.perf_counter()
            ctl.step(t, z, w, fb)
            times.append(time.perf_counter() - t0)
        us = np.array(times) * 1e6
        if best is None or us.mean() < best[0]:
            best = (float(us.mean()), float(np.percentile(us, 99.9)), float(us.max()))
    return best


def best_of(fn, reps=7, inner=200):
    """Best time of one call over reps repetitions of inner calls, microseconds."""
    per = []
    for _ in range(reps):
        t0 = time.perf_counter()
        for _ in range(inner):
            fn()
        per.append((time.perf_counter() - t0) / inner * 1e6)
    return min(per)


def c_from_c(lo, hi):
    return tuple(run_c(C_BENCH, lo, hi)[:3])


def python_plan(v, depths, backend):
    """Per-plan time of hugtot.plan over the given depths, microseconds (best of 31 sweeps after one to warm up)."""
    best = 1e30
    for z in depths:
        hugtot.plan(v, 0.0, z, backend=backend)
    for _ in range(31 if backend == "c" else 5):
        t0 = time.perf_counter()
        for z in depths:
            hugtot.plan(v, 0.0, z, backend=backend)
        best = min(best, (time.perf_counter() - t0) / len(depths) * 1e6)
    return best


def plan_many(v, depths, backend, total=10**5):
    z5 = np.tile(depths, total // len(depths))
    hugtot.plan_many(v, 0.0, z5[:1000], backend=backend)
    best = 1e30
    for _ in range(7 if backend == "c" else 2):
        t0 = time.perf_counter()
        hugtot.plan_many(v, 0.0, z5, backend=backend)
        best = min(best, (time.perf_counter() - t0) / z5.size * 1e6)
    return best


def scipy_shooting(v, D):
    """What a user would write without hugtot: shoot on the hold time with solve_ivp + brentq."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    a, b = v.a, v.b

    def stop(tau):
        t1 = v.f_max / v.c_up
        y = [0.0, 0.0]
        for (T, F) in ((t1, lambda t: v.c_up * t), (tau, lambda t: v.f_max),
                       (v.f_max / v.c_down, lambda t: v.f_max - v.c_down * t)):
            y = solve_ivp(lambda t, s: [s[1], (F(t) - b * abs(s[1]) * s[1]) / a], (0, T), y, rtol=1e-10,
                          atol=1e-12).y[:, -1]
        ev = lambda t, s: s[1]  # noqa: E731
        ev.terminal = True
        sol = solve_ivp(lambda t, s: [s[1], (v.f_min - b * abs(s[1]) * s[1]) / a], (0, 100), y, rtol=1e-10,
                        atol=1e-12, events=ev)
        return sol.y[0, -1] - D

    return brentq(stop, 0.0, D / np.sqrt(v.f_max / v.b), xtol=1e-10)


def campaign_vs_simulate(runs: int = 1000) -> tuple[list, dict]:
    """One hugtot.simulate call of the paper's dive (limited actuators, the online controller, its default
    end) against one run of a 1,000-run campaign of the same move over the default envelope, in this process:
    rows (name, seconds) and the ratios."""
    v = PAPER_VEHICLE
    tr = {b: hugtot.plan(v, 0.0, 40.0, backend=b) for b in ("numpy", "c")}
    sim = {}
    for b in ("numpy", "c"):  # the default backend is 'numpy'
        secs = []
        for _ in range(3):
            t0 = time.perf_counter()
            hugtot.simulate(v, tr[b], disturbance="0.2*sin(2*t/pi)", actuators="limited")
            secs.append(time.perf_counter() - t0)
        sim[b] = min(secs)
    per_run = {}
    for workers in (1, os.cpu_count() or 1):
        res = hugtot.campaign(v, 0.0, 40.0, runs=runs, seed=1, workers=workers, progress=False)
        per_run[workers] = res.elapsed / runs
    # the same runs, each rerun from its record with hugtot.simulate: what the campaign does instead of that
    reruns = []
    for r in res.runs[:3]:
        t0 = time.perf_counter()
        res.rerun(r)
        reruns.append(time.perf_counter() - t0)
    one = per_run[1]
    rows = [("hugtot.simulate, 0 -> 40 m, Simulation 2 swell, limited actuators, default end (backend='numpy', "
             "the default)", sim["numpy"]),
            ("hugtot.simulate, the same with backend='c'", sim["c"]),
            ("hugtot.simulate of a campaign record (its plant, disturbance and end), mean of 3", statistics.mean(reruns))]
    rows += [(f"one run of a {runs:,}-run campaign, 0 -> 40 m, workers={w}", sec) for w, sec in per_run.items()]
    ratios = {"simulate_over_run": sim["numpy"] / one, "simulate_c_over_run": sim["c"] / one,
              "rerun_over_run": statistics.mean(reruns) / one, "runs_per_hour_all_cores": 3600.0 / per_run[max(per_run)]}
    return rows, ratios


def main() -> int:
    v = PAPER_VEHICLE
    groups, libm, c_samples = [], None, None
    for label, (lo, hi) in MOVES.items():
        c_us, libm_us, samples = c_from_c(lo, hi)
        libm = libm_us if libm is None else min(libm, libm_us)
        c_samples = c_samples or samples
        depths = [float(z) for z in np.linspace(lo, hi, 1000)]
        rows = [("C hugtot_plan, called from C", c_us),
                ("Python plan(), backend='c'", python_plan(v, depths, "c")),
                ("plan_many, backend='c', per move of 1e5", plan_many(v, np.array(depths), "c")),
                ("Python plan(), backend='numpy'", python_plan(v, depths[::10], "numpy")),
                ("plan_many, backend='numpy', per move of 1e5", plan_many(v, np.array(depths), "numpy"))]
        groups.append((label, rows))
    others = [("scipy shooting (solve_ivp rtol 1e-10 + brentq), 0 -> 40 m", best_of(lambda: scipy_shooting(v, 40.0),
                                                                                   reps=3, inner=1))]
    try:
        from hugtot import verify

        for nodes, reps in ((100, 5), (400, 3)):
            secs = sorted(verify.solve(v, 0.0, 40.0, nodes).solve_seconds * 1e6 for _ in range(reps))
            others.append((f"CasADi + IPOPT, N = {nodes}, 0 -> 40 m (solve only)", statistics.median(secs)))
    except hugtot.ParameterError as exc:  # CasADi is the optional 'verify' extra
        print(f"(no CasADi rows: {exc})")
    tr = hugtot.plan(v, 0.0, 40.0, backend="c")
    t = np.linspace(0, tr.t5, 10**6)
    sample_rate = {}
    for backend in ("c", "numpy"):
        trb = hugtot.plan(v, 0.0, 40.0, backend=backend)
        t0 = time.perf_counter()
        trb.sample(t)
        sample_rate[backend] = 1e6 / (time.perf_counter() - t0)
    del tr
    lines = [f"hugtot bench, {time.strftime('%Y-%m-%d')}, {platform.machine()} {platform.processor() or ''}, "
             f"{os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}; "
             f"one libm call (exp, log, atan) = {libm * 1e3:.2f} ns", ""]
    record = {"date": time.strftime("%Y-%m-%d"), "machine": platform.platform(), "libm_call_us": libm, "groups": {}}
    for label, rows in groups:
        base = rows[0][1]
        lines += [f"Moves {label}, paper vehicle:", "", "| planner | per plan (us) | x C planner | libm calls |",
                  "|---|---:|---:|---:|"]
        for name, us in rows:
            lines.append(f"| {name} | {us:.3f} | {us / base:.2f} | {us / libm:.0f} |")
        lines.append("")
        record["groups"][label] = [{"name": n_, "us": us, "x_c": us / base, "libm_calls": us / libm} for n_, us in rows]
    base = groups[0][1][0][1]
    lines += ["| other ways, 0 -> 40 m | per plan (us) | x C planner (5-305 m) |", "|---|---:|---:|"]
    lines += [f"| {name} | {us:.1f} | {us / base:.0f} |" for name, us in others]
    lines += ["", "| sampler | points per second |", "|---|---:|",
              f"| hugtot_sample from C (one point per call, the plan checked and prepared each time) | {c_samples:.3g} |",
              f"| Trajectory.sample, backend='c' (hugtot_sample_many) | {sample_rate['c']:.3g} |",
              f"| Trajectory.sample, backend='numpy' | {sample_rate['numpy']:.3g} |"]
    ctl_rows = [("C hugtot_controller_step, called from C", *c_controller_from_c()),
                ("C hugtot_controller_step, the thruster assisting, called from C",
                 *c_controller_from_c(hugtot_gen.ASSIST_THRUSTER)),
                ("Python Controller.step, backend='c'", *python_controller("c")),
                ("Python Controller.step, backend='numpy'", *python_controller("numpy"))]
    lines += ["", "The online controller, one step (a plan from the measured state and the mode logic), along the",
              "paper's dive 0 -> 40 m under its Simulation 2 swell with limited actuators (12,000 steps of 10 ms):", "",
              "| controller step | mean (us) | 99.9 % of steps within (us) | slowest (us) |", "|---|---:|---:|---:|"]
    lines += [f"| {name} | {mean:.3f} | {p999:.2f} | {worst:.1f} |" for name, mean, p999, worst in ctl_rows]
    record["controller_step_us"] = [{"name": n_, "mean": m_, "p99.9": p_, "slowest": w_} for n_, m_, p_, w_ in ctl_rows]
    camp_rows, camp = campaign_vs_simulate()
    lines += ["", "Campaigns: one closed-loop run (the online controller in C against the true plant, t_end = 1.5",
              "reference + 30 s) against one hugtot.simulate call, in this process:", "",
              "| closed loop | seconds | simulate (default) / this | simulate of a record / this |", "|---|---:|---:|---:|"]
    lines += [f"| {name} | {sec:.4f} | {camp_rows[0][1] / sec:.1f} | {camp_rows[2][1] / sec:.1f} |"
              for name, sec in camp_rows]
    lines += ["", f"At that speed all cores run {camp['runs_per_hour_all_cores']:,.0f} runs an hour: 1e5 runs take "
                  f"{1e5 / camp['runs_per_hour_all_cores']:.2f} h here."]
    record["campaign"] = {"rows": [{"name": n_, "seconds": s_} for n_, s_ in camp_rows], **camp}
    record["others"] = [{"name": n_, "us": us} for n_, us in others]
    record["sample_points_per_s"] = {"c_from_c": c_samples, **sample_rate}
    print("\n".join(lines))
    out = ROOT / "build" / "bench.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(record, indent=1))
    print(f"\nwrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
