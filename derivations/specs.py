"""What to emit: named expression blocks with explicit inputs and named outputs.

Only declarations live here (the SymForce split): the math is in the segment
modules, the printing in :mod:`derivations.emit`. Each block lists its inputs in
the order the generated code passes them; the emitter refuses a block whose
expressions use a symbol not in that list.
"""
from __future__ import annotations

import dataclasses
import functools
from fractions import Fraction

import mpmath
import sympy as sp
from sympy.codegen.cfunctions import Cbrt, log1p

from . import brake, control, junctions, paper, pipeline, ramp, smc
from .common import DerivationError, a, b, check_zero, f_max, f_min, x


@dataclasses.dataclass(frozen=True)
class Block:
    name: str
    doc: str
    inputs: tuple[sp.Symbol, ...]
    outputs: tuple[tuple[str, sp.Expr], ...]
    targets: tuple[str, ...] = ("py", "np", "c")  # languages that emit it


def to_log1p(expr: sp.Expr) -> sp.Expr:
    """Rewrite every ln(1 + X) as log1p(X): exact for the millimetre moves where X ~ 1e-12."""
    def is_l1(e):
        return isinstance(e, sp.log) and e.args[0].is_Add and sp.S.One in e.args[0].args

    return expr.replace(is_l1, lambda e: log1p(e.args[0] - 1))


def _q(fr: Fraction) -> sp.Rational:
    return sp.Rational(fr.numerator, fr.denominator)


def horner(coeffs, var) -> sp.Expr:
    """c0 + var*(c1 + var*(c2 + ...)), kept nested (SymPy does not distribute a symbol over a sum)."""
    expr = coeffs[-1]
    for c_ in reversed(coeffs[:-1]):
        expr = c_ + var * expr
    return expr


def _float(v: mpmath.mpf) -> sp.Float:
    return sp.Float(mpmath.nstr(v, 30, strip_zeros=False), 30)


@functools.lru_cache(maxsize=None)
def constants() -> dict[str, sp.Float]:
    k = ramp.airy_constants()
    return {"c1": _float(k["c1"]), "c2": _float(k["c2"])}


#: the series names as the audit prints them
HORNER_TEX = {"fm1": "$f-1$", "fp": "$f'$", "g": "$g$", "gpm1": "$g'-1$"}


def airy_series_block(edge: int = ramp.X_SWITCH, name: str = "airy_series") -> Block:
    """f-1, f', g, g'-1 of the Maclaurin pair as Horner polynomials in u = x^3 (all coefficients positive).

    The number of terms is the proven one for [0, edge] (ramp.maclaurin_terms); every variant is the
    same truncated series, checked against the derivation's polynomials.
    """
    res = pipeline.derive_all()["maclaurin"]
    K = ramp.maclaurin_terms(edge)
    fk, gk = ramp.maclaurin_coefficients(K)
    u = sp.Symbol("u", nonnegative=True)
    fm1 = u * horner([_q(fk[k]) for k in range(1, K)], u)
    fp = x**2 * horner([_q(3 * k * fk[k]) for k in range(1, K)], u)
    g = x * horner([_q(gk[k]) for k in range(K)], u)
    gpm1 = u * horner([_q((3 * k + 1) * gk[k]) for k in range(1, K)], u)
    for nm, expr in (("fm1", fm1), ("fp", fp), ("g", g), ("gpm1", gpm1)):
        full = sp.Poly(sp.expand(res[nm]), x)
        mine = sp.Poly(sp.expand(expr.subs(u, x**3)), x)
        # the short series is the full one cut at degree 3K: same coefficients below it
        check_zero(sum((c_ * x**m[0] for m, c_ in zip(full.monoms(), full.coeffs()) if m[0] <= 3 * K - 2), sp.S(0))
                   - sum((c_ * x**m[0] for m, c_ in zip(mine.monoms(), mine.coeffs())), sp.S(0)),
                   f"Horner form of the series {HORNER_TEX[nm]} ({K} terms)")
    return Block(name, f"Maclaurin pair, {K} terms, for 0 <= x <= {edge}", (x, u),
                 (("fm1", fm1), ("fp", fp), ("g", g), ("gpm1", gpm1)))


def airy_asymptotic_block() -> Block:
    """Scaled Ai, Ai', Bi, Bi' for x > X_SWITCH: Ai = exp(-xi) ai_s, Bi = exp(xi) bi_s."""
    res = pipeline.derive_all()["asymptotic"]
    zeta = res["zeta"]
    q = sp.Symbol("q", positive=True)  # x^(1/4)
    zs = sp.Symbol("zeta", positive=True)

    def hz(poly):
        cs = sp.Poly(poly, zeta).all_coeffs()[::-1]
        return horner(cs, zs)

    rpi = 1 / sp.sqrt(sp.pi)
    # agap = sqrt(x) Ai + Ai', bgap = sqrt(x) Bi - Bi' (scaled): the distance to the quasi-static slope
    outs = (("ai_s", hz(res["S_ai"]) * rpi / (2 * q)), ("aip_s", -q * hz(res["T_ai"]) * rpi / 2),
            ("bi_s", hz(res["S_bi"]) * rpi / q), ("bip_s", q * hz(res["T_bi"]) * rpi),
            ("agap_s", q * hz(res["G_ai"]) * rpi / 2), ("bgap_s", q * hz(res["G_bi"]) * rpi))
    return Block("airy_asymptotic", f"asymptotic expansions, {res['K']} terms, for x > {ramp.X_SWITCH}",
                 (q, zs), outs)


def airy_asymptotic_args_block() -> Block:
    q = sp.sqrt(sp.sqrt(x))
    xi_ = sp.Rational(2, 3) * x * sp.sqrt(x)
    return Block("airy_asymptotic_args", "x^(1/4), xi = 2/3 x^(3/2) and zeta = 1/xi", (x,),
                 (("q", q), ("xi", xi_), ("zeta", 1 / xi_)))


def exponent_gap_block() -> Block:
    x0_, x1_, h = sp.symbols("x_0 x_1 h", positive=True)
    return Block("exponent_gap", "xi(x1) - xi(x0) of the asymptotic forms from h = x1 - x0 (no cancellation)",
                 (x0_, x1_, h), (("dxi", pipeline.derive_all()["exponent_gap"]),))


def fg_from_airy_block() -> Block:
    """f = (Bi/sqrt3 + Ai)/(2 c1), g = (Bi/sqrt3 - Ai)/(2 c2), scaled by exp(-xi)."""
    k = constants()
    xi_, ai, aip, bi, bip, bgap = sp.symbols("xi ai_s aip_s bi_s bip_s bgap_s", real=True)
    E = sp.exp(-2 * xi_)
    s3 = sp.sqrt(3)
    F = (bi / s3 + E * ai) / (2 * k["c1"])
    Fp = (bip / s3 + E * aip) / (2 * k["c1"])
    G = (bi / s3 - E * ai) / (2 * k["c2"])
    Gp = (bip / s3 - E * aip) / (2 * k["c2"])
    # rgap = sqrt(x) - f'/f = (sqrt(x) f - f')/f with sqrt(x) Bi - Bi' from the gap series: no cancellation
    # in the quasi-static limit f'/f -> sqrt(x) (the Ai part, sqrt(x) Ai - Ai' ~ 2 sqrt(x) Ai, is benign)
    q = sp.Symbol("q", positive=True)
    sqx = q * q
    check_zero(((sqx * F - Fp) - (bgap / s3 + E * (sqx * ai - aip)) / (2 * k["c1"])).subs(bgap, sqx * bi - bip),
               r"the gap $\sqrt{x}f-f'$ from the gap of $\mathrm{Bi}$")
    rgap = (bgap / s3 + E * (sqx * ai - aip)) / (2 * k["c1"]) / F
    return Block("fg_from_airy", "scaled Maclaurin pair and sqrt(x) - f'/f from scaled Ai, Bi (x > X_SWITCH)",
                 (q, xi_, ai, aip, bi, bip, bgap),
                 (("fm1", F - 1), ("fp", Fp), ("g", G), ("gpm1", Gp - 1), ("rgap", rgap), ("W", E)))


def series_gap_block() -> Block:
    """sqrt(x) - f'/f in the series range (at most 1.6 digits lost at x = X_SWITCH)."""
    fm1, fp = sp.symbols("fm1 fp", real=True)
    return Block("series_gap", "sqrt(x) - f'/f for x <= X_SWITCH", (x, fm1, fp), (("rgap", sp.sqrt(x) - fp / (1 + fm1)),))


def ai_gap_block() -> Block:
    """sqrt(x) Ai + Ai' in the anchor range (Ai' ~ -sqrt(x) Ai; at most 1.6 digits lost at x = X_SWITCH)."""
    ai, aip = sp.symbols("ai aip", real=True)
    return Block("ai_gap", "sqrt(x) Ai + Ai' for x <= X_SWITCH", (x, ai, aip), (("agap", sp.sqrt(x) * ai + aip),))


def bi_from_series_block() -> Block:
    k = constants()
    fm1, fp, g, gpm1 = sp.symbols("fm1 fp g gpm1", real=True)
    s3 = sp.sqrt(3)
    return Block("bi_from_series", "Bi = sqrt3 (c1 f + c2 g) (x <= X_SWITCH; positive terms)", (fm1, fp, g, gpm1),
                 (("bi", s3 * (k["c1"] * (1 + fm1) + k["c2"] * g)), ("bip", s3 * (k["c1"] * fp + k["c2"] * (1 + gpm1)))))


def bi_gap_block() -> Block:
    """sqrt(x) Bi - Bi' in the series range (Bi' ~ sqrt(x) Bi; at most 1.6 digits lost at x = X_SWITCH)."""
    bi, bip = sp.symbols("bi bip", real=True)
    return Block("bi_gap", "sqrt(x) Bi - Bi' for x <= X_SWITCH", (x, bi, bip), (("bgap", sp.sqrt(x) * bi - bip),))


def ramp_state_block() -> Block:
    """A rising ramp entered at Airy argument x0 with velocity beta0 V_s, evaluated at x >= x0 (replanning).

    Y = A Ai + B Bi with the constants of ramp.ramp_general_start; in scaled values (Ai = e^-L ai,
    Bi = e^L bi, dL = L(x) - L(x0) >= 0) Y(x) = pi e^dL [e^-2dL A' ai(x) + B' bi(x)], A' = bi'0 - beta0 bi0,
    B' = beta0 ai0 - ai'0 > 0. Outputs ln Y (depth gain (a/b) ln Y), rho = Y'/Y (velocity V_s rho) and
    the gap sqrt(x) - rho without cancellation. Checked against A Ai + B Bi by substitution.
    """
    V_s = sp.Symbol("V_s", positive=True)
    beta0, dL = sp.symbols("beta0 dL", real=True)
    ai0, aip0, bi0, bip0, ai1, aip1, bi1, bip1, bgap1 = sp.symbols("ai0 aip0 bi0 bip0 ai1 aip1 bi1 bip1 bgap1",
                                                                    real=True)
    E = sp.exp(-2 * dL)
    Ap = bip0 - beta0 * bi0
    Bp = beta0 * ai0 - aip0
    den = E * Ap * ai1 + Bp * bi1
    num = E * Ap * aip1 + Bp * bip1
    lnY = sp.log(sp.pi) + dL + sp.log(den)
    rho = num / den
    rgap = (E * Ap * (sp.sqrt(x) * ai1 - aip1) + Bp * bgap1) / den
    # substitution check: unscaled Y = A Ai(x) + B Bi(x) with A, B from ramp_general_start
    gen = pipeline.derive_all()["ramp_general"]
    L0, L1 = sp.symbols("L0 L1", real=True)
    Ai0, Aip0, Bi0, Bip0 = sp.symbols("Ai0 Aip0 Bi0 Bip0", real=True)
    unscaled = {Ai0: sp.exp(-L0) * ai0, Aip0: sp.exp(-L0) * aip0, Bi0: sp.exp(L0) * bi0, Bip0: sp.exp(L0) * bip0}
    b0 = sp.Symbol("beta0", real=True)
    A = gen["A"].subs(b0, beta0).subs(unscaled)
    B = gen["B"].subs(b0, beta0).subs(unscaled)
    Y = A * sp.exp(-L1) * ai1 + B * sp.exp(L1) * bi1
    Yp = A * sp.exp(-L1) * aip1 + B * sp.exp(L1) * bip1
    check_zero(sp.simplify(sp.exp(lnY).subs(dL, L1 - L0) - Y), r"ramp from a state: $Y$ in scaled form")
    check_zero(sp.simplify(rho.subs(dL, L1 - L0) - Yp / Y), r"ramp from a state: $Y'/Y$ in scaled form")
    check_zero(sp.simplify((rgap - (sp.sqrt(x) - rho)).subs(bgap1, sp.sqrt(x) * bi1 - bip1)),
               r"ramp from a state: the gap $\sqrt{x}-Y'/Y$")
    del V_s
    return Block("ramp_state", "a rising ramp from any state (replanning): ln Y, Y'/Y and sqrt(x) - Y'/Y",
                 (beta0, dL, ai0, aip0, bi0, bip0, x, ai1, aip1, bi1, bip1, bgap1),
                 (("lnY", lnY), ("rho", rho), ("rgap", rgap)))


def series_state_block() -> Block:
    ss = pipeline.derive_all()["series_state"]
    return Block("series_state", "ln Y, Y'/Y and sqrt(x) - Y'/Y of a positive Taylor series Y = 1 + ym1, Y' = yp",
                 (x, ss["ym1"], ss["yp"]), (("lnY", ss["lnY"]), ("rho", ss["rho"]), ("rgap", ss["rgap"])))


def taylor_step_block() -> Block:
    rec = pipeline.derive_all()["recurrence"]
    n, cn, cnm1 = sp.symbols("n c_n c_nm1")
    x0 = ramp.x0
    return Block("taylor_step", "(n+2)(n+1) c_{n+2} = x0 c_n + c_{n-1}", (n, x0, cn, cnm1), (("c_next", rec),))


def cube_root_scales(rate) -> tuple[sp.Expr, sp.Expr]:
    """ramp.airy_scales printed as one cube root, cbrt(a^2/(b c)), and a/(b T_s) (SymPy would distribute the
    root into a^(2/3) b^(-1/3) c^(-1/3): two pow calls). Checked equal."""
    T_true, V_true = ramp.airy_scales(rate)
    T_s = Cbrt(a**2 / (b * rate))
    V_s = a / (b * T_s)
    real = {T_s: (a**2 / (b * rate)) ** sp.Rational(1, 3)}
    check_zero(T_s.subs(real) - T_true, "ramp time scale as one cube root")
    check_zero(V_s.subs(real) - V_true, "ramp velocity scale a/(b T_s)")
    return T_s, V_s


def ramp_scales_block() -> Block:
    c = sp.Symbol("c", positive=True)
    T_s, V_s = cube_root_scales(c)
    return Block("ramp_scales", "time and velocity scales of a ramp of rate c", (a, b, c),
                 (("T_s", T_s), ("V_s", V_s)))


def ramp_rest_block() -> Block:
    """Depth gain, velocity, acceleration and the gap to terminal velocity of a ramp from rest (segment 1).

    a w' = F - b w^2 = (a^2/(b T_s^2)) (x - rho^2), rho = f'/f: written as (sqrt(x) - rho)(sqrt(x) + rho)
    with the gap sqrt(x) - rho from the kernel, so the quasi-static limit of a long ramp does not cancel.
    """
    c = sp.Symbol("c", positive=True)
    T_s, V_s = sp.symbols("T_s V_s", positive=True)
    L, fm1, fp, rgap = sp.symbols("L fm1 fp rgap", real=True)
    rho = fp / (1 + fm1)
    w = V_s * rho
    F = c * T_s * x
    wdot = a / (b * T_s**2) * rgap * (sp.sqrt(x) + rho)
    T_true, V_true = ramp.airy_scales(c)
    check_zero(((F - b * w**2) / a - wdot).subs(rgap, sp.sqrt(x) - rho).subs({T_s: T_true, V_s: V_true}),
               "ramp acceleration in gap form")
    check_zero((sp.sqrt(F / b) - w - V_s * rgap).subs(rgap, sp.sqrt(x) - rho).subs({T_s: T_true, V_s: V_true}),
               r"ramp velocity gap to $\sqrt{F/b}$")
    return Block("ramp_rest", "segment 1 state in terms of f (eqs. 15-17)", (a, b, T_s, V_s, x, L, fm1, fp, rgap),
                 (("dz", a / b * (L + sp.log(1 + fm1))), ("w", w), ("wdot", wdot), ("w_gap", V_s * rgap)))


def ramp_through_block() -> Block:
    T_s, V_s = sp.symbols("T_s V_s", positive=True)
    w_in = sp.Symbol("w_in", nonnegative=True)
    L, fm1, fp, g, gpm1 = sp.symbols("L fm1 fp g gpm1", real=True)
    beta = w_in / V_s
    M = 1 + gpm1 + beta * g
    return Block("ramp_through", "segment 4 end state from its entry velocity (eqs. 55-59)",
                 (a, b, V_s, w_in, L, fm1, fp, g, gpm1),
                 (("dz", a / b * (L + sp.log(1 + (gpm1 + beta * g)))), ("w_out", V_s * (fp + beta * (1 + fm1)) / M)))


def ramp_down_coeffs_block() -> Block:
    """P = Bi'(X) + beta3 Bi(X), Q = Ai'(X) + beta3 Ai(X) (scaled): Y = pi (P Ai(x) - Q Bi(x)), Y(X) = 1."""
    V_s, w3 = sp.symbols("V_s w3", positive=True)
    ai, aip, bi, bip = sp.symbols("ai aip bi bip", real=True)
    beta = w3 / V_s
    return Block("ramp_down_coeffs", "segment 4 sampled from its t3 end (the stable direction)",
                 (V_s, w3, ai, aip, bi, bip), (("P", bip + beta * bi), ("Q", aip + beta * ai)))


def ramp_down_state_block() -> Block:
    """ln Y(x), velocity and acceleration inside segment 4; dL = L(X) - L(x) >= 0 carries the scaling.

    Y = pi (P Ai - E Q Bi), r = Y'/Y, w = -V_s r; a w' = (a^2/(b T_s^2)) (sqrt(x) - r)(sqrt(x) + r) with
    sqrt(x) Y + Y' = pi (P agap - E Q (sqrt(x) Bi + Bi')), agap = sqrt(x) Ai + Ai' from the kernel.
    """
    c = sp.Symbol("c", positive=True)
    T_s, V_s = sp.symbols("T_s V_s", positive=True)
    P, Q, dL = sp.symbols("P Q dL", real=True)
    ai, aip, bi, bip, agap = sp.symbols("ai aip bi bip agap", real=True)
    E = sp.exp(-2 * dL)
    Yn = P * ai - E * Q * bi
    Ydn = P * aip - E * Q * bip
    r = Ydn / Yn
    w = -V_s * r
    F = c * T_s * x
    plus = (P * agap - E * Q * (sp.sqrt(x) * bi + bip)) / Yn  # sqrt(x) + r
    wdot = a / (b * T_s**2) * (sp.sqrt(x) - r) * plus
    T_true, V_true = ramp.airy_scales(c)
    check_zero(((F - b * w**2) / a - wdot).subs(agap, sp.sqrt(x) * ai + aip).subs({T_s: T_true, V_s: V_true}),
               "falling ramp acceleration in gap form")
    return Block("ramp_down_state", "segment 4 state at Airy argument x (force c T_s x)",
                 (a, b, T_s, V_s, x, P, Q, dL, ai, aip, bi, bip, agap),
                 (("dz", a / b * (sp.log(sp.pi) + dL + sp.log(Yn))), ("w", w), ("wdot", wdot)))


def hold_trig_blocks() -> tuple[Block, Block]:
    """ln(cosh u + theta sinh u) and tanh u from one exponential: expm1(u) for u <= 1, exp(-2u) beyond."""
    lc = pipeline.derive_all()["lcr"]
    u, th, e = lc["u"], lc["theta"], lc["e"]
    em1 = sp.Symbol("em1")  # expm1(u), computed by the caller
    small = Block("hold_trig_small", "ln(cosh u + theta sinh u) and tanh u for u <= 1, from em1 = expm1(u)", (th, em1),
                  (("lcr", log1p(lc["small_arg"].subs(e, em1))), ("T", lc["tanh_small"].subs(e, em1))))
    large = Block("hold_trig_large", "ln(cosh u + theta sinh u) and tanh u for u > 1", (u, th),
                  (("lcr", lc["large"]), ("T", lc["tanh_large"])))
    return small, large


def hold_state_block() -> Block:
    """Segment 2+3 state; a w' = F (1 - th^2) sech^2(u) / (1 + th tanh u)^2 with 1 - th = w_gap/V (no cancellation)."""
    F = sp.Symbol("F", positive=True)
    w_in, s_, lcr, w_gap = sp.symbols("w_in s lcr w_gap", nonnegative=True)
    V, k = sp.sqrt(F / b), sp.sqrt(b * F) / a
    th = w_in / V
    u = k * s_
    T = sp.tanh(u)
    w = V * (th + T) / (1 + th * T)
    e2 = sp.exp(-2 * u)
    sech2 = 4 * e2 / (1 + e2) ** 2
    wdot = F / a * (w_gap / V) * (1 + th) * sech2 / (1 + th * T) ** 2
    check_zero(((F - b * w**2) / a - wdot).subs(w_gap, V - w_in).rewrite(sp.exp), "hold acceleration in gap form")
    return Block("hold_state", "segment 2+3 state s seconds after its start (eqs. 20-22)",
                 (a, b, F, w_in, s_, lcr, w_gap), (("dz", a / b * lcr), ("w", w), ("wdot", wdot)))


def hold_args_block() -> Block:
    F = sp.Symbol("F", positive=True)
    w_in, s_ = sp.symbols("w_in s", nonnegative=True)
    return Block("hold_args", "u = k s and theta = w_in/V of the hold", (a, b, F, w_in, s_),
                 (("u", sp.sqrt(b * F) / a * s_), ("theta", w_in / sp.sqrt(F / b))))


def brake_blocks() -> tuple[Block, Block]:
    res = pipeline.derive_all()
    br, sol = res["brake"], res["brake_solution"]
    from .brake import r, w4
    stop = Block("brake_stop", "stopping time and distance from w4 (eqs. 60, 67-69)", (a, b, f_min, w4),
                 (("T", br["T"]), ("D", a / (2 * b) * sp.log(1 + (w4 / br["Vt"]) ** 2))))
    state = Block("brake_state", "segment 5 state r = t5 - t seconds before arrival (eqs. 35-37)", (a, b, f_min, r),
                  (("dz_to_go", sol["dz_to_go"]), ("w", sol["w"]), ("wdot", sol["wdot"])))
    return stop, state


def move_constants_block() -> Block:
    """Airy scales of both ramps (one cube root each), the hold's V and k (k = b V/a, one square root) and
    the brake's V_t and k_t, checked against their definitions."""
    J = junctions
    cv = J.constant_values()
    T_u, V_u = cube_root_scales(J.c_up)
    T_d, V_d = cube_root_scales(J.c_down)
    V_h = sp.sqrt(f_max / b)
    V_t, k_t = brake.brake_constants()
    k_t_form = b * V_t / a
    k_h = b * V_h / a
    check_zero(k_h - cv[J.k_h], "hold rate k = b V/a")
    check_zero(k_t_form - k_t, "brake rate k_t = b V_t/a")
    check_zero(V_h - cv[J.V_h], "hold velocity V")
    outs = (("T_u", T_u), ("V_u", V_u), ("T_d", T_d), ("V_d", V_d), ("V_h", V_h), ("k_h", k_h), ("V_t", cv[J.V_t]),
            ("k_t", k_t_form))
    return Block("move_constants", "vehicle-only constants of a move, computed once per plan",
                 (a, b, f_max, f_min, J.c_up, J.c_down), outs)


def brake_time_block() -> Block:
    """The brake's length atan(w4/V_t)/k_t (eqs. 67-69) from the move constants."""
    br = pipeline.derive_all()["brake"]
    from .brake import w4

    V_t, k_t = sp.symbols("V_t k_t", positive=True)
    T = sp.atan(w4 / V_t) / k_t
    check_zero(T.subs({V_t: br["Vt"], k_t: br["kt"]}) - br["T"], "brake time from V_t and k_t")
    return Block("brake_time", "the brake's length from its entry speed w4 (eqs. 67-69)", (V_t, k_t, w4), (("T", T),))


def hold_residual_block() -> Block:
    hj = pipeline.derive_all()["hold_junction"]
    J = junctions
    ins = (a, b, f_max, J.V_h, J.V_d, J.V_t, J.dz_up_s, hj["theta1"], J.T_h, J.lcr_h, J.L_d, J.W_d, J.F_d, J.Fp_d,
           J.G_d, J.Gpm1_d, J.D)
    outs = tuple((k, hj[k]) for k in ("R", "dR", "w3", "w4", "dz_hold", "dz_down", "dz_brake"))
    return Block("hold_residual", "hold regime residual R(tau), dR/dtau and the plan at tau (junction)", ins, outs)


def hold_guess_block() -> Block:
    J = junctions
    th = pipeline.derive_all()["hold_junction"]["theta1"]
    ins = (a, b, J.V_h, J.V_d, J.V_t, J.dz_up_s, th, J.L_d, J.F_d, J.Fp_d, J.G_d, J.Gpm1_d, J.D)
    return Block("hold_guess", "first guess of the hold time: the zero of the residual's asymptote", ins,
                 (("tau0", pipeline.derive_all()["hold_guess"]),))


def hold_bracket_block() -> Block:
    J = junctions
    return Block("hold_bracket", "a hold time at which the residual is >= 0 for any entry speed",
                 (a, b, J.V_h, J.dz_up_s, J.D), (("tau_hi", pipeline.derive_all()["hold_bracket"]),))


def hold_args_k_block() -> Block:
    """u = k s and theta = w/V from the move constants k_h, V_h (hold_args without its square roots)."""
    F = sp.Symbol("F", positive=True)
    w_in, s_ = sp.symbols("w_in s", nonnegative=True)
    J = junctions
    u, theta = J.k_h * s_, w_in / J.V_h
    cv = J.constant_values()
    check_zero((u - sp.sqrt(b * F) / a * s_).subs(cv).subs(F, f_max), "hold u = k s with the move constant k_h")
    check_zero((theta - w_in / sp.sqrt(F / b)).subs(cv).subs(F, f_max), "hold theta = w/V with the move constant V_h")
    return Block("hold_args_k", "u = k s and theta = w_in/V of the hold from the move constants", (J.k_h, J.V_h, w_in, s_),
                 (("u", u), ("theta", theta)))


def peak_blocks() -> tuple[Block, Block]:
    pk = pipeline.derive_all()["peak_junction"]
    J = junctions
    lengths = Block("peak_lengths", "Airy lengths of the two ramps for a peak force P", (J.c_up, J.c_down, J.T_u, J.T_d, J.P),
                    (("X_u", pk["X_u"]), ("X_d", pk["X_d"])))
    ins = (a, b, J.V_u, J.V_d, J.V_t, J.P, J.X_u, J.X_d, J.L_u, J.Fm1_u, J.Fp_u, J.L_d, J.W_d, J.F_d, J.Fp_d, J.G_d,
           J.Gpm1_d)
    outs = (("dist", pk["dist"]), ("ddist", pk["ddist"]), ("w_P", pk["w_P"]), ("w4", pk["w4"]),
            ("dz_up", pk["dz_up"]), ("dz_down", pk["dz_down"]), ("dz_brake", pk["dz_brake"]))
    return lengths, Block("peak_distance", "peak regime distance Dist(P) and dDist/dP (junction)", ins, outs)


def smc_block() -> Block:
    law = pipeline.derive_all()["smc"]
    S = smc
    lam = sp.Symbol("lam", positive=True)
    f = law["f"].subs(S.lam, lam)
    ins = (S.a_hat, S.b_hat, lam, S.phi, S.D, S.eta, S.a_max, S.Delta_a, S.Delta_b, S.z, S.w, S.z_d, S.w_d, S.wdot_d)
    return Block("smc_force", "sliding mode control force, eqs. (71)-(73)", ins,
                 (("f", f), ("s", law["s"].subs(S.lam, lam))))


def control_blocks() -> tuple[Block, ...]:
    """The online controller's laws (derivations/control.py): the brake that stops at the target, the hold, and
    one step of the disturbance observer."""
    res = pipeline.derive_all()
    C = control
    stop = Block("stop_force", "the constant decelerating force that stops from w_0 in D, drag included",
                 (a, b, C.w0, C.D_s), (("F", res["control_stop"]),))
    lam = sp.Symbol("lam", positive=True)  # lambda is a Python keyword
    hold = Block("hold_thrust", "thrust holding the target: critically damped error of rate lambda",
                 (a, b, lam, C.z, C.w, C.z_t, C.f_b, C.d_hat), (("f_t", res["control_hold"].subs(C.lam, lam)),))
    obs = res["control_observer"]
    observe = Block("observer_step", "the lumped force of one step and its low-pass (the disturbance estimate)",
                    (a, b, C.dt, C.tau, C.w_prev, C.w, C.fb_prev, C.f_b, C.ft_prev, C.d_prev),
                    (("d", obs["d"]), ("d_hat", obs["d_hat"])))
    fit = res["control_fit"]
    d = sp.Symbol("d", real=True)
    update = Block("fit_update", "one step's regressors into the model fit's forgotten moments (West's update)",
                   (b, f_max, C.dt, C.T_fit, C.w_prev, C.w, C.fb_prev, C.f_b, C.ft_prev, d, C.W_prev,
                    *C.m_prev.values()),
                   (("W", fit["W"]), *((k, fit[k]) for k in C.MOMENTS)))
    solve = Block("fit_solve", "the model fit (ridge solve): p, q, the current, the residual, P's first row",
                  (*C.m_new.values(), C.r_a, C.r_b, C.p_0, C.q_0),
                  (("p", fit["p"]), ("q", fit["q"]), ("c_fit", fit["c_fit"]), ("rss", fit["rss"]), ("P11", fit["P11"]),
                   ("P12", fit["P12"])))
    model = res["control_fit_model"]
    fitted = Block("fit_model", "the model of the fit's errors: mass plus added mass (kg) and quadratic damping (kg/m)",
                   (a, b, C.alpha, C.beta), (("a_fit", model["a_fit"]), ("b_fit", model["b_fit"])))
    errors = Block("fit_errors", "the fit's errors (p, q) of a model k_a a, k_b b",
                   (C.k_a, C.k_b), (("p", model["p"]), ("q", model["q"])))
    rate = res["control_hold_rate"]
    hold_rate = Block("hold_rate_bounds", "the hold's rates at which its error term, its speed term, asks for F_h",
                      (a, C.F_h, C.e_abs, C.w_abs), (("lam_e", rate["lam_e"]), ("lam_w", rate["lam_w"])))
    fade = res["control_fade"]
    engine = Block("engine_fade", "the share of the engine's fading push that does its work over the stop",
                   (C.r_fade,), (("g_short", fade["g_short"]), ("g_long", fade["g_long"])))
    reach = Block("engine_reach", "the largest force against the move the engine can reach and be back from in t_r",
                  (C.c_out, C.c_back, C.t_reach), (("peak", res["control_reach"]["peak"]),))
    slow = Block("brake_speed",
                 "the speed squared a distance x on under the constant decelerating force F (< 0: a push)",
                 (a, b, C.w0, C.F_s, C.x_s), (("u", res["control_slow"]),))
    swell = Block("swell_bound", "a swell's worst added distance over a brake of phase x = omega T, against a "
                  "constant force of its amplitude", (C.x_swell,), (("rho", res["control_swell"]["rho"]),))
    shortest = Block("brake_time_lo", "the least time a brake on the constant force F (the drag's besides) takes to "
                     "stop from w0", (a, b, C.w0, C.F_s), (("T_lo", res["control_brake_time"]),))
    return stop, hold, observe, update, solve, fitted, errors, hold_rate, engine, reach, slow, swell, shortest


def paper_block() -> Block:
    rec = pipeline.derive_all()["paper"]
    ins = (a, b, f_max, f_min, paper.c_up, paper.c_down, paper.D)
    keys = ("t1", "t2", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4", "C1", "C2", "C3", "beta")
    return Block("paper_recipe", "the paper's recipe, eqs. (40)-(69), distances from z0", ins,
                 tuple((k, rec[k]) for k in keys))


def paper_segment_blocks() -> list[Block]:
    """The paper's desired trajectory per segment (its own approximate formulas), for method='paper'."""
    docs = {"seg1": "eqs. (15)-(17), four-term series", "seg2": "eqs. (20)-(22), sign of (20) corrected",
            "seg3": "eq. (26), the line", "seg4": "eqs. (30)-(32), four-term k series, n0 = 1",
            "seg5": "eqs. (35)-(37), C5 = -t5, C6 = z5"}
    out = []
    for name, (ins, (zz, ww, wd)) in paper.paper_segments().items():
        out.append(Block(f"paper_{name}", f"the paper's segment {name[-1]}: {docs[name]}", ins,
                         (("z", zz), ("w", ww), ("wdot", wd))))
    return out


@functools.lru_cache(maxsize=None)
def blocks() -> dict[str, Block]:
    out = [airy_series_block(), airy_series_block(ramp.X_SHORT, "airy_series_short"), airy_asymptotic_args_block(), airy_asymptotic_block(), fg_from_airy_block(),
           bi_from_series_block(), series_gap_block(), ai_gap_block(), bi_gap_block(), ramp_state_block(),
           taylor_step_block(), series_state_block(), ramp_scales_block(), ramp_rest_block(),
           ramp_through_block(), ramp_down_coeffs_block(), ramp_down_state_block(), *hold_trig_blocks(),
           hold_args_block(), hold_args_k_block(), hold_state_block(), *brake_blocks(), brake_time_block(), move_constants_block(),
           hold_residual_block(), hold_guess_block(), hold_bracket_block(), exponent_gap_block(), *peak_blocks(),
           smc_block(), *control_blocks(), paper_block(), *paper_segment_blocks()]
    for blk in out:
        allowed = set(blk.inputs)
        for name, expr in blk.outputs:
            extra = expr.free_symbols - allowed
            if extra:
                raise DerivationError(f"block {blk.name}: output {name} uses undeclared {sorted(map(str, extra))}")
        used = set().union(*(e.free_symbols for _, e in blk.outputs))
        if allowed - used:
            raise DerivationError(f"block {blk.name}: inputs {sorted(map(str, allowed - used))} are not used")
    return {blk.name: blk for blk in out}


@functools.lru_cache(maxsize=None)
def tables() -> dict:
    """Numerical constants the templates need (all from the derivations)."""
    res = pipeline.derive_all()
    k = constants()
    anchors = res["anchors"]
    return {
        "X_SWITCH": float(ramp.X_SWITCH),
        "X_SHORT": float(ramp.X_SHORT),
        "ANCHOR_STEP": float(ramp.ANCHOR_STEP),
        "ANCHOR_TERMS": res["anchor_terms"],
        "X_STATE": float(ramp.X_STATE),
        "Q_STATE": float(ramp.Q_STATE),
        "STATE_TERMS": res["state_terms"],
        "ANCHOR_X": [float(xj) for xj, _, _ in anchors],
        "ANCHOR_AI": [float(ai) for _, ai, _ in anchors],
        "ANCHOR_AIP": [float(aip) for _, _, aip in anchors],
        "AIRY_C1": float(k["c1"]),
        "AIRY_C2": float(k["c2"]),
        "PAPER_EPS": float(paper.EPS),
    }

