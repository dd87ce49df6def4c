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

from .common import (DPS, DerivationError, a, b, c, check_bound, f_max, check_numeric, check_zero, heave_ode,
                     random_points, register, supports, t, x)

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
@supports("ramp.riccati")
def riccati_to_linear() -> sp.Expr:
    """Eq. (8)-(9): w = (a/b) y'/y gives a w' + b w^2 = (a^2/b) y''/y (erratum 1: eq. 3)."""
    y, W, F = sp.Function("y")(t), sp.Function("w")(t), sp.Function("F")(t)
    ode = heave_ode(W, t, F)
    subst = sp.Eq(W, a / b * y.diff(t) / y)
    linear = sp.Eq(a**2 / b * y.diff(t, 2) / y, F)
    check_zero(ode.lhs.subs(W, subst.rhs).doit() - linear.lhs,
               r"$w=\frac{a}{b}\frac{\dot y}{y}$ in $a\dot w+bw^2$ leaves $\frac{a^2}{b}\frac{\ddot y}{y}$")
    register("ramp.riccati", "A ramp's Riccati equation made linear", paper="(7)-(9)",
             ode=(ode,), solution=(subst, linear), bare=(t,),
             symbols=((F, "the net force of the segment (N)"), (y, "an auxiliary function (the paper's $y$)")),
             substituted=r"$w=\frac{a}{b}\dot y/y$ into the left side; the $\dot y^2$ terms cancel.",
             note=r"Erratum 1: eq. (3) prints $a\ddot w_d+b\dot w_d^2$; eq. (7) has the right form.")
    return linear.lhs


def airy_scales(rate=c):
    """Time, velocity and force scales of a ramp of rate ``rate`` > 0 (N/s)."""
    T_s = (a**2 / (b * rate)) ** sp.Rational(1, 3)
    V_s = a / (b * T_s)
    return T_s, V_s


T_s_sym, V_s_sym = sp.symbols("T_s V_s", positive=True)
# the two ramps' rates and scales, as the junctions name them
c_up, c_down = sp.symbols("c_up c_down", positive=True)
T_u, V_u, T_d, V_d = sp.symbols("T_u V_u T_d V_d", positive=True)
t_zero = sp.Symbol("t_zero", real=True)
tau = sp.Symbol("tau", real=True)


@supports("ramp.airy")
def airy_scaling() -> tuple[sp.Expr, sp.Expr]:
    """Eqs. (9), (28): F = c (t - t_zero) and x = (t - t_zero)/T_s give Y'' = x Y.

    Also: in reversed time tau (falling ramp F = c tau) the substitution
    w = -(a/b) y_tau / y gives the same equation (the paper's k(t), Sec. 3.4).
    """
    T_s, V_s = airy_scales()
    tz = t_zero
    x_of_t = (t - tz) / T_s_sym
    xt = x_of_t.subs(T_s_sym, T_s)
    y = sp.Function("y")
    linear = sp.Eq(a**2 / b * y(t).diff(t, 2), c * (t - tz) * y(t))
    airy = sp.Eq(Y(x).diff(x, 2), x * Y(x))
    # y(t) = Y(x(t)): SymPy's chain rule gives Y''(x) x'^2; replace Y''(x) by x Y(x) (Airy's equation)
    ytt = Y(xt).diff(t, 2)
    ytt = ytt.replace(lambda e: isinstance(e, sp.Subs) and isinstance(e.expr, sp.Derivative)
                      and e.expr.derivative_count == 2,
                      lambda e: (e.variables[0] * Y(e.variables[0])).subs(e.variables[0], e.point[0]))
    check_zero(a**2 / b * ytt - linear.rhs.subs(y(t), Y(xt)),
               r"$y(t)=Y\bigl((t-t_{\mathrm{zero}})/T_s\bigr)$ with $Y''=xY$ solves "
               r"$\frac{a^2}{b}\ddot y=c\,(t-t_{\mathrm{zero}})\,y$")
    # reversed time: w(t) = -(a/b) k'(tau)/k with tau = t_end - t
    k = sp.Function("k")(tau)
    w = -a / b * k.diff(tau) / k
    # dw/dt = -dw/dtau
    lhs = -a * w.diff(tau) + b * w**2
    check_zero(lhs - a**2 / b * k.diff(tau, 2) / k,
               r"reversed time $\tau=t_{\mathrm{end}}-t$: $w=-\frac{a}{b}\frac{k'(\tau)}{k}$ gives "
               r"$a\dot w+bw^2=\frac{a^2}{b}\frac{k''}{k}$")
    check_zero(sp.sqrt(c * T_s / b) - V_s, r"quasi-static velocity $\sqrt{F/b}=V_s\sqrt{x}$ at $x=1$")
    register("ramp.airy", "Airy's equation in the ramp's own scales", paper="(9), (12), (28)-(30)",
             ode=(linear,), solution=(airy, sp.Eq(sp.Function("w")(tau), w)), bare=(t,),
             constants=((T_s_sym, T_s), (V_s_sym, V_s), (x, x_of_t)),
             symbols=((c, "the magnitude of the ramp's force rate (N/s): $c_{\\mathrm{up}}$ or $c_{\\mathrm{down}}$"),
                      (tz, "the time at which the ramp's force passes through zero ($t_0$ for segment 1, "
                           "the paper's $\\alpha=t_4$ for segment 4)"),
                      (x, "the Airy variable (dimensionless), $x\\ge0$ on every ramp"),
                      (T_s_sym, "the ramp's time scale (s)"), (V_s_sym, "its velocity scale (m/s)"),
                      (Y(x), "the auxiliary function in $x$; its solutions are spanned by $\\mathrm{Ai}$ and "
                             "$\\mathrm{Bi}$"),
                      (sp.Function("k")(tau), "the auxiliary function of a falling ramp, the paper's $k$"),
                      (tau, "reversed time on a falling ramp, $\\tau=t_4-t$, so that its force "
                            "$c_{\\mathrm{down}}(t_4-t)=c_{\\mathrm{down}}\\tau$ grows with $\\tau$ as on a "
                            "rising ramp; $k(\\tau)$ is then the paper's $k$ of Sec. 3.4")),
             substituted=r"$y(t)=Y(x(t))$ into the linear equation, with $Y''$ replaced by $xY$; "
                         r"$w=-\frac{a}{b}k'(\tau)/k$ into $a\dot w+bw^2$ with $\mathrm{d}/\mathrm{d}t=-\mathrm{d}/\mathrm{d}\tau$.",
             note=r"A falling ramp is a rising ramp run backwards: both are $Y''=xY$ in their own $x$.")
    return T_s, V_s


@supports("ramp.state")
def ramp_state_in_y() -> dict[str, sp.Expr]:
    """Eqs. (15)-(17): velocity, acceleration and depth of a ramp in terms of Y(x).

    Checked by substitution: z' = w and a w' + b w^2 = F with Y'' = x Y.
    """
    T_s, V_s = airy_scales()
    scales = {T_s_sym: T_s, V_s_sym: V_s}
    Yx = Y(x)
    z0 = sp.Symbol("z_0", real=True)
    w = V_s_sym * Yx.diff(x) / Yx
    z = z0 + a / b * sp.log(Yx)
    F = c * T_s_sym * x
    wdot = (w.diff(x) / T_s_sym).subs(Yx.diff(x, 2), x * Yx)
    check_zero((z.diff(x) / T_s_sym - w).subs(scales), r"ramp depth: $\dot z=w$ ($\mathrm{d}/\mathrm{d}t=T_s^{-1}\mathrm{d}/\mathrm{d}x$)")
    check_zero((a * wdot + b * w**2 - F).subs(scales), r"ramp velocity solves $a\dot w+bw^2=c\,(t-t_{\mathrm{zero}})$ when $Y''=xY$")
    wsym, zsym = sp.symbols("w z", real=True)
    register("ramp.state", "A ramp's state from its Airy solution", paper="(15)-(17), (30)-(32)",
             solution=((wsym, w), (zsym, z), (sp.Symbol("F"), F)),
             symbols=((z0, "the depth at which $Y=1$ (m)"),),
             substituted=r"the forms of $w$ and $z$ into $\dot z=w$ and $a\dot w+bw^2=F$, with $Y''=xY$.")
    return {k: v.subs(scales) for k, v in (("w", w), ("z", z), ("wdot", wdot), ("F", F))}


# --------------------------------------------------------------------------- 3.
@supports("ramp.recurrence")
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
        check_zero(sol - expected, f"Taylor recurrence of $Y''=xY$ at order $h^{{{m}}}$")
    kk = sp.Symbol("k", integer=True, nonnegative=True)
    register("ramp.recurrence", "Taylor coefficients of Airy's equation about any point", paper="(10)-(11)",
             ode=(sp.Eq(Y(x).diff(x, 2), x * Y(x)),),
             solution=((Y(x), sp.Sum(sp.Indexed("c", kk) * h**kk, (kk, 0, sp.oo))),
                       (sp.Symbol("c_np2"), rec)),
             symbols=((x0, "the expansion point"), (h, "$x-x_0$"), ((cn, cnm1), "the coefficients of $h^n$, $h^{n-1}$"),
                      (n, "the order, $n\\ge0$ ($c_{-1}=0$)")),
             substituted=f"a series of {N} terms with unknown coefficients into $Y''-xY$, each power of $h$ "
                         "solved for its highest coefficient.",
             note=r"For $x_0\ge0$ and $c_0,c_1\ge0$ every coefficient is $\ge0$: no cancellation for $x\ge x_0$. "
                  r"The paper uses $x_0=0$ only, and four terms (eqs. 10, 11).")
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


def maclaurin_general_terms(K: int) -> tuple[sp.Sum, sp.Sum]:
    """f and g truncated after K terms, as sums of their general term (the form the audit prints)."""
    k, j = sp.symbols("k j", integer=True, nonnegative=True)
    f = sp.Sum(x ** (3 * k) / sp.Product(sp.Mul(3 * j - 1, 3 * j, evaluate=False), (j, 1, k)), (k, 0, K - 1))
    g = sp.Sum(x ** (3 * k + 1) / sp.Product(3 * j * (3 * j + 1), (j, 1, k)), (k, 0, K - 1))
    return f, g


def _sum_terms(series: sp.Sum) -> sp.Expr:
    """A finite Sum term by term, each Product evaluated: the polynomial the Sum stands for."""
    term, (k, lo, hi) = series.function, series.limits[0]
    return sp.Add(*[term.subs(k, kk).doit() for kk in range(int(lo), int(hi) + 1)])


@supports("ramp.maclaurin")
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
    f_sum, g_sum = maclaurin_general_terms(K)
    check_zero(_sum_terms(f_sum) - f, f"the printed general term of $f$ gives its {K} coefficients")
    check_zero(_sum_terms(g_sum) - g, f"the printed general term of $g$ gives its {K} coefficients")
    top_f = sp.Rational(fk[-1].numerator, fk[-1].denominator) * x ** (3 * K - 2)
    top_g = sp.Rational(gk[-1].numerator, gk[-1].denominator) * x ** (3 * K - 1)
    check_zero(f.diff(x, 2) - x * f + top_f, "truncated $f$ solves $Y''=xY$ but for its top term")
    check_zero(g.diff(x, 2) - x * g + top_g, "truncated $g$ solves $Y''=xY$ but for its top term")
    check_zero(f.subs(x, 0) - 1 + f.diff(x).subs(x, 0) + g.subs(x, 0) + g.diff(x).subs(x, 0) - 1,
               "$f(0)=1$, $f'(0)=0$, $g(0)=0$, $g'(0)=1$")
    # Wronskian of the exact pair is 1; truncation leaves only terms of order x^(3K-1) and up
    wr = sp.Poly(sp.expand(f * g.diff(x) - g * f.diff(x) - 1), x)
    check_zero(sum((cf * x**m[0] for m, cf in zip(wr.monoms(), wr.coeffs()) if m[0] < 3 * K - 1), sp.S(0)),
               f"Wronskian $fg'-gf'=1$ up to the truncation order $x^{{{3 * K - 1}}}$")
    for edge in (X_SWITCH, X_SHORT):
        n = maclaurin_terms(edge)
        fe, ge = maclaurin_coefficients(n)
        for name, cs, p0, der in (("f", fe, 0, False), ("f'", fe, 0, True), ("g", ge, 1, False), ("g'", ge, 1, True)):
            check_bound(_tail_bound(cs, p0, Fraction(edge), der), TRUNCATION_BOUND,
                        f"relative tail of ${name}$ after {n} terms at $x={edge}$ (proven bound)")
    fx, gx = sp.Function("f")(x), sp.Function("g")(x)
    register("ramp.maclaurin", f"The Maclaurin pair ({K} terms each)", paper="(10)-(11)",
             ode=(sp.Eq(Y(x).diff(x, 2), x * Y(x)),),
             conditions=((fx.subs(x, 0), 1), (fx.diff(x).subs(x, 0), 0), (gx.subs(x, 0), 0),
                         (gx.diff(x).subs(x, 0), 1)),
             solution=((fx, f_sum), (gx, g_sum), (fx * gx.diff(x) - gx * fx.diff(x), 1)),
             symbols=(((fx, gx), "the solutions of Airy's equation with unit initial values: every Airy "
                           "solution is $A f+B g$"),),
             substituted="each truncated series into $Y''-xY$ (only its top term remains), the initial values, "
                         "and the product $fg'-gf'$.",
             note=f"All terms are positive for $x\\ge0$. The tail of a positive series whose term ratio decreases "
                  f"is at most its first omitted term over one minus that ratio: below $2^{{-56}}$ relative for "
                  f"$f,f',g,g'$ at $x\\le{X_SWITCH}$ with {K} terms, and at $x\\le{X_SHORT}$ with "
                  f"{maclaurin_terms(X_SHORT)} terms.")
    return {"f": f, "fp": f.diff(x), "g": g, "gp": g.diff(x), "fm1": f - 1, "gpm1": g.diff(x) - 1, "K": K}


@supports("ramp.paper_series")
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
    check_zero(f4.subs(x, r * tt) - y0, r"paper eq. (10) is $f(\sigma^{1/3}s)$ truncated after four terms")
    check_zero(g4.subs(x, r * tt) / r - y1, r"paper eq. (11) is $g(\sigma^{1/3}s)/\sigma^{1/3}$ truncated after four terms")
    y0s, y1s = sp.Function("y_0")(tt), sp.Function("y_1")(tt)
    register("ramp.paper_series", "The paper's four-term series", paper="(10)-(12)",
             solution=((y0s, y0), (y1s, y1)), bare=(tt,),
             symbols=((s, "$b\\,c/a^2$ of the ramp, $\\sigma_1=b\\,c_{\\max}/a^2$ (eq. 12) on the way up, "
                          "$\\sigma_4=b\\,c_{\\min}/a^2$ (Sec. 3.4) on the way down; $c_{\\max}$, $c_{\\min}$ are "
                          "the paper's rates, $c_{\\max}=c_{\\mathrm{up}}$ and $c_{\\min}=-c_{\\mathrm{down}}$"),
                      (tt, "time since the ramp started, the paper's $t-t_0$ (s)")),
             substituted=r"$x=\sigma^{1/3}s$ into the first four terms of $f$ and $g$.",
             note=r"So the paper's $y_0$, $y_1$ are $f$ and $g/\sigma^{1/3}$ cut after four terms; erratum 9 gives "
                  r"the cost of the cut.")
    return {"y0": y0, "y1": y1, "y0p": y0.diff(tt), "y1p": y1.diff(tt), "sigma": s, "s": tt}


# --------------------------------------------------------------------------- asymptotics
@supports("ramp.asymptotic")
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
    check_zero(res - expected, f"$Y=x^{{-1/4}}e^{{{'+' if sign > 0 else '-'}\\xi}}S(\\xi)$ in $Y''-xY$ leaves the "
               "equation of $S$", how=sp.simplify)
    return expected


U_K = sp.Indexed("u", sp.Symbol("k", integer=True, nonnegative=True))


def asymptotic_recurrence(sign: int) -> sp.Expr:
    """u_{k+1} of S = sum u_k xi^(-k) in terms of u_k (k symbolic)."""
    k = U_K.indices[0]
    return (k * (k + 1) + sp.Rational(5, 36)) * U_K / (2 * sign * (k + 1))


@supports("ramp.asymptotic")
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
        expected = asymptotic_recurrence(sign).subs(U_K, coeffs[k]).subs(U_K.indices[0], k)
        check_zero(sol - expected, f"asymptotic coefficient $u_{{{k + 1}}}$ of $S_{'+' if sign > 0 else '-'}$ "
                                   "by the recurrence")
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


#: Prefactors of the asymptotic forms (DLMF 9.7.5-9.7.6): Y = P(x) S(xi), Y' = P'(x) T(xi), by sign of exp(+-xi).
def asymptotic_prefactors(sign: int) -> tuple[sp.Expr, sp.Expr]:
    xi_x = sp.Rational(2, 3) * x ** sp.Rational(3, 2)
    norm = 1 / sp.sqrt(sp.pi) if sign > 0 else 1 / (2 * sp.sqrt(sp.pi))
    return norm * sp.exp(sign * xi_x) / x ** sp.Rational(1, 4), sign * norm * sp.exp(sign * xi_x) * x ** sp.Rational(1, 4)


@supports("ramp.asymptotic")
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
        check_zero(dY_xi.doit() - sign * Tfun, f"derivative of the ansatz: $Y'$ in terms of $T_{'+' if sign > 0 else '-'}$",
                   how=sp.simplify)
        # the gap to the quasi-static slope, sqrt(x) Y - sign Y', is x^(1/4) e^(sign xi) (S - T):
        # written term by term (each coefficient one rational) so that it never cancels
        G = sp.expand(sign * (S / (6 * xi) - S.diff(xi)))
        check_zero(G - (S - T), f"gap series $S-T$ term by term, $S_{'+' if sign > 0 else '-'}$")
        out[f"S_{name}"] = sp.expand(S.subs(xi, 1 / zeta))
        out[f"T_{name}"] = sp.expand(T.subs(xi, 1 / zeta))
        out[f"G_{name}"] = sp.expand(G.subs(xi, 1 / zeta))
    out["K"] = K
    out["zeta"] = zeta
    asymptotic_oracle_check(out)
    S, T = sp.Function("S_+"), sp.Function("T_+")
    kk = U_K.indices[0]
    Pb, Pbp = asymptotic_prefactors(1)
    Pa, Pap = asymptotic_prefactors(-1)
    register("ramp.asymptotic", f"Asymptotic Ai and Bi ({K} terms) beyond $x={X_SWITCH}$",
             ode=(sp.Eq(asymptotic_ode(1), 0),),
             solution=((sp.airybi(x), Pb * S(xi)), (sp.airybiprime(x), Pbp * T(xi)),
                       (S(xi), sp.Sum(U_K / xi**kk, (kk, 0, K))),
                       (T(xi), S(xi) + S(xi).diff(xi) - S(xi) / (6 * xi)),
                       (sp.Indexed("u", kk + 1), asymptotic_recurrence(1)), (sp.Indexed("u", 0), 1),
                       (sp.airyai(x), Pa * sp.Function("S_-")(xi)), (sp.airyaiprime(x), Pap * sp.Function("T_-")(xi))),
             symbols=((xi, "$\\tfrac23x^{3/2}$"), (kk, "the index of the series"),
                      (sp.Function("S")(xi), "the factor of the ansatz $Y=x^{-1/4}e^{\\xi}S(\\xi)$; its series is $S_+$"),
                      ((sp.Function("S_-")(xi), sp.Function("T_-")(xi)), "the same for $\\mathrm{Ai}$, with $u_k$ "
                                                                          "replaced by $(-1)^ku_k$"),
                      (S(xi), "the slowly varying factor of $Y=x^{-1/4}e^{\\xi}S$; "
                                                          "$S_-$, $T_-$ are the same with $u_k$ replaced by "
                                                          "$(-1)^ku_k$ (the sign of $\\xi$ reversed)")),
             substituted="$Y=x^{-1/4}e^{\\pm\\xi}S(\\xi)$ into Airy's equation; the series of $S$ into the "
                         "equation of $S$, one power of $\\xi$ at a time; the sums against mpmath's Airy functions.",
             note=f"Not in the paper: beyond $x={X_SWITCH}$ the series would overflow, so hugtot evaluates the "
                  "scaled functions ($e^{\\mp\\xi}$ removed) and carries the exponents separately. Normalisation "
                  "as DLMF 9.7.5; the oracle check confirms it.")
    return out


@supports("ramp.asymptotic")
def asymptotic_oracle_check(series: dict) -> None:
    """The truncated sums with their prefactors against mpmath's Ai, Ai', Bi, Bi' at 30 digits."""
    zeta = series["zeta"]
    parts = []
    for sign, name, fn, fnp in ((1, "bi", mpmath.airybi, lambda v: mpmath.airybi(v, 1)),
                                (-1, "ai", mpmath.airyai, lambda v: mpmath.airyai(v, 1))):
        P, Pp = asymptotic_prefactors(sign)
        xi_x = sp.Rational(2, 3) * x ** sp.Rational(3, 2)
        val = sp.lambdify(x, P * series[f"S_{name}"].subs(zeta, 1 / xi_x), "mpmath")
        der = sp.lambdify(x, Pp * series[f"T_{name}"].subs(zeta, 1 / xi_x), "mpmath")
        parts.append((val, fn))
        parts.append((der, fnp))
    pts = [{x: mpmath.mpf(v)} for v in (X_SWITCH, 16, 40)]
    check_numeric(lambda p: max(abs(mine(p[x]) / ref(p[x]) - 1) for mine, ref in parts), pts,
                  r"asymptotic $\mathrm{Ai},\mathrm{Ai}',\mathrm{Bi},\mathrm{Bi}'$ against mpmath "
                  f"(relative, $x\\ge{X_SWITCH}$)", tol=float(TRUNCATION_BOUND))


c1_sym, c2_sym = sp.symbols("c_1 c_2", positive=True)
#: Ai(0) and -Ai'(0) in closed form (DLMF 9.2.3-9.2.4).
AIRY_C1 = 1 / (sp.cbrt(9) * sp.gamma(sp.Rational(2, 3)))
AIRY_C2 = 1 / (sp.cbrt(3) * sp.gamma(sp.Rational(1, 3)))


def fg_in_airy():
    """f = (Bi/sqrt3 + Ai)/(2 c1), g = (Bi/sqrt3 - Ai)/(2 c2): the pair with unit initial values."""
    s3 = sp.sqrt(3)
    return ((sp.airybi(x) / s3 + sp.airyai(x)) / (2 * c1_sym), (sp.airybi(x) / s3 - sp.airyai(x)) / (2 * c2_sym))


@supports("ramp.kernels")
def airy_constants() -> dict[str, mpmath.mpf]:
    """Ai(0), -Ai'(0) and the combinations f = (Bi/sqrt3 + Ai)/(2 c1), g = (Bi/sqrt3 - Ai)/(2 c2).

    Checked at 40 digits against mpmath, and f, g against the Maclaurin pair at 30 digits.
    """
    with mpmath.workdps(40):
        c1 = mpmath.mpf(1) / (mpmath.cbrt(9) * mpmath.gamma(mpmath.mpf(2) / 3))
        c2 = mpmath.mpf(1) / (mpmath.cbrt(3) * mpmath.gamma(mpmath.mpf(1) / 3))
        r = abs(c1 - mpmath.airyai(0)) + abs(c2 + mpmath.airyai(0, 1))
    check_bound(r, 1e-38, r"$c_1=\mathrm{Ai}(0)$, $c_2=-\mathrm{Ai}'(0)$ in closed form against mpmath (40 digits)")
    f_airy, g_airy = (sp.lambdify(x, e.subs({c1_sym: AIRY_C1, c2_sym: AIRY_C2}), "mpmath") for e in fg_in_airy())
    K = maclaurin_terms()
    fk, gk = maclaurin_coefficients(K)

    def res(pt):
        X = pt[x]
        fs = sum(mpmath.mpf(q.numerator) / q.denominator * X ** (3 * k) for k, q in enumerate(fk))
        gs = sum(mpmath.mpf(q.numerator) / q.denominator * X ** (3 * k + 1) for k, q in enumerate(gk))
        return abs(f_airy(X) / fs - 1) + abs(g_airy(X) / gs - 1)

    check_numeric(res, [{x: mpmath.mpf(v)} for v in ("0.5", "2", "5")],
                  r"$f,g$ from $\mathrm{Ai},\mathrm{Bi}$ equal the Maclaurin pair (relative, 30 digits)", tol=1e-25)
    fx, gx = sp.Function("f")(x), sp.Function("g")(x)
    fa, ga = fg_in_airy()
    xj = sp.Symbol("x_j", nonnegative=True)
    register("ramp.kernels", "How the kernels are evaluated to machine precision",
             solution=((fx, fa), (gx, ga), (c1_sym, sp.Subs(sp.airyai(x), x, 0)), (c1_sym, AIRY_C1),
                       (c2_sym, -sp.Subs(sp.airyaiprime(x), x, 0)),
                       (c2_sym, AIRY_C2)),
             symbols=((xj, f"an anchor, $x_j=j/{ANCHOR_STEP.denominator}$ for $0\\le x_j\\le{X_SWITCH}$"),),
             substituted=r"the closed forms of $c_1$, $c_2$ and the combinations of $\mathrm{Ai}$, $\mathrm{Bi}$ "
                         r"against mpmath and the Maclaurin pair; the tails of the anchor series by a majorant.",
             note=f"For $x\\le{X_SHORT}$: {maclaurin_terms(X_SHORT)} terms of the Maclaurin pair; for "
                  f"$x\\le{X_SWITCH}$: {maclaurin_terms()} terms; beyond, the asymptotic expansions "
                  f"({asymptotic_terms()} terms). $\\mathrm{{Ai}}$, needed to sample the falling ramp in its stable "
                  f"direction, is recessive, so no positive series gives it: Taylor series of Airy's equation about "
                  f"anchors $x_j$ every ${float(ANCHOR_STEP)}$ ($|x-x_j|\\le{float(ANCHOR_STEP) / 2}$, "
                  f"{anchor_taylor_terms()} terms, anchor values from mpmath at 40 digits). Every range meets "
                  f"$2^{{-56}}$ relative.")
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
@supports("ramp.kernels")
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
        rel = max(sum(C_n * H**n * (1 + n / H) for n, C_n in enumerate(_majorant(xj, ai, aip)) if n >= worst)
                  / mpmath.airyai(xj + H) for xj, ai, aip in airy_anchors())
    check_bound(rel, TRUNCATION_BOUND, f"tail of the Taylor series of $\\mathrm{{Ai}}$ about its anchors after {worst} "
                                       f"terms, $|x-x_j|\\le{float(H)}$, relative (majorant bound)")
    return worst


def _majorant(xj, ai, aip, n_max: int = 80) -> list:
    """C_n >= |c_n| of the Taylor series of Ai about x_j: the recurrence with absolute values."""
    C = [abs(ai), abs(aip)]
    for n in range(0, n_max - 2):
        C.append((xj * C[n] + (C[n - 1] if n >= 1 else 0)) / ((n + 1) * (n + 2)))
    return C


# --------------------------------------------------------------------------- 4.
@supports("ramp.rest")
def ramp_from_rest() -> dict[str, sp.Expr]:
    """Segment 1 (eqs. 40-45): starting at rest with F = 0 gives Y = f exactly (erratum 2).

    w(0) = 0 forces Y'(0) = 0, so Y = f (a_0 = 1, a_1 = 0): the paper's
    "a_0 = 0" would give Y = 0. Depth gain (a/b) ln f(X), end velocity V_s f'/f.
    """
    F, Fp = sp.symbols("F Fp", positive=True)
    L = sp.Symbol("L", nonnegative=True)
    T_s, V_s = airy_scales()
    out = {"dz": a / b * (L + sp.log(F)), "w": V_s * Fp / F}
    # the constants of Y = A f + B g from the state at t0: Y(0) = 1 (z = z0 + (a/b) ln Y), Y'(0) = 0 (w = 0)
    fk, gk = maclaurin_coefficients(4)
    f4 = sum(sp.Rational(q.numerator, q.denominator) * x ** (3 * k) for k, q in enumerate(fk))
    g4 = sum(sp.Rational(q.numerator, q.denominator) * x ** (3 * k + 1) for k, q in enumerate(gk))
    A, B = sp.symbols("A B", real=True)
    Yx = A * f4 + B * g4
    const = sp.solve([Yx.subs(x, 0) - 1, Yx.diff(x).subs(x, 0)], [A, B], dict=True)[0]
    check_zero(const[A] - 1, r"from rest: $Y(0)=1$, $Y'(0)=0$ give $A=1$ (the paper's $a_0=1$)")
    check_zero(const[B], r"from rest: $Y(0)=1$, $Y'(0)=0$ give $B=0$ (the paper's $a_1=0$)")
    Wf, t0, t1, z0, z1, w1 = sp.Function("w")(t), *sp.symbols("t0 t1 z0 z1 w1", real=True)
    Xu = sp.Symbol("X_u", positive=True)
    fX, fx = sp.Function("f")(Xu), sp.Function("f")(x)
    shown = {F: fX, Fp: fX.diff(Xu), L: 0, V_s: V_u}
    register("ramp.rest", "Segment 1: the rising ramp from rest", paper="(7), (40)-(45)",
             ode=(heave_ode(Wf, t, c_up * (t - t0)),), bare=(t,),
             conditions=((Wf.subs(t, t0), 0), (sp.Function("z")(t0), z0)),
             solution=((sp.Function("Y")(x), fx), (x, (t - t0) / T_u), (z1 - z0, out["dz"].subs(shown)),
                       (w1, out["w"].subs(shown)), (Xu, f_max / (c_up * T_u))),
             constants=((A, const[A]), (B, const[B])),
             symbols=((t0, "the start of the move (s)"), (z0, "the start depth (m)"),
                      (c_up, "the rate at which the buoyancy force may rise (N/s)"),
                      (f_max, "the largest net buoyancy force (N)"),
                      (t1, "$t_0+f_{\\max}/c_{\\mathrm{up}}$, the end of the ramp (s)"),
                      ((T_u, V_u), "the scales $T_s$, $V_s$ at $c=c_{\\mathrm{up}}$"),
                      (Xu, "the ramp's Airy length"), ((A, B), "the constants of $Y=Af+Bg$"), ((z1, w1), "the state at $t_1$ (m, m/s)"),
                      (L, "the exponent hugtot carries separately for $x>11$ ($f=e^{L}F$); 0 here")),
             substituted=r"the state at $t_0$ into $Y=Af+Bg$; the closed form against a 30-digit Taylor "
                         r"integration of the ODE at seeded vehicles.",
             note=r"Erratum 2: the paper's ``$a_0=0$'' would make $y\equiv0$; $a_0=1$, $a_1=0$, so $y=y_0$ exactly.")
    return out


@supports("ramp.through")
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
    check_zero(w_out.subs(to_syms) - closed_w, r"exit velocity $w_4=-V_sB$ in the positive form", how=sp.simplify)
    # z4 - z3 = (a/b) ln(Y(0)/Y(X)) = -(a/b) ln(f + B g); show (f + B g)(g' + beta g) = 1
    # with the Wronskian f g' = 1 + g f' (Wronskian of Y''=xY is constant, = 1 at x = 0).
    prod = sp.expand(sp.numer(sp.together((Fv + Bsol.subs(to_syms) * Gv) * (Gpv + beta * Gv) - 1)))
    check_zero(prod.subs(Fv * Gpv, 1 + Gv * Fpv),
               r"depth gain: $(f+Bg)(g'+\beta g)=1$ by the Wronskian, so $z_4-z_3=\frac{a}{b}\ln(g'+\beta g)$")
    Wf, t3, t4, z3, z4, w3, w4 = sp.Function("w")(t), *sp.symbols("t3 t4 z3 z4 w3 w4", real=True)
    shown = {Fv: fX, Fpv: fX.diff(Xs), Gv: gX, Gpv: gX.diff(Xs), L: 0, V_s: V_d}
    register("ramp.through", "Segment 4: the falling ramp to neutral buoyancy", paper="(28)-(33), (55)-(59)",
             ode=(heave_ode(Wf, t, c_down * (t4 - t)),), bare=(t,),
             conditions=((Wf.subs(t, t3), w3), (sp.Function("z")(t3), z3)),
             solution=((x, (t4 - t) / T_d), (sp.Function("Y")(x), sp.Function("f")(x) + B * sp.Function("g")(x)),
                       (w4, closed_w.subs(shown)), (z4 - z3, out_dz(a, b, L, Gpv, beta, Gv).subs(shown)),
                       (beta, w3 / V_d), (Xs, f_max / (c_down * T_d))),
             constants=((B, Bsol),),
             symbols=((c_down, "the rate at which the buoyancy force may fall (N/s)"),
                      (t3, "the reversal of the buoyancy engine, $t_4=t_3+f_{\\max}/c_{\\mathrm{down}}$ (s)"),
                      ((z3, w3), "the state at $t_3$"), ((t4, z4, w4), "the end of the ramp and the state there"),
                      ((T_d, V_d), "the scales $T_s$, $V_s$ at $c=c_{\\mathrm{down}}$"),
                      (Xs, "the falling ramp's Airy length ($x=X$ at $t_3$, $x=0$ at $t_4$)"),
                      (beta, "the entry velocity in the ramp's velocity scale")),
             substituted=r"the velocity at $t_3$ into $Y=f+Bg$ in reversed time (only $B/A$ matters), then "
                         r"$fg'-gf'=1$; the closed form against a 30-digit Taylor integration at seeded vehicles.",
             note=r"Only positive terms: nothing cancels, and the paper's arbitrary $n_0$ (eq. 57) never enters.")
    return {"w": closed_w, "dz": out_dz(a, b, L, Gpv, beta, Gv), "beta": beta}


def out_dz(a_, b_, L, Gp, beta, G):
    """Depth gain of the falling ramp in its scaled kernel values: (a/b) (L + ln(G' + beta G))."""
    return a_ / b_ * (L + sp.log(Gp + beta * G))


@supports("ramp.general")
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
    check_zero((A * Ai0 + B * Bi0 - 1).subs(wr), r"general start: $Y(x_0)=1$ with $W(\mathrm{Ai},\mathrm{Bi})=1/\pi$")
    check_zero((A * Aip0 + B * Bip0 - beta0).subs(wr), r"general start: $Y'(x_0)=\beta_0$")
    w0 = sp.Symbol("w_0", real=True)
    Asym, Bsym = sp.symbols("A B", real=True)
    register("ramp.general", "A rising ramp from any moving state (replanning)", paper="(18), (33)",
             conditions=((sp.Function("Y")(x0), 1), (sp.Function("Y")(x).diff(x).subs(x, x0), beta0)),
             solution=((sp.Function("Y")(x), Asym * sp.airyai(x) + Bsym * sp.airybi(x)), (beta0, w0 / V_s_sym)),
             constants=((Asym, A), (Bsym, B)),
             symbols=((x0, "the Airy argument at which the ramp is entered"), (w0, "the entry velocity (m/s)"),
                      ((Ai0, Aip0, Bi0, Bip0), "Airy's functions and their slopes at $x_0$")),
             substituted=r"$Y=A\,\mathrm{Ai}+B\,\mathrm{Bi}$ into both conditions, with the Wronskian "
                         r"$\mathrm{Ai}\,\mathrm{Bi}'-\mathrm{Ai}'\,\mathrm{Bi}=1/\pi$.",
             note=r"$B>0$ for $\beta_0\ge0$ ($\mathrm{Ai}'<0$ on $x\ge0$): the dominant part never cancels. Erratum 5: "
                  r"the paper sets $C_4$ from $z_0$; the boundary is the segment's own start.")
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

    with supports("ramp.rest"):
        check_numeric(rest, pts, r"$z_1$, $w_1$ against a 30-digit Taylor integration (absolute, m and m/s)",
                      tol=1e-22)
    with supports("ramp.through"):
        check_numeric(through, pts, r"$z_4-z_3$, $w_4$ against a 30-digit Taylor integration (absolute, m and m/s)",
                      tol=1e-22)


# --------------------------------------------------------------------------- rises from a state
#: A rise from a moving state whose Airy argument stays at or below this uses the Taylor series about its
#: start (all terms positive); A Ai' + B Bi' cancels there as Y' -> 0 (a slow start: the error grows as
#: eps/x^2). Beyond it Bi' dominates and the A, B form is exact.
X_STATE = 1
#: A short rise from an argument x0 >= 1, h sqrt(x0) <= Q_STATE, uses the same series: there A Ai' + B Bi'
#: nearly cancels too (for a slow start Y' ~ x0 h), and x1 = x0 + h in doubles loses h's digits.
Q_STATE = 0.75  # exact in binary


@supports("ramp.general")
def state_taylor_terms(edge: int = X_STATE) -> int:
    """Terms of Y(x0 + h) = sum c_n h^n, c0 = 1, c1 = beta0 >= 0 (ramp.taylor_recurrence), for x0 + h <= edge.

    Every c_n >= 0 for x0 >= 0, and c_n = p_n + beta0 q_n with p (from c0 = 1, c1 = 0) and q (from c0 = 0,
    c1 = 1), so the relative tails of Y and of Y' are at most the larger of p's and q's. A positive
    series' relative tail grows with h, so h = edge - x0 is the worst for each x0; x0 is scanned at 30
    digits over [0, edge]. Returns the smallest count meeting TRUNCATION_BOUND for values and slopes.
    """
    bound = mpmath.mpf(TRUNCATION_BOUND.numerator) / TRUNCATION_BOUND.denominator
    series = []
    with mpmath.workdps(DPS):
        for j in range(20):  # x0 = edge leaves h = 0: nothing to truncate
            x0 = mpmath.mpf(edge) * j / 20
            h = mpmath.mpf(edge) - x0
            for start in ((1, 0), (0, 1)):
                cs = [mpmath.mpf(start[0]), mpmath.mpf(start[1])]
                for n in range(120):
                    cs.append((x0 * cs[n] + (cs[n - 1] if n >= 1 else 0)) / ((n + 2) * (n + 1)))
                series.append((h, cs))

        def worst_tail(K):
            out = mpmath.mpf(0)
            for h, cs in series:
                total = sum(c_ * h**n for n, c_ in enumerate(cs))
                slope = sum(n * c_ * h ** (n - 1) for n, c_ in enumerate(cs) if n)
                tail = sum(c_ * h**n for n, c_ in enumerate(cs) if n >= K) / total
                tail_slope = sum(n * c_ * h ** (n - 1) for n, c_ in enumerate(cs) if n >= K) / slope if slope else 0
                out = max(out, tail, tail_slope)
            return out

        for K in range(4, 118):
            worst = worst_tail(K)
            if worst <= bound:
                check_bound(worst, bound, f"relative tail of the Taylor series of a rise from a state after {K} terms, "
                                          f"$x_0+h\\le{edge}$")
                return K
    raise DerivationError("the Taylor series of a rise from a state is too long")


@supports("ramp.general")
def state_taylor_short_rise(K: int, q_max: float = Q_STATE) -> None:
    """The same K terms bound a short rise from any x0 >= 1 with q = h sqrt(x0) <= q_max.

    With c_n = d_n x0^(n/2) the recurrence c_{n+2} = (x0 c_n + c_{n-1})/((n+1)(n+2)) becomes
    d_{n+2} = (d_n + d_{n-1} x0^(-3/2))/((n+1)(n+2)) <= (d_n + d_{n-1})/((n+1)(n+2)): every d_n is at most e_n,
    the same recurrence at x0 = 1 (all terms >= 0), and c_n h^n = d_n q^n. For p (c0 = 1, c1 = 0) the sum is
    >= 1 and the slope >= its h term x0 h; for q (c0 = 0, c1 = 1) the sum is >= h and the slope >= 1. So
    the relative tails after K terms are at most sum_{n>=K} e_n q^n, n e_n q^(n-2) (p) and e_n q^(n-1),
    n e_n q^(n-1) (q), largest at q = q_max: computed at 30 digits and checked against TRUNCATION_BOUND.
    """
    bound = mpmath.mpf(TRUNCATION_BOUND.numerator) / TRUNCATION_BOUND.denominator
    with mpmath.workdps(DPS):
        Q = mpmath.mpf(q_max)
        worst = mpmath.mpf(0)
        for start, (tail_pow, slope_pow) in (((1, 0), (0, -2)), ((0, 1), (-1, -1))):
            e = [mpmath.mpf(start[0]), mpmath.mpf(start[1])]
            for n in range(K + 160):
                e.append((e[n] + (e[n - 1] if n >= 1 else 0)) / ((n + 2) * (n + 1)))
            worst = max(worst, sum(e[n] * Q ** (n + tail_pow) for n in range(K, len(e))),
                        sum(n * e[n] * Q ** (n + slope_pow) for n in range(K, len(e))))
    check_bound(worst, bound, f"relative tail of the Taylor series of a short rise from $x_0\\ge1$ after {K} terms, "
                              f"$h\\sqrt{{x_0}}\\le{q_max}$")


@supports("ramp.exponent_gap")
def exponent_gap() -> sp.Expr:
    """xi(x1) - xi(x0), xi = (2/3) x^(3/2), without the cancellation of two large exponents.

    A rise from a state at a large Airy argument x0 gains ln Y = xi(x1) - xi(x0) + O(1); the difference of
    the two exponents, each of size (2/3) x^(3/2), loses their ratio to it in digits. Multiplied by
    x1^(3/2) + x0^(3/2) it is (2/3)(x1^3 - x0^3) = (2/3) h (x0^2 + x0 x1 + x1^2) with h = x1 - x0, which is
    exact in doubles for x0 <= x1 <= 2 x0 (Sterbenz): every term is positive.
    """
    x0_, x1_, h = sp.symbols("x_0 x_1 h", positive=True)
    gap = sp.Rational(2, 3) * h * (x0_**2 + x0_ * x1_ + x1_**2) / (x0_ * sp.sqrt(x0_) + x1_ * sp.sqrt(x1_))
    xi = lambda v: sp.Rational(2, 3) * v * sp.sqrt(v)  # noqa: E731 -- the exponent of the asymptotic forms
    check_zero(gap.subs(h, x1_ - x0_) - (xi(x1_) - xi(x0_)), r"$\xi(x_1)-\xi(x_0)$ as a product of positive terms",
               how=lambda e: sp.simplify(sp.factor(e)))
    dxi = sp.Symbol(r"\Delta\xi")
    register("ramp.exponent_gap", "The exponent gained by a rise from a state",
             solution=((dxi, gap),),
             symbols=((dxi, r"$\xi(x_1)-\xi(x_0)$ with $\xi=\frac23x^{3/2}$"),
                      (x1_, "the Airy argument at the end of the rise"), (h, "$x_1-x_0$, exact in doubles")),
             substituted=r"$h=x_1-x_0$, then $a^3-b^3=(a-b)(a^2+ab+b^2)$ with $a=x_1^{3/2}$, $b=x_0^{3/2}$ "
                         r"divided by $a+b$.",
             note=r"Not in the paper. A rise of $h\ll x_0$ keeps its digits: the direct difference loses "
                  r"$\log_{10}(x_0/h)$ of them.")
    return gap


@supports("ramp.general")
def series_state() -> dict[str, sp.Expr]:
    """ln Y, Y'/Y and sqrt(x) - Y'/Y of a positive series Y = 1 + ym1 with slope yp (checked by substitution)."""
    ym1, yp = sp.symbols("ym1 yp", nonnegative=True)
    Yf = sp.Function("Y")(x)
    lnY, rho = sp.log(1 + ym1), yp / (1 + ym1)
    vals = {Yf.diff(x): yp, Yf: 1 + ym1}
    check_zero((sp.log(Yf) - lnY).subs(vals) + (Yf.diff(x) / Yf - rho).subs(vals), r"$\ln Y$ and $Y'/Y$ of the series")
    return {"lnY": lnY, "rho": rho, "rgap": sp.sqrt(x) - rho, "ym1": ym1, "yp": yp}
