"""The foresight bound (hugtot.verify.foresight): the earliest a controller that knows the disturbance in
advance can settle, with the thruster free to push and brake. Its trajectory is flown again by an
independent integrator with its own controls, so the time it gives is one a real control reaches; against
the thruster assist's reference it shows whether physics leaves the 1.02 bar open."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import hugtot
import scenarios
from hugtot import ParameterError, montecarlo
from hugtot.montecarlo import Disturbance

pytest.importorskip("casadi")
from hugtot import verify  # noqa: E402

#: scenarios of the matrix (seed 1, the thruster assisting) that settled late against the 1.02 bar before the
#: assisting thruster kept the schedule: 1.023 (no disturbance, a slow ascent of 40 m) and 1.096 (a 200 s swell).
#: Not a step of the disturbance: inside its interval the bound's RK4 is of first order (7 mm off the re-flight on
#: the paper's vehicle, 300 m up), and its settle time is good to that much only
LATE = ("vehicle 1 fast none -40 m", "vehicle 1 light, draggy sin200 40 m")


def _fly_again(sc: scenarios.Scenario, r: verify.Foresight, dist=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The bound's controls (the buoyancy force's rate and the thrust, constant over each interval) flown on
    the plant a w' + b |w| w = f_b + f_t + d(t) (d: the scenario's, or dist) by scipy's RK45 at a tight
    tolerance, interval by interval: (times, depths, speeds) at 20 points per interval."""
    p = sc.plant
    d = dist or sc.dist
    ts, zs, ws = [], [], []
    z, w = sc.z0, 0.0
    for k in range(len(r.t) - 1):
        t0, t1 = r.t[k], r.t[k + 1]
        if t1 <= t0:
            continue
        rate = (r.f_buoyancy[k + 1] - r.f_buoyancy[k]) / (t1 - t0)
        fb0, ft = r.f_buoyancy[k], r.f_thrust[k]

        def rhs(t, y, fb0=fb0, rate=rate, ft=ft, t0=t0):
            return [y[1], (fb0 + rate * (t - t0) + ft + d(t) - p.b * abs(y[1]) * y[1]) / p.a]

        grid = np.linspace(t0, t1, 20)
        sol = solve_ivp(rhs, (t0, t1), [z, w], t_eval=grid, rtol=1e-11, atol=1e-12, method="RK45")
        ts.append(sol.t)
        zs.append(sol.y[0])
        ws.append(sol.y[1])
        z, w = sol.y[0, -1], sol.y[1, -1]
    return np.concatenate(ts), np.concatenate(zs), np.concatenate(ws)


@pytest.mark.parametrize("name", LATE)
def test_the_bound_is_flown_by_its_own_controls_and_leaves_the_assist_its_bar(name):
    """The bound's controls keep every limit the controller has (the plant's and the nominal's: the buoyancy
    force within f_max, its rates, the thrust within |f_min|); flown again by an independent integrator, they
    bring the vehicle within the band by the bound's settle time and to rest there; and that time is well
    inside the thruster assist's bar (1.02 times the exact plan of the true plant braking with all the
    thrust): with the thruster free to push on the way, the misses were the controller's, not physics'."""
    sc, = scenarios.named(1, "thruster", name)
    r = verify.foresight(sc.plant, sc.z0, sc.z_to, sc.dist.general, nominal=sc.nominal)
    assert r.status == "solved", r.status
    f_max = min(sc.plant.f_max, sc.nominal.f_max)
    thrust = min(-sc.plant.f_min, -sc.nominal.f_min)
    rise, fall = min(sc.plant.c_up, sc.nominal.c_up), min(sc.plant.c_down, sc.nominal.c_down)
    tol = 1e-9
    assert np.all(np.abs(r.f_buoyancy) <= f_max * (1 + tol))
    assert np.all(np.abs(r.f_thrust) <= thrust * (1 + tol))
    dt = np.diff(r.t)
    moving = dt > 0
    rates = np.diff(r.f_buoyancy)[moving] / dt[moving]
    assert np.all(rates <= rise * (1 + 1e-7)) and np.all(rates >= -fall * (1 + 1e-7))
    t, z, w = _fly_again(sc, r)
    # the re-flown depths at the nodes are the bound's: its scaled dynamics are the plant's
    assert np.abs(np.interp(r.t, t, z) - r.z).max() < 1e-6
    # the re-flown settle time, the last instant outside the 1 cm band (the bound holds the depth a thousandth
    # of the band inside it at its nodes and half-steps), is the bound's to a part in a thousand
    out = np.nonzero(np.abs(z - sc.z_to) > 0.01)[0]
    t_settle = t[out[-1] + 1] if out.size else 0.0
    assert t_settle == pytest.approx(r.settle, rel=1e-3), (t_settle, r.settle)
    assert abs(w[-1]) <= 1e-6 * np.abs(w).max()  # at rest at the end of the stay
    ref, _ = scenarios.reference(sc)
    assert t_settle <= 0.98 * ref, (t_settle, ref)


def test_the_bound_is_no_later_than_the_exact_plan():
    """Without a disturbance the exact plan (thrust only braking) is one of the controls the bound ranges
    over: the bound comes no later than the plan enters the band for good (less the discretisation), and a
    thruster that may also push makes it earlier."""
    v = hugtot.PAPER_VEHICLE
    plan = hugtot.plan(v, 0.0, 40.0)
    t = np.linspace(0.0, plan.t5, 200001)
    far = np.nonzero(np.abs(np.asarray(plan.sample(t).z) - 40.0) > 0.01)[0]
    t_band = t[far[-1] + 1]
    r = verify.foresight(v, 0.0, 40.0, nodes=np.int64(200))  # any integer type
    assert r.status == "solved", r.status
    assert r.settle < t_band - 1.0, (r.settle, t_band)


@pytest.mark.parametrize("kwargs, name", [
    (dict(z_to=0.0), "z_to"), (dict(band=50.0), "band"), (dict(band=-1.0), "band"), (dict(nodes=5), "nodes"),
    (dict(disturbance="0.1*sin(t)"), "disturbance"), (dict(nominal="paper"), "nominal"),
    (dict(plant=None), "plant"), (dict(disturbance=Disturbance(0.1, sines=((0.1, 0.0, 0.0),))), "disturbance"),
    (dict(disturbance=Disturbance(math.nan)), "disturbance"), (dict(ipopt_tol=0.0), "ipopt_tol"),
    (dict(nodes=True), "nodes"), (dict(guess=([0.0, 1.0], [0.0])), "guess"),
    (dict(guess=([1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0])), "guess"),
    (dict(cruise_zone=0.005), "cruise_zone"), (dict(cruise_zone=-2.0), "cruise_zone"),
    (dict(cruise_zone=math.inf), "cruise_zone"), (dict(cruise_zone=2.0, cruise_impulse=-0.1), "cruise_impulse"),
    (dict(cruise_zone=2.0, cruise_impulse=math.nan), "cruise_impulse"), (dict(overshoot=0.001), "overshoot"),
    (dict(overshoot=-0.02), "overshoot"), (dict(cruise_impulse=0.05), "cruise_impulse")])
def test_bad_input_names_the_parameter(kwargs, name):
    args = dict(plant=hugtot.PAPER_VEHICLE, z_from=0.0, z_to=40.0)
    args.update(kwargs)
    with pytest.raises(ParameterError) as err:
        verify.foresight(args.pop("plant"), args.pop("z_from"), args.pop("z_to"), **args)
    assert name in str(err.value)


# ------------------------------------------------------------------------------------------ buoyancy first
#: buoyancy first, matrix seed 1: a 5 m ascent on a slow engine (its ramp back from the plan's peak takes 50 s)
#: where a step toward the target comes at 16 s, after the engine has committed; the controller braked from
#: 4.5 m out of a 1 m zone
STEP_TOWARD = "vehicle 2 slow step- -5 m"


def _buoyancy_first_terms(sc: scenarios.Scenario) -> tuple[float, float, float]:
    """(the cruise zone, m; the thrust impulse the verdict allows farther than it, N s; the reference, s)."""
    floor, _ = scenarios.cruise_floor(sc)
    ref, _ = scenarios.reference(sc)
    return montecarlo.cruise_zone(sc.z0, sc.z_to), montecarlo.cruise_allowance(floor), ref


def _check_flown(sc: scenarios.Scenario, r: verify.Foresight, zone: float, impulse: float, dist=None) -> float:
    """A buoyancy-first bound's controls flown again: the depths at its nodes; settled by its settle time (the
    stay keeps the band; the approach may have come into the band for good before it ends, where passing the
    target is bounded: IPOPT's local optimum, by up to 5 % of the time on the seed-1 step), and when its nodes
    say (r.entered, within an interval); the overshoot bar; farther than the zone until its t_zone, then at the
    zone's edge, having spent at most impulse (N s) of thrust on the way. Returns the flown settle time (s)."""
    t, z, w = _fly_again(sc, r, dist)
    assert np.abs(np.interp(r.t, t, z) - r.z).max() < 1e-6
    out = np.nonzero(np.abs(z - sc.z_to) > 0.01)[0]
    flown = t[out[-1] + 1]
    assert flown <= r.settle * (1.0 + 1e-3), (flown, r.settle)
    assert abs(flown - r.entered) <= np.diff(r.t).max() + 1e-9, (flown, r.entered)
    s = 1.0 if sc.z_to > sc.z0 else -1.0
    assert (s * (z - sc.z_to)).max() <= montecarlo.OVERSHOOT_MAX + 1e-6
    far = t < r.t_zone
    assert np.all(np.abs(z[far] - sc.z_to) >= zone - 1e-6)
    assert abs(np.interp(r.t_zone, t, z) - sc.z_to) == pytest.approx(zone, abs=1e-6)
    cruise = r.t[1:] <= r.t_zone
    spent = float(np.sum(np.abs(r.f_thrust[:-1][cruise]) * np.diff(r.t)[cruise]))
    assert spent <= impulse + 1e-9, (spent, impulse)
    return flown


def test_buoyancy_first_the_bound_thrusts_in_the_cruise_within_the_bar_and_leaves_the_bar_open():
    """Buoyancy first, the bound's thrust farther than the cruise zone is within the bar's impulse (flown again:
    the vehicle first comes within the zone when the bound says, with that much spent), it passes the target
    by at most the overshoot bar, and it settles no earlier than the bound with the thrust free (a relaxation
    of it) and within the buoyancy-first bar (1.05 times the exact plan with f_max - D and f_min + D): a
    controller knowing the step in advance holds every bar, so the miss is not physics'."""
    sc, = scenarios.named(1, "none", STEP_TOWARD)
    zone, impulse, ref = _buoyancy_first_terms(sc)
    kw = dict(nominal=sc.nominal, overshoot=montecarlo.OVERSHOOT_MAX)
    r = verify.foresight(sc.plant, sc.z0, sc.z_to, sc.dist.general, cruise_zone=zone, cruise_impulse=impulse, **kw)
    assert r.status == "solved", r.status
    _check_flown(sc, r, zone, impulse)
    free = verify.foresight(sc.plant, sc.z0, sc.z_to, sc.dist.general, **kw)
    assert free.status == "solved", free.status
    assert free.settle <= r.settle * (1.0 + 1e-3), (free.settle, r.settle)
    assert r.settle <= montecarlo.BARS["none"] * ref, (r.settle, ref)


def test_the_causal_bound_shares_the_controls_until_the_scenarios_part():
    """Two scenarios a controller cannot tell apart until a step of the disturbance (the matrix's step toward
    the target, and the same move without it): each branch of the causal bound (the controls shared until the
    step), flown again with its own disturbance, settles when its branch says and keeps the bars' cruise
    impulse and overshoot; the ratio it minimises (the later branch's settle time over its reference) is no
    less than either scenario's own foresight bound over its reference (the shared controls only take freedom
    away), and within the 1.05 bar: a controller blind to the step until it comes may hold every bar in both,
    so that miss is the controller's."""
    sc, = scenarios.named(1, "none", STEP_TOWARD)
    calm = dataclasses.replace(sc, dist=scenarios.Disturbance())
    assert sc.dist.d0 == 0.0 and sc.dist.s1 == 0.0 and sc.dist.s2 == 0.0  # the step is the only difference
    zone, impulse, ref = _buoyancy_first_terms(sc)
    _, _, ref_calm = _buoyancy_first_terms(calm)
    kw = dict(nominal=sc.nominal, overshoot=montecarlo.OVERSHOOT_MAX, cruise_zone=zone)
    t_step = sc.dist.t_step
    cb = verify.causal_bound(sc.plant, sc.z0, sc.z_to, (calm.dist.general, sc.dist.general), (ref_calm, ref), t_step,
                             cruise_impulses=(impulse, impulse), **kw)
    assert cb.status == "solved", cb.status
    a, b = cb.branches
    for branch, scenario in ((a, calm), (b, sc)):  # the shared controls flown with each branch's disturbance
        _check_flown(scenario, branch, zone, impulse, scenario.dist)
    assert cb.ratio == pytest.approx(max(a.settle / ref_calm, b.settle / ref), rel=1e-6)
    for scenario, reference in ((calm, ref_calm), (sc, ref)):
        alone = verify.foresight(sc.plant, sc.z0, sc.z_to, scenario.dist.general, cruise_impulse=impulse, **kw)
        assert alone.status == "solved", alone.status
        assert alone.settle / reference <= cb.ratio * (1.0 + 1e-3), (alone.settle / reference, cb.ratio)
    assert cb.ratio <= montecarlo.BARS["none"], cb.ratio


def _pair_args(**kwargs):
    calm, step = Disturbance(), Disturbance(step=0.3, t_step=20.0)
    ref = hugtot.plan(hugtot.PAPER_VEHICLE, 0.0, 40.0).t5
    args = dict(plant=hugtot.PAPER_VEHICLE, z_from=0.0, z_to=40.0, disturbances=(calm, step), references=(ref, ref),
                t_split=20.0, cruise_zone=2.0, cruise_impulses=(0.05, 0.05))
    args.update(kwargs)
    return args


@pytest.mark.parametrize("kwargs, name", [
    (dict(disturbances=(Disturbance(),)), "disturbances"), (dict(disturbances=(Disturbance(), "0.1")), "disturbances"),
    (dict(disturbances=(Disturbance(0.1), Disturbance())), "disturbances"),  # not alike before the split
    (dict(disturbances=(Disturbance(), Disturbance(step=0.3, t_step=10.0))), "disturbances"),
    (dict(references=(1.0,)), "references"), (dict(references=(0.0, 1.0)), "references"),
    (dict(t_split=-1.0), "t_split"), (dict(t_split=1e4), "t_split"),  # the zone is reachable before it
    (dict(cruise_impulses=(0.05, -1.0)), "cruise_impulses"), (dict(cruise_impulses=0.05), "cruise_impulses"),
    (dict(guesses=(None,)), "guesses"), (dict(cruise_zone=0.0), "cruise_zone")])
def test_the_causal_bound_names_a_bad_parameter(kwargs, name):
    args = _pair_args(**kwargs)
    with pytest.raises(ParameterError) as err:
        verify.causal_bound(args.pop("plant"), args.pop("z_from"), args.pop("z_to"), args.pop("disturbances"),
                            args.pop("references"), args.pop("t_split"), **args)
    assert name in str(err.value)


#: buoyancy first, matrix seed 1: 5 m ascents of a light vehicle (133 kg nominal, a thruster of twice f_max) whose
#: engine's force along an ascent grows at 0.58 N/s (96 s to f_max), under a 10 s swell of 10 % of f_max (5.6 N,
#: changing at up to 3.5 N/s); the reference's f_max - D lowers the force, not the rate. The controller settled
#: 1.098 and 1.096 times the reference, the bound (either start) 1.080 and 1.075
CLOSED = ("vehicle 3 fast sin10 -5 m", "vehicle 3 light, draggy sin10 -5 m")


@pytest.mark.parametrize("name", CLOSED)
def test_buoyancy_first_where_physics_closes_the_bar_the_controller_holds_it_against_the_bound(name, tmp_path):
    """Where the foresight bound is later than the buoyancy-first bar (1.05 times the exact plan with f_max - D
    and f_min + D), no control was found to hold that bar: started from the exact plan and from the controller's
    own run, IPOPT finds the same time (flown again, the bound's controls settle then), no control settling in
    time with the cruise's thrust within the bar, the overshoot within its bar and the thrust free only within
    the zone. Against that time the controller holds the bar, and every other bar too."""
    sc, = scenarios.named(1, "none", name)
    zone, impulse, ref = _buoyancy_first_terms(sc)
    outcome, = scenarios.run(scenarios.exe(tmp_path), [sc], trace=True)
    run = tuple(outcome.trace[:, i] for i in range(5))  # t, z, w, f_b, f_t
    kw = dict(nominal=sc.nominal, overshoot=montecarlo.OVERSHOOT_MAX, cruise_zone=zone, cruise_impulse=impulse)
    settles = []
    for guess in (None, run):
        r = verify.foresight(sc.plant, sc.z0, sc.z_to, sc.dist.general, guess=guess, **kw)
        assert r.status == "solved", r.status
        settles.append(_check_flown(sc, r, zone, impulse))
    assert settles[1] == pytest.approx(settles[0], rel=1e-3), settles
    bound = min(settles)
    assert bound > montecarlo.BARS["none"] * ref, (bound / ref, settles)
    ok, line = scenarios.verdict(sc, outcome)
    assert not ok, line  # the 1.05 settle bar against the reference: missed, as the bound says it must be
    assert outcome.settle <= montecarlo.BARS["none"] * bound, (outcome.settle / bound, line)
    assert outcome.code == 0 and not outcome.violation
    assert outcome.overshoot <= montecarlo.OVERSHOOT_MAX and outcome.final <= montecarlo.FINAL_BAND
    assert outcome.cruise_impulse <= impulse
