"""30-digit closed-form evaluation of the derived plan with mpmath's Airy functions.

An oracle for the audit's numbers (errata effects) only: the generated
planner is checked in the tests against an independent Taylor integration of
the piecewise ODE, not against this module.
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
    """Where a plan that reverses buoyancy at t3 really stops under the exact dynamics."""
    with mpmath.workdps(30):
        p = _v(p)
        z1, w1 = ramp_up(p)
        t1 = p["f_max"] / p["c_up"]
        st = after_hold(p, z1, w1, mpmath.mpf(t3) - t1)
        t4 = mpmath.mpf(t3) + p["f_max"] / p["c_down"]
        return {"z_stop": st["z5"], "t_stop": t4 + st["t_brake"]}
