"""The paper's own recipe (Sec. 4, eqs. 40-69), as the paper computes it.

Kept as a method of its own so a user sees what the approximation costs.
Four-term series (10)-(11) for both ramps, eps = 1 - 1e-5 in eq. (48),
sigma_4 in both k series (erratum 4), the sign of eq. (51) corrected
(erratum 3) and the factor a/b restored in eq. (62) (erratum 5; with it the
arbitrary n_0 of eq. (57) cancels, erratum 7). Everything else is as printed,
including the line (64) with w3 = V but C3 from w2 = eps V (erratum 10).
The recipe is closed form: no root finding. Distances are from z0 = 0 along
the direction of motion; the planner adds z0 and the mirror for ascent.
"""
from __future__ import annotations

import sympy as sp

from . import ramp
from .common import a, b, check_zero, f_max, f_min, register

c_up, c_down, D = sp.symbols("c_up c_down D", positive=True)
#: eq. (48): w_2c = eps V with eps ~ 1; the paper's figures need eps = 1 - 1e-5.
EPS = 1 - sp.Rational(1, 10**5)


def paper_recipe(eps=EPS) -> dict[str, sp.Expr]:
    """Eqs. (40)-(69) in order; returns t1..t5, z1..z4, w1..w4 as expressions of the vehicle and D."""
    pf = ramp.paper_four_term()
    s_, sig = pf["s"], pf["sigma"]
    y0, y1, y0p, y1p = pf["y0"], pf["y1"], pf["y0p"], pf["y1p"]
    V = sp.sqrt(f_max / b)
    k = sp.sqrt(b * f_max) / a
    Vt = sp.sqrt(-f_min / b)
    sigma1 = b * c_up / a**2  # eq. (12)
    sigma4 = -b * c_down / a**2  # Sec. 3.4 with c_min = -c_down (erratum 4: also in k1)
    t1 = f_max / c_up
    at1 = {s_: t1, sig: sigma1}
    # 4.1: a0 = 1, a1 = 0 (erratum 2); C0 = z0 since y0(t0) = 1
    z1 = a / b * sp.log(y0.subs(at1))  # eq. (43)
    w1 = a / b * y0p.subs(at1) / y0.subs(at1)  # eq. (44)
    # 4.2
    C1 = -a / (2 * sp.sqrt(b * f_max)) * sp.log(2 * V / (w1 + V) - 1) - t1  # eq. (46)
    C2 = z1 - a / b * sp.log(1 + sp.exp(2 * k * (t1 + C1))) + V * t1  # eq. (47)
    w2c = eps * V  # eq. (48)
    t2 = -a / (2 * sp.sqrt(b * f_max)) * sp.log(2 * V / (w2c + V) - 1) - C1  # eq. (49)
    z2 = a / b * sp.log(1 + sp.exp(2 * k * (t2 + C1))) - V * t2 + C2  # eq. (50)
    w2 = 2 * V / (1 + sp.exp(-2 * k * (t2 + C1))) - V  # eq. (51), sign corrected
    # 4.3
    C3 = z2 - w2 * t2  # eq. (53)
    w3 = V  # eq. (54)
    tau = -f_max / c_down  # t3 - t4 = f_max/c_min
    at = {s_: tau, sig: sigma4}
    l1, l2, l3, l4 = (e.subs(at) for e in (y0, y1, y0p, y1p))
    w4 = (-(a / b) * l3 + l1 * w3) / (l4 - (b / a) * l2 * w3)  # eq. (55)
    beta = b / a * w4  # eq. (56)
    dz43 = a / b * sp.log(1 / (l1 + beta * l2))  # eq. (59) with h1 = 1, h2 = 0 and n1 = beta n0
    dz54 = a / b * sp.log(sp.sqrt(1 - w4**2 / (f_min / b)))  # eq. (60)
    z4 = D - dz54  # eq. (61)
    z3 = z4 - dz43  # eqs. (62)-(63) with a/b restored
    t3 = (z3 - C3) / w3  # eq. (64)
    t4 = t3 + f_max / c_down  # eq. (65) (printed with c_max; erratum 11)
    t5 = t4 + a / sp.sqrt(-b * f_min) * sp.atan(w4 / Vt)  # eqs. (67)-(69)
    # the corrected (51) gives w2 = eps V: check by substitution
    check_zero(sp.simplify((w2 - w2c).subs({a: 50, b: 10, f_max: sp.Rational(343, 100), c_up: sp.Rational(343, 2000)})),
               "paper eq. (51) with the sign corrected gives w2 = eps V")
    register("paper.recipe", "The paper's recipe (method='paper')",
             r"t_3=\frac{z_3-C_3}{w_3},\;C_3=z_2-w_2t_2,\;w_3=\sqrt{f_{max}/b},\;w_2=\varepsilon\sqrt{f_{max}/b},\;"
             r"\varepsilon=1-10^{-5}", "(40)-(69)",
             "Four-term series, sigma_4 in both k series, sign of (51) and a/b of (62) corrected.")
    return {"t1": t1, "t2": t2, "t3": t3, "t4": t4, "t5": t5, "z1": z1, "z2": z2, "z3": z3, "z4": z4,
            "w1": w1, "w2": w2, "w3": w3, "w4": w4, "dz43": dz43, "dz54": dz54, "C1": C1, "C2": C2, "C3": C3,
            "beta": beta}


def paper_segments() -> dict[str, tuple[tuple[sp.Symbol, ...], tuple[sp.Expr, sp.Expr, sp.Expr]]]:
    """The paper's desired trajectory, segment by segment, as it prints it: (inputs, (z, w, w_dot)).

    Segment 1: eqs. (15)-(17) with the four-term y0 (10); 2: eqs. (20)-(22) with the sign of (20)
    corrected; 3: the line (26); 4: eqs. (30)-(32) with k = k0 + beta k1 (n0 = 1, n1 = beta n0 of
    eq. 58) in tau = t - t4, the four-term k series with sigma_4, and C4 = z4 (eq. 62 with a/b); 5: eqs.
    (35)-(37) with C5 = -t5, C6 = z5. Checked: where the paper is exact (segments 2, 3, 5) the
    expressions solve the ODE; segments 1 and 4 leave the truncation residual the audit quantifies.
    """
    pf = ramp.paper_four_term()
    s_, sig = pf["s"], pf["sigma"]
    t, C1, C2, C3, beta, C4, t5, z5 = sp.symbols("t C1 C2 C3 beta C4 t5 z5", real=True)
    tau = sp.Symbol("tau", real=True)
    V, k = sp.sqrt(f_max / b), sp.sqrt(b * f_max) / a
    Vt, kt = sp.sqrt(-f_min / b), sp.sqrt(-b * f_min) / a
    y0 = pf["y0"].subs({s_: t, sig: b * c_up / a**2})
    seg1 = (a / b * sp.log(y0), a / b * y0.diff(t) / y0, a / b * (y0.diff(t, 2) / y0 - (y0.diff(t) / y0) ** 2))
    E = sp.exp(-2 * k * (t + C1))
    seg2 = (a / b * sp.log(1 + sp.exp(2 * k * (t + C1))) - V * t + C2, V * sp.tanh(k * (t + C1)),
            4 * f_max / a * E / (1 + E) ** 2)
    seg3 = (V * t + C3, V, sp.Integer(0))
    sig4 = -b * c_down / a**2
    kk = pf["y0"].subs({s_: tau, sig: sig4}) + beta * pf["y1"].subs({s_: tau, sig: sig4})
    seg4 = (a / b * sp.log(kk) + C4, a / b * kk.diff(tau) / kk, a / b * (kk.diff(tau, 2) / kk - (kk.diff(tau) / kk) ** 2))
    th = kt * (t5 - t)
    seg5 = (a / b * sp.log(sp.cos(th)) + z5, Vt * sp.tan(th), f_min / a / sp.cos(th) ** 2)
    for name, (zz, ww, wd), var in (("2", seg2, t), ("3", seg3, t), ("5", seg5, t)):
        check_zero((zz.diff(var) - ww).rewrite(sp.exp), f"paper segment {name}: dz/dt = w")
        force = {"2": f_max, "3": f_max, "5": f_min}[name]
        check_zero((a * ww.diff(var) + b * ww**2 - force).rewrite(sp.exp), f"paper segment {name} solves its ODE")
        check_zero((ww.diff(var) - wd).rewrite(sp.exp), f"paper segment {name}: w_dot = dw/dt")
    for name, (zz, ww, wd), var in (("1", seg1, t), ("4", seg4, tau)):
        check_zero(zz.diff(var) - ww, f"paper segment {name}: dz/dt = w")
        check_zero(ww.diff(var) - wd, f"paper segment {name}: w_dot = dw/dt")
    return {"seg1": ((a, b, c_up, t), seg1), "seg2": ((a, b, f_max, C1, C2, t), seg2),
            "seg3": ((b, f_max, C3, t), seg3), "seg4": ((a, b, c_down, beta, C4, tau), seg4),
            "seg5": ((a, b, f_min, t5, z5, t), seg5)}
