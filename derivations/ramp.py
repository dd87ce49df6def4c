"""Ramp segments (paper segments 1 and 4): a w' + b w^2 = F(t) with F linear in t.

Replaces the paper's eqs. (7)-(18) (rising ramp) and (28)-(33), (55)-(59)
(falling ramp). The derivation goes

1. Riccati -> linear: w = (a/b) y'/y turns the ODE into (a^2/b) y''/y = F.
2. F = c (t - t_zero) gives Airy's equation Y'' = x Y in x = (t - t_zero)/T_s,
   T_s = (a^2/(b c))^(1/3); a falling ramp is the same equation in reversed time.
3. Y as a Taylor series about any x0 (coefficient recurrence), the Maclaurin pair
   f, g (all terms positive for x >= 0), and the large-x asymptotic expansions of
   Ai and Bi, so that every quantity is evaluated to machine precision for any
   ramp length without overflow (f grows like exp(2/3 x^(3/2))).
4. Velocity, acceleration and depth in terms of Y, the constants meeting an
   initial (z, w), and the two closed forms the planner needs: the ramp from rest
   (segment 1) and the ramp through to neutral buoyancy (segment 4).
"""
from __future__ import annotations

import functools
from fractions import Fraction

import mpmath
import sympy as sp

from .common import (DPS, DerivationError, a, b, c, check_numeric, check_zero, random_points, register, t, x)

#: Above this Airy argument the asymptotic expansions are used, below it the
#: series: at x = 11, 2/3 x^(3/2) = 24.3, so exp(-2 xi) = 7.5e-22 (the
#: recessive/dominant ratio) and the asymptotic series' smallest term is 4e-23.
X_SWITCH = 11
#: Below this argument a shorter series meets the same bound (16 terms instead of 40): the paper's
#: ramps (X = 1.75) and most practical ones, at 2.5 times less work.
X_SHORT = 3
#: Spacing of the anchor points of the Taylor expansion of Ai on [0, X_SWITCH].
ANCHOR_STEP = Fraction(1, 2)
#: Relative truncation bound every series must meet at the edge of its range.
TRUNCATION_BOUND = Fraction(1, 2**56)

Y = sp.Function("Y")
h = sp.Symbol("h", real=True)
x0 = sp.Symbol("x0", nonnegative=True)
xi = sp.Symbol("xi", positive=True)


# --------------------------------------------------------------------------- 1.
def riccati_to_linear() -> sp.Expr:
    """Eq. (8)-(9): w = (a/b) y'/y gives a w' + b w^2 = (a^2/b) y''/y (erratum 1: eq. 3)."""
    y = sp.Function("y")(t)
    w = a / b * y.diff(t) / y
    lhs = a * w.diff(t) + b * w**2
    rhs = a**2 / b * y.diff(t, 2) / y
    check_zero(lhs - rhs, "Riccati substitution w=(a/b)y'/y linearises a w' + b w^2")
    register("ramp.riccati", "Riccati to linear", r"w=\frac{a}{b}\frac{\dot y}{y}\;\Rightarrow\;"
             r"a\dot w+b w^2=\frac{a^2}{b}\frac{\ddot y}{y}", "(8)-(9)")
    return rhs


def airy_scales(rate=c):
    """Time, velocity and force scales of a ramp of rate ``rate`` > 0 (N/s)."""
    T_s = (a**2 / (b * rate)) ** sp.Rational(1, 3)
    V_s = a / (b * T_s)
    return T_s, V_s


def airy_scaling() -> tuple[sp.Expr, sp.Expr]:
    """Eqs. (9), (28): F = c (t - t_zero) and x = (t - t_zero)/T_s give Y'' = x Y.

    Also: in reversed time tau (falling ramp F = c tau) the substitution
    w = -(a/b) y_tau / y gives the same equation (the paper's k(t), Sec. 3.4).
    """
    T_s, V_s = airy_scales()
    tz = sp.Symbol("t_zero", real=True)
    xt = (t - tz) / T_s
    # y(t) = Y(x(t)): SymPy's chain rule gives Y''(x) x'^2; replace Y''(x) by x Y(x) (Airy's equation)
    ytt = Y(xt).diff(t, 2)
    ytt = ytt.replace(lambda e: isinstance(e, sp.Subs) and isinstance(e.expr, sp.Derivative)
                      and e.expr.derivative_count == 2,
                      lambda e: (e.variables[0] * Y(e.variables[0])).subs(e.variables[0], e.point[0]))
    check_zero(ytt - b / a**2 * c * (t - tz) * Y(xt),
               "Airy scaling: y(t) = Y((t - t_zero)/T_s) solves y''=(b c/a^2)(t-t_zero) y when Y''=xY")
    # reversed time: w(t) = -(a/b) k'(tau)/k with tau = t_end - t
    tau = sp.Symbol("tau", real=True)
    k = sp.Function("k")(tau)
    w = -a / b * k.diff(tau) / k
    # dw/dt = -dw/dtau
    lhs = -a * w.diff(tau) + b * w**2
    check_zero(lhs - a**2 / b * k.diff(tau, 2) / k,
               "reversed time: w=-(a/b)k'/k gives the same linear equation")
    check_zero(sp.sqrt(c * T_s / b) - V_s, "quasi-static velocity sqrt(F/b) = V_s sqrt(x)")
    register("ramp.scaling", "Airy scaling of a ramp",
             r"x=\frac{t-t_\mathrm{zero}}{T_s},\; T_s=\left(\frac{a^2}{b c}\right)^{1/3},\;"
             r"V_s=\frac{a}{b T_s}:\quad Y''=xY,\; w=V_s\frac{Y'}{Y},\; z=z_0+\frac{a}{b}\ln\frac{Y}{Y_0}",
             "(9), (15)-(17), (30)-(32)")
    return T_s, V_s


def ramp_state_in_y() -> dict[str, sp.Expr]:
    """Eqs. (15)-(17): velocity, acceleration and depth of a ramp in terms of Y(x).

    Checked by substitution: z' = w and a w' + b w^2 = F with Y'' = x Y.
    """
    T_s, V_s = airy_scales()
    Yx = Y(x)
    z0 = sp.Symbol("z_0", real=True)
    w = V_s * Yx.diff(x) / Yx
    z = z0 + a / b * sp.log(Yx)
    F = c * T_s * x
    wdot = (w.diff(x) / T_s).subs(Yx.diff(x, 2), x * Yx)
    check_zero(z.diff(x) / T_s - w, "ramp depth: dz/dt = w")
    check_zero(a * wdot + b * w**2 - F, "ramp velocity solves a w' + b w^2 = c (t - t_zero)")
    return {"w": w, "z": z, "wdot": wdot, "F": F}


# --------------------------------------------------------------------------- 3.
def taylor_recurrence() -> sp.Expr:
    """Taylor series of Y'' = x Y about x0: (n+2)(n+1) c_{n+2} = x0 c_n + c_{n-1}.

    Derived by collecting powers of h = x - x0 in a truncated series with
    symbolic coefficients; the printed paper uses x0 = 0 only (eqs. 10-11).
    Returns c_{n+2} as an expression of (n, x0, c_n, c_{n-1}).
    """
    N = 9
    cs = sp.symbols(f"k0:{N}")
    Yh = sum(cs[n] * h**n for n in range(N))
    residual = sp.expand(Yh.diff(h, 2) - (x0 + h) * Yh)
    n, cn, cnm1 = sp.symbols("n c_n c_nm1")
    rec = (x0 * cn + cnm1) / ((n + 2) * (n + 1))
    for m in range(N - 2):
        coeff = residual.coeff(h, m)
        sol = sp.solve(coeff, cs[m + 2])[0]
        expected = rec.subs({n: m, cn: cs[m], cnm1: cs[m - 1] if m >= 1 else 0})
        check_zero(sol - expected, f"Taylor recurrence of Y''=xY at order h^{m}")
    register("ramp.recurrence", "Taylor coefficients of Airy's equation about any x0",
             r"Y=\sum_n c_n (x-x_0)^n,\quad (n+2)(n+1)\,c_{n+2}=x_0 c_n+c_{n-1}", "(10)-(11)",
             "For x0 >= 0 and c0, c1 >= 0 every coefficient is >= 0: no cancellation for x >= x0.")
    return rec


def maclaurin_coefficients(K: int) -> tuple[list[Fraction], list[Fraction]]:
    """Exact coefficients of f = sum f_k x^(3k), g = sum g_k x^(3k+1) (x0 = 0).

    f(0)=1, f'(0)=0 and g(0)=0, g'(0)=1: the recurrence leaves
    f_k = f_{k-1}/((3k-1)3k) and g_k = g_{k-1}/(3k(3k+1)).
    """
    fk, gk = [Fraction(1)], [Fraction(1)]
    for k in range(1, K):
        fk.append(fk[-1] / ((3 * k - 1) * (3 * k)))
        gk.append(gk[-1] / ((3 * k) * (3 * k + 1)))
    return fk, gk


def _tail_bound(coeffs: list[Fraction], power0: int, X: Fraction, deriv: bool) -> Fraction:
    """Relative truncation bound of a positive series sum c_k X^(3k+power0) cut after len(coeffs).

    The omitted terms are positive with a ratio r_k = X^3/((3k+2+p)(3k+3+p)) that
    decreases in k, so the tail is at most (first omitted term)/(1 - r). The
    relative tail grows with X, so the bound at X_SWITCH holds on [0, X_SWITCH].
    """
    K = len(coeffs)
    p = power0
    nxt = coeffs[-1] / ((3 * K - 1 + p) * (3 * K + p))  # next coefficient by the recurrence
    ratio = X**3 / ((3 * K + 2 + p) * (3 * K + 3 + p))
    if ratio >= 1:
        return Fraction(10**9)
    if deriv:  # term-wise derivative: c_k (3k+p) X^(3k+p-1)
        first = nxt * (3 * K + p) * X ** (3 * K + p - 1)
        total = sum(ck * (3 * k + p) * X ** (3 * k + p - 1) for k, ck in enumerate(coeffs) if 3 * k + p > 0)
        ratio = ratio * Fraction(3 * K + 3 + p, 3 * K + p)
    else:
        first = nxt * X ** (3 * K + p)
        total = sum(ck * X ** (3 * k + p) for k, ck in enumerate(coeffs))
    return first / (1 - ratio) / total


@functools.lru_cache(maxsize=None)
def maclaurin_terms(edge: int = X_SWITCH) -> int:
    """Smallest number of terms for which f, f', g, g' meet TRUNCATION_BOUND on [0, edge]."""
    X = Fraction(edge)
    for K in range(5, 200):
        fk, gk = maclaurin_coefficients(K)
        bounds = [_tail_bound(fk, 0, X, False), _tail_bound(fk, 0, X, True),
                  _tail_bound(gk, 1, X, False), _tail_bound(gk, 1, X, True)]
        if max(bounds) <= TRUNCATION_BOUND:
            return K
    raise DerivationError("no Maclaurin length meets the bound")


def maclaurin_pair() -> dict[str, sp.Expr]:
    """The series pair f, g truncated at :func:`maclaurin_terms`, with f-1 and g'-1.

    Checked: each truncated series satisfies Y'' = xY up to its single top
    term, f(0)=1, f'(0)=0, g(0)=0, g'(0)=1, and the Wronskian f g' - g f' = 1.
    f-1 and g'-1 are kept separately so that ln f = log1p(f-1) stays exact for
    the short ramps of millimetre moves.
    """
    K = maclaurin_terms()
    fk, gk = maclaurin_coefficients(K)
    f = sum(sp.Rational(q.numerator, q.denominator) * x ** (3 * k) for k, q in enumerate(fk))
    g = sum(sp.Rational(q.numerator, q.denominator) * x ** (3 * k + 1) for k, q in enumerate(gk))
    top_f = sp.Rational(fk[-1].numerator, fk[-1].denominator) * x ** (3 * K - 2)
    top_g = sp.Rational(gk[-1].numerator, gk[-1].denominator) * x ** (3 * K - 1)
    check_zero(sp.expand(f.diff(x, 2) - x * f + top_f), "truncated f solves Y''=xY but for its top term")
    check_zero(sp.expand(g.diff(x, 2) - x * g + top_g), "truncated g solves Y''=xY but for its top term")
    check_zero(f.subs(x, 0) - 1 + f.diff(x).subs(x, 0) + g.subs(x, 0) + g.diff(x).subs(x, 0) - 1,
               "f(0)=1, f'(0)=0, g(0)=0, g'(0)=1")
    # Wronskian of the exact pair is 1; truncation leaves only terms of order x^(3K-1) and up
    wr = sp.Poly(sp.expand(f * g.diff(x) - g * f.diff(x) - 1), x)
    if min(m[0] for m in wr.monoms()) < 3 * K - 1:
        raise DerivationError("Wronskian of the Maclaurin pair is not 1 to the truncation order")
    register("ramp.maclaurin", f"Maclaurin pair ({K} terms each)",
             r"f=\sum_{k=0}^{%d}\frac{x^{3k}}{\prod_{j=1}^{k}(3j-1)3j},\quad "
             r"g=\sum_{k=0}^{%d}\frac{x^{3k+1}}{\prod_{j=1}^{k}3j(3j+1)},\quad fg'-gf'=1" % (K - 1, K - 1),
             "(10)-(11)",
             f"All terms positive for x >= 0. Proven relative truncation bound at x <= {X_SWITCH}: "
             r"$2^{-56}$ for $f, f', g, g'$ (tail of a positive series with decreasing term ratio).")
    return {"f": f, "fp": f.diff(x), "g": g, "gp": g.diff(x), "fm1": f - 1, "gpm1": g.diff(x) - 1, "K": K}


def paper_four_term() -> dict[str, sp.Expr]:
    """Eqs. (10)-(11) as printed: four terms in (t - t0) with sigma = b c/a^2.

    Checked equal to the first four terms of f, g under x = sigma^(1/3) (t - t0),
    so the paper's y0, y1 are f and g/sigma^(1/3) truncated (erratum 9 gives the cost).
    """
    s = sp.Symbol("sigma", positive=True)
    tt = sp.Symbol("s", nonnegative=True)
    y0 = 1 + s * tt**3 / 6 + s**2 * tt**6 / 180 + s**3 * tt**9 / 12960
    y1 = tt + s * tt**4 / 12 + s**2 * tt**7 / 504 + s**3 * tt**10 / 45360
    fk, gk = maclaurin_coefficients(4)
    f4 = sum(sp.Rational(q.numerator, q.denominator) * x ** (3 * k) for k, q in enumerate(fk))
    g4 = sum(sp.Rational(q.numerator, q.denominator) * x ** (3 * k + 1) for k, q in enumerate(gk))
    r = s ** sp.Rational(1, 3)
    check_zero(sp.expand(f4.subs(x, r * tt) - y0), "paper eq. (10) is f truncated after four terms")
    check_zero(sp.expand(g4.subs(x, r * tt) / r - y1), "paper eq. (11) is g/sigma^(1/3) truncated after four terms")
    return {"y0": y0, "y1": y1, "y0p": y0.diff(tt), "y1p": y1.diff(tt), "sigma": s, "s": tt}


# --------------------------------------------------------------------------- asymptotics
def asymptotic_ode(sign: int) -> sp.Expr:
    """With Y = x^(-1/4) exp(sign*xi) S(xi), xi = 2/3 x^(3/2): S'' + 2 sign S' + 5/(36 xi^2) S = 0."""
    S = sp.Function("S")
    xx = sp.Symbol("xx", positive=True)
    xi_x = sp.Rational(2, 3) * xx ** sp.Rational(3, 2)
    Yexpr = xx ** sp.Rational(-1, 4) * sp.exp(sign * xi_x) * S(xi_x)
    res = Yexpr.diff(xx, 2) - xx * Yexpr
    # divide by the common factor and express in xi
    res = sp.simplify(res / (xx ** sp.Rational(3, 4) * sp.exp(sign * xi_x)))
    res = res.subs(xx, (sp.Rational(3, 2) * xi) ** sp.Rational(2, 3))
    res = sp.simplify(res.doit())
    expected = sp.Function("S")(xi).diff(xi, 2) + 2 * sign * S(xi).diff(xi) + sp.Rational(5, 36) / xi**2 * S(xi)
    check_zero(sp.simplify(res - expected), f"Airy WKB substitution, sign {sign:+d}")
    return expected


def asymptotic_coefficients(sign: int, K: int) -> list[sp.Rational]:
    """u_k of S = sum u_k xi^(-k): matching xi^(-k-2) gives 2 sign (k+1) u_{k+1} = (k(k+1)+5/36) u_k."""
    ode = asymptotic_ode(sign)
    us = sp.symbols(f"u0:{K + 2}")
    S_series = sum(us[k] * xi ** (-k) for k in range(K + 2))
    S = sp.Function("S")
    expr = ode.subs(S(xi), S_series).doit()
    expr = sp.expand(expr * xi ** (K + 3))
    coeffs = [sp.Integer(1)]
    for k in range(K):
        # coefficient of xi^(-k-2) in the ODE -> power K+1-k after the multiplication
        eq = expr.coeff(xi, K + 1 - k)
        eq = eq.subs({us[j]: coeffs[j] for j in range(k + 1)})
        sol = sp.solve(eq, us[k + 1])[0]
        expected = (k * (k + 1) + sp.Rational(5, 36)) * coeffs[k] / (2 * sign * (k + 1))
        check_zero(sol - expected, f"asymptotic coefficient u_{k + 1}, sign {sign:+d}")
        coeffs.append(sol)
    return coeffs


@functools.lru_cache(maxsize=None)
def asymptotic_terms() -> int:
    """Number of terms of the asymptotic series for xi >= xi(X_SWITCH).

    Beyond the smallest term the series diverges; we keep terms until the
    first omitted one is below TRUNCATION_BOUND at X_SWITCH (Olver's bound for Ai:
    the error is below the first omitted term; for Bi we measure, see
    :func:`measured_airy_error`). The terms decrease in k up to k ~ 2 xi.
    """
    xi_sw = mpmath.mpf(2) / 3 * mpmath.mpf(X_SWITCH) ** 1.5
    u = mpmath.mpf(1)
    for k in range(1, 200):
        u = u * (k - 1 + mpmath.mpf(1) / 6) * (k - 1 + mpmath.mpf(5) / 6) / (2 * k)
        if u / xi_sw**k < mpmath.mpf(TRUNCATION_BOUND.numerator) / TRUNCATION_BOUND.denominator:
            return k
    raise DerivationError("asymptotic series does not reach the bound at X_SWITCH")


def asymptotic_airy() -> dict[str, sp.Expr]:
    """Scaled Ai, Ai', Bi, Bi' for large x as polynomials in zeta = 1/xi.

    Ai(x)  = exp(-xi) x^(-1/4)/(2 sqrt(pi)) S_-(zeta),  Ai'(x) = -exp(-xi) x^(1/4)/(2 sqrt(pi)) T_-(zeta)
    Bi(x)  = exp(+xi) x^(-1/4)/sqrt(pi)     S_+(zeta),  Bi'(x) = +exp(+xi) x^(1/4)/sqrt(pi)     T_+(zeta)
    with T = S + sign dS/dxi - sign S/(6 xi): differentiating Y = x^(-1/4) e^(sign xi) S gives
    Y' = sign x^(1/4) e^(sign xi) T.
    The scaled values (exp(+-xi) removed) never overflow.
    """
    K = asymptotic_terms()
    zeta = sp.Symbol("zeta", nonnegative=True)
    out = {}
    for sign, name in ((1, "bi"), (-1, "ai")):
        u = asymptotic_coefficients(sign, K)
        S = sum(u[k] * xi ** (-k) for k in range(K + 1))
        T = sp.expand(S + sign * S.diff(xi) - sign * S / (6 * xi))
        # check T by differentiating the Y of the ansatz
        xx = sp.Symbol("xx", positive=True)
        xi_x = sp.Rational(2, 3) * xx ** sp.Rational(3, 2)
        Sfun = sp.Function("S")
        Yexpr = xx ** sp.Rational(-1, 4) * sp.exp(sign * xi_x) * Sfun(xi_x)
        dY = Yexpr.diff(xx) / (xx ** sp.Rational(1, 4) * sp.exp(sign * xi_x))
        Tfun = (Sfun(xi) + sign * Sfun(xi).diff(xi) - sign * Sfun(xi) / (6 * xi))
        dY_xi = dY.subs(xx, (sp.Rational(3, 2) * xi) ** sp.Rational(2, 3))
        check_zero(sp.simplify(dY_xi.doit() - sign * Tfun),
                   f"derivative of the WKB ansatz, sign {sign:+d}")
        # the gap to the quasi-static slope, sqrt(x) Y - sign Y', is x^(1/4) e^(sign xi) (S - T):
        # written term by term (each coefficient one rational) so that it never cancels
        G = sp.expand(sign * (S / (6 * xi) - S.diff(xi)))
        check_zero(G - (S - T), f"gap series S - T, sign {sign:+d}")
        out[f"S_{name}"] = sp.expand(S.subs(xi, 1 / zeta))
        out[f"T_{name}"] = sp.expand(T.subs(xi, 1 / zeta))
        out[f"G_{name}"] = sp.expand(G.subs(xi, 1 / zeta))
    out["K"] = K
    out["zeta"] = zeta
    register("ramp.asymptotic", f"Asymptotic Ai, Bi ({K} terms) for x > {X_SWITCH}",
             r"\mathrm{Bi}(x)=\frac{e^{\xi}}{\sqrt{\pi}x^{1/4}}\sum_k \frac{u_k}{\xi^k},\;"
             r"\mathrm{Ai}(x)=\frac{e^{-\xi}}{2\sqrt{\pi}x^{1/4}}\sum_k \frac{(-1)^k u_k}{\xi^k},\;"
             r"u_{k+1}=\frac{(k+\frac16)(k+\frac56)}{2(k+1)}u_k",
             "", "Not in the paper: needed for ramps longer than about 11 Airy time scales, where the series "
                 "would overflow. Exponents are carried separately (scaled functions).")
    return out


def airy_constants() -> dict[str, mpmath.mpf]:
    """Ai(0), -Ai'(0) and the combinations f = (Bi/sqrt3 + Ai)/(2 c1), g = (Bi/sqrt3 - Ai)/(2 c2)."""
    with mpmath.workdps(40):
        c1 = mpmath.mpf(1) / (mpmath.cbrt(9) * mpmath.gamma(mpmath.mpf(2) / 3))
        c2 = mpmath.mpf(1) / (mpmath.cbrt(3) * mpmath.gamma(mpmath.mpf(1) / 3))
        if abs(c1 - mpmath.airyai(0)) > mpmath.mpf(10) ** -38 or abs(c2 + mpmath.airyai(0, 1)) > mpmath.mpf(10) ** -38:
            raise DerivationError("Airy constants disagree with mpmath")
    return {"c1": c1, "c2": c2}


def airy_anchors() -> list[tuple[mpmath.mpf, mpmath.mpf, mpmath.mpf]]:
    """(x_j, Ai(x_j), Ai'(x_j)) at x_j = 0, 1/2, ..., X_SWITCH, computed by mpmath at 40 digits.

    Ai is recessive, so no positive series gives it for x > 0 without
    cancellation; a Taylor series of the recurrence about the nearest anchor
    (|h| <= 1/4) loses at most a factor exp(2 sqrt(x_j) |h|) <= 5.3.
    """
    out = []
    with mpmath.workdps(40):
        n = int(Fraction(X_SWITCH) / ANCHOR_STEP)
        for j in range(n + 1):
            xj = mpmath.mpf(j * ANCHOR_STEP.numerator) / ANCHOR_STEP.denominator
            out.append((xj, mpmath.airyai(xj), mpmath.airyai(xj, 1)))
    return out


@functools.lru_cache(maxsize=None)
def anchor_taylor_terms() -> int:
    """Terms of the Taylor series about an anchor for |h| <= ANCHOR_STEP/2, by a majorant bound.

    |c_n| <= C_n with C_{n+2} = (x_j C_n + C_{n-1})/((n+1)(n+2)), C_0 = |Ai|, C_1 = |Ai'|
    (the recurrence with absolute values dominates); the omitted tail sum C_n H^n
    must be below TRUNCATION_BOUND * min |Ai| on the interval.
    """
    H = mpmath.mpf(ANCHOR_STEP.numerator) / (2 * ANCHOR_STEP.denominator)
    worst = 0
    with mpmath.workdps(40):
        for xj, ai, aip in airy_anchors():
            C = [abs(ai), abs(aip)]
            for n in range(0, 80):
                C.append((xj * C[n] + (C[n - 1] if n >= 1 else 0)) / ((n + 1) * (n + 2)))
            ai_min = mpmath.airyai(xj + H)
            tol = mpmath.mpf(TRUNCATION_BOUND.numerator) / TRUNCATION_BOUND.denominator * ai_min
            for N in range(2, 78):
                tail = sum(C[n] * H**n * (1 + n / H) for n in range(N, 80))  # value and derivative
                if tail < tol:
                    worst = max(worst, N)
                    break
            else:
                raise DerivationError("anchor Taylor series too long")
    return worst


# --------------------------------------------------------------------------- 4.
def ramp_from_rest() -> dict[str, sp.Expr]:
    """Segment 1 (eqs. 40-45): starting at rest with F = 0 gives Y = f exactly (erratum 2).

    w(0) = 0 forces Y'(0) = 0, so Y = f (a_0 = 1, a_1 = 0): the paper's
    "a_0 = 0" would give Y = 0. Depth gain (a/b) ln f(X), end velocity V_s f'/f.
    """
    F, Fp = sp.symbols("F Fp", positive=True)
    L = sp.Symbol("L", nonnegative=True)
    T_s, V_s = airy_scales()
    out = {"dz": a / b * (L + sp.log(F)), "w": V_s * Fp / F}
    register("ramp.rest", "Ramp from rest (segment 1)",
             r"Y=f(x),\; z_1=z_0+\frac{a}{b}\ln f(X_1),\; w_1=V_s\frac{f'(X_1)}{f(X_1)},\;"
             r"X_1=\frac{t_1-t_0}{T_s}", "(40)-(45)")
    return out


def ramp_through() -> dict[str, sp.Expr]:
    """Segment 4 (eqs. 55-59): a falling ramp of Airy length X entered at velocity w_in.

    In reversed time the ramp is Y'' = xY with x = X at t3 and x = 0 at t4;
    Y = A f + B g. With beta = w_in/V_s, matching w at t3 and using the
    Wronskian f g' - g f' = 1 gives, with only positive terms,
        w_out = V_s (f'(X) + beta f(X)) / (g'(X) + beta g(X)),
        z4 - z3 = (a/b) ln(g'(X) + beta g(X)).
    """
    Xs = sp.Symbol("X", positive=True)
    beta = sp.Symbol("beta", nonnegative=True)
    fX, gX = sp.Function("f")(Xs), sp.Function("g")(Xs)
    B = sp.Symbol("B")
    _, V_s = airy_scales()
    # Y(x) = f(x) + B g(x) (A = 1: only B/A matters); forward-time w = -V_s Y'(x)/Y(x).
    # At t3 (x = X): -V_s Y'(X)/Y(X) = w_in  <=>  Y'(X) + beta Y(X) = 0.
    Bsol = sp.solve(fX.diff(Xs) + B * gX.diff(Xs) + beta * (fX + B * gX), B)[0]
    # At t4 (x = 0): f=1, f'=0, g=0, g'=1, so w_out = -V_s B.
    w_out = -V_s * Bsol
    Fv, Fpv, Gv, Gpv = sp.symbols("F Fp G Gp", positive=True)
    L = sp.Symbol("L", nonnegative=True)
    to_syms = {fX.diff(Xs): Fpv, gX.diff(Xs): Gpv, fX: Fv, gX: Gv}
    closed_w = V_s * (Fpv + beta * Fv) / (Gpv + beta * Gv)
    check_zero(sp.simplify(w_out.subs(to_syms) - closed_w), "ramp-through exit velocity (positive form)")
    # z4 - z3 = (a/b) ln(Y(0)/Y(X)) = -(a/b) ln(f + B g); show (f + B g)(g' + beta g) = 1
    # with the Wronskian f g' = 1 + g f' (Wronskian of Y''=xY is constant, = 1 at x = 0).
    prod = sp.expand(sp.numer(sp.together((Fv + Bsol.subs(to_syms) * Gv) * (Gpv + beta * Gv) - 1)))
    check_zero(prod.subs(Fv * Gpv, 1 + Gv * Fpv), "ramp-through depth gain is (a/b) ln(g'(X) + beta g(X))")
    register("ramp.through", "Ramp through to neutral buoyancy (segment 4)",
             r"w_4=V_s\frac{f'(X)+\beta f(X)}{g'(X)+\beta g(X)},\quad "
             r"z_4-z_3=\frac{a}{b}\ln\bigl(g'(X)+\beta g(X)\bigr),\quad \beta=\frac{w_3}{V_s}",
             "(55)-(59)", "Only positive terms: no cancellation, and the paper's n_0 (eq. 57) never enters.")
    return {"w": closed_w, "dz": a / b * (L + sp.log(Gpv + beta * Gv)), "beta": beta}


def ramp_general_start() -> dict[str, sp.Expr]:
    """Constants of a ramp that starts at Airy argument x0 with velocity w0 (forward in x).

    Y = A Ai + B Bi with Y(x0) = 1, Y'(x0) = beta0 = w0/V_s. The Wronskian
    W(Ai, Bi) = 1/pi gives A = pi (Bi'(x0) - beta0 Bi(x0)), B = pi (beta0 Ai(x0) - Ai'(x0)).
    B > 0 for beta0 >= 0 (Ai' < 0 on x >= 0), so the dominant part never cancels;
    this is also how the falling ramp is sampled from its t3 end (stable direction).
    """
    Ai0, Aip0, Bi0, Bip0, beta0 = sp.symbols("Ai0 Aip0 Bi0 Bip0 beta0", real=True)
    A = sp.pi * (Bip0 - beta0 * Bi0)
    B = sp.pi * (beta0 * Ai0 - Aip0)
    wr = {Bip0: (1 / sp.pi + Aip0 * Bi0) / Ai0}  # Ai Bi' - Ai' Bi = 1/pi
    check_zero(sp.simplify((A * Ai0 + B * Bi0 - 1).subs(wr)), "general ramp start: Y(x0) = 1")
    check_zero(sp.simplify((A * Aip0 + B * Bip0 - beta0).subs(wr)), "general ramp start: Y'(x0) = beta0")
    register("ramp.general", "Ramp from any state (constants)",
             r"Y=\pi\bigl[(\mathrm{Bi}'(x_0)-\beta_0\mathrm{Bi}(x_0))\mathrm{Ai}(x)"
             r"+(\beta_0\mathrm{Ai}(x_0)-\mathrm{Ai}'(x_0))\mathrm{Bi}(x)\bigr],\;\beta_0=\frac{w_0}{V_s}",
             "(18), (33)", "The paper sets C4 from z0 (erratum 5); the boundary is the segment's own start.")
    return {"A": A, "B": B}


def ramp_oracle_checks(n: int = 4) -> None:
    """30-digit check of the ramp closed forms against direct Taylor integration (mpmath.odefun)."""
    from .common import f_max
    pts = random_points([a, b, c, f_max], {a: (1, 100), b: (0.5, 50), c: (0.05, 5), f_max: (0.5, 20)}, n)

    def fg(X):
        c1, c2 = mpmath.airyai(0), -mpmath.airyai(0, 1)
        bi, bip, ai, aip = mpmath.airybi(X), mpmath.airybi(X, 1), mpmath.airyai(X), mpmath.airyai(X, 1)
        return ((bi / mpmath.sqrt(3) + ai) / (2 * c1), (bip / mpmath.sqrt(3) + aip) / (2 * c1),
                (bi / mpmath.sqrt(3) - ai) / (2 * c2), (bip / mpmath.sqrt(3) - aip) / (2 * c2))

    def rest(pt):
        A_, B_, C_, F_ = pt[a], pt[b], pt[c], pt[f_max]
        T = F_ / C_
        Ts = (A_**2 / (B_ * C_)) ** (mpmath.mpf(1) / 3)
        Vs = A_ / (B_ * Ts)
        sol = mpmath.odefun(lambda s, y: [y[1], (C_ * s - B_ * y[1] ** 2) / A_], 0, [0, 0])
        zT, wT = sol(T)
        f, fp, _, _ = fg(T / Ts)
        return abs(zT - A_ / B_ * mpmath.log(f)) + abs(wT - Vs * fp / f)

    def through(pt):
        A_, B_, C_, F_ = pt[a], pt[b], pt[c], pt[f_max]
        T = F_ / C_
        w_in = mpmath.sqrt(F_ / B_) * mpmath.mpf("0.9")
        Ts = (A_**2 / (B_ * C_)) ** (mpmath.mpf(1) / 3)
        Vs = A_ / (B_ * Ts)
        sol = mpmath.odefun(lambda s, y: [y[1], (F_ - C_ * s - B_ * y[1] ** 2) / A_], 0, [0, w_in])
        zT, wT = sol(T)
        f, fp, g, gp = fg(T / Ts)
        beta = w_in / Vs
        return abs(zT - A_ / B_ * mpmath.log(gp + beta * g)) + abs(wT - Vs * (fp + beta * f) / (gp + beta * g))

    check_numeric(rest, pts, "ramp from rest vs 30-digit Taylor integration", tol=1e-22)
    check_numeric(through, pts, "ramp through vs 30-digit Taylor integration", tol=1e-22)


# --------------------------------------------------------------------------- rises from a state
#: A rise from a moving state whose Airy argument stays at or below this uses the Taylor series about its
#: start (all terms positive); A Ai' + B Bi' cancels there as Y' -> 0 (a slow start: the error grows as
#: eps/x^2). Beyond it Bi' dominates and the A, B form is exact.
X_STATE = 1


def state_taylor_terms(edge: int = X_STATE) -> int:
    """Terms of Y(x0 + h) = sum c_n h^n, c0 = 1, c1 = beta0 >= 0 (ramp.taylor_recurrence), for x0 + h <= edge.

    Every c_n >= 0 for x0 >= 0, and c_n = p_n + beta0 q_n with p (from c0 = 1, c1 = 0) and q (from c0 = 0,
    c1 = 1), so the relative tails of Y and of Y' are at most the larger of p's and q's. A positive
    series' relative tail grows with h, so h = edge - x0 is the worst for each x0; x0 is scanned at 30
    digits over [0, edge]. Returns the smallest count meeting TRUNCATION_BOUND for values and slopes.
    """
    bound = mpmath.mpf(TRUNCATION_BOUND.numerator) / TRUNCATION_BOUND.denominator
    worst = 0
    with mpmath.workdps(DPS):
        for j in range(21):
            x0 = mpmath.mpf(edge) * j / 20
            h = mpmath.mpf(edge) - x0
            for start in ((1, 0), (0, 1)):
                cs = [mpmath.mpf(start[0]), mpmath.mpf(start[1])]
                for n in range(120):
                    cs.append((x0 * cs[n] + (cs[n - 1] if n >= 1 else 0)) / ((n + 2) * (n + 1)))
                total = sum(c_ * h**n for n, c_ in enumerate(cs))
                slope = sum(n * c_ * h ** (n - 1) for n, c_ in enumerate(cs) if n)
                for K in range(4, 118):
                    tail = sum(c_ * h**n for n, c_ in enumerate(cs) if n >= K)
                    tail_slope = sum(n * c_ * h ** (n - 1) for n, c_ in enumerate(cs) if n >= K)
                    if tail <= bound * total and (slope == 0 or tail_slope <= bound * slope):
                        worst = max(worst, K)
                        break
                else:
                    raise DerivationError("the Taylor series of a rise from a state is too long")
    return worst


def series_state() -> dict[str, sp.Expr]:
    """ln Y, Y'/Y and sqrt(x) - Y'/Y of a positive series Y = 1 + ym1 with slope yp (checked by substitution)."""
    ym1, yp = sp.symbols("ym1 yp", nonnegative=True)
    Yf = sp.Function("Y")(x)
    lnY, rho = sp.log(1 + ym1), yp / (1 + ym1)
    vals = {Yf.diff(x): yp, Yf: 1 + ym1}
    check_zero((sp.log(Yf) - lnY).subs(vals) + (Yf.diff(x) / Yf - rho).subs(vals), "series state: ln Y and Y'/Y")
    return {"lnY": lnY, "rho": rho, "rgap": sp.sqrt(x) - rho, "ym1": ym1, "yp": yp}
