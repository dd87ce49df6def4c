"""The paper's recipe (eqs. 40-69) as a method of its own, and the paper's own desired trajectory.

The recipe is closed form (block paper_recipe); ``follow`` puts its switching times through the
exact dynamics, to show where the paper's plan really stops.
"""


class PaperPlan(Struct):
    """The recipe's switching times and the constants of its segment formulas (distances from z0)."""
    t1: float
    t2: float
    t3: float
    t4: float
    t5: float
    z4: float
    C1: float
    C2: float
    C3: float
    beta: float


def follow(v: Vehicle, t3: float) -> tuple[float, float]:
    """The exact dynamics under given switching (full ramp up, reverse at t3): (stop distance, stop time)."""
    T_u, V_u = B.ramp_scales(v.a, v.b, v.c_up)
    X_u = v.f_max / (v.c_up * T_u)
    fu = airy_fg(X_u)
    dz_up, w1, _, w_gap = B.ramp_rest(v.a, v.b, T_u, V_u, X_u, fu.L, fu.fm1, fu.fp, fu.rgap)
    tau = t3 - v.f_max / v.c_up
    u, theta = B.hold_args(v.a, v.b, v.f_max, w1, tau)
    lcr, _ = hold_trig(u, theta)
    dz_hold, w3, _ = B.hold_state(v.a, v.b, v.f_max, w1, tau, lcr, w_gap)
    T_d, V_d = B.ramp_scales(v.a, v.b, v.c_down)
    fd = airy_fg(v.f_max / (v.c_down * T_d))
    dz_down, w4 = B.ramp_through(v.a, v.b, V_d, w3, fd.L, fd.fm1, fd.fp, fd.g, fd.gpm1)
    T_brake, D_brake = B.brake_stop(v.a, v.b, v.f_min, w4)
    return dz_up + dz_hold + dz_down + D_brake, t3 + v.f_max / v.c_down + T_brake


def plan_paper(v: Vehicle, z0: float, z5: float) -> tuple[int, Trajectory, float, float, float]:
    """The paper's recipe: (code, trajectory, t2, where its switching stops the vehicle under the exact
    dynamics, and when)."""
    code = validate(v, z0, z5)
    if code != 0:
        return code, failed(), 0.0, 0.0, 0.0
    D = abs(z5 - z0)
    if D == 0.0:
        return 0, at_rest(z0), 0.0, z0, 0.0
    t1, t2, t3, t4, t5, z1, z3, z4, w1, w3, w4, _, _, _, _ = B.paper_recipe(v.a, v.b, v.f_max, v.f_min, v.c_up,
                                                                             v.c_down, D)
    if not (t3 >= t2 and t2 >= t1 and math.isfinite(t3) and math.isfinite(t5) and math.isfinite(z3)
            and math.isfinite(z4)):
        return E.PAPER_SHORT, failed(), 0.0, 0.0, 0.0
    s = 1 if z5 > z0 else -1
    d_stop, t_stop = follow(v, t3)
    p = Trajectory(Regime.HOLD, s, z0, z5, t1, t3, t4, t5, z0 + s * z1, z0 + s * z3, z0 + s * z4, s * w1, s * w3,
                   s * w4, v.f_max)
    # the recipe's own segments need not fit together (errata), but its plan must have a plan's shape
    if not (shape_ok(v, p) and math.isfinite(d_stop) and math.isfinite(t_stop)):
        return E.CHECK, failed(), 0.0, 0.0, 0.0
    return 0, p, t2, z0 + s * d_stop, t_stop


def paper_plan(v: Vehicle, D: float) -> PaperPlan:
    """What the paper's segment formulas need for a move of length D (eqs. 40-69)."""
    t1, t2, t3, t4, t5, _, _, z4, _, _, _, C1, C2, C3, beta = B.paper_recipe(v.a, v.b, v.f_max, v.f_min, v.c_up,
                                                                              v.c_down, D)
    return PaperPlan(t1, t2, t3, t4, t5, z4, C1, C2, C3, beta)


def sample_paper(v: Vehicle, z0: float, z5: float, q: PaperPlan, t: float) -> State:
    """The paper's own desired trajectory at time t: its five segments as it prints them (blocks
    paper_seg1..5), joined at its t1..t5. Not a solution of the dynamics: segments 1 and 4 are
    four-term series and t3 comes from a line (errata 9, 10)."""
    D = abs(z5 - z0)
    s = 1.0 if z5 > z0 else -1.0
    if D == 0.0 or t <= 0.0:
        return rest(z0)
    if t >= q.t5:
        return rest(z5)
    if t < q.t1:
        zz, ww, wd = B.paper_seg1(v.a, v.b, v.c_up, t)
        return State(z0 + s * zz, s * ww, s * wd, s * v.c_up * t, 0.0)
    if t < q.t2:
        zz, ww, wd = B.paper_seg2(v.a, v.b, v.f_max, q.C1, q.C2, t)
        return State(z0 + s * zz, s * ww, s * wd, s * v.f_max, 0.0)
    if t < q.t3:
        zz, ww, wd = B.paper_seg3(v.b, v.f_max, q.C3, t)
        return State(z0 + s * zz, s * ww, s * wd, s * v.f_max, 0.0)
    if t < q.t4:
        zz, ww, wd = B.paper_seg4(v.a, v.b, v.c_down, q.beta, q.z4, t - q.t4)
        return State(z0 + s * zz, s * ww, s * wd, s * v.c_down * (q.t4 - t), 0.0)
    zz, ww, wd = B.paper_seg5(v.a, v.b, v.f_min, q.t5, D, t)
    return State(z0 + s * zz, s * ww, s * wd, 0.0, s * v.f_min)


def paper_sample(v: Vehicle, z0: float, z5: float, t: float) -> tuple[int, State]:
    """sample_paper() of one time, after the checks of plan_paper (the recipe covers deep moves only)."""
    code, _, _, _, _ = plan_paper(v, z0, z5)
    if code != 0:
        return code, invalid_state()
    if not math.isfinite(t):
        return E.TIME, invalid_state()
    q = paper_plan(v, abs(z5 - z0))
    return 0, sample_paper(v, z0, z5, q, t)
