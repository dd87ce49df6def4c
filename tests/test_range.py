"""The tested range is enforced everywhere: each input outside it is refused, naming the parameter and its
range (Vehicle, plan(), and the generated code of every target); every plan is checked before it is
returned, and a plan that fails its check is an error, never a success."""
import math

import numpy as np
import pytest

import hugtot
import hugtot_gen
from hugtot import PAPER_VEHICLE, ParameterError, PlanningError, Vehicle

from targets import TARGETS, plan_batch

P = PAPER_VEHICLE.astuple()
R = hugtot_gen.RANGES
#: (index in the vehicle tuple, a value outside the range, the code, the parameter)
OUTSIDE = [(0, 0.999, "A", "a"), (0, 1.0001e4, "A", "a"), (1, 0.0999, "B", "b"), (1, 1e308, "B", "b"),
           (2, 0.0099, "F_MAX", "f_max"), (2, 2e4, "F_MAX", "f_max"), (3, -1e-300, "F_MIN", "f_min"),
           (3, -1.0001e4, "F_MIN", "f_min"), (4, 3.43 / 0.0999, "C_UP", "c_up"), (4, 3.43 / 3601.0, "C_UP", "c_up"),
           (5, 5e-324, "C_DOWN", "c_down"), (5, math.inf, "C_DOWN", "c_down"), (0, math.nan, "A", "a")]


@pytest.mark.parametrize("index,value,code,name", OUTSIDE)
def test_a_vehicle_outside_the_range_is_refused_by_every_target(index, value, code, name):
    v = list(P)
    v[index] = value
    for target in TARGETS:
        codes, _ = plan_batch(target, np.array([v]), np.array([0.0]), np.array([40.0]))
        assert codes[0] == getattr(hugtot_gen, f"E_{code}"), target
    assert name in hugtot_gen.MESSAGES[getattr(hugtot_gen, f"E_{code}")]
    with pytest.raises(ParameterError) as exc:
        Vehicle(*v)
    assert exc.value.parameter == name and "[" in str(exc.value)  # the range is in the message


def test_the_ends_of_the_range_are_inside():
    lo = Vehicle(R["A"][0], R["B"][0], R["F_MAX"][0], R["F_MIN"][1], R["F_MAX"][0] / R["RAMP"][1],
                 R["F_MAX"][0] / R["RAMP"][0])
    hi = Vehicle(R["A"][1], R["B"][1], R["F_MAX"][1], R["F_MIN"][0], R["F_MAX"][1] / R["RAMP"][0],
                 R["F_MAX"][1] / R["RAMP"][1])
    for v in (lo, hi):
        for z0, z5 in ((0.0, R["DISTANCE"][0]), (R["DEPTH"][0], 0.0), (0.0, R["DEPTH"][1]), (5.0, 5.0)):
            for backend in ("numpy", "c"):
                tr = hugtot.plan(v, z0, z5, backend=backend)
                assert math.isfinite(tr.t5) and tr.z5 == z5


@pytest.mark.parametrize("z0,z5,name", [(0.0, 0.5e-9, "z_to"), (0.0, 11000.5, "z_to"), (-11000.5, 0.0, "z_from"),
                                        (-5000.0, 6001.0, "z_to"), (0.0, 1e308, "z_to"), (0.0, 5e-324, "z_to")])
def test_depths_and_moves_outside_the_range_are_parameter_errors(z0, z5, name):
    for backend in ("numpy", "c"):
        with pytest.raises(ParameterError) as exc:
            hugtot.plan(PAPER_VEHICLE, z0, z5, backend=backend)
        assert exc.value.parameter == name and " m" in str(exc.value)


@pytest.mark.parametrize("state", [(0.0, -0.1, 1.0), (0.0, 0.1, 5.0), (0.0, 0.1, -1.0), (0.0, math.nan, 1.0),
                                   (0.0, 1e154, 1.0), (0.0, 0.1, math.inf), (0.0, 10.0, 1.0)])
@pytest.mark.parametrize("backend", ["numpy", "c"])
def test_an_invalid_state_for_replanning_is_a_parameter_error(state, backend):
    with pytest.raises(ParameterError) as exc:
        hugtot.plan(PAPER_VEHICLE, state, 40.0, backend=backend)
    assert isinstance(exc.value, ValueError) and exc.value.parameter.startswith("state")


def test_sampling_at_a_non_finite_time_is_an_error():
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0, backend="c")
    for t in (math.nan, math.inf, [1.0, math.nan]):
        with pytest.raises(ParameterError, match="t must be"):
            tr.sample(t)
    code, state = hugtot_gen.sample(P, tr.fields(), math.nan)
    assert code == hugtot_gen.E_TIME and all(math.isnan(x) for x in state)


def test_a_plan_that_fails_its_check_is_an_error(monkeypatch):
    """A solve that returns a wrong junction (here: the brake's length made negative) is caught by the check."""
    from hugtot_gen import _blocks_py

    real = _blocks_py.brake_time
    monkeypatch.setattr(_blocks_py, "brake_time", lambda *args: -real(*args))
    code, traj = hugtot_gen.plan(P, 0.0, 40.0)
    assert code == hugtot_gen.E_CHECK and traj[0] == hugtot_gen.Regime.INVALID and not any(traj[2:])
    monkeypatch.setattr(_blocks_py, "brake_time", real)
    real_res = _blocks_py.hold_residual

    def short(*args):  # a junction whose distances do not add up to the move
        R, dR, w3, w4, dz_hold, dz_down, dz_brake = real_res(*args)
        return R, dR, w3, w4, dz_hold, 0.9 * dz_down, dz_brake

    monkeypatch.setattr(_blocks_py, "hold_residual", short)
    assert hugtot_gen.plan(P, 0.0, 40.0)[0] == hugtot_gen.E_CHECK
    with pytest.raises(PlanningError, match="failed its check"):
        hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)


def test_the_smc_is_nan_for_invalid_input_and_says_why():
    gains, desired = (2.0, 0.1, 2.0, 0.01), (1.0, 0.1, 0.0)
    assert hugtot_gen.smc(P, gains, desired, 1.0, 0.1)[0] == 0
    for g, d, z, code in (((2.0, -0.1, 2.0, 0.01), desired, 1.0, "GAINS"), (gains, desired, math.nan, "SMC_STATE"),
                          (gains, (1.0, 0.1, 1e308), 1.0, "SMC_STATE")):
        c, f, s = hugtot_gen.smc(P, g, d, z, 0.1)
        assert c == getattr(hugtot_gen, f"E_{code}") and math.isnan(f) and math.isnan(s)
