"""Brake segment (paper segment 5): a w' + b w^2 = f_min < 0, thruster only, until w = 0.

Replaces eqs. (34)-(39), (60), (67)-(69). Written from the arrival end t5,
where w = 0 and z = z5, which is how the planner uses it.
"""
from __future__ import annotations

import sympy as sp

from .common import a, b, check_zero, f_min, register

r = sp.Symbol("r", nonnegative=True)  # time remaining until arrival, t5 - t
w4 = sp.Symbol("w4", nonnegative=True)


def brake_constants():
    """Vt = sqrt(-f_min/b), kt = sqrt(-b f_min)/a (eqs. 35-37)."""
    return sp.sqrt(-f_min / b), sp.sqrt(-b * f_min) / a


def brake_solution() -> dict[str, sp.Expr]:
    """w = Vt tan(kt r), z = z5 + (a/b) ln cos(kt r), r = t5 - t; checked against the ODE in t."""
    Vt, kt = brake_constants()
    t, t5 = sp.symbols("t t5", real=True)
    w_t = Vt * sp.tan(kt * (t5 - t))
    z_t = a / b * sp.log(sp.cos(kt * (t5 - t)))
    check_zero(sp.simplify(a * w_t.diff(t) + b * w_t**2 - f_min), "brake velocity solves a w' + b w^2 = f_min")
    check_zero(sp.simplify(z_t.diff(t) - w_t), "brake depth: dz/dt = w")
    wdot = sp.simplify((f_min - b * (Vt * sp.tan(kt * r)) ** 2) / a)
    # -ln cos = (1/2) ln(1 + tan^2): log1p of a small number near the arrival, where ln(cos) of a number
    # near 1 would keep only the digits of 1 - cos
    dz_to_go = a / (2 * b) * sp.log(1 + sp.tan(kt * r) ** 2)
    check_zero(sp.simplify(sp.exp(2 * b / a * dz_to_go) - sp.exp(-2 * sp.log(sp.cos(kt * r)))),
               "brake depth to go: -(a/b) ln cos = (a/2b) ln(1 + tan^2)")
    return {"w": Vt * sp.tan(kt * r), "dz_to_go": dz_to_go, "wdot": wdot}


def brake_stop() -> dict[str, sp.Expr]:
    """Stopping time atan(w4/Vt)/kt and distance (a/2b) ln(1 + w4^2/Vt^2) from entry speed w4.

    Checked: the solution has w = w4 at r = stopping time, and the distance is
    the depth difference -(a/b) ln cos(kt r) there. The paper's eq. (60) writes the
    same distance as (a/b) ln sqrt(1 - w4^2/(f_min/b)).
    """
    Vt, kt = brake_constants()
    sol = brake_solution()
    T = sp.atan(w4 / Vt) / kt
    D = a / (2 * b) * sp.log(1 + w4**2 / Vt**2)
    check_zero(sp.simplify(sol["w"].subs(r, T) - w4), "brake: entry velocity at the stopping time")
    check_zero(sp.simplify(sp.exp(2 * b / a * (sol["dz_to_go"].subs(r, T) - D))) - 1,
               "brake: stopping distance")
    # eqs. (35), (38), (69): w = Vt tan(-kt (t + C5)) with C5 = -t5, and C5 from w4 at t4
    t, t4 = sp.symbols("t t4", real=True)
    C5 = -a / sp.sqrt(-b * f_min) * sp.atan(w4 / Vt) - t4
    check_zero(sp.simplify(Vt * sp.tan(-kt * (t + C5)) - sol["w"].subs(r, t4 + T - t)), "brake: eq. (35) with (38)")
    check_zero(sp.simplify(-C5 - (t4 + T)), "brake: t5 = -C5 (eq. 69)")
    paper60 = a / b * sp.log(sp.sqrt(1 - w4**2 / (f_min / b)))
    check_zero(sp.simplify(sp.exp(b / a * paper60) - sp.exp(b / a * D)), "paper eq. (60) agrees")
    register("brake.stop", "Brake (segment 5)",
             r"w=V_t\tan k_t(t_5-t),\; z=z_5+\frac{a}{b}\ln\cos k_t(t_5-t),\; "
             r"t_5-t_4=\frac{\arctan(w_4/V_t)}{k_t},\; z_5-z_4=\frac{a}{2b}\ln\Bigl(1+\frac{w_4^2}{V_t^2}\Bigr)",
             "(35)-(39), (60), (67)-(69)",
             r"$V_t=\sqrt{-f_{min}/b}$, $k_t=\sqrt{-b f_{min}}/a$; $C_5=-t_5$, $C_6=z_5$.")
    return {"T": T, "D": D, "Vt": Vt, "kt": kt}
