"""Figures (matplotlib, the optional 'plot' extra) that explain themselves.

Every axis carries its unit; the switching times are drawn and labelled t1..t5 (t2 for the paper's
recipe); force panels show the actuator limits (f_max for the buoyancy engine, f_min for the
thruster, mirrored for an ascent); a quantity keeps its colour in every panel of a figure; closed-loop
figures show the disturbance and the sliding variable s with its boundary layer +-phi.
"""
from __future__ import annotations

import pathlib
import sys

import numpy as np

from .errors import ParameterError

# one colour per curve, the same in every panel
PLANNED = dict(color="C0", ls="--", lw=1.4)  # the time-optimal plan (the reference)
VEHICLE = dict(color="C1", ls="-", lw=0.9)  # the vehicle in closed loop
COMMAND = dict(color="C2", ls="-", lw=0.7, alpha=0.8)  # the controller's command
LIMIT = dict(ls="-.", lw=1.0)  # actuator limits: red, or the colour of the actuator's force where both share a panel
SWITCH = dict(color="0.55", lw=0.7, ls=":")  # switching times


def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ParameterError("--plot", "used with matplotlib installed (pip install 'hugtot[plot]')") from None
    return plt


def _save(fig, path):
    """Write the figure as PNG to path ('-': stdout); returns the path."""
    plt = _plt()
    fig.tight_layout()
    if str(path) == "-":
        fig.savefig(sys.stdout.buffer, format="png", dpi=110)
        sys.stdout.buffer.flush()
    else:
        path = pathlib.Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def switching_times(traj, offset=0.0) -> list[tuple[str, float]]:
    """(label, time in s) of the plan's switching times, t1..t5 and the paper's t2."""
    names = ("t1", "t2", "t3", "t4", "t5") if traj.method == "paper" else ("t1", "t3", "t4", "t5")
    return [(n, offset + getattr(traj, n)) for n in names]


def mark_switches(ax, traj, label=True, offset=0.0):
    """Vertical lines at the switching times; on the top panel, labels t1..t5 above the axes.

    Coinciding times share a label ("t1=t3" for a peak move); close ones are staggered in height.
    """
    times = switching_times(traj, offset)
    for _, t in times:
        ax.axvline(t, **SWITCH)
    if not label:
        return
    lo, hi = ax.get_xlim()
    span = max(hi - lo, 1e-300)
    groups = []
    for name, t in sorted(times, key=lambda nt: nt[1]):
        if groups and abs(t - groups[-1][1]) <= 1e-9 * span:
            groups[-1][0].append(name)
        else:
            groups.append(([name], t))
    last, level = -np.inf, 0
    for names, t in groups:
        level = level + 1 if t - last < 0.04 * span else 0
        last = t
        ax.annotate("=".join(names), (t, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 2 + 9 * (level % 2)),
                    textcoords="offset points", ha="center", va="bottom", fontsize=8, color="0.3")


def force_limits(ax, traj, which, data=None, color="C3", exceeded=None):
    """The actuator limit of this panel ('buoyancy': f_max, 'thrust': f_min), mirrored for an ascent.

    A limit far outside the data (e.g. f_min = -10 N against a 0.2 N disturbance) is stated, not drawn.
    """
    v, s = traj.vehicle, (traj.direction or 1)
    own, name = (v.f_max, "f_max") if which == "buoyancy" else (v.f_min, "f_min")
    value = s * own
    text = f"{'buoyancy engine' if which == 'buoyancy' else 'thruster'} limit {name} = {own:g} N"
    if s < 0:
        text += f" (ascent: at {value:g} N)"
    if exceeded is not None and np.max(np.abs(exceeded)) > abs(value) * (1 + 1e-9):
        text += " - exceeded: ideal actuators"
    style = {**LIMIT, "color": color}
    if data is not None and np.size(data):
        extent = max(np.ptp(data), np.max(np.abs(data)), 1e-300)
        if abs(value) > 4 * extent:
            ax.text(0.99, 0.04, text + ", off scale", transform=ax.transAxes, ha="right", va="bottom", fontsize=7,
                    color=style["color"])
            return
    ax.axhline(value, label=text, **style)


def plan_figure(traj, path) -> pathlib.Path:
    """The paper's Figure 2: force with the actuator limits, depth, velocity and acceleration of a plan."""
    plt = _plt()
    t = np.linspace(0.0, max(traj.t5, 1e-9) * 1.05, 2000)
    s = traj.sample(t)
    fig, axs = plt.subplots(4, 1, figsize=(7.5, 9.5), sharex=True)
    axs[0].plot(t, s.f_buoyancy, color="C0", label="buoyancy engine f_b")
    axs[0].plot(t, s.f_thrust, color="C1", label="thruster f_t")
    force_limits(axs[0], traj, "buoyancy", color="C0")
    force_limits(axs[0], traj, "thrust", color="C1")
    axs[0].set_ylabel("force (N)")
    axs[0].legend(loc="best", fontsize=8)
    for ax, y, lab in ((axs[1], s.z, "depth z (m), down"), (axs[2], s.w, "heave velocity w (m/s)"),
                       (axs[3], s.w_dot, "heave acceleration (m/s$^2$)")):
        ax.plot(t, y, color="k", lw=1.1)
        ax.set_ylabel(lab)
    axs[1].invert_yaxis()
    axs[3].set_xlabel("time t (s)")
    axs[3].set_xlim(t[0], t[-1])
    for i, ax in enumerate(axs):
        mark_switches(ax, traj, label=i == 0)
        ax.grid(alpha=0.3)
    name = f", vehicle {traj.vehicle.name}" if traj.vehicle.name else ""
    fig.suptitle(f"time-optimal plan {traj.z0:g} m -> {traj.z5:g} m ({traj.regime}{name}), arrival t5 = "
                 f"{traj.t5:.3f} s", fontsize=11)
    return _save(fig, path)


def _tracking_panels(axs, res, traj):
    for ax, y, yd, lab in ((axs[0], res.z, res.z_d, "depth z (m), down"),
                           (axs[1], res.w, res.w_d, "heave velocity w (m/s)")):
        ax.plot(res.t, yd, label="time-optimal plan", **PLANNED)
        ax.plot(res.t, y, label="vehicle (online controller)" if res.mode is not None else "vehicle (SMC)", **VEHICLE)
        ax.set_ylabel(lab)
    axs[0].invert_yaxis()
    axs[0].legend(loc="best", fontsize=8)


def _input_panel(ax, res, traj, planned, which):
    y, cmd, ref = ((res.f_buoyancy, res.f_buoyancy_cmd, planned.f_buoyancy) if which == "buoyancy" else
                   (res.f_thrust, res.f_thrust_cmd, planned.f_thrust))
    ax.plot(res.t, ref, label="planned", **PLANNED)
    if not np.array_equal(cmd, y):  # limited actuators: the command differs from what is applied
        ax.plot(res.t, cmd, label="commanded", **COMMAND)
    ax.plot(res.t, y, label="applied", **VEHICLE)
    force_limits(ax, traj, which, data=np.concatenate([y, ref]), exceeded=y)
    ax.set_ylabel(f"{'buoyancy' if which == 'buoyancy' else 'thruster'} force (N)")
    ax.legend(loc="best", fontsize=7)


def _disturbance_panel(ax, res):
    ax.plot(res.t, res.d, color="C4", lw=0.9)
    ax.set_ylabel("disturbance d (N)")
    if not np.any(res.d):
        ax.text(0.5, 0.5, "no disturbance (d = 0)", transform=ax.transAxes, ha="center", va="center", fontsize=8)


def _sliding_panel(ax, res, phi):
    if res.mode is not None:  # the online controller has no sliding variable: its disturbance estimate instead
        ax.plot(res.t, res.d, color="C4", lw=0.9, label="disturbance d")
        ax.plot(res.t, res.d_hat, color="C5", lw=0.9, label="estimate d_hat (current, swell and model error)")
        ax.set_ylabel("force (N)")
        ax.legend(loc="best", fontsize=7)
        return
    ax.plot(res.t, res.s, color="C5", lw=0.9, label="s = (w - w_d) + lambda (z - z_d)")
    if phi is not None:
        for sign in (1, -1):
            ax.axhline(sign * phi, color="0.4", lw=0.7, ls="--", label="boundary layer +-phi" if sign > 0 else None)
        span = np.max(np.abs(res.s)) if res.s.size else 0.0
        if span < 0.05 * phi:  # s far inside the layer: show s, say where the layer is
            ax.set_ylim(-2 * span - 1e-300, 2 * span + 1e-300)
            ax.text(0.99, 0.04, f"boundary layer +-phi = +-{phi:g} m/s (off scale)", transform=ax.transAxes,
                    ha="right", va="bottom", fontsize=7)
    ax.set_ylabel("sliding variable s (m/s)")
    ax.legend(loc="best", fontsize=7)


def tracking_figures(res, traj, out_dir, prefix, numbers, title, phi=None):
    """The paper's Figures 5-7 (or 8-10): tracking; tracking errors and s; control inputs and the disturbance."""
    plt = _plt()
    out_dir = pathlib.Path(out_dir)
    paths = []
    fig, axs = plt.subplots(3, 1, figsize=(7.5, 8.5), sharex=True)
    _tracking_panels(axs, res, traj)
    axs[2].plot(res.t, res.w_dot_d, label="time-optimal plan", **PLANNED)
    axs[2].plot(res.t, res.w_dot, label="vehicle (SMC)", **VEHICLE)
    axs[2].set_ylabel("heave acceleration (m/s$^2$)")
    paths.append(_finish(fig, axs, traj, f"Figure {numbers[0]}: tracking {title}",
                         out_dir / f"fig{numbers[0]}_{prefix}tracking.png"))

    fig, axs = plt.subplots(4, 1, figsize=(7.5, 10), sharex=True)
    for ax, y, lab in ((axs[0], res.z - res.z_d, "depth error z - z_d (m)"),
                       (axs[1], res.w - res.w_d, "velocity error w - w_d (m/s)"),
                       (axs[2], res.w_dot - res.w_dot_d, "acceleration error (m/s$^2$)")):
        ax.plot(res.t, y, **VEHICLE)
        ax.set_ylabel(lab)
    _sliding_panel(axs[3], res, phi)
    paths.append(_finish(fig, axs, traj, f"Figure {numbers[1]}: tracking errors and sliding variable {title}",
                         out_dir / f"fig{numbers[1]}_{prefix}errors.png"))

    planned = traj.sample(res.t)
    fig, axs = plt.subplots(3, 1, figsize=(7.5, 8.5), sharex=True)
    _input_panel(axs[0], res, traj, planned, "buoyancy")
    _input_panel(axs[1], res, traj, planned, "thrust")
    _disturbance_panel(axs[2], res)
    paths.append(_finish(fig, axs, traj, f"Figure {numbers[2]}: control inputs and disturbance {title}",
                         out_dir / f"fig{numbers[2]}_{prefix}inputs.png"))
    return paths


def simulation_figure(res, traj, path, title, phi=None) -> pathlib.Path:
    """One figure of a closed-loop run: tracking, errors, both inputs with their limits, the disturbance and s."""
    plt = _plt()
    fig, axs = plt.subplots(4, 2, figsize=(12, 10), sharex=True)
    _tracking_panels(axs[0], res, traj)
    for ax, y, lab in ((axs[1][0], res.z - res.z_d, "depth error z - z_d (m)"),
                       (axs[1][1], res.w - res.w_d, "velocity error w - w_d (m/s)")):
        ax.plot(res.t, y, **VEHICLE)
        ax.set_ylabel(lab)
    planned = traj.sample(res.t)
    _input_panel(axs[2][0], res, traj, planned, "buoyancy")
    _input_panel(axs[2][1], res, traj, planned, "thrust")
    _disturbance_panel(axs[3][0], res)
    _sliding_panel(axs[3][1], res, phi)
    return _finish(fig, axs.T.ravel(), traj, f"closed loop {traj.z0:g} m -> {traj.z5:g} m: {title}", path,
                   top=(axs[0][0], axs[0][1]))


def _finish(fig, axs, traj, title, path, top=None):
    axs = list(axs)
    top = top or (axs[0],)
    for ax in axs:
        ax.grid(alpha=0.3)
        ax.set_xlim(axs[0].get_xlim())
    for ax in axs:
        mark_switches(ax, traj, label=ax in top)
    for ax in axs:
        if ax.get_subplotspec().is_last_row():
            ax.set_xlabel("time t (s)")
    fig.suptitle(title, fontsize=11)
    return _save(fig, path)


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
    exact = dict(color="C0", ls="-", lw=1.3)  # the same two colours in both panels
    paper = dict(color="C1", ls="--", lw=1.3)
    fig, axs = plt.subplots(2, 1, figsize=(7.5, 7.5))
    axs[0].plot(t, ex.sample(t).z, label=f"exact plan: stops at {ex.z5:.4f} m at {ex.t5:.3f} s", **exact)
    axs[0].plot(tp, z_from + s * zp, label=f"paper's switching times: stops at {pa.z5_exact_dynamics:.4f} m "
                                           f"at {pa.t5_exact_dynamics:.3f} s", **paper)
    axs[0].set_xlim(0, t_end)
    mark_switches(axs[0], ex)
    zoom = tp > ex.t4 - 2
    tz = t[t > ex.t4 - 2]
    axs[1].plot(tz, ex.sample(tz).z, label="exact plan", **exact)
    axs[1].plot(tp[zoom], z_from + s * zp[zoom], label="paper's switching times, exact dynamics", **paper)
    axs[1].axhline(z_to, color="0.5", lw=0.7)
    axs[1].annotate(f"target {z_to:g} m", (tz[0], z_to), xytext=(2, -10), textcoords="offset points", fontsize=8,
                    color="0.4")
    axs[1].set_xlim(tz[0], t_end)
    # the switching times of both, in their colours: the paper's t4 and where its plan really stops
    for level, (style, marks) in enumerate(((exact, (("t4", ex.t4), ("t5", ex.t5))),
                                            (paper, (("t4", pa.t4), ("stop", pa.t5_exact_dynamics))))):
        for name, tt in marks:
            axs[1].axvline(tt, color=style["color"], lw=0.7, ls=":")
            axs[1].annotate(name, (tt, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 2 + 10 * level),
                            textcoords="offset points", ha="center", va="bottom", fontsize=8, color=style["color"])
    for ax in axs:
        ax.invert_yaxis()
        ax.set_xlabel("time t (s)")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("depth z (m), down")
    axs[1].set_ylabel("depth z (m), down: zoom on the arrival")
    fig.suptitle("exact plan vs the paper's recipe under the exact dynamics", fontsize=11)
    return _save(fig, path)


def limited_figure(path, vehicle=None, z_from=0.0, z_to=40.0, disturbance="0.2*sin(2*t/pi)") -> pathlib.Path:
    """The paper's SMC and the online controller with limited actuators, side by side: the same move, swell and
    engine (rate and force limits drawn); the SMC asks for what the engine cannot give and overshoots."""
    from .closed_loop import simulate
    from .planner import plan
    from .vehicle import PAPER_VEHICLE

    plt = _plt()
    v = vehicle or PAPER_VEHICLE
    traj = plan(v, z_from, z_to)
    runs = {"paper's SMC": simulate(v, traj, disturbance=disturbance, actuators="limited", controller="smc"),
            "online controller": simulate(v, traj, disturbance=disturbance, actuators="limited")}
    t_end = min(r.t[-1] for r in runs.values())
    fig, axs = plt.subplots(4, 1, figsize=(7.5, 10.5), sharex=True)
    styles = {"paper's SMC": {"color": "C1", "lw": 1.1}, "online controller": {"color": "C0", "lw": 1.1}}
    axs[0].plot(runs["online controller"].t, runs["online controller"].z_d, label="time-optimal plan", **PLANNED)
    for name, r in runs.items():
        k = r.t <= t_end
        m = r.metrics
        settle = "never within 1 cm" if m["settle_time"] is None else f"settles at {m['settle_time']:.1f} s"
        axs[0].plot(r.t[k], r.z[k], label=f"{name}: overshoot {m['overshoot'] * 100:.1f} cm, {settle}", **styles[name])
        axs[1].plot(r.t[k], r.z[k] - traj.z5, **styles[name])
        axs[2].plot(r.t[k], r.f_buoyancy_cmd[k], ls=":", color=styles[name]["color"], lw=0.9,
                    label=f"{name}, commanded")
        axs[2].plot(r.t[k], r.f_buoyancy[k], label=f"{name}, applied", **styles[name])
        axs[3].plot(r.t[k], r.f_thrust[k], label=name, **styles[name])
    axs[0].invert_yaxis()
    axs[0].set_ylabel("depth z (m), down")
    axs[0].legend(loc="best", fontsize=7)
    axs[1].axhspan(-0.01, 0.01, color="0.85", label="settled: within 1 cm")
    axs[1].set_ylim(-0.6, 0.6)
    axs[1].set_ylabel(f"z - {traj.z5:g} m (m)")
    axs[1].legend(loc="lower right", fontsize=7)
    for sign in (1, -1):
        axs[2].axhline(sign * v.f_max, label="engine limit +-f_max" if sign > 0 else None, **{**LIMIT, "color": "C3"})
        axs[3].axhline(sign * v.f_min, label="thruster limit +-|f_min|" if sign > 0 else None,
                       **{**LIMIT, "color": "C3"})
    axs[2].set_ylabel("buoyancy force (N)")
    axs[2].legend(loc="lower center", fontsize=7)
    axs[2].text(0.01, 0.92, f"engine rate limits c_up = {v.c_up:g} N/s, c_down = {v.c_down:g} N/s",
                transform=axs[2].transAxes, fontsize=7)
    axs[3].set_ylabel("thruster force (N)")
    axs[3].legend(loc="best", fontsize=7)
    return _finish(fig, axs, traj, f"limited actuators, d = {disturbance} N: the paper's SMC beside the online "
                                   f"controller", path)


def paper_figures(out_dir, vehicle=None, z_from=0.0, z_to=40.0):
    """Figures 2, 5-7, 8-10 of the paper and the exact-vs-paper comparison; returns the paths."""
    from .closed_loop import PAPER_GAINS, simulate
    from .planner import plan
    from .vehicle import PAPER_VEHICLE

    v = vehicle or PAPER_VEHICLE
    out = pathlib.Path(out_dir)
    traj = plan(v, z_from, z_to)
    paths = [plan_figure(traj, out / "fig2_plan.png")]
    r1 = simulate(v, traj)
    paths += tracking_figures(r1, traj, out, "", (5, 6, 7), "without disturbance", phi=PAPER_GAINS.phi)
    r2 = simulate(v, traj, disturbance="0.2*sin(2*t/pi)")
    paths += tracking_figures(r2, traj, out, "disturbed_", (8, 9, 10), "with d = 0.2 sin(2t/pi) N",
                              phi=PAPER_GAINS.phi)
    paths.append(exact_vs_paper(v, z_from, z_to, out / "fig_exact_vs_paper.png"))
    paths.append(limited_figure(out / "fig_limited_smc_vs_online.png", v, z_from, z_to))
    return paths


# ----------------------------------------------------------------------------------------------- campaigns
CAMPAIGN_AXES = (("a", "error of a (%)"), ("b", "error of b (%)"), ("f_max", "error of the engine's f_max (%)"),
                 ("c_up", "error of the rising rate c_up (%)"), ("c_down", "error of the falling rate c_down (%)"))


def campaign_figures(result, out_dir) -> list[pathlib.Path]:
    """A campaign's three figures in out_dir: the settle ratio's histogram (campaign_settle_ratio.png), its
    scatter against each dispersion (campaign_dispersions.png) and the worst run's time series, rerun with
    hugtot.simulate (campaign_worst_run.png); returns the paths."""
    out = pathlib.Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ParameterError("--plot", "a directory for the campaign's figures", str(out_dir))
    return [_campaign_histogram(result, out / "campaign_settle_ratio.png"),
            _campaign_scatter(result, out / "campaign_dispersions.png"),
            _campaign_worst(result, out / "campaign_worst_run.png")]


def _campaign_title(result) -> str:
    s = result.summary
    return (f"{s['runs']} runs, {s['z_from']:g} m -> {s['z_to']:g} m, assist {s['assist']}, seed {s['seed']}: "
            f"{100 * s['settled_share']:.1f} % settled, {100 * s['holds_share']:.1f} % hold every bar")


def _campaign_histogram(result, path):
    plt = _plt()
    s = result.summary
    ratios = np.array([r["settle_ratio"] for r in result.runs if r["settle_ratio"] is not None])
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    if ratios.size:
        ax.hist(ratios, bins=min(60, max(10, ratios.size // 10)), color="C0", alpha=0.8,
                label=f"settled runs ({ratios.size}); p50 {np.percentile(ratios, 50):.3f}, p95 "
                      f"{np.percentile(ratios, 95):.3f}, max {ratios.max():.3f}")
    ax.axvline(1.0, color="0.3", lw=1.0, ls=":", label="the reference's arrival")
    ax.axvline(s["bar"], color="C3", lw=1.2, ls="-.", label=f"the bar, {s['bar']:g} x reference")
    unsettled = s["runs"] - ratios.size
    if unsettled:
        ax.text(0.99, 0.95, f"{unsettled} run(s) never settled", transform=ax.transAxes, ha="right", color="C3")
    ax.set_xlabel("settle time / reference t5 (1)")
    ax.set_ylabel("runs")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(_campaign_title(result), fontsize=8)
    return _save(fig, path)


def _campaign_scatter(result, path):
    plt = _plt()
    s = result.summary
    fig, axs = plt.subplots(2, 3, figsize=(10.5, 6.5), sharey=True)
    ratio = np.array([r["settle_ratio"] if r["settle_ratio"] is not None else np.nan for r in result.runs])
    holds = np.array([r["holds"] for r in result.runs])
    top = np.nanmax(ratio) if np.isfinite(ratio).any() else s["bar"]
    shown = np.where(np.isfinite(ratio), ratio, 1.05 * max(top, s["bar"]))  # unsettled: drawn above the rest
    columns = [(100.0 * np.array([r["errors"][k] for r in result.runs]), label) for k, label in CAMPAIGN_AXES]
    sign = 1.0 if s["z_to"] > s["z_from"] else -1.0
    columns.append((np.array([sign * r["current"] for r in result.runs]), "current along the move (N)"))
    for ax, (x, label) in zip(axs.flat, columns):
        ax.scatter(x[holds], shown[holds], s=6, color="C0", label="holds every bar")
        ax.scatter(x[~holds], shown[~holds], s=10, color="C3", marker="x", label="misses a bar (or unsettled: top)")
        ax.axhline(s["bar"], color="C3", lw=1.0, ls="-.")
        ax.set_xlabel(label)
    for ax in axs[:, 0]:
        ax.set_ylabel("settle time / reference t5 (1)")
    axs[0, 0].legend(fontsize=7, loc="best")
    fig.suptitle(_campaign_title(result), fontsize=9)
    return _save(fig, path)


def _campaign_worst(result, path):
    plt = _plt()
    w = result.worst
    sim = result.rerun(w)
    z_to = w["z_to"]
    p = w["plant"]
    fig, axs = plt.subplots(4, 1, figsize=(7.5, 9.5), sharex=True)
    axs[0].plot(sim.t, sim.z_d, label="nominal time-optimal plan", **PLANNED)
    settle = "never settles" if w["settle_time"] is None else f"settles at {w['settle_time']:.2f} s"
    axs[0].plot(sim.t, sim.z, label=f"run {w['run']}: {settle}, reference {w['reference_t5']:.2f} s", **VEHICLE)
    axs[0].invert_yaxis()
    axs[0].set_ylabel("depth z (m), down")
    axs[0].legend(fontsize=7, loc="best")
    axs[1].axhspan(-0.01, 0.01, color="0.85", label="settled: within 1 cm")
    axs[1].plot(sim.t, sim.z - z_to, **VEHICLE)
    axs[1].set_ylim(-0.1, 0.1)
    axs[1].set_ylabel(f"z - {z_to:g} m (m)")
    axs[1].legend(fontsize=7, loc="lower right")
    axs[2].plot(sim.t, sim.f_buoyancy, label="buoyancy engine", color="C0", lw=1.0)
    axs[2].plot(sim.t, sim.f_thrust, label="thruster", color="C2", lw=0.9)
    for sign in (1, -1):
        axs[2].axhline(sign * p["f_max"], label="true engine limit +-f_max" if sign > 0 else None,
                       **{**LIMIT, "color": "C0"})
        axs[2].axhline(sign * p["f_min"], label="thruster limit +-|f_min|" if sign > 0 else None,
                       **{**LIMIT, "color": "C2"})
    axs[2].set_ylabel("force (N)")
    axs[2].legend(fontsize=7, loc="best")
    axs[3].plot(sim.t, sim.d, color="C4", lw=0.9, label="disturbance d(t)")
    axs[3].plot(sim.t, sim.d_hat, color="C1", lw=0.9, label="controller's estimate (current, swell, model error)")
    axs[3].axhline(w["disturbance_bound"], color="C3", lw=0.8, ls=":", label="the bound +-D")
    axs[3].axhline(-w["disturbance_bound"], color="C3", lw=0.8, ls=":")
    axs[3].set_ylabel("force (N)")
    axs[3].set_xlabel("time t (s)")
    axs[3].legend(fontsize=7, loc="best")
    e = w["errors"]
    axs[0].set_title(f"worst run of {result.summary['runs']}: errors a {100 * e['a']:+.0f} %, b {100 * e['b']:+.0f} %, "
                     f"f_max {100 * e['f_max']:+.0f} %, c_up {100 * e['c_up']:+.0f} %, c_down {100 * e['c_down']:+.0f} %",
                     fontsize=8)
    return _save(fig, path)
