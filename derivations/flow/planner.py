"""The exact planner: regime choice, the junction solves, result assembly and the check of each plan.

From rest (``plan``) or from a moving state (``plan_from``, replanning). Every formula is a
derived block ``B.*``; this file is the control flow, written once for every target. Distances
and speeds are in the descent frame (s = +1 descent, -1 ascent: the mirror image).
"""

MAX_ITER = 200
#: relative step at which the Newton iteration has converged
NEWTON_TOL = 4e-16
#: a residual within this many rounding errors of its size is zero (its terms are about that large)
RESIDUAL_NOISE = 8e-16
#: the check: the segments must cover the move to this fraction of it
COVER_TOL = 1e-10
#: the times of a plan are sums of its segments' lengths, each to this fraction of t5 (rounding, and a
#: plan from another target whose libm differs in the last bits)
SEGMENT_TOL = 1e-12
#: a plan handed in is one of this vehicle's when each junction state is the one its segment's dynamics
#: reach, to this fraction (the targets agree to 1e-13; a changed field moves them by far more)
CONSISTENCY_TOL = 1e-9
#: the spacing of doubles at 1 (an ulp of x is at most DOUBLE_EPS |x|)
DOUBLE_EPS = 2.220446049250313e-16
#: a ramp time is the ratio f_max/c, known to an ulp: within this fraction of the range's ends it is inside
RAMP_ROUNDING = 1e-15


class Consts(Struct):
    """Vehicle-only constants of a move (block move_constants), computed once per plan."""
    T_u: float
    V_u: float
    T_d: float
    V_d: float
    V_h: float
    k_h: float
    V_t: float
    k_t: float


class Peak(Struct):
    """The policy from rest with peak force P: distance, dDist/dP, states, and both ramps' kernels."""
    dist: float
    ddist: float
    w_P: float
    w4: float
    dz_up: float
    dz_down: float
    dz_brake: float
    X_u: float
    ku: Fg
    kd: Fg


class Start(Struct):
    """A moving start state (descent frame): its force, that force's Airy argument, w/V_u, and Ai, Bi there."""
    F0: float
    x0: float
    beta0: float
    L0: float
    ai0: float
    aip0: float
    bi0: float
    bip0: float


class From(Struct):
    """The policy from a moving state with peak force P (as Peak, with the gap of the ramp's end)."""
    dist: float
    ddist: float
    w_P: float
    w4: float
    dz_up: float
    dz_down: float
    dz_brake: float
    rgap: float
    kd: Fg


class Solve(Struct):
    """What a junction residual needs besides its unknown (the hold time or the peak force)."""
    hold: bool
    moving: bool
    D: float
    cbrt_D: float
    dz_up: float
    theta1: float
    w1: float
    kd: Fg
    st: Start


def validate_vehicle(v: Vehicle) -> int:
    """0, or the code of the first vehicle parameter outside the tested range (NaN fails every comparison)."""
    if not (v.a >= RANGE_A_LO and v.a <= RANGE_A_HI):
        return E.A
    if not (v.b >= RANGE_B_LO and v.b <= RANGE_B_HI):
        return E.B
    if not (v.f_max >= RANGE_F_MAX_LO and v.f_max <= RANGE_F_MAX_HI):
        return E.F_MAX
    if not (v.f_min >= RANGE_F_MIN_LO and v.f_min <= RANGE_F_MIN_HI):
        return E.F_MIN
    if not (v.c_up > 0.0 and ramp_in_range(v.f_max / v.c_up)):
        return E.C_UP
    if not (v.c_down > 0.0 and ramp_in_range(v.f_max / v.c_down)):
        return E.C_DOWN
    return 0


def ramp_in_range(ramp: float) -> bool:
    return ramp >= RANGE_RAMP_LO * (1.0 - RAMP_ROUNDING) and ramp <= RANGE_RAMP_HI * (1.0 + RAMP_ROUNDING)


def validate(v: Vehicle, z0: float, z5: float) -> int:
    """0, or the code of the first input outside the tested range: the vehicle, both depths, the move."""
    code = validate_vehicle(v)
    if code != 0:
        return code
    if not (z0 >= RANGE_DEPTH_LO and z0 <= RANGE_DEPTH_HI):
        return E.Z0
    if not (z5 >= RANGE_DEPTH_LO and z5 <= RANGE_DEPTH_HI):
        return E.Z5
    D = abs(z5 - z0)
    if not (D == 0.0 or (D >= RANGE_DISTANCE_LO and D <= RANGE_DISTANCE_HI)):
        return E.DISTANCE
    return 0


def failed() -> Trajectory:
    """What a failed call leaves: every field zero, regime INVALID (sampling it is an error)."""
    return Trajectory(Regime.INVALID, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def at_rest(z0: float) -> Trajectory:
    """The plan of no move: at rest at z0."""
    return Trajectory(Regime.NONE, 0, z0, z0, 0.0, 0.0, 0.0, 0.0, z0, z0, z0, 0.0, 0.0, 0.0, 0.0)


def move_consts(v: Vehicle) -> Consts:
    k = Consts(*B.move_constants(v.a, v.b, v.f_max, v.f_min, v.c_up, v.c_down))
    return k


def peak_parts(v: Vehicle, k: Consts, P: float) -> Peak:
    """Ramp up to P and straight down again, then brake: Dist(P) and its slope (junction peak)."""
    X_u, X_d = B.peak_lengths(v.c_up, v.c_down, k.T_u, k.T_d, P)
    ku = airy_fg(X_u)
    kd = airy_fg(X_d)
    dist, ddist, w_P, w4, dz_up, dz_down, dz_brake = B.peak_distance(v.a, v.b, k.V_u, k.V_d, k.V_t, P, X_u, X_d, ku.L,
                                                                     ku.fm1, ku.fp, kd.L, kd.W, 1.0 + kd.fm1, kd.fp,
                                                                     kd.g, kd.gpm1)
    return Peak(dist, ddist, w_P, w4, dz_up, dz_down, dz_brake, X_u, ku, kd)


def start_of(v: Vehicle, k: Consts, F: float, w: float) -> Start:
    """The start state of a replan: force F and velocity w (descent frame) as Airy quantities."""
    x0 = F / (v.c_up * k.T_u)
    a0 = airy_ai(x0)
    b0 = airy_bi(x0)
    return Start(F, x0, w / k.V_u, a0.L, a0.ai, a0.aip, b0.bi, b0.bip)


def rise_series(x0: float, beta0: float, h: float) -> tuple[float, float, float]:
    """A short rise from a state by the Taylor series about its start (ramp.state_taylor_terms):
    Y(x0 + h) = sum c_n h^n with c0 = 1, c1 = beta0, every term >= 0: (ln Y, Y'/Y, sqrt(x) - Y'/Y)."""
    c_prev = 0.0
    c_n = 1.0
    c_n1 = beta0
    ym1 = c_n1 * h
    yp = c_n1
    hp = h  # h^(n+1)
    for n in range(STATE_TERMS - 2):
        c_n2 = B.taylor_step(float(n), x0, c_n, c_prev)
        yp = yp + float(n + 2) * c_n2 * hp
        hp = hp * h
        ym1 = ym1 + c_n2 * hp
        c_prev = c_n
        c_n = c_n1
        c_n1 = c_n2
    lnY, rho, rgap = B.series_state(x0 + h, ym1, yp)
    return lnY, rho, rgap


def ramp_from(v: Vehicle, k: Consts, st: Start, rise: float) -> tuple[float, float, float, float]:
    """The rising ramp from a start state by rise newtons (up to force st.F0 + rise): (Airy argument,
    ln Y, Y'/Y, sqrt(x) - Y'/Y). The rise enters as h = x1 - x0 itself, not as the difference of two
    arguments, which would lose h's digits."""
    h = rise / (v.c_up * k.T_u)
    x1 = st.x0 + h
    if x1 <= X_STATE or (st.x0 >= 1.0 and h * math.sqrt(st.x0) <= Q_STATE):
        # a short rise, or one from a low state: the positive series, where A Ai' + B Bi' nearly cancels
        lnY, rho, rgap = rise_series(st.x0, st.beta0, h)
        return x1, lnY, rho, rgap
    a1 = airy_ai(x1)
    b1 = airy_bi(x1)
    dL = a1.L - st.L0
    if st.x0 > X_SWITCH:  # both exponents asymptotic: their difference without cancelling them
        dL = B.exponent_gap(st.x0, x1, h)
    lnY, rho, rgap = B.ramp_state(st.beta0, dL, st.ai0, st.aip0, st.bi0, st.bip0, x1, a1.ai, a1.aip,
                                  b1.bi, b1.bip, b1.bgap)
    return x1, lnY, rho, rgap


def from_parts(v: Vehicle, k: Consts, st: Start, rise: float) -> From:
    """The policy from a moving state rising by ``rise`` to the peak force P = st.F0 + rise: Dist(P), its
    slope in P and the states."""
    P = st.F0 + rise
    X_d = P / (v.c_down * k.T_d)
    x1, lnY, rho, rgap = ramp_from(v, k, st, rise)
    kd = airy_fg(X_d)
    dist, ddist, w_P, w4, dz_up, dz_down, dz_brake = B.peak_distance(v.a, v.b, k.V_u, k.V_d, k.V_t, P, x1, X_d, lnY,
                                                                     0.0, rho, kd.L, kd.W, 1.0 + kd.fm1, kd.fp, kd.g,
                                                                     kd.gpm1)
    return From(dist, ddist, w_P, w4, dz_up, dz_down, dz_brake, rgap, kd)


class Junction(Struct):
    """The policy at one value of the junction's unknown: the residual, its slope, the size of its rounding
    noise, and the plan's distances and speeds there (descent frame)."""
    r: float
    dr: float
    size: float
    dz_up: float
    dz_hold: float
    dz_down: float
    dz_brake: float
    w1: float
    w3: float
    w4: float


def hold_eval(v: Vehicle, k: Consts, c: Solve, tau: float) -> Junction:
    """The hold regime with hold time tau: R(tau) = dz_up + dz_hold + dz_down + brake - D, and dR/dtau."""
    u, _ = B.hold_args_k(k.k_h, k.V_h, c.w1, tau)
    lcr, T = hold_trig(u, c.theta1)
    R, dR, w3, w4, dz_hold, dz_down, dz_brake = B.hold_residual(v.a, v.b, v.f_max, k.V_h, k.V_d, k.V_t, c.dz_up,
                                                                c.theta1, T, lcr, c.kd.L, c.kd.W, 1.0 + c.kd.fm1,
                                                                c.kd.fp, c.kd.g, c.kd.gpm1, c.D)
    return Junction(R, dR, c.D, c.dz_up, dz_hold, dz_down, dz_brake, c.w1, w3, w4)


def junction(v: Vehicle, k: Consts, c: Solve, x: float) -> Junction:
    """The junction being solved at x: the hold's R(tau) (a sum of distances of the size of D), or
    cbrt(Dist(P)) - cbrt(D) for a peak P = x from rest, P = F0 + x from a moving state (the cube root
    makes it nearly linear in P)."""
    if c.hold:
        return hold_eval(v, k, c, x)
    if c.moving:  # the unknown is the rise P - F0: t1 = rise/c_up and the ramp keep its relative precision
        pf = from_parts(v, k, c.st, x)
        cr = math.cbrt(pf.dist)
        return Junction(cr - c.cbrt_D, pf.ddist / (3.0 * cr * cr), c.cbrt_D, pf.dz_up, 0.0, pf.dz_down, pf.dz_brake,
                        pf.w_P, pf.w_P, pf.w4)
    pr = peak_parts(v, k, x)
    cr = math.cbrt(pr.dist)
    return Junction(cr - c.cbrt_D, pr.ddist / (3.0 * cr * cr), c.cbrt_D, pr.dz_up, 0.0, pr.dz_down, pr.dz_brake,
                    pr.w_P, pr.w_P, pr.w4)


def newton(v: Vehicle, k: Consts, c: Solve, lo: float, hi: float, guess: float, scale: float) -> tuple[int, float, Junction]:
    """Safeguarded Newton on an increasing residual with r(lo) <= 0 <= r(hi): bisection whenever a step
    leaves the bracket. Converged when the residual is within its rounding noise, or when the step or
    the bracket is below NEWTON_TOL of the root's scale. (0, root, the junction there: the plan), or
    (E.NO_CONVERGENCE, ...) after MAX_ITER steps."""
    xk = min(max(guess, lo), hi)
    for it in range(MAX_ITER):
        j = junction(v, k, c, xk)
        if abs(j.r) <= RESIDUAL_NOISE * j.size:
            return 0, xk, j
        if j.r < 0.0:
            lo = xk
        else:
            hi = xk
        nxt = xk - j.r / j.dr if j.dr > 0.0 else hi + 1.0
        if not (lo < nxt and nxt < hi):
            nxt = 0.5 * (lo + hi)
        if abs(nxt - xk) <= NEWTON_TOL * max(abs(nxt), scale) or hi - lo <= NEWTON_TOL * max(abs(hi), scale):
            # the step is below the root's resolution: the junction at xk is the plan
            return 0, xk, j
        xk = nxt
    return E.NO_CONVERGENCE, xk, junction(v, k, c, xk)


def hold_solve(v: Vehicle, k: Consts, c: Solve) -> tuple[int, float, Junction]:
    """Hold regime: the hold time tau with R(tau) = 0 from the end of the ramp up (c.w1, c.dz_up and the
    falling ramp's kernels c.kd), bracketed by [0, tau_hi] (R(0) < 0 in this regime, R(tau_hi) >= 0 for
    any entry speed) and started at the zero of R's asymptote."""
    hi = B.hold_bracket(v.a, v.b, k.V_h, c.dz_up, c.D)
    guess = B.hold_guess(v.a, v.b, k.V_h, k.V_d, k.V_t, c.dz_up, c.theta1, c.kd.L, 1.0 + c.kd.fm1, c.kd.fp, c.kd.g,
                         c.kd.gpm1, c.D)
    return newton(v, k, c, 0.0, hi, guess, v.f_max / v.c_up)


def depth_slack(p: Trajectory) -> float:
    """What rounding leaves in a plan's depths: an ulp each of z0 and z5 and a few ulps of the move (its
    segments' distances are (a/b) ln and log1p forms, each to a few ulps of itself)."""
    return 8.0 * DOUBLE_EPS * (abs(p.z0) + abs(p.z5) + abs(p.z5 - p.z0))


def shape_ok(v: Vehicle, p: Trajectory) -> bool:
    """A moving plan's shape: a moving regime and a direction toward z5, times finite and ordered, depths
    finite, in range and in order along the move, velocities toward the target no faster than the range
    allows, the peak force within the limits (f_max itself for a hold)."""
    if not ((p.regime == Regime.HOLD or p.regime == Regime.PEAK) and (p.direction == 1 or p.direction == -1)):
        return False
    s = float(p.direction)
    D = s * (p.z5 - p.z0)
    slack = depth_slack(p)
    d1 = s * (p.z1 - p.z0)
    d3 = s * (p.z3 - p.z0)
    d4 = s * (p.z4 - p.z0)
    if not (D > 0.0 and -slack <= d1 and d1 <= d3 + slack and d3 <= d4 + slack and d4 <= D + slack):
        return False
    if not (in_depth_range(p.z1) and in_depth_range(p.z3) and in_depth_range(p.z4)):
        return False
    if not (0.0 <= p.t1 and p.t1 <= p.t3 and p.t3 <= p.t4 and p.t4 <= p.t5 and math.isfinite(p.t5)):
        return False
    vmax = speed_limit(v) * (1.0 + SEGMENT_TOL)  # a start at the limit slows toward V, to rounding
    if not (s * p.w1 >= 0.0 and s * p.w1 <= vmax and s * p.w3 >= 0.0 and s * p.w3 <= vmax and s * p.w4 >= 0.0
            and s * p.w4 <= vmax):
        return False
    if p.regime == Regime.HOLD:
        return p.peak_force == v.f_max
    return p.peak_force >= 0.0 and p.peak_force <= v.f_max and p.t3 == p.t1 and p.z3 == p.z1 and p.w3 == p.w1


def in_depth_range(z: float) -> bool:
    return z >= RANGE_DEPTH_LO and z <= RANGE_DEPTH_HI


def speed_limit(v: Vehicle) -> float:
    """The fastest heave velocity of the tested range (m/s): RANGE_SPEED_HI times the hold's terminal speed."""
    return RANGE_SPEED_HI * math.sqrt(v.f_max / v.b)


def segments_ok(v: Vehicle, k: Consts, p: Trajectory) -> bool:
    """The segments after t3 are the ones the plan's own peak force and w4 give: the ramp down lasts
    peak/c_down (eq. 65 with c_down, erratum), the brake atan(w4/V_t)/k_t and covers (a/2b) ln(1 + w4^2/V_t^2)
    (eqs. 60, 67-69), to rounding (SEGMENT_TOL of t5) and the brake's distance to what the junction leaves
    (COVER_TOL of the move, the depth slack)."""
    T_brake = B.brake_time(k.V_t, k.k_t, abs(p.w4))
    _, d_brake = B.brake_stop(v.a, v.b, v.f_min, abs(p.w4))
    tol = SEGMENT_TOL * p.t5
    D = abs(p.z5 - p.z0)
    return (abs(p.t4 - p.t3 - p.peak_force / v.c_down) <= tol and abs(p.t5 - p.t4 - T_brake) <= tol
            and abs(float(p.direction) * (p.z5 - p.z4) - d_brake) <= SEGMENT_TOL * d_brake + COVER_TOL * D
            + depth_slack(p))


def check(v: Vehicle, k: Consts, p: Trajectory, covered: float) -> int:
    """Every plan is checked before it is returned (Ruckig's Profile::check): its shape, its segments
    after t3, and the segments covering the move (the junction residual small at the solution)."""
    if not (shape_ok(v, p) and segments_ok(v, k, p)):
        return E.CHECK
    D = abs(p.z5 - p.z0)
    if not (abs(covered - D) <= COVER_TOL * D + depth_slack(p)):
        return E.CHECK
    return 0


def finish(v: Vehicle, k: Consts, regime: int, s: int, z0: float, z5: float, t1: float, tau: float, peak: float,
           j: Junction) -> tuple[int, Trajectory]:
    """The checked trajectory of a solved plan (the junction's descent-frame distances and speeds, s the
    direction); the brake's length follows from w4."""
    T_brake = B.brake_time(k.V_t, k.k_t, j.w4)
    t3 = t1 + tau
    t4 = t3 + peak / v.c_down
    z1 = z0 + s * j.dz_up
    z3 = z1 + s * j.dz_hold
    p = Trajectory(regime, s, z0, z5, t1, t3, t4, t4 + T_brake, z1, z3, z3 + s * j.dz_down, s * j.w1, s * j.w3,
                   s * j.w4, peak)
    code = check(v, k, p, j.dz_up + j.dz_hold + j.dz_down + j.dz_brake)
    if code != 0:
        return code, failed()
    return 0, p


def plan(v: Vehicle, z0: float, z5: float) -> tuple[int, Trajectory]:
    """The exact time-optimal plan from rest at z0 to rest at z5 (SPEC section 2)."""
    code = validate(v, z0, z5)
    if code != 0:
        return code, failed()
    D = abs(z5 - z0)
    if D == 0.0:
        return 0, at_rest(z0)
    s = 1 if z5 > z0 else -1
    k = move_consts(v)
    # the two regimes meet at P = f_max with no hold
    full = peak_parts(v, k, v.f_max)
    st = Start(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if D >= full.dist:
        c = Solve(True, False, D, 0.0, full.dz_up, full.w_P / k.V_h, full.w_P, full.kd, st)
        code, tau, j = hold_solve(v, k, c)
        if code != 0:
            return code, failed()
        return finish(v, k, Regime.HOLD, s, z0, z5, v.f_max / v.c_up, tau, v.f_max, j)
    c = Solve(False, False, D, math.cbrt(D), 0.0, 0.0, 0.0, full.kd, st)
    # the peak force is resolved relative to itself (scale 0): t1 = P/c_up inherits its relative precision
    code, peak, j = newton(v, k, c, 0.0, v.f_max, v.f_max * math.cbrt(D / full.dist), 0.0)
    if code != 0:
        return code, failed()
    return finish(v, k, Regime.PEAK, s, z0, z5, peak / v.c_up, 0.0, peak, j)


def plan_from(v: Vehicle, now: State, z5: float) -> tuple[int, Trajectory]:
    """The policy from a moving state (depth now.z, velocity now.w, net buoyancy now.f_buoyancy), times
    counted from that state (replanning). E.OVERSHOOT when z5 is closer than the minimum stopping
    distance; the trajectory's z4 is then where the vehicle stops at the earliest."""
    z = now.z
    code = validate(v, z, z5)
    if code != 0:
        return code, failed()
    if not (math.isfinite(now.w) and math.isfinite(now.f_buoyancy)):
        return E.STATE, failed()
    # the direction of the move; at the target, the direction the vehicle is moving or pushed
    s = 1 if z5 > z else (-1 if z5 < z else (1 if now.w > 0.0 else (-1 if now.w < 0.0 else (
        1 if now.f_buoyancy > 0.0 else (-1 if now.f_buoyancy < 0.0 else 0)))))
    if s == 0 or (now.w == 0.0 and now.f_buoyancy == 0.0):  # at rest and neutral: the plan from rest
        return plan(v, z, z5)
    w0 = s * now.w
    F0 = s * now.f_buoyancy
    if not (w0 >= 0.0 and w0 <= speed_limit(v) and F0 >= 0.0 and F0 <= v.f_max):
        return E.STATE, failed()
    D = abs(z5 - z)
    k = move_consts(v)
    st = start_of(v, k, F0, w0)
    if F0 == 0.0:  # no ramp to neutral is left: the brake at once
        _, d_brake = B.brake_stop(v.a, v.b, v.f_min, w0)
        rnow = From(d_brake, 0.0, w0, w0, 0.0, 0.0, d_brake, 0.0, Fg(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0))
    else:  # reverse now: P = F0, no rise
        rnow = from_parts(v, k, st, 0.0)
    d_min = rnow.dist
    # the depths are known to an ulp each: a distance within that of the minimum is the minimum
    slack = 1e-12 * d_min + 4.0 * (ulp(z) + ulp(z5))
    if D < d_min - slack:
        return E.OVERSHOOT, Trajectory(Regime.INVALID, s, z, z5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, z + s * d_min, 0.0,
                                       0.0, 0.0, 0.0)
    full = from_parts(v, k, st, v.f_max - F0)
    if D <= d_min + slack or (F0 == v.f_max and D <= full.dist):  # the minimum stopping distance: reverse now
        # no rise: the plan starts at the state itself (t1 = t3 = 0, z1 = z, w1 = w)
        jn = Junction(0.0, 0.0, 0.0, 0.0, 0.0, rnow.dz_down, rnow.dz_brake, w0, w0, rnow.w4)
        return finish(v, k, Regime.PEAK, s, z, z5, 0.0, 0.0, F0, jn)
    if D > full.dist:
        c = Solve(True, True, D, 0.0, full.dz_up, full.w_P / k.V_h, full.w_P, full.kd, st)
        code, tau, j = hold_solve(v, k, c)
        if code != 0:
            return code, failed()
        return finish(v, k, Regime.HOLD, s, z, z5, (v.f_max - F0) / v.c_up, tau, v.f_max, j)
    c = Solve(False, True, D, math.cbrt(D), 0.0, 0.0, 0.0, full.kd, st)
    guess = (v.f_max - F0) * math.cbrt((D - d_min) / (full.dist - d_min))
    code, rise, j = newton(v, k, c, 0.0, v.f_max - F0, guess, 0.0)
    if code != 0:
        return code, failed()
    return finish(v, k, Regime.PEAK, s, z, z5, rise / v.c_up, 0.0, F0 + rise, j)
