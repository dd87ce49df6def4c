"""Hold segment (paper segments 2 and 3): a w' + b w^2 = F with constant F > 0.

Replaces eqs. (19)-(27), (46)-(54). The paper splits the arc at w2 = eps V
(eq. 48), but under constant force the velocity only tends to V: segments 2
and 3 are one tanh arc. Written from the entry state (w_in at s = 0) with the
tanh addition theorem, so that neither atanh(w_in/V) nor cosh overflows for
hold times of hours, and valid for w_in > V too (the coth branch).
"""
from __future__ import annotations

import mpmath
import sympy as sp

from .common import a, b, check_numeric, check_zero, f_max, random_points, register

s = sp.Symbol("s", nonnegative=True)  # time since the start of the hold, s
w_in = sp.Symbol("w_in", nonnegative=True)


def hold_constants():
    """V = sqrt(F/b) (terminal velocity) and k = sqrt(b F)/a (rate), eqs. (20)-(22)."""
    return sp.sqrt(f_max / b), sp.sqrt(b * f_max) / a


def hold_solution() -> dict[str, sp.Expr]:
    """w(s) = V (th + tanh(ks))/(1 + th tanh(ks)), z(s) - z_in = (a/b) ln(cosh ks + th sinh ks), th = w_in/V.

    Checked: ODE, dz/ds = w, and the entry state. Equivalent to the paper's
    w = V tanh(k (t + C1)) with C1 from eq. (23)/(46) (erratum 3: eqs. 20 and 51
    as printed have the exponent's sign reversed).
    """
    V, k = hold_constants()
    th = w_in / V
    T = sp.tanh(k * s)
    w = V * (th + T) / (1 + th * T)
    dz = a / b * sp.log(sp.cosh(k * s) + th * sp.sinh(k * s))
    check_zero(sp.simplify((a * w.diff(s) + b * w**2 - f_max).rewrite(sp.exp)), "hold velocity solves a w' + b w^2 = f_max")
    check_zero(sp.simplify((dz.diff(s) - w).rewrite(sp.exp)), "hold depth: dz/ds = w")
    check_zero(w.subs(s, 0) - w_in + dz.subs(s, 0), "hold entry state")
    register("hold.solution", "Hold at constant force (segments 2+3)",
             r"w=V\frac{\vartheta+\tanh ks}{1+\vartheta\tanh ks},\; z-z_1=\frac{a}{b}\ln(\cosh ks+\vartheta\sinh ks),\;"
             r"\vartheta=\frac{w_1}{V},\;V=\sqrt{\frac{f_{max}}{b}},\;k=\frac{\sqrt{b f_{max}}}{a}",
             "(20)-(27), (46)-(54)",
             "One arc: the velocity tends to V and never reaches it, so the paper's eps (48) and the line (26) vanish.")
    return {"w": w, "dz": dz, "V": V, "k": k}


def hold_constants_paper_form() -> dict[str, sp.Expr]:
    """The paper's constants (23)-(24)/(46)-(47) from (z1, w1), and the equivalence with the entry-state form.

    C1 = atanh(w1/V)/k - t1 (eq. 23 writes atanh as -1/2 ln(2V/(w1+V) - 1)) and
    C2 = z1 - (a/b) ln cosh(k (t1 + C1)) + V t1 - V t1 for the depth z = (a/b) ln cosh(k (t + C1)) + C2, which is
    eq. (22) after ln(1 + e^(2y)) - y = ln(2 cosh y). Checked: both forms give the same w(t) and z(t).
    """
    V, k = hold_constants()
    t, t1, z1 = sp.symbols("t t1 z1", real=True)
    th = w_in / V
    C1 = sp.atanh(th) / k - t1
    C1_paper = -a / (2 * sp.sqrt(b * f_max)) * sp.log(2 * V / (w_in + V) - 1) - t1
    check_zero(sp.simplify((C1 - C1_paper).rewrite(sp.log)), "hold C1: eq. (23) is atanh(w1/V)/k - t1")
    C2 = z1 - a / b * sp.log(sp.cosh(k * (t1 + C1)))
    sol = hold_solution()
    w_paper = V * sp.tanh(k * (t + C1))
    z_paper = a / b * sp.log(sp.cosh(k * (t + C1))) + C2
    # SymPy does not reduce exp(2 atanh(.)): check the equivalence at 30 digits instead
    syms = (a, b, f_max, w_in, t, t1, z1)
    diff_w = sp.lambdify(syms, w_paper - sol["w"].subs(s, t - t1), "mpmath")
    diff_z = sp.lambdify(syms, z_paper - z1 - sol["dz"].subs(s, t - t1), "mpmath")
    pts = random_points(syms, {a: (1, 1e3), b: (0.1, 10), f_max: (0.1, 1e3), w_in: (1e-4, 5e-2), t: (30, 40),
                               t1: (1, 20), z1: (0.1, 10)}, 4)
    check_numeric(lambda p: abs(diff_w(*(p[q] for q in syms))) + abs(diff_z(*(p[q] for q in syms))), pts,
                  "hold: the paper's tanh / log-cosh form with C1, C2 equals the entry-state form", tol=1e-24)
    return {"C1": C1, "C2": C2}


def log_cosh_ratio() -> dict[str, sp.Expr]:
    """ln(cosh u + th sinh u) without overflow or cancellation, u = k s >= 0.

    Small u: log1p(e (e + th (e + 2)) / (2 (1 + e))) with e = expm1(u);
    large u: u + ln((1 + th)/2 + (1 - th) exp(-2u)/2). Both checked equal to the
    defining expression; the planner switches at u = 1.
    """
    u, th, e = sp.symbols("u theta e", nonnegative=True)
    exact = sp.log(sp.cosh(u) + th * sp.sinh(u))
    small = sp.log(1 + e * (e + th * (e + 2)) / (2 * (1 + e)))
    large = u + sp.log((1 + th) / 2 + (1 - th) * sp.exp(-2 * u) / 2)
    check_zero(sp.simplify((sp.exp(small.subs(e, sp.exp(u) - 1)) - sp.exp(exact)).rewrite(sp.exp)),
               "log-cosh ratio, small-u form")
    check_zero(sp.simplify((sp.exp(large) - sp.exp(exact)).rewrite(sp.exp)), "log-cosh ratio, large-u form")
    # tanh u from the same exponential, so that a hold step costs one exp and one log: with e = expm1(u),
    # e^(2u) - 1 = e (e + 2) (all terms positive); with E = exp(-2u), (1 - E)/(1 + E)
    tanh_small = e * (e + 2) / (e * (e + 2) + 2)
    E = sp.exp(-2 * u)
    tanh_large = (1 - E) / (1 + E)
    check_zero(sp.simplify((tanh_small.subs(e, sp.exp(u) - 1) - sp.tanh(u)).rewrite(sp.exp)), "tanh u from expm1(u)")
    check_zero(sp.simplify((tanh_large - sp.tanh(u)).rewrite(sp.exp)), "tanh u from exp(-2u)")
    return {"small_arg": e * (e + th * (e + 2)) / (2 * (1 + e)), "large": large, "u": u, "theta": th, "e": e,
            "tanh_small": tanh_small, "tanh_large": tanh_large}


def paper_eq20_as_printed() -> sp.Expr:
    """Eq. (20) exactly as printed: its exponent has +2/a sqrt(b f_max)(t + C1)."""
    t, C1 = sp.symbols("t C1", real=True)
    V, k = hold_constants()
    return 2 * V / (1 + sp.exp(2 * k * (t + C1))) - V, t, C1


def hold_oracle_checks(n: int = 4) -> None:
    sol = hold_solution()
    pts = random_points([a, b, f_max, w_in, s], {a: (1, 1e3), b: (0.1, 1e3), f_max: (0.01, 1e3),
                                                 w_in: (1e-3, 2), s: (1e-2, 1e2)}, n)
    fw = sp.lambdify((a, b, f_max, w_in, s), sol["w"], "mpmath")
    fz = sp.lambdify((a, b, f_max, w_in, s), sol["dz"], "mpmath")

    def res(pt):
        A_, B_, F_, W_, S_ = (pt[k] for k in (a, b, f_max, w_in, s))
        ode = mpmath.odefun(lambda tt, y: [y[1], (F_ - B_ * y[1] ** 2) / A_], 0, [0, W_])
        z_, w_ = ode(S_)
        return abs(z_ - fz(A_, B_, F_, W_, S_)) / (1 + abs(z_)) + abs(w_ - fw(A_, B_, F_, W_, S_))

    check_numeric(res, pts[:2], "hold vs 30-digit Taylor integration", tol=1e-20)
