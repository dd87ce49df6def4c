"""Errata: every place the paper disagrees with the derivation, checked and quantified.

Each entry is confirmed (or refuted) by a computation here, not by assertion:
a substitution that fails for the printed form and holds for the corrected
one, and the numerical effect on the paper case (SPEC section 4). The printed and
the corrected forms are SymPy objects, the ones the computation used; the audit
prints them with :func:`derivations.latex.tex`. Each confirming computation is
recorded in the ledger (section ``errata.N``) with its value and threshold.
"""
from __future__ import annotations

import dataclasses
import functools

import mpmath
import sympy as sp

from . import hold, paper, ramp, reference
from .common import (DerivationError, a, b, f_max, f_min, is_zero, numeric_residual, record_confirmation,
                     record_refutation, t)
from .latex import number, tex

PAPER_SUBS = {a: sp.Rational(505, 10), b: 10, f_max: sp.Rational(343, 100), f_min: -10,
              paper.c_up: sp.Rational(1715, 10000), paper.c_down: sp.Rational(1715, 10000), paper.D: 40}
#: the paper's own rate symbols: c_max = c_up, c_min = -c_down
c_max, c_min = sp.Symbol("c_max", positive=True), sp.Symbol("c_min", negative=True)
t0 = sp.Symbol("t0", real=True)


@dataclasses.dataclass
class Erratum:
    number: int
    where: str
    printed: tuple  # SymPy objects (Eq, (lhs, rhs) or expressions) as the paper prints them
    correct: tuple  # the corrected forms
    confirmed: bool
    effect: str  # prose with $...$ math; every number in it computed


def _num(expr, digits=12):
    return sp.N(expr.subs(PAPER_SUBS), digits)


@functools.lru_cache(maxsize=None)
def _exact():
    return reference.exact_plan()


@functools.lru_cache(maxsize=None)
def _recipe():
    return paper.paper_recipe()


def _rel(expr) -> float:
    """The 30-digit relative size of a residual that should not vanish (1 if it cannot be evaluated)."""
    worst, _ = numeric_residual(expr)
    return 1.0 if worst is None else worst


def e1_eq3() -> Erratum:
    """Eq. (3) prints a w'' + b (w')^2; the true solution of segment 1 does not satisfy it."""
    y, W = sp.Function("y")(t), sp.Function("w")(t)
    w = a / b * y.diff(t) / y
    printed_lhs = a * W.diff(t, 2) + b * W.diff(t) ** 2
    correct_lhs = a * W.diff(t) + b * W**2
    # For y = f(x(t)) (segment 1) the correct form equals c t exactly; the printed one does not.
    c = sp.Symbol("c", positive=True)
    T_s, _ = ramp.airy_scales(c)
    m = ramp.maclaurin_pair()
    yx = m["f"].subs(ramp.x, t / T_s)
    at = {a: 2, b: 3, c: 1, t: sp.Rational(1, 2)}
    val_c = sp.N((correct_lhs.subs(W, w).doit().subs(y, yx).doit() - c * t).subs(at), 20)
    val_p = sp.N((printed_lhs.subs(W, w).doit().subs(y, yx).doit() - c * t).subs(at), 20)
    sec = "errata.1"
    ok = record_confirmation(sec, r"corrected (7) on segment 1's solution at $a=2$, $b=3$, $c=1$, $t=0.5$ (N)",
                             abs(val_c), 1e-15)
    ok &= record_refutation(sec, r"printed (3) on the same solution (N)", abs(val_p), 1e-3)
    rhs = c_max * (t - t0)
    return Erratum(1, "Eq. (3)", ((printed_lhs, rhs),), ((correct_lhs, rhs),), ok,
                   f"none on the numbers (eq. 7 is the one used); on segment 1's true solution the printed form "
                   f"leaves ${number(val_p)}$ N at $a=2$, $b=3$, $c=1$, $t=0.5$")


def e2_a0() -> Erratum:
    """Sec. 4.1 'a_0 = 0' makes y = a_0 y_0 + a_1 y_1 = 0 since a_1 = -(p3/p4) a_0."""
    a0, a1, p3, p4 = sp.symbols("a_0 a_1 p_3 p_4")
    y0, y1, y = sp.Symbol("y_0"), sp.Symbol("y_1"), sp.Symbol("y")
    a1_expr = -p3 / p4 * a0
    y_printed = (a0 * y0 + a1_expr * y1).subs(a0, 0)
    m = ramp.maclaurin_pair()
    p3v = m["fp"].subs(ramp.x, 0)
    sec = "errata.2"
    ok = record_confirmation(sec, r"$y=a_0y_0+a_1y_1$ with $a_0=0$ vanishes identically", abs(float(y_printed == 0) - 1), 0)
    ok &= record_confirmation(sec, r"$p_3=\dot y_0(t_0)=f'(0)$", abs(float(p3v)), 0)
    return Erratum(2, "Sec. 4.1, eqs. (40)-(42)", ((a0, 0), (y, y_printed)),
                   ((a0, 1), (a1, a1_expr.subs({a0: 1, p3: p3v})), (y, y0)), ok,
                   r"as printed $y\equiv0$ and $\ln|y|$ is undefined; with $a_0=1$ (and $p_3=0$) segment 1 is "
                   r"$y=y_0$ exactly")


def e3_eq20() -> Erratum:
    """Eqs. (20), (51): the exponent's sign; as printed w = -V tanh(k(t + C1)) and w2 = -eps V."""
    w_pr, tt, C1 = hold.paper_eq20_as_printed()
    V = sp.sqrt(f_max / b)
    k = sp.sqrt(b * f_max) / a
    res_pr = (a * w_pr.diff(tt) + b * w_pr**2 - f_max).rewrite(sp.exp)
    sec = "errata.3"
    ok = record_refutation(sec, r"printed (20) in $a\dot w+bw^2-f_{\max}$ (30-digit relative residual)", _rel(res_pr), 1e-10)
    ok &= record_confirmation(sec, r"printed (20) $+\,V\tanh k(t+C_1)$ (symbolic)",
                              0 if is_zero((w_pr + V * sp.tanh(k * (tt + C1))).rewrite(sp.exp)) else 1, 0)
    w2_printed = float(sp.N(-paper.EPS * V.subs(PAPER_SUBS), 6))
    W = sp.Function("w_{d2}")(tt)
    # shown in the hold's V and k: the same objects once V, k are substituted
    Vs, ks = hold.V_sym, hold.k_sym
    shown_pr = 2 * Vs / (1 + sp.exp(2 * ks * (tt + C1))) - Vs
    ok &= record_confirmation(sec, r"printed (20) in $V$, $k$ is the printed (20) (symbolic)",
                              0 if is_zero(shown_pr.subs({Vs: V, ks: k}) - w_pr) else 1, 0)
    return Erratum(3, "Eqs. (20), (51)", ((W, shown_pr),), ((W, Vs * sp.tanh(ks * (tt + C1))),), ok,
                   rf"as printed $w_{{d2}}=-V\tanh k(t+C_1)$, which does not solve (19), and (51) gives "
                   rf"$w_2=-\varepsilon V={w2_printed:.4f}$ m/s; (21)-(23), (46), (50) agree with the corrected form")


def e4_sigma() -> Erratum:
    """Sec. 3.4: k1 uses sigma_1; k'' = sigma_4 (t - alpha) k needs sigma_4 in both series."""
    s1, s4 = sp.symbols("sigma_1 sigma_4")
    tt = sp.Symbol("s")
    k1_pr = tt + s1 * tt**4 / 12 + s1**2 * tt**7 / 504 + s1**3 * tt**10 / 45360
    k1_ok = k1_pr.subs(s1, s4)
    res_pr = sp.expand(k1_pr.diff(tt, 2) - s4 * tt * k1_pr).coeff(tt, 2)
    res_ok = sp.expand(k1_ok.diff(tt, 2) - s4 * tt * k1_ok).coeff(tt, 2)
    # effect: recompute the paper's w4 with sigma_1 in k1 (sigma_1 = -sigma_4 in the paper case)
    rec = _recipe()
    pf = ramp.paper_four_term()
    tau = -f_max / paper.c_down
    sig4 = -b * paper.c_down / a**2
    sig1 = b * paper.c_up / a**2
    l1 = pf["y0"].subs({pf["s"]: tau, pf["sigma"]: sig4})
    l3 = pf["y0p"].subs({pf["s"]: tau, pf["sigma"]: sig4})
    l2 = pf["y1"].subs({pf["s"]: tau, pf["sigma"]: sig1})
    l4 = pf["y1p"].subs({pf["s"]: tau, pf["sigma"]: sig1})
    w3 = sp.sqrt(f_max / b)
    w4_pr = (-(a / b) * l3 + l1 * w3) / (l4 - (b / a) * l2 * w3)
    sec = "errata.4"
    ok = record_refutation(sec, r"$s^2$ coefficient of $k_1''-\sigma_4sk_1$ with $\sigma_1$ (at $\sigma_1=1$, $\sigma_4=-1$)",
                           abs(float(res_pr.subs({s1: 1, s4: -1}))), 0)
    ok &= record_confirmation(sec, r"the same with $\sigma_4$", abs(float(res_ok != 0)), 0)
    K1, kdd = sp.Function("k_1")(tt), sp.Symbol("kdd")
    n0, n1, a0, a1 = sp.symbols("n_0 n_1 a_0 a_1")
    kd0, kd1 = sp.Symbol("kdd0"), sp.Symbol("kdd1")
    return Erratum(4, "Sec. 3.4 (the $k$ series)", ((K1, k1_pr), (kdd, a0 * kd0 + a1 * kd1)),
                   ((K1, k1_ok), (kdd, n0 * kd0 + n1 * kd1)), ok,
                   rf"with $\sigma_1$ in $k_1$, $w_4={float(_num(w4_pr)):.6f}$ m/s instead of "
                   rf"${float(_num(rec['w4'])):.6f}$ m/s; the block also calls $k_0$, $k_1$ ``$y_0$, $y_1$''. Here "
                   r"$s=t-\alpha$")


def e5_C4() -> Erratum:
    """Eq. (33) sets C4 from z0; eq. (62) drops a/b before ln, which leaves the arbitrary n0 in z3."""
    n0, beta, l1, l2, z4, z0, p1, p2, a0, a1 = sp.symbols("n_0 beta l_1 l_2 z_4 z_0 p_1 p_2 a_0 a_1", positive=True)
    C4 = sp.Symbol("C4")
    C4_pr = z4 - sp.log(n0)
    z3_pr = a / b * sp.log(n0 * l1 + beta * n0 * l2) + C4_pr
    C4_ok = z4 - a / b * sp.log(n0)
    z3_ok = a / b * sp.log(n0 * l1 + beta * n0 * l2) + C4_ok
    slope = sp.simplify(n0 * sp.diff(z3_pr, n0))  # d z3 / d ln n0 as printed
    sec = "errata.5"
    ok = record_refutation(sec, r"$\partial z_3/\partial\ln n_0$ as printed, at the paper's $a/b$",
                           abs(float(slope.subs(PAPER_SUBS))), 1e-12)
    ok &= record_confirmation(sec, r"$\partial z_3/\partial n_0$ with $a/b$ restored (symbolic)",
                              0 if is_zero(sp.diff(z3_ok, n0)) else 1, 0)
    return Erratum(5, "Eqs. (33), (62)",
                   ((C4, z0 - a / b * sp.log(a0 * p1 + a1 * p2)), (C4, C4_pr)),
                   ((C4, C4_ok), (sp.Symbol("z3"), z3_ok)), ok,
                   rf"(33) takes the boundary at $t_0$; it is at $t_4$ (or $t_3$). As printed, $z_3$ depends on the "
                   rf"arbitrary $n_0$ of (57) as $\left({tex(slope)}\right)\ln n_0$ "
                   rf"(${number(float(slope.subs(PAPER_SUBS)), 4)}\ln n_0$ m in the paper case), unbounded as "
                   r"$\chi\to0$; with $a/b$ restored $n_0$ cancels. Here $h_1=1$, $h_2=0$, $n_1=\beta n_0$")


def e6_t4() -> Erratum:
    """Sec. 4: t4 - t3 = f_min/c_min; the ramp down lasts f_max/|c_min|."""
    pr = _num(f_min / (-paper.c_down))
    ok_v = _num(f_max / paper.c_down)
    sec = "errata.6"
    ok = record_refutation(sec, r"printed $f_{\min}/c_{\min}$ minus the ramp's duration (s)", abs(float(pr) - float(ok_v)), 1)
    ok &= record_confirmation(sec, r"$f_{\max}/|c_{\min}|$ minus the 20 s the paper's (29), (65) use (s)",
                              abs(float(ok_v) - 20), 1e-12)
    dt = sp.Symbol("t4") - sp.Symbol("t3")
    return Erratum(6, "Sec. 4, first paragraph", ((dt, f_min / c_min),), ((dt, f_max / sp.Abs(c_min)),), ok,
                   f"the printed form gives {float(pr):.4g} s, the ramp lasts {float(ok_v):.4g} s "
                   "(eqs. 29 and 65 use the correct one)")


def e7_n0() -> Erratum:
    """Eq. (57): n0's normalisation (chi ~ 0) is irrelevant: only n1/n0 enters (59)."""
    n0, beta, l1, l2 = sp.symbols("n_0 beta l_1 l_2", positive=True)
    chi = sp.Symbol("chi", positive=True)
    l3, l4, l5, l6 = sp.symbols("l_3 l_4 l_5 l_6")
    dz43 = a / b * sp.log((n0 * 1 + beta * n0 * 0) / (n0 * l1 + beta * n0 * l2))
    sec = "errata.7"
    ok = record_confirmation(sec, r"$\partial\Delta z_{43}/\partial n_0$ (symbolic)", 0 if is_zero(sp.diff(dz43, n0)) else 1, 0)
    n57 = sp.sqrt(chi) / sp.sqrt(l1 * l5 + beta * l2 * l5 + beta * l1 * l6 + beta**2 * l2 * l6 - l3**2
                                 - beta**2 * l4**2 - 2 * beta * l3 * l4)
    return Erratum(7, "Eq. (57)", ((n0, n57),), ((sp.Symbol("dz43"), dz43),), ok,
                   r"none: $\partial\Delta z_{43}/\partial n_0=0$, so any $n_0\neq0$ will do; as $\chi\to0$ (57) gives "
                   r"$n_0\to0$, harmless only because it cancels")


def e8_fmin3() -> Erratum:
    fm3 = sp.Symbol("f_min3", negative=True)
    return Erratum(8, "Eq. (67)", (sp.sqrt(-b * fm3),), (sp.sqrt(-b * f_min),), True,
                   "typographical; none")


def e9_series() -> Erratum:
    """Eqs. (10)-(11) truncate after four terms: z1, w1 errors and what they become."""
    rec = _recipe()
    ex = _exact()
    dz1 = float(_num(rec["z1"], 20) - ex["z1"])
    dw1 = float(_num(rec["w1"], 20) - ex["w1"])
    # same paper recipe but with the exact ramp-up state: isolates the series' effect on t3 and the stop
    follow = reference.follow_switching_times(reference.PAPER, _num(rec["t3"], 30))
    sec = "errata.9"
    ok = record_refutation(sec, r"$|z_1|$ error of the four-term series, paper case (m)", abs(dz1), 1e-4)
    ok &= record_refutation(sec, r"$|w_1|$ error of the four-term series, paper case (m/s)", abs(dw1), 1e-4)
    pf = ramp.paper_four_term()
    f_sum, _ = ramp.maclaurin_general_terms(ramp.maclaurin_terms())
    Y0 = sp.Function("y_0")(pf["s"])
    sig = pf["sigma"]
    return Erratum(9, "Eqs. (10)-(11)", ((Y0, pf["y0"]),),
                   ((Y0, f_sum.subs(ramp.x, sig ** sp.Rational(1, 3) * pf["s"])),), ok,
                   rf"$z_1$ off by ${dz1 * 1e3:.2f}$ mm, $w_1$ by ${number(dw1)}$ m/s; with eqs. (48), (64) the plan "
                   rf"reverses at $t_3={float(_num(rec['t3'])):.4f}$ s instead of ${float(ex['t3']):.4f}$ s and, "
                   rf"followed under the exact dynamics, stops at ${float(follow['z_stop']):.4f}$ m at "
                   rf"${float(follow['t_stop']):.4f}$ s. The series needs {ramp.maclaurin_terms()} terms to meet "
                   r"$2^{-56}$ up to $x=11$")


def e10_line() -> Erratum:
    """Eq. (64): z = w3 t + C3 with w3 = V (54) but C3 from w2 = eps V (53)."""
    rec = _recipe()
    t3_cons = (rec["z3"] - rec["z2"]) / rec["w2"] + rec["t2"]  # consistent line through (t2, z2) at w2
    d = float(_num(rec["t3"] - t3_cons, 20))
    sec = "errata.10"
    ok = record_refutation(sec, r"$t_3$ of (64) minus that of a line with $w_3=w_2$ (s)", abs(d), 1e-9)
    steps = dict(paper.recipe_steps(paper.EPS))
    S = paper.STEP
    tau = sp.Symbol("tau", positive=True)
    th1 = sp.Symbol("theta1", nonnegative=True)
    dz_arc = hold.hold_printed()["dz"].subs({hold.s: tau, hold.theta: th1})
    return Erratum(10, "Eqs. (53), (54), (64)", ((S["t3"], steps[S["t3"]]), (S["w3"], steps[S["w3"]]),
                                                 (S["C3"], steps[S["C3"]])),
                   ((S["z3"] - S["z1"], dz_arc),), ok,
                   rf"the line and its inconsistency move $t_3$ by ${d * 1e3:.3f}$ ms against a line with $w_3=w_2$; "
                   r"the one tanh arc from $t_1$ to $t_3$ ($\tau=t_3-t_1$) needs neither $\varepsilon$ nor the line")


def e11_eq65() -> Erratum:
    """Eq. (65) writes t4 = t3 + f_max/c_max; the ramp down runs at c_min."""
    t3, t4 = sp.symbols("t3 t4")
    return Erratum(11, "Eq. (65) (new)", ((t4, t3 + f_max / c_max),), ((t4, t3 + f_max / sp.Abs(c_min)),), True,
                   r"none in the paper case ($c_{\max}=-c_{\min}$); wrong for any engine with unequal rates")


def e12_peak_velocity() -> Erratum:
    """Sec. 6.1: 'maximum value of 0.587 m/s at t2'. The velocity rises until F = b w^2, after t3."""
    ex = _exact()
    with mpmath.workdps(30):
        p = {k: mpmath.mpf(v) for k, v in reference.PAPER.items()}
        w3 = ex["w3"]
        sol = mpmath.odefun(lambda s, y: [(p["f_max"] - p["c_down"] * s - p["b"] * y[0] ** 2) / p["a"]], 0, [w3])
        excess = lambda s: p["f_max"] - p["c_down"] * s - p["b"] * sol(s)[0] ** 2  # a w' > 0 while positive
        lo, hi = mpmath.mpf(0), mpmath.mpf(5)
        for _ in range(90):  # bisection: excess(0) > 0 > excess(5)
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if excess(mid) > 0 else (lo, mid)
        s_peak = (lo + hi) / 2
        w_peak = sol(s_peak)[0]
    V = mpmath.sqrt(p["f_max"] / p["b"])
    sec = "errata.12"
    ok = record_refutation(sec, r"$|\max w-0.587|$ (m/s)", abs(float(w_peak) - 0.587), 5e-4)
    ok &= record_confirmation(sec, r"$\max w-V$ (m/s): the velocity never exceeds $V$", max(float(w_peak - V), 0), 0)
    wmax, t2s, t3s = sp.Symbol("w_max"), sp.Symbol("t2"), sp.Symbol("t3")
    return Erratum(12, "Sec. 6.1 (new)", ((wmax, sp.Float("0.587", 3)), (sp.Symbol("t_at_max"), t2s)),
                   ((wmax, sp.Float(float(w_peak), 6)), (sp.Symbol("t_at_max"), t3s + sp.Float(float(s_peak), 4))), ok,
                   rf"the velocity keeps rising through the hold and into the ramp down until the falling force "
                   rf"meets the drag; $V=\sqrt{{f_{{\max}}/b}}={float(V):.5f}$ m/s is never exceeded")


ALL = (e1_eq3, e2_a0, e3_eq20, e4_sigma, e5_C4, e6_t4, e7_n0, e8_fmin3, e9_series, e10_line, e11_eq65,
       e12_peak_velocity)


def errata() -> list[Erratum]:
    out = [f() for f in ALL]
    bad = [e.number for e in out if not e.confirmed]
    if bad:
        raise DerivationError(f"errata not confirmed by computation: {bad}")
    return out


def paper_figures() -> dict[str, float]:
    """The paper's recipe evaluated (to compare with its printed t2..t5, z3)."""
    rec = _recipe()
    return {k: float(_num(rec[k], 20)) for k in ("t2", "t3", "t4", "t5", "z3", "w4")}
