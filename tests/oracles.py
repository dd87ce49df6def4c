"""Independent oracles for the planner: direct numerical integration of the heave ODE (scipy)."""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp


def segment_forces(traj):
    """[(t_start, t_end, force(t))] of a plan, from its switching times only (descent frame)."""
    v = traj.vehicle
    P = traj.peak_force
    t1, t3, t4, t5 = traj.t1, traj.t3, traj.t4, traj.t5
    return [(0.0, t1, lambda t: v.c_up * t), (t1, t3, lambda t: P), (t3, t4, lambda t: v.c_down * (t4 - t)),
            (t4, t5, lambda t: v.f_min)]


def integrate_plan(traj, rtol=1e-12):
    """Integrate a w' + b|w|w = f(t) with the plan's forces, segment by segment, in the descent frame.

    Returns the states (distance from z0, speed) at t1, t3, t4 and t5. Stiff moves (a time
    constant far below the duration) use Radau, the others DOP853.
    """
    v = traj.vehicle
    a, b = v.a, v.b
    tau_c = a / math.sqrt(b * v.f_max)
    y = np.array([0.0, 0.0])
    states = []
    for (ta, tb, force) in segment_forces(traj):
        if tb > ta:
            method = "Radau" if (tb - ta) > 300 * tau_c else "DOP853"
            scale = max(abs(traj.z5 - traj.z0), 1e-3)
            # Radau gets the analytic Jacobian (its finite-difference one overflows on stiff moves)
            jac = {"jac": lambda t, s: [[0.0, 1.0], [0.0, -2.0 * b * abs(s[1]) / a]]} if method == "Radau" else {}
            sol = solve_ivp(lambda t, s: [s[1], (force(t) - b * abs(s[1]) * s[1]) / a], (ta, tb), y, method=method,
                            rtol=rtol, atol=[1e-15 * scale, 1e-15 * math.sqrt(v.f_max / b)], **jac)
            assert sol.success, sol.message
            y = sol.y[:, -1]
        states.append(tuple(y))
    return states
