"""The two backends over the generated code: 'numpy' (hugtot_gen) and 'c' (generated C via cffi)."""
from __future__ import annotations

import numpy as np

import hugtot_gen
from hugtot_gen import _scalar, _vector

from .errors import ParameterError

BACKENDS = ("numpy", "c")
FIELDS = hugtot_gen.FIELDS
MESSAGES = hugtot_gen.MESSAGES


def _c():
    try:
        from . import _cbackend
    except ImportError as exc:  # pragma: no cover - the package build always compiles it
        raise ParameterError("backend", "'numpy' (the C extension of this install is missing: "
                                        f"reinstall hugtot with a C compiler; {exc})", "c") from None
    return _cbackend


def check_backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise ParameterError("backend", "one of " + ", ".join(repr(b) for b in BACKENDS), backend)
    if backend == "c":
        _c()
    return backend


class NumpyBackend:
    name = "numpy"

    @staticmethod
    def plan(v, z0, z5):
        return _scalar.plan(*v, z0, z5)

    @staticmethod
    def plan_paper(v, z0, z5):
        return _scalar.plan_paper(*v, z0, z5)

    @staticmethod
    def plan_many(v, z0, z5):
        return _vector.plan_many(*v, z0, z5)

    @staticmethod
    def sample(v, traj, t):
        return _vector.sample(*v, traj, t)


class CBackend:
    name = "c"

    @staticmethod
    def _vehicle(ffi, v):
        cv = ffi.new("hugtot_vehicle *")
        cv.a, cv.b, cv.f_max, cv.f_min, cv.c_up, cv.c_down = v
        return cv

    @staticmethod
    def _to_dict(p):
        return {k: getattr(p, k) for k in FIELDS}

    @classmethod
    def plan(cls, v, z0, z5):
        m = _c()
        out = m.ffi.new("hugtot_trajectory *")
        code = m.lib.hugtot_plan(cls._vehicle(m.ffi, v), z0, z5, out)
        return code, (cls._to_dict(out) if code == 0 else None)

    @classmethod
    def plan_paper(cls, v, z0, z5):
        m = _c()
        out = m.ffi.new("hugtot_trajectory *")
        extra = m.ffi.new("double[3]")
        code = m.lib.hugtot_plan_paper(cls._vehicle(m.ffi, v), z0, z5, out, extra, extra + 1, extra + 2)
        if code:
            return code, None
        d = cls._to_dict(out)
        d.update(t2=extra[0], z5_exact_dynamics=extra[1], t5_exact_dynamics=extra[2])
        return code, d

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


def get(backend: str):
    return CBackend if check_backend(backend) == "c" else NumpyBackend
