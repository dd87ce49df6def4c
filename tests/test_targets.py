"""One property suite against every target of the planner: the generated scalar Python, the NumPy lanes, the C
one move at a time and the C over a batch, from rest and from moving states, over the whole tested range.

The targets are printed from one flow program, so they must give the same plans:
* scalar Python and C: the same operations in the same order on the same libm, in IEEE double (the C is
  compiled -std=c99, which forbids contracting a*b+c into an FMA): equal to the last bit;
* the C batch calls the same function: equal to the last bit;
* NumPy: its own vectorised exp, log, log1p, expm1, cbrt, atan and tanh (AVX-512 here) differ from libm
  by up to 3 ulp; the junction solve resolves its root to the residual's rounding noise (8e-16 of its size,
  or 4e-16 of the root where the noise is larger), so a few-ulp change of the residual moves the plan within
  that band: t5 agrees to 1e-13 relative (85 ulp, 2e-14, was the worst of 20,000 random moves). With
  NumPy's vector transcendentals switched off it, too, is equal to the last bit (tested in a subprocess).
"""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import hugtot_gen
from hugtot import Trajectory, Vehicle

from oracles import integrate_plan
from targets import TARGETS, plan_batch, plan_from_batch, random_moves, ulps

I = {k: i for i, k in enumerate(hugtot_gen.FIELDS)}
NUMPY_REL = 1e-13  # see the module docstring: libm vs NumPy's vector functions, through the junction solve
SEED = 20261214


@pytest.fixture(scope="module")
def moves():
    return random_moves(2000, SEED)


@pytest.fixture(scope="module")
def plans(moves):
    return {t: plan_batch(t, *moves) for t in TARGETS}


def test_every_move_of_the_range_plans_on_every_target(plans):
    for t, (codes, _) in plans.items():
        assert (codes == 0).all(), (t, np.unique(codes))


def test_scalar_python_and_c_agree_to_the_last_bit(plans):
    assert np.array_equal(plans["python"][1], plans["c"][1])
    assert np.array_equal(plans["c"][1], plans["c_many"][1])


def test_numpy_agrees_within_its_vector_functions(plans):
    py, npm = plans["python"][1], plans["numpy"][1]
    assert np.array_equal(py[:, :4], npm[:, :4])  # regime, direction, z0, z5
    for k in ("t1", "t3", "t4", "t5", "peak_force"):
        rel = np.abs(py[:, I[k]] - npm[:, I[k]]) / np.maximum(np.abs(py[:, I[k]]), 1e-300)
        assert rel.max() <= NUMPY_REL, (k, rel.max(), int(ulps(py[:, I[k]], npm[:, I[k]]).max()))
    D = np.abs(py[:, I["z5"]] - py[:, I["z0"]])
    for k in ("z1", "z3", "z4"):
        assert (np.abs(py[:, I[k]] - npm[:, I[k]]) <= NUMPY_REL * D + 4 * np.spacing(np.abs(py[:, I[k]]))).all(), k


def _vector_features():
    """NumPy's dispatched x86 feature groups found on this machine (what NPY_DISABLE_CPU_FEATURES can turn off)."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    return [f for f in ("X86_V4", "X86_V3") if f in __cpu_dispatch__ and __cpu_features__.get(f)]


def test_numpy_without_vector_functions_agrees_to_the_last_bit(moves, plans, tmp_path):
    features = _vector_features()
    if not features:
        pytest.skip("NumPy dispatches no x86 vector groups here: its functions are libm's already")
    V, Z0, Z5 = moves
    data = tmp_path / "moves.npz"
    np.savez(data, V=V, Z0=Z0, Z5=Z5)
    script = ("import json, sys, numpy as np, hugtot_gen as g\n"
              f"d = np.load({str(data)!r})\n"
              "codes, f = g.plan_many(tuple(d['V'].T), d['Z0'], d['Z5'])\n"
              "np.save(sys.argv[1], np.array([f[k] for k in g.FIELDS], dtype=float).T)\n")
    out = tmp_path / "numpy_plain.npy"
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": " ".join(features)}
    subprocess.run([sys.executable, "-c", script, str(out)], check=True, env=env, timeout=300)
    assert np.array_equal(np.load(out), plans["python"][1])


def test_every_plan_is_consistent(moves, plans):
    V, Z0, Z5 = moves
    _, f = plans["c"]
    s = f[:, I["direction"]]
    assert set(np.unique(f[:, I["regime"]])) <= {1.0, 2.0}
    assert (s == np.sign(Z5 - Z0)).all()
    assert np.isfinite(f).all()
    t1, t3, t4, t5 = (f[:, I[k]] for k in ("t1", "t3", "t4", "t5"))
    assert ((0 < t1) & (t1 <= t3) & (t3 < t4) & (t4 < t5)).all()
    d = [s * (f[:, I[k]] - Z0) for k in ("z1", "z3", "z4")]
    slack = 4e-16 * (np.abs(Z0) + np.abs(Z5))
    assert ((d[0] > -slack) & (d[0] <= d[1] + slack) & (d[1] <= d[2] + slack) & (d[2] <= np.abs(Z5 - Z0) + slack)).all()
    hold = f[:, I["regime"]] == 1
    assert (f[hold, I["peak_force"]] == V[hold, 2]).all() and (f[~hold, I["peak_force"]] < V[~hold, 2]).all()


@pytest.mark.parametrize("target", TARGETS)
def test_each_target_stops_at_the_target_by_independent_integration(moves, plans, target):
    """The forces of the plans, integrated by scipy (DOP853/Radau), stop at rest at z5 (40 moves per target)."""
    V, Z0, Z5 = moves
    _, f = plans[target]
    for i in range(0, len(Z0), 50):
        tr = Trajectory.from_values(Vehicle(*V[i]), "exact", "numpy", tuple(int(x) if j < 2 else float(x)
                                                                              for j, x in enumerate(f[i])))
        D = abs(Z5[i] - Z0[i])
        (_, _), (_, _), (_, _), (d5, w5) = integrate_plan(tr)
        assert abs(d5 - D) <= 1e-9 * D + 1e-12, (i, d5, D)
        vmax = math.sqrt(V[i, 2] / V[i, 1])
        assert abs(w5) <= 1e-9 * vmax + 4 * np.spacing(tr.t5) * abs(V[i, 3]) / V[i, 0] + 1e-12, (i, w5)


def _edge_states(v, rng, n_targets=4):
    """The corners of the start-state domain: at rest with a force (F0 = f_max: no ramp up is left), moving with
    none, at the range's speed limit, barely moving; toward targets from 1 um to 5 km (descent frame, s = +1
    and its mirror image)."""
    V = math.sqrt(v[2] / v[1])
    corners = [(0.0, v[2]), (0.0, 1e-12 * v[2]), (0.0, 0.5 * v[2]), (1e-300, 0.0), (V, 0.0), (V, v[2]),
               (10.0 * V, 0.0), (10.0 * V, v[2]), (2.0 * V, 0.3 * v[2])]
    S, Z5 = [], []
    for w, F in corners:
        for D in (1e-6, 1.0, 100.0, 5000.0)[:n_targets]:
            for s in (1, -1):
                z = float(rng.uniform(-100, 100))
                S.append((z, s * w, s * F))
                Z5.append(z + s * D)
    return S, Z5


@pytest.fixture(scope="module", params=["paper", "range"])
def states(request):
    """Groups (vehicle, start states, targets): points of plans (sampled), kicked in depth, speed and force,
    and the corners of the state domain; the paper vehicle on moves of 0.3-400 m, or eight vehicles from
    anywhere in the range."""
    rng = np.random.default_rng(SEED)
    if request.param == "paper":
        groups = [((50.5, 10.0, 3.43, -10.0, 0.1715, 0.1715), (40.0, 5.0, -40.0, 400.0, 0.3))]
    else:
        V, Z0, Z5 = random_moves(64, SEED + 1)
        moves = np.clip(Z5 - Z0, -8000.0, 8000.0)  # kicked by 1 % they stay inside the range of moves
        groups = [(tuple(float(x) for x in V[i]), tuple(float(x) for x in moves[i:i + 5])) for i in range(0, 64, 8)]
    out = []
    for v, targets in groups:
        S, Z5 = _edge_states(v, rng)
        vmax = np.sqrt(v[2] / v[1])
        for z5 in targets:
            code, tr = hugtot_gen.plan(v, 0.0, z5)
            assert code == 0
            for t in rng.uniform(0, tr[I["t5"]], 30):
                code, st = hugtot_gen.sample(v, tr, float(t))
                s = np.sign(z5)
                kick = rng.random() < 0.5
                w = max(s * st[1] + (rng.normal(0, 0.1 * vmax) if kick else 0.0), 0.0) * s
                F = min(max(s * st[3] + (rng.normal(0, 0.1 * v[2]) if kick else 0.0), 0.0), v[2]) * s
                S.append((st[0] + (rng.normal(0, 0.01 * abs(z5)) if kick else 0.0), w, F))
                Z5.append(z5)
        out.append((v, np.array(S), np.array(Z5)))
    return out


def test_planning_from_a_state_agrees_on_every_target(states):
    for v, S, Z5 in states:
        _agree_from_states(v, S, Z5)


def _agree_from_states(v, S, Z5):
    res = {t: plan_from_batch(t, v, S, Z5) for t in TARGETS}
    codes = res["python"][0]
    # kicked past the target and moving away is outside the policy (E_STATE); too close to stop, E_OVERSHOOT;
    # kicked to within 1 nm of a nanometre target, a move below the range (E_DISTANCE)
    allowed = {0, hugtot_gen.E_OVERSHOOT, hugtot_gen.E_STATE, hugtot_gen.E_DISTANCE}
    assert allowed >= set(np.unique(codes)) and (codes == 0).sum() > 50, v
    for t in TARGETS:
        assert np.array_equal(res[t][0], codes), t
    ok = codes == 0
    assert np.array_equal(res["python"][1][ok], res["c"][1][ok])
    assert np.array_equal(res["c"][1][ok], res["c_many"][1][ok])
    assert np.isfinite(res["c"][1][ok]).all()
    py, npm = res["python"][1][ok], res["numpy"][1][ok]
    rel = np.abs(py[:, I["t5"]] - npm[:, I["t5"]]) / py[:, I["t5"]]
    # A state at its minimum stopping distance (on a plan's ramp down or brake) is the threshold between
    # reversing now and a rise too short to matter; with NumPy's functions it can fall either way, and the
    # rise grows like the square root of the distance past the minimum (1e-12 of it): t5 to 1e-9 there.
    edge = (py[:, I["t1"]] == 0.0) | (npm[:, I["t1"]] == 0.0)
    assert rel[~edge].max() <= NUMPY_REL and rel[edge].max(initial=0.0) <= 1e-9, (rel[~edge].max(), rel[edge].max(initial=0))
    # an overshoot reports where the vehicle stops at the earliest: past the target, on every target
    over = codes == hugtot_gen.E_OVERSHOOT
    for t in TARGETS:
        z4 = res[t][1][over, I["z4"]]
        assert (np.sign(Z5[over] - S[over, 0]) * (z4 - Z5[over]) > 0).all(), t


def test_plans_from_states_stop_at_the_target_by_independent_integration(states):
    """The replanned forces, integrated by scipy from each start state (the corners among them), stop at rest
    at z5 (every seventh plan of each group, the corners all)."""
    for v, S, Z5 in states:
        codes, f = plan_from_batch("c", v, S, Z5)
        n_edge = len(_edge_states(v, np.random.default_rng(0))[0])
        vmax = math.sqrt(v[2] / v[1])
        for i in [i for i in range(len(Z5)) if codes[i] == 0 and (i < n_edge or i % 7 == 0)]:
            tr = Trajectory.from_values(Vehicle(*v), "exact", "c", tuple(int(x) if j < 2 else float(x)
                                                                          for j, x in enumerate(f[i])))
            D = abs(Z5[i] - S[i, 0])
            (_, _), (_, _), (_, _), (d5, w5) = integrate_plan(tr, start=tuple(S[i]))
            assert abs(d5 - D) <= 1e-9 * D + 1e-9 * vmax * tr.t5 * 1e-3 + 1e-12, (v, tuple(S[i]), Z5[i], d5, D)
            assert abs(w5) <= 1e-8 * vmax + 1e-12, (v, tuple(S[i]), Z5[i], w5)
