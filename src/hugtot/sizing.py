"""Sizing for a deadline (paper Sec. 6.1: "designers can verify if their buoyancy engine and thruster
capacity designs meet specific requirements for settling time").

The arrival time t5 of the time-optimal plan does not increase when a limit is relaxed (a larger
f_max, faster buoyancy rates, a stronger thruster: the old plan stays feasible and the plan is
optimal; the property tests check it), so the smallest sufficient value is found by bisection in
log space on the plan itself. The search stays inside the range over which the planner is tested
(vehicle.TESTED_RANGE, with the ramp times f_max/c_up and f_max/c_down): when even the smallest value
of that range meets the deadline, the answer lies below the range and is not guessed.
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


#: Sizing.status: the smallest sufficient value was found; no value of the tested range is enough; or every
#: value of the tested range is enough (the smallest sufficient one lies below the range)
STATUSES = ("found", "none", "below_range")
#: the interval searched is the tested range shrunk by this relative margin, so rounding never leaves it
_INSIDE = 1e-12


@dataclasses.dataclass(frozen=True)
class Sizing:
    vary: str
    status: str  # one of STATUSES
    value: float | None  # the smallest sufficient value (magnitude for f_min) when status is "found"
    arrival: float | None  # t5 with that value, s
    vehicle: Vehicle | None  # the vehicle with that value
    best_arrival: float  # the fastest arrival within the searched range (at its top), s
    slowest_arrival: float  # the arrival at the bottom of the searched range, s
    searched: tuple[float, float]  # the range searched: the tested range of the varied parameter


def _with(vehicle: Vehicle, vary: str, value: float) -> Vehicle:
    if vary == "f_max":
        return vehicle.replace(f_max=value)
    if vary == "c":
        return vehicle.replace(c_up=value, c_down=value)
    return vehicle.replace(f_min=-value)


def _current(vehicle: Vehicle, vary: str) -> float:
    return {"f_max": vehicle.f_max, "c": max(vehicle.c_up, vehicle.c_down), "f_min": -vehicle.f_min}[vary]


def search_range(vehicle: Vehicle, vary: str) -> tuple[float, float]:
    """The values of ``vary`` (f_max N, c N/s, |f_min| N) inside the tested range, the vehicle's others fixed.

    f_max is bounded by its own range and by the ramp times f_max/c_up, f_max/c_down; c (both rates) by the
    ramp time alone; |f_min| by its own range.
    """
    t_lo, t_hi = TESTED_RANGE["ramp"]
    if vary == "f_max":
        c_lo, c_hi = min(vehicle.c_up, vehicle.c_down), max(vehicle.c_up, vehicle.c_down)
        lo, hi = max(TESTED_RANGE["f_max"][0], t_lo * c_hi), min(TESTED_RANGE["f_max"][1], t_hi * c_lo)
    elif vary == "c":
        lo, hi = vehicle.f_max / t_hi, vehicle.f_max / t_lo
    else:
        lo, hi = -TESTED_RANGE["f_min"][1], -TESTED_RANGE["f_min"][0]
    lo, hi = lo * (1 + _INSIDE), hi * (1 - _INSIDE)
    if not lo < hi:
        raise ParameterError(vary, f"variable inside the tested range with this vehicle's other parameters "
                                   f"(c_up = {vehicle.c_up:g} N/s, c_down = {vehicle.c_down:g} N/s put f_max in "
                                   f"{lo:.3g}..{hi:.3g} N)")
    return lo, hi


def size(vehicle: Vehicle, z_from: float, z_to: float, deadline: float, vary: str, rel_tol: float = 1e-9) -> Sizing:
    """Smallest value of ``vary`` (f_max, c or |f_min|) for which the move arrives by ``deadline`` (s).

    Searched inside the tested range (search_range); status says whether it was found there, whether
    no value of the range is enough ("none"), or whether every value is ("below_range": the smallest
    sufficient value lies below the tested range and is not reported).
    """
    if vary not in VARY:
        raise ParameterError("vary", "one of " + ", ".join(VARY), vary)
    if not isinstance(vehicle, Vehicle):
        raise ParameterError("vehicle", "a hugtot.Vehicle", vehicle)
    deadline = check_number("deadline", deadline, +1, "s")
    if check_number("z_to", z_to, 0, "m") == check_number("z_from", z_from, 0, "m"):
        raise ParameterError("z_to", "different from z_from (a move to size)", z_to)
    lo, hi = search_range(vehicle, vary)
    t5 = lambda x: plan(_with(vehicle, vary, min(max(x, lo), hi)), z_from, z_to).t5  # noqa: E731
    best, slowest = t5(hi), t5(lo)
    if best > deadline:
        return Sizing(vary, "none", None, None, None, best, slowest, (lo, hi))
    if slowest <= deadline:
        return Sizing(vary, "below_range", None, None, None, best, slowest, (lo, hi))
    llo, lhi = math.log(lo), math.log(hi)
    while lhi - llo > rel_tol:
        mid = 0.5 * (llo + lhi)
        if t5(math.exp(mid)) <= deadline:
            lhi = mid
        else:
            llo = mid
    x = min(max(math.exp(lhi), lo), hi)
    return Sizing(vary, "found", x, t5(x), _with(vehicle, vary, x), best, slowest, (lo, hi))


def sweep(vehicle: Vehicle, z_from: float, z_to: float, f_max, ramp_time):
    """Arrival time t5 (s) over a grid of f_max (N) and ramp time f_max/c (s, both rates), with plan_many.

    f_max and ramp_time: 1-D, at least two values each, inside the tested range. Returns F, T, t5 (ij-indexed).
    """
    axes = []
    for name, values, unit in (("f_max", f_max, "N"), ("ramp_time", ramp_time, "s")):
        arr = np.asarray(values, dtype=float) if not isinstance(values, (str, bytes)) else np.array([])
        lo, hi = TESTED_RANGE["ramp" if name == "ramp_time" else name]
        if arr.ndim != 1 or arr.size < 2 or not np.all(np.isfinite(arr)) or arr.min() < lo or arr.max() > hi:
            raise ParameterError(name, f"at least 2 finite values inside the tested range {lo:g}..{hi:g} {unit}")
        axes.append(arr)
    F, T = np.meshgrid(*axes, indexing="ij")
    out = plan_many(vehicle, z_from, z_to, backend="c", f_max=F, c_up=F / T, c_down=F / T)
    return F, T, out["t5"]


def sweep_figure(vehicle, z_from, z_to, F, T, t5, path, deadline=None):
    """Contours of the arrival time over (f_max, ramp time); the deadline's contour labelled; the vehicle marked."""
    from .figures import _plt, _save

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    cs = ax.contourf(F, T, t5, levels=20, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="arrival time t5 (s)")
    lines = ax.contour(F, T, t5, levels=10, colors="w", linewidths=0.5)
    ax.clabel(lines, fmt="%.0f s", fontsize=7)
    handles = []
    if deadline is not None:
        if t5.min() <= deadline <= t5.max():
            dl = ax.contour(F, T, t5, levels=[deadline], colors="r", linewidths=2.0)
            for text in ax.clabel(dl, fmt={deadline: f"deadline {deadline:g} s"}, fontsize=9, colors="r"):
                text.set_bbox(dict(facecolor="w", alpha=0.8, edgecolor="none", pad=1))
            # t5 falls as f_max grows and as the ramps shorten: the deadline is met below and right of its contour
            handles.append(plt.Line2D([], [], color="r", lw=2, label=f"t5 = deadline {deadline:g} s: met below "
                                                                       "and to the right"))
        else:
            handles.append(plt.Line2D([], [], color="r", lw=0, label=f"deadline {deadline:g} s: "
                                      + ("met everywhere" if deadline > t5.max() else "met nowhere") + " in this range"))
    from .planner import plan

    own = plan(vehicle, z_from, z_to).t5
    vx, vy = vehicle.f_max, vehicle.ramp_up_time
    rates = "" if vehicle.c_up == vehicle.c_down else f", ramp-down {vehicle.ramp_down_time:.3g} s"
    label = (f"vehicle{' ' + vehicle.name if vehicle.name else ''}: f_max {vx:.3g} N, ramp {vy:.3g} s{rates}, "
             f"t5 {own:.2f} s")
    if F.min() <= vx <= F.max() and T.min() <= vy <= T.max():
        handles.append(ax.plot(vx, vy, marker="*", ms=14, color="orange", mec="k", ls="", label=label)[0])
    else:
        handles.append(plt.Line2D([], [], marker="*", ms=10, color="orange", mec="k", ls="",
                                  label=label + " (outside this range)"))
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.9)
    ax.set_xlabel("largest net buoyancy force f_max (N)")
    ax.set_ylabel("buoyancy ramp time f_max/c (s), c_up = c_down = c")
    ax.set_title(f"time-optimal arrival for {z_from:g} m -> {z_to:g} m (a = {vehicle.a:g} kg, b = {vehicle.b:g} kg/m, "
                 f"f_min = {vehicle.f_min:g} N)", fontsize=10)
    return _save(fig, path)
