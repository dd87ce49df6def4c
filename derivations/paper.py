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
            "w1": w1, "w2": w2, "w3": w3, "w4": w4, "dz43": dz43, "dz54": dz54}
