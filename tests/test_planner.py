"""The exact planner for every move, on both backends, checked by independent integration."""
import json
import math
import pathlib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hugtot
from hugtot import PAPER_VEHICLE, ParameterError, Vehicle

import hugtot_gen
from hugtot.trajectory import REGIMES

from oracles import integrate_plan
from targets import TARGETS, plan_batch, plan_from_batch

BACKENDS = ("numpy", "c")
DATA = pathlib.Path(__file__).parent / "data" / "reference_set.json"


def relclose(x, ref, rel=1e-9, abs_=0.0):
    return abs(x - ref) <= rel * abs(ref) + abs_


def check_by_integration(traj, rel=1e-9):
    """The plan's forces, integrated independently, stop the vehicle at the target."""
    D = abs(traj.z5 - traj.z0)
    (d1, w1), (d3, w3), (d4, w4), (d5, w5) = integrate_plan(traj)
    s = traj.direction
    assert relclose(d5, D, rel, 1e-12), (d5, D)
    v = traj.vehicle
    vmax = math.sqrt(v.f_max / v.b)
    # t4 and t5 are absolute times: the brake's length is known to a few ulp(t5) only, which at the
    # thruster's deceleration |f_min|/a is a velocity of that many ulp times |f_min|/a
    w_repr = 4 * np.spacing(traj.t5) * abs(v.f_min) / v.a
    assert abs(w5) <= rel * vmax + w_repr + 1e-12, (w5, w_repr)
    for d, z in ((d1, traj.z1), (d3, traj.z3), (d4, traj.z4)):
        assert relclose(traj.z0 + s * d, z, rel, rel * D), (d, z)
    for w, wp in ((w1, traj.w1), (w3, traj.w3), (w4, traj.w4)):
        assert relclose(s * w, wp, rel, rel * vmax), (w, wp)


# --------------------------------------------------------------------------- reference set
def reference_cases():
    return json.loads(DATA.read_text())["cases"] if DATA.exists() else []


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("case", reference_cases(), ids=lambda c: f"{c['regime']}-{c['z0']}-{c['z5']}")
def test_reference_set(case, target):
    """Every target against the 30-digit Taylor integration of the piecewise ODE (scripts/reference_set.py)."""
    v = tuple(float(case["vehicle"][k]) for k in ("a", "b", "f_max", "f_min", "c_up", "c_down"))
    z0, z5 = float(case["z0"]), float(case["z5"])
    codes, rows = plan_batch(target, np.array([v]), np.array([z0]), np.array([z5]))
    assert codes[0] == 0
    tr = dict(zip(hugtot_gen.FIELDS, rows[0]))
    assert REGIMES[int(tr["regime"])] == case["regime"]
    s = tr["direction"]
    for k in ("t1", "t3", "t4", "t5", "peak_force"):
        assert relclose(tr[k], float(case[k]), 1e-9, 1e-12), (k, tr[k], case[k])
    for k in ("z1", "z3", "z4"):
        assert relclose(tr[k], z0 + s * float(case[k]), 1e-9, 1e-9 * abs(z5 - z0)), k
    for k in ("w1", "w3", "w4"):
        assert relclose(tr[k], s * float(case[k]), 1e-9), k
    # replanning from rest at z0 is the same plan, on every target
    codes_f, rows_f = plan_from_batch(target, v, np.array([[z0, 0.0, 0.0]]), np.array([z5]))
    assert codes_f[0] == 0 and rows_f[0][7] == rows[0][7]


def test_reference_set_covers_every_regime():
    cases = reference_cases()
    assert {c["regime"] for c in cases} == {"hold", "peak"}
    assert any(float(c["z5"]) < float(c["z0"]) for c in cases)  # an ascent


@pytest.mark.slow
def test_reference_entry_recomputes():
    """The reference set is what its script computes (one short entry, recomputed at 20 digits)."""
    import sys

    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "scripts"))
    import reference_set

    case = min((c for c in reference_cases() if c["regime"] == "peak"), key=lambda c: float(c["t5"]))
    fresh = reference_set.entry(case["vehicle"], case["z0"], case["z5"], dps=20)
    for k in ("t3", "t5", "peak_force"):
        assert relclose(float(fresh[k]), float(case[k]), 1e-15)


# --------------------------------------------------------------------------- whole range
def log_uniform(lo, hi):
    """Floats log-uniform in [lo, hi] (exp(log(hi)) can round above hi: kept inside)."""
    return st.floats(math.log(lo), math.log(hi)).map(lambda x: min(max(math.exp(x), lo), hi))


def vehicles():
    lu = log_uniform
    return st.builds(lambda a, b, fmax, fmin, tu, td: Vehicle(a, b, fmax, -fmin, fmax / tu, fmax / td),
                     lu(1, 1e4), lu(0.1, 1e4), lu(0.01, 1e4), lu(0.01, 1e4), lu(0.1, 3600), lu(0.1, 3600))


def moves():
    """(z0, distance, sign) with both depths inside the tested range [-11000, 11000] m."""
    def inside(m):
        z0, D, sign = m
        return (z0, D, -sign) if abs(z0 + sign * D) > 11000 else m
    return st.tuples(st.floats(-100, 100), log_uniform(1e-3, 11000), st.sampled_from((1, -1))).map(inside)


EXTREMES = [  # corners of the tested range: (a, b, f_max, f_min, ramp up, ramp down, distance)
    (1, 1e4, 1e4, -1e4, 3600, 3600, 11000), (1, 1e4, 1e4, -0.01, 3600, 0.1, 11000),
    (1e4, 0.1, 0.01, -1e4, 0.1, 3600, 1e-3), (1e4, 0.1, 0.01, -0.01, 3600, 3600, 11000),
    (1, 0.1, 1e4, -1e4, 0.1, 0.1, 1e-3), (1e4, 1e4, 0.01, -1e4, 3600, 0.1, 1e-3), (50.5, 10, 3.43, -10, 20, 20, 1e-3)]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("corner", EXTREMES)
def test_corners_of_the_range(corner, backend):
    a, b, fm, fn, tu, td, D = corner
    v = Vehicle(a, b, fm, fn, fm / tu, fm / td)
    for z0, sign in ((3.0, 1), (3.0, -1)) if D < 10000 else ((-5000.0, 1), (5000.0, -1)):
        check_by_integration(hugtot.plan(v, z0, z0 + sign * D, backend=backend))


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(vehicles(), moves())
def test_any_vehicle_any_move_stops_at_target(v, move):
    z0, D, sign = move
    z5 = z0 + sign * D
    ref = None
    for backend in BACKENDS:
        tr = hugtot.plan(v, z0, z5, backend=backend)
        vals = np.array([tr.t1, tr.t3, tr.t4, tr.t5, tr.z1, tr.z3, tr.z4, tr.w1, tr.w3, tr.w4, tr.peak_force])
        assert np.isfinite(vals).all()
        assert 0 < tr.t1 <= tr.t3 < tr.t4 < tr.t5
        assert tr.regime in ("hold", "peak") and tr.direction == sign
        assert (tr.peak_force == v.f_max) if tr.regime == "hold" else (0 < tr.peak_force < v.f_max)
        if ref is None:
            ref = vals
        else:
            np.testing.assert_allclose(vals, ref, rtol=1e-12, atol=1e-12 * (abs(z0) + D))
    check_by_integration(tr)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(vehicles(), log_uniform(1e-3, 10000), st.sampled_from(BACKENDS))
def test_ascent_mirrors_descent_and_time_grows_with_distance(v, D, backend):
    # from 0 the two distances are the same double, so the mirror must be exact
    down = hugtot.plan(v, 0.0, D, backend=backend)
    up = hugtot.plan(v, 0.0, -D, backend=backend)
    for k in ("t1", "t3", "t4", "t5", "peak_force"):
        assert getattr(up, k) == getattr(down, k)
    for k in ("z1", "z3", "z4", "w1", "w3", "w4"):
        assert getattr(up, k) == -getattr(down, k)
    longer = hugtot.plan(v, 0.0, 1.1 * D, backend=backend)
    assert longer.t5 > down.t5


def test_none_regime():
    tr = hugtot.plan(PAPER_VEHICLE, 12.5, 12.5)
    assert tr.regime == "none" and tr.direction == 0 and tr.t5 == 0.0 and tr.z3 == 12.5
    s = tr.sample([-1.0, 0.0, 5.0])
    assert (s.z == 12.5).all() and (s.w == 0).all()


def test_regimes_meet_continuously():
    """At the hold/peak boundary the two regimes give the same arrival time."""
    full = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)
    d_edge = hugtot.plan_many(PAPER_VEHICLE, np.zeros(1), np.array([1.0]))  # warm
    del full, d_edge
    peak_edge = hugtot.plan(PAPER_VEHICLE, 0.0, 5.0)
    assert peak_edge.regime == "peak"
    lo, hi = 5.0, 40.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if hugtot.plan(PAPER_VEHICLE, 0.0, mid).regime == "peak":
            lo = mid
        else:
            hi = mid
    a, b = hugtot.plan(PAPER_VEHICLE, 0.0, lo), hugtot.plan(PAPER_VEHICLE, 0.0, hi)
    assert a.regime == "peak" and b.regime == "hold"
    assert math.isclose(a.t5, b.t5, rel_tol=1e-9) and math.isclose(a.peak_force, PAPER_VEHICLE.f_max, rel_tol=1e-9)


# --------------------------------------------------------------------------- sampling
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("z5", [40.0, 2.0, -40.0])
def test_sample_is_continuous_and_consistent(backend, z5):
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, z5, backend=backend)
    for t_sw, z_sw, w_sw in ((tr.t1, tr.z1, tr.w1), (tr.t3, tr.z3, tr.w3), (tr.t4, tr.z4, tr.w4)):
        s = tr.sample(np.array([t_sw * (1 - 1e-13), t_sw * (1 + 1e-13)]))
        assert np.allclose(s.z, z_sw, rtol=1e-11, atol=1e-11) and np.allclose(s.w, w_sw, rtol=1e-9, atol=1e-12)
    s = tr.sample(np.array([-5.0, 0.0, tr.t5, tr.t5 + 10]))
    assert list(s.z) == [0.0, 0.0, z5, z5] and not s.w.any() and not s.f_thrust.any()
    # the sampled acceleration is the ODE's: a w' + b|w|w = f
    t = np.linspace(0.01, tr.t5 * 0.999, 401)
    s = tr.sample(t)
    v = PAPER_VEHICLE
    resid = v.a * s.w_dot + v.b * np.abs(s.w) * s.w - (s.f_buoyancy + s.f_thrust)
    assert np.abs(resid).max() < 1e-12 * v.f_max * 10
    # and depth is the integral of velocity
    tt = np.linspace(0, tr.t5, 20001)
    ss = tr.sample(tt)
    integral = np.concatenate([[0], np.cumsum(0.5 * (ss.w[1:] + ss.w[:-1]) * np.diff(tt))])
    assert np.abs(integral - (ss.z - tr.z0)).max() < 1e-6 * abs(z5)


def test_sample_backends_agree():
    tr_n = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)
    tr_c = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0, backend="c")
    t = np.linspace(-1, 90, 3001)
    for a_, b_ in zip(tr_n.sample(t), tr_c.sample(t)):
        np.testing.assert_allclose(a_, b_, rtol=1e-12, atol=1e-13)


def test_sample_shapes():
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)
    assert tr.sample(10.0).z.shape == ()
    assert tr.sample(np.zeros((3, 4))).w.shape == (3, 4)


# --------------------------------------------------------------------------- plan_many
@pytest.mark.parametrize("backend", BACKENDS)
def test_plan_many_matches_plan(backend):
    rng = np.random.default_rng(5)
    z0 = rng.uniform(0, 50, 200)
    z5 = z0 + rng.choice([-1, 1], 200) * np.exp(rng.uniform(np.log(1e-3), np.log(2000), 200))
    z5[:3] = z0[:3]
    out = hugtot.plan_many(PAPER_VEHICLE, z0, z5, backend=backend)
    for i in range(0, 200, 7):
        tr = hugtot.plan(PAPER_VEHICLE, z0[i], z5[i])
        assert out["regime"][i] == tr.regime
        for k in ("t1", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4", "peak_force"):
            assert relclose(out[k][i], getattr(tr, k), 1e-12, 1e-12 * (abs(z0[i]) + 1)), (k, i)


# --------------------------------------------------------------------------- the paper's recipe
@pytest.mark.parametrize("backend", BACKENDS)
def test_paper_method_reproduces_printed_figures(backend):
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0, method="paper", backend=backend)
    printed = {"t2": 63.5238, "t3": 66.1899, "t4": 86.1899, "t5": 87.7597, "z3": 30.1475}  # Sec. 6.1
    for k, v in printed.items():
        assert round(getattr(tr, k), 4) == v, k


def test_paper_plan_under_exact_dynamics():
    """z5_exact_dynamics is where the paper's switching times really stop the vehicle (independent integration)."""
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0, method="paper")
    exact = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)
    follow = exact.replace(t3=tr.t3, t4=tr.t4, t5=tr.t5_exact_dynamics)
    (_, _), (_, _), (_, _), (d5, w5) = integrate_plan(follow)
    assert relclose(d5, tr.z5_exact_dynamics, 1e-9) and abs(w5) < 1e-9
    assert tr.z5_exact_dynamics - 40.0 > 0.02  # the paper overshoots by about 2.9 cm
    assert tr.t5_exact_dynamics > exact.t5


def test_paper_method_refuses_short_moves():
    with pytest.raises(hugtot.PlanningError, match="deep moves"):
        hugtot.plan(PAPER_VEHICLE, 0.0, 3.0, method="paper")


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("field,value", [("a", 0.0), ("a", -1.0), ("b", float("nan")), ("f_max", 0.0),
                                         ("f_min", 0.0), ("f_min", 1.0), ("c_up", -0.1), ("c_down", float("inf"))])
def test_bad_vehicle_names_the_parameter(field, value):
    kw = {k: getattr(PAPER_VEHICLE, k) for k in ("a", "b", "f_max", "f_min", "c_up", "c_down")}
    kw[field] = value
    with pytest.raises(ParameterError) as exc:
        Vehicle(**kw)
    assert exc.value.parameter == field and field in str(exc.value)
    assert " in [" in str(exc.value)  # the valid range is named
    assert isinstance(exc.value, ValueError)


@pytest.mark.parametrize("kw,name", [({"z_from": float("nan")}, "z_from"), ({"z_to": float("inf")}, "z_to"),
                                     ({"method": "fast"}, "method"), ({"backend": "gpu"}, "backend")])
def test_bad_plan_arguments(kw, name):
    args = {"z_from": 0.0, "z_to": 40.0, **kw}
    with pytest.raises(ParameterError) as exc:
        hugtot.plan(PAPER_VEHICLE, **args)
    assert exc.value.parameter == name


def test_vehicle_from_toml(tmp_path):
    f = tmp_path / "v.toml"
    f.write_text("[vehicle]\na = 50.5\nb = 10\nf_max = 3.43\nf_min = -10\nc_up = 0.1715\nc_down = 0.1715\n")
    assert Vehicle.from_toml(f) == PAPER_VEHICLE
    f.write_text("[vehicle]\na = 50.5\n")
    with pytest.raises(ParameterError, match="vehicle.b"):
        Vehicle.from_toml(f)
