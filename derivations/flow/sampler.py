"""Sampling a plan: the state (z, w, w_dot) and forces at any time, from the segment that holds it.

A plan handed in from outside (C firmware, a file) is checked first, so that whatever it holds
cannot drive a kernel outside its range. ``prepare`` does the per-plan kernel work once, for
sampling many times.
"""


class Prep(Struct):
    """What sampling a plan needs besides t: the Airy scales of both ramps, the end of a ramp up from
    rest to the plan's peak force (its depth gain dz1, speed w1 and the gap V - w1 a hold enters with),
    and the falling ramp's coefficients P, Q (scaled by exp(LX)) from its t3 end."""
    T_u: float
    V_u: float
    T_d: float
    V_d: float
    dz1: float
    w1: float
    w_gap: float
    P: float
    Q: float
    LX: float


def rest(z: float) -> State:
    return State(z, 0.0, 0.0, 0.0, 0.0)


def invalid_state() -> State:
    """What a failed sample leaves: every field NaN."""
    return State(math.nan, math.nan, math.nan, math.nan, math.nan)


def no_prep() -> Prep:
    return Prep(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def prepare(v: Vehicle, p: Trajectory) -> Prep:
    """The per-plan part of sampling (kernel evaluations at the ramps' lengths)."""
    T_u, V_u = B.ramp_scales(v.a, v.b, v.c_up)
    T_d, V_d = B.ramp_scales(v.a, v.b, v.c_down)
    X_u = p.peak_force / (v.c_up * T_u)
    f = airy_fg(X_u)
    dz1, w1, _, w_gap = B.ramp_rest(v.a, v.b, T_u, V_u, X_u, f.L, f.fm1, f.fp, f.rgap)
    X = p.peak_force / (v.c_down * T_d)
    aX = airy_ai(X)
    bX = airy_bi(X)
    P, Q = B.ramp_down_coeffs(V_d, abs(p.w3), aX.ai, aX.aip, bX.bi, bX.bip)
    return Prep(T_u, V_u, T_d, V_d, dz1, w1, w_gap, P, Q, aX.L)


def near(x: float, ref: float, floor: float) -> bool:
    """x is ref to the plan's consistency tolerance (relative) or to floor (its rounding, absolute)."""
    return abs(x - ref) <= CONSISTENCY_TOL * abs(ref) + floor


def dynamics_ok(v: Vehicle, p: Trajectory, k: Prep) -> bool:
    """The states at t3 and t4 are where the hold from (z1, w1) and the ramp down from (z3, w3) take the
    vehicle (eqs. 20-22 and 30-32): a plan's junction states belong to one solution of eq. (2)."""
    s = float(p.direction)
    speed = 8.0 * DOUBLE_EPS * math.sqrt(v.f_max / v.b)
    depth = depth_slack(p)
    if p.t3 > p.t1:
        w1 = abs(p.w1)
        u, theta = B.hold_args(v.a, v.b, p.peak_force, w1, p.t3 - p.t1)
        lcr, _ = hold_trig(u, theta)
        # the entry gap V - w1 sets only the acceleration, which is not compared: 0 stands in for it
        dz, w, _ = B.hold_state(v.a, v.b, p.peak_force, w1, p.t3 - p.t1, lcr, 0.0)
        if not (near(s * (p.z3 - p.z1), dz, depth) and near(abs(p.w3), w, speed)):
            return False
    # the ramp down whole, in the planner's Maclaurin form (the sampler's Ai, Bi form, built to be sampled
    # from t3, loses the digits of a short ramp's end)
    fd = airy_fg(p.peak_force / (v.c_down * k.T_d))
    dz, w = B.ramp_through(v.a, v.b, k.V_d, abs(p.w3), fd.L, fd.fm1, fd.fp, fd.g, fd.gpm1)
    return near(s * (p.z4 - p.z3), dz, depth) and near(abs(p.w4), w, speed)


def checked_prep(v: Vehicle, p: Trajectory) -> tuple[int, Prep]:
    """(0, the plan's Prep) if p is a plan this vehicle can have made from some state (at rest, or of the
    planner's shape, its segments' lengths, and its states after t1 joined by the dynamics), else the code
    saying what is wrong."""
    code = validate(v, p.z0, p.z5)
    if code != 0:
        return code, no_prep()
    if p.regime == Regime.NONE:
        if p.direction == 0 and p.z5 == p.z0:
            return 0, no_prep()
        return E.TRAJECTORY, no_prep()
    c = move_consts(v)
    if not (shape_ok(v, p) and segments_ok(v, c, p)):
        return E.TRAJECTORY, no_prep()
    k = prepare(v, p)
    if not dynamics_ok(v, p, k):
        return E.TRAJECTORY, no_prep()
    return 0, k


def valid_plan(v: Vehicle, p: Trajectory) -> int:
    """0 if p is a plan this vehicle can have made from some state, else the code saying what is wrong."""
    code, _ = checked_prep(v, p)
    return code


def checked_prep_from_rest(v: Vehicle, p: Trajectory) -> tuple[int, Prep]:
    """checked_prep() of a plan from rest: its ramp up from zero force lasts peak/c_up and ends at (z1, w1)."""
    code, k = checked_prep(v, p)
    if code != 0 or p.regime == Regime.NONE:
        return code, k
    s = float(p.direction)
    if not (abs(p.t1 - p.peak_force / v.c_up) <= SEGMENT_TOL * p.t5 and near(s * (p.z1 - p.z0), k.dz1, depth_slack(p))
            and near(abs(p.w1), k.w1, 8.0 * DOUBLE_EPS * math.sqrt(v.f_max / v.b))):
        return E.TRAJECTORY, no_prep()
    return 0, k


def checked_state(x: State) -> tuple[int, State]:
    """A sampled state, or E.TRAJECTORY if any of it is not finite (a plan that passed its checks but
    is no plan of this vehicle's dynamics)."""
    if not (math.isfinite(x.z) and math.isfinite(x.w) and math.isfinite(x.w_dot) and math.isfinite(x.f_buoyancy)
            and math.isfinite(x.f_thrust)):
        return E.TRAJECTORY, invalid_state()
    return 0, x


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
        return E.TIME, invalid_state()
    x = sample_at(v, p, k, t, True)
    return checked_state(x)


def sample(v: Vehicle, p: Trajectory, t: float) -> tuple[int, State]:
    """The state of a plan from rest at time t (s): at rest at z0 before 0 and at z5 after t5."""
    code, k = checked_prep_from_rest(v, p)
    if code != 0:
        return code, invalid_state()
    return sample_prepared(v, p, k, t)


def valid_start(v: Vehicle, start: State, s: float) -> bool:
    """A start state a plan can begin from: finite, moving toward the target (frame s) or at rest,
    no faster than the tested range, with a buoyancy force between 0 and f_max toward it."""
    w = s * start.w
    F = s * start.f_buoyancy
    return math.isfinite(start.z) and w >= 0.0 and w <= speed_limit(v) and F >= 0.0 and F <= v.f_max


def sample_from(v: Vehicle, start: State, p: Trajectory, t: float) -> tuple[int, State]:
    """sample() of a plan made by plan_from from the state ``start``: its first ramp and hold differ;
    before 0 it is at the start state."""
    if not math.isfinite(t):
        return E.TIME, invalid_state()
    code, k = checked_prep(v, p)
    if code != 0:
        return code, invalid_state()
    if p.regime == Regime.NONE:
        return 0, rest(p.z0)
    s = float(p.direction)
    if not valid_start(v, start, s):
        return E.STATE, invalid_state()
    c = move_consts(v)
    F0 = s * start.f_buoyancy
    st = start_of(v, c, F0, s * start.w)
    # the plan's ramp up is the one from this start: rise P - F0 at c_up, ending at (z1, w1)
    x1, lnY, rho, rgap = ramp_from(v, c, st, p.peak_force - F0)
    dz1, w1, _, _ = B.ramp_rest(v.a, v.b, c.T_u, c.V_u, x1, lnY, 0.0, rho, rgap)
    if not (abs(p.t1 - (p.peak_force - F0) / v.c_up) <= SEGMENT_TOL * p.t5 and p.z0 == start.z
            and near(s * (p.z1 - p.z0), dz1, depth_slack(p))
            and near(abs(p.w1), w1, 8.0 * DOUBLE_EPS * math.sqrt(v.f_max / v.b))):
        return E.TRAJECTORY, invalid_state()
    tt = max(t, 0.0)
    if tt >= p.t3:  # the ramp down, brake and rest depend on w3 only
        x = sample_at(v, p, k, tt, False)
        return checked_state(x)
    x = sample_rise(v, c, st, p, tt, c.V_u * rgap)
    return checked_state(x)


def sample_rise(v: Vehicle, c: Consts, st: Start, p: Trajectory, t: float, w_gap: float) -> State:
    """A replanned plan's first ramp (from the start's force F0 up, eqs. 15-17 from a moving state) and its
    hold (entered with the gap w_gap = V - w1)."""
    s = float(p.direction)
    if t < p.t1:
        x1, lnY, rho, rgap = ramp_from(v, c, st, v.c_up * t)
        dz, w, wdot, _ = B.ramp_rest(v.a, v.b, c.T_u, c.V_u, x1, lnY, 0.0, rho, rgap)
        return State(p.z0 + s * dz, s * w, s * wdot, s * (st.F0 + v.c_up * t), 0.0)
    w1 = abs(p.w1)
    u, theta = B.hold_args(v.a, v.b, v.f_max, w1, t - p.t1)
    lcr, _ = hold_trig(u, theta)
    dz, w, wdot = B.hold_state(v.a, v.b, v.f_max, w1, t - p.t1, lcr, w_gap)
    return State(p.z1 + s * dz, s * w, s * wdot, s * p.peak_force, 0.0)
