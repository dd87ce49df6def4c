"""plan() and plan_many(): thin validation over the generated planner."""
from __future__ import annotations

import numpy as np

from hugtot_gen import _scalar

from . import backends
from .errors import ParameterError, PlanningError
from .trajectory import REGIMES, Trajectory
from .vehicle import Vehicle, check_number

METHODS = ("exact", "paper")


def _check_vehicle(vehicle) -> Vehicle:
    if not isinstance(vehicle, Vehicle):
        raise ParameterError("vehicle", "a hugtot.Vehicle", vehicle)
    return vehicle


def plan(vehicle: Vehicle, z_from, z_to: float, method: str = "exact", backend: str = "numpy") -> Trajectory:
    """Time-optimal plan from rest at depth z_from to rest at depth z_to (m, positive down).

    z_from may also be a moving state (z, w, f_b): depth (m), heave velocity (m/s) and current net
    buoyancy force (N), to replan from where the vehicle is (times count from that state). Raises
    PlanningError with the minimum stopping distance when z_to cannot be reached without overshoot.
    method: 'exact' (this toolkit's closed form) or 'paper' (the paper's recipe, eqs. 40-69).
    backend: 'numpy' (generated Python) or 'c' (generated C).
    """
    v = _check_vehicle(vehicle)
    if isinstance(z_from, (tuple, list)):
        return _plan_from(v, z_from, z_to, method, backend)
    z0 = check_number("z_from", z_from, 0, "m")
    z5 = check_number("z_to", z_to, 0, "m")
    be = backends.get(backend)
    if method == "exact":
        fn = be.plan
    elif method == "paper":
        fn = be.plan_paper
    else:
        raise ParameterError("method", "one of 'exact', 'paper'", method)
    code, values, extra = fn(v.astuple(), z0, z5)
    if code:
        raise PlanningError(code, backends.MESSAGES.get(code, f"error {code}"))
    return Trajectory.from_values(v, method, backend, values, extra)


def _plan_from(v: Vehicle, state, z_to, method, backend) -> Trajectory:
    if len(state) != 3:
        raise ParameterError("state", "(z in m, w in m/s, f_b in N)", state)
    st = (check_number("state.z", state[0], 0, "m"), check_number("state.w", state[1], 0, "m/s"),
          check_number("state.f_b", state[2], 0, "N"))
    z5 = check_number("z_to", z_to, 0, "m")
    if method != "exact":
        raise ParameterError("method", "'exact' when planning from a moving state", method)
    be = backends.get(backend)
    code, values, extra = be.plan_from(v.astuple(), st, z5)
    if code:
        msg = backends.MESSAGES.get(code, f"error {code}")
        if extra and "min_stop" in extra:
            msg += f": the minimum stopping distance from this state is {extra['min_stop']:.6g} m"
        if code == _scalar.E_STATE:
            msg += f" (w = {st[1]:g} m/s, f_b = {st[2]:g} N, 0 <= |f_b| <= f_max = {v.f_max:g} N)"
        raise PlanningError(code, msg)
    return Trajectory.from_values(v, method, backend, values, {"start": st})


def plan_many(vehicle: Vehicle, z_from, z_to, backend: str = "c", **vary) -> dict:
    """Plans for arrays of moves (broadcast together): a dict of arrays with the Trajectory fields.

    Vehicle parameters given as keyword arrays (a, b, f_max, f_min, c_up, c_down) override the
    vehicle's and broadcast with the depths: one plan per element, for design sweeps (C backend).
    """
    v = _check_vehicle(vehicle)
    z0 = np.asarray(z_from, dtype=float)
    z5 = np.asarray(z_to, dtype=float)
    for name, arr in (("z_from", z0), ("z_to", z5)):
        if not np.all(np.isfinite(arr)):
            raise ParameterError(name, "finite depths, m")
    if vary:
        from .vehicle import PARAMETERS

        unknown = set(vary) - set(PARAMETERS)
        if unknown:
            raise ParameterError(sorted(unknown)[0], "one of " + ", ".join(PARAMETERS))
        if backends.check_backend(backend) != "c":
            raise ParameterError("backend", "'c' when vehicle parameters are arrays", backend)
        params = []
        for name, (desc, sign) in PARAMETERS.items():
            arr = np.asarray(vary.get(name, getattr(v, name)), dtype=float)
            ok = np.isfinite(arr) & ((arr > 0) if sign > 0 else (arr < 0))
            if not ok.all():
                raise ParameterError(name, f"finite and {'> 0' if sign > 0 else '< 0'} everywhere ({desc})")
            params.append(arr)
        codes, fields = backends.CBackend.plan_each(params, z0, z5)
    else:
        codes, fields = backends.get(backend).plan_many(v.astuple(), z0, z5)
    bad = np.nonzero(np.asarray(codes).ravel())[0]
    if bad.size:
        code = int(np.asarray(codes).ravel()[bad[0]])
        raise PlanningError(code, f"move {int(bad[0])}: " + backends.MESSAGES.get(code, f"error {code}"))
    out = dict(fields)
    out["regime"] = np.array([REGIMES[k] for k in sorted(REGIMES)])[fields["regime"]]
    return out
