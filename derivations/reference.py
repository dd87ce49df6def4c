"""30-digit references for the audit's numbers: the closed form with mpmath's Airy functions, and an
independent Taylor integration of the piecewise ODE under a given switching schedule.

An oracle for the audit's numbers (errata effects, the paper-case table) only: the generated
planner is checked in the tests against an independent Taylor integration of
the piecewise ODE (tests/data/reference_set.json), not against this module.
"""
from __future__ import annotations

import mpmath

PAPER = {"a": "50.5", "b": "10", "f_max": "3.43", "f_min": "-10", "c_up": "0.1715", "c_down": "0.1715"}


def _v(p):
    return {k: mpmath.mpf(v) for k, v in p.items()}


def _fg(X):
    c1, c2 = mpmath.airyai(0), -mpmath.airyai(0, 1)
    bi, bip, ai, aip = mpmath.airybi(X), mpmath.airybi(X, 1), mpmath.airyai(X), mpmath.airyai(X, 1)
    s3 = mpmath.sqrt(3)
    return (bi / s3 + ai) / (2 * c1), (bip / s3 + aip) / (2 * c1), (bi / s3 - ai) / (2 * c2), (bip / s3 - aip) / (2 * c2)


def _scales(p, c):
    T = (p["a"] ** 2 / (p["b"] * c)) ** (mpmath.mpf(1) / 3)
    return T, p["a"] / (p["b"] * T)


def ramp_up(p, z_gain_only=False):
    """(z1 - z0, w1) of the full ramp from rest to f_max."""
    T, V = _scales(p, p["c_up"])
    f, fp, _, _ = _fg(p["f_max"] / p["c_up"] / T)
    return p["a"] / p["b"] * mpmath.log(f), V * fp / f


def after_hold(p, z1, w1, tau):
    """State at t3, t4 and the stop for a hold of tau seconds (exact dynamics)."""
    a, b, F = p["a"], p["b"], p["f_max"]
    V, k = mpmath.sqrt(F / b), mpmath.sqrt(b * F) / a
    th = w1 / V
    u = k * tau
    w3 = V * (th + mpmath.tanh(u)) / (1 + th * mpmath.tanh(u))
    z3 = z1 + a / b * mpmath.log(mpmath.cosh(u) + th * mpmath.sinh(u))
    T, Vs = _scales(p, p["c_down"])
    f, fp, g, gp = _fg(F / p["c_down"] / T)
    beta = w3 / Vs
    w4 = Vs * (fp + beta * f) / (gp + beta * g)
    z4 = z3 + a / b * mpmath.log(gp + beta * g)
    Vt, kt = mpmath.sqrt(-p["f_min"] / b), mpmath.sqrt(-b * p["f_min"]) / a
    z5 = z4 + a / (2 * b) * mpmath.log(1 + (w4 / Vt) ** 2)
    t_brake = mpmath.atan(w4 / Vt) / kt
    return {"z3": z3, "w3": w3, "z4": z4, "w4": w4, "z5": z5, "t_brake": t_brake}


def exact_plan(p=PAPER, distance="40"):
    """Hold-regime plan at 30 digits (root-found on the hold time)."""
    with mpmath.workdps(30):
        p = _v(p)
        D = mpmath.mpf(distance)
        z1, w1 = ramp_up(p)
        tau = mpmath.findroot(lambda tt: after_hold(p, z1, w1, tt)["z5"] - D, D / mpmath.sqrt(p["f_max"] / p["b"]))
        st = after_hold(p, z1, w1, tau)
        t1 = p["f_max"] / p["c_up"]
        t3 = t1 + tau
        t4 = t3 + p["f_max"] / p["c_down"]
        return {"t1": t1, "t3": t3, "t4": t4, "t5": t4 + st["t_brake"], "z1": z1, "w1": w1, **st}


def follow_switching_times(p, t3):
    """Where a plan that reverses buoyancy at t3 really stops under the exact dynamics (closed form)."""
    with mpmath.workdps(30):
        p = _v(p)
        z1, w1 = ramp_up(p)
        t1 = p["f_max"] / p["c_up"]
        st = after_hold(p, z1, w1, mpmath.mpf(t3) - t1)
        t4 = mpmath.mpf(t3) + p["f_max"] / p["c_down"]
        return {"z_stop": st["z5"], "t_stop": t4 + st["t_brake"]}


def _taylor(p, force, T, z, w):
    """State after T seconds of a w' + b |w| w = force(s) from (z, w): mpmath's Taylor integrator at 30 digits."""
    if T == 0:
        return z, w
    sol = mpmath.odefun(lambda s, y: [y[1], (force(s) - p["b"] * abs(y[1]) * y[1]) / p["a"]], 0, [z, w])
    return sol(T)


def integrate_schedule(p, t3, dps: int = 30):
    """The descent from rest with the buoyancy reversed at t3, integrated piecewise (no closed form used).

    Ramp up for f_max/c_up, hold to t3, ramp down for f_max/c_down, then brake at f_min until w = 0
    (root of the integrated velocity). Returns the states at t1, t3, t4 and the stop.
    """
    with mpmath.workdps(dps):
        p = _v(p)
        cu, cd, F = p["c_up"], p["c_down"], p["f_max"]
        t1 = F / cu
        t3 = mpmath.mpf(t3)
        z1, w1 = _taylor(p, lambda s: cu * s, t1, mpmath.mpf(0), mpmath.mpf(0))
        z3, w3 = _taylor(p, lambda s: F, t3 - t1, z1, w1)
        z4, w4 = _taylor(p, lambda s: F - cd * s, F / cd, z3, w3)
        brake = mpmath.odefun(lambda s, y: [y[1], (p["f_min"] - p["b"] * abs(y[1]) * y[1]) / p["a"]], 0, [z4, w4])
        guess = mpmath.atan(w4 / mpmath.sqrt(-p["f_min"] / p["b"])) / (mpmath.sqrt(-p["b"] * p["f_min"]) / p["a"])
        T = mpmath.findroot(lambda s: brake(s)[1], (guess * mpmath.mpf("0.99"), guess * mpmath.mpf("1.01")),
                            solver="anderson")
        t4 = t3 + F / cd
        return {"t1": t1, "t3": t3, "t4": t4, "t_stop": t4 + T, "z1": z1, "w1": w1, "z3": z3, "w3": w3, "z4": z4,
                "w4": w4, "z_stop": brake(T)[0]}
