"""The paper's sliding mode tracking controller (Sec. 5, eqs. 71-73) and the checks of its gains."""


def valid_gains(g: Gains) -> bool:
    return (math.isfinite(g.lam) and g.lam > 0.0 and math.isfinite(g.phi) and g.phi > 0.0 and math.isfinite(g.D)
            and g.D >= 0.0 and math.isfinite(g.eta) and g.eta >= 0.0)


def smc(v: Vehicle, g: Gains, desired: State, z: float, w: float) -> tuple[float, float]:
    """Control force (N) and sliding variable s (m/s), eqs. (71)-(73), with a_hat = a_max = a, b_hat = b
    and Delta_a = Delta_b = 0 (the paper's choice)."""
    f, s = B.smc_force(v.a, v.b, g.lam, g.phi, g.D, g.eta, v.a, 0.0, 0.0, z, w, desired.z, desired.w, desired.w_dot)
    return f, s


def smc_checked(v: Vehicle, g: Gains, desired: State, z: float, w: float) -> tuple[int, float, float]:
    """smc() after checking every input: (0, f, s), or (code, NaN, NaN)."""
    code = validate_vehicle(v)
    if code != 0:
        return code, math.nan, math.nan
    if not valid_gains(g):
        return E.GAINS, math.nan, math.nan
    if not (math.isfinite(z) and math.isfinite(w) and math.isfinite(desired.z) and math.isfinite(desired.w)
            and math.isfinite(desired.w_dot)):
        return E.SMC_STATE, math.nan, math.nan
    f, s = smc(v, g, desired, z, w)
    if not (math.isfinite(f) and math.isfinite(s)):  # finite inputs so large that the law overflows
        return E.SMC_STATE, math.nan, math.nan
    return 0, f, s
