"""Dispersion campaigns: the online controller in closed loop over drawn model errors and sea states.

    >>> import hugtot
    >>> res = hugtot.campaign(hugtot.PAPER_VEHICLE, 0.0, 40.0, runs=20, seed=1)
    >>> res.summary["settled_share"]
    1.0

Each run draws a true plant around the nominal vehicle (a, b, the engine's f_max and its two rates, each
off by a uniform factor inside the given errors; the thruster as nominal) and a disturbance within the
bound D: a constant current, a step at a random time and a sum of one to three sinusoids of periods 2-200 s
(log-uniform) and random phases, the magnitudes sharing the bound (|current| + |step| + sum |amp_i| = D, so
|d(t)| <= D always). It then flies hugtot.Controller against that plant with limited actuators, in C
(src/hugtot/csrc/hugtot_sim.c: the plant of hugtot.simulate step for step), and records what happened.
Run i draws from its own stream (seed, i): a campaign is a prefix of every longer one with its seed, and
the records do not depend on the number of workers.

A record is enough to rerun it (``CampaignResult.rerun``):

    hugtot.simulate(vehicle, hugtot.plan(vehicle, z_from, z_to), disturbance=r["disturbance"],
                    actuators="limited", plant=hugtot.Vehicle(**r["plant"]), t_end=r["t_end"], assist=r["assist"])

Its settle ratio is the settle time over the reference of the controller's bars (``reference``).
"""
from __future__ import annotations

import concurrent.futures
import csv
import dataclasses
import itertools
import json
import math
import os
import time

import numpy as np

from . import backends
from .closed_loop import DEFAULT_DT, MAX_STEPS, PAPER_GAINS, Gains, _Progress, cruise_zone
from .controller import ASSISTS, check_setup
from .errors import HugtotError, ParameterError
from .planner import plan
from .vehicle import TESTED_RANGE, Vehicle, check_number

#: the envelope of the controller (relative errors of the true plant, (low, high)) and of the sea
DEFAULT_ERRORS = {"a": (-0.2, 0.2), "b": (-0.3, 0.3), "f_max": (-0.1, 0.05), "rates": (-0.2, 0.1)}
DEFAULT_BOUND_FRACTION = 0.1  # |d| <= 10 % of the nominal f_max
SINES = (1, 3)  # sinusoids per run, inclusive
PERIODS = (2.0, 200.0)  # s, drawn log-uniform
#: the bars a run is held to (the controller's): settle ratio by assist, overshoot m, final error m, cruise N s
BARS = {"none": 1.05, "thruster": 1.02}
SETTLE_BAND, FINAL_BAND, OVERSHOOT_MAX, CRUISE_IMPULSE_MAX = 0.01, 0.005, 0.02, 0.05
SIGNIFICANT = 6  # digits of the drawn disturbance's numbers: the expression is short and exact
PLANT_KEYS = ("a", "b", "f_max", "f_min", "c_up", "c_down")
ERROR_KEYS = ("a", "b", "f_max", "c_up", "c_down")


#: what a failed run's code means (the controller's own codes are in hugtot_gen.MESSAGES)
SIM_MESSAGES = {-40: "a bad argument to the C closed loop",
                -41: "the plant diverged: the step is too long for RK4 at this vehicle's drag (give a smaller dt)"}


def failure_message(code: int) -> str:
    import hugtot_gen

    return SIM_MESSAGES.get(code) or hugtot_gen.MESSAGES.get(code, f"error {code}")


class CampaignError(HugtotError, RuntimeError):
    """A campaign could not run (the C extension is missing, a worker failed)."""


# ----------------------------------------------------------------------------------------------- dispersions
def error_range(name: str, value) -> tuple[float, float]:
    """A relative error range: e >= 0 means -e..+e; (lo, hi) or 'lo:hi' as given; -1 < lo <= hi, finite."""
    if isinstance(value, str):
        try:
            parts = [float(x) for x in value.split(":")]
        except ValueError:
            parts = []
        if len(parts) == 1:
            value = parts[0]
        elif len(parts) == 2:
            value = tuple(parts)
        else:
            raise ParameterError(name, "a relative error E (-E..+E) or a range LO:HI, e.g. 0.2 or -0.1:0.05", value)
    if isinstance(value, (tuple, list)):
        if len(value) != 2:
            raise ParameterError(name, "a pair (low, high) of relative errors", value)
        lo, hi = (check_number(name, x) for x in value)
    else:
        e = check_number(name, value)
        if e < 0:
            raise ParameterError(name, "a relative error >= 0 (it means -E..+E) or a pair (low, high)", value)
        lo, hi = -e, e
    if not -1.0 < lo <= hi:
        raise ParameterError(name, "a range with -1 < low <= high (a factor 1 + error that stays positive)", value)
    return lo, hi


@dataclasses.dataclass(frozen=True)
class Dispersions:
    """Relative errors of the true plant, (low, high), and the disturbance bound D, N."""

    a: tuple[float, float] = DEFAULT_ERRORS["a"]
    b: tuple[float, float] = DEFAULT_ERRORS["b"]
    f_max: tuple[float, float] = DEFAULT_ERRORS["f_max"]
    rates: tuple[float, float] = DEFAULT_ERRORS["rates"]
    disturbance_bound: float = 0.0

    def asdict(self) -> dict:
        return {"a_error": list(self.a), "b_error": list(self.b), "f_max_error": list(self.f_max),
                "rate_error": list(self.rates), "disturbance_bound": self.disturbance_bound}


def dispersions(vehicle: Vehicle, a_error=DEFAULT_ERRORS["a"], b_error=DEFAULT_ERRORS["b"],
                f_max_error=DEFAULT_ERRORS["f_max"], rate_error=DEFAULT_ERRORS["rates"],
                disturbance_bound=None) -> Dispersions:
    """The checked dispersions: every corner of the box must be a vehicle of the tested range."""
    disp = Dispersions(error_range("a_error", a_error), error_range("b_error", b_error),
                       error_range("f_max_error", f_max_error), error_range("rate_error", rate_error),
                       DEFAULT_BOUND_FRACTION * vehicle.f_max if disturbance_bound is None else
                       check_number("disturbance_bound", disturbance_bound, 0, "N"))
    if disp.disturbance_bound < 0:
        raise ParameterError("disturbance_bound", "a finite force >= 0 N", disturbance_bound)
    lowest = (1.0 + disp.f_max[0]) * vehicle.f_max
    if disp.disturbance_bound >= lowest:
        raise ParameterError("disturbance_bound", f"below the weakest true engine's f_max, {lowest:.6g} N (else the "
                                                  f"sea can hold the vehicle)", disturbance_bound)
    names = {"a": "a_error", "b": "b_error", "f_max": "f_max_error", "c_up": "rate_error", "c_down": "rate_error"}
    boxes = {"a": disp.a, "b": disp.b, "f_max": disp.f_max, "c_up": disp.rates, "c_down": disp.rates}
    for corner in itertools.product(*(boxes[k] for k in ERROR_KEYS)):
        try:
            true_plant(vehicle, dict(zip(ERROR_KEYS, corner)))
        except ParameterError as exc:
            name = names.get(exc.parameter, exc.parameter)
            raise ParameterError(name, f"errors that keep the true plant in the tested range (at a corner: {exc})",
                                 getattr(disp, "rates" if name == "rate_error" else name.removesuffix("_error"))
                                 ) from None
    return disp


def true_plant(vehicle: Vehicle, errors: dict) -> Vehicle:
    """The nominal vehicle with each of a, b, f_max, c_up, c_down scaled by 1 + its relative error."""
    p = {k: getattr(vehicle, k) for k in PLANT_KEYS}
    for k in ERROR_KEYS:
        p[k] *= 1.0 + errors[k]
    return Vehicle(**p)


@dataclasses.dataclass(frozen=True)
class Disturbance:
    """d(t) = current + step [t >= t_step] + sum amp_i sin(2 pi t / period_i + phase_i), N, t in s."""

    current: float = 0.0
    step: float = 0.0
    t_step: float = 0.0
    sines: tuple = ()  # ((amp N, period s, phase rad), ...)

    @property
    def bound(self) -> float:
        """The largest |d(t)| can be: |current| + |step| + sum |amp|, N."""
        return abs(self.current) + abs(self.step) + sum(abs(s[0]) for s in self.sines)

    def expression(self) -> str:
        """The expression of t hugtot.simulate accepts; it sums the same numbers in the same order as the C
        simulator (a - b*x is a + (-b)*x to the bit), so a rerun sees the same forces."""
        def term(amp: float, body: str) -> str:
            return f" {'-' if amp < 0 or (amp == 0 and math.copysign(1, amp) < 0) else '+'} {abs(amp)!r}*{body}"

        text = repr(self.current) + term(self.step, f"step(t - {self.t_step!r})")
        for amp, period, phase in self.sines:
            text += term(amp, f"sin(2*pi*t/{period!r} + {phase!r})")
        return text

    def __call__(self, t: float) -> float:
        f = self.current + self.step * (1.0 if t - self.t_step >= 0.0 else 0.0)
        for amp, period, phase in self.sines:
            f = f + amp * math.sin(2.0 * math.pi * t / period + phase)
        return f


def _round(x: float) -> float:
    return float(f"{x:.{SIGNIFICANT}g}")


def draw(rng: np.random.Generator, vehicle: Vehicle, disp: Dispersions, horizon: float) -> tuple[dict, Disturbance]:
    """One run's relative plant errors and disturbance (the step within 0..horizon s)."""
    errors = {"a": rng.uniform(*disp.a), "b": rng.uniform(*disp.b), "f_max": rng.uniform(*disp.f_max),
              "c_up": rng.uniform(*disp.rates), "c_down": rng.uniform(*disp.rates)}
    n_sines = int(rng.integers(SINES[0], SINES[1] + 1))
    weights = rng.uniform(0.0, 1.0, 2 + n_sines)
    signs = rng.choice([-1.0, 1.0], 2 + n_sines)
    # rounding to SIGNIFICANT digits moves a number by at most 5e-6 of itself: shrink first, so the bound holds
    amps = [_round(x) for x in signs * weights / weights.sum() * disp.disturbance_bound * (1.0 - 1e-5)]
    periods = np.exp(rng.uniform(math.log(PERIODS[0]), math.log(PERIODS[1]), n_sines))
    phases = rng.uniform(0.0, 2.0 * math.pi, n_sines)
    t_step = _round(rng.uniform(0.0, horizon))
    sines = tuple((amps[2 + i], _round(periods[i]), _round(phases[i])) for i in range(n_sines))
    return errors, Disturbance(amps[0], amps[1], t_step, sines)


# ----------------------------------------------------------------------------------------------- reference
def reference(nominal: Vehicle, plant: Vehicle, z_from: float, z_to: float, assist: str, bound: float,
              current: float = 0.0) -> tuple[float, str]:
    """The arrival time the controller's settle bar is measured against (s), and what moved it.

    Buoyancy first: t5 of the exact plan for the true plant with f_max - D and f_min + D (D the bound on
    |d|), the fastest arrival any controller can guarantee under such a disturbance without the thruster;
    with the thruster: the exact plan for the true plant. Two physical facts enter:
    * the commands stay inside the nominal limits, so a true engine stronger or faster than the nominal
      cannot be used beyond the nominal: its f_max and rates enter as min(true, nominal);
    * a current against the move pushes the vehicle away at the start until the engine's force has grown
      past it (buoyancy first): with the engine ramping at its full rate from the first instant, the fastest
      any engine can, the vehicle drifts away, stops, and is then at rest farther from the target with a net
      force already toward it (`drift_back`); the reference is that time plus the exact plan from there. A
      current too small to move the vehicle far gives t5 + |current| / c_up: the ramp delayed.
    """
    notes = []
    f_max, _, c_up, c_down = command_limits(plant, nominal)
    if (f_max, c_up, c_down) != (plant.f_max, plant.c_up, plant.c_down):
        notes.append("nominal command limits")
    D = bound if assist == "none" else 0.0
    s = 1.0 if z_to > z_from else -1.0
    # the engine's rates are the world's (f_b rising, falling); the planner's ascent is the mirror image of a
    # descent, whose force toward the target grows as f_b falls: for an ascent its rates swap
    rise, fall = (c_up, c_down) if s > 0 else (c_down, c_up)
    if assist == "none" and s * current < 0.0:
        t_back, away, force = drift_back(plant.a, plant.b, -s * current, rise)
        force = min(force, f_max - D)
        t5 = t_back + _t5(plant.a, plant.b, f_max - D, plant.f_min + D, rise, fall, (z_from - s * away, 0.0,
                                                                                      s * force), z_to)
        notes.append("start delay and drift of a current against the move")
    else:
        t5 = _t5(plant.a, plant.b, f_max - D, plant.f_min + D, rise, fall, z_from, z_to)
    return t5, ", ".join(notes)


def command_limits(plant: Vehicle, nominal: Vehicle | None = None) -> tuple[float, float, float, float]:
    """The forces and rates a controller can use on the plant: the plant's, and the nominal's where its commands
    stay inside those (f_max N, the thrust |f_min| N, the buoyancy force's rise c_up and fall c_down N/s)."""
    lim = nominal or plant
    return (min(plant.f_max, lim.f_max), min(-plant.f_min, -lim.f_min), min(plant.c_up, lim.c_up),
            min(plant.c_down, lim.c_down))


def drift_back(a: float, b: float, current: float, rate: float, steps: int = 400) -> tuple[float, float, float]:
    """A vehicle at rest, pushed away from its target by a constant current (N) while its engine's force
    toward the target grows at rate (N/s) from zero: (the time it is at rest again, s; how far away it has
    drifted, m; the net force toward the target then, N). The heave model a w' + b |w| w = rate t - current
    (eq. 2) integrated by RK4 in steps of 1/steps of the time the net force takes to turn, the instant the
    speed is zero again found inside its step by regula falsi on one RK4 sub-step; it comes before twice that
    time (past the turn, the net force toward the target grows as the push away shrank before it, and the
    drag opposes the drift too)."""
    t_turn = current / rate
    h = t_turn / steps

    def accel(t, w):
        return (rate * t - current - b * abs(w) * w) / a

    def rk4(t, x, w, h):
        k1 = accel(t, w)
        k2 = accel(t + h / 2, w + h / 2 * k1)
        k3 = accel(t + h / 2, w + h / 2 * k2)
        k4 = accel(t + h, w + h * k3)
        return x + h / 6 * (w + 2 * (w + h / 2 * k1) + 2 * (w + h / 2 * k2) + (w + h * k3)), \
            w + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    t = x = w = 0.0
    for _ in range(4 * steps):
        x_next, w_next = rk4(t, x, w, h)
        if t > t_turn and w_next >= 0.0:
            # at rest again within this step: the sub-step that ends at w = 0, by regula falsi on one RK4 step
            lo, hi, w_lo, w_hi = 0.0, h, w, w_next
            for _ in range(30):
                mid = lo - w_lo * (hi - lo) / (w_hi - w_lo) if w_hi != w_lo else hi
                w_mid = rk4(t, x, w, mid)[1]
                if abs(w_mid) <= 1e-15 * abs(w) or hi - lo <= 1e-15 * h:
                    break
                lo, w_lo, hi, w_hi = (mid, w_mid, hi, w_hi) if w_mid < 0.0 else (lo, w_lo, mid, w_mid)
            t, x = t + mid, rk4(t, x, w, mid)[0]
            return t, -x, rate * t - current
        t, x, w = t + h, x_next, w_next
    return t, -x, rate * t - current  # not reached: the bound of the docstring makes this unreachable


def _t5(a, b, f_max, f_min, c_up, c_down, start, z_to) -> float:
    """t5 of the exact plan from start (a depth, m, from rest, or (z, w, f_b)), the vehicle scaled into the
    tested range where the margins took a small force below it: a w' + b |w| w = f is the same motion for
    (k a, k b, k f), so t5 is too (the controller's force_scale)."""
    k = max(1.0, 2.0 * TESTED_RANGE["f_max"][0] / f_max, 2.0 * TESTED_RANGE["f_min"][1] / f_min)
    if isinstance(start, tuple):
        start = (start[0], start[1], k * start[2])
    return plan(Vehicle(k * a, k * b, k * f_max, k * f_min, k * c_up, k * c_down), start, z_to, backend=_backend()).t5


def cruise_floor(plant: Vehicle, z_from: float, z_to: float) -> float:
    """The thruster impulse the exact plan for the true plant itself spends farther than max(1 m, 5 % of the
    move) from the target, N s: a weak thruster brakes over more than that zone (and braking is the
    thruster's, even buoyancy first)."""
    s = 1.0 if z_to > z_from else -1.0
    rise, fall = (plant.c_up, plant.c_down) if s > 0 else (plant.c_down, plant.c_up)
    tr = plan(Vehicle(plant.a, plant.b, plant.f_max, plant.f_min, rise, fall), z_from, z_to, backend=_backend())
    zone = cruise_zone(z_from, z_to)
    if abs(z_to - tr.z4) <= zone:
        return 0.0
    t = np.linspace(tr.t4, tr.t5, 2001)
    far = np.abs(np.asarray(tr.sample(t).z) - z_to) > zone
    return float(abs(plant.f_min) * np.mean(far) * (tr.t5 - tr.t4))


def _backend() -> str:
    try:
        return backends.check_backend("c")
    except ParameterError:  # pragma: no cover - the package build always compiles the extension
        return "numpy"


def holds(assist: str, code: int, settle_ratio, final_error: float, overshoot: float, within_limits: bool,
          cruise_impulse: float, floor: float) -> bool:
    """Whether a run holds every bar of the controller: no error; settled (settle_ratio not None) within
    BARS[assist] times the reference; ends within 5 mm; overshoots at most 2 cm; keeps the nominal limits;
    buoyancy first, at most 0.05 N s of thrust in the cruise beyond what the plan itself brakes there (floor:
    cruise_floor, with a 1.5 margin for a brake that starts earlier than the plan's)."""
    return bool(code == 0 and settle_ratio is not None and settle_ratio <= BARS[assist]
                and final_error <= FINAL_BAND and overshoot <= OVERSHOOT_MAX and within_limits
                and (assist == "thruster" or cruise_impulse <= cruise_allowance(floor)))


def cruise_allowance(floor: float) -> float:
    """The thrust impulse (N s) buoyancy first may spend in the cruise: CRUISE_IMPULSE_MAX beyond 1.5 times
    what the exact plan itself brakes there (floor: cruise_floor; the margin for a brake that starts earlier
    than the plan's)."""
    return CRUISE_IMPULSE_MAX + 1.5 * floor


# ----------------------------------------------------------------------------------------------- runs
@dataclasses.dataclass(frozen=True)
class _Spec:
    """What one run needs, picklable for the workers."""

    index: int
    plant: tuple
    errors: dict
    dist: Disturbance
    t_end: float
    reference: float
    notes: str
    floor: float


def _c_lib():
    try:
        backends.check_backend("c")
    except ParameterError as exc:
        raise CampaignError(f"campaigns run in the C extension, which this install lacks ({exc})") from None
    return backends._c()


def _fly(nominal: tuple, gains: tuple, assist: int, z_from: float, z_to: float, dt: float, specs) -> list[dict]:
    """Fly each run in C; the raw outcome of each."""
    m = _c_lib()
    ffi, lib = m.ffi, m.lib
    nom = ffi.new("hugtot_vehicle *", dict(zip(PLANT_KEYS, nominal)))
    g = ffi.new("hugtot_smc_gains *", dict(zip(("lambda", "phi", "D", "eta"), gains)))
    pl = ffi.new("hugtot_vehicle *")
    d = ffi.new("hugtot_sim_disturbance *")
    out = ffi.new("hugtot_sim_result *")
    results = []
    for sp in specs:
        for k, x in zip(PLANT_KEYS, sp.plant):
            setattr(pl, k, x)
        d.current, d.step, d.t_step, d.n_sines = sp.dist.current, sp.dist.step, sp.dist.t_step, len(sp.dist.sines)
        for i, (amp, period, phase) in enumerate(sp.dist.sines):
            d.amp[i], d.period[i], d.phase[i] = amp, period, phase
        lib.hugtot_sim_online(nom, pl, g, assist, z_from, 0.0, 0.0, z_to, dt, sp.t_end, d, out, ffi.NULL)
        results.append({"code": out.code, "settled": bool(out.settled), "settle_time": out.settle_time,
                        "overshoot": out.overshoot, "final_error": out.final_error,
                        "thruster_impulse": out.thruster_impulse,
                        "cruise_thruster_impulse": out.cruise_thruster_impulse,
                        "commands_within_limits": bool(out.commands_within_limits)})
    return results


def _finite(x: float):
    """x, or None where a failed run (one that diverged) left it non-finite: records are always valid JSON."""
    return x if math.isfinite(x) else None


def _record(sp: _Spec, raw: dict, assist: str, z_from: float, z_to: float, dt: float) -> dict:
    raw = {k: _finite(v) if isinstance(v, float) else v for k, v in raw.items()}
    settled = raw["settled"]
    ratio = raw["settle_time"] / sp.reference if settled else None
    ok = holds(assist, raw["code"], ratio, raw["final_error"], raw["overshoot"], raw["commands_within_limits"],
               raw["cruise_thruster_impulse"], sp.floor)
    return {
        "run": sp.index,
        "plant": dict(zip(PLANT_KEYS, sp.plant)),
        "errors": dict(sp.errors),
        "disturbance": sp.dist.expression(),
        "disturbance_bound": sp.dist.bound,
        "current": sp.dist.current,
        "assist": assist,
        "z_from": z_from,
        "z_to": z_to,
        "dt": dt,
        "t_end": sp.t_end,
        "code": raw["code"],
        "settle_time": raw["settle_time"] if settled else None,
        "reference_t5": sp.reference,
        "reference_notes": sp.notes,
        "settle_ratio": ratio,
        "overshoot": raw["overshoot"],
        "final_error": raw["final_error"],
        "thruster_impulse": raw["thruster_impulse"],
        "cruise_thruster_impulse": raw["cruise_thruster_impulse"],
        "commands_within_limits": raw["commands_within_limits"],
        "holds": ok,
    }


# ----------------------------------------------------------------------------------------------- the result
def _stats(values) -> dict | None:
    x = np.asarray([v for v in values if v is not None], dtype=float)
    if x.size == 0:
        return None
    return {"p50": float(np.percentile(x, 50)), "p95": float(np.percentile(x, 95)), "max": float(np.max(x)),
            "mean": float(np.mean(x))}


def worst_key(r: dict):
    """Order of badness: a failed or unsettled run first, then the larger settle ratio, then the overshoot."""
    return (r["code"] != 0, r["settle_time"] is None, r["settle_ratio"] or 0.0, r["overshoot"] or 0.0)


def summarize(records: list[dict], meta: dict) -> dict:
    """The campaign's figures from its records: shares, p50/p95/max/mean of the settle ratio (settled runs),
    of the overshoot (m) and of the thruster impulses (N s), and the worst run's record."""
    n = len(records)
    return {
        **meta,
        "runs": n,
        "settled_share": sum(r["settle_time"] is not None for r in records) / n,
        "holds_share": sum(r["holds"] for r in records) / n,
        "failed_runs": sum(r["code"] != 0 for r in records),
        "bar": BARS[meta["assist"]],
        "settle_ratio": _stats(r["settle_ratio"] for r in records),
        "overshoot": _stats(r["overshoot"] for r in records),
        "thruster_impulse": _stats(r["thruster_impulse"] for r in records),
        "cruise_thruster_impulse": _stats(r["cruise_thruster_impulse"] for r in records),
        "worst": max(records, key=worst_key),
    }


CSV_COLUMNS = (["run"] + [f"plant_{k}" for k in PLANT_KEYS] + [f"error_{k}" for k in ERROR_KEYS]
               + ["disturbance", "disturbance_bound", "current", "assist", "z_from", "z_to", "dt", "t_end", "code",
                  "settle_time", "reference_t5", "settle_ratio", "overshoot", "final_error", "thruster_impulse",
                  "cruise_thruster_impulse", "commands_within_limits", "holds", "reference_notes"])
CSV_UNITS = {"plant_a": "kg", "plant_b": "kg/m", "plant_f_max": "N", "plant_f_min": "N", "plant_c_up": "N/s",
             "plant_c_down": "N/s", "disturbance_bound": "N", "current": "N", "z_from": "m", "z_to": "m", "dt": "s",
             "t_end": "s", "settle_time": "s", "reference_t5": "s", "overshoot": "m", "final_error": "m",
             "thruster_impulse": "N s", "cruise_thruster_impulse": "N s"}


@dataclasses.dataclass
class CampaignResult:
    """``runs``: one record (dict) per run, in run order; ``summary``: the campaign's figures (``summarize``).
    ``vehicle`` is the nominal vehicle the controller believes; ``elapsed`` the wall time, s."""

    vehicle: Vehicle
    gains: Gains
    runs: list
    summary: dict
    elapsed: float = 0.0

    @property
    def worst(self) -> dict:
        return self.summary["worst"]

    def rerun(self, record: dict | int, **kwargs):
        """hugtot.simulate of one record (or run index): the same run, with its full time series."""
        from .closed_loop import simulate

        r = self.runs[record] if isinstance(record, int) else record
        return simulate(self.vehicle, plan(self.vehicle, r["z_from"], r["z_to"]), self.gains, **rerun_kwargs(r),
                        **kwargs)

    def to_json(self) -> str:
        return json.dumps({"summary": self.summary, "runs": self.runs}, allow_nan=False)

    def write_csv(self, fh) -> None:
        """One row per run; units in the header (name_unit)."""
        w = csv.writer(fh, lineterminator="\n")
        w.writerow([f"{c}_{CSV_UNITS[c].replace(' ', '')}" if c in CSV_UNITS else c for c in CSV_COLUMNS])
        for r in self.runs:
            flat = {**r, **{f"plant_{k}": r["plant"][k] for k in PLANT_KEYS},
                    **{f"error_{k}": r["errors"][k] for k in ERROR_KEYS}}
            w.writerow(["" if flat[c] is None else (repr(flat[c]) if isinstance(flat[c], float) else flat[c])
                        for c in CSV_COLUMNS])

    def plot(self, directory) -> list:
        """The settle-ratio histogram, its scatter against each dispersion and the worst run's time series
        (rerun with hugtot.simulate), as PNG files in ``directory``; returns their paths."""
        from .figures import campaign_figures

        return campaign_figures(self, directory)


# ----------------------------------------------------------------------------------------------- the campaign
def campaign(vehicle: Vehicle, z_from: float, z_to: float, runs: int = 1000, seed: int = 0, assist: str = "none",
             a_error=DEFAULT_ERRORS["a"], b_error=DEFAULT_ERRORS["b"], f_max_error=DEFAULT_ERRORS["f_max"],
             rate_error=DEFAULT_ERRORS["rates"], disturbance_bound: float | None = None, gains: Gains = PAPER_GAINS,
             dt: float = DEFAULT_DT, t_end: float | None = None, workers: int = 1,
             progress: bool | None = None) -> CampaignResult:
    """``runs`` closed-loop runs of hugtot.Controller for the nominal ``vehicle`` from rest at z_from to z_to (m).

    Errors are relative, each E (meaning -E..+E) or (low, high): a_error (default +-0.2), b_error (+-0.3),
    f_max_error (-0.1..+0.05, the engine's largest force), rate_error (-0.2..+0.1, c_up and c_down each
    drawn); disturbance_bound D, N (default 10 % of f_max). assist 'none' or 'thruster'. dt: the control
    and integration step, s (default hugtot.simulate's); t_end: each run's length, s (default 1.5 times its
    reference plus 30 s). workers: processes (0: one per core). progress: a bar on stderr (default: on a
    terminal).
    """
    check_setup(vehicle, gains, assist)
    if isinstance(runs, bool) or not isinstance(runs, int) or not 1 <= runs <= 1_000_000:
        raise ParameterError("runs", "an integer from 1 to 1,000,000", runs)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError("seed", "an integer >= 0", seed)
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 0:
        raise ParameterError("workers", "an integer >= 0 (0: one per core)", workers)
    z_from, z_to = check_number("z_from", z_from, 0, "m"), check_number("z_to", z_to, 0, "m")
    if z_from == z_to:
        raise ParameterError("z_to", "a depth other than z_from (a campaign flies a move)", z_to)
    dt = check_number("dt", dt, +1, "s")
    nominal_plan = plan(vehicle, z_from, z_to)  # the move must be one the planner takes
    disp = dispersions(vehicle, a_error, b_error, f_max_error, rate_error, disturbance_bound)
    if t_end is not None:
        t_end = check_number("t_end", t_end, +1, "s")
    started = time.monotonic()
    specs = []
    for i in range(runs):
        errors, dist = draw(np.random.default_rng([seed, i]), vehicle, disp, nominal_plan.t5)
        plant = true_plant(vehicle, errors)
        ref, notes = reference(vehicle, plant, z_from, z_to, assist, dist.bound, dist.current)
        end = 1.5 * ref + 30.0 if t_end is None else t_end
        if end / dt > MAX_STEPS:  # as hugtot.simulate, which reruns the records, refuses it
            if t_end is not None:
                raise ParameterError("t_end", f"at most {MAX_STEPS:,} steps of dt = {dt:g} s, i.e. <= "
                                              f"{MAX_STEPS * dt:.6g} s", t_end)
            raise ParameterError("dt", f"at least {end / MAX_STEPS:.6g} s: run {i} lasts 1.5 x its reference + 30 s = "
                                       f"{end:.6g} s, and a run has at most {MAX_STEPS:,} steps (or give t_end)", dt)
        floor = cruise_floor(plant, z_from, z_to) if assist == "none" else 0.0
        specs.append(_Spec(i, plant.astuple(), errors, dist, end, ref, notes, floor))
    args = (vehicle.astuple(), (gains.lam, gains.phi, gains.D, gains.eta), ASSISTS[assist], z_from, z_to, dt)
    raw = _run_all(args, specs, workers, _Progress(progress, "campaign"))
    records = [_record(sp, r, assist, z_from, z_to, dt) for sp, r in zip(specs, raw)]
    meta = {"seed": seed, "assist": assist, "z_from": z_from, "z_to": z_to, "dt": dt,
            "vehicle": dict(zip(PLANT_KEYS, vehicle.astuple())), "dispersions": disp.asdict()}
    return CampaignResult(vehicle, gains, records, summarize(records, meta), time.monotonic() - started)


def _run_all(args, specs, workers: int, bar) -> list[dict]:
    """The runs in chunks, here or in worker processes, in run order; the bar counts finished runs."""
    _c_lib()  # fail here, with the reason, not in a worker
    workers = os.cpu_count() or 1 if workers == 0 else workers
    workers = min(workers, len(specs))
    size = max(1, min(50, len(specs) // (8 * workers) or 1))
    chunks = [specs[i:i + size] for i in range(0, len(specs), size)]
    out: list = [None] * len(chunks)
    done = 0
    if workers <= 1:
        for k, chunk in enumerate(chunks):
            out[k] = _fly(*args, chunk)
            done += len(chunk)
            bar.update(done / len(specs), f"{done}/{len(specs)} runs")
    else:
        with concurrent.futures.ProcessPoolExecutor(workers) as pool:
            futures = {pool.submit(_fly, *args, chunk): k for k, chunk in enumerate(chunks)}
            try:
                for fut in concurrent.futures.as_completed(futures):
                    out[futures[fut]] = fut.result()
                    done += len(chunks[futures[fut]])
                    bar.update(done / len(specs), f"{done}/{len(specs)} runs")
            except concurrent.futures.process.BrokenProcessPool as exc:
                raise CampaignError(f"a campaign worker died ({exc}); try --workers 1") from None
    bar.done()
    return [r for chunk in out for r in chunk]


def rerun_kwargs(record: dict) -> dict:
    """The keyword arguments of hugtot.simulate that rerun a record (with its vehicle and plan)."""
    return {"disturbance": record["disturbance"], "actuators": "limited", "plant": Vehicle(**record["plant"]),
            "t_end": record["t_end"], "dt": record["dt"], "assist": record["assist"]}


__all__ = ["CampaignError", "CampaignResult", "Disturbance", "Dispersions", "campaign", "command_limits",
           "cruise_floor", "dispersions", "draw", "holds", "reference", "summarize", "true_plant"]
