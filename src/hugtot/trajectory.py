"""Trajectory: the fields of hugtot_trajectory (declared once in derivations/layouts.py), with a sampler.

A Trajectory is an immutable tuple: the planner's output fields in their C order, then what the
runtime adds (the vehicle, the method and backend, and the extras of the paper's recipe and of a
replan). Building one costs a tuple, which is what lets plan() run inside a control loop.
"""
from __future__ import annotations

import collections
from typing import NamedTuple

import numpy as np

import hugtot_gen

from . import backends
from .errors import ParameterError

REGIMES = {int(r): r.name.lower() for r in hugtot_gen.Regime if r >= 0}
REGIME_CODES = {name: code for code, name in REGIMES.items()}
#: the planner's fields, as printed by --json and as_dict()
JSON_KEYS = hugtot_gen.FIELDS
_EXTRA = ("vehicle", "method", "backend", "t2", "z5_exact_dynamics", "t5_exact_dynamics", "start")
_NAMES = tuple(REGIMES.get(i, "invalid") for i in range(max(REGIMES) + 1))


class Sample(NamedTuple):
    z: np.ndarray  # depth, m (positive down)
    w: np.ndarray  # heave velocity, m/s
    w_dot: np.ndarray  # heave acceleration, m/s^2
    f_buoyancy: np.ndarray  # net buoyancy force, N
    f_thrust: np.ndarray  # thruster force, N


_Base = collections.namedtuple("_Base", hugtot_gen.FIELDS + _EXTRA, defaults=(None,) * 7)


class Trajectory(_Base):
    """A planned move (t0 = 0). Times in s, depths in m (down positive), velocities in m/s, forces in N.

    Fields: regime ('none', 'hold', 'peak'), direction (+1 descent, -1 ascent, 0), z0, z5, t1, t3, t4, t5,
    z1, z3, z4, w1, w3, w4, peak_force; then vehicle, method ('exact' or 'paper'), backend ('numpy' or
    'c'); t2, z5_exact_dynamics and t5_exact_dynamics for the paper's recipe (its end of segment 2, and
    where and when its switching stops the vehicle under the exact dynamics); start, the state
    (z m, w m/s, f_b N) a replanned trajectory starts from.
    """

    __slots__ = ()

    @classmethod
    def from_values(cls, vehicle, method, backend, values, extra=None) -> "Trajectory":
        """Build from the generated planner's output: values in hugtot_trajectory order (regime an int)."""
        d = extra or {}
        return tuple.__new__(cls, (_NAMES[values[0]], *values[1:], vehicle, method, backend, d.get("t2"),
                                   d.get("z5_exact_dynamics"), d.get("t5_exact_dynamics"), d.get("start")))

    def replace(self, **changes) -> "Trajectory":
        """A copy with some fields changed (e.g. other switching times for an experiment)."""
        return self._replace(**changes)

    @property
    def duration(self) -> float:
        """Arrival time t5, s."""
        return self.t5

    def as_dict(self) -> dict:
        d = {k: getattr(self, k) for k in JSON_KEYS}
        if self.method == "paper":
            d["t2"] = self.t2
            d["z5_exact_dynamics"] = self.z5_exact_dynamics
        return d

    def fields(self) -> tuple:
        """The hugtot_trajectory fields in their C order, regime as its code (what the backends take)."""
        return (REGIME_CODES[self.regime], *self[1:len(JSON_KEYS)])

    def sample(self, t) -> Sample:
        """State at time(s) t, s: scalar or array. At rest at z0 before 0 and at z5 after t5.

        For method='paper' this is the paper's own desired trajectory (its approximate segment
        formulas), which is what its controller tracks; it is not a solution of the dynamics.
        """
        arr = np.asarray(t, dtype=float)
        if not np.isfinite(arr).all():
            raise ParameterError("t", "finite sample times, s", t)
        be = backends.get(self.backend)
        v = self.vehicle.astuple()
        if self.method == "paper":
            out = be.sample_paper(v, self.z0, self.z5, arr)
        elif self.start is not None:
            out = be.sample_from(v, self.fields(), self.start, arr)
        else:
            out = be.sample(v, self.fields(), arr)
        return Sample(*(np.asarray(o).reshape(arr.shape) for o in out))
