"""The two backends over the generated code: 'numpy' (hugtot_gen) and 'c' (generated C via cffi)."""
from __future__ import annotations

import functools
import struct

import numpy as np

import hugtot_gen
from hugtot_gen import _scalar, _vector

from .errors import ParameterError

BACKENDS = ("numpy", "c")
FIELDS = hugtot_gen.FIELDS
MESSAGES = hugtot_gen.MESSAGES


_CMOD = None


def _c():
    global _CMOD
    if _CMOD is None:
        try:
            from . import _cbackend
        except ImportError as exc:  # pragma: no cover - the package build always compiles it
            raise ParameterError("backend", "'numpy' (the C extension of this install is missing: "
                                            f"reinstall hugtot with a C compiler; {exc})", "c") from None
        if _cbackend.ffi.sizeof("hugtot_trajectory") != _TRAJ.size:  # pragma: no cover - fixed by the header
            raise ParameterError("backend", "'numpy' (the C extension's trajectory layout is unexpected)", "c")
        _CMOD = _cbackend
    return _CMOD


def check_backend(backend: str) -> str:
    if backend == "numpy":
        return backend
    if backend != "c":
        raise ParameterError("backend", "one of " + ", ".join(repr(b) for b in BACKENDS), backend)
    _CMOD or _c()
    return backend


class NumpyBackend:
    name = "numpy"

    @staticmethod
    def plan(v, z0, z5):
        code, d = _scalar.plan(*v, z0, z5)
        return code, (tuple(d[k] for k in FIELDS) if code == 0 else None), None

    @staticmethod
    def plan_paper(v, z0, z5):
        code, d = _scalar.plan_paper(*v, z0, z5)
        if code:
            return code, None, None
        return code, tuple(d[k] for k in FIELDS), {k: d[k] for k in ("t2", "z5_exact_dynamics", "t5_exact_dynamics")}

    @staticmethod
    def plan_from(v, state, z5):
        code, d = _scalar.plan_from(*v, *state, z5)
        if code:
            return code, None, d
        return code, tuple(d[k] for k in FIELDS), None

    @staticmethod
    def sample_from(v, traj, state, t):
        rows = [_scalar.sample_from(*v, traj, state[1], state[2], float(x)) for x in np.ravel(t)]
        return tuple(np.array(c, dtype=float).reshape(np.shape(t)) for c in zip(*rows)) if rows else \
            tuple(np.zeros(np.shape(t)) for _ in range(5))

    @staticmethod
    def plan_many(v, z0, z5):
        return _vector.plan_many(*v, z0, z5)

    @staticmethod
    def sample(v, traj, t):
        return _vector.sample(*v, traj, t)


_TRAJ = struct.Struct("=ii13d")  # the layout of hugtot_trajectory (checked against ffi.sizeof below)


class CBackend:
    name = "c"

    @staticmethod
    @functools.lru_cache(maxsize=64)
    def _vehicle(ffi, v):
        """The C struct of a vehicle tuple (cached: a planner in a loop reuses its vehicle)."""
        cv = ffi.new("hugtot_vehicle *")
        cv.a, cv.b, cv.f_max, cv.f_min, cv.c_up, cv.c_down = v
        return cv

    @classmethod
    def plan(cls, v, z0, z5):
        m = _CMOD or _c()
        ffi = m.ffi
        out = ffi.new("hugtot_trajectory *")
        code = m.lib.hugtot_plan(cls._vehicle(ffi, v), z0, z5, out)
        return code, (_TRAJ.unpack(ffi.buffer(out)) if code == 0 else None), None

    @classmethod
    def plan_from(cls, v, state, z5):
        m = _c()
        ffi = m.ffi
        now = ffi.new("hugtot_state *")
        now.z, now.w, now.f_buoyancy = state
        out = ffi.new("hugtot_trajectory *")
        code = m.lib.hugtot_plan_from(cls._vehicle(ffi, v), now, z5, out)
        if code:
            return code, None, ({"min_stop": abs(out.z4 - state[0])} if code == _scalar.E_OVERSHOOT else None)
        return code, _TRAJ.unpack(ffi.buffer(out)), None

    @classmethod
    def sample_from(cls, v, traj, state, t):
        m = _c()
        ffi = m.ffi
        p = ffi.new("hugtot_trajectory *")
        for k in FIELDS:
            setattr(p, k, traj[k])
        start = ffi.new("hugtot_state *")
        start.z, start.w, start.f_buoyancy = state
        st = ffi.new("hugtot_state *")
        cv = cls._vehicle(ffi, v)
        flat = np.ravel(np.asarray(t, dtype=float))
        out = np.empty((5, flat.size))
        for i, x in enumerate(flat):
            m.lib.hugtot_sample_from(cv, start, p, x, st)
            out[:, i] = (st.z, st.w, st.w_dot, st.f_buoyancy, st.f_thrust)
        return tuple(o.reshape(np.shape(t)) for o in out)

    @classmethod
    def plan_paper(cls, v, z0, z5):
        m = _c()
        out = m.ffi.new("hugtot_trajectory *")
        extra = m.ffi.new("double[3]")
        code = m.lib.hugtot_plan_paper(cls._vehicle(m.ffi, v), z0, z5, out, extra, extra + 1, extra + 2)
        if code:
            return code, None, None
        return code, _TRAJ.unpack(m.ffi.buffer(out)), {"t2": extra[0], "z5_exact_dynamics": extra[1],
                                                        "t5_exact_dynamics": extra[2]}

    @classmethod
    def plan_many(cls, v, z0, z5):
        m = _c()
        z0, z5 = (np.ascontiguousarray(x, dtype=float) for x in np.broadcast_arrays(z0, z5))
        shape = z0.shape
        z0, z5 = z0.ravel().copy(), z5.ravel().copy()
        n = z0.size
        buf = np.zeros(n, dtype=np.dtype([("regime", "i4"), ("direction", "i4")] +
                                         [(k, "f8") for k in FIELDS[2:]]))
        codes = np.zeros(n, dtype=np.intc)
        ffi = m.ffi
        m.lib.hugtot_plan_many(cls._vehicle(ffi, v), n, ffi.from_buffer("double[]", z0), ffi.from_buffer("double[]", z5),
                               ffi.cast("hugtot_trajectory *", ffi.from_buffer(buf)), ffi.from_buffer("int[]", codes))
        return codes.reshape(shape), {k: buf[k].reshape(shape).copy() for k in FIELDS}

    @classmethod
    def plan_each(cls, params, z0, z5):
        """One plan per element, vehicle parameters as arrays (a, b, f_max, f_min, c_up, c_down broadcast)."""
        m = _c()
        ffi = m.ffi
        arrays = np.broadcast_arrays(*[np.asarray(p, dtype=float) for p in params], z0, z5)
        shape = arrays[0].shape
        flat = [np.ascontiguousarray(a_.ravel()) for a_ in arrays]
        n = flat[0].size
        veh = np.zeros(n, dtype=np.dtype([(k, "f8") for k in ("a", "b", "f_max", "f_min", "c_up", "c_down")]))
        for k, col in zip(veh.dtype.names, flat[:6]):
            veh[k] = col
        buf = np.zeros(n, dtype=np.dtype([("regime", "i4"), ("direction", "i4")] + [(k, "f8") for k in FIELDS[2:]]))
        codes = np.zeros(n, dtype=np.intc)
        m.lib.hugtot_plan_each(n, ffi.cast("hugtot_vehicle *", ffi.from_buffer(veh)), ffi.from_buffer("double[]", flat[6]),
                               ffi.from_buffer("double[]", flat[7]), ffi.cast("hugtot_trajectory *", ffi.from_buffer(buf)),
                               ffi.from_buffer("int[]", codes))
        return codes.reshape(shape), {k: buf[k].reshape(shape).copy() for k in FIELDS}

    @classmethod
    def sample(cls, v, traj, t):
        m = _c()
        ffi = m.ffi
        t = np.ascontiguousarray(t, dtype=float)
        flat = t.ravel()
        p = ffi.new("hugtot_trajectory *")
        for k in FIELDS:
            setattr(p, k, traj[k])
        outs = [np.empty(flat.size) for _ in range(5)]
        m.lib.hugtot_sample_many(cls._vehicle(ffi, v), p, flat.size, ffi.from_buffer("double[]", flat),
                                 *(ffi.from_buffer("double[]", o) for o in outs))
        return tuple(o.reshape(t.shape) for o in outs)


_BY_NAME = {"numpy": NumpyBackend, "c": CBackend}


def get(backend: str):
    be = _BY_NAME.get(backend) if isinstance(backend, str) else None
    if be is None or (be is CBackend and _CMOD is None):
        check_backend(backend)  # raises with the valid choices, or loads the C extension once
    return be
