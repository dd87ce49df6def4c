"""The online controller: one closed loop in C and in Python giving the same trajectory, bad input refused with
the state unchanged, commands inside the nominal limits for any measurement, a target that cannot be reached
without overshoot braked for at once, and the scenario matrix over the envelope holding the bars."""
from __future__ import annotations

import dataclasses
import math
import os
import pathlib
import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import hugtot
import hugtot_gen
import scenarios
from hugtot import backends, closed_loop, montecarlo
from hugtot.controller import ControllerError
from hugtot_gen import _blocks_py, _scalar

V = hugtot.PAPER_VEHICLE
BACKENDS = ("numpy", "c")


@pytest.fixture(scope="module")
def loop_exe(tmp_path_factory):
    return scenarios.exe(tmp_path_factory.mktemp("closed_loop"))


def _slow(v: hugtot.Vehicle) -> hugtot.Vehicle:
    """The envelope's slow corner: heavier, draggier, a weaker and slower engine."""
    return hugtot.Vehicle(v.a * 1.2, v.b * 1.3, v.f_max * 0.9, v.f_min, v.c_up * 0.8, v.c_down * 0.8)


AGREEMENT = [
    scenarios.Scenario("dive under a swell, slow plant", V, _slow(V), 0.0, 40.0, scenarios.Disturbance(s1=0.3, p1=10.0)),
    scenarios.Scenario("ascent against a current, thruster assisting", V, V, 60.0, 20.0,
                       scenarios.Disturbance(d0=0.3), assist="thruster"),
    scenarios.Scenario("short move, step and fast swell", V, _slow(V), 10.0, 13.0,
                       scenarios.Disturbance(step=-0.3, t_step=5.0, s1=0.04, p1=2.0)),
    scenarios.Scenario("random vehicle, long dive", scenarios.random_vehicle(random.Random(7)), None, 5.0, 305.0,
                       scenarios.Disturbance(d0=0.05, s1=0.02, p1=60.0)),
]


@pytest.mark.parametrize("sc", AGREEMENT, ids=lambda sc: sc.name)
@pytest.mark.parametrize("backend", BACKENDS)
def test_c_closed_loop_gives_the_python_trajectory(loop_exe, sc, backend):
    """tests/c/closed_loop.c (hugtot_controller_step against an RK4 plant with a limited engine, all in C) and
    hugtot.simulate (the Python plant, the controller on either backend) give the same depths to 1e-9 m."""
    if sc.plant is None:
        v = sc.nominal
        sc = scenarios.Scenario(sc.name, v, hugtot.Vehicle(v.a * 0.8, v.b * 1.3, v.f_max, v.f_min, v.c_up * 1.1,
                                                           v.c_down * 0.8), sc.z0, sc.z_to, sc.dist,
                                sc.assist, scenarios.step_for(v, sc.move))
    end = scenarios.t_end(sc)
    (out,) = scenarios.run(loop_exe, [sc], trace=True, ends=[end])
    assert out.code == 0
    tr = hugtot.plan(sc.nominal, sc.z0, sc.z_to)
    r = hugtot.simulate(sc.nominal, tr, disturbance=sc.dist, actuators="limited", plant=sc.plant, t_end=end,
                        dt=sc.dt, assist=sc.assist, backend=backend)
    n = len(out.trace)
    assert n == len(r.t) and n > 1000  # every step point, the last included
    assert np.max(np.abs(r.z[:n] - out.trace[:, 1])) <= 1e-9
    assert np.max(np.abs(r.f_buoyancy_cmd[:n] - out.trace[:, 5])) <= 1e-9 * sc.nominal.f_max
    # and the run arrives: the figures the two report agree as well
    assert out.settle is not None and r.metrics["settle_time"] == pytest.approx(out.settle, abs=1e-9)
    assert r.metrics["overshoot"] == pytest.approx(out.overshoot, abs=1e-9)


# ---------------------------------------------------------------------------------------------- bad input
BAD_MEASUREMENTS = [("z", math.nan), ("z", math.inf), ("z", -2e4), ("w", math.nan), ("w", -math.inf),
                    ("f_buoyancy", math.nan), ("f_buoyancy", math.inf)]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("field, value", BAD_MEASUREMENTS)
def test_a_bad_measurement_is_refused_and_changes_nothing(backend, field, value):
    ctl = hugtot.Controller(V, 40.0, backend=backend)
    ctl.step(0.0, 0.0, 0.0, 0.0)
    ctl.step(0.1, 0.001, 0.01, 0.017)
    before = ctl.state
    meas = {"z": 0.002, "w": 0.02, "f_buoyancy": 0.034, field: value}
    with pytest.raises(ControllerError) as e:
        ctl.step(0.2, **meas)
    assert e.value.code == hugtot_gen.E_MEASURED
    assert ctl.state == before
    ctl.step(0.2, 0.002, 0.02, 0.034)  # the controller goes on from where it was
    assert ctl.state["steps"] == before["steps"] + 1


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("t", [0.1, 0.05, math.nan, math.inf])
def test_a_time_that_does_not_advance_is_refused(backend, t):
    ctl = hugtot.Controller(V, 40.0, backend=backend)
    ctl.step(0.0, 0.0, 0.0, 0.0)
    ctl.step(0.1, 0.0, 0.0, 0.017)
    before = ctl.state
    with pytest.raises(ControllerError) as e:
        ctl.step(t, 0.0, 0.0, 0.03)
    assert e.value.code == hugtot_gen.E_STEP_TIME and ctl.state == before


@pytest.mark.parametrize("backend", BACKENDS)
def test_bad_configuration_names_the_parameter(backend):
    with pytest.raises(hugtot.ParameterError, match="z_to"):
        hugtot.Controller(V, 2e4, backend=backend)
    with pytest.raises(hugtot.ParameterError, match="assist"):
        hugtot.Controller(V, 40.0, assist="both", backend=backend)
    with pytest.raises(hugtot.ParameterError, match="vehicle"):
        hugtot.Controller("paper", 40.0, backend=backend)


def _c():
    m = backends._c()
    return m, m.ffi, m.lib


def test_c_init_refuses_bad_input_and_leaves_the_struct_alone():
    m, ffi, lib = _c()
    c = ffi.new("hugtot_controller *")
    raw = ffi.buffer(c)
    raw[:] = bytes(range(256)) * (len(raw) // 256) + bytes(len(raw) % 256)
    before = bytes(raw)
    g = ffi.new("hugtot_smc_gains *")
    for name, x in zip(hugtot_gen.GAINS_C_FIELDS, (2.0, 0.1, 2.0, 0.01)):
        setattr(g, name, x)
    v = backends.c_vehicle(V)
    bad_v = ffi.new("hugtot_vehicle *")  # all zero: a = 0 is out of range
    cases = [(v, 40.0, 2, hugtot_gen.E_ASSIST), (v, math.nan, 0, hugtot_gen.E_TARGET),
             (v, 1.2e4, 1, hugtot_gen.E_TARGET), (bad_v, 40.0, 0, hugtot_gen.E_A)]
    for veh, z_t, assist, code in cases:
        assert lib.hugtot_controller_init(c, veh, g, z_t, assist) == code
        assert bytes(raw) == before
    assert lib.hugtot_controller_init(ffi.NULL, v, g, 40.0, 0) == hugtot_gen.E_NULL
    assert lib.hugtot_controller_init(c, ffi.NULL, g, 40.0, 0) == hugtot_gen.E_NULL


def test_c_step_refuses_a_struct_it_did_not_make():
    """Random bytes (a struct never initialised, or overwritten) are refused, never run; NaN commands."""
    m, ffi, lib = _c()
    c = ffi.new("hugtot_controller *")
    meas = ffi.new("hugtot_state *")
    out = ffi.new("double[2]")
    raw = ffi.buffer(c)
    rng = random.Random(3)
    for _ in range(300):
        raw[:] = bytes(rng.getrandbits(8) for _ in range(len(raw)))
        before = bytes(raw)
        code = lib.hugtot_controller_step(c, 1.0, meas, out, out + 1)
        assert code == hugtot_gen.E_CONTROLLER
        assert bytes(raw) == before and math.isnan(out[0]) and math.isnan(out[1])
    assert lib.hugtot_controller_step(ffi.NULL, 1.0, meas, out, out + 1) == hugtot_gen.E_NULL
    assert lib.hugtot_controller_step(c, 1.0, ffi.NULL, ffi.NULL, ffi.NULL) == hugtot_gen.E_NULL


# ------------------------------------------------------------------------------------ commands and limits
@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), assist=st.sampled_from(("none", "thruster")))
def test_commands_stay_inside_the_nominal_limits_whatever_is_measured(seed, assist):
    """Any sequence of measurements, however far from a plausible motion: the buoyancy command within +-f_max
    and within c_up dt above and c_down dt below the engine's force, the thrust within |f_min|, all finite."""
    rng = random.Random(seed)
    v = scenarios.random_vehicle(rng) if seed % 2 else V
    z_to = rng.uniform(0.0, 1000.0)
    ctl = hugtot.Controller(v, z_to, assist=assist, backend="c" if seed % 3 == 0 else "numpy")
    t = 0.0
    vmax = math.sqrt(v.f_max / v.b)
    dt_prev = 0.0
    for _ in range(40):
        z = max(0.0, z_to + rng.uniform(-3.0, 3.0) * rng.choice((0.01, 1.0, 100.0)))
        w = rng.uniform(-2.0, 2.0) * vmax
        fb = rng.uniform(-1.0, 1.0) * v.f_max
        fb_cmd, ft_cmd = ctl.step(t, z, w, fb)
        assert math.isfinite(fb_cmd) and math.isfinite(ft_cmd)
        assert abs(fb_cmd) <= v.f_max and abs(ft_cmd) <= abs(v.f_min)
        assert fb - v.c_down * dt_prev * (1 + 1e-12) <= fb_cmd + 1e-15 * v.f_max
        assert fb_cmd <= fb + v.c_up * dt_prev * (1 + 1e-12) + 1e-15 * v.f_max
        dt_prev = rng.choice((1e-3, 0.01, 0.1, 1.0))
        t += dt_prev


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_c_and_python_steps_agree_bit_for_bit(backend):
    """The same measurements through both printers of the controller give the same commands and state."""
    rng = random.Random(11)
    a, b = hugtot.Controller(V, 40.0), hugtot.Controller(V, 40.0, backend="c")
    t = 0.0
    for _ in range(200):
        meas = (rng.uniform(30.0, 50.0), rng.uniform(-0.6, 0.6), rng.uniform(-3.43, 3.43))
        assert a.step(t, *meas) == b.step(t, *meas)
        assert a.state == b.state
        t += rng.choice((0.01, 0.1))


# --------------------------------------------------------------------------------- unreachable targets
def _least_overshoot(v: hugtot.Vehicle, z0: float, w0: float, fb0: float, z_to: float, dt: float) -> float:
    """How far past z_to the vehicle goes at least: full thrust against the motion and the engine ramping to
    zero from the very first instant (what braking at once gives; RK4, the plant of the closed loop). The engine
    pushes along the motion at the start."""
    s = 1.0 if w0 > 0.0 else -1.0  # the direction of the motion
    z, w, fb = z0, w0, fb0
    most = s * (z - z_to)
    while s * w > 0.0:
        fb1 = fb - s * min(abs(fb), (v.c_down if s > 0 else v.c_up) * dt)
        acc = lambda ww, f: (f + s * v.f_min - v.b * abs(ww) * ww) / v.a  # noqa: E731
        k1z, k1w = w, acc(w, fb)
        k2z = w + 0.5 * dt * k1w
        k2w = acc(k2z, 0.5 * (fb + fb1))
        k3z = w + 0.5 * dt * k2w
        k3w = acc(k3z, 0.5 * (fb + fb1))
        k4z, k4w = w + dt * k3w, acc(w + dt * k3w, fb1)
        z += dt / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z)
        w += dt / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w)
        fb = fb1
        most = max(most, s * (z - z_to))
    return most


UNREACHABLE = [("diving at speed, 30 cm short", 39.7, 0.58, 3.43, 40.0),
               ("rising at speed, 20 cm short", 20.2, -0.58, -3.43, 20.0),
               ("past the target, moving away", 41.0, 0.4, 2.0, 40.0),
               ("at the target at full speed", 40.0, 0.58, 3.43, 40.0)]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name, z0, w0, fb0, z_to", UNREACHABLE, ids=[u[0] for u in UNREACHABLE])
def test_an_unreachable_target_is_braked_for_at_once_and_reached(backend, name, z0, w0, fb0, z_to):
    dt = 0.01
    tr = hugtot.plan(V, z_to - 1.0 if w0 > 0 else z_to + 1.0, z_to)  # a reference only
    r = hugtot.simulate(V, tr, actuators="limited", start=(z0, w0, fb0), t_end=120.0, dt=dt, backend=backend)
    s = 1.0 if w0 > 0 else -1.0  # the direction of the motion, which is away from or past the target
    # all the thrust against the motion from the first step, the engine driven toward neutral from the second
    # (the first step has no length over which the engine may move)
    assert r.f_thrust_cmd[0] == pytest.approx(-s * abs(V.f_min))
    assert s * r.f_buoyancy_cmd[1] < s * fb0
    # never the thruster off while the vehicle moves away from a target behind it
    behind = (s * (r.z - z_to) > 0.01) & (s * r.w > 0.0)
    assert behind.any() and np.all(s * r.f_thrust_cmd[behind] < 0.0)
    # it comes back and stays, and goes past no farther than braking at once must
    least = _least_overshoot(V, z0, w0, fb0, z_to, dt)
    past = np.max(s * (r.z - z_to))
    assert past <= least + 0.01
    assert r.metrics["settle_time"] is not None and abs(r.z[-1] - z_to) <= scenarios.FINAL_BAND


# --------------------------------------------------------------------------------- the scenario matrix
def _paper_matrix(assist: str, n: int):
    """A seeded sample of the paper vehicle's matrix: every move length both ways, every disturbance shape at
    its bound, every corner of the plant error."""
    return scenarios.matrix(0, seed=2026, assist=assist, per_vehicle=n)


def _arrived(o) -> bool:
    return (o.code == 0 and o.settle is not None and o.final <= scenarios.FINAL_BAND
            and o.overshoot <= scenarios.OVERSHOOT_MAX and not o.violation)


@pytest.mark.parametrize("assist", ("none", "thruster"))
def test_the_paper_vehicle_arrives_stays_and_keeps_the_limits(loop_exe, assist):
    """Within 1 cm from the settle time on, within 5 mm at the end, at most 2 cm past the target, no limit of
    the plant exceeded and no command beyond the nominal limits, in every scenario of the sample."""
    cases = _paper_matrix(assist, int(os.environ.get("HUGTOT_MATRIX", "60")))
    bad = [scenarios.verdict(sc, o)[1] for sc, o in zip(cases, scenarios.run(loop_exe, cases)) if not _arrived(o)]
    assert not bad, "\n".join(bad)


def test_the_paper_vehicle_arrives_in_time_buoyancy_first(loop_exe):
    """Moves of 40 m and more: settled within 1.05 times the reference (the exact plan of the true plant with
    f_max - D and f_min + D, corrected where physics moves it: scenarios.reference) and at most 0.05 N s of
    thrust in the cruise."""
    cases = [sc for sc in _paper_matrix("none", None) if sc.move >= 40.0]
    cases = random.Random(5).sample(cases, int(os.environ.get("HUGTOT_MATRIX", "60")))
    bad = []
    for sc, o in zip(cases, scenarios.run(loop_exe, cases)):
        ok, line = scenarios.verdict(sc, o)
        if not ok:
            bad.append(line)
    assert not bad, "\n".join(bad)


FIT_CASES = [
    # (mass factor, drag factor, constant current and a 2 s swell's amplitude, both in f_max)
    (1.2, 1.3, -0.1, 0.0),
    (0.8, 0.7, 0.1, 0.0),
    (1.0, 1.0, 0.0, 0.1),
    (1.2, 1.3, 0.0, 0.1),
    (0.8, 0.7, 0.05, 0.05),
]


@pytest.mark.parametrize("ka, kb, current, swell", FIT_CASES)
@pytest.mark.parametrize("backend", BACKENDS)
def test_the_fit_learns_the_true_plant_on_the_first_ramp(backend, ka, kb, current, swell):
    """The paper's dive toward 300 m against a plant off the nominal by the envelope's corners, under a current
    and a 2 s swell: 40 s in (the first ramp and the start of the hold), the model the controller plans with has
    the true a and b within 3 %. The regressors are the applied force and the drag: a regression on the
    acceleration, which the swell drives, reads a swell of 10 % of f_max as a 50 % mass error."""
    ctl = hugtot.Controller(V, 300.0, backend=backend)
    a, b = V.a * ka, V.b * kb
    z = w = fb = 0.0
    dt = 0.1
    for k in range(400):
        t = k * dt
        fb_cmd, ft_cmd = ctl.step(t, z, w, fb)
        fb += min(max(fb_cmd - fb, -V.c_down * dt), V.c_up * dt)
        d = V.f_max * (current + swell * math.sin(math.pi * t))
        for _ in range(10):  # the plant, finer than the controller's step
            w += dt / 10 * (fb + ft_cmd + d - b * abs(w) * w) / a
            z += dt / 10 * w
    model = ctl.model
    assert ctl.mode == "cruise"
    assert model["a"] == pytest.approx(a, rel=0.03) and model["b"] == pytest.approx(b, rel=0.03), model


#: a heavy, draggy vehicle whose thruster is a fifth of its engine (|f_min| = 0.22 f_max)
WEAK_THRUSTER = hugtot.Vehicle(a=2286.0, b=981.0, f_max=20.2, f_min=-4.43, c_up=0.33, c_down=1.717)
BRAKE_CASES = [
    # an ascent against a current of 2.02 N (10 % of f_max, half the thrust), the thruster assisting on the way: the current brakes too,
    # and an engine handed the current during the brake would push toward the target instead
    scenarios.Scenario("ascent against a current, weak thruster", WEAK_THRUSTER, WEAK_THRUSTER, 308.0, 8.0,
                       scenarios.Disturbance(d0=2.02), assist="thruster"),
    scenarios.Scenario("dive against a current, weak thruster", WEAK_THRUSTER, WEAK_THRUSTER, 8.0, 308.0,
                       scenarios.Disturbance(d0=-2.02), assist="thruster"),
]


@pytest.mark.parametrize("sc", BRAKE_CASES, ids=lambda sc: sc.name)
def test_a_weak_thruster_brakes_to_the_target_without_overshoot(loop_exe, sc):
    """Settled, within 2 cm past the target at most, and every limit kept, on the brakes that last longest."""
    o = scenarios.run(loop_exe, [sc])[0]
    assert _arrived(o), scenarios.verdict(sc, o)[1]


#: scenarios of random vehicles (scenarios.matrix seeds 2 and 3) on which the brake and the fit once failed to
#: arrive: a swell of period 200 s read as a 50 % drag error (1.5 m past the target), a swell of a third to a
#: half of the thrust turning against the brake (2-8 cm past), an engine ramping down more slowly than its
#: thrust can hold, braked against in a limit cycle that never settled
ARRIVAL_CASES = {
    2: ("vehicle 1 weak engine sin200 300 m", "vehicle 1 weak engine sin200 -40 m", "vehicle 1 slow sin200 -40 m",
        "vehicle 1 fast sin200 -1000 m", "vehicle 1 strong engine sin10 -1 m", "vehicle 1 slow step- -1000 m",
        "vehicle 1 slow sin200 1000 m"),
    3: ("vehicle 2 light, draggy sin2 -1 m", "vehicle 2 light, draggy step- -1 m", "vehicle 2 fast sin2 -5 m",
        "vehicle 2 strong engine sum- -1 m", "vehicle 2 light, draggy none -1 m", "vehicle 2 slow current- -1 m",
        "vehicle 3 slow sin10 1 m"),
}


@pytest.mark.parametrize("seed", sorted(ARRIVAL_CASES))
@pytest.mark.parametrize("assist", ("none", "thruster"))
def test_random_vehicles_arrive_and_stay(loop_exe, seed, assist):
    """Settled, within 2 cm past the target, within 5 mm at the end and every limit kept: the named scenarios
    and a seeded sample of the rest of the matrix, both assists."""
    cases = scenarios.matrix(3, seed, assist=assist, per_vehicle=100)
    named = [sc for sc in cases if sc.name in ARRIVAL_CASES[seed]]
    assert len(named) == len(ARRIVAL_CASES[seed])
    cases = named + random.Random(seed).sample([sc for sc in cases if sc not in named], 30)
    bad = [scenarios.verdict(sc, o)[1] for sc, o in zip(cases, scenarios.run(loop_exe, cases)) if not _arrived(o)]
    assert not bad, "\n".join(bad)


def _at_brake(sc: scenarios.Scenario) -> hugtot.Controller:
    """The controller at the first step it brakes at (_fly): the fit it brakes with (the fit is frozen while
    braking and holding)."""
    return _fly(sc, lambda ctl, t, z: ctl.mode == "brake")


def _modes_to_hold(sc: scenarios.Scenario) -> list[str]:
    """The modes the controller goes through (in order, each once per stay) up to its first step in the hold."""
    modes = []

    def watch(ctl, t, z):
        if not modes or modes[-1] != ctl.mode:
            modes.append(ctl.mode)
        return ctl.mode == "hold"

    _fly(sc, watch)
    return modes


def _fly(sc: scenarios.Scenario, stop) -> hugtot.Controller:
    """The controller (C backend) flown against the scenario's plant (the plant of src/hugtot/csrc/hugtot_sim.c,
    which tests/c/closed_loop.c drives: RK4, the engine's force linear over the step within its rates and
    force, the thrust held) up to the first step at which stop(controller, t, measured depth) is true. The
    scenario's outcome itself is the C loop's (scenarios.run)."""
    ctl = hugtot.Controller(sc.nominal, sc.z_to, assist=sc.assist, backend="c")
    z, w, fb = sc.z0, 0.0, 0.0
    for k in range(int(scenarios.t_end(sc) / sc.dt)):
        t = k * sc.dt
        fb_c, ft_c = ctl.step(t, z, w, fb)
        if stop(ctl, t, z):
            return ctl
        z, w, fb, _ = _plant_step(sc, t, z, w, fb, fb_c, ft_c)
    raise AssertionError(f"{sc.name}: the flight ended before the awaited step")


def _plant_step(sc: scenarios.Scenario, t: float, z: float, w: float, fb: float, fb_c: float,
                ft_c: float) -> tuple[float, float, float, float]:
    """One step of sc.dt of the scenario's true plant from (z m, w m/s, fb N) under the commands (fb_c, ft_c N), as
    src/hugtot/csrc/hugtot_sim.c steps it (RK4, the engine's force linear over the step within its rates and force,
    the thrust held within the thruster's): (z, w, fb, the true thrust) at its end."""
    p, h = sc.plant, sc.dt

    def accel(tt, ww, f):
        return (f + sc.dist(tt) - p.b * abs(ww) * ww) / p.a

    ft = min(max(ft_c, p.f_min), -p.f_min)
    fb1 = min(max(fb + min(max(fb_c - fb, -p.c_down * h), p.c_up * h), -p.f_max), p.f_max)
    fm = 0.5 * (fb + fb1)
    k1w = accel(t, w, fb + ft)
    k2w = accel(t + 0.5 * h, w + 0.5 * h * k1w, fm + ft)
    k3w = accel(t + 0.5 * h, w + 0.5 * h * k2w, fm + ft)
    k4w = accel(t + h, w + h * k3w, fb1 + ft)
    z_end = z + h / 6.0 * (w + 2.0 * (w + 0.5 * h * k1w) + 2.0 * (w + 0.5 * h * k2w) + w + h * k3w)
    w_end = w + h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w)
    return z_end, w_end, fb1, ft


def _brake_figures(ctl: hugtot.Controller) -> tuple[float, float, float]:
    """(the mass the brake stops, kg; the share of the thrust it keeps in reserve; the fit's doubt on the mass)."""
    fields = [ctl.state[k] for k in hugtot_gen.CONTROLLER_FIELDS]
    return (float(_scalar.brake_mass(*fields)), float(_scalar.brake_reserve(*fields)),
            float(ctl.state["fit_doubt"]))


def test_a_brake_stops_the_mass_the_fit_has_seen_and_holds_on_the_due_thrust(loop_exe):
    """A weak thruster's brake of some 1,100 s on the envelope's fast corner (a vehicle 20 % lighter and 30 %
    slicker than the nominal, a stronger, faster engine), the thruster assisting. The fit has seen the mass on
    the ramps (its doubt is small), so the brake stops the fitted mass, not the nominal one, and keeps little of
    the thrust in reserve; held on the due thrust for that mass and reserve, the brake decelerates the true
    vehicle as (1 - reserve) a/brake mass of the thrust would, and arrives within 1.02 times the exact plan
    braking with that. (Stopping at least the nominal mass with a fifth of the thrust in reserve, whatever the
    fit had seen, this scenario arrived 1.156 times its reference; a stopping thrust recomputed every step
    without the easing fell with the distance left, from 0.072 N to 0.03 N.)"""
    sc, = scenarios.named(1, "thruster", "vehicle 1 fast none -40 m")
    p = sc.plant
    ctl = _at_brake(sc)
    m_brake, reserve, doubt = _brake_figures(ctl)
    assert doubt < 0.5 * _scalar.FIT_DOUBT_SPAN, doubt
    assert abs(ctl.model["a"] / p.a - 1.0) < 0.03, (ctl.model, p.a)
    assert m_brake < 0.9 * sc.nominal.a, (m_brake, sc.nominal.a)  # the fitted mass, not the nominal
    assert reserve < _scalar.BRAKE_RESERVE_SURE + _scalar.BRAKE_RESERVE_DOUBT * 0.5 * _scalar.FIT_DOUBT_SPAN
    o = scenarios.run(loop_exe, [sc])[0]
    assert _arrived(o), scenarios.verdict(sc, o)[1]
    held = hugtot.Vehicle(p.a, p.b, p.f_max, (1.0 - reserve) * p.a / m_brake * p.f_min, p.c_up, p.c_down)
    t_held, _ = hugtot.montecarlo.reference(sc.nominal, held, sc.z0, sc.z_to, "thruster", 0.0)
    assert o.settle <= 1.02 * t_held, (o.settle, t_held)


def test_a_step_read_on_a_ramp_as_a_lighter_vehicle_is_doubted(loop_exe):
    """A step of the disturbance toward the target (10 % of f_max) arrives while the engine ramps up: the fit
    reads it as a vehicle about a fifth lighter than it is (the plant's mass is the nominal), but what the model
    then leaves unexplained shows in its residual, the doubt covers nearly all of the misreading, and the brake
    stops the fitted mass raised by it, close to the true one, and keeps the reserve that doubt asks for.
    Trusting the fitted mass, the vehicle passed its target by 1 m."""
    sc, = scenarios.named(2, "thruster", "vehicle 3 weak engine step+ 300 m")
    ctl = _at_brake(sc)
    m_brake, reserve, doubt = _brake_figures(ctl)
    p_fit = ctl.state["fit_p"]
    assert ctl.model["a"] < 0.85 * sc.plant.a  # the misreading this is about: more than 15 % lighter
    assert doubt >= 0.9 * abs(p_fit), (doubt, p_fit)
    assert m_brake >= 0.98 * sc.plant.a, (m_brake, sc.plant.a)
    assert reserve >= _scalar.BRAKE_RESERVE_SURE + _scalar.BRAKE_RESERVE_DOUBT * 0.9 * abs(p_fit), (reserve, p_fit)
    o = scenarios.run(loop_exe, [sc])[0]
    assert _arrived(o), scenarios.verdict(sc, o)[1]


#: currents toward the target of 10 % of f_max, 22 % and 46 % of these weak thrusters (matrix seed 1, the thruster
#: assisting): with the largest disturbance seen held back from the brake they arrived late (1.04 and 1.09 times)
ENGINE_TAKES = ("vehicle 1 slow current+ 40 m", "vehicle 2 strong engine current+ 5 m")


@pytest.mark.parametrize("name", ENGINE_TAKES)
def test_a_disturbance_the_engine_can_take_is_not_held_back_from_the_brake(loop_exe, name):
    """With the thruster assisting, the brake's reserve holds what the engine cannot take from it: the part of
    the estimate faster than the engine's learnt rates can follow (the engine takes the rest toward the target
    while the thruster brakes), and any help from a disturbance against the move, which may go. A current toward
    the target is taken by the engine: the reserve is the fit's alone, well below the largest disturbance seen,
    and the move holds every bar."""
    sc, = scenarios.named(1, "thruster", name)
    ctl = _at_brake(sc)
    _, reserve, doubt = _brake_figures(ctl)
    thrust = abs(sc.nominal.f_min)
    assert reserve < _scalar.BRAKE_RESERVE_SWELL * ctl.state["d_seen"] / thrust - 0.03, (reserve, ctl.state)
    assert reserve <= _scalar.BRAKE_RESERVE_SURE + _scalar.BRAKE_RESERVE_DOUBT * min(doubt, _scalar.FIT_DOUBT_SPAN) \
        + _scalar.BRAKE_RESERVE_SWELL * 0.1 + 1e-12, (reserve, ctl.state)
    ok, line = scenarios.verdict(sc, scenarios.run(loop_exe, [sc])[0])
    assert ok, line


@pytest.mark.parametrize("s", (1.0, -1.0))
@pytest.mark.parametrize("r", (0.05, 0.4, 1.0, 2.5, 30.0))
def test_the_brake_counts_a_fading_push_by_the_work_it_does(s, r):
    """engine_push: an engine pushing E0 toward the target, ramping to neutral at its learnt rate (falling f_b
    for a descent, rising for an ascent) under a stop of constant deceleration from ws over dist, counts as the
    push's mean over the distance travelled, here integrated by quadrature; a force away from the target counts
    as it is."""
    from scipy.integrate import quad

    state = dict(zip(hugtot_gen.CONTROLLER_FIELDS,
                     hugtot_gen.controller_init(V.astuple(), (2.0, 0.1, 2.0, 0.01), 40.0, 0)[1]))
    state["c_up_eff"], state["c_down_eff"] = 0.05, 0.2  # distinct, so that the wrong one shows
    fields = [state[k] for k in hugtot_gen.CONTROLLER_FIELDS]
    E0, ws = 1.5, 0.4
    rate = state["c_down_eff"] if s > 0 else state["c_up_eff"]
    t_e = E0 / rate
    t_s = t_e / r
    dist = ws * t_s / 2.0
    work, _ = quad(lambda t: E0 * max(1.0 - t / t_e, 0.0) * ws * (1.0 - t / t_s), 0.0, t_s, points=[min(t_e, t_s)],
                   epsabs=0.0, epsrel=1e-13)
    counted = _scalar.engine_push(*fields, s, s * E0, ws, dist)
    assert counted == pytest.approx(s * work / dist, rel=1e-10)
    assert _scalar.engine_push(*fields, s, -s * E0, ws, dist) == -s * E0


@pytest.mark.parametrize("mode", (hugtot_gen.MODE_CRUISE, hugtot_gen.MODE_HOLD))
def test_the_help_a_brake_may_lose_is_seen_from_where_the_vehicle_is(mode):
    """A vehicle that dived from 0 m past its target of 40 m and rises back toward it, the engine pushing it up
    at constant speed against a drag and a disturbance that push down: that disturbance is help to the brake of
    the ascent it is on now (not against the dive it started as), and the reserve must remember it; holding at
    the target, nothing is help to a brake and the record only decays."""
    state = dict(zip(hugtot_gen.CONTROLLER_FIELDS,
                     hugtot_gen.controller_init(V.astuple(), (2.0, 0.1, 2.0, 0.01), 40.0, hugtot_gen.ASSIST_THRUSTER)[1]))
    state.update(mode=mode, steps=5, z_start=0.0, t_prev=1.0, w_prev=-0.1, fb_prev=-1.0, fb_cmd=-1.0, ft_cmd=0.0)
    new = dict(zip(hugtot_gen.CONTROLLER_FIELDS,
                   _scalar.learn(*[state[k] for k in hugtot_gen.CONTROLLER_FIELDS], 1.01, 45.0, -0.1, -1.0)))
    assert new["d_hat"] > 0.0  # down, against the ascent: 1 N of engine at a speed whose drag is 0.1 N
    if mode == hugtot_gen.MODE_CRUISE:
        assert new["help_seen"] == pytest.approx(new["d_hat"])
    else:
        assert new["help_seen"] == 0.0


#: a 5 m dive of a weak thruster (|f_min| = 0.22 f_max) on a plant 20 % lighter and 30 % draggier than believed
#: (matrix seed 1): braking with a reserve of the thrust, without the push it settled 1.15 times its reference;
#: and a 5 m ascent of the same vehicle, the nominal plant (the push's other sign)
SCHEDULE = ("vehicle 2 light, draggy none 5 m", "vehicle 2 nominal none -5 m")


def _cancel(st: dict, s: float) -> float:
    """The thrust (N) with which the assisting thruster answers the estimate in the cruise: the part of it
    against the move, the estimate capped at MARGIN_CAP of the engine's force, within the thrust."""
    cap = _scalar.MARGIN_CAP * st["f_max_eff"]
    d = min(max(st["d_hat"], -cap), cap)
    return min(max(-d, st["f_min"]), -st["f_min"]) if s * d < 0.0 else 0.0


@pytest.mark.parametrize("name", SCHEDULE)
@pytest.mark.parametrize("assist", ("thruster", "none"))
def test_the_assisting_thruster_keeps_the_schedule(loop_exe, assist, name):
    """With the thruster assisting, the thrust the estimate leaves free pushes toward the target while the
    engine ramps up and holds, as far as the vehicle runs late on the schedule of the exact plan of its fitted
    model (schedule_lag): the move holds every bar. The push grows no faster than the engine's learnt rates,
    never takes more than the thrust the estimate leaves free (the command is the estimate's part plus the
    push, unclipped), and the fit takes its steps (at the brake the model is within 5 % of the plant's mass
    and drag). Buoyancy first, no push farther than the hold zone from the target, where the cruise thrust
    bar counts."""
    sc, = scenarios.named(1, assist, name)
    s = 1.0 if sc.z_to > sc.z0 else -1.0
    zone = closed_loop.cruise_zone(sc.z0, sc.z_to)
    rows = []

    def watch(ctl, t, z):
        st = ctl.state
        if ctl.mode == "cruise" and st["steps"] > 1:
            rows.append((st["ft_push"], st["ft_cmd"], _cancel(st, s), min(st["c_up_eff"], st["c_down_eff"]),
                         abs(sc.z_to - z)))
        return ctl.mode == "brake"

    ctl = _fly(sc, watch)
    push, ft, cancel, rates, dist = (np.array(col) for col in zip(*rows))
    if assist == "none":
        assert not push[dist > zone].any()
        return
    assert np.all(s * push >= 0.0) and (s * push).max() > 0.5 * abs(sc.nominal.f_min), (s * push).max()
    # it grows at the engine's rates at most (it may drop at once: the ramp down, a larger estimate to answer)
    assert np.all(np.diff(s * push) <= rates[1:] * sc.dt * (1.0 + 1e-9) + 1e-12)
    pushing = push != 0.0
    assert np.allclose(ft[pushing], cancel[pushing] + push[pushing], rtol=0.0, atol=1e-12)
    assert np.all(s * push <= abs(sc.nominal.f_min) - s * cancel + 1e-12)
    assert ctl.model["a"] == pytest.approx(sc.plant.a, rel=0.05) and ctl.model["b"] == pytest.approx(sc.plant.b,
                                                                                                    rel=0.05)
    ok, line = scenarios.verdict(sc, scenarios.run(loop_exe, [sc])[0])
    assert ok, line


#: the paper's vehicle on the envelope's fast corner (20 % lighter, 30 % slicker, the engine 5 % stronger and 10 %
#: faster than believed) diving 300 m against a current of a tenth of its f_max, the thruster assisting
SLICK_AGAINST_A_CURRENT = scenarios.Scenario(
    "slick plant against a current", V, hugtot.Vehicle(V.a * 0.8, V.b * 0.7, V.f_max * 1.05, V.f_min, V.c_up * 1.1,
                                                       V.c_down * 1.1), 0.0, 300.0,
    scenarios.Disturbance(d0=-0.1 * V.f_max), assist="thruster")


def test_with_the_thruster_assisting_the_slick_drag_the_ramp_showed_outlasts_the_cruise(loop_exe):
    """With the thruster assisting, the cruise's speed is the fitted model's: the thruster answers the estimate
    against the move, and in a steady cruise the estimate is the current plus the drag the model reads beyond the
    plant's. The fit stops at the first thrust answering the current (its steps would carry the swell into the
    force regressor), in the middle of the ramp; its ridge's anchor follows the solution once each regressor's
    scatter outweighs the ridge, so the fit has the ramp's drag by then, and keeps it through the cruise. At the
    brake, about 450 s on, the model's drag is within 3 % of the plant's (the nominal's is 43 % above it), the
    thruster answers most of the current, and the move holds every bar (settling 1.04 times its reference, its
    drag 9 % high, when the ridge held the ramp's record back toward the nominal)."""
    sc = SLICK_AGAINST_A_CURRENT
    thrust = []

    def at_brake(ctl, t, z):
        if ctl.mode == "cruise" and 100.0 < t:
            thrust.append(ctl.state["ft_cmd"])
        return ctl.mode == "brake"

    ctl = _fly(sc, at_brake)
    assert ctl.model["b"] == pytest.approx(sc.plant.b, rel=0.03), ctl.model
    assert min(thrust) >= 0.8 * abs(sc.dist.d0), min(thrust)
    ok, line = scenarios.verdict(sc, scenarios.run(loop_exe, [sc])[0])
    assert ok, line


def test_with_the_thruster_assisting_the_schedule_pushes_past_a_drag_read_high(loop_exe):
    """With the thruster assisting, a current against the move and a drag the model reads above the plant's look
    the same in a steady cruise: the thruster answers their sum as the estimate sees it, and the cruise runs at the
    fitted model's speed. Matrix seed 2's vehicle 1, 20 % heavier and 30 % slicker than believed, 300 m up against
    a current of a tenth of f_max, reads its drag more than 4 % high over the ramp; the schedule the thruster keeps
    is the one on the drag the doubt allows below the fit's, so the cruise runs faster than the fitted model's own
    speed sqrt(f_max/b) (at it, 4 % below the plant's own, the move settled 1.03 times its reference), and the move
    holds every bar."""
    sc, = scenarios.named(2, "thruster", "vehicle 1 heavy, slick current+ -300 m")
    marks = {}

    def at_brake(ctl, t, z):
        for mark in (200.0, 400.0):  # the steady cruise, after the ramp up and before the ramp down
            if t >= mark and mark not in marks:
                marks[mark] = (t, z)
        return ctl.mode == "brake"

    ctl = _fly(sc, at_brake)
    assert ctl.model["b"] >= 1.04 * sc.plant.b, ctl.model  # the fit's drag is high: what the schedule must see past
    (t0, z0), (t1, z1) = marks[200.0], marks[400.0]
    speed = abs(z1 - z0) / (t1 - t0)
    assert speed >= 1.03 * math.sqrt(sc.nominal.f_max / ctl.model["b"]), (speed, ctl.model)
    ok, line = scenarios.verdict(sc, scenarios.run(loop_exe, [sc])[0])
    assert ok, line


@pytest.mark.parametrize("b", [_scalar.RANGE_B_LO, 1.2 * _scalar.RANGE_B_LO, 2.0 * _scalar.RANGE_B_LO])
def test_the_schedule_of_a_drag_near_the_range_s_bottom_still_pushes(b):
    """The assisting thruster's schedule takes the drag the doubt allows below the fit's; where that would leave
    the tested range (a nominal drag below 4/3 of the range's bottom, at the first step's full doubt), it
    keeps the fitted drag rather than stop pushing: a vehicle far behind its schedule gets all the free thrust."""
    code, ctl = hugtot_gen.controller_init((V.a, b, V.f_max, V.f_min, V.c_up, V.c_down), (2.0, 0.1, 2.0, 0.01), 40.0, 1)
    assert code == 0
    assert ctl[hugtot_gen.CONTROLLER_FIELDS.index("fit_doubt")] == _scalar.FIT_DOUBT_SPAN
    # the schedule starts at rest at 0 m; the vehicle, 1,000 s on, is due 100 s after it should have arrived
    assert _scalar.schedule_lag(*ctl, 1000.0, 1.0, 100.0) == 1.0


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_vehicle_knocked_off_its_hold_keeps_a_new_schedule(backend):
    """The paper's dive, the thruster assisting, held at 40 m, is knocked up to 30 m (at rest) at 250 s: the
    cruise that plans again starts a new schedule from there (sched_*), so the push is what that move asks
    for, not the whole thrust the first schedule, long past, would give it; it arrives again, at most 2 cm
    past the target."""
    ctl = hugtot.Controller(V, 40.0, assist="thruster", backend=backend)
    z = w = fb = 0.0
    dt = 0.01
    pushes, over, restart = [], 0.0, None
    for k in range(int(600.0 / dt)):
        t = k * dt
        if k == int(250.0 / dt):
            assert ctl.mode == "hold"
            z, w = 30.0, 0.0
        fb_cmd, ft_cmd = ctl.step(t, z, w, fb)
        if t >= 250.0:
            st = ctl.state
            if ctl.mode == "cruise" and restart is None:
                restart = (st["sched_t"], st["sched_z"])  # the first cruise step after the knock
            pushes.append(abs(st["ft_push"]))
            over = max(over, z - 40.0)
        fb += min(max(fb_cmd - fb, -V.c_down * dt), V.c_up * dt)
        for _ in range(4):
            w += dt / 4 * (fb + ft_cmd - V.b * abs(w) * w) / V.a
            z += dt / 4 * w
    assert restart is not None and restart[0] >= 250.0 and restart[1] == pytest.approx(30.0, abs=1e-3), restart
    assert max(pushes) < 0.1 * abs(V.f_min), max(pushes)
    assert over <= 0.02 and abs(z - 40.0) <= 0.005, (over, z)


#: a light, quick vehicle of the tested range (matrix vehicles are drawn like it: 21 kg, an engine of 18 N, hold
#: speed 2.7 m/s, time constant a / sqrt(b f_max) 3.2 s); a swell of 10 % of f_max moves it 9 mm at a period of 2 s
#: with nothing to answer it (D / (a omega^2)), against the paper's vehicle's 0.7 mm
QUICK = hugtot.Vehicle(a=21.0, b=2.4, f_max=18.0, f_min=-7.4, c_up=0.44, c_down=0.57)


@pytest.mark.parametrize("assist", ("none", "thruster"))
@pytest.mark.parametrize("period", (2.0, 3.5, 5.0))
@pytest.mark.parametrize("ka, kb", [(1.0, 1.0), (0.8, 1.3), (1.2, 0.7)],
                         ids=["nominal", "light, draggy", "heavy, slick"])
def test_a_light_quick_vehicle_holds_its_target_under_a_fast_swell(assist, period, ka, kb):
    """Holding the target, the disturbance estimate answers within a fraction of the swell's period (TAU_D_HOLD):
    a 5 m dive of the quick vehicle, held for two minutes under a swell of 10 % of f_max of period 2-5 s, keeps
    within half the final band (2.5 mm) over the last minute, so that the run ends within 5 mm wherever it is cut;
    the true plant as believed, or 20 % lighter and 30 % draggier, or the other way. (An estimate of time constant
    0.5 s lagged the swell so far that the hold swung 5.0-8.2 mm.)"""
    plant = hugtot.Vehicle(QUICK.a * ka, QUICK.b * kb, QUICK.f_max, QUICK.f_min, QUICK.c_up, QUICK.c_down)
    amp = 0.1 * QUICK.f_max
    tr = hugtot.plan(QUICK, 10.0, 15.0)
    r = hugtot.simulate(QUICK, tr, disturbance=lambda t: amp * np.sin(2.0 * np.pi * t / period), actuators="limited",
                        plant=plant, assist=assist, t_end=tr.t5 + 120.0, backend="c")
    last = r.t > r.t[-1] - 60.0
    assert np.all(r.mode[last] == "hold")
    swing = float(np.max(np.abs(r.z[last] - 15.0)))
    assert swing <= 0.5 * montecarlo.FINAL_BAND, swing
    assert r.metrics["settle_time"] is not None and r.metrics["overshoot"] <= montecarlo.OVERSHOOT_MAX


def test_buoyancy_first_a_drag_bound_vehicle_ramps_down_before_the_thrust_brakes():
    """Buoyancy first, the quick vehicle 16 % heavier and 9 % draggier than believed, its engine 3 % stronger and 8 %
    slower, 90 m down under a swell of 31 s: it runs at its drag's speed for the engine's force, so that ramped down
    it stops on the drag, while the doubted model (heavier, slicker) says that even ramping down now it passes the
    target.
    The thruster's brake waits for the fitted model to say so too (fitted_late): the brake starts once, inside the
    cruise zone, no thrust is spent in the cruise, and it settles within the buoyancy-first bar. (Braking at once,
    on the brake's stop that counts the fading push as a constant force beside the drag, the thruster braked 47 m
    out, slowed the vehicle short of the target, gave way to a new plan and braked again: 1.12 times the reference,
    20 N s of cruise thrust.)"""
    plant = hugtot.Vehicle(QUICK.a * 1.16, QUICK.b * 1.09, QUICK.f_max * 1.03, QUICK.f_min, QUICK.c_up * 0.92,
                           QUICK.c_down * 0.92)
    amp, z0, z_to = 0.05 * QUICK.f_max, 5.0, 95.0
    tr = hugtot.plan(QUICK, z0, z_to)
    r = hugtot.simulate(QUICK, tr, disturbance=lambda t: amp * np.sin(2.0 * np.pi * t / 31.0), actuators="limited",
                        plant=plant, assist="none", t_end=1.5 * tr.t5 + 30.0, backend="c")
    first_brake = int(np.argmax(r.mode == "brake"))
    assert r.mode[first_brake] == "brake" and not np.any(r.mode[first_brake:] == "cruise")
    assert abs(z_to - r.z[first_brake]) <= closed_loop.cruise_zone(z0, z_to), r.z[first_brake]
    assert r.metrics["cruise_thruster_impulse"] <= montecarlo.CRUISE_IMPULSE_MAX, r.metrics["cruise_thruster_impulse"]
    t_ref, _ = montecarlo.reference(QUICK, plant, z0, z_to, "none", amp)
    assert r.metrics["settle_time"] is not None and r.metrics["settle_time"] <= montecarlo.BARS["none"] * t_ref, (
        r.metrics["settle_time"], t_ref)


#: 1 m ascents of a vehicle whose engine ramps down in 118 s against a thruster of 0.42 f_max (matrix seed 3):
#: with the engine's fading push counted as constant they settled 1.41-1.59 times their reference
FADING_PUSH = ("vehicle 2 light, draggy none -1 m", "vehicle 2 light, draggy step- -1 m",
               "vehicle 2 strong engine sum- -1 m", "vehicle 2 light, draggy sin2 -1 m")


def test_a_slow_engines_fading_push_is_counted_by_the_brake(loop_exe):
    """Buoyancy first, the brake counts the engine's push toward the target as the work it does while it ramps
    to neutral (engine_push, block engine_fade), not as a constant force: these short ascents, whose brake
    starts with the engine still pushing, hold every bar."""
    cases = scenarios.named(3, "none", *FADING_PUSH)
    bad = [line for ok, line in (scenarios.verdict(sc, o) for sc, o in zip(cases, scenarios.run(loop_exe, cases)))
           if not ok]
    assert not bad, "\n".join(bad)


def test_the_hold_zone_is_the_cruise_zone_the_bar_leaves_out():
    """Buoyancy first the thruster pushes only inside the controller's hold zone, which must be the zone the cruise
    thrust bar leaves out (closed_loop.cruise_zone, and the C closed loop's), or the push would count."""
    zone = (closed_loop.CRUISE_ZONE, closed_loop.CRUISE_ZONE_FRACTION)
    assert (_scalar.HOLD_ZONE, _scalar.HOLD_ZONE_FRACTION) == zone
    sim = (pathlib.Path(__file__).resolve().parents[1] / "src" / "hugtot" / "csrc" / "hugtot_sim.c").read_text()
    assert f"zone = fmax({closed_loop.CRUISE_ZONE!r}, {closed_loop.CRUISE_ZONE_FRACTION!r} * fabs(z_to - z0));" in sim


#: 1 m ascents of a fast vehicle whose engine's force toward the target grows for 96 s (matrix seed 1) under a 200 s
#: swell of 10 % of f_max rising against them at a third of the engine's rate, which the reference's f_max - D
#: does not lower: without the thruster keeping the schedule at the end of the move they settled 1.15 times late
END_ZONE = ("vehicle 3 slow sin200 -1 m", "vehicle 3 weak engine sin200 -1 m")


def test_buoyancy_first_the_thruster_keeps_the_schedule_at_the_end_of_the_move(loop_exe):
    """Within the hold zone (max(1 m, 5 % of the move) from the target, where the cruise thrust bar counts
    nothing) the thruster keeps the schedule buoyancy first too, and a 1 m move is all end: these ascents,
    which start at the zone's edge, hold every bar; their flights push toward the target before the brake,
    and only inside the zone by its margin (ZONE_INSIDE)."""
    cases = scenarios.named(1, "none", *END_ZONE)
    bad = [line for ok, line in (scenarios.verdict(sc, o) for sc, o in zip(cases, scenarios.run(loop_exe, cases)))
           if not ok]
    assert not bad, "\n".join(bad)
    for sc in cases:
        s = 1.0 if sc.z_to > sc.z0 else -1.0
        zone = closed_loop.cruise_zone(sc.z0, sc.z_to)
        rows = []

        def watch(ctl, t, z):
            rows.append((s * ctl.state["ft_push"], abs(sc.z_to - z)))
            return ctl.mode == "brake"

        _fly(sc, watch)
        push, dist = (np.array(col) for col in zip(*rows))
        assert push.max() > 0.01 * abs(sc.nominal.f_min), push.max()
        assert np.all(dist[push != 0.0] <= (1.0 - _scalar.ZONE_INSIDE) * zone)
        assert np.all(push >= 0.0)


#: a glider whose thruster (0.45 of its f_max) brakes a 40 m move from 25 m out, where the cruise zone is 2 m: the
#: exact plan itself spends 70 N s of thrust outside the zone (the matrix's seed-1 vehicle 1, its plant nominal)
LONG_BRAKE = scenarios.random_vehicle(random.Random(1))


@pytest.mark.parametrize("move", [40.0, -40.0])
def test_the_engine_brakes_beside_a_weak_thruster(loop_exe, move):
    """Under the brake the engine ramps against the move as far as it can ramp back from before the stop ends
    (engine_brake), and the thruster eases by as much; the brake is due later by the part of the thrust's reserve
    the engine covers (brake_due_shared), and outside the zone it counts the engine as it ramps (brake_ahead).
    With the engine neutral under the brake, as in the paper's plan, this dive settled 1.06 times its reference;
    the move holds every bar, spends no more than the bar's 0.05 N s of thrust outside the cruise zone (the plan
    itself: over 50 N s), brakes there with the engine at more than 0.4 f_max against the move, and ends with the
    engine ramping back to neutral under the hold."""
    v = LONG_BRAKE
    z0 = 50.0 if move > 0 else 400.0
    sc = scenarios.Scenario(f"long brake {move:g} m", v, v, z0, z0 + move, scenarios.Disturbance(), "none",
                            scenarios.step_for(v, abs(move)))
    floor, _ = scenarios.cruise_floor(sc)
    assert floor > 50.0, floor  # the premise: the plan itself brakes far outside the zone
    (o,) = scenarios.run(loop_exe, [sc], trace=True)
    ok, line = scenarios.verdict(sc, o)
    assert ok, line
    assert o.cruise_impulse <= montecarlo.CRUISE_IMPULSE_MAX, (o.cruise_impulse, floor)
    s = 1.0 if move > 0 else -1.0
    z, fb = o.trace[:, 1], o.trace[:, 3]
    far = np.abs(z - sc.z_to) > closed_loop.cruise_zone(sc.z0, sc.z_to)
    assert (-s * fb[far]).max() > 0.4 * v.f_max
    # the last approach is slow and the engine brakes into the settle band, at most what the thruster can hold
    # against; once at the target (a tenth of a millimetre off) the hold drives it to the estimate, which it
    # follows back to neutral (within ten times its own ramp's time)
    t = o.trace[:, 0]
    assert np.all(np.abs(fb[np.abs(z - sc.z_to) <= montecarlo.SETTLE_BAND]) <= -v.f_min)
    there = np.argmax(np.abs(z - sc.z_to) <= 1e-4)
    back = t >= t[there] + 10.0 * abs(fb[there]) / min(v.c_up, v.c_down) + 1.0
    assert back.any() and np.all(np.abs(fb[back]) <= _scalar.NEUTRAL * v.f_max)


def test_with_the_thruster_assisting_the_engine_s_reach_covers_the_swell_s_share_of_the_reserve(loop_exe):
    """With the thruster assisting, the engine's brake beside the thruster covers the swell's share of the thrust's
    reserve too where its reach, beyond the mass's share, holds that share (in part down to half of it:
    brake_due_shared), so the brake is due later, on all the thrust. Matrix seed 1's vehicle 2 (an engine of 4.6
    times its thrust, ramping against a dive at 1.7 N/s), nominal, 5 m down under a 10 s swell of 46 % of the
    thrust: the reserve keeps more than 30 % of the thrust for the swell, and at the brake's first step the due
    thrust is the brake_due raised by the whole reserve, so the brake starts where all the thrust stops the vehicle
    (0.51 m out), well inside where the thrust less its reserve would (0.75 m; when the swell's share was the
    thruster's alone, the brake started there, 0.66 m out on 57 % of the thrust, and the move settled 1.066 times
    its reference); the move holds every bar (0.966 of its reference). And the due thrust moves with the reach, not
    by the whole share at once: under a 2 s swell the same vehicle's thrust command jumps by more than half the
    thrust at most 6 times in the move (20 times when the whole share was covered once the reach held it and none
    below)."""
    names = ("vehicle 2 nominal sin10 5 m", "vehicle 2 fast sin2 5 m")
    cases = {c.name: c for c in scenarios.named(1, "thruster", *names)}
    sc, fast = cases["vehicle 2 nominal sin10 5 m"], cases["vehicle 2 fast sin2 5 m"]
    seen = {}

    def at_brake(ctl, t, z):
        seen["z"] = z
        return ctl.mode == "brake"

    ctl = _fly(sc, at_brake)
    fields = [ctl.state[k] for k in hugtot_gen.CONTROLLER_FIELDS]
    z, w, fb = seen["z"], ctl.state["w_prev"], ctl.state["fb_prev"]
    thrust = abs(sc.nominal.f_min)
    assert float(_scalar.reserve_for_swell(*fields)) > 0.3  # the premise: a swell's share of the thrust
    whole = min(float(_scalar.brake_due(*fields, z)) + float(_scalar.brake_reserve(*fields)) * thrust, thrust)
    assert float(_scalar.brake_due_shared(*fields, z, w, fb)) == pytest.approx(whole, rel=1e-12)
    # where the thrust less its reserve (brake_due) stops the vehicle from its speed: the brake starts well inside
    _, d_due = _blocks_py.brake_stop(float(_scalar.brake_mass(*fields)), float(_scalar.drag(*fields)),
                                     -float(_scalar.brake_due(*fields, z)), abs(w))
    assert abs(sc.z_to - z) < 0.8 * d_due, (abs(sc.z_to - z), d_due)
    o, o_fast = scenarios.run(loop_exe, [sc, fast], trace=True)
    for case, out in ((sc, o), (fast, o_fast)):
        ok, line = scenarios.verdict(case, out)
        assert ok, line
    jumps = np.abs(np.diff(o_fast.trace[:, 6])) > 0.5 * abs(fast.nominal.f_min)
    assert jumps.sum() <= 6, np.flatnonzero(jumps)


def test_with_the_thruster_assisting_a_current_there_from_the_start_holds_no_thrust_back(loop_exe):
    """A current there from the first step is no change the engine cannot follow: the estimate's rise from zero
    over its start-up is the observer converging, and the engine's part of it (d_slow) follows it at once, so the
    record of what the engine cannot take (d_fast_seen) stays at zero. With the thruster assisting, the plans' brake
    keeps a margin only for that part (at most the largest estimate seen), so a steady current costs the plan's
    brake nothing, and the plan ramps the engine to neutral where the brake is due rather than seconds before it.
    Matrix seed 3's vehicle 3 on the fast corner (20 % lighter, 30 % slicker than believed), 5 m down with a current
    of 31 % of its thrust toward the target: d_fast_seen took 0.99 of the current at the start, and the plan braked
    on less than half the thrust (its reserve raised by 0.29 for the current, less a margin of the whole current, as
    for a disturbance that may turn); the engine was neutral 7 s before the brake started, the vehicle coasting at
    0.15 m/s, and the move settled 1.074 times its reference (1.040 with the start-up alone, 4.5 s at neutral).
    Here the brake starts 0.9 s after the engine's neutral (within 2 s asked) and the move holds every bar."""
    sc, = scenarios.named(3, "thruster", "vehicle 3 fast current+ 5 m")
    thrust = abs(sc.nominal.f_min)
    assert sc.dist.constant and sc.dist.d0 > 0.3 * thrust  # the premise: a steady current helping the dive
    seen = {"fast": 0.0, "neutral": None}

    def record(ctl, t, z):
        st = ctl.state
        seen["fast"] = max(seen["fast"], st["d_fast_seen"])
        # the engine's net force along the move (a dive: down is toward the target), its own plus the estimate's;
        # past the start, where both are at zero
        if seen["neutral"] is None and t > 10.0 and st["fb_prev"] + st["d_hat"] <= _scalar.NEUTRAL * sc.nominal.f_max:
            seen["neutral"] = t
        seen["t"] = t
        return ctl.mode == "brake"

    _fly(sc, record)
    assert seen["fast"] <= 1e-3 * sc.dist.d0, seen
    assert seen["neutral"] is not None and seen["t"] - seen["neutral"] < 2.0, seen
    ok, line = scenarios.verdict(sc, scenarios.run(loop_exe, [sc])[0])
    assert ok, line


#: the matrix's seed 1, vehicle 1 (a thruster of 0.078 N, an engine of 0.17 N ramping to the thrust in 6 s): 5 m
#: dives whose brake starts 2.2 m out of a 1 m zone, against a current and with one; beside each, the least the
#: engine brakes with outside the zone beyond cancelling the current toward the target, as a share of the thrust
#: (with the current helping, the stop asks for more than the thrust)
HAND_OVER = (("vehicle 1 strong engine current- 5 m", 0.5), ("vehicle 1 heavy, slick current+ 5 m", 1.0))


@pytest.mark.parametrize("name, share", HAND_OVER)
def test_buoyancy_first_the_engine_takes_the_brake_outside_the_zone(loop_exe, name, share):
    """Buoyancy first, outside the hold zone the brake counts the engine as it ramps to its share (brake_ahead)
    and lets it brake beyond the thrust as far as it can ramp back by the zone's edge (engine_brake): the brake
    that starts outside the zone on these dives is the engine's until the zone, every bar holds, and the cruise's
    thrust is within 0.05 N s with no allowance for the plan's own (0.198 and 0.223 N s before: the thrust
    handing the brake to the engine over its ramp, then topping up an engine capped at the thrust)."""
    sc, = scenarios.named(1, "none", name)
    floor, _ = scenarios.cruise_floor(sc)
    assert floor > montecarlo.CRUISE_IMPULSE_MAX, floor  # the premise: the plan itself brakes outside the zone
    (o,) = scenarios.run(loop_exe, [sc], trace=True)
    ok, line = scenarios.verdict(sc, o)
    assert ok, line
    assert o.cruise_impulse <= montecarlo.CRUISE_IMPULSE_MAX, line
    z, fb = o.trace[:, 1], o.trace[:, 3]
    far = np.abs(z - sc.z_to) > closed_loop.cruise_zone(sc.z0, sc.z_to)
    beyond = (-fb[far]).max() - max(sc.dist.d0, 0.0)  # a dive: the engine brakes upward
    assert beyond > share * abs(sc.nominal.f_min), (beyond, abs(sc.nominal.f_min))


#: moves whose exact plan brakes with the thruster far outside the cruise zone, without disturbance: a 40 m dive of
#: the matrix's seed-2 vehicle 2 (engine 23.9 N, thruster 33.7 N; the plan brakes from 12 m out of a 2 m zone,
#: 446 N s of thrust there), and a 40 m ascent of seed 5's vehicle 3 on its fast corner (the plant 20 % lighter
#: and 30 % less draggy than believed); the cruise thrust (N s) each spent before the engine braked ahead of the
#: zone, above the bar
AHEAD_OF_THE_ZONE = ((2, "vehicle 2 nominal none 40 m", 299.3), (5, "vehicle 3 fast none -40 m", 12.4))


@pytest.mark.parametrize("seed, name, before", AHEAD_OF_THE_ZONE)
def test_buoyancy_first_the_engine_brakes_past_neutral_ahead_of_the_zone(loop_exe, seed, name, before):
    """Buoyancy first, where the paper's plan would brake with the thruster outside the cruise zone, the engine
    ramps on past neutral and brakes (mode SLOW) once slow_margin foresees that 0.9 of its range, ramped from now,
    just falls short of slowing the vehicle enough for the zone's brake to stop it within the zone (the engine then
    ramps toward all its range): the run goes cruise, slow, brake, hold, holds
    every bar, and its cruise thrust is within the bar's 0.05 N s (the verdict's allowance for the plan's own brake
    is not needed), the engine braking outside the zone with most of its force."""
    sc, = scenarios.named(seed, "none", name)
    floor, _ = scenarios.cruise_floor(sc)
    assert floor > 10.0, floor  # the premise: the plan itself brakes far outside the zone
    (o,) = scenarios.run(loop_exe, [sc], trace=True)
    ok, line = scenarios.verdict(sc, o)
    assert ok, line
    assert o.cruise_impulse <= montecarlo.CRUISE_IMPULSE_MAX, (line, before)
    s = 1.0 if sc.z_to > sc.z0 else -1.0
    z, fb = o.trace[:, 1], o.trace[:, 3]
    far = np.abs(z - sc.z_to) > closed_loop.cruise_zone(sc.z0, sc.z_to)
    assert (-s * fb[far]).max() > 0.5 * sc.nominal.f_max
    assert _modes_to_hold(sc) == ["cruise", "slow", "brake", "hold"]


#: a 5 m ascent of a vehicle whose engine ramps back at 0.26 N/s, with a current of 10 % of f_max helping (the
#: matrix's seed 1): the brake starts with the engine still pushing toward the target
HELPED_ASCENT = "vehicle 2 slow current- -5 m"


def test_buoyancy_first_an_estimate_falling_faster_than_the_engine_is_no_cruise_thrust(loop_exe):
    """Buoyancy first, a 40 m dive of seed 1's vehicle 2 (a thruster of 0.22 f_max) on a strong engine under a
    200 s swell: the fit reads part of the swell as model error, and as the engine ramps down 3.6 m out the
    estimate falls faster than the engine can rise after it, so the engine and the estimate push away from the
    target for a few seconds while the vehicle moves on toward it at 0.1 m/s. The thruster does not cancel that
    push there (it did: 0.405 N s of thrust in the cruise, past the bar): it leaves it to the plan from the next
    measured state, and every bar holds."""
    sc, = scenarios.named(1, "none", "vehicle 2 strong engine sin200 40 m")
    r = hugtot.simulate(sc.nominal, hugtot.plan(sc.nominal, sc.z0, sc.z_to), disturbance=sc.dist,
                        actuators="limited", plant=sc.plant, assist="none", dt=sc.dt, t_end=scenarios.t_end(sc),
                        backend="c")
    far = np.abs(r.z - sc.z_to) > closed_loop.cruise_zone(sc.z0, sc.z_to)
    pushed_away = far & (r.mode == "cruise") & (r.w > 0.1 * math.sqrt(sc.nominal.f_max / sc.nominal.b)) & (
        r.f_buoyancy + r.d_hat < -0.005 * sc.nominal.f_max)
    assert pushed_away.sum() * sc.dt > 1.0  # the premise: moving on while the engine and estimate push away
    assert r.metrics["cruise_thruster_impulse"] <= montecarlo.CRUISE_IMPULSE_MAX, r.metrics["cruise_thruster_impulse"]
    (o,) = scenarios.run(loop_exe, [sc])
    ok, line = scenarios.verdict(sc, o)
    assert ok, line


def test_a_disturbance_toward_the_target_fades_with_the_engine_under_the_brake():
    """Under the brake the engine ramps to cancel a disturbance toward the target (engine_base), so the brake
    counts the net push fb + d_hat as fading with the engine (brake_thrust). Counted as a constant d_hat beside an
    engine fading to neutral, this ascent braked from 4.8 m out for 32 s, stopped 2.9 m short and planned again;
    now, once the brake has started, it runs to the hold."""
    sc, = scenarios.named(1, "none", HELPED_ASCENT)
    assert _modes_to_hold(sc) == ["cruise", "brake", "hold"]


#: a 40 m ascent against a current of 10 % of f_max, the plant 20 % lighter and 30 % draggier than believed
#: (the matrix's seed 3, the thruster assisting): the estimate against the move, current and drag, reaches 35 N of
#: a 36 N thruster, which takes it on the way, and brakes with it
DRAGGY_ASCENT = "vehicle 3 light, draggy current+ -40 m"


def test_a_help_against_the_move_is_not_held_back_from_the_plan_nor_chattered_with(loop_exe):
    """The plans brake on the reserve less the share for a disturbance against the move that may go (plan_reserve):
    the plan does not count that help, so it takes nothing from the plan when it goes; and the brake starts when
    the stop asks for the due thrust against the move, as it ends when the stop asks for less. With the help's
    share kept in the plan this ascent kept half the thrust back, ramped the engine down 13 m out and coasted,
    1.17 times its reference; counting a stop's thrust toward the target by its size, the brake started, gave way
    to the plan and started again at every step. Now the move goes cruise, brake, hold, within 1.03 of its
    reference."""
    sc, = scenarios.named(3, "thruster", DRAGGY_ASCENT)
    assert _modes_to_hold(sc) == ["cruise", "brake", "hold"]
    (o,) = scenarios.run(loop_exe, [sc])
    t_ref, _ = scenarios.reference(sc)
    assert o.settle is not None and o.settle <= 1.03 * t_ref, (o.settle / t_ref if o.settle else None)


#: a 1 m ascent of a thruster of 0.22 f_max without disturbance, the plant 20 % lighter and 30 % draggier than
#: believed (the matrix's seed 1, the thruster assisting): a short move is all hold zone, and its brake is long
SHORT_WEAK_ASCENT = "vehicle 2 light, draggy none -1 m"


def test_with_the_thruster_assisting_the_engine_covers_the_reserve_within_the_hold_zone_too(loop_exe):
    """With the thruster assisting (its bar the plan braking with all the thrust) the engine's brake counts as the
    mass's part of the thrust's reserve within the hold zone too (brake_due_shared): this move, all zone, settled
    1.058 times its reference braking on the thrust's reserve alone; now within 1.04, the engine braking
    against the move beside the thruster."""
    sc, = scenarios.named(1, "thruster", SHORT_WEAK_ASCENT)
    s = 1.0 if sc.z_to > sc.z0 else -1.0
    (o,) = scenarios.run(loop_exe, [sc], trace=True)
    t_ref, _ = scenarios.reference(sc)
    assert o.settle is not None and o.settle <= 1.04 * t_ref, (o.settle / t_ref if o.settle else None)
    assert o.overshoot <= montecarlo.OVERSHOOT_MAX
    fb, ft = o.trace[:, 3], o.trace[:, 4]
    braking = -s * ft > 0.0
    assert (-s * fb[braking]).max() > 0.5 * abs(sc.nominal.f_min)


def test_a_long_cruise_remembers_the_mass_its_ramp_showed():
    """Buoyancy first the fit remembers 150 s (FIT_MEMORY): a 300 m dive of a plant 20 % heavier and 30 %
    slicker than believed, under a 10 s swell of a third of its thrust, still has the mass its ramp showed
    fitted, within 5 %, at the brake's first step (over 60 s the 250 s cruise forgot it: the fitted mass fell back to
    0.85 of the plant's, the ramp down came late, and the weak thruster braked from 50 m out)."""
    sc, = scenarios.named(3, "none", "vehicle 3 heavy, slick sin10 300 m")
    ctl = _at_brake(sc)
    assert ctl.model["a"] == pytest.approx(sc.plant.a, rel=0.05), (ctl.model, sc.plant)


#: a 5 m ascent and dive of a plant 20 % heavier and 30 % slicker than believed, no disturbance (the matrix's seed
#: 2, buoyancy first)
HEAVY_SLICK = ("vehicle 1 heavy, slick none -5 m", "vehicle 1 heavy, slick none 5 m")


def test_buoyancy_first_the_plans_take_the_heavier_slicker_vehicle_the_doubt_allows(loop_exe):
    """Buoyancy first the plans take the model as heavy and as slick as the fit's doubt allows (doubted): planned on
    the fitted model these moves found their plans short at the ramp's peak, the engine still pushing, and the
    thruster braked from 1.9 m out, the zone being 1 m (369 and 60 N s of cruise thrust). Now the thruster first
    brakes inside the hold zone and every bar holds; the cruise thrust is held to the bar itself, not to the
    verdict's allowance for a plan that brakes outside the zone."""
    cases = scenarios.named(2, "none", *HEAVY_SLICK)
    for sc, o in zip(cases, scenarios.run(loop_exe, cases, trace=True)):
        ok, line = scenarios.verdict(sc, o)
        s = 1.0 if sc.z_to > sc.z0 else -1.0
        z, ft = o.trace[:, 1], o.trace[:, 4]
        first_brake = np.argmax(-s * ft > 0.0)
        assert -s * ft[first_brake] > 0.0, line
        assert abs(sc.z_to - z[first_brake]) <= closed_loop.cruise_zone(sc.z0, sc.z_to), (z[first_brake], line)
        assert o.cruise_impulse <= montecarlo.CRUISE_IMPULSE_MAX, line
        assert ok, line


#: a vehicle near the tested range's top mass (10,000 kg): the doubted model (a quarter heavier) leaves the range
HEAVIEST = hugtot.Vehicle(a=9500.0, b=4680.0, f_max=333.5, f_min=-87.66, c_up=5.45, c_down=8.19)


def test_buoyancy_first_a_doubted_model_beyond_the_range_falls_back_to_the_fitted_one(loop_exe):
    """Where the doubted model would leave the tested range, the plans take the fitted one: falling back to the
    nominal vehicle instead (no reserve, no margin, no fit), this vehicle's 5 and 40 m moves on a plant 20 %
    heavier and 30 % slicker braked with the thruster outside the hold zone (354-2,941 N s of cruise thrust).
    Every move of the three plant corners holds every bar."""
    cases = []
    for ka, kb in ((0.8, 1.3), (1.0, 1.0), (1.2, 0.7)):
        plant = hugtot.Vehicle(a=min(ka * HEAVIEST.a, hugtot_gen.RANGES["A"][1]), b=kb * HEAVIEST.b, f_max=HEAVIEST.f_max,
                               f_min=HEAVIEST.f_min, c_up=HEAVIEST.c_up, c_down=HEAVIEST.c_down)
        for move in (5.0, -40.0, 40.0, -1.0):
            cases.append(scenarios.Scenario(f"a {ka:g}, b {kb:g}, {move:+g} m", HEAVIEST, plant, 100.0, 100.0 + move,
                                            scenarios.Disturbance()))
    for sc, o in zip(cases, scenarios.run(loop_exe, cases)):
        ok, line = scenarios.verdict(sc, o)
        assert ok, line


#: runs of the suite's campaign of the paper's dive (seed 2026) on which a buoyancy-first reserve that followed
#: the fit's doubt alone passed the target by 1.83 and 1.43 cm: a 180 s swell turning during the ramp down read as
#: a vehicle 24 % lighter with a doubt of 0.2 (17 % kept), a fit 9 % light with a doubt of 0.04 (7 % kept); with
#: the plant's mass and drag errors the draw must give them (a different draw is a different test)
DOUBTED_RUNS = {534: (-0.035, -0.220), 4: (0.178, -0.274)}


@pytest.mark.parametrize("run", sorted(DOUBTED_RUNS))
def test_buoyancy_first_the_reserve_follows_the_doubt_above_a_floor(run):
    """Buoyancy first, once the fit has seen the mass, the brake keeps the doubt's reserve but at least
    BRAKE_RESERVE_FLOOR and stops the fitted mass raised by the doubt: these runs pass the target by at most
    half the 2 cm bar, and settle within the bar."""
    nominal = hugtot.plan(V, 0.0, 40.0)
    errors, dist = montecarlo.draw(np.random.default_rng([2026, run]), V, montecarlo.dispersions(V), nominal.t5)
    assert (errors["a"], errors["b"]) == pytest.approx(DOUBTED_RUNS[run], abs=1e-3)
    plant = montecarlo.true_plant(V, errors)
    ref, _ = montecarlo.reference(V, plant, 0.0, 40.0, "none", dist.bound, dist.current)
    res = hugtot.simulate(V, nominal, hugtot.PAPER_GAINS, disturbance=dist, actuators="limited", plant=plant,
                          assist="none", t_end=1.5 * ref + 30.0)
    m = res.metrics
    assert m["overshoot"] <= 0.5 * scenarios.OVERSHOOT_MAX, m["overshoot"]
    assert m["settle_time"] is not None and m["settle_time"] <= scenarios.BAR["none"] * ref, (m["settle_time"], ref)


@pytest.mark.xfail(strict=False, reason="not every random vehicle holds every bar yet: docs/controller.md gives the "
                                        "measured share and the failing kinds (scripts/controller_matrix.py)")
def test_random_vehicles_hold_every_bar(loop_exe):
    cases = [sc for sc in scenarios.matrix(3, seed=2027, moves=(5.0, 40.0, 300.0), per_vehicle=10)
             if sc.nominal is not hugtot.PAPER_VEHICLE]
    bad = [scenarios.verdict(sc, o)[1] for sc, o in zip(cases, scenarios.run(loop_exe, cases))
           if not scenarios.verdict(sc, o)[0]]
    assert not bad, "\n".join(bad)


def test_many_controllers_at_once_step_as_one_does():
    """controller_step_many (one controller per NumPy lane, for campaigns) gives each lane's controller_step: the
    same codes and modes, the same numbers to NumPy's own transcendentals (a few ulp from libm's, through the
    plan's solves: tests/test_targets.py)."""
    rng = random.Random(21)
    lanes = 5
    states = [hugtot_gen.controller_init(hugtot.PAPER_VEHICLE.astuple(), (2.0, 0.1, 2.0, 0.01), 40.0 + k, k % 2)[1]
              for k in range(lanes)]
    many = tuple(np.array(col) for col in zip(*states))
    t = 0.0
    for _ in range(50):
        meas = [(rng.uniform(30.0, 50.0), rng.uniform(-0.6, 0.6), rng.uniform(-3.43, 3.43)) for _ in range(lanes)]
        one = [hugtot_gen.controller_step(states[k], t, *meas[k]) for k in range(lanes)]
        codes, many, fb, ft = hugtot_gen.controller_step_many(many, t, *(np.array(col) for col in zip(*meas)))
        assert list(codes) == [r[0] for r in one] == [0] * lanes
        np.testing.assert_allclose(fb, [r[2] for r in one], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(ft, [r[3] for r in one], rtol=1e-9, atol=1e-12)
        mode = hugtot_gen.CONTROLLER_FIELDS.index("mode")
        assert list(many[mode]) == [r[1][mode] for r in one]
        np.testing.assert_allclose(np.array(many, dtype=float).T, np.array([r[1] for r in one], dtype=float),
                                   rtol=1e-9, atol=1e-12)
        states = [r[1] for r in one]
        t += rng.choice((0.01, 0.1))


#: with the thruster assisting, a 1 m ascent of the matrix's seed 1 vehicle 2 (a thruster of 0.22 f_max), the plant
#: 20 % lighter and 30 % draggier than believed, under a 2 s swell of 10 % of f_max (46 % of the thrust)
FAST_SWELL_ASCENT = "vehicle 2 light, draggy sin2 -1 m"
#: its heavy twin: seed 3's vehicle 3 20 % heavier than believed (its engine 10 % weaker, 20 % slower), 5 m down
#: under a 10 s swell of 31 % of its thrust
HEAVY_SWELL_DIVE = "vehicle 3 slow sin10 5 m"


def _reserve_with_the_whole_swell(ctl: hugtot.Controller) -> float:
    """The brake's reserve (share of the thrust) had it kept the swell's whole share (swell_rho 1)."""
    fields = [1.0 if k == "swell_rho" else ctl.state[k] for k in hugtot_gen.CONTROLLER_FIELDS]
    return float(_scalar.brake_reserve(*fields))


def test_with_the_thruster_assisting_a_fast_swell_keeps_only_what_it_adds_up_to_over_the_brake(loop_exe):
    """A swell's push turns before it adds up over a brake longer than its half period: the brake keeps in reserve
    only its share over the brake (swell_rho, block swell_bound), timed from the crossings of the estimate's fast
    part. On the fast-swell ascent the half period the controller measured is the swell's (1 s), the share at the
    brake's start is below a third, the reserve below the whole swell's, and the ascent holds every bar (1.072
    times its reference with the whole share). A step of the same size crosses to one side only: the brake keeps
    the whole share. And where the brake stops the fitted mass (a vehicle read heavier than believed), the swell's
    share stays whole as the margin for the mass the fit may hide: the heavy twin (15.7 cm past its target on the
    swell's share over the brake) holds every bar."""
    sc, = scenarios.named(1, "thruster", FAST_SWELL_ASCENT)
    ctl = _at_brake(sc)
    fields = [ctl.state[k] for k in hugtot_gen.CONTROLLER_FIELDS]
    assert ctl.state["swell_half"] == pytest.approx(0.5 * sc.dist.p1, rel=0.1), ctl.state["swell_half"]
    assert ctl.state["swell_rho"] < 1.0 / 3.0, ctl.state["swell_rho"]
    assert float(_scalar.brake_mass(*fields)) > float(_scalar.mass(*fields))
    kept, whole = float(_scalar.brake_reserve(*fields)), _reserve_with_the_whole_swell(ctl)
    assert kept < whole - 0.05, (kept, whole)
    stepped = dataclasses.replace(sc, dist=scenarios.Disturbance(step=sc.dist.s1, t_step=5.0))
    twin = _at_brake(stepped)
    assert twin.state["fast_side"] != 0.0  # the premise: past the estimate's start-up, the step's fast part seen
    assert twin.state["swell_half"] == 0.0 and twin.state["swell_rho"] == 1.0, twin.state
    heavy, = scenarios.named(3, "thruster", HEAVY_SWELL_DIVE)
    braking = _at_brake(heavy)
    heavy_fields = [braking.state[k] for k in hugtot_gen.CONTROLLER_FIELDS]
    assert braking.state["swell_rho"] < 0.5  # the premise: a swell the share over the brake would cut
    assert float(_scalar.brake_mass(*heavy_fields)) == float(_scalar.mass(*heavy_fields))
    assert float(_scalar.brake_reserve(*heavy_fields)) == _reserve_with_the_whole_swell(braking)
    for case, o in zip((sc, heavy), scenarios.run(loop_exe, [sc, heavy])):
        ok, line = scenarios.verdict(case, o)
        assert ok, line


def _fly_noisy(sc: scenarios.Scenario, sigma_z: float, sigma_w: float, seed: int) -> scenarios.Outcome:
    """The scenario flown (the C controller against the true plant, _plant_step) with the measured depth and
    velocity off the true ones by white noise of sigma_z (m) and sigma_w (m/s) at every step, the engine's force
    measured exactly; the outcome from the true motion as the C loop (scenarios.run) takes it: its steps, the settle
    time (within 1 cm of the target from then on), the overshoot, the final error, the true thrust's impulse in
    all and in the cruise, and whether every command kept the nominal limits (checked a little more strictly than
    the C loop does: the engine's rate at the first step too, and to 1e-12 N)."""
    rng = random.Random(seed)
    v, h = sc.nominal, sc.dt
    ctl = hugtot.Controller(v, sc.z_to, assist=sc.assist, backend="c")
    z, w, fb = sc.z0, 0.0, 0.0
    s = 1.0 if sc.z_to > sc.z0 else -1.0
    zone = closed_loop.cruise_zone(sc.z0, sc.z_to)
    settle, overshoot, impulse, cruise, inside = None, 0.0, 0.0, 0.0, True
    n = math.ceil(scenarios.t_end(sc) / h - 1e-9)
    for k in range(n + 1):
        t = k * h
        fb_c, ft_c = ctl.step(t, z + rng.gauss(0.0, sigma_z), w + rng.gauss(0.0, sigma_w), fb)
        inside = inside and abs(ft_c) <= -v.f_min and abs(fb_c) <= v.f_max and (
            -v.c_down * h - 1e-12 <= fb_c - fb <= v.c_up * h + 1e-12)
        if k == n:
            break
        far = abs(z - sc.z_to) > zone
        z, w, fb, ft = _plant_step(sc, t, z, w, fb, fb_c, ft_c)
        impulse += abs(ft) * h
        cruise += abs(ft) * h if far else 0.0
        overshoot = max(overshoot, s * (z - sc.z_to))
        if abs(z - sc.z_to) > montecarlo.SETTLE_BAND:
            settle = None
        elif settle is None:
            settle = t + h
    return scenarios.Outcome(0, settle, overshoot, abs(z - sc.z_to), cruise, impulse, not inside)


#: the paper's vehicle, as believed and off it, under a swell, a current, none (dives and ascents of 1-40 m)
NOISY_MOVES = (("nominal", 0.0, 40.0, scenarios.Disturbance(s1=0.343, p1=10.0)),
               ("heavy, slick", 40.0, 35.0, scenarios.Disturbance(d0=-0.343)),
               ("light, draggy", 10.0, 11.0, scenarios.Disturbance()))


@pytest.mark.parametrize("assist", ["none", "thruster"])
@pytest.mark.parametrize("plant, z0, z_to, dist", NOISY_MOVES, ids=[m[0] for m in NOISY_MOVES])
def test_the_paper_vehicle_arrives_and_stays_with_noisy_depth_and_velocity(assist, plant, z0, z_to, dist):
    """Measured depth and velocity off by white noise of 2 mm and 2 mm/s at every step (a pressure sensor's and a
    Doppler log's order): the controller still holds every bar on the true motion (the disturbance estimate, 0.05 s
    holding, passes a velocity noise of sigma_w as about a sigma_w / sqrt(dt tau) of force, which the thruster
    answers: docs/controller.md gives its cost). Noise of 1 cm and 1 cm/s breaks buoyancy first (4.7 cm past the
    ascent's target): the bars there are the sensors', which the docs say. The estimate's fast part, which times a
    swell for the brake's reserve (swell_crossing), crosses every few steps under noise (every 0.03 s at 2 mm/s):
    the crossings closer than any swell's leave the whole share."""
    v = hugtot.PAPER_VEHICLE
    k_a, k_b = {"nominal": (1.0, 1.0), "heavy, slick": (1.2, 0.7), "light, draggy": (0.8, 1.3)}[plant]
    truth = dataclasses.replace(v, a=k_a * v.a, b=k_b * v.b)
    sc = scenarios.Scenario(f"paper {plant} {z0:g} -> {z_to:g} m", v, truth, z0, z_to, dist, assist)
    ok, line = scenarios.verdict(sc, _fly_noisy(sc, 0.002, 0.002, seed=7))
    assert ok, line


def test_a_brake_sees_a_mass_heavier_than_believed_in_time_to_stop_at_the_target(loop_exe):
    """Under the brake's deceleration a mass the model misses shows as a force (20 % more mass: a sixth of the
    braking force), and a swell moves on beside it: the estimate braking answers in 0.1 s (TAU_D_BRAKE), so that
    the brake's stopping thrust sees both within the stop; the test measures what that buys, the overshoot. Seed 4's vehicle 3 (2.6 kg, a thruster of 0.97 N that
    brakes it at up to 0.38 m/s^2, an engine of 0.25 N ramping at 4 mN/s), the plant 20 % heavier and 30 % slicker
    than believed, 5 m up under a 10 s swell of a tenth of the engine's force, passes its target by at most 0.5 cm
    (0.14 cm; 0.98 cm with the estimate braking in 0.5 s, as it did before: the matrix's worst on seed 4 then)."""
    sc, = scenarios.named(4, "thruster", "vehicle 3 heavy, slick sin10 -5 m")
    (o,) = scenarios.run(loop_exe, [sc])
    ok, line = scenarios.verdict(sc, o)
    assert ok and o.overshoot <= 0.005, line
