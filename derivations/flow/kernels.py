"""Airy kernels: f, g (the Maclaurin pair), Ai and Bi to machine precision for any argument x >= 0.

Series up to X_SWITCH (the 16-term series up to X_SHORT, proven to the same bound), the
asymptotic expansions beyond with the exponential growth carried as L (f = exp(L) (1 + fm1)), so
that nothing overflows for any ramp; Ai in the series range from Taylor series about the
nearest anchor point (derivations/ramp.py proves every truncation bound).
"""


class Fg(Struct):
    """f = exp(L) (1 + fm1), f' = exp(L) fp, g = exp(L) g, g' = exp(L) (1 + gpm1), rgap = sqrt(x) - f'/f,
    and W = exp(-2L), the scale of the Wronskian f g' - f' g = 1 in these scaled values."""
    L: float
    fm1: float
    fp: float
    g: float
    gpm1: float
    rgap: float
    W: float


class AiVal(Struct):
    """Ai = exp(-L) ai, Ai' = exp(-L) aip, agap = exp(L) (sqrt(x) Ai + Ai')."""
    L: float
    ai: float
    aip: float
    agap: float


class BiVal(Struct):
    """Bi = exp(L) bi, Bi' = exp(L) bip, bgap = exp(-L) (sqrt(x) Bi - Bi')."""
    L: float
    bi: float
    bip: float
    bgap: float


def airy_fg(x: float) -> Fg:
    """The Maclaurin pair at x >= 0 (eqs. 10-11 carried to machine precision)."""
    if x <= X_SWITCH:
        if x <= X_SHORT:
            fm1, fp, g, gpm1 = B.airy_series_short(x, x * x * x)
        else:
            fm1, fp, g, gpm1 = B.airy_series(x, x * x * x)
        return Fg(0.0, fm1, fp, g, gpm1, B.series_gap(x, fm1, fp), 1.0)
    q, xi, zeta = B.airy_asymptotic_args(x)
    ai, aip, bi, bip, _, bgap = B.airy_asymptotic(q, zeta)
    fm1, fp, g, gpm1, rgap, W = B.fg_from_airy(q, xi, ai, aip, bi, bip, bgap)
    return Fg(xi, fm1, fp, g, gpm1, rgap, W)


def airy_ai(x: float) -> AiVal:
    """Ai at x >= 0: Taylor series about the nearest anchor, asymptotic beyond X_SWITCH."""
    if x > X_SWITCH:
        q, xi, zeta = B.airy_asymptotic_args(x)
        ai, aip, _, _, agap, _ = B.airy_asymptotic(q, zeta)
        return AiVal(xi, ai, aip, agap)
    j = table_index(x / ANCHOR_STEP + 0.5, len(ANCHOR_X))
    x0 = ANCHOR_X[j]
    h = x - x0
    c_prev = 0.0
    c_n = ANCHOR_AI[j]
    c_n1 = ANCHOR_AIP[j]
    y = c_n + c_n1 * h
    yp = c_n1
    hp = h  # h^(n+1)
    for n in range(ANCHOR_TERMS - 2):
        c_n2 = B.taylor_step(float(n), x0, c_n, c_prev)
        yp = yp + float(n + 2) * c_n2 * hp
        hp = hp * h
        y = y + c_n2 * hp
        c_prev = c_n
        c_n = c_n1
        c_n1 = c_n2
    return AiVal(0.0, y, yp, B.ai_gap(x, y, yp))


def airy_bi(x: float) -> BiVal:
    """Bi at x >= 0 from the positive series (c1 f + c2 g), asymptotic beyond X_SWITCH."""
    if x > X_SWITCH:
        q, xi, zeta = B.airy_asymptotic_args(x)
        _, _, bi, bip, _, bgap = B.airy_asymptotic(q, zeta)
        return BiVal(xi, bi, bip, bgap)
    if x <= X_SHORT:
        fm1, fp, g, gpm1 = B.airy_series_short(x, x * x * x)
    else:
        fm1, fp, g, gpm1 = B.airy_series(x, x * x * x)
    bi, bip = B.bi_from_series(fm1, fp, g, gpm1)
    return BiVal(0.0, bi, bip, B.bi_gap(x, bi, bip))


def hold_trig(u: float, theta: float) -> tuple[float, float]:
    """(ln(cosh u + theta sinh u), tanh u) for u >= 0 from one exponential, without overflow or
    cancellation: the hold's depth gain and velocity."""
    if u <= 1.0:
        lcr, T = B.hold_trig_small(theta, math.expm1(u))
        return lcr, T
    lcr, T = B.hold_trig_large(u, theta)
    return lcr, T
