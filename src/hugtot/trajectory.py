"""Trajectory: the fields of hugtot_trajectory (declared once in derivations/layouts.py), with a sampler.

A Trajectory keeps the planner's output as the tuple the generated code returns (fields in their C
order) and what the runtime adds (the vehicle, the method and backend, the extras of the paper's
recipe and of a replan) as a second tuple; the fields are read-only properties. Building one costs
two references, which is what lets plan() run inside a control loop.
"""
from __future__ import annotations

import operator
from typing import NamedTuple

import numpy as np

import hugtot_gen

from . import backends
from .errors import ParameterError

REGIMES = {int(r): r.name.lower() for r in hugtot_gen.Regime if r >= 0}
REGIME_CODES = {name: code for code, name in REGIMES.items()}
#: the planner's fields, as printed by --json and as_dict()
JSON_KEYS = hugtot_gen.FIELDS
#: what the runtime keeps beside the planner's fields: the inputs, the paper recipe's extras, a replan's start
_META = ("vehicle", "method", "backend", *hugtot_gen.PAPER_EXTRAS, "start")
_EXTRAS = _META[3:]
_NAMES = tuple(REGIMES[i] for i in range(len(REGIMES)))


#: The sampled state: the fields of hugtot_state (derivations/layouts.py), each an array over the times
Sample = NamedTuple("Sample", [(name, np.ndarray) for name in hugtot_gen.STATE_FIELDS])
Sample.__doc__ = "The state of a plan at the sample times: " + "; ".join(
    f"{n}, {d} ({u})" for n, d, u in zip(hugtot_gen.STATE_FIELDS, hugtot_gen.STATE_DOCS, hugtot_gen.STATE_UNITS))
for _name, _doc, _unit in zip(hugtot_gen.STATE_FIELDS, hugtot_gen.STATE_DOCS, hugtot_gen.STATE_UNITS):
    getattr(Sample, _name).__doc__ = f"{_doc}, {_unit}"


class Trajectory:
    """A planned move (t0 = 0). Times in s, depths in m (down positive), velocities in m/s, forces in N.

    Fields: regime ('none', 'hold', 'peak'), direction (+1 descent, -1 ascent, 0), z0, z5, t1, t3, t4, t5,
    z1, z3, z4, w1, w3, w4, peak_force; vehicle, method ('exact' or 'paper'), backend ('numpy' or 'c');
    t2, z5_exact_dynamics and t5_exact_dynamics for the paper's recipe (its end of segment 2, and where
    and when its switching stops the vehicle under the exact dynamics); start, the state (z m, w m/s,
    f_b N) a replanned trajectory starts from. Immutable: replace() makes a changed copy.
    """

    __slots__ = ("_values", "_meta")

    def __init__(self, vehicle, method, backend, **fields):
        """Every planner field by name (regime as its name), and optionally the extras of _META."""
        missing = [k for k in JSON_KEYS if k not in fields]
        unknown = sorted(set(fields) - set(JSON_KEYS) - set(_EXTRAS))
        if missing or unknown:
            raise ParameterError((missing + unknown)[0], "a field of Trajectory: " + ", ".join(JSON_KEYS + _META))
        self._values = tuple(REGIME_CODES[fields[k]] if k == "regime" else fields[k] for k in JSON_KEYS)
        self._meta = (vehicle, method, backend, *(fields.get(k) for k in _EXTRAS))

    @classmethod
    def from_values(cls, vehicle, method, backend, values, extra=None) -> "Trajectory":
        """Build from the generated planner's output: values in hugtot_trajectory order (regime its code)."""
        obj = object.__new__(cls)
        obj._values = tuple(values)
        d = extra or {}
        obj._meta = (vehicle, method, backend, *(d.get(k) for k in _EXTRAS))
        return obj

    @property
    def regime(self) -> str:
        return _NAMES[self._values[0]]

    def fields(self) -> tuple:
        """The hugtot_trajectory fields in their C order, regime as its code (what the backends take)."""
        return self._values

    def c_struct(self):
        """The hugtot_trajectory of this plan for the C backend (packed from the fields)."""
        return backends.c_trajectory(self._values)

    def as_dict(self) -> dict:
        d = {k: getattr(self, k) for k in JSON_KEYS}
        if self.method == "paper":
            d.update({k: getattr(self, k) for k in hugtot_gen.PAPER_EXTRAS})
        return d

    def _asdict(self) -> dict:
        return {**{k: getattr(self, k) for k in JSON_KEYS}, **dict(zip(_META, self._meta))}

    def replace(self, **changes) -> "Trajectory":
        """A copy with some fields changed (e.g. other switching times for an experiment)."""
        unknown = set(changes) - set(JSON_KEYS) - set(_META)
        if unknown:
            raise ParameterError(sorted(unknown)[0], "a field of Trajectory: " + ", ".join(JSON_KEYS + _META))
        d = {**self._asdict(), **changes}
        return Trajectory(d.pop("vehicle"), d.pop("method"), d.pop("backend"), **d)

    @property
    def duration(self) -> float:
        """Arrival time t5, s."""
        return self.t5

    def __eq__(self, other):
        return isinstance(other, Trajectory) and self.fields() == other.fields() and self._meta == other._meta

    def __hash__(self):
        return hash((self.fields(), self._meta[:3]))

    def __repr__(self):
        return "Trajectory(" + ", ".join(f"{k}={v!r}" for k, v in self._asdict().items()) + ")"

    def __reduce__(self):
        return _rebuild, (self._asdict(),)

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
            out = be.sample_from(v, self, self.start, arr)
        else:
            out = be.sample(v, self, arr)
        return Sample(*(np.asarray(o).reshape(arr.shape) for o in out))


class CTrajectory(Trajectory):
    """A Trajectory planned by the C backend, kept in the hugtot_trajectory the C wrote (no copy: plan()
    in a control loop costs the C planner and one cffi call); the same API as Trajectory."""

    __slots__ = ()

    @property
    def regime(self) -> str:
        return _NAMES[self._values.regime]

    def fields(self) -> tuple:
        return backends.TRAJECTORY_STRUCT.unpack(backends.c_bytes(self._values))

    def c_struct(self):
        return self._values

    # equality and hashing are Trajectory's: by fields() and the runtime's additions
    __eq__ = Trajectory.__eq__
    __hash__ = Trajectory.__hash__


def _rebuild(fields: dict) -> Trajectory:
    d = dict(fields)
    return Trajectory(d.pop("vehicle"), d.pop("method"), d.pop("backend"), **d)


for _i, _name in enumerate(JSON_KEYS):
    if _name != "regime":
        setattr(Trajectory, _name, property(lambda self, _i=_i: self._values[_i], doc=f"the planner's {_name}"))
        setattr(CTrajectory, _name, property(operator.attrgetter(f"_values.{_name}"), doc=f"the planner's {_name}"))
for _i, _name in enumerate(_META):
    setattr(Trajectory, _name, property(lambda self, _i=_i: self._meta[_i]))
del _i, _name
