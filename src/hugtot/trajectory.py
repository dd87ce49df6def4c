"""Trajectory: the fields of the C hugtot_trajectory, with a sampler."""
from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from . import backends
from .vehicle import Vehicle

REGIMES = {0: "none", 1: "hold", 2: "peak"}
_EXTRA = ("t2", "z5_exact_dynamics", "t5_exact_dynamics", "start")
_KEYS = ("regime", "direction", "z0", "z5", "t1", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4",
                      "peak_force", "vehicle", "method", "backend") + _EXTRA
JSON_KEYS = ("regime", "direction", "z0", "z5", "t1", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4",
             "peak_force")


class Sample(NamedTuple):
    z: np.ndarray  # depth, m (positive down)
    w: np.ndarray  # heave velocity, m/s
    w_dot: np.ndarray  # heave acceleration, m/s^2
    f_buoyancy: np.ndarray  # net buoyancy force, N
    f_thrust: np.ndarray  # thruster force, N


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """A planned move (t0 = 0). Times in s, depths in m (down positive), velocities in m/s, forces in N."""

    vehicle: Vehicle
    method: str
    backend: str
    regime: str
    direction: int
    z0: float
    z5: float
    t1: float
    t3: float
    t4: float
    t5: float
    z1: float
    z3: float
    z4: float
    w1: float
    w3: float
    w4: float
    peak_force: float
    t2: float | None = None  # paper method only: end of its segment 2 (eq. 49)
    z5_exact_dynamics: float | None = None  # paper method only: where its plan stops under the exact dynamics
    t5_exact_dynamics: float | None = None  # paper method only: when it stops there
    start: tuple | None = None  # replanned plans only: the state (z m, w m/s, f_b N) the plan starts from

    @classmethod
    def from_values(cls, vehicle, method, backend, values, extra=None) -> "Trajectory":
        """Build from the generated planner's output: values in hugtot_trajectory order, extra for the paper."""
        d = dict(zip(_KEYS, (*values, vehicle, method, backend, None, None, None, None)))
        d["regime"] = REGIMES[d["regime"]]
        if extra:
            d.update(extra)
        obj = object.__new__(cls)
        object.__setattr__(obj, "__dict__", d)  # frozen: bypass __setattr__, as dataclasses' own __init__ does
        return obj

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

    def _gen_fields(self) -> dict:
        d = {k: getattr(self, k) for k in JSON_KEYS}
        d["regime"] = {v: k for k, v in REGIMES.items()}[self.regime]
        return d

    def sample(self, t) -> Sample:
        """State at time(s) t, s: scalar or array. At rest at z0 before 0 and at z5 after t5.

        For method='paper' this is the paper's own desired trajectory (its approximate segment
        formulas, NumPy only), which is what its controller tracks; it is not a solution of the dynamics.
        """
        arr = np.asarray(t, dtype=float)
        flat = np.atleast_1d(arr)
        if self.method == "paper":
            from hugtot_gen import _vector

            out = _vector.sample_paper(*self.vehicle.astuple(), self.z0, self.z5, flat)
        elif self.start is not None:
            out = backends.get(self.backend).sample_from(self.vehicle.astuple(), self._gen_fields(), self.start, flat)
        else:
            out = backends.get(self.backend).sample(self.vehicle.astuple(), self._gen_fields(), flat)
        return Sample(*(o.reshape(arr.shape) for o in out))
