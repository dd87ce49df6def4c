"""Seeded reference set: switching times by 30-digit Taylor integration of the piecewise ODE.

Independent of the closed forms: it integrates a w' + b |w| w = f(t) with mpmath.odefun
(Taylor series, 30 digits) segment by segment, finds the brake's stop by root finding on
w = 0, and root-finds the single unknown (hold time, or peak force for short moves) so that
the stop is at the target. Writes tests/data/reference_set.json; the tests compare the
planner with it (and recompute one entry live).

    .venv/bin/python scripts/reference_set.py
"""
from __future__ import annotations

import json
import pathlib
import random
import sys

import mpmath

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "reference_set.json"
SEED = 20240601
DPS = 30


def integrate(p, seg_force, T, z, w):
    """State after T seconds under force seg_force(s) from (z, w); Taylor integration at DPS digits."""
    if T == 0:
        return z, w
    a, b = p["a"], p["b"]
    sol = mpmath.odefun(lambda s, y: [y[1], (seg_force(s) - b * abs(y[1]) * y[1]) / a], 0, [z, w])
    zT, wT = sol(T)
    return zT, wT


def brake_stop(p, z, w):
    """Integrate the thruster arc from (z, w > 0) until w = 0: (stop depth, braking time)."""
    a, b, fmin = p["a"], p["b"], p["f_min"]
    sol = mpmath.odefun(lambda s, y: [y[1], (fmin - b * abs(y[1]) * y[1]) / a], 0, [z, w])
    guess = mpmath.atan(w / mpmath.sqrt(-fmin / b)) / (mpmath.sqrt(-b * fmin) / a) * mpmath.mpf("0.999")
    lo, hi = guess * mpmath.mpf("0.9"), guess * mpmath.mpf("1.02")
    T = mpmath.findroot(lambda s: sol(s)[1], (lo, hi), solver="anderson")
    return sol(T)[0], T


def run(p, P, tau):
    """Full policy with peak force P and hold tau (descent from 0): states at t1, t3, t4 and the stop."""
    cu, cd = p["c_up"], p["c_down"]
    T1, T4 = P / cu, P / cd
    z1, w1 = integrate(p, lambda s: cu * s, T1, mpmath.mpf(0), mpmath.mpf(0))
    z3, w3 = integrate(p, lambda s: P, tau, z1, w1)
    z4, w4 = integrate(p, lambda s: P - cd * s, T4, z3, w3)
    z5, Tb = brake_stop(p, z4, w4)
    return {"t1": T1, "t3": T1 + tau, "t4": T1 + tau + T4, "t5": T1 + tau + T4 + Tb, "z1": z1, "z3": z3, "z4": z4,
            "w1": w1, "w3": w3, "w4": w4, "z_stop": z5}


def solve(p, D):
    """Root-find the unknown of the regime that reaches D; returns the run and the regime."""
    fmax = p["f_max"]
    full = run(p, fmax, mpmath.mpf(0))
    if D >= full["z_stop"]:
        V = mpmath.sqrt(fmax / p["b"])
        g = (D - full["z_stop"]) / V
        tau = mpmath.findroot(lambda tt: run(p, fmax, tt)["z_stop"] - D, (g, g * mpmath.mpf("1.01") + 1e-3),
                              solver="secant", tol=mpmath.mpf(10) ** (-DPS + 4))
        return "hold", fmax, run(p, fmax, tau)
    g = fmax * mpmath.cbrt(D / full["z_stop"])
    P = mpmath.findroot(lambda q: run(p, q, mpmath.mpf(0))["z_stop"] - D, (g, g * mpmath.mpf("0.98")),
                        solver="secant", tol=mpmath.mpf(10) ** (-DPS + 4))
    return "peak", P, run(p, P, mpmath.mpf(0))


def cases():
    """The paper case, then seeded vehicles of moderate stiffness covering hold, peak and ascent."""
    yield {"a": "50.5", "b": "10", "f_max": "3.43", "f_min": "-10", "c_up": "0.1715", "c_down": "0.1715"}, "0", "40"
    rng = random.Random(SEED)
    for k in range(7):
        a = 10 ** rng.uniform(0.5, 2.5)
        b = 10 ** rng.uniform(0, 1.5)
        fmax = 10 ** rng.uniform(-0.5, 1)
        fmin = -(10 ** rng.uniform(0, 1.5))
        cu = fmax / 10 ** rng.uniform(0.3, 1.7)
        cd = fmax / 10 ** rng.uniform(0.3, 1.7)
        D = 10 ** rng.uniform(-2, 2.3)
        z0 = round(rng.uniform(0, 50), 3)
        sign = -1 if k % 3 == 2 else 1
        p = {key: repr(v) for key, v in (("a", a), ("b", b), ("f_max", fmax), ("f_min", fmin), ("c_up", cu),
                                           ("c_down", cd))}
        yield p, repr(z0), repr(z0 + sign * D)


def entry(pstr, z0s, z5s, dps=DPS):
    with mpmath.workdps(dps):
        p = {k: mpmath.mpf(v) for k, v in pstr.items()}
        z0, z5 = mpmath.mpf(z0s), mpmath.mpf(z5s)
        regime, P, r = solve(p, abs(z5 - z0))
        return {"vehicle": pstr, "z0": z0s, "z5": z5s, "regime": regime, "peak_force": mpmath.nstr(P, 20),
                **{k: mpmath.nstr(r[k], 20) for k in ("t1", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4")}}


def main() -> int:
    out = [entry(*c) for c in cases()]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps({"generator": "scripts/reference_set.py", "dps": DPS, "seed": SEED,
                               "note": "distances z1, z3, z4 and velocities are from z0 along the direction of motion",
                               "cases": out}, indent=1) + "\n")
    print(f"wrote {len(out)} cases to {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
