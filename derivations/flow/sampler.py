"""Sampling a plan: the state (z, w, w_dot) and forces at any time, from the segment that holds it.

A plan handed in from outside (C firmware, a file) is checked first, so that whatever it holds
cannot drive a kernel outside its range. ``prepare`` does the per-plan kernel work once, for
sampling many times.
"""


class Prep(Struct):
    """What sampling a plan needs besides t: the Airy scales of both ramps, the hold's entry gap
    V - w1, and the falling ramp's coefficients P, Q (scaled by exp(LX)) from its t3 end."""
    T_u: float
    V_u: float
    T_d: float
    V_d: float
    w_gap: float
    P: float
    Q: float
    LX: float


def rest(z: float) -> State:
    return State(z, 0.0, 0.0, 0.0, 0.0)


def valid_plan(v: Vehicle, p: Trajectory) -> int:
    """0 if p is a plan this vehicle can have made, else the code saying what is wrong."""
    code = validate(v, p.z0, p.z5)
    if code != 0:
        return code
    if p.regime == Regime.NONE:
        if p.direction == 0 and p.z5 == p.z0:
            return 0
        return E.TRAJECTORY
    s = float(p.direction)
    if not ((p.regime == Regime.HOLD or p.regime == Regime.PEAK) and (p.direction == 1 or p.direction == -1)):
        return E.TRAJECTORY
    if not (0.0 <= p.t1 and p.t1 <= p.t3 and p.t3 <= p.t4 and p.t4 <= p.t5 and math.isfinite(p.t5)):
        return E.TRAJECTORY
    if not (p.peak_force >= 0.0 and p.peak_force <= v.f_max and (p.regime == Regime.PEAK or p.peak_force > 0.0)):
        return E.TRAJECTORY
    vmax = RANGE_SPEED_HI * math.sqrt(v.f_max / v.b)
    if not (s * p.w1 >= 0.0 and s * p.w1 <= vmax and s * p.w3 >= 0.0 and s * p.w3 <= vmax):
        return E.TRAJECTORY
    if not (s * p.w4 >= 0.0 and s * p.w4 <= vmax):
        return E.TRAJECTORY
    if not (in_depth_range(p.z1) and in_depth_range(p.z3) and in_depth_range(p.z4)):
        return E.TRAJECTORY
    return 0


def in_depth_range(z: float) -> bool:
    return z >= RANGE_DEPTH_LO and z <= RANGE_DEPTH_HI


def prepare(v: Vehicle, p: Trajectory) -> Prep:
    """The per-plan part of sampling (kernel evaluations at the ramps' lengths)."""
    T_u, V_u = B.ramp_scales(v.a, v.b, v.c_up)
    T_d, V_d = B.ramp_scales(v.a, v.b, v.c_down)
    w_gap = 0.0
    if p.t3 > p.t1:
        X_u = p.peak_force / (v.c_up * T_u)
        f = airy_fg(X_u)
        _, _, _, w_gap = B.ramp_rest(v.a, v.b, T_u, V_u, X_u, f.L, f.fm1, f.fp, f.rgap)
    X = p.peak_force / (v.c_down * T_d)
    aX = airy_ai(X)
    bX = airy_bi(X)
    P, Q = B.ramp_down_coeffs(V_d, abs(p.w3), aX.ai, aX.aip, bX.bi, bX.bip)
    return Prep(T_u, V_u, T_d, V_d, w_gap, P, Q, aX.L)


def sample_at(v: Vehicle, p: Trajectory, k: Prep, t: float, from_rest: bool) -> State:
    """The state at time t of a checked plan; at rest at z0 before 0 (from_rest) and at z5 after t5."""
    s = float(p.direction)
    if p.regime == Regime.NONE or (from_rest and t <= 0.0):
        return rest(p.z0)
    if t >= p.t5:
        return rest(p.z5)
    if t < p.t1:  # segment 1, the ramp up from rest (eqs. 15-17)
        x = t / k.T_u
        f = airy_fg(x)
        dz, w, wdot, _ = B.ramp_rest(v.a, v.b, k.T_u, k.V_u, x, f.L, f.fm1, f.fp, f.rgap)
        return State(p.z0 + s * dz, s * w, s * wdot, s * v.c_up * t, 0.0)
    if t < p.t3:  # segments 2 and 3, the hold (eqs. 20-22)
        w1 = abs(p.w1)
        u, theta = B.hold_args(v.a, v.b, p.peak_force, w1, t - p.t1)
        lcr, _ = hold_trig(u, theta)
        dz, w, wdot = B.hold_state(v.a, v.b, p.peak_force, w1, t - p.t1, lcr, k.w_gap)
        return State(p.z1 + s * dz, s * w, s * wdot, s * p.peak_force, 0.0)
    if t < p.t4:  # segment 4, the ramp down, in reversed time from t4 (eqs. 30-32)
        x = (p.t4 - t) / k.T_d
        ax = airy_ai(x)
        bx = airy_bi(x)
        dz, w, wdot = B.ramp_down_state(v.a, v.b, k.T_d, k.V_d, x, k.P, k.Q, k.LX - ax.L, ax.ai, ax.aip, bx.bi, bx.bip,
                                        ax.agap)
        return State(p.z3 + s * dz, s * w, s * wdot, s * v.c_down * (p.t4 - t), 0.0)
    dz, w, wdot = B.brake_state(v.a, v.b, v.f_min, p.t5 - t)  # segment 5, from the arrival end (eqs. 35-37)
    return State(p.z5 - s * dz, s * w, s * wdot, 0.0, s * v.f_min)


def sample_prepared(v: Vehicle, p: Trajectory, k: Prep, t: float) -> tuple[int, State]:
    """sample() of a plan already checked and prepared; a non-finite time is an error."""
    if not math.isfinite(t):
        return E.TIME, State(math.nan, math.nan, math.nan, math.nan, math.nan)
    return 0, sample_at(v, p, k, t, True)


def sample(v: Vehicle, p: Trajectory, t: float) -> tuple[int, State]:
    """The state of a plan at time t (s): at rest at z0 before 0 and at z5 after t5."""
    code = valid_plan(v, p)
    if code != 0:
        return code, State(math.nan, math.nan, math.nan, math.nan, math.nan)
    k = prepare(v, p)
    return sample_prepared(v, p, k, t)


def valid_start(v: Vehicle, start: State, s: float) -> bool:
    """A start state a plan can begin from: finite, moving toward the target (frame s) or at rest,
    no faster than the tested range, with a buoyancy force between 0 and f_max toward it."""
    w = s * start.w
    F = s * start.f_buoyancy
    vmax = RANGE_SPEED_HI * math.sqrt(v.f_max / v.b)
    return math.isfinite(start.z) and w >= 0.0 and w <= vmax and F >= 0.0 and F <= v.f_max


def sample_from(v: Vehicle, start: State, p: Trajectory, t: float) -> tuple[int, State]:
    """sample() of a plan made by plan_from from the state ``start``: its first ramp and hold differ;
    before 0 it is at the start state."""
    nan_state = State(math.nan, math.nan, math.nan, math.nan, math.nan)
    if not math.isfinite(t):
        return E.TIME, nan_state
    code = valid_plan(v, p)
    if code != 0:
        return code, nan_state
    if p.regime == Regime.NONE:
        return 0, rest(p.z0)
    s = float(p.direction)
    if not valid_start(v, start, s):
        return E.STATE, nan_state
    tt = max(t, 0.0)
    if tt >= p.t3:  # the ramp down, brake and rest depend on w3 only
        k = prepare(v, p)
        return 0, sample_at(v, p, k, tt, False)
    c = move_consts(v)
    F0 = s * start.f_buoyancy
    st = start_of(v, c, F0, s * start.w)
    if tt < p.t1:
        F = F0 + v.c_up * tt
        x1, lnY, rho, rgap = ramp_from(v, c, st, F)
        dz, w, wdot, _ = B.ramp_rest(v.a, v.b, c.T_u, c.V_u, x1, lnY, 0.0, rho, rgap)
        return 0, State(p.z0 + s * dz, s * w, s * wdot, s * F, 0.0)
    _, _, _, rgap = ramp_from(v, c, st, p.peak_force)
    w1 = abs(p.w1)
    u, theta = B.hold_args(v.a, v.b, v.f_max, w1, tt - p.t1)
    lcr, _ = hold_trig(u, theta)
    dz, w, wdot = B.hold_state(v.a, v.b, v.f_max, w1, tt - p.t1, lcr, c.V_u * rgap)
    return 0, State(p.z1 + s * dz, s * w, s * wdot, s * p.peak_force, 0.0)
