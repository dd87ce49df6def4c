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
import math
import numbers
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


# --------------------------------------------------------------------------- the foresight bound
@dataclasses.dataclass
class Foresight:
    """The earliest any controller can settle, knowing the disturbance in advance (times in s)."""

    settle: float  # T1: the vehicle is within the band of the target from here on
    nodes: int  # intervals of the approach (and half as many for the stay in the band)
    solve_seconds: float
    status: str
    # node times of the approach, then of the stay (T1 twice: the approach's last node is the stay's first);
    # the state at each node, and the thrust held from that node to the next (the last one repeated)
    t: np.ndarray
    z: np.ndarray
    w: np.ndarray
    f_buoyancy: np.ndarray
    f_thrust: np.ndarray


#: the longest stay in the band the bound considers, in units of the exact plan's t5
STAY = 0.05


def foresight(plant: Vehicle, z_from: float, z_to: float, disturbance=None, *, nominal: Vehicle | None = None,
              band: float = 0.01, nodes: int | None = None, guess=None, ipopt_tol: float = 1e-10) -> Foresight:
    """How early a controller that knows the disturbance d(t) (N) in advance can settle (s): the minimum-time
    problem of the plant a w' + b |w| w = f_b + f_t + d(t) (eq. 2) from rest at z_from with a neutral engine
    to a time T1 after which the depth stays within ``band`` m of z_to, solved by CasADi + IPOPT (RK4
    multiple shooting, the controls piecewise constant).

    Its controls are those of the thruster assist: the buoyancy force within +-f_max, rising at most c_up
    and falling at most c_down (N/s); the thrust within +-|f_min|, in either direction at any time; with a
    ``nominal`` vehicle, the limits are also the nominal's (the controller's commands stay inside them). Two
    phases: the approach, free in length, ends anywhere within the band; the stay, at most STAY of the exact
    plan's t5, keeps the depth within the band (held a thousandth of it inside, at the nodes and the
    half-steps) and ends at rest. Whether the vehicle can hold there afterwards is not asked (with a thruster
    stronger than |d|, as in the tested envelope, it can).

    What T1 is: the settle time of the controls returned, a time physics allows (tests/test_foresight.py flies
    them again with another integrator); IPOPT's local optimum from ``guess`` (arrays t, z, w, f_b, f_t of a
    run, for example the controller's own; default: the exact plan of the limits) on ``nodes`` intervals (by
    default 12 per period of the fastest sinusoid and at least 200), so not a proof that nothing is faster. A
    step of the disturbance falls inside an interval, where RK4 is of first order. ``disturbance`` is a
    hugtot.montecarlo.Disturbance (a current, a step and sinusoids) or None.
    """
    from .montecarlo import Disturbance, command_limits
    if not isinstance(plant, Vehicle):
        raise ParameterError("plant", "a hugtot.Vehicle", plant)
    if nominal is not None and not isinstance(nominal, Vehicle):
        raise ParameterError("nominal", "a hugtot.Vehicle or None", nominal)
    z0 = check_number("z_from", z_from, 0, "m")
    z5 = check_number("z_to", z_to, 0, "m")
    if z5 == z0:
        raise ParameterError("z_to", "different from z_from (a move to bound)", z_to)
    dist = disturbance or Disturbance()
    if not isinstance(dist, Disturbance):
        raise ParameterError("disturbance", "a hugtot.montecarlo.Disturbance or None", disturbance)
    numbers_ok = all(math.isfinite(x) for x in (dist.current, dist.step, dist.t_step))
    if not (numbers_ok and all(len(sine) == 3 and all(math.isfinite(x) for x in sine) and sine[1] > 0.0
                               for sine in dist.sines)):
        raise ParameterError("disturbance", "finite numbers, each sinusoid (amplitude N, period s > 0, phase rad)",
                             disturbance)
    band = check_number("band", band, 0, "m")
    if not 0.0 < band < abs(z5 - z0):
        raise ParameterError("band", f"within (0, {abs(z5 - z0):g}) m, the move's length", band)
    if nodes is not None and not (isinstance(nodes, numbers.Integral) and not isinstance(nodes, bool)
                                  and 20 <= nodes <= 20000):
        raise ParameterError("nodes", "an integer from 20 to 20000, or None", nodes)
    if not (isinstance(ipopt_tol, numbers.Real) and math.isfinite(ipopt_tol) and ipopt_tol > 0.0):
        raise ParameterError("ipopt_tol", "a finite number > 0", ipopt_tol)
    if guess is not None:
        guess = _checked_guess(guess)
    ca = _casadi()
    f_max, thrust, rise, fall = command_limits(plant, nominal)
    s = 1.0 if z5 > z0 else -1.0
    L = abs(z5 - z0)
    # the rates of s f_b, the force toward the target: an ascent's rise is the world's fall (the planner's
    # ascent is the mirror image of a descent)
    rate_up, rate_down = (rise, fall) if s > 0 else (fall, rise)
    # the exact plan of the limits (thrust braking only): the scale of time and the default guess
    ref = plan(Vehicle(plant.a, plant.b, f_max, -thrust, rate_up, rate_down), z0, z5)
    t_ref = ref.t5
    periods = [p for _, p, _ in dist.sines]
    if nodes is None:
        nodes = int(min(max(200, 12.0 * 1.3 * t_ref / min(periods)) if periods else 200, 8000))
    N1, N2 = int(nodes), max(20, int(nodes) // 2)
    # the frame of the move, scaled: x = s (z - z0)/L, tau = t/t_ref, forces in f_max
    kw = t_ref**2 / (plant.a * L) * f_max  # w' per unit force, in x/tau^2
    kd = plant.b * L / plant.a  # drag, in x/tau^2 per (x/tau)^2

    def force(t):
        d = dist.current + dist.step * ca.if_else(t >= dist.t_step, 1.0, 0.0)
        for amp, period, phase in dist.sines:
            d = d + amp * ca.sin(2.0 * np.pi * t / period + phase)
        return s * d / f_max

    def f(x, u, tau):  # x = (x, v, fb) in the move's frame, u = (fb', ft)
        return ca.vertcat(x[1], kw * (x[2] + u[1] + force(tau * t_ref)) - kd * ca.fabs(x[1]) * x[1], u[0])

    def rk4(x, u, tau, h):
        k1 = f(x, u, tau)
        k2 = f(x + h / 2 * k1, u, tau + h / 2)
        k3 = f(x + h / 2 * k2, u, tau + h / 2)
        k4 = f(x + h * k3, u, tau + h)
        return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    opti = ca.Opti()
    X1, U1, T1 = opti.variable(3, N1 + 1), opti.variable(2, N1), opti.variable()
    X2, U2, T2 = opti.variable(3, N2 + 1), opti.variable(2, N2), opti.variable()
    h1, h2 = T1 / N1, T2 / N2
    for k in range(N1):
        opti.subject_to(X1[:, k + 1] == rk4(X1[:, k], U1[:, k], k * h1, h1))
    delta = band * (1.0 - 1e-3) / L  # a thousandth inside: the motion between the constrained points stays in
    for k in range(N2):
        opti.subject_to(X2[:, k + 1] == rk4(X2[:, k], U2[:, k], T1 + k * h2, h2))
        # within the band between the nodes too (half a step on): held at the nodes alone, the motion between
        # them left the band by tens of micrometres and the true settle came 1.7 % later than the bound's
        opti.subject_to(opti.bounded(1.0 - delta, rk4(X2[:, k], U2[:, k], T1 + k * h2, h2 / 2)[0], 1.0 + delta))
    for X, U in ((X1, U1), (X2, U2)):
        opti.subject_to(opti.bounded(-rate_down * t_ref / f_max, U[0, :], rate_up * t_ref / f_max))
        opti.subject_to(opti.bounded(-thrust / f_max, U[1, :], thrust / f_max))
        opti.subject_to(opti.bounded(-1.0, X[2, :], 1.0))
    opti.subject_to(X1[:, 0] == ca.vertcat(0.0, 0.0, 0.0))
    opti.subject_to(opti.bounded(1.0 - delta, X1[0, N1], 1.0 + delta))
    opti.subject_to(X2[:, 0] == X1[:, N1])
    opti.subject_to(opti.bounded(1.0 - delta, X2[0, :], 1.0 + delta))
    opti.subject_to(X2[1, N2] == 0.0)
    opti.subject_to(opti.bounded(1e-3, T1, 10.0))
    # the stay is short (the stop inside the band, from a speed the band's 2 band can absorb) and its steps as
    # fine as the approach's: a long stay of long RK4 steps would let the solver keep the nodes in the band
    # while the motion between them leaves it
    opti.subject_to(opti.bounded(1e-4, T2, STAY))
    # the stay's length is free and carries no cost; a trace of it keeps IPOPT off a flat direction
    opti.minimize(T1 + 1e-6 * T2)
    _guess(opti, (X1, U1, T1, X2, U2, T2), guess, ref, z0, s, L, t_ref, f_max, band)
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "tol": ipopt_tol, "max_iter": 3000, "sb": "yes",
                                                 "bound_relax_factor": 0.0})
    t0 = time.perf_counter()
    try:
        sol = opti.solve()
        status, val = "solved", sol.value
    except RuntimeError as exc:  # infeasible or not converged: report the last iterate, marked
        status, val = f"not solved: {exc}", opti.debug.value
    el = time.perf_counter() - t0
    t1, t2 = float(val(T1)) * t_ref, float(val(T2)) * t_ref
    x1, x2 = np.array(val(X1)), np.array(val(X2))
    u1, u2 = np.array(val(U1)), np.array(val(U2))
    t = np.concatenate([np.linspace(0.0, t1, N1 + 1), t1 + np.linspace(0.0, t2, N2 + 1)])
    x = np.concatenate([x1, x2], axis=1)
    ft = np.concatenate([u1[1], [u1[1, -1]], u2[1], [u2[1, -1]]])
    return Foresight(t1, N1, el, status, t, z0 + s * L * x[0], s * L / t_ref * x[1], s * f_max * x[2],
                     s * f_max * ft)


def _checked_guess(guess) -> tuple[np.ndarray, ...]:
    """A run to start IPOPT from: five arrays (t s, z m, w m/s, f_b N, f_t N) of one length of at least two,
    finite, t increasing."""
    try:
        arrays = tuple(np.asarray(v, dtype=float) for v in guess)
    except (TypeError, ValueError):
        arrays = ()
    ok = (len(arrays) == 5 and all(a.ndim == 1 for a in arrays) and len({a.size for a in arrays}) == 1
          and arrays[0].size >= 2 and all(np.all(np.isfinite(a)) for a in arrays) and np.all(np.diff(arrays[0]) > 0))
    if not ok:
        raise ParameterError("guess", "five arrays (t s, z m, w m/s, f_b N, f_t N) of one length >= 2, finite, "
                                      "t increasing, or None", type(guess).__name__)
    return arrays


def _guess(opti, variables, guess, ref, z0, s, L, t_ref, f_max, band) -> None:
    """Start IPOPT from a run (arrays t, z, w, f_b, f_t) or from the exact plan: split where the run enters
    the band for good, each phase sampled on its nodes."""
    X1, U1, T1, X2, U2, T2 = variables
    if guess is None:
        t = np.linspace(0.0, ref.t5, 4001)
        smp = ref.sample(t)
        guess = (t, np.asarray(smp.z), np.asarray(smp.w), np.asarray(smp.f_buoyancy), np.asarray(smp.f_thrust))
    t, z, w, fb, ft = guess
    z5 = z0 + s * L
    out = np.nonzero(np.abs(z - z5) > band)[0]
    k = min(out[-1] + 1, len(t) - 1) if out.size else 0
    t1 = max(t[k], 1e-3 * t_ref)
    t2 = min(max(t[-1] - t1, 1e-3 * t_ref), STAY * t_ref)
    for X, U, T, lo, length in ((X1, U1, T1, 0.0, t1), (X2, U2, T2, t1, t2)):
        n = X.shape[1] - 1
        nodes = lo + np.linspace(0.0, length, n + 1)
        xs = np.vstack([s * (np.interp(nodes, t, z) - z0) / L, s * np.interp(nodes, t, w) * t_ref / L,
                        s * np.interp(nodes, t, fb) / f_max])
        opti.set_initial(X, xs)
        mid = nodes[:-1]
        opti.set_initial(U, np.vstack([np.diff(xs[2]) / (np.diff(nodes) / t_ref),
                                       s * np.interp(mid, t, ft) / f_max]))
        opti.set_initial(T, length / t_ref)
