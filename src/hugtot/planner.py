"""plan() and plan_many(): thin validation over the generated planner."""
from __future__ import annotations

import numpy as np

import hugtot_gen

from . import backends
from .errors import ParameterError, PlanningError
from .trajectory import REGIMES, CTrajectory, Trajectory
from .vehicle import PARAMETERS, TESTED_RANGE, Vehicle, check_number, check_range

METHODS = ("exact", "paper")
#: error codes that name an input: the input's name in this API and what it must be
_INPUT_ERRORS = {hugtot_gen.E_Z0: "z_from", hugtot_gen.E_Z5: "z_to", hugtot_gen.E_DISTANCE: "z_to"}


_new = object.__new__
_FLOATS = frozenset((float, np.float64))  # what the generated planners take as they are (no bool, no str)
# the C fast path's callables, bound when the extension is first used (module globals: the cheapest lookup)
_c_new = _c_traj_type = _c_plan = None


def _bind_c():
    global _c_new, _c_traj_type, _c_plan
    backends.check_backend("c")
    m = backends._CMOD
    _c_new, _c_traj_type, _c_plan = m.ffi.new, m.ffi.typeof("hugtot_trajectory *"), m.lib.hugtot_plan


def _check_vehicle(vehicle) -> Vehicle:
    if not isinstance(vehicle, Vehicle):
        raise ParameterError("vehicle", "a hugtot.Vehicle", vehicle)
    return vehicle


def _raise(code: int, values=None):
    """The exception of a planner's error code: a ParameterError for an input, else a PlanningError."""
    msg = backends.MESSAGES.get(code, f"error {code}")
    if code in _INPUT_ERRORS:
        raise ParameterError(_INPUT_ERRORS[code], msg.split(" must be ", 1)[-1])
    raise PlanningError(code, msg)


def _depth(name: str, value) -> float:
    return check_range(name, check_number(name, value, 0, "m"), *TESTED_RANGE["depth"], "m")


def plan(vehicle: Vehicle, z_from, z_to: float, method: str = "exact", backend: str = "numpy") -> Trajectory:
    """Time-optimal plan from rest at depth z_from to rest at depth z_to (m, positive down).

    z_from may also be a moving state (z, w, f_b): depth (m), heave velocity (m/s) and current net
    buoyancy force (N), to replan from where the vehicle is (times count from that state). Raises
    PlanningError with the minimum stopping distance when z_to cannot be reached without overshoot.
    method: 'exact' (this toolkit's closed form) or 'paper' (the paper's recipe, eqs. 40-69).
    backend: 'numpy' (generated Python) or 'c' (generated C).
    """
    if (z_from.__class__ in _FLOATS and z_to.__class__ in _FLOATS and vehicle.__class__ is Vehicle
            and method == "exact"):
        # the control-loop path: floats in; the generated planner checks the range and the result
        if backend == "c":
            if _c_plan is None:
                _bind_c()
            out = _c_new(_c_traj_type)
            code = _c_plan(vehicle._c_struct or backends.c_vehicle(vehicle), z_from, z_to, out)
            if code:
                _raise(code)
            traj = _new(CTrajectory)
            traj._values = out
            traj._meta = (vehicle, method, backend, None, None, None, None)
            return traj
        if backend == "numpy":
            code, values = hugtot_gen.plan(vehicle._tuple, z_from, z_to)
            if code:
                _raise(code)
            traj = _new(Trajectory)
            traj._values = values
            traj._meta = (vehicle, method, backend, None, None, None, None)
            return traj
    v = _check_vehicle(vehicle)
    if isinstance(z_from, (tuple, list)):
        return _plan_from(v, z_from, z_to, method, backend)
    z0, z5 = _depth("z_from", z_from), _depth("z_to", z_to)
    be = backends.get(backend)
    if method == "exact":
        fn = be.plan
    elif method == "paper":
        fn = be.plan_paper
    else:
        raise ParameterError("method", "one of 'exact', 'paper'", method)
    code, values, extra = fn(v.astuple(), z0, z5)
    if code:
        _raise(code)
    return Trajectory.from_values(v, method, backend, values, extra)


def _plan_from(v: Vehicle, state, z_to, method, backend) -> Trajectory:
    if len(state) != 3:
        raise ParameterError("state", "(z in m, w in m/s, f_b in N)", state)
    st = (_depth("state.z", state[0]), check_number("state.w", state[1], 0, "m/s"),
          check_number("state.f_b", state[2], 0, "N"))
    z5 = _depth("z_to", z_to)
    if method != "exact":
        raise ParameterError("method", "'exact' when planning from a moving state", method)
    be = backends.get(backend)
    code, values, extra = be.plan_from(v.astuple(), st, z5)
    if code == hugtot_gen.E_STATE:
        vmax = hugtot_gen._scalar.speed_limit(*v.astuple())  # the planner's own limit, m/s
        raise ParameterError("state", f"moving toward z_to or at rest, |w| <= {vmax:.6g} m/s, and "
                                      f"0 <= |f_b| <= f_max = {v.f_max:g} N pushing toward z_to", state)
    if code:
        msg = backends.MESSAGES.get(code, f"error {code}")
        if extra and "min_stop" in extra:
            msg += f": the minimum stopping distance from this state is {extra['min_stop']:.6g} m"
        raise PlanningError(code, msg)
    return Trajectory.from_values(v, method, backend, values, {"start": st})


def _finite_array(name: str, value) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, "an array of numbers", value) from None
    if not np.all(np.isfinite(arr)):
        raise ParameterError(name, "finite everywhere", value)
    return arr


def plan_many(vehicle: Vehicle, z_from, z_to, backend: str = "c", **vary) -> dict:
    """Plans for arrays of moves (broadcast together): a dict of arrays with the Trajectory fields.

    Vehicle parameters given as keyword arrays (a, b, f_max, f_min, c_up, c_down) override the
    vehicle's and broadcast with the depths: one plan per element, for design sweeps.
    """
    v = _check_vehicle(vehicle)
    z0, z5 = _finite_array("z_from", z_from), _finite_array("z_to", z_to)
    be = backends.get(backend)
    if vary:
        unknown = set(vary) - set(PARAMETERS)
        if unknown:
            raise ParameterError(sorted(unknown)[0], "one of " + ", ".join(PARAMETERS))
        params = [_finite_array(name, vary.get(name, getattr(v, name))) for name in PARAMETERS]
        codes, fields = be.plan_each(params, z0, z5)
    else:
        codes, fields = be.plan_many(v.astuple(), z0, z5)
    codes = np.asarray(codes)
    bad = np.flatnonzero(codes)
    if bad.size:
        code = int(codes.flat[bad[0]])
        i = np.unravel_index(bad[0], codes.shape) if codes.ndim else ()
        name = _INPUT_ERRORS.get(code) or hugtot_gen.ERROR_NAMES.get(code, "").lower()
        where = f"move {tuple(int(x) for x in i) if len(i) > 1 else int(bad[0])}"
        msg = f"{where}: " + backends.MESSAGES.get(code, f"error {code}")
        if name in PARAMETERS or name in ("z_from", "z_to"):
            raise ParameterError(name, f"valid in every move ({where}: {backends.MESSAGES[code]})")
        raise PlanningError(code, msg)
    out = dict(fields)
    out["regime"] = np.array([REGIMES.get(k, "invalid") for k in range(max(REGIMES) + 1)])[fields["regime"]]
    return out
