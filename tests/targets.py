"""Every target of the generated planner behind one interface, for the property suite.

A target plans batches of moves (or of moving start states): 'python' (hugtot_gen's scalar module, one
call per move), 'numpy' (hugtot_gen's NumPy lanes, one call for the batch), 'c' (hugtot_plan, one call
per move) and 'c_many' (hugtot_plan_each / hugtot_plan_from_many, one call for the batch). Each returns
(codes, fields) with fields an (n, 15) array in hugtot_trajectory order.
"""
from __future__ import annotations

import math
import random

import numpy as np

import hugtot_gen
from hugtot import backends

TARGETS = ("python", "numpy", "c", "c_many")
NF = len(hugtot_gen.FIELDS)
RANGES = hugtot_gen.RANGES


def _c():
    return backends._c()


def plan_batch(target, V, Z0, Z5):
    """Plans of moves (V an (n, 6) array of vehicles, Z0 and Z5 the depths) on one target."""
    n = len(Z0)
    if target == "python":
        rows = [hugtot_gen.plan(tuple(V[i]), float(Z0[i]), float(Z5[i])) for i in range(n)]
        return np.array([r[0] for r in rows]), np.array([r[1] for r in rows], dtype=float)
    if target == "numpy":
        codes, f = hugtot_gen.plan_many(tuple(np.asarray(V).T), np.asarray(Z0), np.asarray(Z5))
        return codes, np.array([f[k] for k in hugtot_gen.FIELDS], dtype=float).T
    m = _c()
    if target == "c":
        out = m.ffi.new("hugtot_trajectory *")
        codes, rows = [], []
        for i in range(n):
            cv = backends.CBackend._vehicle(tuple(float(x) for x in V[i]))
            codes.append(m.lib.hugtot_plan(cv, float(Z0[i]), float(Z5[i]), out))
            rows.append(backends.TRAJECTORY_STRUCT.unpack(m.ffi.buffer(out)))
        return np.array(codes), np.array(rows, dtype=float)
    codes, f = backends.CBackend.plan_each(tuple(np.asarray(V).T), np.asarray(Z0), np.asarray(Z5))
    return codes, np.array([f[k] for k in hugtot_gen.FIELDS], dtype=float).T


def plan_from_batch(target, v, S, Z5):
    """Plans from moving start states S (an (n, 3) array of z, w, f_b) to Z5, one vehicle v, on one target."""
    n = len(Z5)
    if target == "python":
        rows = [hugtot_gen.plan_from(v, tuple(float(x) for x in S[i]), float(Z5[i])) for i in range(n)]
        return np.array([r[0] for r in rows]), np.array([r[1] for r in rows], dtype=float)
    if target == "numpy":
        codes, f = hugtot_gen.plan_from_many(v, tuple(np.asarray(S).T), np.asarray(Z5))
        return codes, np.array([f[k] for k in hugtot_gen.FIELDS], dtype=float).T
    m = _c()
    cv = backends.CBackend._vehicle(tuple(float(x) for x in v))
    states = m.ffi.new("hugtot_state[]", n)
    for i in range(n):
        for name, x in zip(hugtot_gen.START_FIELDS, S[i]):
            setattr(states[i], name, float(x))
    if target == "c":
        out = m.ffi.new("hugtot_trajectory *")
        codes, rows = [], []
        for i in range(n):
            codes.append(m.lib.hugtot_plan_from(cv, states + i, float(Z5[i]), out))
            rows.append(backends.TRAJECTORY_STRUCT.unpack(m.ffi.buffer(out)))
        return np.array(codes), np.array(rows, dtype=float)
    buf = np.zeros(n, dtype=hugtot_gen.TRAJECTORY_DTYPE)
    codes = np.zeros(n, dtype=np.intc)
    z5 = np.ascontiguousarray(Z5, dtype=float)
    m.lib.hugtot_plan_from_many(cv, n, states, m.ffi.from_buffer("double[]", z5),
                                m.ffi.cast("hugtot_trajectory *", m.ffi.from_buffer(buf)),
                                m.ffi.from_buffer("int[]", codes))
    return codes, np.array([buf[k] for k in hugtot_gen.FIELDS], dtype=float).T


def log_uniform(rng: random.Random, lo: float, hi: float) -> float:
    return min(max(lo * (hi / lo) ** rng.random(), lo), hi)


def random_moves(n: int, seed: int, d_lo: float = RANGES["DISTANCE"][0]):
    """n vehicles and moves drawn log-uniformly over the whole tested range (both directions, any depth)."""
    rng = random.Random(seed)
    lo, hi = RANGES["RAMP"][:2]
    V, Z0, Z5 = [], [], []
    for _ in range(n):
        fm = log_uniform(rng, *RANGES["F_MAX"][:2])
        V.append((log_uniform(rng, *RANGES["A"][:2]), log_uniform(rng, *RANGES["B"][:2]), fm,
                  -log_uniform(rng, -RANGES["F_MIN"][1], -RANGES["F_MIN"][0]), fm / log_uniform(rng, lo, hi),
                  fm / log_uniform(rng, lo, hi)))
        D = log_uniform(rng, d_lo, RANGES["DISTANCE"][1])
        z0 = rng.uniform(RANGES["DEPTH"][0], RANGES["DEPTH"][1]) if rng.random() < 0.2 else rng.uniform(-100, 100)
        s = rng.choice((1, -1))
        if abs(z0 + s * D) > RANGES["DEPTH"][1]:
            s = -s
        if abs(z0 + s * D) > RANGES["DEPTH"][1]:
            z0 = 0.0
        Z0.append(z0)
        Z5.append(z0 + s * D)
    return np.array(V), np.array(Z0), np.array(Z5)


def ulps(a, b):
    """|a - b| in units of the spacing of doubles at the larger magnitude (0 where equal)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = np.spacing(np.maximum(np.abs(a), np.abs(b)))
    return np.where(a == b, 0.0, np.abs(a - b) / np.where(scale > 0, scale, math.ulp(0.0)))
