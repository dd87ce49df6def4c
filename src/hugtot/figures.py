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
