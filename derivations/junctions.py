"""Junctions: the one relation that fixes each regime's single unknown (SPEC section 2).

Replaces the paper's Sec. 4.3-4.4 (eqs. 53-65), which fixes t3 from the line
z = w3 t + C3 with w3 = V (erratum 10). Here the plan is the zero of a residual,
with its derivative for a Newton step:

* ``hold``  (deep move): unknown the hold time tau = t3 - t1 >= 0,
  R(tau) = dz_up + dz_hold(tau) + dz_down(w3(tau)) + dz_brake(w4(w3)) - D.
* ``peak``  (short move, not in the paper): unknown the peak force 0 < P <= f_max,
  Dist(P) = dz_up(P) + dz_down(P, w_P) + dz_brake(w4) and R = Dist - D.

The two regimes meet at P = f_max, tau = 0. Everything after t3 depends only
on w3: the ramp-through gives w4, the brake covers (a/2b) ln(1 + w4^2/Vt^2).

Ramp quantities enter through the Airy kernels f, g at the ramp's Airy length X,
scaled as f = exp(L) F, g = exp(L) G (L = 0 in the series range, L = xi beyond).
Derivatives in X are taken on the unscaled f, g with f'' = X f, then the
Wronskian f g' - f' g = 1 (scaled: F Gp - Fp G = exp(-2L)) removes the
cancelling combinations.
"""
from __future__ import annotations

import mpmath
import sympy as sp

from . import brake, hold, ramp
from .common import a, b, check_numeric, check_zero, f_max, f_min, random_points, register, supports

c_up, c_down = sp.symbols("c_up c_down", positive=True)
P, tau, D = sp.symbols("P tau D", positive=True)
# kernel values at the rising ramp's length (u) and the falling ramp's length (d)
L_u, Fm1_u, Fp_u = sp.symbols("L_u Fm1_u Fp_u", nonnegative=True)
L_d, F_d, Fp_d, G_d, Gpm1_d = sp.symbols("L_d F_d Fp_d G_d Gpm1_d", nonnegative=True)
w1 = sp.Symbol("w1", nonnegative=True)
dz_up_s = sp.Symbol("dz_up", nonnegative=True)


def ramp_through_parts(beta: sp.Expr):
    """w4/V_s, ln(g' + beta g) and M = g' + beta g of the falling ramp in its scaled kernel values."""
    M = 1 + Gpm1_d + beta * G_d  # scaled g' + beta g
    return (Fp_d + beta * F_d) / M, L_d + sp.log(M), M


def _down_partials(X, beta):
    """Partials of (w4/V_s, ln M) in X and beta via Wronskian forms (derived in :func:`down_partials`)."""
    M = 1 + Gpm1_d + beta * G_d
    W = sp.exp(-2 * L_d)
    return {
        "dlnM_dX": (X * G_d + beta * (1 + Gpm1_d)) / M,
        "dlnM_dbeta": G_d / M,
        "dr_dX": (X - beta**2) * W / M**2,
        "dr_dbeta": W / M**2,
    }


def kernel_display(up: bool = True, down: bool = True) -> dict:
    """Scaled kernel values written as the Airy kernels they stand for (series range, L = 0), for printing."""
    f, g = sp.Function("f"), sp.Function("g")
    out = {}
    if up:
        out.update({L_u: 0, Fm1_u: f(X_u) - 1, Fp_u: f(X_u).diff(X_u)})
    if down:
        out.update({L_d: 0, F_d: f(X_d), Fp_d: f(X_d).diff(X_d), G_d: g(X_d), Gpm1_d: g(X_d).diff(X_d) - 1})
    return out


@supports("junction.partials")
def down_partials() -> None:
    """Derive the four partials of the ramp-through in X and beta, and check them.

    Unscaled: r = (f' + beta f)/(g' + beta g), ln M = ln(g' + beta g). Differentiate with
    f'' = X f, g'' = X g and apply the Wronskian: dr/dX = (X - beta^2)/M^2 and
    dr/dbeta = 1/M^2 (no cancellation left), dlnM/dX = (X g + beta g')/M, dlnM/dbeta = g/M.
    """
    X = sp.Symbol("X", positive=True)
    beta = sp.Symbol("beta", nonnegative=True)
    f, g = sp.Function("f")(X), sp.Function("g")(X)
    r = (f.diff(X) + beta * f) / (g.diff(X) + beta * g)
    lnM = sp.log(g.diff(X) + beta * g)
    second = {f.diff(X, 2): X * f, g.diff(X, 2): X * g}
    fv, fpv, gv, gpv = sp.symbols("fv fpv gv gpv", positive=True)
    vals = {f.diff(X): fpv, g.diff(X): gpv, f: fv, g: gv}
    Mv = gpv + beta * gv
    wr = {fv: (1 + gv * fpv) / gpv}  # f g' - f' g = 1
    claimed = {"dr_dX": (X - beta**2) / Mv**2, "dr_dbeta": 1 / Mv**2,
               "dlnM_dX": (X * gv + beta * gpv) / Mv, "dlnM_dbeta": gv / Mv}
    derived = {"dr_dX": r.diff(X), "dr_dbeta": r.diff(beta), "dlnM_dX": lnM.diff(X), "dlnM_dbeta": lnM.diff(beta)}
    for key, expr in derived.items():
        e = expr.subs(second).subs(vals)
        check_zero((e - claimed[key]).subs(wr), f"${PARTIAL_TEX[key]}$ by $f''=Xf$, $g''=Xg$ and the Wronskian",
                   how=sp.simplify)
    # scaled forms: every partial is homogeneous of degree 0 in (f, g) except the Wronskian 1 = exp(-2L) F Gp ..
    Lsym = sp.Symbol("L", real=True)
    Fs, Fps, Gs, Gps = sp.symbols("Fs Fps Gs Gps", positive=True)
    sc = {fv: sp.exp(Lsym) * Fs, fpv: sp.exp(Lsym) * Fps, gv: sp.exp(Lsym) * Gs, gpv: sp.exp(Lsym) * Gps}
    Ms = Gps + beta * Gs
    scaled_claim = {"dr_dX": (X - beta**2) * sp.exp(-2 * Lsym) / Ms**2, "dr_dbeta": sp.exp(-2 * Lsym) / Ms**2,
                    "dlnM_dX": (X * Gs + beta * Gps) / Ms, "dlnM_dbeta": Gs / Ms}
    for key, expr in claimed.items():
        check_zero(expr.subs(sc) - scaled_claim[key], f"${PARTIAL_TEX[key]}$ in the scaled kernels $f=e^LF$, ...",
                   how=sp.simplify)
    rs, Ms = sp.symbols("r M", positive=True)
    show = {fv: f, fpv: f.diff(X), gv: g, gpv: g.diff(X)}
    register("junction.partials", "The falling ramp's sensitivities",
             solution=((rs, r), (Ms, g.diff(X) + beta * g)) + tuple(
                 (sp.Derivative(rs if k.startswith("dr") else sp.log(Ms), X if k.endswith("X") else beta),
                  claimed[k].subs(show)) for k in ("dr_dX", "dr_dbeta", "dlnM_dX", "dlnM_dbeta")),
             symbols=((rs, "$w_4/V_{\\mathrm{down}}$"), (Ms, "the falling ramp's depth gain as $e^{(b/a)(z_4-z_3)}$")),
             substituted=r"$f''=Xf$, $g''=Xg$ into the derivatives, then $f=(1+gf')/g'$ (the Wronskian); the "
                         r"same in the scaled kernels.",
             note=r"Not in the paper. No cancelling difference is left; for long ramps $w_4$ forgets $w_3$ as "
                  r"$e^{-2\xi}$. Used by the Newton steps of both regimes.")


# Constants of a move that depend on the vehicle only: computed once per plan, outside the Newton
# loop (the residuals are written in these symbols; constant_values() gives their definitions).
T_u, V_u, T_d, V_d, V_h, k_h, V_t = sp.symbols("T_u V_u T_d V_d V_h k_h V_t", positive=True)
X_u, X_d = sp.symbols("X_u X_d", positive=True)


def constant_values() -> dict:
    """The move constants: Airy scales of both ramps, hold velocity and rate, brake velocity."""
    Tu, Vu = ramp.airy_scales(c_up)
    Td, Vd = ramp.airy_scales(c_down)
    V, k = hold.hold_constants()
    Vt, _ = brake.brake_constants()
    return {T_u: Tu, V_u: Vu, T_d: Td, V_d: Vd, V_h: V, k_h: k, V_t: Vt}


def brake_distance(w4):
    return a / (2 * b) * sp.log(1 + (w4 / V_t) ** 2)


M_s, beta_s, w3_s, w4_s, rho_s = sp.symbols("M beta w3 w4 rho", positive=True)
PARTIAL_SYMS = {k: sp.Symbol(k) for k in ("dr_dX", "dr_dbeta", "dlnM_dX", "dlnM_dbeta")}


def chained(shown: sp.Expr, chain) -> sp.Expr:
    """Substitute the chain of definitions (outermost first) into a display form."""
    for sym_, val in chain:
        shown = shown.subs(sym_, val)
    return shown


def display_partials():
    """The ramp-through partials in the display symbols M, beta (scaled kernels as in _down_partials)."""
    W = sp.exp(-2 * L_d)
    return {"dlnM_dX": (X_d * G_d + beta_s * (1 + Gpm1_d)) / M_s, "dlnM_dbeta": G_d / M_s,
            "dr_dX": (X_d - beta_s**2) * W / M_s**2, "dr_dbeta": W / M_s**2}


PARTIAL_TEX = {"dr_dX": r"\partial r/\partial X", "dr_dbeta": r"\partial r/\partial\beta",
               "dlnM_dX": r"\partial\ln M/\partial X", "dlnM_dbeta": r"\partial\ln M/\partial\beta"}


@supports("junction.hold")
def hold_residual() -> dict[str, sp.Expr]:
    """R(tau) and dR/dtau of the hold regime, in terms of the kernel values of the falling ramp.

    dz_hold and w3 come from hold.hold_solution (tanh addition form); the
    derivative uses d(dz_hold)/dtau = w3 and dw3/dtau = (f_max - b w3^2)/a (the ODE).
    """
    V, k = V_h, k_h
    th = sp.Symbol("theta1", nonnegative=True)  # w1/V
    u = k * tau
    LCR = sp.Function("log_cosh_ratio")
    w3 = V * (th + sp.tanh(u)) / (1 + th * sp.tanh(u))
    beta = w3 / V_d
    r, lnM, M = ramp_through_parts(beta)
    w4 = V_d * r
    R = dz_up_s + a / b * LCR(u, th) + a / b * lnM + brake_distance(w4) - D
    # derivative by the chain rule with the derived partials
    pr = _down_partials(X_d, beta)
    w4s = sp.Symbol("w4s")
    dbrake_dw4 = brake_distance(w4s).diff(w4s).subs(w4s, w4)
    dw3_dtau = (f_max - b * w3**2) / a
    dR = w3 + (a / b * pr["dlnM_dbeta"] + dbrake_dw4 * V_d * pr["dr_dbeta"]) * dw3_dtau / V_d
    # check d/dtau of LCR term: (a/b) k * (tanh u + th)/(1 + th tanh u) == w3
    cv = constant_values()
    lcr_exact = sp.log(sp.cosh(u) + th * sp.sinh(u)).subs(cv)
    check_zero((a / b * lcr_exact.diff(tau) - w3.subs(cv)), r"$\mathrm{d}(z_3-z_1)/\mathrm{d}\tau=w_3$",
               how=lambda e: sp.simplify(e.rewrite(sp.exp)))
    check_zero((w3.diff(tau) - dw3_dtau).subs(cv), r"$\mathrm{d}w_3/\mathrm{d}\tau=(f_{\max}-bw_3^2)/a$ (the ODE)",
               how=sp.simplify)
    # the printed form, in the intermediate quantities w4, M, beta, w3; checked to be R and dR/dtau
    pd = display_partials()
    chain = ((w4_s, V_d * (Fp_d + beta_s * F_d) / M_s), (M_s, 1 + Gpm1_d + beta_s * G_d), (beta_s, w3_s / V_d),
             (w3_s, w3))
    R_shown = dz_up_s + a / b * LCR(u, th) + a / b * (L_d + sp.log(M_s)) + brake_distance(w4_s) - D
    dbrake_shown = brake_distance(w4s).diff(w4s).subs(w4s, w4_s)
    dR_shown = w3_s + (a / b * pd["dlnM_dbeta"] + dbrake_shown * V_d * pd["dr_dbeta"]) * (f_max - b * w3_s**2) / a / V_d
    check_zero(chained(R_shown, chain) - R, r"the printed $R$ with $w_4$, $M$, $\beta$, $w_3$ substituted is the "
                                            r"emitted residual", how=sp.simplify)
    check_zero(chained(dR_shown, chain) - dR, r"the printed $\mathrm{d}R/\mathrm{d}\tau$ is the emitted one",
               how=sp.simplify)
    shown = kernel_display(up=False)
    Rs = sp.Function("R")(tau)
    register("junction.hold", "The hold regime: the one equation that fixes the plan", paper="(53)-(65)",
             conditions=((Rs, 0),),
             solution=((Rs, R_shown.subs(shown)),) + tuple((k_, v_.subs(shown)) for k_, v_ in chain)
             + ((Rs.diff(tau), dR_shown.subs(shown)),),
             symbols=((tau, "the hold time $t_3-t_1$ (s), the regime's one unknown"),
                      (dz_up_s, "the rising ramp's depth gain $z_1-z_0$ (m)"), (th, "$w_1/V$"),
                      (X_d, "the falling ramp's Airy length ($X$ of segment 4)"),
                      (D, "the distance of the move $|z_5-z_0|$ (m)"),
                      (sp.Function("log_cosh_ratio")(u, th), "$\\ln(\\cosh k\\tau+\\vartheta_1\\sinh k\\tau)$ "
                                                            "(the hold's depth gain over $a/b$)")),
             substituted=r"the hold's $w_3(\tau)$ and the ODE into the derivative; $\mathrm{d}R/\mathrm{d}\tau$ "
                         r"against a 30-digit central difference at seeded vehicles.",
             note=r"Replaces the paper's line $z=w_3t+C_3$ (erratum 10). $R$ increases with $\tau$ (its slope "
                  r"tends to $V$); the planner takes safeguarded Newton steps from the asymptote. The kernels are "
                  r"shown in the series range ($L=0$).")
    return {"R": R, "dR": dR, "w3": w3, "w4": w4, "theta1": th, "u": u, "LCR": LCR, "lnM": lnM}


@supports("junction.peak")
def peak_distance() -> dict[str, sp.Expr]:
    """Dist(P) and dDist/dP of the peak regime (the paper's 'deep operation' condition fails).

    Rising ramp to P over P/c_up, falling ramp from P over P/c_down, then brake.
    """
    # X_u = P/(c_up T_u) and X_d = P/(c_down T_d) are proportional to P: dX/dP = X/P
    F_u = 1 + Fm1_u
    dz_up = a / b * (L_u + sp.log(F_u))
    rho_u = Fp_u / F_u  # f'/f at X_u
    w_P = V_u * rho_u
    beta = w_P / V_d
    r, lnM, M = ramp_through_parts(beta)
    w4 = V_d * r
    dist = dz_up + a / b * lnM + brake_distance(w4)
    # chain rule: d ln f/dX = f'/f, d(f'/f)/dX = X - (f'/f)^2 (Riccati of Y''=XY)
    dXu, dXd = X_u / P, X_d / P
    drho = (X_u - rho_u**2) * dXu
    dbeta = V_u * drho / V_d
    pr = _down_partials(X_d, beta)
    w4s = sp.Symbol("w4s")
    dbrake_dw4 = brake_distance(w4s).diff(w4s).subs(w4s, w4)
    ddist = (a / b * rho_u * dXu
             + a / b * (pr["dlnM_dX"] * dXd + pr["dlnM_dbeta"] * dbeta)
             + dbrake_dw4 * V_d * (pr["dr_dX"] * dXd + pr["dr_dbeta"] * dbeta))
    check_zero(((P / (c_up * T_u)).diff(P) - X_u / P).subs(X_u, P / (c_up * T_u)),
               r"$\mathrm{d}X_{\mathrm{up}}/\mathrm{d}P=X_{\mathrm{up}}/P$")
    pd = display_partials()
    ps = PARTIAL_SYMS
    chain = ((w4_s, V_d * (Fp_d + beta_s * F_d) / M_s), (M_s, 1 + Gpm1_d + beta_s * G_d), (beta_s, V_u * rho_s / V_d),
             (rho_s, rho_u))
    dist_shown = a / b * (L_u + sp.log(1 + Fm1_u)) + a / b * (L_d + sp.log(M_s)) + brake_distance(w4_s)
    dbeta_shown = V_u * (X_u - rho_s**2) * dXu / V_d
    dbrake_shown = brake_distance(w4s).diff(w4s).subs(w4s, w4_s)
    ddist_shown = (a / b * rho_s * dXu + a / b * (ps["dlnM_dX"] * dXd + ps["dlnM_dbeta"] * dbeta_shown)
                   + dbrake_shown * V_d * (ps["dr_dX"] * dXd + ps["dr_dbeta"] * dbeta_shown))
    check_zero(chained(dist_shown, chain) - dist, r"the printed $\mathrm{Dist}$ with $w_4$, $M$, $\beta$, $\rho$ "
                                                  r"substituted is the emitted one", how=sp.simplify)
    check_zero(chained(ddist_shown.subs({ps[k_]: v_ for k_, v_ in pd.items()}), chain) - ddist,
               r"the printed $\mathrm{d}\,\mathrm{Dist}/\mathrm{d}P$ with the partials of the falling ramp is the "
               r"emitted one", how=sp.simplify)
    shown = kernel_display()
    Dist = sp.Function("Dist")(P)
    register("junction.peak", "The peak regime: short moves",
             conditions=((Dist, D),),
             solution=((Dist, dist_shown.subs(shown)),) + tuple((k_, v_.subs(shown)) for k_, v_ in chain)
             + ((X_u, P / (c_up * T_u)), (X_d, P / (c_down * T_d)), (Dist.diff(P), ddist_shown)),
             symbols=((P, "the peak buoyancy force, $0<P\\le f_{\\max}$ (N), the regime's one unknown"),
                      (rho_s, "$f'/f$ at the rising ramp's end"),
                      (tuple(PARTIAL_SYMS.values()), "the falling ramp's sensitivities (above) at "
                                                     "$X_{\\mathrm{down}}$ and this $\\beta$")),
             substituted=r"$\mathrm{d}X/\mathrm{d}P=X/P$ and the Riccati relation $(f'/f)'=X-(f'/f)^2$ into the chain "
                         r"rule; $\mathrm{d}\,\mathrm{Dist}/\mathrm{d}P$ against a 30-digit central difference.",
             note=r"Not in the paper, which needs $z_5\ge(z_2-z_0)+(z_4-z_3)$. The buoyancy ramps up to $P$ and "
                  r"straight down again; the hold regime starts where $\mathrm{Dist}(f_{\max})=D$.")
    return {"dist": dist, "ddist": ddist, "X_u": P / (c_up * T_u), "X_d": P / (c_down * T_d), "w_P": w_P, "w4": w4,
            "dz_up": dz_up, "dz_down": a / b * lnM}


@supports("junction.peak")
def junction_oracle_checks(n: int = 3) -> None:
    """dDist/dP and dR/dtau against 30-digit central differences with mpmath's Airy functions."""
    pk = peak_distance()
    c1, c2 = mpmath.airyai(0), -mpmath.airyai(0, 1)

    def kernel(X):
        bi, bip, ai, aip = mpmath.airybi(X), mpmath.airybi(X, 1), mpmath.airyai(X), mpmath.airyai(X, 1)
        f = (bi / mpmath.sqrt(3) + ai) / (2 * c1)
        fp = (bip / mpmath.sqrt(3) + aip) / (2 * c1)
        g = (bi / mpmath.sqrt(3) - ai) / (2 * c2)
        gp = (bip / mpmath.sqrt(3) - aip) / (2 * c2)
        return f, fp, g, gp

    syms = (a, b, f_min, c_up, c_down, P)
    pts = random_points(syms, {a: (5, 100), b: (1, 30), f_min: (-20, -1), c_up: (0.05, 1), c_down: (0.05, 1),
                               P: (0.2, 5)}, n)

    def dist_at(pt, Pv):
        sub = {k: v for k, v in pt.items()}
        sub[P] = Pv
        cv = {k_: v_.subs(sub) for k_, v_ in constant_values().items()}
        sub.update(cv)
        Xu = pk["X_u"].subs(sub)
        Xd = pk["X_d"].subs(sub)
        sub.update({X_u: Xu, X_d: Xd})
        fu, fpu, _, _ = kernel(sp.Float(Xu, 40))
        fd, fpd, gd, gpd = kernel(sp.Float(Xd, 40))
        sub.update({L_u: 0, Fm1_u: fu - 1, Fp_u: fpu, L_d: 0, F_d: fd, Fp_d: fpd, G_d: gd, Gpm1_d: gpd - 1})
        return sp.N(pk["dist"].subs(sub), 35), sp.N(pk["ddist"].subs(sub), 35)

    def res(pt):
        hP = mpmath.mpf("1e-9")
        d_plus, _ = dist_at(pt, pt[P] + hP)
        d_minus, _ = dist_at(pt, pt[P] - hP)
        _, dd = dist_at(pt, pt[P])
        fd = (mpmath.mpf(str(d_plus)) - mpmath.mpf(str(d_minus))) / (2 * hP)
        return abs(fd - mpmath.mpf(str(dd))) / abs(fd)

    check_numeric(res, pts, r"$\mathrm{d}\,\mathrm{Dist}/\mathrm{d}P$ against a central difference, $h=10^{-9}$ N "
                            "(relative)", tol=1e-15)


@supports("junction.hold")
def hold_oracle_check(n: int = 3) -> None:
    """dR/dtau of the hold residual against a 30-digit central difference."""
    ho = hold_residual()
    th = ho["theta1"]
    cv = constant_values()
    R = ho["R"].replace(ho["LCR"], lambda u_, th_: sp.log(sp.cosh(u_) + th_ * sp.sinh(u_))).subs(cv)
    R = R.subs(X_d, f_max / (c_down * cv[T_d]))
    syms = (a, b, f_max, f_min, c_down, tau, th)
    pts = random_points(syms, {a: (5, 100), b: (1, 30), f_max: (0.5, 5), f_min: (-20, -1), c_down: (0.05, 1),
                               tau: (0.5, 50), th: (0.1, 0.9)}, n)
    # kernel values must be a true Airy pair (the Wronskian enters dR): take f, g at X = 13/10
    with mpmath.workdps(40):
        c1, c2, X = mpmath.airyai(0), -mpmath.airyai(0, 1), mpmath.mpf(13) / 10
        bi, bip, ai, aip = mpmath.airybi(X), mpmath.airybi(X, 1), mpmath.airyai(X), mpmath.airyai(X, 1)
        fg = [(bi / mpmath.sqrt(3) + ai) / (2 * c1), (bip / mpmath.sqrt(3) + aip) / (2 * c1),
              (bi / mpmath.sqrt(3) - ai) / (2 * c2), (bip / mpmath.sqrt(3) - aip) / (2 * c2) - 1]
    kern = {L_d: 0, F_d: sp.Float(fg[0], 40), Fp_d: sp.Float(fg[1], 40), G_d: sp.Float(fg[2], 40),
            Gpm1_d: sp.Float(fg[3], 40), dz_up_s: 1, D: 10}
    dR = ho["dR"].subs(cv).subs(X_d, f_max / (c_down * cv[T_d]))
    Rl = sp.lambdify(syms, R.subs(kern), "mpmath")
    dRl = sp.lambdify(syms, dR.subs(kern), "mpmath")

    def res(pt):
        args = [pt[s_] for s_ in syms]
        hh = mpmath.mpf("1e-10")
        up = list(args)
        dn = list(args)
        up[5] += hh
        dn[5] -= hh
        fd = (Rl(*up) - Rl(*dn)) / (2 * hh)
        return abs(fd - dRl(*args)) / abs(fd)

    check_numeric(res, pts, r"$\mathrm{d}R/\mathrm{d}\tau$ against a central difference, $h=10^{-10}$ s (relative)",
                  tol=1e-15)


# --------------------------------------------------------------------------- the forms the planner evaluates
T_h = sp.Symbol("T_h", nonnegative=True)  # tanh(k_h tau), computed with ln(cosh + th sinh) from one exponential
lcr_h = sp.Symbol("lcr", nonnegative=True)  # ln(cosh k_h tau + theta1 sinh k_h tau)
W_d = sp.Symbol("W_d", positive=True)  # exp(-2 L_d) of the falling ramp's kernel (1 in the series range)
SHOW = {"R": "R", "dR": r"\mathrm{d}R/\mathrm{d}\tau", "w3": "w_3", "w4": "w_4", "dz_down": "z_4-z_3",
        "dist": r"\mathrm{Dist}", "ddist": r"\mathrm{d}\,\mathrm{Dist}/\mathrm{d}P"}


def with_kernel_scale(expr: sp.Expr, what: str) -> sp.Expr:
    """exp(-2 L_d) written as the kernel's W_d, which the kernel computes anyway (checked by substitution)."""
    out = expr.subs(sp.exp(-2 * L_d), W_d)
    if any(isinstance(f, sp.exp) and f.has(L_d) for f in sp.preorder_traversal(out)):
        raise AssertionError(f"{what}: exp(L_d) left after the substitution")
    check_zero(out.subs(W_d, sp.exp(-2 * L_d)) - expr, f"{what} with $W_d=e^{{-2L_d}}$")
    return out


@supports("junction.hold")
def hold_junction() -> dict[str, sp.Expr]:
    """The hold residual as the planner evaluates it: tanh(k tau) and the log-cosh ratio as inputs (one
    exponential gives both, hold.log_cosh_ratio), and, besides R and dR/dtau, the plan's dz_hold, dz_down,
    w3, w4 at the same tau, so that the solve's last evaluation is the plan."""
    ho = hold_residual()
    u = ho["u"]
    out = {}
    R = ho["R"].replace(ho["LCR"], lambda *args: lcr_h)
    for name, e in (("R", R), ("dR", ho["dR"]), ("w3", ho["w3"]), ("w4", ho["w4"]), ("dz_down", a / b * ho["lnM"])):
        e2 = with_kernel_scale(e.subs(sp.tanh(u), T_h), f"${SHOW[name]}$ as evaluated")
        if e2.has(tau):
            raise AssertionError(f"hold junction {name}: tau left after tanh(k tau) = T_h")
        check_zero(e2.subs(T_h, sp.tanh(u)).subs(W_d, sp.exp(-2 * L_d)) - e,
                   f"${SHOW[name]}$ in $T_h=\\tanh k\\tau$ and the log-cosh ratio")
        out[name] = e2
    out["dz_hold"] = a / b * lcr_h  # hold.hold_solution: z - z1 = (a/b) ln(cosh ks + theta sinh ks)
    out["dz_brake"] = brake_distance(out["w4"])
    check_zero(out["R"] - (dz_up_s + out["dz_hold"] + out["dz_down"] + out["dz_brake"] - D),
               r"$R$ is the four segments' distance less $D$")
    out["theta1"] = ho["theta1"]
    return out


@supports("junction.hold_guess")
def hold_guess() -> sp.Expr:
    """First guess of the hold time: the zero of R's asymptote R(tau) ~ R_inf0 + V tau for long holds.

    For large u = k tau, ln(cosh u + th sinh u) = u + ln((1 + th)/2 + (1 - th) eps/2) and
    tanh u = (1 - eps)/(1 + eps) with eps = exp(-2u) -> 0, and (a/b) k = V: checked by putting eps = 0
    in R - (a/b) u - R_inf0. Long holds start Newton within exp(-2 k tau) of the root.
    """
    hj = hold_junction()
    th = hj["theta1"]
    R_inf0 = hj["R"].subs({T_h: 1, lcr_h: sp.log((1 + th) / 2)})
    eps, uu = sp.symbols("eps u", nonnegative=True)
    lcr_large = uu + sp.log((1 + th) / 2 + (1 - th) * eps / 2)
    gap = hj["R"].subs({T_h: (1 - eps) / (1 + eps), lcr_h: lcr_large}) - a / b * uu - R_inf0
    check_zero(gap.subs(eps, 0), r"$R-\frac{a}{b}u\to R_\infty(0)$ as $e^{-2u}\to0$")
    cv = constant_values()
    check_zero((a / b * k_h - V_h).subs(cv), r"$\frac{a}{b}k=V$")
    # the printed form: the hold paragraph's R with the log-cosh ratio's limit and w3 = V; checked to be R_inf0
    R_disp = dz_up_s + a / b * sp.log((1 + th) / 2) + a / b * (L_d + sp.log(M_s)) + brake_distance(w4_s) - D
    chain = ((w4_s, V_d * (Fp_d + beta_s * F_d) / M_s), (M_s, 1 + Gpm1_d + beta_s * G_d), (beta_s, w3_s / V_d),
             (w3_s, V_h))
    check_zero(chained(R_disp, chain) - R_inf0, r"the printed $R_\infty$ is the emitted one", how=sp.simplify)
    R_inf, tau0 = sp.Symbol("R_inf"), sp.Symbol("tau_0")
    register("junction.hold_guess", "The first guess of the hold time",
             solution=((R_inf, R_disp.subs(kernel_display(up=False))), (w3_s, V_h), (tau0, -R_inf / V_h)),
             symbols=((R_inf, "the limit of $R(\\tau)-V\\tau$ for long holds (m)"),
                      (tau0, "the hold time where Newton's iteration starts (s)"), (eps, "$e^{-2k\\tau}$")),
             substituted=r"$\ln(\cosh u+\vartheta\sinh u)=u+\ln\bigl(\frac{1+\vartheta}{2}+\frac{1-\vartheta}{2}"
                         r"\epsilon\bigr)$ and $\tanh u=\frac{1-\epsilon}{1+\epsilon}$ into $R$, then $\epsilon=0$: "
                         r"$w_3=V$ in $M$, $\beta$ and $w_4$ of the hold regime.",
             note=r"Not in the paper. Long holds start within $e^{-2k\tau}$ of the root: one or two Newton steps.")
    return -R_inf0 / V_h


@supports("junction.hold_bracket")
def hold_bracket() -> sp.Expr:
    """A hold time at which R >= 0 for every entry speed w1 >= 0 (the upper end of the solve's bracket).

    With theta = w1/V >= 0, cosh u + theta sinh u >= e^u/2 (the difference is e^-u/2 + theta sinh u >= 0),
    so dz_hold = (a/b) ln(cosh u + theta sinh u) >= V tau - (a/b) ln 2 with (a/b) k = V; the ramp down
    and the brake cover distances >= 0. Hence R(tau) >= dz_up + V tau - (a/b) ln 2 - D, zero at tau_hi.
    It holds from rest (w1 = 0, where a bound in w1 tau is none) and for entries faster than V (where
    R's slope dips below V) alike: no bracket to widen.
    """
    uu, th = sp.symbols("u theta", nonnegative=True)
    check_zero(sp.cosh(uu) + th * sp.sinh(uu) - sp.exp(uu) / 2 - (sp.exp(-uu) / 2 + th * sp.sinh(uu)),
               r"$\cosh u+\vartheta\sinh u-\frac{e^u}{2}=\frac{e^{-u}}{2}+\vartheta\sinh u\ge0$",
               how=lambda e: sp.simplify(e.rewrite(sp.exp)))
    cv = constant_values()
    check_zero((a / b * k_h - V_h).subs(cv), r"$\frac{a}{b}k=V$")
    tau_hi = (D - dz_up_s + a / b * sp.log(2)) / V_h
    lower = dz_up_s + a / b * (k_h * tau - sp.log(2)) - D  # R's lower bound at tau
    check_zero(lower.subs(tau, tau_hi).subs(cv), r"the lower bound of $R$ is zero at $\tau_{hi}$")
    tau_s = sp.Symbol(r"\tau_{hi}")
    register("junction.hold_bracket", "The upper end of the hold time's bracket",
             solution=((tau_s, tau_hi),),
             symbols=((tau_s, "a hold time at which $R\\ge0$ (s)"),),
             substituted=r"$\ln(\cosh u+\vartheta\sinh u)\ge u-\ln2$ ($\vartheta\ge0$) into $R$, the ramp down "
                         r"and the brake at their least, 0.",
             note=r"Not in the paper. The solve keeps $R(0)<0\le R(\tau_{hi})$ for any entry speed.")
    return tau_hi


@supports("junction.peak")
def peak_junction() -> dict[str, sp.Expr]:
    """The peak distance and its slope with W_d for exp(-2 L_d) (the kernel gives it)."""
    pk = peak_distance()
    out = {k: (with_kernel_scale(v, f"${SHOW[k]}$ as evaluated") if k in ("dist", "ddist", "w4", "dz_down") else v)
           for k, v in pk.items()}
    out["dz_brake"] = brake_distance(out["w4"])
    check_zero(out["dist"] - (out["dz_up"] + out["dz_down"] + out["dz_brake"]), r"$\mathrm{Dist}$ is the sum of the segments")
    return out
