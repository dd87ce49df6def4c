"""The foresight bound (hugtot.verify.foresight): the earliest a controller that knows the disturbance in
advance can settle, with the thruster free to push and brake. Its trajectory is flown again by an
independent integrator with its own controls, so the time it gives is one a real control reaches; against
the thruster assist's reference it shows whether physics leaves the 1.02 bar open."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import hugtot
import scenarios
from hugtot import ParameterError
from hugtot.montecarlo import Disturbance

pytest.importorskip("casadi")
from hugtot import verify  # noqa: E402

#: scenarios of the matrix (seed 1, the thruster assisting) that settled late against the 1.02 bar before the
#: assisting thruster kept the schedule: 1.023 (no disturbance, a slow ascent of 40 m) and 1.096 (a 200 s swell).
#: Not a step of the disturbance: inside its interval the bound's RK4 is of first order (7 mm off the re-flight on
#: the paper's vehicle, 300 m up), and its settle time is good to that much only
LATE = ("vehicle 1 fast none -40 m", "vehicle 1 light, draggy sin200 40 m")


def _fly_again(sc: scenarios.Scenario, r: verify.Foresight) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The bound's controls (the buoyancy force's rate and the thrust, constant over each interval) flown on
    the plant a w' + b |w| w = f_b + f_t + d(t) by scipy's RK45 at a tight tolerance, interval by interval:
    (times, depths, speeds) at 20 points per interval."""
    p = sc.plant
    ts, zs, ws = [], [], []
    z, w = sc.z0, 0.0
    for k in range(len(r.t) - 1):
        t0, t1 = r.t[k], r.t[k + 1]
        if t1 <= t0:
            continue
        rate = (r.f_buoyancy[k + 1] - r.f_buoyancy[k]) / (t1 - t0)
        fb0, ft = r.f_buoyancy[k], r.f_thrust[k]

        def rhs(t, y, fb0=fb0, rate=rate, ft=ft, t0=t0):
            return [y[1], (fb0 + rate * (t - t0) + ft + sc.dist(t) - p.b * abs(y[1]) * y[1]) / p.a]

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
    (dict(guess=([1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0])), "guess")])
def test_bad_input_names_the_parameter(kwargs, name):
    args = dict(plant=hugtot.PAPER_VEHICLE, z_from=0.0, z_to=40.0)
    args.update(kwargs)
    with pytest.raises(ParameterError) as err:
        verify.foresight(args.pop("plant"), args.pop("z_from"), args.pop("z_to"), **args)
    assert name in str(err.value)
