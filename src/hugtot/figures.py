"""Figures (matplotlib, the optional 'plot' extra). Axes carry units; switching times are marked."""
from __future__ import annotations

import pathlib

import numpy as np

from .errors import ParameterError


def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ParameterError("--plot", "used with matplotlib installed (pip install 'hugtot[plot]')") from None
    return plt


def _mark(ax, traj):
    for name in ("t1", "t3", "t4", "t5"):
        ax.axvline(getattr(traj, name), color="0.6", lw=0.7, ls=":")


def plan_figure(traj, path) -> pathlib.Path:
    """The paper's Figure 2: force, depth, velocity and acceleration of a plan."""
    plt = _plt()
    t = np.linspace(0.0, traj.t5 * 1.05, 2000)
    s = traj.sample(t)
    fig, axs = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    axs[0].plot(t, s.f_buoyancy, "--", label="buoyancy engine")
    axs[0].plot(t, s.f_thrust, label="thruster")
    axs[0].set_ylabel("force (N)")
    axs[0].legend(loc="best")
    for ax, y, lab in ((axs[1], s.z, "depth z (m)"), (axs[2], s.w, "heave velocity w (m/s)"),
                       (axs[3], s.w_dot, "heave acceleration (m/s$^2$)")):
        ax.plot(t, y)
        ax.set_ylabel(lab)
    axs[1].invert_yaxis()
    axs[3].set_xlabel("time t (s)")
    for ax in axs:
        _mark(ax, traj)
        ax.grid(alpha=0.3)
    fig.suptitle(f"time-optimal plan {traj.z0:g} m -> {traj.z5:g} m ({traj.regime}), arrival {traj.t5:.3f} s")
    fig.tight_layout()
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _save(fig, path):
    plt = _plt()
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def tracking_figures(res, traj, out_dir, prefix, numbers, title):
    """The paper's Figures 5-7 (or 8-10): tracking, tracking errors, control inputs of a closed-loop run."""
    plt = _plt()
    out_dir = pathlib.Path(out_dir)
    paths = []
    fig, axs = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for ax, y, yd, lab in ((axs[0], res.z, res.z_d, "depth z (m)"), (axs[1], res.w, res.w_d, "heave velocity w (m/s)"),
                           (axs[2], res.w_dot, res.w_dot_d, "heave acceleration (m/s$^2$)")):
        ax.plot(res.t, yd, "--", label="time-optimal trajectory")
        ax.plot(res.t, y, lw=0.9, label="vehicle (SMC)")
        ax.set_ylabel(lab)
        _mark(ax, traj)
        ax.grid(alpha=0.3)
    axs[0].invert_yaxis()
    axs[0].legend(loc="best")
    axs[2].set_xlabel("time t (s)")
    fig.suptitle(f"Figure {numbers[0]}: tracking {title}")
    paths.append(_save(fig, out_dir / f"fig{numbers[0]}_{prefix}tracking.png"))
    fig, axs = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for ax, y, lab in ((axs[0], res.z - res.z_d, "depth error (m)"), (axs[1], res.w - res.w_d, "velocity error (m/s)"),
                       (axs[2], res.w_dot - res.w_dot_d, "acceleration error (m/s$^2$)")):
        ax.plot(res.t, y, lw=0.9)
        ax.set_ylabel(lab)
        _mark(ax, traj)
        ax.grid(alpha=0.3)
    axs[2].set_xlabel("time t (s)")
    fig.suptitle(f"Figure {numbers[1]}: tracking errors {title}")
    paths.append(_save(fig, out_dir / f"fig{numbers[1]}_{prefix}errors.png"))
    planned = traj.sample(res.t)
    fig, axs = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    axs[0].plot(res.t, planned.f_buoyancy, "--", label="planned")
    axs[0].plot(res.t, res.f_buoyancy, lw=0.9, label="applied")
    axs[0].set_ylabel("buoyancy force (N)")
    axs[1].plot(res.t, planned.f_thrust, "--", label="planned")
    axs[1].plot(res.t, res.f_thrust, lw=0.9, label="applied")
    axs[1].set_ylabel("thruster force (N)")
    axs[1].set_xlabel("time t (s)")
    for ax in axs:
        _mark(ax, traj)
        ax.grid(alpha=0.3)
        ax.legend(loc="best")
    fig.suptitle(f"Figure {numbers[2]}: control inputs {title}")
    paths.append(_save(fig, out_dir / f"fig{numbers[2]}_{prefix}inputs.png"))
    return paths


def open_loop(vehicle, t1, t3, t4, peak, t_end, dt=1e-3):
    """Exact dynamics under a switching schedule (RK4, the brake until the velocity reaches zero)."""
    a, b = vehicle.a, vehicle.b

    def force(t, w):
        if t < t1:
            return vehicle.c_up * t
        if t < t3:
            return peak
        if t < t4:
            return vehicle.c_down * (t4 - t)
        return vehicle.f_min if w > 0 else 0.0

    ts, zs = [0.0], [0.0]
    z = w = t = 0.0
    while t < t_end:
        def acc(tt, ww):
            return (force(tt, ww) - b * abs(ww) * ww) / a
        k1 = acc(t, w)
        k2 = acc(t + dt / 2, w + dt / 2 * k1)
        k3 = acc(t + dt / 2, w + dt / 2 * k2)
        k4 = acc(t + dt, w + dt * k3)
        z += dt * (w + dt / 6 * (k1 + k2 + k3))
        w += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        w = max(w, 0.0) if t > t4 else w
        t += dt
        ts.append(t)
        zs.append(z)
    return np.array(ts), np.array(zs)


def exact_vs_paper(vehicle, z_from, z_to, path):
    """Not in the paper: the exact plan against the paper's switching times followed under the exact dynamics."""
    from .planner import plan

    plt = _plt()
    ex = plan(vehicle, z_from, z_to)
    pa = plan(vehicle, z_from, z_to, method="paper")
    t_end = max(ex.t5, pa.t5_exact_dynamics) + 2
    t = np.linspace(0, t_end, 3000)
    tp, zp = open_loop(vehicle, pa.t1, pa.t3, pa.t4, vehicle.f_max, t_end)
    s = ex.direction
    fig, axs = plt.subplots(2, 1, figsize=(7, 7))
    axs[0].plot(t, ex.sample(t).z, label=f"exact plan: stops at {ex.z5:.4f} m at {ex.t5:.3f} s")
    axs[0].plot(tp, z_from + s * zp, "--", label=f"paper's switching times: stops at {pa.z5_exact_dynamics:.4f} m "
                                                 f"at {pa.t5_exact_dynamics:.3f} s")
    axs[0].invert_yaxis()
    axs[0].set_ylabel("depth z (m)")
    axs[0].set_xlabel("time t (s)")
    axs[0].legend(loc="best")
    zoom = tp > ex.t4 - 2
    axs[1].plot(tp[zoom], z_from + s * zp[zoom], "--", label="paper's switching times, exact dynamics")
    tz = t[t > ex.t4 - 2]
    axs[1].plot(tz, ex.sample(tz).z, label="exact plan")
    axs[1].axhline(z_to, color="0.5", lw=0.7)
    axs[1].invert_yaxis()
    axs[1].set_ylabel("depth z (m)")
    axs[1].set_xlabel("time t (s)")
    axs[1].legend(loc="best")
    for ax in axs:
        ax.grid(alpha=0.3)
    fig.suptitle("exact plan vs the paper's recipe under the exact dynamics")
    return _save(fig, path)


def paper_figures(out_dir, vehicle=None, z_from=0.0, z_to=40.0):
    """Figures 2, 5-7, 8-10 of the paper and the exact-vs-paper comparison; returns the paths."""
    from .planner import plan
    from .closed_loop import simulate
    from .vehicle import PAPER_VEHICLE

    v = vehicle or PAPER_VEHICLE
    out = pathlib.Path(out_dir)
    traj = plan(v, z_from, z_to)
    paths = [plan_figure(traj, out / "fig2_plan.png")]
    r1 = simulate(v, traj)
    paths += tracking_figures(r1, traj, out, "", (5, 6, 7), "without disturbance")
    r2 = simulate(v, traj, disturbance="0.2*sin(2*t/pi)")
    paths += tracking_figures(r2, traj, out, "disturbed_", (8, 9, 10), "with d = 0.2 sin(2t/pi) N")
    paths.append(exact_vs_paper(v, z_from, z_to, out / "fig_exact_vs_paper.png"))
    return paths
