"""Independent optimality check: the two-phase minimum-time problem solved numerically (CasADi + IPOPT).

SPEC section 2. Phase A, buoyancy only: states (z, w, f_b), control the rate f_b' within
[-c_down, c_up] (mirrored for an ascent), 0 <= |f_b| <= f_max, from rest at z0 with f_b = 0 to
neutral buoyancy f_b = 0; phase B, thruster only: f_t between 0 and f_min (pushing against the
motion), ending at rest at z5. Free phase durations, RK4 multiple shooting with N_A and N_B
intervals, minimise T_A + T_B. Nothing of the closed form enters but its plan as the initial guess.
CasADi is the optional extra ``hugtot[verify]``.
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np

from .errors import ParameterError
from .planner import plan
from .vehicle import Vehicle, check_number


@dataclasses.dataclass
class Verification:
    """One numerical solve beside the closed form (times in s)."""

    nodes: int
    t_numeric: float  # T_A + T_B, the numerical minimum time
    t_closed_form: float  # the closed-form t5
    t3_numeric: float  # when the numerical buoyancy starts to fall
    t4_numeric: float  # when the numerical thruster phase starts (T_A)
    solve_seconds: float
    status: str
    t: np.ndarray  # node times of both phases
    z: np.ndarray
    w: np.ndarray
    f_buoyancy: np.ndarray
    f_thrust: np.ndarray

    @property
    def difference(self) -> float:
        return self.t_numeric - self.t_closed_form


def _casadi():
    try:
        import casadi
    except ImportError:
        raise ParameterError("verify", "used with CasADi installed (pip install 'hugtot[verify]')") from None
    return casadi


def solve(vehicle: Vehicle, z_from: float, z_to: float, nodes: int = 400, brake_nodes: int | None = None,
          ipopt_tol: float = 1e-12) -> Verification:
    """The numerical minimum-time solution with ``nodes`` intervals in phase A (default N/4 in phase B)."""
    ca = _casadi()
    if not isinstance(vehicle, Vehicle):
        raise ParameterError("vehicle", "a hugtot.Vehicle", vehicle)
    z0 = check_number("z_from", z_from, 0, "m")
    z5 = check_number("z_to", z_to, 0, "m")
    if z5 == z0:
        raise ParameterError("z_to", "different from z_from (a move to verify)", z_to)
    if not (isinstance(nodes, int) and 4 <= nodes <= 20000):
        raise ParameterError("nodes", "an integer from 4 to 20000", nodes)
    NA = nodes
    NB = brake_nodes or max(4, nodes // 4)
    s = 1.0 if z5 > z0 else -1.0
    v = vehicle
    ref = plan(v, z0, z5)

    opti = ca.Opti()
    XA = opti.variable(3, NA + 1)  # z, w, f_b
    UA = opti.variable(1, NA)  # f_b rate
    XB = opti.variable(2, NB + 1)  # z, w
    UB = opti.variable(1, NB)  # f_t
    TA = opti.variable()
    TB = opti.variable()

    def fA(x, u):
        return ca.vertcat(x[1], (x[2] - v.b * ca.fabs(x[1]) * x[1]) / v.a, u)

    def fB(x, u):
        return ca.vertcat(x[1], (u - v.b * ca.fabs(x[1]) * x[1]) / v.a)

    def rk4(f, x, u, h):
        k1 = f(x, u)
        k2 = f(x + h / 2 * k1, u)
        k3 = f(x + h / 2 * k2, u)
        k4 = f(x + h * k3, u)
        return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    hA, hB = TA / NA, TB / NB
    for k in range(NA):
        opti.subject_to(XA[:, k + 1] == rk4(fA, XA[:, k], UA[k], hA))
    for k in range(NB):
        opti.subject_to(XB[:, k + 1] == rk4(fB, XB[:, k], UB[k], hB))
    # rates: the magnitude of the buoyancy force rises at most c_up and falls at most c_down
    lo_rate, hi_rate = (-v.c_down, v.c_up) if s > 0 else (-v.c_up, v.c_down)
    opti.subject_to(opti.bounded(lo_rate, UA, hi_rate))
    opti.subject_to(opti.bounded(0.0, s * XA[2, :], v.f_max))
    opti.subject_to(opti.bounded(0.0, -s * UB, -v.f_min))  # the thruster brakes: against the motion
    opti.subject_to(XA[:, 0] == ca.vertcat(z0, 0.0, 0.0))
    opti.subject_to(XA[2, NA] == 0.0)
    opti.subject_to(XB[:, 0] == XA[0:2, NA])
    opti.subject_to(XB[:, NB] == ca.vertcat(z5, 0.0))
    opti.subject_to(TA >= 1e-3)
    opti.subject_to(TB >= 1e-6)
    opti.minimize(TA + TB)
    # initial guess: the closed-form plan sampled on the nodes
    tA = np.linspace(0, ref.t4, NA + 1)
    tB = np.linspace(ref.t4, ref.t5, NB + 1)
    sa, sb = ref.sample(tA), ref.sample(tB)
    opti.set_initial(TA, ref.t4)
    opti.set_initial(TB, ref.t5 - ref.t4)
    opti.set_initial(XA, np.vstack([sa.z, sa.w, sa.f_buoyancy]))
    opti.set_initial(XB, np.vstack([sb.z, sb.w]))
    opti.set_initial(UA, np.diff(sa.f_buoyancy) / np.diff(tA))
    opti.set_initial(UB, sb.f_thrust[:-1] if ref.t5 > ref.t4 else 0.0)
    # bound_relax_factor 0: IPOPT otherwise relaxes every bound by 1e-8, which buys a "faster" solution
    # (4e-7 s on a 3 m move) by violating the rate limits
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "tol": ipopt_tol, "max_iter": 3000, "sb": "yes",
                                                 "bound_relax_factor": 0.0})
    t0 = time.perf_counter()
    try:
        sol = opti.solve()
        status = "solved"
        val = sol.value
    except RuntimeError as exc:  # infeasible or not converged: report the last iterate
        status = f"not solved: {exc}"
        val = opti.debug.value
    el = time.perf_counter() - t0
    Ta, Tb = float(val(TA)), float(val(TB))
    xa, xb, ua = np.array(val(XA)), np.array(val(XB)), np.array(val(UA)).ravel()
    ub = np.array(val(UB)).ravel()
    falling = np.nonzero(s * ua < -0.5 * (v.c_down if s > 0 else v.c_up))[0]
    t3n = falling[0] * Ta / NA if falling.size else Ta
    t = np.concatenate([np.linspace(0, Ta, NA + 1), Ta + np.linspace(0, Tb, NB + 1)])
    return Verification(NA, Ta + Tb, ref.t5, float(t3n), Ta, el, status, t, np.concatenate([xa[0], xb[0]]),
                        np.concatenate([xa[1], xb[1]]), np.concatenate([xa[2], np.zeros(NB + 1)]),
                        np.concatenate([np.zeros(NA + 1), np.append(ub, ub[-1])]))


def convergence(vehicle: Vehicle, z_from: float, z_to: float, nodes=(50, 100, 200, 400)) -> list[Verification]:
    return [solve(vehicle, z_from, z_to, n) for n in nodes]
