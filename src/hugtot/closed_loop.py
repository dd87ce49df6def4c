"""Closed-loop simulation: the true heave dynamics with the generated SMC law in the loop (paper Sec. 5-6).

Plant: a_p w' + b_p |w| w = f_b + f_t + d(t), z' = w, integrated with classical RK4 on a step grid
that lands on every switching time of the plan (the desired acceleration jumps there). The
controller is eq. (72)-(73) with the planning vehicle's a, b as nominal values.

Actuators:
* "ideal" (the paper): the command is applied in full, by the buoyancy engine before t4 and by the
  thruster from t4 on; evaluated continuously (at every RK4 stage).
* "limited": the command is sampled once per step (zero-order hold, as firmware would); the
  buoyancy engine saturates at +-f_max and slews at most c_up (rising) and c_down (falling); the
  thruster saturates at |f_min|. The metrics say how long each limit was active.
"""
from __future__ import annotations

import dataclasses
import math
import sys
import time

import numpy as np

from hugtot_gen import _blocks_py

from .disturbance import as_function
from .errors import ParameterError
from .trajectory import Trajectory
from .vehicle import Vehicle, check_number

METRIC_KEYS = ("max_abs_ez", "max_abs_ew", "max_abs_ea", "buoyancy_hold_min", "buoyancy_hold_max",
               "thrust_after_min", "thrust_after_max", "final_z", "settle_time", "thruster_impulse")


@dataclasses.dataclass(frozen=True)
class Gains:
    """SMC gains: lam (1/s), phi boundary layer (m/s), D disturbance bound (N), eta (m/s^2)."""

    lam: float = 2.0
    phi: float = 0.1
    D: float = 2.0
    eta: float = 0.01

    def __post_init__(self):
        for name, unit in (("lam", "1/s"), ("phi", "m/s"), ("eta", "m/s^2")):
            object.__setattr__(self, name, check_number(name, getattr(self, name), +1, unit))
        D = check_number("D", self.D, 0, "N")
        if D < 0:
            raise ParameterError("D", "a finite number >= 0 N", D)
        object.__setattr__(self, "D", D)


#: Table 2 of the paper.
PAPER_GAINS = Gains()


@dataclasses.dataclass
class SimResult:
    """Time series at the step points (SI units) and the metrics of one closed-loop run."""

    t: np.ndarray
    z: np.ndarray
    w: np.ndarray
    w_dot: np.ndarray
    z_d: np.ndarray
    w_d: np.ndarray
    w_dot_d: np.ndarray
    f_buoyancy_cmd: np.ndarray
    f_thrust_cmd: np.ndarray
    f_buoyancy: np.ndarray
    f_thrust: np.ndarray
    d: np.ndarray
    s: np.ndarray
    metrics: dict
    limits: dict

    @property
    def e_z(self):
        return self.z - self.z_d

    @property
    def e_w(self):
        return self.w - self.w_d


def _grid(traj: Trajectory, t_end: float, dt: float) -> np.ndarray:
    """Step points from 0 to t_end that include every switching time exactly."""
    breaks = [0.0, traj.t1, traj.t3, traj.t4, traj.t5, t_end]
    if traj.t2 is not None:
        breaks.append(traj.t2)
    breaks = sorted({b for b in breaks if 0.0 <= b <= t_end})
    pieces = [np.array([0.0])]
    for lo, hi in zip(breaks[:-1], breaks[1:]):
        n = max(1, math.ceil((hi - lo) / dt - 1e-9))
        pieces.append(np.linspace(lo, hi, n + 1)[1:])
    return np.concatenate(pieces)


class _Progress:
    """A one-line progress bar on a terminal, shown once a run has taken more than a second."""

    def __init__(self, enabled):
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.start = time.monotonic()
        self.shown = False

    def update(self, frac):
        if not self.enabled or time.monotonic() - self.start < 1.0:
            return
        self.shown = True
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\rsimulating [{bar:<30}] {100 * frac:5.1f}%")
        sys.stderr.flush()

    def done(self):
        if self.shown:
            sys.stderr.write("\r" + " " * 52 + "\r")
            sys.stderr.flush()


def simulate(vehicle: Vehicle, trajectory: Trajectory, gains: Gains = PAPER_GAINS, disturbance=None,
             actuators: str = "ideal", t_end: float | None = None, dt: float = 0.01, plant: Vehicle | None = None,
             progress: bool | None = None, align_steps: bool = True) -> SimResult:
    """Track ``trajectory`` with the SMC on the plant (default: the planning ``vehicle``).

    disturbance: None, a callable of t (s) returning N, or an expression string of t.
    t_end: end time, s (default t5 + max(10 s, 20 % of t5)); dt: RK4 step, s.
    align_steps: steps land on every switching time (default). False gives a uniform grid whose
    steps straddle the switches, as a fixed-step Simulink solver would: the jump of the desired
    acceleration at t4 (by f_min/a) then shows up as a tracking error between t4 and t5.
    """
    if not isinstance(vehicle, Vehicle):
        raise ParameterError("vehicle", "a hugtot.Vehicle", vehicle)
    if not isinstance(trajectory, Trajectory):
        raise ParameterError("trajectory", "a hugtot.Trajectory (from hugtot.plan)", trajectory)
    if not isinstance(gains, Gains):
        raise ParameterError("gains", "a hugtot.Gains", gains)
    if actuators not in ("ideal", "limited"):
        raise ParameterError("actuators", "'ideal' or 'limited'", actuators)
    plant = vehicle if plant is None else plant
    if not isinstance(plant, Vehicle):
        raise ParameterError("plant", "a hugtot.Vehicle", plant)
    dt = check_number("dt", dt, +1, "s")
    t5 = trajectory.t5
    t_end = t5 + max(10.0, 0.2 * t5) if t_end is None else check_number("t_end", t_end, +1, "s")
    dist = as_function(disturbance)

    if align_steps:
        tk = _grid(trajectory, t_end, dt)
    else:
        tk = np.append(np.arange(0.0, t_end, dt), t_end)
    mids = 0.5 * (tk[1:] + tk[:-1])
    desired_k = trajectory.sample(tk)  # right limits: a step starting on a switching time uses the new segment
    desired_m = trajectory.sample(mids)
    # left limits: an aligned step ends in its own segment (unaligned: whatever segment t + h is in)
    desired_e = trajectory.sample(np.nextafter(tk[1:], -np.inf) if align_steps else tk[1:])
    a_hat, b_hat = vehicle.a, vehicle.b
    a_p, b_p = plant.a, plant.b
    g = gains
    t4 = trajectory.t4
    limited = actuators == "limited"
    fmax, fthr, cup, cdn = plant.f_max, abs(plant.f_min), plant.c_up, plant.c_down

    n = tk.size
    out = {k: np.zeros(n) for k in ("z", "w", "w_dot", "fb_cmd", "ft_cmd", "fb", "ft", "d", "s")}
    z, w = trajectory.z0, 0.0
    fb_state = 0.0  # applied buoyancy (limited mode), N
    lim = {"buoyancy_saturated_s": 0.0, "buoyancy_slew_s": 0.0, "thrust_saturated_s": 0.0}
    bar = _Progress(progress)

    def command(t, z_, w_, zd, wd, wdd):
        f, s = _blocks_py.smc_force(a_hat, b_hat, g.lam, g.phi, g.D, g.eta, a_hat, 0.0, 0.0, z_, w_, zd, wd, wdd)
        return f, s

    def split(t, f):
        return (f, 0.0) if t < t4 else (0.0, f)

    def record(i, t, z_, w_, fb_c, ft_c, fb_a, ft_a, s_, d_):
        out["z"][i], out["w"][i] = z_, w_
        out["w_dot"][i] = (fb_a + ft_a + d_ - b_p * abs(w_) * w_) / a_p
        out["fb_cmd"][i], out["ft_cmd"][i], out["fb"][i], out["ft"][i] = fb_c, ft_c, fb_a, ft_a
        out["s"][i], out["d"][i] = s_, d_

    for i in range(n):
        t = tk[i]
        zd, wd, wdd = desired_k.z[i], desired_k.w[i], desired_k.w_dot[i]
        f0, s0 = command(t, z, w, zd, wd, wdd)
        fb_c, ft_c = split(t, f0)
        d0 = float(dist(t))
        if limited:
            ft_a = min(max(ft_c, -fthr), fthr)
            fb_a = fb_state
        else:
            fb_a, ft_a = fb_c, ft_c
        record(i, t, z, w, fb_c, ft_c, fb_a, ft_a, s0, d0)
        if i == n - 1:
            break
        h = tk[i + 1] - t
        if limited:
            lim["thrust_saturated_s"] += h * (ft_a != ft_c)
            # slew toward the command, then saturate (zero-order hold over the step)
            step = min(max(fb_c - fb_state, -cdn * h), cup * h)
            lim["buoyancy_slew_s"] += h * (step != fb_c - fb_state)
            new_fb = min(max(fb_state + step, -fmax), fmax)
            lim["buoyancy_saturated_s"] += h * (new_fb != fb_state + step)
            f_hold = fb_a + ft_a

            def accel(tt, zz, ww, wz=None):
                return (f_hold + float(dist(tt)) - b_p * abs(ww) * ww) / a_p
        else:
            def accel(tt, zz, ww, des):
                f, _ = command(tt, zz, ww, *des)
                return (f + float(dist(tt)) - b_p * abs(ww) * ww) / a_p
        des0 = (zd, wd, wdd)
        desm = (desired_m.z[i], desired_m.w[i], desired_m.w_dot[i])
        des1 = (desired_e.z[i], desired_e.w[i], desired_e.w_dot[i])
        # classical RK4 on (z, w); every step lies inside one segment of the plan
        k1z, k1w = w, accel(t, z, w, des0)
        k2z, k2w = w + 0.5 * h * k1w, accel(t + 0.5 * h, z + 0.5 * h * k1z, w + 0.5 * h * k1w, desm)
        k3z, k3w = w + 0.5 * h * k2w, accel(t + 0.5 * h, z + 0.5 * h * k2z, w + 0.5 * h * k2w, desm)
        k4z, k4w = w + h * k3w, accel(t + h, z + h * k3z, w + h * k3w, des1)
        z += h / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z)
        w += h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w)
        if limited:
            fb_state = new_fb
        if i % 500 == 0:
            bar.update(i / n)
    bar.done()

    res = SimResult(tk, out["z"], out["w"], out["w_dot"], desired_k.z, desired_k.w, desired_k.w_dot, out["fb_cmd"],
                    out["ft_cmd"], out["fb"], out["ft"], out["d"], out["s"], {}, lim if limited else {})
    res.metrics = metrics(res, trajectory)
    return res


def metrics(r: SimResult, traj: Trajectory) -> dict:
    """The run's figures of merit (SI units); None where a window is empty."""
    hold = (r.t >= traj.t1) & (r.t <= traj.t3)
    after = r.t >= traj.t5
    off = np.abs(r.z - traj.z5) >= 0.01
    settle = float(r.t[np.nonzero(off)[0][-1] + 1]) if off.any() and np.nonzero(off)[0][-1] + 1 < r.t.size else (
        0.0 if not off.any() else None)
    ft = np.abs(r.f_thrust)
    impulse = float(np.sum(0.5 * (ft[1:] + ft[:-1]) * np.diff(r.t)))
    pick = lambda arr, mask, fn: float(fn(arr[mask])) if mask.any() else None  # noqa: E731
    return {
        "max_abs_ez": float(np.max(np.abs(r.z - r.z_d))),
        "max_abs_ew": float(np.max(np.abs(r.w - r.w_d))),
        "max_abs_ea": float(np.max(np.abs(r.w_dot - r.w_dot_d))),
        "buoyancy_hold_min": pick(r.f_buoyancy, hold, np.min),
        "buoyancy_hold_max": pick(r.f_buoyancy, hold, np.max),
        "thrust_after_min": pick(r.f_thrust, after, np.min),
        "thrust_after_max": pick(r.f_thrust, after, np.max),
        "final_z": float(r.z[-1]),
        "settle_time": settle,
        "thruster_impulse": impulse,
    }
