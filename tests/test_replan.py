"""Replanning: the policy from any moving state (plan(vehicle, (z, w, f_b), z_to))."""
import math

import numpy as np
import pytest

import hugtot
from hugtot import PAPER_VEHICLE, ParameterError, PlanningError

from oracles import integrate_plan

BACKENDS = ("numpy", "c")


def state_at(traj, t):
    s = traj.sample(t)
    return float(s.z), float(s.w), float(s.f_buoyancy)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("z5", [40.0, 5.0, -40.0, 400.0])
def test_replanning_on_a_plan_reproduces_its_rest(backend, z5):
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, z5)
    for frac in (0.01, 0.1, 0.2, 0.5, 0.76, 0.9, 0.99, 0.999):
        t_r = frac * tr.t5
        new = hugtot.plan(PAPER_VEHICLE, state_at(tr, t_r), z5, backend=backend)
        assert math.isclose(new.t5 + t_r, tr.t5, rel_tol=1e-9), (frac, new.t5 + t_r, tr.t5)
        if t_r < tr.t3:
            assert math.isclose(new.z3, tr.z3, rel_tol=1e-9, abs_tol=1e-9 * abs(z5))
        tt = np.linspace(0.0, new.t5 * 1.01, 37)
        for a, b in zip(new.sample(tt), tr.sample(tt + t_r)):
            np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * (abs(z5) + 10))


@pytest.mark.parametrize("backend", BACKENDS)
def test_replanning_after_a_kick_is_checked_by_integration(backend):
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)
    rng = np.random.default_rng(3)
    for _ in range(12):
        t_r = rng.uniform(0.5, tr.t3)
        z, w, fb = state_at(tr, t_r)
        kicked = (z + rng.normal(0, 0.2), max(w + rng.normal(0, 0.05), 0.0), fb)
        new = hugtot.plan(PAPER_VEHICLE, kicked, 40.0, backend=backend)
        (_, _), (_, _), (_, _), (d, wf) = integrate_plan(new, start=kicked)
        assert math.isclose(d, 40.0 - kicked[0], rel_tol=1e-9)
        assert abs(wf) < 1e-8


def test_faster_than_terminal_velocity_is_fine():
    new = hugtot.plan(PAPER_VEHICLE, (0.0, 0.8, PAPER_VEHICLE.f_max), 200.0)  # w > V = 0.586 m/s: the coth branch
    (_, _), (_, _), (_, _), (d, wf) = integrate_plan(new, start=(0.0, 0.8, PAPER_VEHICLE.f_max))
    assert math.isclose(d, 200.0, rel_tol=1e-9) and abs(wf) < 1e-8


@pytest.mark.parametrize("backend", BACKENDS)
def test_overshoot_reports_the_minimum_stopping_distance(backend):
    with pytest.raises(PlanningError, match=r"minimum stopping distance from this state is 9\.475"):
        hugtot.plan(PAPER_VEHICLE, (30.0, 0.5, 3.43), 31.0, backend=backend)


@pytest.mark.parametrize("state", [(0.0, -0.1, 1.0), (0.0, 0.1, 5.0), (0.0, 0.1, -1.0), (0.0, float("nan"), 1.0)])
def test_bad_states(state):
    with pytest.raises(ParameterError):  # an invalid state is an input error (a ValueError), not a planning failure
        hugtot.plan(PAPER_VEHICLE, state, 40.0)


def test_closed_loop_with_replanning_arrives_no_later():
    """Replanning every few seconds under the Simulation 2 disturbance settles (1 cm) no later than without
    it. Measured: earlier by 0.02 to 0.33 s. Taking every replan instead ('always') is up to 0.02 s later
    with ideal actuators: the SMC can track the original plan with forces beyond f_max, which a plan from
    the disturbed state within the nominal limits cannot beat; 'no_later' refuses such replans."""
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)
    base = hugtot.simulate(PAPER_VEHICLE, tr, disturbance="0.2*sin(2*t/pi)")
    for every in (1.0, 2.0, 3.0, 5.0):
        re = hugtot.simulate(PAPER_VEHICLE, tr, disturbance="0.2*sin(2*t/pi)", replan_every=every)
        assert re.limits["replans"] >= 1
        assert abs(re.metrics["final_z"] - 40.0) < 1e-3
        assert re.metrics["settle_time"] <= base.metrics["settle_time"], every
        anyway = hugtot.simulate(PAPER_VEHICLE, tr, disturbance="0.2*sin(2*t/pi)", replan_every=every,
                                 replan_policy="always")
        assert anyway.limits["replans"] >= re.limits["replans"]
        assert abs(anyway.metrics["settle_time"] - base.metrics["settle_time"]) < 0.03


def test_replanning_without_disturbance_changes_nothing():
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)
    re = hugtot.simulate(PAPER_VEHICLE, tr, replan_every=7.0)
    assert re.metrics["max_abs_ez"] < 1e-6 and abs(re.metrics["final_z"] - 40.0) < 1e-6


def test_replanning_helps_when_the_actuators_are_limited():
    """With saturation and slew limits the SMC cannot track the plan (it uses the engine at its limits);
    taking every replan from the engine's real force every 3 s settles much earlier (95.6 s vs 111.6 s)."""
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)
    kw = {"disturbance": "0.2*sin(2*t/pi)", "actuators": "limited", "t_end": 130.0, "controller": "smc"}
    base = hugtot.simulate(PAPER_VEHICLE, tr, **kw)
    re = hugtot.simulate(PAPER_VEHICLE, tr, replan_every=3.0, replan_policy="always", **kw)
    assert re.metrics["settle_time"] < base.metrics["settle_time"] - 5.0
    assert re.metrics["max_abs_ez"] < base.metrics["max_abs_ez"] / 2


def test_cli_simulate_with_replanning(capsys):
    from hugtot import cli

    assert cli.main(["simulate", "--from", "0", "--to", "40", "--disturbance", "0.2*sin(2*t/pi)",
                     "--replan-every", "2"]) == 0
    out = capsys.readouterr().out
    assert "replans" in out and "settle_time" in out
    assert cli.main(["simulate", "--from", "0", "--to", "40", "--replan-every", "0"]) == 2
    assert "replan_every" in capsys.readouterr().err
