"""Brake segment (paper segment 5): a w' + b w^2 = f_min < 0, thruster only, until w = 0.

Replaces eqs. (34)-(39), (60), (67)-(69). Written from the arrival end t5,
where w = 0 and z = z5, which is how the planner uses it.
"""
from __future__ import annotations

import sympy as sp

from .common import a, b, check_zero, f_min, heave_ode, register, supports

r = sp.Symbol("r", nonnegative=True)  # time remaining until arrival, t5 - t
w4 = sp.Symbol("w4", nonnegative=True)
Vt_sym, kt_sym = sp.symbols("V_t k_t", positive=True)  # printed V_t and k_t


def brake_constants():
    """Vt = sqrt(-f_min/b), kt = sqrt(-b f_min)/a (eqs. 35-37)."""
    return sp.sqrt(-f_min / b), sp.sqrt(-b * f_min) / a


@supports("brake")
def brake_solution() -> dict[str, sp.Expr]:
    """w = Vt tan(kt r), z = z5 + (a/b) ln cos(kt r), r = t5 - t; checked against the ODE in t."""
    Vt, kt = brake_constants()
    t, t5 = sp.symbols("t t5", real=True)
    Wf = sp.Function("w")(t)
    ode = heave_ode(Wf, t, f_min)
    w_t = Vt * sp.tan(kt * (t5 - t))
    z_t = a / b * sp.log(sp.cos(kt * (t5 - t)))
    check_zero((ode.lhs - ode.rhs).subs(Wf, w_t).doit(), r"the velocity solves $a\dot w+bw^2=f_{\min}$",
               how=sp.simplify)
    check_zero(z_t.diff(t) - w_t, r"the depth: $\dot z=w$", how=sp.simplify)
    wdot = sp.simplify((f_min - b * (Vt * sp.tan(kt * r)) ** 2) / a)
    # -ln cos = (1/2) ln(1 + tan^2): log1p of a small number near the arrival, where ln(cos) of a number
    # near 1 would keep only the digits of 1 - cos
    dz_to_go = a / (2 * b) * sp.log(1 + sp.tan(kt * r) ** 2)
    check_zero(sp.exp(2 * b / a * dz_to_go) - sp.exp(-2 * sp.log(sp.cos(kt * r))),
               r"the depth to go: $-\frac{a}{b}\ln\cos k_tr=\frac{a}{2b}\ln(1+\tan^2k_tr)$", how=sp.simplify)
    return {"w": Vt * sp.tan(kt * r), "dz_to_go": dz_to_go, "wdot": wdot, "ode": ode}


@supports("brake")
def brake_stop() -> dict[str, sp.Expr]:
    """Stopping time atan(w4/Vt)/kt and distance (a/2b) ln(1 + w4^2/Vt^2) from entry speed w4.

    Checked: the solution has w = w4 at r = stopping time, and the distance is
    the depth difference -(a/b) ln cos(kt r) there. The paper's eq. (60) writes the
    same distance as (a/b) ln sqrt(1 - w4^2/(f_min/b)); its constants C5 (eq. 38) and
    C6 (eq. 39) are -t5 and z5.
    """
    Vt, kt = brake_constants()
    sol = brake_solution()
    scales = {Vt_sym: Vt, kt_sym: kt}
    T_shown = sp.atan(w4 / Vt_sym) / kt_sym
    D_shown = a / (2 * b) * sp.log(1 + w4**2 / Vt_sym**2)
    T, D = T_shown.subs(scales), D_shown.subs(scales)
    check_zero(sol["w"].subs(r, T) - w4, r"entry velocity: $w=w_4$ at $r=t_5-t_4$", how=sp.simplify)
    check_zero(sp.exp(2 * b / a * (sol["dz_to_go"].subs(r, T) - D)) - 1, r"stopping distance: $z_5-z(t_4)$",
               how=sp.simplify)
    # eqs. (35), (38), (69): w = Vt tan(-kt (t + C5)) with C5 = -t5, and C5 from w4 at t4
    t, t4, z4 = sp.symbols("t t4 z4", real=True)
    t5, z5, C5s, C6s = sp.symbols("t5 z5 C5 C6", real=True)
    C5 = -a / sp.sqrt(-b * f_min) * sp.atan(w4 / Vt) - t4
    check_zero(Vt * sp.tan(-kt * (t + C5)) - sol["w"].subs(r, t4 + T - t), r"eq. (35) with $C_5$ of eq. (38)",
               how=sp.simplify)
    check_zero(-C5 - (t4 + T), r"$t_5=-C_5$ (eq. 69)", how=sp.simplify)
    # eq. (39): C6 = z4 - (a/b) ln|cos(-kt (t4 + C5))| is the arrival depth z5 = z4 + D
    C6 = z4 - a / b * sp.log(sp.cos(-kt * (t4 + C5)))
    check_zero(sp.exp(b / a * (C6 - (z4 + D))) - 1, r"$C_6$ of eq. (39) is $z_5=z_4+\Delta z_{54}$", how=sp.simplify)
    paper60 = a / b * sp.log(sp.sqrt(1 - w4**2 / (f_min / b)))
    check_zero(sp.exp(b / a * paper60) - sp.exp(b / a * D), "eq. (60) is the same stopping distance", how=sp.simplify)
    Wf, zf = sp.Function("w")(t), sp.Function("z")
    C5_shown = -sp.atan(w4 / Vt_sym) / kt_sym - t4
    check_zero(C5_shown.subs(scales) - C5, r"eq. (38) in the scales $V_t$, $k_t$")
    w_shown, z_shown = Vt_sym * sp.tan(kt_sym * r), z5 + a / b * sp.log(sp.cos(kt_sym * r))
    check_zero(w_shown.subs(scales) - sol["w"], r"the printed $w$ in $V_t$, $k_t$ is the emitted one")
    # the printed ln cos and the emitted (1/2) ln(1 + tan^2) compared through e^(2b/a .): 1/cos^2 = 1 + tan^2
    check_zero(sp.exp(2 * b / a * (z5 - z_shown.subs(scales))) - sp.exp(2 * b / a * sol["dz_to_go"]),
               r"the printed $z$ in $k_t$ is the emitted depth to go", how=lambda e: sp.simplify(sp.trigsimp(e)))
    register("brake", "Segment 5: the thruster brakes to rest at the target", paper="(34)-(39), (60), (67)-(69)",
             ode=(sol["ode"],), bare=(t,),
             conditions=((Wf.subs(t, t4), w4), (Wf.subs(t, t5), 0), (zf(t5), z5)),
             solution=((Wf, w_shown), (zf(t), z_shown), (r, t5 - t),
                       (t5 - t4, T_shown), (z5 - z4, D_shown), (Vt_sym, Vt), (kt_sym, kt)),
             constants=((C5s, C5_shown), (C5s, -t5), (C6s, C6.subs(C5, C5s)), (C6s, z5)),
             symbols=((f_min, "the thruster's braking force, $f_{\\min}<0$ (N)"),
                      (r, "the time left until arrival (s)"), ((t5, z5), "the arrival time and the target depth (s, m)"),
                      ((Vt_sym, kt_sym), "the brake's velocity and rate scales (m/s, 1/s)"),
                      ((C5s, C6s), "the paper's constants of eqs. (35)-(39)"), (w4, "the velocity at $t_4$ (m/s)"), ((t4, z4), "the start of the brake and its depth (s, m)")),
             substituted=r"$w$ and $z$ into the ODE; the stopping time into $w$; the paper's $C_5$, $C_6$ and "
                         r"eq. (60) into the same quantities (as exponentials where a logarithm is compared).",
             note=r"Only $w_4$ enters: the brake covers $\frac{a}{2b}\ln(1+w_4^2/V_t^2)$ in "
                  r"$\arctan(w_4/V_t)/k_t$ seconds.")
    return {"T": T, "D": D, "Vt": Vt, "kt": kt}
