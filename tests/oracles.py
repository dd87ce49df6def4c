"""Independent oracles for the planner: direct numerical integration of the heave ODE (scipy)."""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp


def segment_forces(traj, F0=0.0):
    """[(t_start, t_end, force(t))] of a plan, from its switching times only (descent frame); F0 the force
    its ramp up starts from (a replan from a moving state)."""
    v = traj.vehicle
    P = traj.peak_force
    t1, t3, t4, t5 = traj.t1, traj.t3, traj.t4, traj.t5
    return [(0.0, t1, lambda t: F0 + v.c_up * t), (t1, t3, lambda t: P), (t3, t4, lambda t: v.c_down * (t4 - t)),
            (t4, t5, lambda t: v.f_min)]


def integrate_plan(traj, rtol=1e-12, start=None):
    """Integrate a w' + b|w|w = f(t) with the plan's forces, segment by segment, in the descent frame.

    From rest, or from start = (z, w, f_b) for a replan. Returns the states (distance from the start,
    speed) at t1, t3, t4 and t5. Stiff moves (a time constant far below the duration) use Radau, the
    others DOP853.
    """
    v = traj.vehicle
    a, b = v.a, v.b
    s = traj.direction
    tau_c = a / math.sqrt(b * v.f_max)
    y = np.array([0.0, 0.0 if start is None else s * start[1]])
    states = []
    for (ta, tb, force) in segment_forces(traj, 0.0 if start is None else s * start[2]):
        if tb > ta:
            method = "Radau" if (tb - ta) > 300 * tau_c else "DOP853"
            scale = max(abs(traj.z5 - traj.z0), 1e-3)
            # Radau gets the analytic Jacobian (its finite-difference one overflows on stiff moves)
            jac = {"jac": lambda t, q: [[0.0, 1.0], [0.0, -2.0 * b * abs(q[1]) / a]]} if method == "Radau" else {}
            sol = solve_ivp(lambda t, q: [q[1], (force(t) - b * abs(q[1]) * q[1]) / a], (ta, tb), y, method=method,
                            rtol=rtol, atol=[1e-15 * scale, 1e-15 * math.sqrt(v.f_max / b)], **jac)
            assert sol.success, sol.message
            y = sol.y[:, -1]
        states.append(tuple(y))
    return states
