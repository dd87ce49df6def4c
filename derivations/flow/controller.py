"""The online depth controller: buoyancy first, replanned from the measured state at every step.

Every step it plans the exact time-optimal policy from where the vehicle is (its depth, velocity and the
engine's present force) with the fitted model and the limits it has seen the engine reach, less a margin for
the disturbance it has seen, and commands the first instant of that plan: the ramp up, the hold or the ramp
down. A model error or a current makes the vehicle drift off each plan a little, and the next plan starts from
where it drifted to. Buoyancy first, outside the hold zone, the engine ramps on past neutral and brakes ahead of
it once its foresight (mode SLOW, slow_margin) finds that needed for the thruster's brake to start within the
zone. Near the end it brakes with the thruster along the constant force that stops at the
target (recomputed every step: block stop_force), held on the thrust at which the brake was due and keeping a
reserve of the thrust for what the model misses, the engine braking beside it as far as it can ramp back from
in time, then holds the target with the thruster (block hold_thrust)
while the engine takes over the disturbance. The model's errors of mass and drag are fitted from the motion
(blocks fit_update, fit_solve) and the plans (buoyancy first made heavier and slicker by the fit's doubt:
doubted), the brake and the hold use the fitted model; what it misses
(current, swell) is estimated as a lumped disturbance (block observer_step); the engine's real rates and
largest force are learnt from how it follows its commands. With the thruster assisting, the thruster also
takes the disturbance against the move on the way, and pushes with the thrust it has free while the vehicle
runs late on the schedule of the exact plan from its start (schedule_lag); buoyancy first it pushes so only
within the hold zone, at the end of the move (in_end_zone). The commands never leave the nominal limits.
docs/controller.md gives the reasoning.
"""

#: the disturbance estimate's time constant (s): long against the swell's noise, short against a dive; with
#: the thruster assisting, short, since the thruster takes what the estimate sees at once
TAU_D = 5.0
TAU_D_ASSIST = 1.0
#: braking, shorter still: the thruster answers at once, and under the brake's deceleration a mass error shows
#: as a force (a 20 % heavier vehicle at 0.5 m/s^2: 0.1 a) that the brake must see before it ends
TAU_D_BRAKE = 0.1
#: holding the target, a tenth of the hold's own time 1 / lambda at the paper's gains (lambda 2 1/s): a swell of
#: 10 % of f_max of period 2 s moves a light, quick vehicle (21 kg, an engine of 18 N) 9 mm with nothing to answer
#: it (D / (a omega^2)), and the hold, answering an estimate lagging by 0.5 s, swung 5-8 mm under swells of 2-5 s
#: (by 2 mm at 0.1 s, 1 mm at 0.05 s)
TAU_D_HOLD = 0.05
#: the estimate starts from zero and converges in its own time: over its first this many time constants (95 % of
#: the way; the present mode's: 3 s cruising with the thruster assisting, 15 s buoyancy first, 0.3 s braking,
#: 0.15 s holding) its rise is the observer's, not the disturbance's, and is not taken for a change the engine cannot
#: follow (d_fast_seen)
OBSERVER_START = 3.0
#: the plans' margin (buoyancy first the largest |d_hat|; with the thruster assisting the part faster than the
#: engine follows, at most that) and the brake's reserve remember what they saw (d_seen, d_fast_seen, help_seen)
#: over this many seconds (decaying)
MARGIN_MEMORY = 60.0
#: the margin is at most this fraction of the engine's force (a larger estimate is model error, not a current)
MARGIN_CAP = 0.3
#: the brake starts when the thrust that stops at the target reaches (1 - BRAKE_RESERVE) of the thrust at most,
#: and the plans brake with as much: the rest is the reserve for what the model misses (a 20 % heavier vehicle
#: needs 20 % more force to stop in the same distance); buoyancy first, all of it while the fit's doubt is at
#: its cap, and down to BRAKE_RESERVE_FLOOR below it (brake_reserve; the plans' plan_reserve leaves out the help
#: of a disturbance against the move)
BRAKE_RESERVE = 0.3
#: ... and buoyancy first, with the fit's doubt below its cap, at least this (brake_reserve)
BRAKE_RESERVE_FLOOR = 0.2
#: with the thruster assisting, whose bar is the exact plan braking with all the thrust, less: BRAKE_RESERVE_SURE
#: with a model the fit is sure of, and BRAKE_RESERVE_DOUBT of the mass error the fit may hide (fit_doubt, up to
#: FIT_DOUBT_SPAN: a fifth of the thrust with no record, which covers a vehicle 25 % heavier than believed)
BRAKE_RESERVE_SURE = 0.05
BRAKE_RESERVE_DOUBT = 0.6
#: ... joined (root of the sum of squares) to this share of what the engine cannot take from the brake, relative
#: to the thrust; in all at most BRAKE_RESERVE_MAX
BRAKE_RESERVE_SWELL = 0.95
BRAKE_RESERVE_MAX = 0.5
#: the brake gives way to a new plan when its thrust falls below BRAKE_EXIT of the thruster's due share
#: (thruster_due), with the engine neutral (hysteresis)
BRAKE_EXIT = 0.5
#: the brake commands the stopping thrust plus BRAKE_GAIN times its excess over the thrust at which the brake
#: is due: a vehicle that would stop short of the target (braked early, lighter or draggier than believed) eases
#: off until it needs the due thrust again, one that would run on brakes harder (with the model right, the
#: stopping thrust returns to the due one as (remaining distance)^BRAKE_GAIN instead of drifting with the
#: remaining distance). Not harder while the engine still pushes toward the target (brake_command)
BRAKE_GAIN = 4.0
#: buoyancy first outside the hold zone, the engine's brake ahead of the thruster's (mode SLOW, slow_margin) is due
#: at this share of its range: the rest is its reserve for a stop the model misjudges (a round value, not tuned)
SLOW_DUE = 0.9
#: ... and the speed it leaves at the zone's edge is foreseen in this many steps of the distance (engine_stop),
#: each exact with the force held: 16 came within 0.3 % of a 1 ms integration of the speed at the zone's edge
#: on seed 2's vehicle 2 (not tuned; each costs two exponentials)
SLOW_STEPS = 16
#: a brake that has slowed far more than the target needs gives way to a new plan only this far (m) from the
#: target or farther: five settle bands; nearer, it ends stopped at the target and the hold takes over
REPLAN_MIN = 0.05
#: the hold gives way to a new plan beyond max(HOLD_ZONE, HOLD_ZONE_FRACTION of the move) from the target
HOLD_ZONE = 1.0
HOLD_ZONE_FRACTION = 0.05
#: buoyancy first, the thruster keeps the schedule only where the vehicle is inside the hold zone by at least
#: this share of it (in_end_zone): a margin inside the zone's edge for a depth measured otherwise than the
#: simulators integrate it (they compare the same number with the same zone, and need none)
ZONE_INSIDE = 0.001
#: an excursion away from the target beyond this (m) is stopped with all the thrust (half the settle band's
#: 1 cm would chatter with the hold; the overshoot bar is 2 cm)
EXCURSION = 0.01
#: moving away from the target faster than this fraction of the hold speed sqrt(f_max/b) is braked with
#: the thruster even while the engine pushes back: ten times the drift a current of 10 % of f_max gives a
#: paper-like vehicle before its engine has grown past it
AWAY_SPEED = 0.1
#: the engine is neutral (with the disturbance estimate) within this fraction of f_max
NEUTRAL = 0.01
#: an engine that lags its command by more than this fraction of f_max has met a limit
LAG_TOL = 1e-9
#: the model fit's memory (s): a model error is constant, a current may step; long against a ramp, so that the
#: ramp's acceleration and speed are both in the record when the ramp down is planned. Buoyancy first, long
#: against a cruise too: a record that forgot the ramp over a 300 s cruise planned the ramp down of a vehicle
#: 20 % heavier than believed with the nominal mass, and its weak thruster braked from 50 m out, 35 m outside
#: the cruise zone (matrix seeds 1-5: 1831 of 2000 hold every bar against 1818 with 60 s, 400 s passed a 1 m
#: target by 2.6 cm); with the thruster assisting, 60 s (150 s: 1864 against 1876)
FIT_MEMORY = 150.0
FIT_MEMORY_ASSIST = 60.0
#: the fit's prior is worth this long a record (s), whatever the memory
FIT_PRIOR = 60.0
#: the fit's ridge: the variance a regressor (in units of f_max) must show over FIT_PRIOR seconds of record
#: (FIT_PRIOR times this is the prior's scatter, the same at the first step as later: a few seconds of record under
#: a swell move nothing far) before its parameter moves far from the ridge's anchor (the nominal, or as fit says); a
#: ramp of the paper's dive shows about 0.1 in both, a steady cruise none (where, buoyancy first, the parameters
#: drift back to the nominal as the record forgets the ramp: measured better on the scenario matrix, 347 + 268 of
#: 800, than holding the last estimate, 329 + 270, on the weak-thruster vehicles; with the thruster assisting, back
#: to a slicker model the ramp showed, as fit says)
FIT_RIDGE_P = 0.001
FIT_RIDGE_Q = 0.001
#: the fit takes the cruise's steps whose thrust is at most this fraction of f_max: a larger thrust answers the
#: disturbance estimate (the assist, a braked excursion) and would carry the swell into the force regressor
FIT_THRUST = 0.02
#: the fitted mass and drag stay within these shares of the nominal: the design envelope (a +-20 %, b +-30 %)
#: and a twentieth of the nominal beyond it
FIT_MASS_LO = 0.75
FIT_MASS_HI = 1.25
FIT_DRAG_LO = 0.65
FIT_DRAG_HI = 1.35
#: a controller whose fitted errors lie beyond these is refused (the bounds above give -1/3 <= p <= 0.2 and
#: -0.48 <= q <= 0.8; q = -1 would be no drag at all)
FIT_BOUND_P = 0.4
FIT_BOUND_Q = 0.9
#: the largest force-gain error p the doubt counts the ridge as holding back (p = 0.25: a vehicle a third heavier
#: than believed; also the doubt with no record, and the most of it the reserve follows), the same for the drag error
#: q (the envelope's q spans -0.42..0.63: a round value inside it, not tuned), and the largest doubt kept
FIT_DOUBT_SPAN = 0.25
FIT_DOUBT_SPAN_Q = 0.5
FIT_DOUBT_MAX = 1.0
#: the thruster pushes with all the thrust it has free once the vehicle is this share of its schedule late
#: (schedule_lag), in proportion below
PUSH_LAG = 0.01
#: the swell's half period is timed between crossings of its fast part beyond this share of its recent largest
#: (d_fast_seen), on either side, and beyond SWELL_FLOOR of the thrust (swell_crossing)
SWELL_LEVEL = 0.5
SWELL_FLOOR = 0.01
#: crossings closer than this (s) are not a swell's: the envelope's fastest swell (2 s) crosses every second, and
#: the estimate's fast part under a noisy velocity crosses every few steps (2 mm/s at 100 Hz: every 0.03 s), where
#: timed as a swell it would take the share of a slower swell under it (swell_crossing)
SWELL_HALF_MIN = 0.5
#: a brake shorter than this phase of the swell (rad) keeps all of its share (rho within 3e-8 of 1 below it)
SWELL_SHORT = 1e-3
#: steps saturate here (only 0, 1 and "more" matter)
STEP_COUNT_MAX = 1000000


def controller_init(v: Vehicle, g: Gains, z_target: float, assist: int) -> tuple[int, Controller]:
    """A controller for the nominal vehicle v toward z_target (m), or the code of the first bad input."""
    code = validate_vehicle(v)
    if code == 0 and not valid_gains(g):
        code = E.GAINS
    if code == 0 and not in_depth_range(z_target):
        code = E.TARGET
    if code == 0 and not (assist == Assist.NONE or assist == Assist.THRUSTER):
        code = E.ASSIST
    if code != 0:
        return code, blank_controller()
    return 0, Controller(v.a, v.b, v.f_max, v.f_min, v.c_up, v.c_down, g.lam, g.phi, g.D, g.eta, z_target, assist,
                         Mode.CRUISE, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, v.f_max, v.c_up, v.c_down, 0.0,
                         0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, FIT_DOUBT_SPAN, 0.0, 0.0, 0.0,
                         0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)


def blank_controller() -> Controller:
    return Controller(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, Assist.NONE, Mode.CRUISE, 0, 0.0, 0.0,
                      0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                      0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                      0.0, 0.0)


def nominal(c: Controller) -> Vehicle:
    return Vehicle(c.a, c.b, c.f_max, c.f_min, c.c_up, c.c_down)


def valid_controller(c: Controller) -> bool:
    """The configuration is one controller_init can have made and the state is finite and in its range
    (a struct overwritten by firmware is refused, not run)."""
    v = nominal(c)
    g = Gains(c.lam, c.phi, c.D, c.eta)
    if validate_vehicle(v) != 0 or not valid_gains(g) or not in_depth_range(c.z_target):
        return False
    if not ((c.assist == Assist.NONE or c.assist == Assist.THRUSTER)
            and (c.mode == Mode.CRUISE or c.mode == Mode.SLOW or c.mode == Mode.BRAKE or c.mode == Mode.HOLD)):
        return False
    if not (c.steps >= 0 and c.steps <= STEP_COUNT_MAX):
        return False
    if not (math.isfinite(c.z_start) and math.isfinite(c.t_prev) and math.isfinite(c.w_prev)
            and math.isfinite(c.fb_prev) and math.isfinite(c.fb_cmd) and math.isfinite(c.ft_cmd)
            and math.isfinite(c.ft_push) and math.isfinite(c.t_start) and math.isfinite(c.sched_t)
            and math.isfinite(c.sched_z) and math.isfinite(c.sched_w) and math.isfinite(c.sched_fb)
            and math.isfinite(c.d_hat) and math.isfinite(c.d_seen) and math.isfinite(c.rate_seen)
            and math.isfinite(c.d_slow) and math.isfinite(c.d_fast_seen) and c.d_fast_seen >= 0.0
            and math.isfinite(c.help_seen) and c.help_seen >= 0.0):
        return False
    if not ((c.fast_side == -1.0 or c.fast_side == 0.0 or c.fast_side == 1.0) and math.isfinite(c.fast_flip_t)
            and math.isfinite(c.swell_half) and c.swell_half >= 0.0 and c.swell_rho >= 0.0 and c.swell_rho <= 1.0
            and math.isfinite(c.help_slow) and c.help_slow >= 0.0):
        return False
    if not (math.isfinite(c.fit_W) and c.fit_W >= 0.0 and math.isfinite(c.fit_m1) and math.isfinite(c.fit_m2)
            and math.isfinite(c.fit_my) and math.isfinite(c.fit_S11) and c.fit_S11 >= 0.0
            and math.isfinite(c.fit_S12) and math.isfinite(c.fit_S22) and c.fit_S22 >= 0.0
            and math.isfinite(c.fit_S1y) and math.isfinite(c.fit_S2y) and math.isfinite(c.fit_Syy)
            and c.fit_Syy >= 0.0 and math.isfinite(c.fit_doubt) and c.fit_doubt >= 0.0
            and c.fit_doubt <= FIT_DOUBT_MAX):
        return False
    if not (abs(c.fit_p) <= FIT_BOUND_P and abs(c.fit_q) <= FIT_BOUND_Q and abs(c.fit_p0) <= FIT_BOUND_P
            and abs(c.fit_q0) <= FIT_BOUND_Q):
        return False
    return (c.f_max_eff > 0.0 and c.f_max_eff <= c.f_max and c.c_up_eff > 0.0 and c.c_up_eff <= c.c_up
            and c.c_down_eff > 0.0 and c.c_down_eff <= c.c_down)


def controller_step(c: Controller, t: float, z: float, w: float, fb: float) -> tuple[int, Controller, float, float]:
    """One step at time t (s) from the measured depth z (m), velocity w (m/s) and engine force fb (N):
    (0, the new state, buoyancy command N, thrust command N), or (code, c unchanged, NaN, NaN)."""
    if not valid_controller(c):
        return E.CONTROLLER, c, math.nan, math.nan
    if not (math.isfinite(z) and in_depth_range(z) and math.isfinite(w) and math.isfinite(fb)):
        return E.MEASURED, c, math.nan, math.nan
    if not (math.isfinite(t) and (c.steps == 0 or t > c.t_prev)):
        return E.STEP_TIME, c, math.nan, math.nan
    n = learn(c, t, z, w, fb)
    if c.steps == 0:
        n.z_start = z
        n.t_start = t
    if c.steps == 0 or c.mode != Mode.CRUISE:
        # the schedule the thruster keeps (schedule_lag) starts where the vehicle last was not cruising: the first
        # step, or an engine's brake ahead of the zone, a brake or a hold that gives way to a new plan (a vehicle
        # knocked off its hold, a brake that slowed far more than the target needs) starts a new one from there
        n.sched_t = t
        n.sched_z = z
        n.sched_w = w
        n.sched_fb = fb
    dt = t - c.t_prev if c.steps > 0 else 0.0
    fb_cmd, ft_cmd, mode, push = command(n, t, dt, z, w, fb)
    n.mode = mode
    n.ft_push = push
    # the commands stay inside the nominal limits: the engine moving at most c_up, c_down over a step as long
    # as the last one from where it is, and within +-f_max whatever it is measured at (a force measured beyond
    # f_max is brought back at once: the force limit wins over the rate); the thruster within |f_min|
    fb_cmd = min(max(min(max(fb_cmd, fb - n.c_down * dt), fb + n.c_up * dt), -n.f_max), n.f_max)
    ft_cmd = min(max(ft_cmd, n.f_min), -n.f_min)
    n.steps = c.steps + 1 if c.steps < STEP_COUNT_MAX else STEP_COUNT_MAX
    n.t_prev = t
    n.w_prev = w
    n.fb_prev = fb
    n.fb_cmd = fb_cmd
    n.ft_cmd = ft_cmd
    return 0, n, fb_cmd, ft_cmd


def learn(c: Controller, t: float, z: float, w: float, fb: float) -> Controller:
    """What the last step taught: the model (fit), the lumped disturbance that model misses (block
    observer_step) and the engine's limits (an engine short of its command moved at its rate, or stood at its
    largest force)."""
    n = c
    if c.steps == 0:
        return n
    dt = t - c.t_prev
    tau = TAU_D_ASSIST if c.assist == Assist.THRUSTER else TAU_D
    if c.mode == Mode.BRAKE:
        tau = TAU_D_BRAKE
    if c.mode == Mode.HOLD:
        tau = TAU_D_HOLD
    n = fit(c, dt, w, fb)
    _, d_hat = B.observer_step(mass(n), drag(n), dt, tau, c.w_prev, w, c.fb_prev, fb, c.ft_cmd, c.d_hat)
    if math.isfinite(d_hat):
        n.d_hat = d_hat
        n.d_seen = max(abs(d_hat), c.d_seen * math.exp(-dt / MARGIN_MEMORY))
        # the part of the estimate an engine at its learnt rates can follow, and the largest of the rest lately:
        # the engine takes the first under the brake where it pushes toward the target, the thruster's reserve
        # must hold the second, and the help of a disturbance against the move, which the brake counts and the
        # engine leaves (help_seen). Over the estimate's start-up its rise from zero is the observer converging, and
        # the engine's part follows it at once: a current of 31 % of the thrust there from the first step was taken
        # for one the engine could not follow, and the reserve kept 29 % of the thrust back for it, fading over a
        # minute (seed 3's vehicle 3, fast corner, 5 m down: 1.074 times its reference, 1.040 without it)
        rate = min(c.c_up_eff, c.c_down_eff) * dt
        starting = t - c.t_start < OBSERVER_START * tau
        n.d_slow = d_hat if starting else c.d_slow + min(max(d_hat - c.d_slow, -rate), rate)
        n.d_fast_seen = max(abs(d_hat - n.d_slow), c.d_fast_seen * math.exp(-dt / MARGIN_MEMORY))
        # the move's direction is the brake's, from where the vehicle is (a vehicle pushed past its target and
        # brought back brakes the other way); holding at the target, what the hold sees on either side is no help
        # to a brake, and the record only decays
        s = 1.0 if c.z_target > z else -1.0
        help_now = max(-s * d_hat, 0.0) if c.mode != Mode.HOLD else 0.0
        n.help_seen = max(help_now, c.help_seen * math.exp(-dt / MARGIN_MEMORY))
        n.help_slow = max(-s * n.d_slow, 0.0) if c.mode != Mode.HOLD else 0.0
        if not starting:
            side, crossed, half = swell_crossing(c, t, d_hat - n.d_slow, n.d_fast_seen)
            n.fast_side = side
            n.fast_flip_t = crossed
            n.swell_half = half
        n.swell_rho = swell_reserve_share(n, t, s * w)
    # an engine short of its command moved at its rate, unless it met its largest force during the step: a
    # step's move is taken as the rate only once the engine is seen still moving the same way in the next
    # step (it did not stop at a limit), and an engine that stands short of its command stands at its limit
    moved = fb - c.fb_prev
    lag = c.fb_cmd - fb
    n.rate_seen = 0.0
    if lag > LAG_TOL * c.f_max:
        if moved > 1e-6 * c.c_up_eff * dt:
            if c.rate_seen > 0.0:
                n.c_up_eff = max(min(c.c_up_eff, max(c.rate_seen, moved / dt)), 1e-3 * c.c_up)
            n.rate_seen = moved / dt
        elif fb > 0.0 and moved <= 0.0:
            n.f_max_eff = max(min(c.f_max_eff, fb), 1e-3 * c.f_max)
    elif lag < -LAG_TOL * c.f_max:
        if -moved > 1e-6 * c.c_down_eff * dt:
            if c.rate_seen < 0.0:
                n.c_down_eff = max(min(c.c_down_eff, max(-c.rate_seen, -moved / dt)), 1e-3 * c.c_down)
            n.rate_seen = moved / dt
        elif fb < 0.0 and moved >= 0.0:
            n.f_max_eff = max(min(c.f_max_eff, -fb), 1e-3 * c.f_max)
    # one pump moves both ways: a rate found short of the nominal is expected short the other way too, until
    # that way is seen (a plan that reverses on the nominal rate of a slow engine overshoots)
    k = min(n.c_up_eff / c.c_up, n.c_down_eff / c.c_down)
    n.c_up_eff = min(n.c_up_eff, max(k, 1e-3) * c.c_up)
    n.c_down_eff = min(n.c_down_eff, max(k, 1e-3) * c.c_down)
    return n


def fit(c: Controller, dt: float, w: float, fb: float) -> Controller:
    """The model fit (block fit_update, fit_solve): the step's lumped force with the nominal model is linear in the
    current, the applied force and the drag; its least-squares fit over the last FIT_MEMORY seconds
    (FIT_MEMORY_ASSIST with the thruster assisting) gives the model the controller plans (buoyancy first as doubted
    raises it), brakes and holds with. Only the cruise's steps with a thrust within FIT_THRUST of f_max, beside the
    schedule's push, enter: there the applied force is the plan's and the push's (rate-limited as the engine is),
    while the brake's, the hold's and the assisting thruster's force answers the disturbance estimate, so that a
    swell would be read as a force-gain error; so does the engine's brake ahead of the zone (mode SLOW), which
    answers the foresight of slow_margin, and its steps stay out too. The ridge's anchor (fit_p0, fit_q0) is the
    nominal buoyancy first; with the thruster assisting it is the last model the record showed while each
    regressor's scatter outweighed the ridge, where that model is slicker than the nominal: re-anchored at every
    such step, the ridge steps aside and the fit tends to the record's own least squares, held by the ridge once the
    record is forgotten. The assisting thruster answers the estimate against the move, so a steady cruise runs at
    the fitted model's speed, sqrt(f_max/b) with the fitted b, and a drag read or returned toward a higher nominal
    makes the move late: the paper's vehicle 30 % slicker than believed, 300 m down against a current, stopped its
    fit at the first thrust answering the current (FIT_THRUST) with a drag 9 % high, the ridge holding the ramp's
    record back toward the nominal, and settled 1.04 times its reference; with the anchor following the record the
    fit reaches the ramp's drag first (within 1.5 %), and 1.007. A draggier learnt model, often a step against the
    move read during the ramp, is let go (holding every learnt model, in a variant that also fitted the answering
    thruster's steps, made the paper vehicle's 300 m ascents under such a step 1.05 times late). A step whose
    numbers are not finite leaves the fit as it was."""
    n = c
    assist = c.assist == Assist.THRUSTER
    if not (c.mode == Mode.CRUISE and abs(c.ft_cmd - c.ft_push) <= FIT_THRUST * c.f_max):
        return n
    d, _ = B.observer_step(c.a, c.b, dt, TAU_D, c.w_prev, w, c.fb_prev, fb, c.ft_cmd, c.d_hat)
    memory = FIT_MEMORY_ASSIST if assist else FIT_MEMORY
    W, m1, m2, my, S11, S12, S22, S1y, S2y, Syy = B.fit_update(
        c.b, c.f_max, dt, memory, c.w_prev, w, c.fb_prev, fb, c.ft_cmd, d, c.fit_W, c.fit_m1, c.fit_m2,
        c.fit_my, c.fit_S11, c.fit_S12, c.fit_S22, c.fit_S1y, c.fit_S2y, c.fit_Syy)
    r_p = FIT_RIDGE_P * FIT_PRIOR
    r_q = FIT_RIDGE_Q * FIT_PRIOR
    p, q, _, rss, P11, P12 = B.fit_solve(m1, m2, my, S11, S12, S22, S1y, S2y, Syy, r_p, r_q, c.fit_p0, c.fit_q0)
    if not (math.isfinite(W) and math.isfinite(m1) and math.isfinite(m2) and math.isfinite(my)
            and math.isfinite(S11) and math.isfinite(S12) and math.isfinite(S22) and math.isfinite(S1y)
            and math.isfinite(S2y) and math.isfinite(Syy) and math.isfinite(p) and math.isfinite(q)
            and math.isfinite(rss) and math.isfinite(P11) and math.isfinite(P12)):
        return n
    n.fit_W = W
    n.fit_m1 = m1
    n.fit_m2 = m2
    n.fit_my = my
    n.fit_S11 = max(S11, 0.0)
    n.fit_S12 = S12
    n.fit_S22 = max(S22, 0.0)
    n.fit_S1y = S1y
    n.fit_S2y = S2y
    n.fit_Syy = max(Syy, 0.0)
    n.fit_doubt = min(doubt(rss, P11, P12, r_p, r_q), FIT_DOUBT_MAX)
    # the bounds are the controller's design envelope, not the data's: a mass or a drag read beyond them is a
    # swell read as a model error (a swell of period 200 s moves the speed, and so the drag regressor, with it)
    # (p >= 1 is a mass beyond any bound: the heaviest allowed, and the drag the nominal's)
    k_a = FIT_MASS_HI
    k_b = 1.0
    if p < 1.0:
        a_fit, b_fit = B.fit_model(c.a, c.b, p, q)
        k_a = min(max(a_fit / c.a, FIT_MASS_LO), FIT_MASS_HI)
        k_b = min(max(b_fit / c.b, FIT_DRAG_LO), FIT_DRAG_HI)
    p_kept, q_kept = B.fit_errors(k_a, k_b)
    n.fit_p = p_kept
    n.fit_q = q_kept
    if assist and S11 >= r_p and S22 >= r_q:
        # each regressor's scatter outweighs the ridge: the ridge steps aside (its anchor follows the solution,
        # which then tends to the record's own least squares) where that model is slicker than the nominal, and
        # returns to that model once the record has forgotten it; to the nominal otherwise. The 2 x 2 system may
        # still be ill conditioned (a ramp's force and drag move together): the envelope's clip bounds the model
        n.fit_p0 = p_kept if k_b < 1.0 else 0.0
        n.fit_q0 = q_kept if k_b < 1.0 else 0.0
    return n


def doubt(rss: float, P11: float, P12: float, r_p: float, r_q: float) -> float:
    """The force-gain (mass) error the fit may hide, from its residual sum rss and the force-gain row (P11,
    P12) of its ridge-regularised inverse scatter (block fit_solve): a residual that persists over the whole
    record (a step, a slow swell read on a ramp) moves p by up to sqrt(rss P11); the ridge holds p back toward
    its anchor (fit_p0, fit_q0) by P11 r_p (p - p0) + P12 r_q (q - q0), counted at the envelope's spans of p and q
    (in a quasi-steady cruise the force and drag regressors move together, P12 is as large as P11, and only a
    blend of p and q is seen; an anchor learnt with the thruster assisting may lie farther from p than the
    span, so there the span is the doubt's measure, not its bound)."""
    return (math.sqrt(max(rss, 0.0) * max(P11, 0.0)) + max(P11, 0.0) * r_p * FIT_DOUBT_SPAN
            + abs(P12) * r_q * FIT_DOUBT_SPAN_Q)


def mass(c: Controller) -> float:
    """The model's mass plus added mass (kg): the nominal, corrected by the fit (block fit_model)."""
    a_fit, _ = B.fit_model(c.a, c.b, c.fit_p, c.fit_q)
    return a_fit


def brake_mass(c: Controller) -> float:
    """The mass the brake stops (kg): the fitted one; with the thruster assisting, at least the nominal where the
    fit's doubt (fit_doubt) reaches from the fitted mass up to it. The assisting thruster answers the disturbance
    estimate, so its steps are left out of the fit (fit), which then rests on fewer, and a disturbance read as
    a lighter vehicle would brake late and overshoot: a step toward the target during the ramp up, read as a
    vehicle 25 % lighter, passed the target by 1 m trusting the fitted mass; a swell, by 2.4-2.6 cm. A fit that
    has seen the mass and explains the record brakes on it: a vehicle 20 % lighter than the nominal, braked as
    the nominal, arrived 1.156 times its reference. A heavier reading brakes early, which the brake
    (brake_command) eases off again. Buoyancy first the same while the doubt is below its cap FIT_DOUBT_SPAN,
    where the reserve follows the rule (brake_reserve): a 180 s swell turning during the ramp down of the
    paper's dive, read as a vehicle 24 % lighter with a doubt of 0.2, passed the target by 1.83 cm braking on
    the fitted mass with 17 % in reserve. Where the residual holds the doubt at its cap, the fitted mass with
    BRAKE_RESERVE, which covers a mass 30 % heavier (the doubted mass there too made 4 and 2 more of the matrix
    seeds 1 and 3 late, the vehicle lighter than the nominal braked as the nominal)."""
    if c.assist == Assist.THRUSTER or c.fit_doubt < FIT_DOUBT_SPAN:
        a_brake, _ = B.fit_model(c.a, c.b, max(c.fit_p, min(c.fit_p + c.fit_doubt, 0.0)), c.fit_q)
        return a_brake
    return mass(c)


def drag(c: Controller) -> float:
    """The model's quadratic heave damping (kg/m): the nominal, corrected by the fit (block fit_model)."""
    _, b_fit = B.fit_model(c.a, c.b, c.fit_p, c.fit_q)
    return b_fit


def swell_crossing(c: Controller, t: float, fast: float, fast_seen: float) -> tuple[float, float, float]:
    """The swell's half period from the estimate's fast part fast (N, d_hat - d_slow) at time t (s): the time
    between its last two crossings from beyond SWELL_LEVEL of its recent largest (fast_seen, N) on one side to
    beyond it on the other; (side, time of the last crossing, half period). A step's fast part rises once and
    fades as the engine's part catches up: it crosses to no second side, and a move with no swell keeps the
    whole reserve. A crossing sooner than SWELL_HALF_MIN after the last is noise: it leaves no side and no half
    period (the whole share), and a swell is timed again from its next two crossings."""
    level = max(SWELL_LEVEL * fast_seen, SWELL_FLOOR * abs(c.f_min))
    side = 0.0
    if fast > level:
        side = 1.0
    if fast < -level:
        side = -1.0
    if side == 0.0 or side == c.fast_side:
        return c.fast_side, c.fast_flip_t, c.swell_half
    if c.fast_side == 0.0:
        return side, t, c.swell_half  # the first crossing since the start (or since noise): nothing to time yet
    if t - c.fast_flip_t < SWELL_HALF_MIN:
        return 0.0, t, 0.0  # noise: as if nothing had crossed, so that no later crossing is timed from this one
    return side, t, t - c.fast_flip_t


def swell_reserve_share(c: Controller, t: float, ws: float) -> float:
    """The share of a swell's force the brake keeps in reserve at time t (s) and the speed ws (m/s) toward the
    target: over a brake of T seconds a swell of half period h adds at most rho(pi T / h) of what a constant
    force of its amplitude would to the distance the brake needs (block swell_bound: its push turns before it
    adds up). T is the least time the thruster's brake from ws on all the thrust can take (block brake_time_lo:
    the deceleration at its start, drag included, held; an engine braking beside it shortens the brake, and the
    share is then a little short of the bound's); h is at least the time since the
    last crossing (a swell that has died away is slow). All of it (1) before a swell is timed, and at rest."""
    if not (c.swell_half > 0.0 and ws > 0.0):
        return 1.0
    half = max(c.swell_half, t - c.fast_flip_t)
    t_brake = B.brake_time_lo(mass(c), drag(c), ws, abs(c.f_min))
    x = math.pi * t_brake / half
    if not (x > SWELL_SHORT):
        return 1.0
    rho = B.swell_bound(x)
    return min(max(rho, 0.0), 1.0) if math.isfinite(rho) else 1.0


def brake_reserve(c: Controller) -> float:
    """The share of the thrust the brake keeps back for what the model misses (the plans': plan_reserve):
    BRAKE_RESERVE_SURE plus BRAKE_RESERVE_DOUBT of the mass error the fit may hide (fit_doubt: a vehicle heavier
    than its fit needs that much more force to stop in the same distance), joined to the share of what the engine
    cannot take from the brake: the part of the estimate faster than the engine's learnt rates follow (d_fast_seen;
    the engine takes the rest toward the target while the thruster brakes) and the help of a disturbance against
    the move (help_seen), which may go: a swell that turns against the brake takes that share from it (measured: a
    swell of 46 % of the thrust passed the target by 2.2 cm with a fifth of the thrust in reserve; one of 31 % on a
    plant 20 % heavier than believed, by 2.4 cm with 0.8 of the swell's share, 2.1 cm with 0.9). Counting what the
    engine can follow but leaving out the help that may go, a 200 s swell of a weak thruster passed by 4.9 cm. The
    two shares join as the root of their squares: a mass the fit misreads and a swell against the brake come from
    unrelated causes and rarely at their worst together (their sum made the matrix's seeds 1 and 3 late in 56 and
    47 of 400 scenarios, against 36 and 33; the larger of the two let a 20 % heavier vehicle under a swell of 31 %
    of the thrust pass its target by 2.7 cm: seed 3's "vehicle 3 slow sin10 1 m"). Buoyancy first, the same root of
    squares within BRAKE_RESERVE_FLOOR..BRAKE_RESERVE while the fit's doubt is below its cap FIT_DOUBT_SPAN (it
    falls below with the first steps of record; its residual can hold it there), and BRAKE_RESERVE at the cap. The
    mass's share is at most BRAKE_RESERVE_FLOOR, so above the floor it is the swell's share that raises the
    reserve; the estimate's time constant there (TAU_D) sees a third of a 10 s swell, and at the cap the rule let
    that 1 m dive pass its target by 3.6 cm without the floor, by 2.1 cm with it. Without the floor a fit wrong by
    9 % with a doubt of 0.04 (a slow swell read on the ramp) kept 7 % and passed the paper dive's target by 1.43
    cm; 15 % left 1.02 cm, 20 % 0.44 cm (0.2 cm with BRAKE_RESERVE alone; matrix seeds 1-5: 1851 of 2000 hold every
    bar, against 1831; a reserve rising with the doubt from 20 % to 30 %, on the doubted mass: 361 and 356 of seeds
    1 and 3, against 368 and 358)."""
    return reserve_rule(c, reserve_for_swell(c))


def plan_reserve(c: Controller) -> float:
    """The share of the thrust the plans (cruise) keep back from their brake: brake_reserve without the share for
    the help of a disturbance against the move (help_seen). The plan's brake does not count that help (with the
    thruster assisting, the thruster takes the estimate against the move and the plan sees none; buoyancy first,
    the plan's brake is the thrust alone), so the help's going takes nothing from the plan's brake; the brake
    itself counts the help (brake_thrust) and keeps the share for it. (The plan's margin for a disturbance that
    may turn against its brake stays: cruise.) With the share kept in the plan too, a 40 m ascent against a
    current, the plant 30 % draggier than believed (the estimate takes the drag), kept half the thrust back,
    ramped the engine down 13 m out and coasted; with the thruster assisting, seeds 1 and 3 hold every bar in 755
    of 800 scenarios against 749; buoyancy first the same scenarios fail as before. Of a swell, the brake's share
    over the brake (swell_kept), as the brake keeps it; the plan's margin keeps the whole swell (cut there too, seed
    1's 40 m ascent of vehicle 1 under a 2 s swell arrived 1.029 times its reference, 1.019 without)."""
    return reserve_rule(c, swell_share(c, swell_kept(c) * c.d_fast_seen))


def reserve_rule(c: Controller, for_swell: float) -> float:
    """brake_reserve's rule, from the swell's share for_swell (of the thrust) and the fit's doubt."""
    for_mass = BRAKE_RESERVE_SURE + BRAKE_RESERVE_DOUBT * doubt_share(c)
    r = math.sqrt(for_mass * for_mass + for_swell * for_swell)
    if c.assist != Assist.THRUSTER:
        if c.fit_doubt >= FIT_DOUBT_SPAN:
            return BRAKE_RESERVE
        return min(max(r, BRAKE_RESERVE_FLOOR), BRAKE_RESERVE)
    return min(r, BRAKE_RESERVE_MAX)


def reserve_for_swell(c: Controller) -> float:
    """The share of the thrust brake_reserve keeps for what the engine cannot take from the brake: the part of the
    estimate faster than its learnt rates follow (d_fast_seen) and the help of a disturbance against the move that
    may go (help_seen). Of a swell, only what it can add up to over the brake (swell_rho: a 2 s swell under a brake
    of several seconds turns before its push adds up), but all the help the engine's part of the estimate gives (a
    current, a slow swell: help_slow), which stays over the brake; and only where the brake stops a mass above the
    fitted one (brake_mass: the fit reads the vehicle lighter than believed, and the brake stops the nominal or the
    doubt's heavier one), whose margin covers a mass the fit misreads. Where the brake stops the fitted mass, the
    swell's whole share is the margin for the mass the fit may still hide: on a plant 20 % heavier than believed
    (its engine 10 % weaker, 20 % slower) under a 10 s swell of 31 % of its thrust, read 9 % heavier with the doubt
    at its cap, a 5 m dive braked on the shared reserve passed its target by 15.7 cm (seed 3's "vehicle 3 slow sin10
    5 m"), by 9.3 cm with half the swell's share kept. Measured on the matrix with the thruster assisting (seeds
    1-5, the plans' reserve keeping the same share): three more scenarios hold every bar (light, draggy and fast
    plants under 2 s swells, 1.03-1.07 times their reference before), none lost, the worst overshoot the same."""
    whole = max(c.d_fast_seen, c.help_seen)
    return swell_share(c, max(swell_kept(c) * whole, min(c.help_slow, whole)))


def swell_kept(c: Controller) -> float:
    """The share of a swell's force the brake and the plans keep for it (swell_rho where the brake stops a mass
    above the fitted one, all of it elsewhere: reserve_for_swell)."""
    return c.swell_rho if brake_mass(c) > mass(c) else 1.0


def swell_share(c: Controller, force: float) -> float:
    """The reserve's share (of the thrust) for a force (N) the engine cannot take from the brake."""
    return BRAKE_RESERVE_SWELL * force / abs(c.f_min)


def brake_due(c: Controller, z: float) -> float:
    """The thrust (N) at which the brake starts: (1 - reserve) of the thrust, less the reserve's share of a
    disturbance against the move. Such a disturbance brakes too, so the stopping force is the thrust plus its
    help, and a mass the model misses asks for a share of that whole force: the reserve is kept on the whole
    (a vehicle 16 % heavier than believed, braked by a thruster with a current of 40 % of its force helping,
    passed the target by 11 cm with the reserve kept on the thrust alone)."""
    s = 1.0 if c.z_target > z else -1.0
    r = brake_reserve(c)
    return max((1.0 - r) * abs(c.f_min) - r * max(-s * c.d_hat, 0.0), 0.0)


def brake_due_shared(c: Controller, z: float, w: float, fb: float) -> float:
    """brake_due raised by the brake the engine can add beside the thruster (engine_brake): the peak of a ramp
    against the move at its learnt rate and back within the time to the target at the present speed (block
    engine_reach), at most its force, covers the mass's part of the thrust's reserve (brake_reserve less
    reserve_for_swell; the swell's part, for a swell faster than the engine follows, is the thruster's, but see
    below for the assist), up to all the thrust. Buoyancy first not within the hold zone, where the move ends and a
    1 m dive of a plant 20 % heavier than believed under a 10 s swell of 31 % of its thrust passed its target by
    2.65 cm on the thrust alone; nor needed there, where the cruise thrust bar counts nothing. Measured on the
    matrix (seeds 1-5, buoyancy first): 1,921 of 2,000 hold every bar, against 1,876 with the engine braking (to the
    zone's edge) but the brake due as before and 1,851 before, with the engine neutral; covering the swell's share
    too passed a 1,000 m target by 4.7 cm. With the thruster assisting the share counts within the zone too: its bar
    is the plan braking with all the thrust, and a short move is all zone (a 1 m ascent of a thruster of 0.22 f_max,
    no disturbance, 1.058 times its reference on the thrust's reserve, 1.033 with the engine covering it); seeds 1-5
    at that change: 1,900 of 2,000 against 1,887, none past 1 cm.

    With the thruster assisting, the reach left beyond the mass's part covers the swell's part too: all of it where the
    rest holds it, none where the rest holds less than half of it, and between, twice the rest less the part, so that
    the due thrust moves with the reach and not by the whole part at once. The brake is then due later, on up to all the
    thrust; as the engine ramps in, the thruster eases by its brake (thruster_due) and has its reserve again for a swell
    that turns against the brake. Seed 1's vehicle 2 (an engine of 4.6 times its thrust, ramping against a dive at 1.7
    N/s) under a 10 s swell of 46 % of the thrust started its brake 0.66 m out on 57 % of the thrust, the engine taking
    the thruster's place once ramped, and settled a 5 m dive 1.066 times its reference; then 0.45 m out, 0.978 (0.51 m
    and 0.966 since the plans' margin is only the part of the estimate the engine cannot follow, cruise). A slow
    engine's few newtons beside a strong thruster are not there when the swell turns early in a short brake: covering
    half the rest of the reach, up to the swell's part, passed seed 3's 1 m dive of a plant 20 % heavier than believed
    under a swell of 31 % of its thrust by 2.13 cm, all of it by 2.27 cm (1.98 cm before and with the ramp, 1.37 cm
    since the plans' margin changed). Covering the whole part once the rest holds it, and none below, flipped the due
    thrust by the whole part from one step to the next as the reach moved about that bound: the thrust command jumped
    between all and none 20 times in a quarter of a second (seed 1's vehicle 2, fast, under a 2 s swell); so ramped, 2
    or 3 times in the move, as before. Seeds 1-5 assisted at that change: 1,972 of 2,000 hold every bar, against 1,947,
    none lost."""
    due = brake_due(c, z)
    if in_end_zone(c, z) and c.assist != Assist.THRUSTER:
        return due
    s = 1.0 if c.z_target > z else -1.0
    ws = s * w
    dist = s * (c.z_target - z)
    if not (ws > 0.0 and dist > 0.0):
        return due
    fall, rise = engine_rates(c, s)
    base = engine_base(c, s)
    t_turn = max(s * (fb - base), 0.0) / fall  # an engine still pushing toward the target turns first
    reach = min(B.engine_reach(fall, rise, max(dist / ws - t_turn, 0.0)), max(c.f_max_eff - abs(base), 0.0))
    r = brake_reserve(c)
    swell = reserve_for_swell(c)
    for_mass = max(r - swell, 0.0) * abs(c.f_min)
    cover = min(reach, for_mass)
    if c.assist == Assist.THRUSTER:
        for_swell = min(r, swell) * abs(c.f_min)
        cover = cover + min(max(2.0 * (reach - cover) - for_swell, 0.0), for_swell)
    return min(due + cover, abs(c.f_min))


def thruster_due(c: Controller, z: float, w: float, fb: float) -> float:
    """The thrust (N) the thruster's share of the brake is held on (and the brake starts at): the due thrust
    (brake_due_shared) less what the engine at fb N already brakes with (engine_help)."""
    s = 1.0 if c.z_target > z else -1.0
    return max(brake_due_shared(c, z, w, fb) - engine_help(c, s, fb), 0.0)


def engine_rates(c: Controller, s: float) -> tuple[float, float]:
    """The engine's learnt rates (N/s) along a move of direction s: its force along the move falling (ramping
    down, and on past neutral against the move) and rising. The rates are the world's (f_b rising, falling);
    the planner's ascent is the mirror image of a descent, whose force toward the target rises as f_b falls:
    for an ascent they swap."""
    if s > 0.0:
        return c.c_down_eff, c.c_up_eff
    return c.c_up_eff, c.c_down_eff


def engine_base(c: Controller, s: float) -> float:
    """The engine's force under the brake before it brakes (N): neutral, or cancelling a disturbance toward the
    target (-d_hat). A disturbance against the move is braking already, and an engine driven to cancel it would
    push toward the target with the force the thruster then has to brake (measured: 3.6 cm past the target on an
    ascent against a current of half the thrust)."""
    return s * min(-s * c.d_hat, 0.0)


def hold_zone(c: Controller) -> float:
    return max(HOLD_ZONE, HOLD_ZONE_FRACTION * abs(c.z_target - c.z_start))


def in_end_zone(c: Controller, z: float) -> bool:
    """Whether the vehicle is at the end of its move: within the hold zone (hold_zone, a thousandth of it kept
    inside), where buoyancy first lets the thruster keep the schedule too. The end of a short move is all of
    it (a 1 m move starts at the zone's edge), and there the engine's rate is all a plan has: a swell rising
    against a 1 m ascent at a third of a slow engine's rate made the move 1.15 times later than the plan with
    f_max - D, which lowers the force and not the rate. There, buoyancy first, the engine's brake no longer
    counts as the thrust's reserve (brake_due_shared)."""
    return abs(c.z_target - z) <= (1.0 - ZONE_INSIDE) * hold_zone(c)


def command(c: Controller, t: float, dt: float, z: float, w: float, fb: float) -> tuple[float, float, int, float]:
    """(buoyancy command, thrust command, mode, the thrust's schedule push) for this step, from the mode the
    last step left. Buoyancy first outside the hold zone, the engine's brake ahead of the zone (SLOW,
    slow_command) starts once its foresight (slow_margin) finds SLOW_DUE of the engine's range, ramped from now,
    just short, and gives way to the thruster's brake at the zone's edge, or where the engine cannot do it even
    with the thrust's reserve in the zone and the thrust is due. The brake starts when the stop asks for its due
    thrust against the move, as it ends when the stop asks for less, or at the target: a stop asking for thrust
    toward the target (a disturbance against the move braking more than it needs) stays with the plan; counted
    by its size, a 40 m ascent against a current started the brake, left it and started it again at every step
    for 0.6 s."""
    s = 1.0 if c.z_target > z else -1.0
    mode = c.mode
    if mode == Mode.HOLD and abs(z - c.z_target) > hold_zone(c):
        mode = Mode.CRUISE  # pushed far off: plan again
    if mode == Mode.CRUISE:
        fb_cmd, ft_cmd, braking, push = cruise(c, t, dt, z, w, fb)
        if (engine_leads(c, z) and s * w > 0.0 and engine_range(c, s) > 0.0
                and slow_margin(c, z, w, fb, SLOW_DUE * engine_range(c, s)) < 0.0):
            mode = Mode.SLOW  # SLOW_DUE of the engine's range, ramped from now, has just fallen short
        if mode == Mode.CRUISE and braking:
            ft_brake, stopping = brake_thrust(c, z, w, fb)
            if not stopping:
                mode = Mode.HOLD
            elif -s * ft_brake >= thruster_due(c, z, w, fb) or abs(z - c.z_target) <= REPLAN_MIN:
                mode = Mode.BRAKE
        if mode == Mode.CRUISE:
            return fb_cmd, ft_cmd, mode, push
    if mode == Mode.SLOW:
        fb_cmd, ft_cmd, mode, push = slow_command(c, t, dt, z, w, fb)
        if mode != Mode.BRAKE:
            return fb_cmd, ft_cmd, mode, push
    if mode == Mode.BRAKE:
        ft_brake, stopping = brake_thrust(c, z, w, fb)
        if (stopping and -s * ft_brake < BRAKE_EXIT * thruster_due(c, z, w, fb)
                and s * (fb + c.d_hat) <= NEUTRAL * c.f_max and engine_help(c, s, fb) <= NEUTRAL * c.f_max
                and abs(z - c.z_target) > REPLAN_MIN):
            # the engine is neutral and the vehicle has slowed far more than the target needs (drag, an early
            # brake, a current against the move that brakes more than the stop needs: a stopping thrust toward
            # the target, which is less than any thrust the brake is due at) while still off: plan again (not
            # before the engine is neutral: raising it again would chatter; not at the target: the brake ends
            # there, stopped, and the hold takes over)
            fb_cmd, ft_cmd, braking, push = cruise(c, t, dt, z, w, fb)
            if not braking:
                return fb_cmd, ft_cmd, Mode.CRUISE, push
        if stopping:
            ft_stop = ft_brake
            if engine_leads(c, z):
                ft_stop = brake_ahead(c, z, w, fb, ft_brake)
            ft_brake = brake_command(c, z, w, fb, ft_stop)
            # the engine takes the disturbance over from the thruster where that helps the brake (engine_base)
            # and brakes beside it, as far as it can ramp back from before the hold (engine_brake)
            base = engine_base(c, s)
            return base - s * engine_brake(c, z, w, fb, base), ft_brake, mode, 0.0
        mode = Mode.HOLD
    e = z - c.z_target
    _, run_on = B.brake_stop(brake_mass(c), drag(c), c.f_min, abs(w))
    if w != 0.0 and e * w >= 0.0 and abs(e) + run_on > EXCURSION:
        # moving away from the target and bound to end farther than the excursion allowed even under all the
        # thrust (run_on: block brake_stop): stop it with all the thrust (the hold's gentler law would let it
        # run on), then hold
        return -c.d_hat, c.f_min if w > 0.0 else -c.f_min, mode, 0.0
    ft_hold = B.hold_thrust(mass(c), drag(c), hold_rate(c, z, w), z, w, c.z_target, fb, c.d_hat)
    return -c.d_hat, ft_hold, mode, 0.0


def slow_command(c: Controller, t: float, dt: float, z: float, w: float,
                 fb: float) -> tuple[float, float, int, float]:
    """The engine's brake ahead of the hold zone (mode SLOW), as command returns it: (buoyancy command, thrust
    command, mode, push), the mode BRAKE (the commands then command's brake's) at the zone's edge, or where the
    engine cannot stop the vehicle in time even with the thrust's reserve in the zone (slow_margin at its whole
    range) and the thrust is due as the cruise's brake is due; CRUISE (a new plan) when the vehicle has stopped
    short, or when none of the engine's brake is needed any more and the engine is back at its base. Otherwise
    the engine ramps toward all its range while its due share (SLOW_DUE) falls short (as it does from the step
    the mode starts: the last tenth catches up with the step's delay and what the model misses), toward the due
    share while its present brake falls short, holds its present brake while that suffices and ramps back while
    none is needed; within what it can ramp back from to the thrust by the zone's edge (engine_back), the
    thruster off."""
    s = 1.0 if c.z_target > z else -1.0
    most = engine_range(c, s)
    ft_brake, stopping = brake_thrust(c, z, w, fb)
    if (not engine_leads(c, z) or abs(c.z_target - z) <= hold_zone(c)
            or (stopping and -s * ft_brake >= thruster_due(c, z, w, fb)
                and slow_margin(c, z, w, fb, most) + abs(c.f_min) - brake_due(c, z) < 0.0)):
        return 0.0, 0.0, Mode.BRAKE, 0.0
    if not (s * w > 0.0):
        fb_cmd, ft_cmd, _, push = cruise(c, t, dt, z, w, fb)  # stopped short: plan again
        return fb_cmd, ft_cmd, Mode.CRUISE, push
    now = min(max(-s * (fb - engine_base(c, s)), 0.0), most)
    due = SLOW_DUE * most
    brake = now
    if slow_margin(c, z, w, fb, due) < 0.0:
        brake = most
    elif slow_margin(c, z, w, fb, now) < 0.0:
        brake = due
    elif slow_margin(c, z, w, fb, 0.0) >= 0.0:
        if now <= NEUTRAL * c.f_max:
            # slowed so far that the zone's brake alone stops it, the engine back at its base: plan again
            fb_cmd, ft_cmd, _, push = cruise(c, t, dt, z, w, fb)
            return fb_cmd, ft_cmd, Mode.CRUISE, push
        brake = 0.0
    return engine_base(c, s) - s * min(brake, engine_back(c, z, w)), 0.0, Mode.SLOW, 0.0


def hold_rate(c: Controller, z: float, w: float) -> float:
    """The hold's rate: the gains' lambda, or less where the thrust that lambda asks for (a lambda^2 |e| for
    the error, 2 a lambda |w| for the speed: block hold_rate_bounds) would exceed what the thruster has beyond
    its reserve: a weak thruster holds with a slower, unsaturated loop instead of a bang-bang limit cycle."""
    f_hold = (1.0 - brake_reserve(c)) * abs(c.f_min)
    lam_e, lam_w = B.hold_rate_bounds(mass(c), f_hold, max(abs(z - c.z_target), 1e-6), max(abs(w), 1e-9))
    return min(min(c.lam, lam_e), lam_w)


def brake_thrust(c: Controller, z: float, w: float, fb: float) -> tuple[float, bool]:
    """The thrust that stops the vehicle at the target under a constant total force (block stop_force), the
    engine's force (its push fading as it ramps down: engine_push) and the disturbance estimate counted; (0,
    False) when it is not moving toward the target."""
    s = 1.0 if c.z_target > z else -1.0
    dist = s * (c.z_target - z)
    ws = s * w
    if not (ws > 0.0):
        return 0.0, False
    if not (dist > 0.0):
        return -s * abs(c.f_min), True  # at or past the target and still moving on: all the thrust
    F = B.stop_force(brake_mass(c), drag(c), ws, dist)
    if s * c.d_hat > 0.0:
        # a disturbance toward the target: under the brake the engine ramps to cancel it (-d_hat, command), so
        # what pushes on is the net force fb + d_hat, fading as the engine ramps (counted as a constant d_hat
        # beside an engine fading to neutral, a 5 m ascent with a current helping braked 4.8 m out for 32 s and
        # stopped 2.9 m short)
        return -s * F - engine_push(c, s, fb + c.d_hat, ws, dist), True
    return -s * F - engine_push(c, s, fb, ws, dist) - c.d_hat, True


def engine_leads(c: Controller, z: float) -> bool:
    """Buoyancy first outside the hold zone, where the cruise thrust bar counts the thruster's every newton
    second: the brake is the engine's as far as it goes (brake_ahead, engine_brake)."""
    return c.assist != Assist.THRUSTER and not in_end_zone(c, z)


def brake_ahead(c: Controller, z: float, w: float, fb: float, ft_stop: float) -> float:
    """Buoyancy first, outside the hold zone: the stop's thrust (ft_stop, brake_thrust's) with the engine counted
    as it ramps, at its learnt rate, from its present force to the brake it is commanded to (engine_brake), the
    ramp's part over the stop counted as block engine_fade counts a fading push. Counted at its present force,
    the engine's brake was the thruster's until the engine had ramped to it, and that hand-over was thrust
    spent in the cruise (0.2 N s over a 6 s ramp on a weak thruster). A disturbance toward the target is
    counted with the engine, which ramps to cancel it (as brake_thrust counts it). The thrust's reserve takes the
    ramp's shortfall should the stop need it. Measured on the matrix (seeds 1-5, buoyancy first): every bar held in
    1,953 of 2,000 (1,947 before, none lost), and 1,684 held with the cruise's thrust within 0.05 N s, no allowance
    for the plan's own brake there (1,604; seed 1: 363 of 400 against 324)."""
    s = 1.0 if c.z_target > z else -1.0
    ws = s * w
    dist = s * (c.z_target - z)
    if not (ws > 0.0 and dist > 0.0):
        return ft_stop
    toward = c.d_hat if s * c.d_hat > 0.0 else 0.0  # the part of the estimate the engine ramps to cancel
    level = -engine_brake(c, z, w, fb, engine_base(c, s))  # the engine's brake along the move, beyond that
    now = s * (fb + toward)
    if not (now > level):
        return ft_stop
    # the ramp from now down to level fades over the stop as a push of now - level fades to neutral
    counted = level + s * engine_push(c, s, s * (now - level), ws, dist)
    F = B.stop_force(brake_mass(c), drag(c), ws, dist)
    return -s * F - s * counted - (c.d_hat - toward)


def engine_range(c: Controller, s: float) -> float:
    """What the engine's force range leaves it to brake with against the move beyond its base (engine_base), N."""
    return max(c.f_max_eff - abs(engine_base(c, s)), 0.0)


def slow_margin(c: Controller, z: float, w: float, fb: float, brake: float) -> float:
    """Buoyancy first outside the hold zone: by how much (N) the zone's brake would stop the vehicle within the
    zone, were the engine to ramp now at its learnt rate from its present brake (against the move beyond its base,
    engine_help) to ``brake`` and hold it there until the vehicle reaches the zone's edge (engine_stop: the speed
    there); the zone's brake is the due thrust (brake_due) and the engine's brake as far as the zone's brake keeps
    it (at most the thrust, and what it can ramp back from by the stop: engine_brake), with a disturbance against
    the move braking too, against the constant force that stops from the edge's speed within the zone (block
    stop_force). Negative: the vehicle would reach the zone too fast for it."""
    s = 1.0 if c.z_target > z else -1.0
    ws = s * w
    dist = s * (c.z_target - z)
    zone = hold_zone(c)
    if not (ws > 0.0 and dist > zone):
        return 0.0
    help = max(-s * c.d_hat, 0.0)
    now = -s * (fb - engine_base(c, s))  # its brake beyond its base now (less than none: it still pushes)
    edge, reached = engine_stop(c, s, ws, dist - zone, now, brake, help)
    if not (edge > 0.0):
        return brake + help + brake_due(c, z)  # stopped before the zone
    _, back = engine_rates(c, s)
    kept = min(min(reached, abs(c.f_min)), back * zone / edge)
    return brake_due(c, z) + kept + help - B.stop_force(brake_mass(c), drag(c), edge, zone)


def engine_back(c: Controller, z: float, w: float) -> float:
    """The most the engine brakes with outside the hold zone (N, beyond its base): what it can ramp back from to
    the thrust by the zone's edge at the present speed, at its learnt rate (engine_brake's bound there too: within
    the zone the thruster holds against what the engine still brakes with as it ramps back)."""
    s = 1.0 if c.z_target > z else -1.0
    return back_limit(c, s, abs(c.z_target - z) - hold_zone(c), s * w)


def back_limit(c: Controller, s: float, reach: float, ws: float) -> float:
    """engine_back's bound (N) reach m short of the zone's edge at the speed ws m/s toward the target: the thrust,
    and what the engine ramps back at its learnt rate in the time the vehicle takes to get there."""
    _, back = engine_rates(c, s)
    return abs(c.f_min) + back * max(reach, 0.0) / max(ws, 1e-9)


def engine_stop(c: Controller, s: float, ws: float, reach: float, now: float, brake: float,
                help: float) -> tuple[float, float]:
    """(The speed, m/s, at which the vehicle covers reach, m, toward the target from the speed ws, m/s, and the
    engine's brake there, N), the engine ramping at its learnt rate from the brake now (N, against the move beyond
    its base; less than none: it pushes) to brake and holding it, a disturbance against the move braking with help
    (N), the fitted mass and drag; (0, 0) if it stops before. The heave dynamics a w' = -E(t) - help - b w^2 (eq. 2)
    over SLOW_STEPS equal steps of the distance, each solved exactly with the force held (block brake_speed:
    stable whatever the step's length against the drag's a/(2b), where RK4 in the distance was not over a 1,000 m
    move), the force taken at the step's middle in time and the step's time from its mean speed (a predictor and
    a corrector)."""
    fall, back = engine_rates(c, s)
    rate = fall if brake >= now else back
    span = abs(brake - now)
    sgn = 1.0 if brake >= now else -1.0
    a = brake_mass(c)
    b = drag(c)
    h = reach / SLOW_STEPS
    w0 = ws
    t = 0.0
    for i in range(SLOW_STEPS):
        # the brake held within what the engine can ramp back from to the thrust by the zone's edge at the speed
        # foreseen there, as the controller will hold it (engine_back); a brake beyond that already is counted as
        # held, where the controller ramps it back at its rate (slightly kind to the foresight, and rare: the
        # engine braking beyond the thrust near the zone's edge)
        cap = max(back_limit(c, s, reach - i * h, w0), now)
        tau = h / w0  # the step's time at its first speed, then at its mean speed
        w1 = slow_step(a, b, h, w0, min(now + sgn * min(rate * (t + 0.5 * tau), span), cap) + help)
        tau = 2.0 * h / (w0 + w1)
        w1 = slow_step(a, b, h, w0, min(now + sgn * min(rate * (t + 0.5 * tau), span), cap) + help)
        if not (w1 > 0.0):
            return 0.0, 0.0
        t = t + 2.0 * h / (w0 + w1)
        w0 = w1
    return w0, now + sgn * min(rate * t, span)


def slow_step(a: float, b: float, h: float, w0: float, force: float) -> float:
    """engine_stop's step: the speed (m/s) h m on from w0 under the constant braking force (N) and the drag (block
    brake_speed), 0 if it stops before."""
    u = B.brake_speed(a, b, w0, force, h)
    return math.sqrt(u) if u > 0.0 else 0.0


def engine_push(c: Controller, s: float, fb: float, ws: float, dist: float) -> float:
    """The engine's force (N) the brake counts: a push toward the target ramps to neutral under the brake (at
    the rate learnt, in t_e), and what it does over the stop is its work over the distance, the constant E0 g of
    block engine_fade (r = t_e over the stop's time 2 dist/ws at constant deceleration); a force against the move
    is counted as it is (the engine braking, engine_brake, or holding against the estimate: as it ramps, the next
    step counts it again)."""
    E0 = max(s * fb, 0.0)
    if not (E0 > 0.0):
        return fb
    rate, _ = engine_rates(c, s)
    r = (E0 / rate) / (2.0 * dist / ws)
    if not (r > 0.0):
        return 0.0  # a push too small to last a representable time
    g_short, g_long = B.engine_fade(r)
    g = g_short if r <= 1.0 else g_long
    return s * E0 * g


def engine_help(c: Controller, s: float, fb: float) -> float:
    """What the engine at fb N brakes with (N): its force against the move (direction s) beyond cancelling a
    disturbance toward the target."""
    return max(-s * fb - max(s * c.d_hat, 0.0), 0.0)


def engine_brake(c: Controller, z: float, w: float, fb: float, fb_base: float) -> float:
    """How far (N) the engine brakes against the move under the brake, beyond fb_base (neutral, or cancelling a
    disturbance toward the target): at most what it can ramp back from, at its learnt rate, in the time the
    vehicle would reach the target at its present speed, at most what its force range leaves beyond fb_base, at
    most the thrust (the vehicle's last approach is slow, and the hold's thruster holds against what the engine
    still brakes with as it ramps back; buoyancy first outside the hold zone, beyond the thrust by what the engine
    can ramp back from by the zone's edge: capped at the thrust, an engine that could brake more left the thruster
    a top-up of 4-5 mN for 50 s outside the zone, 0.24 N s, and seeds 1-5 of the matrix held the cruise's thrust
    within 0.05 N s in 1,684 of 2,000 scenarios against 1,723 now, the verdict unchanged), and at most the stop's
    thrust for the thruster alone, eased as the brake eases (BRAKE_GAIN) where that is less than the due one: the
    thruster's share falls by as much (brake_command). The paper's plan brakes with the
    engine neutral (its segment 5), and so spends 70 N s of thrust outside the cruise zone where a weak thruster
    brakes a 40 m dive from 25 m out; the controller with the engine neutral under the brake spent 66 N s there,
    with the engine braking beside the thruster 0.2 N s (test_the_engine_brakes_beside_a_weak_thruster)."""
    s = 1.0 if c.z_target > z else -1.0
    ws = s * w
    dist = s * (c.z_target - z)
    if not (ws > 0.0 and dist > 0.0):
        return 0.0
    _, back = engine_rates(c, s)
    ft_alone, stopping = brake_thrust(c, z, w, fb_base)
    if not stopping:
        return 0.0
    T_alone = -s * ft_alone
    eased = T_alone + BRAKE_GAIN * min(T_alone - brake_due_shared(c, z, w, fb), 0.0)
    most = abs(c.f_min)
    if engine_leads(c, z):
        # buoyancy first outside the hold zone, more than the thrust as far as the engine can ramp back by the
        # zone's edge: a brake the engine caps at the thrust leaves the thruster the rest, in the cruise
        most = most + back * max(dist - hold_zone(c), 0.0) / ws
    return max(min(min(min(back * dist / ws, c.f_max_eff - abs(fb_base)), most), eased), 0.0)


def brake_command(c: Controller, z: float, w: float, fb: float, ft_stop: float) -> float:
    """The brake's thrust (N) from the thrust that stops at the target (brake_thrust): that thrust plus BRAKE_GAIN
    times its excess over the thruster's due share (thruster_due: the due thrust less what the engine at fb N
    brakes with; only its shortfall while the engine still pushes toward the target), never pushing toward the
    target while the stop asks for a brake. A constant stopping
    force recomputed every step drifts with the remaining distance when the vehicle decelerates otherwise than
    the model says (measured: a vehicle 20 % lighter than the brake's mass, braked from 0.072 N down to 0.03 N
    over 1,400 s, arrived 1.24 times later than its exact plan); held on the due thrust, the brake comes back to
    the curve the plan brakes along. Where a disturbance against the move brakes more than the stop needs (a
    stopping thrust toward the target), the thruster gives just that, unless the engine brakes (it ramps back
    instead): left off, a current of 40 % of the thrust stopped a vehicle 60 cm short, to creep the rest in the
    hold."""
    s = 1.0 if c.z_target > z else -1.0
    T_stop = -s * ft_stop
    help = engine_help(c, s, fb)
    if T_stop <= 0.0:
        # the stop asks for no brake: a disturbance against the move brakes more than it needs, and the thruster
        # gives the stopping thrust toward the target; not while the engine brakes (it ramps back instead)
        return 0.0 if help > 0.0 else ft_stop
    # held on the due thrust less what the engine brakes with: the vehicle stays on the stop the brake was due on,
    # and the thruster eases by the engine's share
    excess = T_stop - thruster_due(c, z, w, fb)
    if s * fb > NEUTRAL * c.f_max:
        # the engine still pushes toward the target as it ramps down: when the stopping thrust counted that push
        # as constant, braking harder on it stopped a vehicle whose engine ramps down for 63 s 27 m short, in a
        # limit cycle with the next plan; counted as fading (engine_push) the clip changes seeds 1 and 3 of the
        # matrix by at most one scenario, and it stays
        excess = min(excess, 0.0)
    T = max(T_stop + BRAKE_GAIN * excess, 0.0)
    return -s * T


def cruise(c: Controller, t: float, dt: float, z: float, w: float,
           fb: float) -> tuple[float, float, bool, float]:
    """The first instant of the plan from the measured state: (buoyancy command, thrust, whether the plan
    has reached its brake or cannot stop in time, the thrust's schedule push: schedule_lag).

    The plan is made in the net force, the engine's plus the disturbance estimate's: the engine's limits
    f_max and f_min shift by the estimate (a current against the move leaves f_max - d of it), the engine is
    commanded the planned net force less the estimate. With the thruster assisting, the thruster takes the
    estimate against the move instead, and the plan has the engine's own limits."""
    s = 1.0 if c.z_target > z else -1.0
    assist = c.assist == Assist.THRUSTER
    cap = MARGIN_CAP * c.f_max_eff
    d = min(max(c.d_hat, -cap), cap)
    ft = 0.0
    d_plan = d
    if assist and s * d < 0.0:
        # the thruster takes the part of the estimate against the move (what helps it, drag the model
        # overstates among it, is left to help)
        ft = min(max(-d, c.f_min), -c.f_min)
        d_plan = d + ft
    ds = s * d_plan  # the estimate along the move
    # the plan's brake keeps its reserve (plan_reserve) and a margin for a disturbance that may turn against it by
    # then: buoyancy first the largest seen lately; with the thruster assisting, the part of the estimate faster than
    # the engine's learnt rates follow (at most the largest seen), since under the brake the engine takes the rest
    # (brake_reserve's reasoning). On the largest seen, a steady current toward the target cost the plan's brake
    # that much: seed 3's vehicle 3 on the fast corner, 5 m down with a current of 31 % of its thrust, planned its
    # brake on half the thrust, braked on all of it, coasted at neutral 4.5 s before the brake and settled 1.040
    # times its reference; now 1.004. Seeds 1-5 assisted, with the estimate's start-up (learn): 1,977 of 2,000
    # against 1,972; 3 that held are late now (on the fast corner), and none passes its target by more than
    # 1.37 cm (1.98 cm before). Keeping the largest seen over the estimate's start-up, when what is fast is not
    # known yet, passed seed 3's "vehicle 3 slow sin10 1 m" by 2.30 cm
    f_brake = (1.0 - plan_reserve(c)) * c.f_min
    margin = min(c.d_fast_seen, c.d_seen) if assist else c.d_seen
    fitted = move_vehicle(c, s, c.f_max_eff + ds, f_brake + min(margin, 0.5 * abs(f_brake)))
    mv = fitted
    doubting = False
    if not assist:
        # buoyancy first on the heavier, slicker model the doubt allows (with the thruster assisting, whose bar
        # is the exact plan itself, the fitted one: the heavier made more of the matrix late); the fitted one
        # where the doubted would leave the tested range (a mass near its top, a drag near its bottom)
        heavy = doubted(c, fitted)
        if plannable(heavy):
            mv = heavy
            doubting = True
    k = force_scale(mv)
    if not plannable(mv):  # the shifted limits would leave the tested range: the nominal ones
        mv = Vehicle(c.a, c.b, c.f_max, c.f_min, c.c_up if s > 0.0 else c.c_down, c.c_down if s > 0.0 else c.c_up)
        k = 1.0
    ws = max(s * w, 0.0)
    Fs = min(max(s * fb + ds, 0.0), mv.f_max)
    away = s * fb < 0.0 and s * (fb + c.d_hat) < 0.0  # the engine pushes away, beyond cancelling the estimate
    if s * w < 0.0 and (away or s * w < -AWAY_SPEED * math.sqrt(c.f_max / drag(c))):
        # moving away from the target with the engine not pushing back yet, or fast: the planner starts from
        # rest, so the motion is braked with all the thrust while the engine's plan turns (a slow drift away
        # with the engine already pushing back, as a current against the move gives before the engine has
        # grown past it, is left to the engine: buoyancy first)
        ft = -s * c.f_min
    elif away and (assist or s * w <= AWAY_SPEED * math.sqrt(c.f_max / drag(c))):
        # at rest or moving on with the engine still pushing away (a move reversed): the thruster cancels that
        # push until the engine's plan has turned it, so that the vehicle does not creep away from the target.
        # Buoyancy first, not once the vehicle moves on toward the target faster than that creep: it slows under
        # the push, which the plan from the next measured state sees in the speed (the plan takes the net force
        # as zero, not negative); the push met there was a few hundredths of f_max, an estimate falling faster
        # than the engine follows (a ramp down after a 200 s swell read into the fit), and cancelled it was thrust
        # in the cruise (0.405 N s on seed 1's vehicle 2, 3.6 m out of a 40 m dive under a 200 s swell)
        ft = s * min(-s * (fb + c.d_hat), -c.f_min)
    code, p = plan_scaled(mv, k, z, s, ws, Fs, c.z_target)
    if code == E.OVERSHOOT:
        # too close to stop on the buoyancy alone: ramp down now; the thruster brakes at once unless the
        # overshoot is within what the brake's reserve absorbs at the end (the brake's, brake_reserve: the
        # thruster brakes it)
        _, d_brake = B.brake_stop(brake_mass(c), drag(c), c.f_min, ws)
        # an engine already neutral (within NEUTRAL of f_max: it follows the estimate's wander there, and a
        # force of a thousandth of f_max that never quite reaches 0 must not hold the brake back) brakes now
        late = Fs <= NEUTRAL * c.f_max or s * (p.z4 - c.z_target) > brake_reserve(c) * d_brake
        if late and doubting and Fs > NEUTRAL * c.f_max:
            late = fitted_late(c, fitted, z, s, ws, s * fb + ds, dt, d_brake)
        return s * (max(Fs - mv.c_down * dt, 0.0) - ds), ft, late, 0.0
    if code != 0 or p.regime == Regime.NONE:
        return -s * ds, ft, True, 0.0
    F = force_at(p, Fs * k, mv.c_up * k, mv.c_down * k, dt) / k
    push = 0.0
    if (assist or in_end_zone(c, z)) and dt < p.t3:
        # toward the target at most as fast as the engine's learnt rates move its own force: the fit takes
        # the push as it takes the engine's force, and a push that followed the swell's speed would carry it
        # into the force regressor
        rate = min(c.c_up_eff, c.c_down_eff) * dt
        was = max(s * c.ft_push, 0.0)
        free = max(-c.f_min - s * ft, 0.0)  # what the estimate leaves of the thrust toward the target
        push = s * min(min(max(schedule_lag(c, t, s, p.t5) * free, was - rate), was + rate), free)
        ft = ft + push
    return s * (F - ds), ft, dt >= p.t4, push


def fitted_late(c: Controller, fitted: Vehicle, z: float, s: float, ws: float, force: float, dt: float,
                d_brake: float) -> bool:
    """Buoyancy first, whether the thruster's brake is due where the doubted model (heavier, slicker: doubted)
    cannot stop by ramping down from here: only if the fitted model cannot either (its plan from here overshoots
    by more than the brake's reserve of the stop, d_brake m, or brakes now). The engine ramps down meanwhile. A
    light, quick vehicle whose engine fades for 23 s (seed 42's first random vehicle, 21 kg, drag 2.4 kg/m) is drag
    bound: ramped down 49 m out at 2.1 m/s its fitted model stops short of the target on the engine alone, while
    the doubted one, 25 % slicker, passed it by 1 m; the brake, counting the fading push as a constant force beside
    the drag, asked for 84 % of the thrust at once, slowed it to 0.9 m/s 14 m short, planned again and arrived
    1.14 times late with 22 N s of thrust in the cruise (under its campaign's disturbance; the test's dive under a
    31 s swell, the engine 3 % stronger too, braked 47 m out and arrived 1.12 times late with 20 N s). The move's
    direction s, speed ws (m/s) toward the target and net force (N) along it are the cruise's; a fitted model the
    planner refuses (scaled out of the tested range) brakes."""
    F = min(max(force, 0.0), fitted.f_max)
    code, p = plan_scaled(fitted, force_scale(fitted), z, s, ws, F, c.z_target)
    if code == E.OVERSHOOT:
        return not (s * (p.z4 - c.z_target) <= brake_reserve(c) * d_brake)  # a stop it cannot tell brakes
    return code != 0 or p.regime == Regime.NONE or not (dt < p.t4)


def schedule_lag(c: Controller, t: float, s: float, t_left: float) -> float:
    """The share (0..1) of the free thrust the thruster pushes toward the target with (with the thruster assisting,
    or buoyancy first within the hold zone: in_end_zone) while the engine ramps up or holds, so that the vehicle
    keeps the schedule of the exact plan from where the cruise started (sched_*: the first step, or a brake or a
    hold that gave way to a new plan) with the fitted model, the learnt engine and all the thrust braking (what the
    thruster assist is measured against): a plan that keeps a reserve of the thrust and a margin for the
    disturbance brakes sooner and arrives later, at t + t_left (s) instead of that schedule's arrival. The share is
    the lag over PUSH_LAG of the schedule's length; none where the schedule's start is on the target's other side
    (a move reversed since: it comes back on the brake's and the plans' terms until a new cruise starts a new
    schedule). With the thruster assisting, the schedule's drag is the one the doubt allows below the fit's
    (doubted_drag; the fitted one where that would leave the tested range): in a steady cruise a current against the
    move and a drag the model reads above the plant's look the same, the thruster answers their sum as the estimate
    sees it, and the cruise runs at the fitted model's speed, so a schedule on the fitted drag is as slow as the
    cruise and never pushes. Measured: matrix seed 2's vehicle 1, 20 % heavier and 30 % slicker than believed, 300 m
    up against a current of a tenth of f_max, read its drag 8 % high over the ramp, cruised 4 % below the plant's
    own speed and settled 1.03 times its reference; on the doubted drag the thruster pushes its steady cruise 11 %
    past the fitted model's speed and it settles at 0.96 (its cruise thrust 50,800 N s against 11,400). Seeds 1-5 of
    the matrix: 1,947 of 2,000 scenarios hold every bar, against 1,920, none lost. Buoyancy first, within the zone,
    the schedule keeps the fitted model (doubted)."""
    if not (s * (c.z_target - c.sched_z) > 0.0):
        return 0.0
    mv = move_vehicle(c, s, c.f_max_eff, c.f_min)
    if c.assist == Assist.THRUSTER:
        # the fitted drag where the doubted one would leave the tested range (a nominal drag near its bottom)
        slick = Vehicle(mv.a, doubted_drag(c, mv), mv.f_max, mv.f_min, mv.c_up, mv.c_down)
        if plannable(slick):
            mv = slick
    ws0 = max(s * c.sched_w, 0.0)
    F0 = min(max(s * c.sched_fb, 0.0), c.f_max_eff)
    code, due = plan_scaled(mv, force_scale(mv), c.sched_z, s, ws0, F0, c.z_target)
    if code != 0 or not (due.t5 > 0.0):  # a model the planner refuses (scaled out of the tested range) too
        return 0.0
    lag = (t + t_left) - (c.sched_t + due.t5)
    return min(max(lag / (PUSH_LAG * due.t5), 0.0), 1.0)


def move_vehicle(c: Controller, s: float, f_max: float, f_brake: float) -> Vehicle:
    """The fitted model with the engine's learnt rates for a move of direction s, its engine f_max (N) and
    brake f_brake (N), the rates along the move (engine_rates). The schedule
    (schedule_lag) takes the fitted mass too, not the brake's doubted one: measured, the doubted mass made 4
    more of seeds 1 and 3's 800 assisted scenarios late and changed no overshoot."""
    fall, rise = engine_rates(c, s)
    return Vehicle(mass(c), drag(c), f_max, f_brake, rise, fall)


def doubted(c: Controller, v: Vehicle) -> Vehicle:
    """v, the fitted model's move_vehicle (its mass and drag are mass(c) and drag(c)), as buoyancy first plans
    with it: as heavy as the fitted force-gain error p plus the doubt d (fit_doubt, at most FIT_DOUBT_SPAN) gives,
    a/(1 - p - d) (block fit_model), at most FIT_MASS_HI of the nominal, and with the drag less by the share d,
    at least FIT_DRAG_LO of the nominal. A vehicle heavier or slicker than the fit reads coasts farther on the same
    ramp down, and the engine, ramping back at its rate, cannot take the difference away: the brake that stops it
    starts outside the hold zone, where buoyancy first the thruster must not push (a 5 m ascent of a plant 20 %
    heavier and 30 % slicker than believed, read 11 % heavier and 8 % draggier over its ramp up, found its plan
    short at the ramp's peak and braked from 1.9 m out, the zone being 1 m: 369 N s of cruise thrust). Planned on
    the heavier and slicker model, the plan ramps down sooner and the brake lands inside the zone; a plant lighter
    than the doubt reads only arrives later, which the bar (the exact plan less the disturbance's bound) leaves
    room for. The doubt falls as the record explains the motion, and the plan with it. The brake, the hold, the
    OVERSHOOT branch's brake distance and the schedule the thruster keeps within the zone (schedule_lag) keep the
    fitted model: the brake eases off what a heavier plan leaves it (the schedule on the doubted model too: 2 fewer
    of seeds 1-3 held). Measured on the matrix (seeds 1-5): 1,947 of 2,000 scenarios hold every bar, against
    1,923 on the fitted model (1,937 with the heavier mass alone; with the drag less by 2 d, 13 fewer of seeds 1-3
    held, by d/2, 5 fewer); the moves early but thrusting in the cruise, 48 before, are 28."""
    a_heavy, _ = B.fit_model(c.a, c.b, c.fit_p + doubt_share(c), c.fit_q)
    a_plan = max(min(a_heavy, FIT_MASS_HI * c.a), v.a)
    return Vehicle(a_plan, doubted_drag(c, v), v.f_max, v.f_min, v.c_up, v.c_down)


def doubt_share(c: Controller) -> float:
    """The fit's doubt (fit_doubt) as the plans and the reserve count it: at most FIT_DOUBT_SPAN."""
    return min(c.fit_doubt, FIT_DOUBT_SPAN)


def doubted_drag(c: Controller, v: Vehicle) -> float:
    """v's drag (kg/m) less by the share the fit's doubt gives (doubt_share), at least FIT_DRAG_LO of the nominal:
    the slickest plant the record leaves likely."""
    return max(v.b * (1.0 - doubt_share(c)), FIT_DRAG_LO * c.b)


def force_scale(v: Vehicle) -> float:
    """A factor k for a, b and every force and rate that brings a plan's forces back into the tested range when
    the reserve and the margin have taken a small thruster or engine below it (1 when they are in it): the
    heave dynamics a w' + b |w| w = f (eq. 2) are the same for (k a, k b, k f), so the plan's times and depths
    are, and its forces are k times the vehicle's. The forces land at twice the range's lower end."""
    if v.f_max >= RANGE_F_MAX_LO and v.f_min <= RANGE_F_MIN_HI:
        return 1.0
    if not (v.f_max > 0.0 and v.f_min < 0.0):
        return 1.0
    return 2.0 * max(RANGE_F_MAX_LO / v.f_max, RANGE_F_MIN_HI / v.f_min)


def plan_scaled(v: Vehicle, k: float, z: float, s: float, ws: float, force: float,
                z_target: float) -> tuple[int, Trajectory]:
    """The plan (code, trajectory) of v scaled by k (force_scale) from depth z (m), moving at ws (m/s) along the
    move's direction s with the net force force (N) along it, to z_target (m); its times and depths are v's, its
    forces k times v's. A scaled vehicle out of the tested range is the planner's error code."""
    mk = scaled(v, k)
    now = State(z, s * ws, 0.0, s * force * k, 0.0)
    return plan_from(mk, now, z_target)


def plannable(v: Vehicle) -> bool:
    """v, brought back into the tested range's forces (force_scale), is a vehicle the planner takes."""
    vk = scaled(v, force_scale(v))
    return validate_vehicle(vk) == 0


def scaled(v: Vehicle, k: float) -> Vehicle:
    """v with a, b and every force and rate times k (force_scale)."""
    return Vehicle(k * v.a, k * v.b, k * v.f_max, k * v.f_min, k * v.c_up, k * v.c_down)


def force_at(p: Trajectory, F0: float, c_up: float, c_down: float, t: float) -> float:
    """The plan's net force along the move at time t (s) from its start (force F0): the ramp up, the hold,
    the ramp down, then none (the brake is the thruster's)."""
    if t <= p.t1:
        return min(F0 + c_up * t, p.peak_force)
    if t <= p.t3:
        return p.peak_force
    if t <= p.t4:
        return max(p.peak_force - c_down * (t - p.t3), 0.0)
    return 0.0
