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

from .common import a, b, check_numeric, check_zero, f_max, heave_ode, random_points, register, supports

s = sp.Symbol("s", nonnegative=True)  # time since the start of the hold, s
w_in = sp.Symbol("w_in", nonnegative=True)
V_sym, k_sym = sp.symbols("V_h k_h", positive=True)  # printed V and k
theta = sp.Symbol("theta", nonnegative=True)


def hold_constants():
    """V = sqrt(F/b) (terminal velocity) and k = sqrt(b F)/a (rate), eqs. (20)-(22)."""
    return sp.sqrt(f_max / b), sp.sqrt(b * f_max) / a


def hold_printed() -> dict[str, sp.Expr]:
    """The hold's velocity and depth gain in the printed symbols V, k, theta = w_in/V."""
    T = sp.tanh(k_sym * s)
    return {"w": V_sym * (theta + T) / (1 + theta * T), "dz": a / b * sp.log(sp.cosh(k_sym * s) + theta * sp.sinh(k_sym * s))}


@supports("hold.solution")
def hold_solution() -> dict[str, sp.Expr]:
    """w(s) = V (th + tanh(ks))/(1 + th tanh(ks)), z(s) - z_in = (a/b) ln(cosh ks + th sinh ks), th = w_in/V.

    Checked: ODE, dz/ds = w, and the entry state. Equivalent to the paper's
    w = V tanh(k (t + C1)) with C1 from eq. (23)/(46) (erratum 3: eqs. 20 and 51
    as printed have the exponent's sign reversed).
    """
    V, k = hold_constants()
    defs = {V_sym: V, k_sym: k, theta: w_in / V}
    shown = hold_printed()
    w, dz = (shown[n].subs(defs) for n in ("w", "dz"))
    Wf = sp.Function("w")(s)
    ode = heave_ode(Wf, s, f_max)
    how = lambda e: sp.simplify(e.rewrite(sp.exp))  # noqa: E731
    check_zero((ode.lhs - ode.rhs).subs(Wf, shown["w"]).doit().subs(defs), r"the velocity solves $a\dot w+bw^2=f_{\max}$",
               how=how)
    check_zero((shown["dz"].diff(s) - shown["w"]).subs(defs), r"the depth: $\mathrm{d}z/\mathrm{d}s=w$", how=how)
    check_zero(w.subs(s, 0) - w_in + dz.subs(s, 0), r"the entry state: $w(0)=w_{\mathrm{in}}$, $z(0)=z_{\mathrm{in}}$")
    z_in, zs = sp.Symbol("z_in", real=True), sp.Function("z")
    register("hold.solution", "Segments 2 and 3: the hold at the largest buoyancy force", paper="(19)-(27), (46)-(54)",
             ode=(ode,), bare=(s,), conditions=((Wf.subs(s, 0), w_in), (zs(0), z_in)),
             solution=((Wf, shown["w"]), (zs(s), z_in + shown["dz"]), (theta, w_in / V_sym), (V_sym, V), (k_sym, k)),
             symbols=((s, "time since the hold began, $s=t-t_1$ (s)"),
                      ((w_in, z_in), "the state at $t_1$: $w_1$, $z_1$ for a move from rest (m/s, m)"),
                      (V_sym, "the terminal velocity (m/s), approached and never reached"),
                      (k_sym, "the rate at which it is approached (1/s)"), (theta, "the entry velocity over $V$")),
             substituted=r"$w(s)$ into the ODE and $\mathrm{d}z/\mathrm{d}s$, written in exponentials; the entry "
                         r"state at $s=0$; the closed form against a 30-digit Taylor integration.",
             note=r"One arc: the velocity tends to $V$ and never reaches it, so the paper's $\varepsilon$ (eq. 48) "
                  r"and the line (26) are not needed. The tanh addition form neither overflows for long holds nor "
                  r"needs $\operatorname{artanh}(w_{\mathrm{in}}/V)$, and holds for $w_{\mathrm{in}}>V$ too.")
    return {"w": w, "dz": dz, "V": V, "k": k}


@supports("hold.constants")
def hold_constants_paper_form() -> dict[str, sp.Expr]:
    """The paper's constants (23)-(24)/(46)-(47) from (z1, w1), and the equivalence with the entry-state form.

    C1 = atanh(w1/V)/k - t1 (eq. 23 writes atanh as -1/2 ln(2V/(w1+V) - 1)) and
    C2 = z1 - (a/b) ln cosh(k (t1 + C1)) for the depth z = (a/b) ln cosh(k (t + C1)) + C2, which is
    eq. (22) after ln(1 + e^(2y)) - y = ln(2 cosh y). Checked: both forms give the same w(t) and z(t),
    and so does eq. (22) with the paper's own C2 of eq. (24).
    """
    V, k = hold_constants()
    t, t1, z1 = sp.symbols("t t1 z1", real=True)
    th = w_in / V
    C1 = sp.atanh(th) / k - t1
    C1_paper = -a / (2 * sp.sqrt(b * f_max)) * sp.log(2 * V / (w_in + V) - 1) - t1
    check_zero(C1 - C1_paper, r"$C_1$: eq. (23) is $\operatorname{artanh}(w_1/V)/k-t_1$",
               how=lambda e: sp.simplify(e.rewrite(sp.log)))
    C2 = z1 - a / b * sp.log(sp.cosh(k * (t1 + C1)))
    C2_paper = z1 - a / b * sp.log(1 + sp.exp(2 * k * (t1 + C1))) + V * t1
    sol = hold_solution()
    w_paper = V * sp.tanh(k * (t + C1))
    z_paper = a / b * sp.log(sp.cosh(k * (t + C1))) + C2
    z_eq22 = a / b * sp.log(1 + sp.exp(2 * k * (t + C1))) - V * t + C2_paper
    # SymPy does not reduce exp(2 atanh(.)): check the equivalence at 30 digits instead
    syms = (a, b, f_max, w_in, t, t1, z1)
    diff_w = sp.lambdify(syms, w_paper - sol["w"].subs(s, t - t1), "mpmath")
    diff_z = sp.lambdify(syms, z_paper - z1 - sol["dz"].subs(s, t - t1), "mpmath")
    diff_22 = sp.lambdify(syms, z_eq22 - z_paper, "mpmath")
    pts = random_points(syms, {a: (1, 1e3), b: (0.1, 10), f_max: (0.1, 1e3), w_in: (1e-4, 5e-2), t: (30, 40),
                               t1: (1, 20), z1: (0.1, 10)}, 4)
    check_numeric(lambda p: abs(diff_w(*(p[q] for q in syms))) + abs(diff_z(*(p[q] for q in syms))), pts,
                  r"the paper's $w=V\tanh k(t+C_1)$, $z=\frac{a}{b}\ln\cosh k(t+C_1)+C_2$ equal the entry-state "
                  r"form (absolute, m/s and m)", tol=1e-24)
    check_numeric(lambda p: abs(diff_22(*(p[q] for q in syms))), pts,
                  r"eq. (22) with the paper's $C_2$ of eq. (24) gives the same depth (absolute, m)", tol=1e-24)
    wt, zt = sp.Function("w")(t), sp.Function("z")(t)
    C1s, C2s = sp.symbols("C1 C2", real=True)
    # the printed forms in V, k, C1, C2: with those substituted they are the objects checked above
    shown = {"w": V_sym * sp.tanh(k_sym * (t + C1s)), "z": a / b * sp.log(sp.cosh(k_sym * (t + C1s))) + C2s,
             "z22": a / b * sp.log(1 + sp.exp(2 * k_sym * (t + C1s))) - V_sym * t + sp.Symbol("C2p")}
    fill = {V_sym: V, k_sym: k, C1s: C1, C2s: C2, sp.Symbol("C2p"): C2_paper}
    for name, target in (("w", w_paper), ("z", z_paper), ("z22", z_eq22)):
        check_zero(shown[name].subs(fill) - target, f"the printed {'eq. (22)' if name == 'z22' else '$' + name + '(t)$'} "
                                                    "with $V$, $k$, $C_1$, $C_2$ substituted is the checked one")
    register("hold.constants", "The hold in the paper's form: the constants $C_1$, $C_2$", paper="(20)-(24), (46)-(47)",
             conditions=((wt.subs(t, t1), w_in), (zt.subs(t, t1), z1)), bare=(t,),
             solution=((wt, shown["w"]), (zt, shown["z"]), (zt, shown["z22"])),
             constants=((C1s, C1.subs(k, k_sym).subs(V, V_sym)), (C1s, C1_paper), (C2s, C2.subs(C1, C1s).subs(k, k_sym)),
                        (sp.Symbol("C2p"), C2_paper.subs(C1, C1s).subs(k, k_sym).subs(V, V_sym))),
             symbols=(((t1, z1), "the start of the hold and its depth; $w_{\\mathrm{in}}=w_1$"),
                      ((C1s, C2s, sp.Symbol("C2p")), "the paper's constants; $C_2'$ is its eq. (24), which belongs to the form (22)")),
             substituted=r"both forms at 30 digits at seeded states and times (SymPy does not reduce "
                         r"$e^{2\operatorname{artanh}}$); $C_1$ against eq. (23) symbolically.",
             note=r"Erratum 3: eqs. (20) and (51) as printed give $w=-V\tanh k(t+C_1)$; (21)-(23), (46), (50) agree "
                  r"with the corrected sign.")
    return {"C1": C1, "C2": C2}


@supports("hold.log_cosh")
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
    how = lambda x_: sp.simplify(x_.rewrite(sp.exp))  # noqa: E731
    check_zero(sp.exp(small.subs(e, sp.exp(u) - 1)) - sp.exp(exact), r"small-$u$ form, $e=e^u-1$", how=how)
    check_zero(sp.exp(large) - sp.exp(exact), r"large-$u$ form", how=how)
    # tanh u from the same exponential, so that a hold step costs one exp and one log: with e = expm1(u),
    # e^(2u) - 1 = e (e + 2) (all terms positive); with E = exp(-2u), (1 - E)/(1 + E)
    tanh_small = e * (e + 2) / (e * (e + 2) + 2)
    E = sp.exp(-2 * u)
    tanh_large = (1 - E) / (1 + E)
    check_zero(tanh_small.subs(e, sp.exp(u) - 1) - sp.tanh(u), r"$\tanh u$ from $e=e^u-1$", how=how)
    check_zero(tanh_large - sp.tanh(u), r"$\tanh u$ from $e^{-2u}$", how=how)
    ell = sp.Function("log_cosh_ratio")(u, th)
    register("hold.log_cosh", "The hold's depth without overflow or cancellation",
             solution=((ell, exact), (ell, small), (ell, large), (sp.Function("tanh")(u), tanh_small),
                       (sp.Function("tanh")(u), tanh_large)),
             symbols=((u, "$ks$"), (e, "$e^u-1$, computed as expm1"), (ell, "the hold's depth gain over $a/b$")),
             substituted="$e^{\\ell}$ of each form, and each $\\tanh$, written in exponentials, against "
                         "$\\cosh u+\\vartheta\\sinh u$ and $\\tanh u$.",
             note="Not in the paper. The first forms are used for $u\\le1$ (log1p, exact for millimetre moves), "
                  "the second beyond (no overflow for holds of hours); one exponential gives both the depth "
                  "and the velocity.")
    return {"small_arg": e * (e + th * (e + 2)) / (2 * (1 + e)), "large": large, "u": u, "theta": th, "e": e,
            "tanh_small": tanh_small, "tanh_large": tanh_large}


def paper_eq20_as_printed() -> sp.Expr:
    """Eq. (20) exactly as printed: its exponent has +2/a sqrt(b f_max)(t + C1)."""
    t, C1 = sp.symbols("t C1", real=True)
    V, k = hold_constants()
    return 2 * V / (1 + sp.exp(2 * k * (t + C1))) - V, t, C1


@supports("hold.solution")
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

    check_numeric(res, pts[:2], r"$w$, $z$ against a 30-digit Taylor integration (m/s; m relative to $1+|z|$)",
                  tol=1e-20)
