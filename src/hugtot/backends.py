"""The two backends over the generated code: 'numpy' (hugtot_gen, pure Python and NumPy) and 'c'
(generated/c/hugtot.c through cffi). Both are printed from the same flow program, so they run the
same algorithm; the layouts (field order, dtypes) come from hugtot_gen, declared once.
"""
from __future__ import annotations

import functools
import struct

import numpy as np

import hugtot_gen

from .errors import HugtotError, ParameterError

BACKENDS = ("numpy", "c")
FIELDS = hugtot_gen.FIELDS
MESSAGES = hugtot_gen.MESSAGES
E_OVERSHOOT = hugtot_gen.E_OVERSHOOT
#: the bytes of one hugtot_trajectory (two ints, then doubles: no padding on the ABIs cffi builds for;
#: checked against the compiled struct's size when the extension loads)
def _struct(dtype) -> struct.Struct:
    return struct.Struct("=" + "".join("i" if c[1].endswith("i4") else "d" for c in dtype.descr))


_TRAJ = _struct(hugtot_gen.TRAJECTORY_DTYPE)
_STATE = _struct(hugtot_gen.STATE_DTYPE)
_NSTATE = len(hugtot_gen.STATE_FIELDS)

TRAJECTORY_STRUCT = _TRAJ
_CMOD = None


def _c():
    global _CMOD
    if _CMOD is None:
        try:
            from . import _cbackend
        except ImportError as exc:  # pragma: no cover - the package build always compiles it
            raise ParameterError("backend", "'numpy' (the C extension of this install is missing: "
                                            f"reinstall hugtot with a C compiler; {exc})", "c") from None
        ffi = _cbackend.ffi
        try:
            built = ffi.string(_cbackend.lib.hugtot_build_id()).decode()
        except AttributeError:  # built before the build id existed
            built = "unknown"
        if built != hugtot_gen.BUILD_ID:
            raise ParameterError("backend", f"'numpy' (the C extension was built from other sources, {built}, than "
                                            f"generated/ holds, {hugtot_gen.BUILD_ID}: reinstall hugtot, e.g. "
                                            "`pip install -e .` after `make derive`)", "c")
        for name, dtype in (("hugtot_trajectory", hugtot_gen.TRAJECTORY_DTYPE),
                            ("hugtot_vehicle", hugtot_gen.VEHICLE_DTYPE), ("hugtot_state", hugtot_gen.STATE_DTYPE)):
            if ffi.sizeof(name) != dtype.itemsize:  # pragma: no cover - fixed by the header
                raise ParameterError("backend", f"'numpy' (the C extension's {name} layout is unexpected)", "c")
        _CMOD = _cbackend
    return _CMOD


def check_backend(backend: str) -> str:
    if backend == "numpy":
        return backend
    if backend != "c":
        raise ParameterError("backend", "one of " + ", ".join(repr(b) for b in BACKENDS), backend)
    _CMOD or _c()
    return backend


def _checked_states(codes, out):
    """The five state arrays of a sampler, which must not have failed (inputs are checked before)."""
    bad = np.asarray(codes) != 0
    if bad.any():
        code = int(np.asarray(codes)[bad].flat[0])
        raise HugtotError(MESSAGES.get(code, f"error {code}"))
    return out


class NumpyBackend:
    name = "numpy"

    @staticmethod
    def plan(v, z0, z5):
        code, values = hugtot_gen.plan(v, z0, z5)
        return code, values, None

    @staticmethod
    def plan_paper(v, z0, z5):
        code, values, extra = hugtot_gen.plan_paper(v, z0, z5)
        return code, values, dict(zip(hugtot_gen.PAPER_EXTRAS, extra))

    @staticmethod
    def plan_from(v, state, z5):
        code, values = hugtot_gen.plan_from(v, state, z5)
        if code == E_OVERSHOOT:
            return code, values, {"min_stop": abs(values[FIELDS.index("z4")] - state[0])}
        return code, values, None

    @staticmethod
    def plan_many(v, z0, z5):
        return hugtot_gen.plan_many(v, z0, z5)

    @staticmethod
    def plan_each(params, z0, z5):
        return hugtot_gen.plan_many(params, z0, z5)

    @staticmethod
    def sample(v, traj, t):
        return _checked_states(*hugtot_gen.sample_many(v, traj.fields(), t))

    @staticmethod
    def sample_from(v, traj, state, t):
        return _checked_states(*hugtot_gen.sample_from_many(v, state, traj.fields(), t))

    @staticmethod
    def sample_paper(v, z0, z5, t):
        return _checked_states(*hugtot_gen.sample_paper_many(v, z0, z5, t))


class CBackend:
    name = "c"

    @staticmethod
    @functools.lru_cache(maxsize=64)
    def _vehicle(v):
        """The C struct of a vehicle tuple (cached: a planner in a loop reuses its vehicle)."""
        cv = _CMOD.ffi.new("hugtot_vehicle *")
        for name, x in zip(hugtot_gen.VEHICLE_C_FIELDS, v):
            setattr(cv, name, x)
        return cv

    @staticmethod
    def _state(ffi, state):
        st = ffi.new("hugtot_state *")
        for name, x in zip(hugtot_gen.START_FIELDS, state):
            setattr(st, name, x)
        return st

    @staticmethod
    def _sample_each(call, t):
        """call(t_i, out) over the times t: the state arrays and the codes of each sample."""
        m = _CMOD or _c()
        st = m.ffi.new("hugtot_state *")
        flat = np.ravel(np.asarray(t, dtype=float))
        out = np.empty((_NSTATE, flat.size))
        codes = np.zeros(flat.size, dtype=int)
        for i, x in enumerate(flat):
            codes[i] = call(x, st)
            out[:, i] = _STATE.unpack(m.ffi.buffer(st))
        return _checked_states(codes, tuple(out))

    @classmethod
    def plan(cls, v, z0, z5):
        m = _CMOD or _c()
        out = m.ffi.new("hugtot_trajectory *")
        code = m.lib.hugtot_plan(cls._vehicle(v), z0, z5, out)
        return code, _TRAJ.unpack(m.ffi.buffer(out)), None

    @classmethod
    def plan_from(cls, v, state, z5):
        m = _CMOD or _c()
        out = m.ffi.new("hugtot_trajectory *")
        code = m.lib.hugtot_plan_from(cls._vehicle(v), cls._state(m.ffi, state), z5, out)
        if code == E_OVERSHOOT:
            return code, None, {"min_stop": abs(out.z4 - state[0])}
        return code, _TRAJ.unpack(m.ffi.buffer(out)), None

    @classmethod
    def plan_paper(cls, v, z0, z5):
        m = _CMOD or _c()
        out = m.ffi.new("hugtot_trajectory *")
        extra = m.ffi.new("double[3]")
        code = m.lib.hugtot_plan_paper(cls._vehicle(v), z0, z5, out, extra, extra + 1, extra + 2)
        return code, _TRAJ.unpack(m.ffi.buffer(out)), dict(zip(hugtot_gen.PAPER_EXTRAS, extra))

    @staticmethod
    def _many(call, n, shape):
        m = _CMOD or _c()
        ffi = m.ffi
        buf = np.zeros(n, dtype=hugtot_gen.TRAJECTORY_DTYPE)
        codes = np.zeros(n, dtype=np.intc)
        call(ffi, ffi.cast("hugtot_trajectory *", ffi.from_buffer(buf)), ffi.from_buffer("int[]", codes))
        # the fields as views of the structs the C wrote (a copy of each would cost more than the plans)
        return codes.reshape(shape), {k: buf[k].reshape(shape) for k in FIELDS}

    @classmethod
    def plan_many(cls, v, z0, z5):
        z0, z5 = (np.ascontiguousarray(x, dtype=float) for x in np.broadcast_arrays(z0, z5))
        shape = z0.shape
        z0, z5 = z0.ravel().copy(), z5.ravel().copy()
        cv = cls._vehicle(v)
        return cls._many(lambda ffi, out, codes: _CMOD.lib.hugtot_plan_many(
            cv, z0.size, ffi.from_buffer("double[]", z0), ffi.from_buffer("double[]", z5), out, codes), z0.size, shape)

    @classmethod
    def plan_each(cls, params, z0, z5):
        """One plan per element, vehicle parameters as arrays (a, b, f_max, f_min, c_up, c_down broadcast)."""
        arrays = np.broadcast_arrays(*[np.asarray(p, dtype=float) for p in params], z0, z5)
        shape = arrays[0].shape
        flat = [np.ascontiguousarray(a_.ravel()) for a_ in arrays]
        veh = np.zeros(flat[0].size, dtype=hugtot_gen.VEHICLE_DTYPE)
        nv = len(hugtot_gen.VEHICLE_FIELDS)
        for k, col in zip(hugtot_gen.VEHICLE_FIELDS, flat[:nv]):
            veh[k] = col
        return cls._many(lambda ffi, out, codes: _CMOD.lib.hugtot_plan_each(
            veh.size, ffi.cast("hugtot_vehicle *", ffi.from_buffer(veh)), ffi.from_buffer("double[]", flat[nv]),
            ffi.from_buffer("double[]", flat[nv + 1]), out, codes), veh.size, shape)

    @classmethod
    def sample(cls, v, traj, t):
        m = _CMOD or _c()
        ffi = m.ffi
        flat = np.ascontiguousarray(np.ravel(t), dtype=float)
        outs = [np.empty(flat.size) for _ in range(_NSTATE)]
        code = m.lib.hugtot_sample_many(cls._vehicle(v), traj.c_struct(), flat.size,
                                        ffi.from_buffer("double[]", flat), *(ffi.from_buffer("double[]", o) for o in outs))
        return _checked_states(code, outs)

    @classmethod
    def sample_from(cls, v, traj, state, t):
        m = _CMOD or _c()
        p, start, cv = traj.c_struct(), cls._state(m.ffi, state), cls._vehicle(v)
        return cls._sample_each(lambda x, st: m.lib.hugtot_sample_from(cv, start, p, x, st), t)

    @classmethod
    def sample_paper(cls, v, z0, z5, t):
        m = _CMOD or _c()
        cv = cls._vehicle(v)
        return cls._sample_each(lambda x, st: m.lib.hugtot_sample_paper(cv, z0, z5, x, st), t)


def c_vehicle(vehicle):
    """The hugtot_vehicle of a Vehicle, built once and kept on it."""
    cv = vehicle._c_struct
    if cv is None:
        _CMOD or _c()
        cv = CBackend._vehicle(vehicle.astuple())
        object.__setattr__(vehicle, "_c_struct", cv)
    return cv


def c_trajectory(values):
    """A hugtot_trajectory holding the fields values (C order)."""
    m = _CMOD or _c()
    p = m.ffi.new("hugtot_trajectory *")
    m.ffi.buffer(p)[:] = _TRAJ.pack(*values)
    return p


def c_bytes(p):
    return _CMOD.ffi.buffer(p)


_BY_NAME = {"numpy": NumpyBackend, "c": CBackend}


def get(backend: str):
    be = _BY_NAME.get(backend) if isinstance(backend, str) else None
    if be is None or (be is CBackend and _CMOD is None):
        check_backend(backend)  # raises with the valid choices, or loads the C extension once
    return be
