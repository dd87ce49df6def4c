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
from .common import a, b, check_zero, f_max, f_min, reduce, register, supports
from .latex import tex

c_up, c_down, D = sp.symbols("c_up c_down D", positive=True)
#: eq. (48): w_2c = eps V with eps ~ 1; the paper's figures need eps = 1 - 1e-5.
EPS = 1 - sp.Rational(1, 10**5)


# the printed recipe's own names: V, k, V_t, the series values q1 = y0(t1), q3 = y0'(t1) (Sec. 4.1) and
# l1..l4 = k0, k1, k0', k1' at t3 - t4 (Sec. 4.1), and every intermediate result of Sec. 4
V_p, k_p, Vt_p = sp.symbols("V_h k_h V_t", positive=True)
q1, q3, l1, l2, l3, l4 = sp.symbols("q1 q3 l1 l2 l3 l4", real=True)
STEP_NAMES = ("t1", "z1", "w1", "C1", "C2", "w2c", "t2", "z2", "w2", "C3", "w3", "w4", "beta", "dz43", "dz54", "z4",
              "z3", "t3", "t4", "t5")
STEP = {n: sp.Symbol(n, real=True) for n in STEP_NAMES}


def recipe_steps(eps) -> tuple:
    """Sec. 4 of the paper as printed, each step in the names of the earlier ones: ((name, formula), ...)."""
    S = STEP
    return (
        (S["t1"], f_max / c_up),
        (S["z1"], a / b * sp.log(q1)),  # eq. (43), a0 = 1, a1 = 0
        (S["w1"], a / b * q3 / q1),  # eq. (44)
        (S["C1"], -a / (2 * sp.sqrt(b * f_max)) * sp.log(2 * V_p / (S["w1"] + V_p) - 1) - S["t1"]),  # eq. (46)
        (S["C2"], S["z1"] - a / b * sp.log(1 + sp.exp(2 * k_p * (S["t1"] + S["C1"]))) + V_p * S["t1"]),  # eq. (47)
        (S["w2c"], eps * V_p),  # eq. (48)
        (S["t2"], -a / (2 * sp.sqrt(b * f_max)) * sp.log(2 * V_p / (S["w2c"] + V_p) - 1) - S["C1"]),  # eq. (49)
        (S["z2"], a / b * sp.log(1 + sp.exp(2 * k_p * (S["t2"] + S["C1"]))) - V_p * S["t2"] + S["C2"]),  # eq. (50)
        (S["w2"], 2 * V_p / (1 + sp.exp(-2 * k_p * (S["t2"] + S["C1"]))) - V_p),  # eq. (51), sign corrected
        (S["C3"], S["z2"] - S["w2"] * S["t2"]),  # eq. (53)
        (S["w3"], V_p),  # eq. (54)
        (S["w4"], (-(a / b) * l3 + l1 * S["w3"]) / (l4 - (b / a) * l2 * S["w3"])),  # eq. (55)
        (S["beta"], b / a * S["w4"]),  # eq. (56)
        (S["dz43"], a / b * sp.log(1 / (l1 + S["beta"] * l2))),  # eq. (59), h1 = 1, h2 = 0, n1 = beta n0
        (S["dz54"], a / b * sp.log(sp.sqrt(1 - S["w4"] ** 2 / (f_min / b)))),  # eq. (60)
        (S["z4"], D - S["dz54"]),  # eq. (61)
        (S["z3"], S["z4"] - S["dz43"]),  # eqs. (62)-(63), a/b restored
        (S["t3"], (S["z3"] - S["C3"]) / S["w3"]),  # eq. (64)
        (S["t4"], S["t3"] + f_max / c_down),  # eq. (65)
        (S["t5"], S["t4"] + a / sp.sqrt(-b * f_min) * sp.atan(S["w4"] / Vt_p)),  # eqs. (67)-(69)
    )


@supports("paper.recipe")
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
    l1_, l2_, l3_, l4_ = (e.subs(at) for e in (y0, y1, y0p, y1p))
    w4 = (-(a / b) * l3_ + l1_ * w3) / (l4_ - (b / a) * l2_ * w3)  # eq. (55)
    beta = b / a * w4  # eq. (56)
    dz43 = a / b * sp.log(1 / (l1_ + beta * l2_))  # eq. (59) with h1 = 1, h2 = 0 and n1 = beta n0
    dz54 = a / b * sp.log(sp.sqrt(1 - w4**2 / (f_min / b)))  # eq. (60)
    z4 = D - dz54  # eq. (61)
    z3 = z4 - dz43  # eqs. (62)-(63) with a/b restored
    t3 = (z3 - C3) / w3  # eq. (64)
    t4 = t3 + f_max / c_down  # eq. (65) (printed with c_max; erratum 11)
    t5 = t4 + a / sp.sqrt(-b * f_min) * sp.atan(w4 / Vt)  # eqs. (67)-(69)
    # the corrected (51) gives w2 = eps V: check by substitution
    check_zero((w2 - w2c).subs({a: 50, b: 10, f_max: sp.Rational(343, 100), c_up: sp.Rational(343, 2000)}),
               r"eq. (51) with the sign corrected gives $w_2=\varepsilon V$ (at $a=50$, $b=10$, $f_{\max}=3.43$)",
               how=sp.simplify)
    # the printed steps, chained back to the vehicle, are the recipe's expressions
    steps = recipe_steps(eps)
    leaves = ((q1, y0.subs(at1)), (q3, y0p.subs(at1)), (l1, l1_), (l2, l2_), (l3, l3_), (l4, l4_),
              (V_p, V), (k_p, k), (Vt_p, Vt))
    chain = tuple(reversed(steps[:-1])) + leaves
    out = {"t1": t1, "t2": t2, "t3": t3, "t4": t4, "t5": t5, "z1": z1, "z2": z2, "z3": z3, "z4": z4,
           "w1": w1, "w2": w2, "w3": w3, "w4": w4, "dz43": dz43, "dz54": dz54, "C1": C1, "C2": C2, "C3": C3,
           "beta": beta}
    for sym_, shown in steps:
        name = str(sym_)
        if name in ("t5", "t3", "w4", "z3", "C2", "beta"):
            e = shown
            for s2, v2 in chain:
                e = e.subs(s2, v2)
            check_zero(e - out[name], f"the printed step for ${tex_name(name)}$, chained back to the vehicle, is the "
                                      "emitted expression", how=sp.simplify)
    register("paper.recipe", "The paper's recipe, as it computes (method='paper')", paper="(40)-(69)",
             solution=steps,
             constants=((q1, sp.Function("y_0")(sp.Symbol("t1")) ), (q3, sp.Function("y_0")(s_).diff(s_).subs(s_, sp.Symbol("t1"))),
                        (l1, sp.Function("k_0")(sp.Symbol("t3") - sp.Symbol("t4"))), (l3, sp.Function("k_0")(s_).diff(s_).subs(s_, sp.Symbol("t3") - sp.Symbol("t4")))),
             symbols=((sp.Function("k_0")(s_), "the paper's $k_0$ of Sec. 3.4 (its $y_0$ with $\\sigma_4$; $k_1$ its $y_1$)"),
                      ((q1, q3), "the paper's names for $y_0(t_1)$ and $\\dot y_0(t_1)$ with $\\sigma=\\sigma_1$"),
                      ((l1, l2, l3, l4), "$k_0$, $k_1$, $\\dot k_0$, $\\dot k_1$ at $t_3-t_4=-f_{\\max}/c_{\\mathrm{down}}$, "
                           "the four-term series with $\\sigma=\\sigma_4$"),
                      (D, "the distance of the move (m)"), ((STEP["dz43"], STEP["dz54"]), "the depth gains "
                                                                         "of segments 4 and 5 (m)"),
                      (STEP["w2c"], "the paper's $\\varepsilon V$ (eq. 48), with $\\varepsilon=1-10^{-5}$")),
             substituted=r"each printed step into the next, back to the vehicle's parameters, against the expressions "
                         r"hugtot emits for method='paper'; the corrected eq. (51) at the paper's vehicle.",
             note=r"Four-term series (10)-(11), $\sigma_4$ in both $k$ series (erratum 4), the sign of (51) corrected "
                  r"(erratum 3), $a/b$ restored in (62) (erratum 5, so $n_0$ cancels, erratum 7), and $\varepsilon=1-10^{-5}$, "
                  r"which the paper's printed $t_2$ requires. Everything else as printed, including the line (64) with "
                  r"$w_3=V$ but $C_3$ from $w_2=\varepsilon V$ (erratum 10). Closed form: no root finding.")
    return out


def tex_name(name: str) -> str:
    return tex(STEP.get(name, sp.Symbol(name)))


@supports("paper.segments")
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
    how = lambda e: reduce(e.rewrite(sp.exp))  # noqa: E731
    for name, (zz, ww, wd), var in (("2", seg2, t), ("3", seg3, t), ("5", seg5, t)):
        check_zero(zz.diff(var) - ww, f"segment {name}: $\\dot z=w$", how=how)
        force = {"2": f_max, "3": f_max, "5": f_min}[name]
        check_zero(a * ww.diff(var) + b * ww**2 - force, f"segment {name} solves $a\\dot w+bw^2={tex(force)}$", how=how)
        check_zero(ww.diff(var) - wd, f"segment {name}: the printed $\\dot w$ is $\\mathrm{{d}}w/\\mathrm{{d}}t$", how=how)
    for name, (zz, ww, wd), var in (("1", seg1, t), ("4", seg4, tau)):
        check_zero(zz.diff(var) - ww, f"segment {name}: $\\dot z=w$")
        check_zero(ww.diff(var) - wd, f"segment {name}: the printed $\\dot w$ is $\\mathrm{{d}}w/\\mathrm{{d}}t$")
    # the printed forms, in V, k, V_t, k_t and the series functions y_0(t), k(tau), are the emitted ones
    Y0, Kf = sp.Function("y_0")(t), sp.Function("k")(tau)
    kt_p = sp.Symbol("k_t", positive=True)
    sc = {V_p: V, k_p: k, Vt_p: Vt, kt_p: kt}
    Ep = sp.exp(-2 * k_p * (t + C1))
    shown = {
        "1": (a / b * sp.log(Y0), a / b * Y0.diff(t) / Y0, a / b * (Y0.diff(t, 2) / Y0 - (Y0.diff(t) / Y0) ** 2)),
        "2": (a / b * sp.log(1 + sp.exp(2 * k_p * (t + C1))) - V_p * t + C2, V_p * sp.tanh(k_p * (t + C1)),
              4 * f_max / a * Ep / (1 + Ep) ** 2),
        "3": (V_p * t + C3, V_p, sp.Integer(0)),
        "4": (a / b * sp.log(Kf) + C4, a / b * Kf.diff(tau) / Kf, a / b * (Kf.diff(tau, 2) / Kf - (Kf.diff(tau) / Kf) ** 2)),
        "5": (a / b * sp.log(sp.cos(kt_p * (t5 - t))) + z5, Vt_p * sp.tan(kt_p * (t5 - t)),
              f_min / a / sp.cos(kt_p * (t5 - t)) ** 2),
    }
    emitted = {"1": seg1, "2": seg2, "3": seg3, "4": seg4, "5": seg5}
    fill = {Y0: y0, Kf: kk}
    for name, forms in shown.items():
        for form, target in zip(forms, emitted[name]):
            check_zero(form.subs(fill).doit().subs(sc) - target, f"segment {name}: the printed form is the emitted one",
                       how=sp.simplify)
    zt, wt, wdt = sp.Function("z_d")(t), sp.Function("w_d")(t), sp.Function("w_d")(t).diff(t)
    rows = []
    for name, forms in shown.items():
        rows += [(zt, forms[0]), (wt, forms[1]), (wdt, forms[2])]
    register("paper.segments", "The paper's desired trajectory, segment by segment (method='paper')",
             paper="(15)-(17), (20)-(22), (26), (30)-(32), (35)-(37)", bare=(t, tau),
             solution=(r"Segment 1, $0\le t\le t_1$, eqs. (15)-(17) with (10):",) + tuple(rows[:3]) + ((Y0, y0),)
             + (r"Segment 2, $t_1\le t\le t_2$, eqs. (20)-(22), the sign of (20) corrected:",) + tuple(rows[3:6])
             + (r"Segment 3, $t_2\le t\le t_3$, eq. (26), the line:",) + tuple(rows[6:9])
             + (r"Segment 4, $t_3\le t\le t_4$, eqs. (30)-(32):",) + tuple(rows[9:12])
             + ((Kf, kk.subs({sp.Symbol("beta", real=True): beta})),)
             + (r"Segment 5, $t_4\le t\le t_5$, eqs. (35)-(37):",) + tuple(rows[12:]),
             symbols=((Y0, "the paper's four-term $y_0$ with $\\sigma_1$, in $t$ with $t_0=0$"),
                      ((C3, C4), "the line's constant (eq. 27) and segment 4's; $C_4=z_4$ (eq. 62 with $a/b$), $C_5=-t_5$, $C_6=z_5$"),
                      (Kf, "$k_0+\\beta k_1$ ($n_0=1$, $n_1=\\beta n_0$, eq. 58), in $\\tau=t-t_4\\le0$"),
                      ((zt, wt), "the desired depth and velocity (m, m/s)")),
             substituted=r"each printed form into $\dot z=w$ and its $\dot w$, segments 2, 3, 5 also into their ODE; "
                         r"the forms in $V$, $k$, $y_0$, $k$ against the expressions hugtot emits.",
             note=r"Segments 1 and 4 solve their ODE only up to the series' truncation (erratum 9).")
    return {"seg1": ((a, b, c_up, t), seg1), "seg2": ((a, b, f_max, C1, C2, t), seg2),
            "seg3": ((b, f_max, C3, t), seg3), "seg4": ((a, b, c_down, beta, C4, tau), seg4),
            "seg5": ((a, b, f_min, t5, z5, t), seg5)}
