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
    nodes: int  # intervals of the approach, the cruise's among them (and half as many for the stay in the band)
    solve_seconds: float
    status: str
    # node times of the cruise (with a cruise zone), the approach, then the stay (a phase's last node time twice:
    # it is the next phase's first); the state at each node, and the thrust held from that node to the next (the
    # last one repeated)
    t: np.ndarray
    z: np.ndarray
    w: np.ndarray
    f_buoyancy: np.ndarray
    f_thrust: np.ndarray
    # with a cruise zone: when the vehicle first comes within it (s), and the thrust's impulse until then (N s)
    t_zone: float = 0.0
    cruise_impulse: float = 0.0
    # when the depth at the nodes comes within the band for good (s): no later than settle, which ends the
    # approach; the approach may enter the band for good before its end (IPOPT's local optimum)
    entered: float = 0.0


#: the longest stay in the band the bound considers, in units of the exact plan's t5
STAY = 0.05


def foresight(plant: Vehicle, z_from: float, z_to: float, disturbance=None, *, nominal: Vehicle | None = None,
              band: float = 0.01, nodes: int | None = None, guess=None, ipopt_tol: float = 1e-10,
              cruise_zone: float | None = None, cruise_impulse: float | None = None,
              overshoot: float | None = None) -> Foresight:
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

    Buoyancy first (``cruise_zone``, m): the approach begins with the cruise, which ends where the vehicle
    first comes within cruise_zone of the target and spends at most ``cruise_impulse`` (N s; None: none) of
    thrust, either way; after it the thrust is free again, also should the vehicle leave the zone (a zone as
    long as the move leaves no cruise: the move starts at its edge). That relaxes the buoyancy-first bar (whose
    thrust counts wherever the vehicle is farther than the zone); what is not relaxed is the stay's end at rest
    and the band and the overshoot held a thousandth and a hundredth inside, so a bound later than that bar's
    time says that no control was found to hold it, as far as this local optimum goes.

    What T1 is: the settle time of the controls returned, a time physics allows (tests/test_foresight.py flies
    them again with another integrator); IPOPT's local optimum from ``guess`` (arrays t, z, w, f_b, f_t of a
    run, for example the controller's own; default: the exact plan of the limits) on ``nodes`` intervals (by
    default 12 per period of the fastest sinusoid and at least 200; with a cruise, shared by it and the rest of
    the approach as the guess spends its time), so not a proof that nothing is faster. A step of the
    disturbance before the vehicle can reach the zone (the band, without one) falls on a node; a later one
    inside an interval, where RK4 is of first order. ``overshoot`` (m, or None): the most the depth may pass
    the target (held a hundredth inside it at the nodes). ``disturbance`` is a hugtot.montecarlo.Disturbance
    (a current, a step and sinusoids) or None.
    """
    dist = _checked_disturbance("disturbance", disturbance)
    ocp = _Ocp(plant, z_from, z_to, nominal, band, nodes, ipopt_tol, cruise_zone, overshoot, (dist,))
    impulse = ocp.impulse_limit("cruise_impulse", cruise_impulse)
    # a step before the vehicle can reach the zone (the band) falls on a node, the end of a first phase of fixed
    # length: inside an interval, RK4 is of first order there (0.17 mm off the re-flight of a 5 m ascent)
    on_node = dist.step != 0.0 and 0.0 < dist.t_step < ocp.reach_time(dist.bound)
    (r,), _, _ = _solve_branches(ocp, (dist,), (impulse,), (ocp.guess_or_plan(guess),),
                                 dist.t_step if on_node else None)
    return r


@dataclasses.dataclass
class CausalBound:
    """The earliest two disturbances alike until t_split can both be settled by one controller (times in s)."""

    ratio: float  # the larger of the two branches' settle time over its reference: the objective
    t_split: float
    status: str
    solve_seconds: float
    branches: tuple  # (Foresight, Foresight): each branch's controls and motion from the start, the prefix shared


def causal_bound(plant: Vehicle, z_from: float, z_to: float, disturbances, references, t_split: float, *,
                 nominal: Vehicle | None = None, band: float = 0.01, nodes: int | None = None, guesses=None,
                 ipopt_tol: float = 1e-10, cruise_zone: float | None = None,
                 cruise_impulses=None, overshoot: float | None = None) -> CausalBound:
    """How early one controller can settle in both of two scenarios that a controller cannot tell apart until
    t_split (s): the disturbances (two hugtot.montecarlo.Disturbance) are the same before it (a step that one of
    them takes at or after t_split, say). The problem of foresight, solved for both at once with the controls
    shared until t_split and free after it: the least ratio m such that branch i settles within m references[i]
    (s; each branch with its own cruise_impulses[i], N s, within ``cruise_zone``; None: none). Every causal
    controller acts the same in both until t_split: where m is above a bar, no control was found that holds it
    in both scenarios blind to which it is in until t_split (as far as IPOPT's local optimum goes, with
    foresight's terms; the bound itself still knows each branch's future from t_split on).

    The shared part must end before the vehicle can reach the cruise zone (its thrust counts as cruise in both
    branches); checked with the vehicle pushed by all its forces and the disturbance's bound toward the target,
    the drag left out until the speed of their balance. ``guesses``: two runs (as foresight's guess) or None
    (both the exact plan). The other arguments are foresight's.
    """
    if not (isinstance(disturbances, (tuple, list)) and len(disturbances) == 2):
        raise ParameterError("disturbances", "two hugtot.montecarlo.Disturbance", disturbances)
    dists = tuple(_checked_disturbance("disturbances", d) for d in disturbances)
    refs = tuple(check_number("references", x, 1, "s") for x in _pair("references", references))
    ocp = _Ocp(plant, z_from, z_to, nominal, band, nodes, ipopt_tol, cruise_zone, overshoot, dists)
    t_split = check_number("t_split", t_split, 1, "s")
    if not _alike_before(dists[0], dists[1], t_split):
        raise ParameterError("disturbances", f"the same before t_split = {t_split:g} s", disturbances)
    reach = ocp.reach_time(max(d.bound for d in dists))
    if not t_split < reach:
        raise ParameterError("t_split", f"within (0, {reach:g}) s, before the vehicle can reach the "
                             f"{'cruise zone' if ocp.edge is not None else 'band'}", t_split)
    impulses = tuple(ocp.impulse_limit("cruise_impulses", j)
                     for j in (_pair("cruise_impulses", cruise_impulses) if cruise_impulses is not None else (None, None)))
    if guesses is not None and not (isinstance(guesses, (tuple, list)) and len(guesses) == 2):
        raise ParameterError("guesses", "two runs, or None", type(guesses).__name__)
    runs = tuple(ocp.guess_or_plan(g) for g in (guesses if guesses is not None else (None, None)))
    results, m, status = _solve_branches(ocp, dists, impulses, runs, t_split, refs)
    return CausalBound(m, t_split, status, results[0].solve_seconds, results)


def _solve_branches(ocp, dists, impulses, runs, t_split, refs=None):
    """The bound's problem for one or two branches, sharing their controls until t_split (s, or None: from the
    start), each from its run; the objective the branch's settle time, or the larger settle time over its
    reference of two (refs). Returns (a Foresight per branch, the larger ratio or None, the solver's status)."""
    opti, t_ref = ocp.opti, ocp.t_ref
    splits = [ocp.splits(run) for run in runs]
    shared, start, tau, used, lo = [], ocp.rest(), 0.0, None, 0.0
    if t_split is not None:
        tau, lo = t_split / t_ref, t_split
        # the shared part's intervals as long as the approach's of the first run (at least 20)
        n_prefix = max(20, round(ocp.N * t_split / splits[0][-2]))
        prefix = ocp.phase(dists[0], n_prefix, 0.0, tau)
        opti.subject_to(prefix[0][:, 0] == ocp.rest())
        used = ocp.cruise_limits(prefix, n_prefix, 0.0 if min(impulses) == 0.0 else None, None)
        ocp.initial([prefix], runs[0], [0.0, t_split])
        shared, start = [prefix], prefix[0][:, -1]
    branches, trace = [], 0.0
    for dist, impulse, ends, run in zip(dists, impulses, splits, runs):
        # each phase of the branch ends after the shared part, by a thousandth of t_ref at least (a run that
        # entered the zone or the band before the split would give phases of no length)
        ends = [max(e, lo + 1e-3 * t_ref * (i + 1)) for i, e in enumerate(ends)]
        phases, settle = ocp.branch(dist, start, tau, ends, impulse, used)
        ocp.initial(phases, run, [lo] + ends)
        branches.append((shared + phases, settle))
        trace = trace + phases[-1][2]
    m = None
    if refs is None:
        opti.minimize(branches[0][1] + 1e-6 * trace)
    else:
        m = opti.variable()
        for (_, settle), ref in zip(branches, refs):
            opti.subject_to(settle <= m * ref / t_ref)
        opti.minimize(m + 1e-6 * trace)
        opti.set_initial(m, 1.0)
    status, val, el = ocp.solve()
    results = tuple(ocp.result(val, phases, settle, el, status) for phases, settle in branches)
    return results, (float(val(m)) if m is not None else None), status


def _pair(name: str, values) -> tuple:
    if not (isinstance(values, (tuple, list)) and len(values) == 2):
        raise ParameterError(name, "two numbers, one per scenario", values)
    return tuple(values)


def _alike_before(a, b, t_split: float) -> bool:
    """Whether two disturbances are the same at every instant before t_split (s)."""
    def before(d):
        return (d.step, d.t_step) if d.step != 0.0 and d.t_step < t_split else None
    return a.current == b.current and tuple(a.sines) == tuple(b.sines) and before(a) == before(b)


def _checked_disturbance(name: str, disturbance):
    from .montecarlo import Disturbance
    dist = disturbance or Disturbance()
    if not isinstance(dist, Disturbance):
        raise ParameterError(name, "a hugtot.montecarlo.Disturbance or None", disturbance)
    numbers_ok = all(math.isfinite(x) for x in (dist.current, dist.step, dist.t_step))
    if not (numbers_ok and all(len(sine) == 3 and all(math.isfinite(x) for x in sine) and sine[1] > 0.0
                               for sine in dist.sines)):
        raise ParameterError(name, "finite numbers, each sinusoid (amplitude N, period s > 0, phase rad)",
                             disturbance)
    return dist


class _Ocp:
    """The bounds' optimal control problem, in the move's scaled frame: x = s (z - z0)/L, tau = t/t_ref (the
    exact plan's t5 with the controller's limits), forces in f_max; the state (x, x', the buoyancy force) and
    the controls (the force's rate, the thrust) piecewise constant over RK4 intervals (multiple shooting)."""

    def __init__(self, plant, z_from, z_to, nominal, band, nodes, ipopt_tol, cruise_zone, overshoot, dists):
        from .montecarlo import command_limits
        if not isinstance(plant, Vehicle):
            raise ParameterError("plant", "a hugtot.Vehicle", plant)
        if nominal is not None and not isinstance(nominal, Vehicle):
            raise ParameterError("nominal", "a hugtot.Vehicle or None", nominal)
        self.z0 = check_number("z_from", z_from, 0, "m")
        self.z5 = check_number("z_to", z_to, 0, "m")
        if self.z5 == self.z0:
            raise ParameterError("z_to", "different from z_from (a move to bound)", z_to)
        self.band = check_number("band", band, 0, "m")
        self.L = L = abs(self.z5 - self.z0)
        if not 0.0 < self.band < L:
            raise ParameterError("band", f"within (0, {L:g}) m, the move's length", band)
        if nodes is not None and not (isinstance(nodes, numbers.Integral) and not isinstance(nodes, bool)
                                      and 20 <= nodes <= 20000):
            raise ParameterError("nodes", "an integer from 20 to 20000, or None", nodes)
        if not (isinstance(ipopt_tol, numbers.Real) and math.isfinite(ipopt_tol) and ipopt_tol > 0.0):
            raise ParameterError("ipopt_tol", "a finite number > 0", ipopt_tol)
        self.zone = None
        if cruise_zone is not None:
            self.zone = check_number("cruise_zone", cruise_zone, 1, "m")
            if not self.zone > self.band:
                raise ParameterError("cruise_zone", f"> {self.band:g} m (the band), or None", cruise_zone)
        self.past = None  # the most the depth may pass the target, scaled
        if overshoot is not None:
            # held a hundredth inside at the nodes: the motion between them passed the bar by 0.09 mm on a 5 m
            # ascent's return
            self.past = check_number("overshoot", overshoot, 1, "m") * (1.0 - 1e-2) / L
            if not overshoot >= self.band:
                raise ParameterError("overshoot", f">= {self.band:g} m (the band), or None", overshoot)
        # a move no longer than the zone starts at its edge: none of it is cruise
        self.edge = 1.0 - self.zone / L if self.zone is not None and self.zone < L else None
        self.ipopt_tol = ipopt_tol
        self.ca = _casadi()
        self.plant = plant
        self.f_max, self.thrust, rise, fall = command_limits(plant, nominal)
        self.s = s = 1.0 if self.z5 > self.z0 else -1.0
        # the rates of s f_b, the force toward the target: an ascent's rise is the world's fall (the planner's
        # ascent is the mirror image of a descent)
        self.rate_up, self.rate_down = (rise, fall) if s > 0 else (fall, rise)
        # the exact plan of the limits (thrust braking only): the scale of time and the default guess
        self.ref = plan(Vehicle(plant.a, plant.b, self.f_max, -self.thrust, self.rate_up, self.rate_down),
                        self.z0, self.z5)
        self.t_ref = t_ref = self.ref.t5
        periods = [p for d in dists for _, p, _ in d.sines]
        if nodes is None:
            nodes = int(min(max(200, 12.0 * 1.3 * t_ref / min(periods)) if periods else 200, 8000))
        self.N = int(nodes)
        self.kw = t_ref**2 / (plant.a * L) * self.f_max  # x'' per unit force
        self.kd = plant.b * L / plant.a  # drag, in x'' per x'^2
        self.delta = self.band * (1.0 - 1e-3) / L  # a thousandth inside: the motion between the points stays in
        self.opti = self.ca.Opti()

    def impulse_limit(self, name: str, impulse) -> float:
        """A cruise's thrust impulse (N s, >= 0; None: none) in the scaled units; only with a cruise zone."""
        if impulse is None:
            return 0.0
        if self.zone is None:
            raise ParameterError(name, "None without a cruise_zone (the impulse bounds the cruise's thrust)", impulse)
        j = check_number(name, impulse, 0, "N s")
        if j < 0.0:
            raise ParameterError(name, ">= 0 N s", impulse)
        return j / (self.f_max * self.t_ref)

    def guess_or_plan(self, guess):
        if guess is not None:
            return _checked_guess(guess)
        t = np.linspace(0.0, self.ref.t5, 4001)
        smp = self.ref.sample(t)
        return t, np.asarray(smp.z), np.asarray(smp.w), np.asarray(smp.f_buoyancy), np.asarray(smp.f_thrust)

    def splits(self, guess) -> list[float]:
        """Where a run ends each phase (s): the cruise (with a zone) where it first comes within the zone, the
        approach where it enters the band for good, and the stay."""
        t, z = guess[0], guess[1]
        t_ref = self.t_ref
        out = np.nonzero(np.abs(z - self.z5) > self.band)[0]
        k = min(out[-1] + 1, len(t) - 1) if out.size else 0
        t1 = max(t[k], 2e-3 * t_ref)  # room for a cruise of 1e-3 t_ref before it
        ends = [t1, t1 + min(max(t[-1] - t1, 1e-3 * t_ref), STAY * t_ref)]
        if self.edge is not None:
            inside = np.nonzero(np.abs(z - self.z5) <= self.zone)[0]
            t_zone = t[inside[0]] if inside.size else t1
            ends.insert(0, min(max(t_zone, 1e-3 * t_ref), t1 - 1e-3 * t_ref))
        return ends

    def reach_time(self, d_bound: float) -> float:
        """A time (s) before which the vehicle cannot reach the cruise zone (the band without one): pushed
        toward the target from rest by f_max, the thrust and d_bound at once, its speed stays below both
        F t / a and the speed sqrt(F / b) where the drag balances them."""
        p = self.plant
        force = self.f_max + self.thrust + d_bound
        gap = self.L * (self.edge if self.edge is not None else 1.0 - self.band / self.L)
        t_top = p.a * math.sqrt(force / p.b) / force  # when F t / a reaches the balance speed
        x_top = 0.5 * force / p.a * t_top**2
        if gap <= x_top:
            return math.sqrt(2.0 * gap * p.a / force)
        return t_top + (gap - x_top) / math.sqrt(force / p.b)

    def rest(self):
        return self.ca.vertcat(0.0, 0.0, 0.0)

    def _rk4(self, dist, x, u, tau, h):
        ca, s, f_max, t_ref = self.ca, self.s, self.f_max, self.t_ref
        # the step as at the interval's middle: one on a node (the end of a fixed first phase) is then taken by
        # the interval after it alone, not by the last stage of the one before
        stepped = dist.step * ca.if_else((tau + h / 2) * t_ref >= dist.t_step, 1.0, 0.0)

        def f(x, u, tau):  # x = (x, x', fb) in the move's frame, u = (fb', ft)
            t = tau * t_ref
            d = dist.current + stepped
            for amp, period, phase in dist.sines:
                d = d + amp * ca.sin(2.0 * np.pi * t / period + phase)
            return ca.vertcat(x[1], self.kw * (x[2] + u[1] + s * d / f_max) - self.kd * ca.fabs(x[1]) * x[1], u[0])

        k1 = f(x, u, tau)
        k2 = f(x + h / 2 * k1, u, tau + h / 2)
        k3 = f(x + h / 2 * k2, u, tau + h / 2)
        k4 = f(x + h * k3, u, tau + h)
        return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    def phase(self, dist, n: int, start, length=None):
        """n intervals from scaled time start, of a free length (or the given one): (X, U, T), its dynamics and
        the controller's limits imposed."""
        opti = self.opti
        X, U = opti.variable(3, n + 1), opti.variable(2, n)
        T = opti.variable() if length is None else length
        h = T / n
        for k in range(n):
            opti.subject_to(X[:, k + 1] == self._rk4(dist, X[:, k], U[:, k], start + k * h, h))
        opti.subject_to(opti.bounded(-self.rate_down * self.t_ref / self.f_max, U[0, :],
                                     self.rate_up * self.t_ref / self.f_max))
        opti.subject_to(opti.bounded(-self.thrust / self.f_max, U[1, :], self.thrust / self.f_max))
        opti.subject_to(opti.bounded(-1.0, X[2, :], 1.0))
        if self.past is not None:
            opti.subject_to(X[0, :] <= 1.0 + self.past)
        return X, U, T

    def cruise_limits(self, phase, n: int, limit, used_before):
        """The cruise's terms on a phase: farther than the zone; its thrust's impulse (with what used_before
        spent, scaled) within limit (None: only counted; 0: no thrust). Returns the impulse so far (None
        without a zone)."""
        if self.edge is None:
            return None
        opti, (X, U, T) = self.opti, phase
        opti.subject_to(X[0, :] <= self.edge)
        before = used_before if used_before is not None else 0.0
        if limit == 0.0:  # a set without interior (push = pull = 0) would stall IPOPT: the thrust itself
            opti.subject_to(U[1, :] == 0.0)
            return before
        push, pull = opti.variable(n), opti.variable(n)  # |f_t| = push + pull where the limit binds
        opti.subject_to(U[1, :].T == push - pull)
        opti.subject_to(opti.bounded(0.0, push, self.thrust / self.f_max))
        opti.subject_to(opti.bounded(0.0, pull, self.thrust / self.f_max))
        used = self.ca.sum1(push + pull) * T / n + before
        if limit is not None:
            opti.subject_to(used <= limit)
        return used

    def branch(self, dist, start_state, start, ends, limit, used_before):
        """From start_state at scaled time start: the cruise (with a zone) to the zone's edge, the approach to the
        band and the stay in it. Returns (phases, the settle time, scaled: the end of the approach)."""
        opti = self.opti
        counts = [self.N]
        if self.edge is not None:  # the approach's intervals shared as the guess spends its time
            t0 = start * self.t_ref
            n_cruise = min(max(20, round(self.N * (ends[0] - t0) / (ends[1] - t0))), max(self.N - 20, 20))
            counts = [n_cruise, max(20, self.N - n_cruise)]
        counts.append(max(20, self.N // 2))
        phases, t = [], start
        for n in counts:
            X, U, T = self.phase(dist, n, t)
            opti.subject_to(opti.bounded(1e-4 if len(phases) == len(counts) - 1 else 1e-3, T,
                                         STAY if len(phases) == len(counts) - 1 else 10.0))
            phases.append((X, U, T))
            t = t + T
        opti.subject_to(phases[0][0][:, 0] == start_state)
        for (X, _, _), (X_next, _, _) in zip(phases[:-1], phases[1:]):
            opti.subject_to(X_next[:, 0] == X[:, -1])
        if self.edge is not None:  # the cruise ends at the zone's edge
            self.cruise_limits(phases[0], counts[0], limit, used_before)
            opti.subject_to(phases[0][0][0, counts[0]] == self.edge)
        XA = phases[-2][0]
        opti.subject_to(opti.bounded(1.0 - self.delta, XA[0, -1], 1.0 + self.delta))
        X2, U2, T2 = phases[-1]
        N2 = counts[-1]
        settle = t - T2
        h2 = T2 / N2
        for k in range(N2):
            # within the band between the nodes too (half a step on): held at the nodes alone, the motion between
            # them left the band by tens of micrometres and the true settle came 1.7 % later than the bound's
            mid = self._rk4(dist, X2[:, k], U2[:, k], settle + k * h2, h2 / 2)[0]
            opti.subject_to(opti.bounded(1.0 - self.delta, mid, 1.0 + self.delta))
        opti.subject_to(opti.bounded(1.0 - self.delta, X2[0, :], 1.0 + self.delta))
        opti.subject_to(X2[1, N2] == 0.0)
        # the stay is short (the stop inside the band, from a speed the band's 2 band can absorb) and its steps as
        # fine as the approach's: a long stay of long RK4 steps would let the solver keep the nodes in the band
        # while the motion between them leaves it (its length carries no cost; a trace of it keeps IPOPT off a
        # flat direction)
        return phases, settle

    def initial(self, phases, guess, bounds) -> None:
        """Start IPOPT from a run (arrays t, z, w, f_b, f_t), each phase sampled on its nodes between its bounds
        (s)."""
        t, z, w, fb, ft = guess
        s, L, t_ref, f_max = self.s, self.L, self.t_ref, self.f_max
        for (X, U, T), lo, hi in zip(phases, bounds[:-1], bounds[1:]):
            n = X.shape[1] - 1
            nodes = lo + np.linspace(0.0, hi - lo, n + 1)
            xs = np.vstack([s * (np.interp(nodes, t, z) - self.z0) / L, s * np.interp(nodes, t, w) * t_ref / L,
                            s * np.interp(nodes, t, fb) / f_max])
            self.opti.set_initial(X, xs)
            self.opti.set_initial(U, np.vstack([np.diff(xs[2]) / (np.diff(nodes) / t_ref),
                                                s * np.interp(nodes[:-1], t, ft) / f_max]))
            if not isinstance(T, float):
                self.opti.set_initial(T, (hi - lo) / t_ref)

    def solve(self):
        self.opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "tol": self.ipopt_tol, "max_iter": 3000,
                                                          "sb": "yes", "bound_relax_factor": 0.0})
        t0 = time.perf_counter()
        try:
            sol = self.opti.solve()
            status, val = "solved", sol.value
        except RuntimeError as exc:  # infeasible or not converged: report the last iterate, marked
            status, val = f"not solved: {exc}", self.opti.debug.value
        return status, val, time.perf_counter() - t0

    def result(self, val, phases, settle, el, status) -> Foresight:
        t_ref, f_max, s, L = self.t_ref, self.f_max, self.s, self.L
        lengths = [float(val(T)) * t_ref if not isinstance(T, float) else T * t_ref for _, _, T in phases]
        counts = [X.shape[1] - 1 for X, _, _ in phases]
        t = np.concatenate([sum(lengths[:i]) + np.linspace(0.0, length, n + 1)
                            for i, (length, n) in enumerate(zip(lengths, counts))])
        x = np.concatenate([np.array(val(X)).reshape(3, -1) for X, _, _ in phases], axis=1)
        ft = np.concatenate([np.append(u, u[-1]) for u in (np.array(val(U)).reshape(2, -1)[1] for _, U, _ in phases)])
        t_zone, impulse = 0.0, 0.0
        if self.edge is not None:  # the phases before the approach and the stay are the cruise
            cruise = len(phases) - 2
            t_zone = sum(lengths[:cruise])
            impulse = sum(float(np.sum(np.abs(np.array(val(U)).reshape(2, -1)[1]))) * f_max * length / n
                          for (_, U, _), length, n in zip(phases[:cruise], lengths, counts))
        z = self.z0 + s * L * x[0]
        out = np.nonzero(np.abs(z - self.z5) > self.band)[0]
        entered = float(t[min(out[-1] + 1, len(t) - 1)]) if out.size else 0.0
        return Foresight(float(val(settle)) * t_ref, sum(counts[:-1]), el, status, t, z, s * L / t_ref * x[1],
                         s * f_max * x[2], s * f_max * ft, t_zone, impulse, entered)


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
