"""Sizing for a deadline (paper Sec. 6.1: "designers can verify if their buoyancy engine and thruster
capacity designs meet specific requirements for settling time").

The arrival time t5 of the time-optimal plan does not increase when a limit is relaxed (a larger
f_max, faster buoyancy rates, a stronger thruster: the old plan stays feasible and the plan is
optimal; the property tests check it), so the smallest sufficient value is found by bisection in
log space on the plan itself.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .errors import ParameterError
from .planner import plan, plan_many
from .vehicle import TESTED_RANGE, Vehicle, check_number

VARY = {"f_max": "largest net buoyancy force, N", "c": "buoyancy rate, N/s (c_up = c_down = c)",
        "f_min": "thruster braking force magnitude |f_min|, N"}


@dataclasses.dataclass(frozen=True)
class Sizing:
    vary: str
    value: float | None  # the smallest sufficient value (magnitude for f_min), or None if none can
    arrival: float | None  # t5 with that value, s
    vehicle: Vehicle | None  # the vehicle with that value
    best_arrival: float  # the fastest arrival within the searched range, s
    searched: tuple[float, float]  # the range searched


def _with(vehicle: Vehicle, vary: str, value: float) -> Vehicle:
    if vary == "f_max":
        return vehicle.replace(f_max=value)
    if vary == "c":
        return vehicle.replace(c_up=value, c_down=value)
    return vehicle.replace(f_min=-value)


def _current(vehicle: Vehicle, vary: str) -> float:
    return {"f_max": vehicle.f_max, "c": max(vehicle.c_up, vehicle.c_down), "f_min": -vehicle.f_min}[vary]


def search_range(vehicle: Vehicle, vary: str) -> tuple[float, float]:
    """The values of ``vary`` inside the tested range (ramp times f_max/c in it too), the others fixed."""
    r_lo, r_hi = TESTED_RANGE["ramp_time"]
    if vary == "f_max":
        lo, hi = TESTED_RANGE["f_max"]
        return max(lo, r_lo * max(vehicle.c_up, vehicle.c_down)), min(hi, r_hi * min(vehicle.c_up, vehicle.c_down))
    if vary == "c":
        return vehicle.f_max / r_hi, vehicle.f_max / r_lo
    lo, hi = TESTED_RANGE["f_min"]
    return -hi, -lo


def size(vehicle: Vehicle, z_from: float, z_to: float, deadline: float, vary: str, rel_tol: float = 1e-9) -> Sizing:
    """Smallest value of ``vary`` (f_max, c or |f_min|) for which the move arrives by ``deadline`` (s),
    searched over the tested range."""
    if vary not in VARY:
        raise ParameterError("vary", "one of " + ", ".join(VARY), vary)
    deadline = check_number("deadline", deadline, +1, "s")
    if z_to == z_from:
        raise ParameterError("z_to", "different from z_from (a move to size)", z_to)
    lo, hi = search_range(vehicle, vary)
    t5 = lambda x: plan(_with(vehicle, vary, x), z_from, z_to).t5  # noqa: E731
    best = t5(hi)
    if best > deadline:
        return Sizing(vary, None, None, None, best, (lo, hi))
    if t5(lo) <= deadline:
        return Sizing(vary, lo, t5(lo), _with(vehicle, vary, lo), best, (lo, hi))
    llo, lhi = math.log(lo), math.log(hi)
    while lhi - llo > rel_tol:
        mid = 0.5 * (llo + lhi)
        if t5(math.exp(mid)) <= deadline:
            lhi = mid
        else:
            llo = mid
    x = math.exp(lhi)
    return Sizing(vary, x, t5(x), _with(vehicle, vary, x), best, (lo, hi))


def sweep(vehicle: Vehicle, z_from: float, z_to: float, f_max, ramp_time):
    """Arrival time t5 (s) over a grid of f_max (N) and ramp time f_max/c (s, both rates), with plan_many."""
    F, T = np.meshgrid(np.asarray(f_max, dtype=float), np.asarray(ramp_time, dtype=float), indexing="ij")
    out = plan_many(vehicle, z_from, z_to, backend="c", f_max=F, c_up=F / T, c_down=F / T)
    return F, T, out["t5"]


def sweep_figure(vehicle, z_from, z_to, f_max, ramp_time, path, deadline=None):
    from .figures import _plt, _save

    plt = _plt()
    F, T, t5 = sweep(vehicle, z_from, z_to, f_max, ramp_time)
    fig, ax = plt.subplots(figsize=(7, 5))
    cs = ax.contourf(F, T, t5, levels=20, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="arrival time t5 (s)")
    lines = ax.contour(F, T, t5, levels=10, colors="w", linewidths=0.5)
    ax.clabel(lines, fmt="%.0f s", fontsize=7)
    if deadline is not None and t5.min() <= deadline <= t5.max():
        ax.contour(F, T, t5, levels=[deadline], colors="r", linewidths=1.5)
    ax.set_xlabel("largest net buoyancy force f_max (N)")
    ax.set_ylabel("buoyancy ramp time f_max/c (s)")
    ax.set_title(f"time-optimal arrival for {z_from:g} m -> {z_to:g} m (f_min = {vehicle.f_min:g} N)")
    return _save(fig, path)
