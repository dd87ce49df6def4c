"""make bench: per-plan time of every way to plan a move, in one run on this machine.

Prints a markdown table and writes build/bench.json. Timings are medians and 90th
percentiles over repeated runs on a seeded set of paper-vehicle moves (hold and peak).
The C planner is timed from C (a small driver compiled here with -O2); the scipy row is
what a user would write instead: shooting with solve_ivp (rtol 1e-10) and brentq on the
hold time.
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
from hugtot import PAPER_VEHICLE

ROOT = pathlib.Path(__file__).resolve().parent.parent
C_DIR = ROOT / "generated" / "c"

C_BENCH = r"""
#define _POSIX_C_SOURCE 199309L
#include "hugtot.h"
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec; }
static int cmp(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y); }
int main(int argc, char **argv) {
    hugtot_vehicle v = {50.5, 10.0, 3.43, -10.0, 0.1715, 0.1715};
    hugtot_trajectory p; hugtot_state s;
    int reps = 201, inner = 2000, r, i; double sink = 0.0, med[201], t0;
    double lo = atof(argv[1]), hi = atof(argv[2]);
    for (r = 0; r < reps; ++r) {
        t0 = now();
        for (i = 0; i < inner; ++i) { hugtot_plan(&v, 0.0, lo + (hi - lo) * i / inner, &p); sink += p.t5; }
        med[r] = (now() - t0) / inner;
    }
    qsort(med, reps, sizeof med[0], cmp);
    printf("%.3f %.3f", med[reps / 2] / 1e3, med[reps * 9 / 10] / 1e3);
    hugtot_plan(&v, 0.0, 40.0, &p);
    t0 = now();
    for (i = 0; i < 1000000; ++i) { hugtot_sample(&v, &p, 87.7 * i / 1e6, &s); sink += s.z; }
    printf(" %.1f %g\n", 1e6 / ((now() - t0) / 1e9), sink * 0);
    return 0;
}
"""


def timeit(fn, reps=51, inner=20):
    """Median and 90th percentile of one call, microseconds."""
    per = []
    for _ in range(reps):
        t0 = time.perf_counter()
        for _ in range(inner):
            fn()
        per.append((time.perf_counter() - t0) / inner * 1e6)
    per.sort()
    return statistics.median(per), per[int(0.9 * (len(per) - 1))]


def c_from_c(lo, hi):
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp) / "bench.c"
        src.write_text(C_BENCH)
        exe = pathlib.Path(tmp) / "bench"
        subprocess.run(["gcc", "-std=c99", "-O2", "-I", str(C_DIR), str(src), str(C_DIR / "hugtot.c"), "-o", str(exe),
                        "-lm"], check=True)
        out = subprocess.run([str(exe), str(lo), str(hi)], capture_output=True, text=True, check=True).stdout.split()
    return float(out[0]), float(out[1]), float(out[2])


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


def main() -> int:
    v = PAPER_VEHICLE
    rows = []
    c_med, c_p90, c_samples = c_from_c(40.0, 400.0)
    c_med_peak, c_p90_peak, _ = c_from_c(1.0, 10.0)
    rows.append(("C hugtot_plan, called from C (hold moves)", c_med, c_p90))
    rows.append(("C hugtot_plan, called from C (peak moves)", c_med_peak, c_p90_peak))
    depths = iter(np.linspace(40, 400, 10**7))
    rows.append(("Python plan(), backend='c'", *timeit(lambda: hugtot.plan(v, 0.0, next(depths), backend="c"))))
    rows.append(("Python plan(), backend='numpy'", *timeit(lambda: hugtot.plan(v, 0.0, next(depths)))))
    n = 10**6
    z5 = np.linspace(1.0, 400.0, n)
    z0 = np.zeros(n)
    for backend in ("c", "numpy"):
        t0 = time.perf_counter()
        hugtot.plan_many(v, z0, z5, backend=backend)
        per = (time.perf_counter() - t0) / n * 1e6
        rows.append((f"plan_many, backend='{backend}', per move of 1e6", per, per))
    rows.append(("scipy shooting (solve_ivp rtol 1e-10 + brentq)", *timeit(lambda: scipy_shooting(v, 40.0), reps=5,
                                                                           inner=1)))
    try:
        from hugtot import verify

        for nodes, reps in ((100, 7), (400, 3)):
            secs = sorted(verify.solve(v, 0.0, 40.0, nodes).solve_seconds * 1e6 for _ in range(reps))
            rows.append((f"CasADi + IPOPT, N = {nodes} (solve only)", statistics.median(secs),
                         secs[int(0.9 * (len(secs) - 1))]))
    except hugtot.ParameterError as exc:  # CasADi is the optional 'verify' extra
        print(f"(no CasADi rows: {exc})")
    tr = hugtot.plan(v, 0.0, 40.0, backend="c")
    t = np.linspace(0, tr.t5, 10**6)
    t0 = time.perf_counter()
    tr.sample(t)
    sample_c = 1e6 / (time.perf_counter() - t0)
    trn = hugtot.plan(v, 0.0, 40.0)
    t0 = time.perf_counter()
    trn.sample(t)
    sample_np = 1e6 / (time.perf_counter() - t0)
    base = rows[0][1]
    lines = [f"hugtot bench, {time.strftime('%Y-%m-%d')}, {platform.machine()} {platform.processor() or ''}, "
             f"{os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}", "",
             "| planner | median (us) | p90 (us) | x C planner |", "|---|---:|---:|---:|"]
    for name, med, p90 in rows:
        lines.append(f"| {name} | {med:.3f} | {p90:.3f} | {med / base:.1f} |")
    lines += ["", "| sampler | points per second |", "|---|---:|",
              f"| hugtot_sample from C | {c_samples:.3g} |", f"| Trajectory.sample, backend='c' | {sample_c:.3g} |",
              f"| Trajectory.sample, backend='numpy' | {sample_np:.3g} |"]
    print("\n".join(lines))
    out = ROOT / "build" / "bench.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps({"date": time.strftime("%Y-%m-%d"), "machine": platform.platform(),
                               "rows": [{"name": n_, "median_us": m, "p90_us": p} for n_, m, p in rows],
                               "sample_points_per_s": {"c_from_c": c_samples, "c": sample_c, "numpy": sample_np}},
                              indent=1))
    print(f"\nwrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
