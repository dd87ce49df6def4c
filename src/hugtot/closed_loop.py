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
from .errors import HugtotError, ParameterError
from .trajectory import Trajectory
from .vehicle import Vehicle, check_number

#: the cruise, where buoyancy first spends no thrust, is farther than max(CRUISE_ZONE, CRUISE_ZONE_FRACTION of
#: the move) from the target (m; the controller's hold zone is the same, and pushes only inside it)
CRUISE_ZONE, CRUISE_ZONE_FRACTION = 1.0, 0.05


def cruise_zone(z_from: float, z_to: float) -> float:
    """How far from the target (m) the cruise ends: max(1 m, 5 % of the move)."""
    return max(CRUISE_ZONE, CRUISE_ZONE_FRACTION * abs(z_to - z_from))


#: Longest run, in integration steps (about 20 s of computing and 0.75 GB of time series): a step or an end
#: time that would need more is refused rather than left to run for hours.
MAX_STEPS = 1_000_000
DEFAULT_DT = 0.01  # s
RK4_STABLE = 2.78  # classical RK4 is stable for h * rate <= 2.785 (real negative eigenvalue)

METRIC_KEYS = ("max_abs_ez", "max_abs_ew", "max_abs_ea", "buoyancy_hold_min", "buoyancy_hold_max",
               "thrust_after_min", "thrust_after_max", "final_z", "settle_time", "thruster_impulse", "overshoot",
               "cruise_thruster_impulse")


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


class SimulationError(HugtotError, RuntimeError):
    """The closed loop left the finite numbers (diverged); the message says when and with what."""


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
    mode: np.ndarray | None = None  # the online controller's mode at each step point (MODES), else None
    d_hat: np.ndarray | None = None  # the online controller's disturbance estimate, N, else None

    @property
    def e_z(self):
        return self.z - self.z_d

    @property
    def e_w(self):
        return self.w - self.w_d


def _grid(traj: Trajectory, t_end: float, dt: float, t_start: float = 0.0, offset: float = 0.0) -> np.ndarray:
    """Step points from t_start to t_end that include every switching time (offset + t_i) exactly."""
    breaks = [t_start, t_end] + [offset + ti for ti in (traj.t1, traj.t3, traj.t4, traj.t5, traj.t2) if ti is not None]
    breaks = sorted({b for b in breaks if t_start <= b <= t_end})
    pieces = [np.array([t_start])]
    for lo, hi in zip(breaks[:-1], breaks[1:]):
        n = max(1, math.ceil((hi - lo) / dt - 1e-9))
        pieces.append(np.linspace(lo, hi, n + 1)[1:])
    return np.concatenate(pieces)


class _Progress:
    """A one-line progress bar on a terminal (stderr), shown once the work has taken more than a second."""

    def __init__(self, enabled, label: str = "simulating"):
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.label = label
        self.start = time.monotonic()
        self.width = 0

    def update(self, frac, text: str = ""):
        if not self.enabled or time.monotonic() - self.start < 1.0:
            return
        bar = "#" * int(30 * frac)
        line = f"\r{self.label} [{bar:<30}] {100 * frac:5.1f}%{' ' + text if text else ''}"
        self.width = max(self.width, len(line))
        sys.stderr.write(line)
        sys.stderr.flush()

    def done(self):
        if self.width:
            sys.stderr.write("\r" + " " * self.width + "\r")
            sys.stderr.flush()


CONTROLLERS = ("smc", "online")


def simulate(vehicle: Vehicle, trajectory: Trajectory, gains: Gains = PAPER_GAINS, disturbance=None,
             actuators: str = "ideal", t_end: float | None = None, dt: float = DEFAULT_DT, plant: Vehicle | None = None,
             progress: bool | None = None, align_steps: bool = True,
             replan_every: float | None = None, replan_policy: str = "no_later", assist: str = "none",
             controller: str | None = None, backend: str | None = None, start=None) -> SimResult:
    """Move from trajectory.z0 to trajectory.z5 on the plant (default: the planning ``vehicle``) in closed loop.

    controller: "smc" (the paper's: track ``trajectory`` with the sliding mode law) or "online" (hugtot's
    online controller, hugtot.Controller, which replans from the measured state every step; the trajectory is
    then the reference drawn beside it). The default is "online" with limited actuators and "smc" with ideal
    ones (the paper's figures). With the online controller the plant is stepped as firmware would see it:
    commands read once per step, the engine moving toward its command at most the plant's c_up, c_down and
    saturating at its f_max, its force linear over the step, the thruster holding its command (saturated at
    the plant's |f_min|); the controller is told the measured depth, velocity and the engine's force.
    assist: "none" or "thruster" (online controller only). backend: the online controller's ("numpy" or
    "c"; default the trajectory's). start: the plant's state at t = 0 for the online controller, (z m,
    w m/s, f_b N), any state, one the target cannot be reached from without overshoot included (default: the
    trajectory's start, rest at its z0 or the state it was replanned from).

    disturbance: None, a callable of t (s) returning N, or an expression string of t; a value that is not a
    finite real force at some time of the run raises ParameterError naming the disturbance and the time.
    t_end: end time, s (default t5 + max(10 s, 20 % of t5)); dt: RK4 step, s; t_end / dt at most MAX_STEPS.
    A run whose state turns non-finite (diverges) raises SimulationError with the time.
    align_steps: steps land on every switching time (default). False gives a uniform grid whose
    steps straddle the switches, as a fixed-step Simulink solver would: the jump of the desired
    acceleration at t4 (by f_min/a) then shows up as a tracking error between t4 and t5.
    replan_every: replan from the measured depth and velocity (and the buoyancy force: the engine's with
    limited actuators, the planned one with ideal ones) every so many seconds until arrival, and track the
    new plan from then on (online replanning). replan_policy "no_later" (default) accepts a new plan only
    if it arrives no later than the one being tracked (the SMC brings the vehicle back to that one
    otherwise), so replanning never delays the planned arrival; "always" takes every new plan, which
    helps when limited actuators cannot track the plan at all.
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
    controller = ("online" if actuators == "limited" else "smc") if controller is None else controller
    if controller not in CONTROLLERS:
        raise ParameterError("controller", "one of " + ", ".join(repr(c) for c in CONTROLLERS), controller)
    if controller == "smc" and assist != "none":
        raise ParameterError("assist", "'none' with the SMC (assist is the online controller's)", assist)
    dt, t_end = _check_steps(dt, t_end, trajectory.t5)
    dist = as_function(disturbance)
    if controller == "online":
        if actuators != "limited":
            raise ParameterError("actuators", "'limited' with the online controller (it is built for real "
                                              "actuators; ideal ones are the paper's SMC case)", actuators)
        if replan_every is not None:
            raise ParameterError("replan_every", "None with the online controller (it replans every step)",
                                 replan_every)
        start = _check_start(trajectory, start)
        return _simulate_online(vehicle, trajectory, gains, dist, disturbance, t_end, dt, plant, assist,
                                backend or trajectory.backend, progress, start)
    if start is not None:
        raise ParameterError("start", "None with the SMC (it tracks the trajectory from its start)", start)
    _check_stable_step(dt, vehicle, gains)

    if replan_every is not None:
        replan_every = check_number("replan_every", replan_every, +1, "s")
        if replan_every < dt:  # more often than every step would only shrink the steps (and never end)
            raise ParameterError("replan_every", f"at least the integration step dt = {dt:g} s", replan_every)
        from .planner import plan as _plan
    if replan_policy not in ("no_later", "always"):
        raise ParameterError("replan_policy", "'no_later' or 'always'", replan_policy)
    a_hat, b_hat = vehicle.a, vehicle.b
    a_p, b_p = plant.a, plant.b
    g = gains
    limited = actuators == "limited"
    # the plant's damping rate per unit speed that the controller does not cancel (ideal actuators cancel b_hat)
    damping = 2.0 * abs(b_p - (0.0 if limited else b_hat)) / a_p
    fmax, fthr, cup, cdn = plant.f_max, abs(plant.f_min), plant.c_up, plant.c_down
    rows = []  # (t, z, w, w_dot, z_d, w_d, w_dot_d, fb_cmd, ft_cmd, fb, ft, d, s) at every step point
    z, w = trajectory.z0, 0.0
    fb_state = 0.0  # applied buoyancy (limited mode), N
    lim = {"buoyancy_saturated_s": 0.0, "buoyancy_slew_s": 0.0, "thrust_saturated_s": 0.0}
    bar = _Progress(progress)
    current, offset, replans = trajectory, 0.0, 0
    t_from = 0.0
    next_replan = replan_every if replan_every is not None else math.inf

    def command(z_, w_, zd, wd, wdd):
        return _blocks_py.smc_force(a_hat, b_hat, g.lam, g.phi, g.D, g.eta, a_hat, 0.0, 0.0, z_, w_, zd, wd, wdd)

    while True:
        # one stretch: until the next replanning (or the end), on a grid through the current plan's switches
        t_to = min(next_replan, t_end)
        # the grid in the plan's own time, so that its switching times are hit exactly
        if align_steps:
            local = _grid(current, t_to - offset, dt, t_from - offset)
        else:
            local = np.append(np.arange(t_from, t_to, dt), t_to) - offset
        tk = offset + local
        mids = 0.5 * (local[1:] + local[:-1])
        ends = np.nextafter(local[1:], -np.inf) if align_steps else local[1:]
        # right limits at the step points, left limits at the step ends: every aligned step lies in one segment
        ref_k, ref_m, ref_e = (np.array(current.sample(grid)) for grid in (local, mids, ends))
        for i in range(tk.size - 1):
            t = tk[i]
            zd, wd, wdd = ref_k[0][i], ref_k[1][i], ref_k[2][i]
            f0, s0 = command(z, w, zd, wd, wdd)
            fb_c, ft_c = (f0, 0.0) if local[i] < current.t4 else (0.0, f0)
            d0 = float(dist(t))
            if limited:
                ft_a = min(max(ft_c, -fthr), fthr)
                fb_a = fb_state
            else:
                fb_a, ft_a = fb_c, ft_c
            rows.append((t, z, w, (fb_a + ft_a + d0 - b_p * abs(w) * w) / a_p, zd, wd, wdd, fb_c, ft_c, fb_a, ft_a, d0,
                         s0))
            h = tk[i + 1] - t
            if limited:
                lim["thrust_saturated_s"] += h * (ft_a != ft_c)
                # slew toward the command, then saturate (zero-order hold over the step)
                step = min(max(fb_c - fb_state, -cdn * h), cup * h)
                lim["buoyancy_slew_s"] += h * (step != fb_c - fb_state)
                new_fb = min(max(fb_state + step, -fmax), fmax)
                lim["buoyancy_saturated_s"] += h * (new_fb != fb_state + step)
                f_hold = fb_a + ft_a

                def accel(tt, zz, ww, des):
                    return (f_hold + float(dist(tt)) - b_p * abs(ww) * ww) / a_p
            else:
                def accel(tt, zz, ww, des):
                    f, _ = command(zz, ww, *des)
                    return (f + float(dist(tt)) - b_p * abs(ww) * ww) / a_p
            des0 = (zd, wd, wdd)
            desm = (ref_m[0][i], ref_m[1][i], ref_m[2][i])
            des1 = (ref_e[0][i], ref_e[1][i], ref_e[2][i])
            # classical RK4 on (z, w); every step lies inside one segment of the plan
            k1z, k1w = w, accel(t, z, w, des0)
            k2z, k2w = w + 0.5 * h * k1w, accel(t + 0.5 * h, z + 0.5 * h * k1z, w + 0.5 * h * k1w, desm)
            k3z, k3w = w + 0.5 * h * k2w, accel(t + 0.5 * h, z + 0.5 * h * k2z, w + 0.5 * h * k2w, desm)
            k4z, k4w = w + h * k3w, accel(t + h, z + h * k3z, w + h * k3w, des1)
            z += h / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z)
            w += h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w)
            if not (math.isfinite(z) and math.isfinite(w)) or damping * abs(w) * h > RK4_STABLE:
                _diverged(t, h, disturbance, d0)
            if limited:
                fb_state = new_fb
            if len(rows) % 500 == 0:
                bar.update(t / t_end)
        t_from = tk[-1]
        if t_from >= t_end:
            zd, wd, wdd = ref_k[0][-1], ref_k[1][-1], ref_k[2][-1]
            f0, s0 = command(z, w, zd, wd, wdd)
            fb_c, ft_c = (f0, 0.0) if local[-1] < current.t4 else (0.0, f0)
            fb_a, ft_a = (fb_state, min(max(ft_c, -fthr), fthr)) if limited else (fb_c, ft_c)
            d0 = float(dist(t_from))
            rows.append((t_from, z, w, (fb_a + ft_a + d0 - b_p * abs(w) * w) / a_p, zd, wd, wdd, fb_c, ft_c, fb_a, ft_a,
                         d0, s0))
            break
        # replan from the measured depth and velocity and the buoyancy force: the engine's real one when it is
        # rate-limited, the planned one with ideal actuators (whose command may leave 0..f_max)
        next_replan += replan_every
        if t_from < offset + current.t5:
            f_now = fb_state if limited else float(ref_k[3][-1])
            try:
                new = _plan(vehicle, (z, w, f_now), trajectory.z5, backend=trajectory.backend)
            except HugtotError:
                new = None  # e.g. pushed past its minimum stopping distance: keep tracking the old plan
            # "no_later": a new plan that would arrive later than the tracked one is refused (the SMC brings
            # the vehicle back to the tracked one), so replanning never delays the planned arrival
            if new is not None and (replan_policy == "always" or t_from + new.t5 <= offset + current.t5):
                current, offset, replans = new, t_from, replans + 1
    bar.done()
    cols = np.array(rows).T
    res = SimResult(*cols, {}, lim if limited else {})
    res.metrics = metrics(res, trajectory)
    if replan_every is not None:
        res.limits["replans"] = replans
    return res


def _check_start(trajectory: Trajectory, start) -> tuple[float, float, float]:
    if start is None:
        return tuple(trajectory.start) if trajectory.start is not None else (trajectory.z0, 0.0, 0.0)
    if not isinstance(start, (tuple, list)) or len(start) != 3:
        raise ParameterError("start", "(z in m, w in m/s, f_b in N)", start)
    return (check_number("start.z", start[0], 0, "m"), check_number("start.w", start[1], 0, "m/s"),
            check_number("start.f_b", start[2], 0, "N"))


def _simulate_online(vehicle, trajectory, gains, dist, disturbance, t_end, dt, plant, assist, backend, progress,
                     start):
    """The online controller against the plant, step by step (the plant of tests/c/closed_loop.c)."""
    from .controller import MODES, Controller

    ctl = Controller(vehicle, trajectory.z5, gains, assist, backend=backend)
    a_p, b_p = plant.a, plant.b
    fmax, fthr, cup, cdn = plant.f_max, abs(plant.f_min), plant.c_up, plant.c_down
    n = math.ceil(t_end / dt - 1e-9)
    t_grid = np.arange(n + 1) * dt
    ref = np.array(trajectory.sample(t_grid))
    rows = []
    modes, d_hats = [], []
    lim = {"buoyancy_saturated_s": 0.0, "buoyancy_slew_s": 0.0, "thrust_saturated_s": 0.0}
    z, w, fb = start
    if abs(fb) > plant.f_max:
        raise ParameterError("start.f_b", f"within the plant's +-f_max = {plant.f_max:g} N", fb)
    bar = _Progress(progress)

    def accel(tt, ww, f):
        return (f + float(dist(tt)) - b_p * abs(ww) * ww) / a_p

    for k in range(n + 1):
        t = float(t_grid[k])
        fb_c, ft_c = ctl.step(t, z, w, fb)
        ft = min(max(ft_c, -fthr), fthr)
        d0 = float(dist(t))
        rows.append((t, z, w, (fb + ft + d0 - b_p * abs(w) * w) / a_p, ref[0][k], ref[1][k], ref[2][k], fb_c, ft_c,
                     fb, ft, d0, math.nan))
        st = ctl.state
        modes.append(st["mode"])
        d_hats.append(st["d_hat"])
        if k == n:
            break
        h = dt
        step = min(max(fb_c - fb, -cdn * h), cup * h)
        fb1 = min(max(fb + step, -fmax), fmax)
        lim["thrust_saturated_s"] += h * (ft != ft_c)
        lim["buoyancy_slew_s"] += h * (step != fb_c - fb)
        lim["buoyancy_saturated_s"] += h * (fb1 != fb + step)
        fm = 0.5 * (fb + fb1)
        # classical RK4, the engine's force linear over the step, the thrust held
        k1z, k1w = w, accel(t, w, fb + ft)
        k2z = w + 0.5 * h * k1w
        k2w = accel(t + 0.5 * h, k2z, fm + ft)
        k3z = w + 0.5 * h * k2w
        k3w = accel(t + 0.5 * h, k3z, fm + ft)
        k4z = w + h * k3w
        k4w = accel(t + h, k4z, fb1 + ft)
        z += h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z)
        w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w)
        fb = fb1
        if not (math.isfinite(z) and math.isfinite(w)) or 2.0 * b_p * abs(w) * h / a_p > RK4_STABLE:
            _diverged(t, h, disturbance, d0)
        if k % 500 == 0:
            bar.update(t / t_end)
    bar.done()
    cols = np.array(rows).T
    res = SimResult(*cols, {}, lim, mode=np.array([MODES[int(m)] for m in modes]), d_hat=np.array(d_hats))
    res.metrics = metrics(res, trajectory)
    return res


def _check_steps(dt, t_end, t5: float) -> tuple[float, float]:
    """dt and t_end (default t5 + max(10 s, 20 %)) checked: positive, finite, at most MAX_STEPS steps."""
    dt = check_number("dt", dt, +1, "s")
    default_end = t5 + max(10.0, 0.2 * t5)
    end = default_end if t_end is None else check_number("t_end", t_end, +1, "s")
    if end / dt > MAX_STEPS:
        if t_end is not None and end > default_end:  # a long run: the end time is what is out of bounds
            raise ParameterError("t_end", f"at most {MAX_STEPS:,} steps of dt = {dt:g} s, i.e. <= {MAX_STEPS * dt:.6g} s",
                                 t_end)
        raise ParameterError("dt", f"at least t_end / {MAX_STEPS:,} = {end / MAX_STEPS:.6g} s for t_end = {end:.6g} s "
                                   f"(at most {MAX_STEPS:,} integration steps)", dt)
    return dt, end


def _check_stable_step(dt: float, vehicle: Vehicle, g: Gains) -> None:
    """dt within classical RK4's stability limit for the sliding mode loop.

    Inside the boundary layer the tracking error obeys e'' + (lam + k) e' + lam k e = 0 with
    k = K / (a phi), K = D + eta a (eqs. 71-73): rates lam and k, both to be resolved by the step.
    """
    k = (g.D + g.eta * vehicle.a) / (vehicle.a * g.phi)
    limit = RK4_STABLE / max(g.lam, k)
    if dt > limit:
        raise ParameterError("dt", f"at most {limit:.4g} s for these gains and vehicle (RK4 stability of the sliding mode "
                                   f"loop: dt * max(lambda, K/(a phi)) <= {RK4_STABLE})", dt)


def _diverged(t: float, h: float, disturbance, d: float):
    cause = f"the disturbance {disturbance!r} (d = {d:.3g} N there)" if isinstance(disturbance, str) else (
        f"d = {d:.3g} N" if disturbance is not None else "no disturbance")
    raise SimulationError(f"the closed loop diverged in the step from t = {t:.9g} s (dt = {h:.3g} s, {cause}): "
                          f"the state is no longer finite or too fast for the step; try a smaller dt or a bounded "
                          f"disturbance")


def metrics(r: SimResult, traj: Trajectory) -> dict:
    """The run's figures of merit (SI units); None where a window is empty."""
    hold = (r.t >= traj.t1) & (r.t <= traj.t3)
    after = r.t >= traj.t5
    off = np.abs(r.z - traj.z5) > 0.01  # settled: within 1 cm from then on
    settle = float(r.t[np.nonzero(off)[0][-1] + 1]) if off.any() and np.nonzero(off)[0][-1] + 1 < r.t.size else (
        0.0 if not off.any() else None)
    ft = np.abs(r.f_thrust)
    # limited actuators hold each step's thrust over the step (zero-order hold): the impulse is the sum of the
    # rectangles, exactly; ideal ones apply a continuous force: the trapezoid rule
    held = bool(r.limits)
    impulse = float(np.sum(ft[:-1] * np.diff(r.t)) if held else np.sum(0.5 * (ft[1:] + ft[:-1]) * np.diff(r.t)))
    # the thrust of each step (held over it with limited actuators) while farther than the cruise zone
    s = 1.0 if traj.z5 >= traj.z0 else -1.0
    far = np.abs(r.z[:-1] - traj.z5) > cruise_zone(traj.z0, traj.z5)
    cruise = float(np.sum(ft[:-1][far] * np.diff(r.t)[far]))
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
        "overshoot": max(0.0, float(np.max(s * (r.z - traj.z5)))),
        "cruise_thruster_impulse": cruise,
    }
