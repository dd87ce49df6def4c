"""The audit's figure: the exact plan and the paper's plan (force, depth, velocity) for the paper case.

Both come from the runtime (hugtot.plan with method 'exact' and 'paper'; the paper's is its own
desired trajectory, eqs. 15-37 as its recipe computes them). matplotlib is the optional 'plot'
extra: without it the audit says the figure was skipped.
"""
from __future__ import annotations

import pathlib

import numpy as np


def available() -> str:
    """'' if the figure can be drawn, else why not."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return "matplotlib is not installed (pip install 'hugtot[plot]')"
    return ""


def plan_vs_paper(path: pathlib.Path, z_from: float = 0.0, z_to: float = 40.0) -> dict:
    """Draw the figure into ``path`` (PDF); returns the plans' switching and arrival times it shows."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import hugtot

    v = hugtot.PAPER_VEHICLE
    exact = hugtot.plan(v, z_from, z_to)
    paper = hugtot.plan(v, z_from, z_to, method="paper")
    t = np.linspace(0.0, max(exact.t5, paper.t5) + 2.0, 2400)
    se, sp_ = exact.sample(t), paper.sample(t)
    plt.rcParams.update({"font.size": 8, "pdf.fonttype": 42, "svg.hashsalt": "hugtot"})
    fig, axs = plt.subplots(4, 1, figsize=(6.3, 6.8), sharex=True, height_ratios=(1, 1, 1, 0.8))
    axs[0].plot(t, se.f_buoyancy, color="C0", label="exact: buoyancy engine")
    axs[0].plot(t, se.f_thrust, color="C0", ls="--", label="exact: thruster")
    axs[0].plot(t, sp_.f_buoyancy, color="C3", lw=0.9, label="paper: buoyancy engine")
    axs[0].plot(t, sp_.f_thrust, color="C3", lw=0.9, ls="--", label="paper: thruster")
    axs[0].set_ylabel("force (N)")
    axs[0].legend(loc="lower left", ncol=2, fontsize=7)
    axs[1].plot(t, se.z, color="C0", label=f"exact plan, arrives at {exact.t5:.4f} s")
    axs[1].plot(t, sp_.z, color="C3", lw=0.9, ls="--", label=f"paper's plan, arrives at {paper.t5:.4f} s")
    axs[1].invert_yaxis()
    axs[1].set_ylabel("depth z (m)")
    axs[1].legend(loc="upper right", fontsize=7)
    axs[2].plot(t, se.w, color="C0", label="exact plan")
    axs[2].plot(t, sp_.w, color="C3", lw=0.9, ls="--", label="paper's plan")
    axs[2].set_ylabel("heave velocity w (m/s)")
    axs[2].legend(loc="lower center", fontsize=7)
    # the plans differ by centimetres: their difference, on its own scale
    axs[3].plot(t, 100 * (sp_.z - se.z), color="C2", label="depth, paper - exact (cm)")
    axs[3].plot(t, 1000 * (sp_.w - se.w), color="C4", ls="--", label="velocity, paper - exact (mm/s)")
    axs[3].set_ylabel("difference (cm, mm/s)")
    axs[3].set_xlabel("time t (s)")
    axs[3].legend(loc="upper left", fontsize=7)
    for ax in axs:
        for name in ("t1", "t3", "t4", "t5"):
            ax.axvline(getattr(exact, name), color="0.7", lw=0.6, ls=":")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, metadata={"CreationDate": None, "Creator": "hugtot audit", "Producer": None})
    plt.close(fig)
    return {"exact_t5": exact.t5, "paper_t5": paper.t5, "exact_t3": exact.t3, "paper_t3": paper.t3,
            "paper_z5_exact": paper.z5_exact_dynamics}
