"""Data layouts, enumerations, error codes and the tested range: declared once, rendered everywhere.

Every structure that crosses a boundary (the C header, the cffi declarations, the NumPy dtypes,
the Python field lists and the flow source of the planner) is declared here, in the order of its
fields, with the unit and meaning of each field (SymForce's ``generate_types`` in spirit). The
templates print these declarations; nothing copies a field list by hand.
"""
from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class Field:
    name: str
    ctype: str  # "double" or "int"
    unit: str  # SI unit, "" for a pure number or an enumeration
    doc: str
    py_name: str = ""  # the Python name where the C name is a Python keyword

    @property
    def python(self) -> str:
        return self.py_name or self.name

    @property
    def kind(self) -> str:
        """The flow language's type of the field."""
        return "int" if self.ctype == "int" else "float"

    @property
    def dtype(self) -> str:
        return "i4" if self.ctype == "int" else "f8"


@dataclasses.dataclass(frozen=True)
class Layout:
    name: str  # the flow language's struct name
    c_name: str
    doc: str
    fields: tuple[Field, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)


VEHICLE = Layout("Vehicle", "hugtot_vehicle", "Heave model a w' + b |w| w = f + d and actuator limits (eq. 2).", (
    Field("a", "double", "kg", "mass plus added mass, m - Z_wdot"),
    Field("b", "double", "kg/m", "quadratic heave damping, -Z_w|w|"),
    Field("f_max", "double", "N", "largest net buoyancy force (pushes down)"),
    Field("f_min", "double", "N", "thruster braking force, negative"),
    Field("c_up", "double", "N/s", "rate at which the net buoyancy force may rise"),
    Field("c_down", "double", "N/s", "rate at which the net buoyancy force may fall (positive; the paper's c_min = -c_down)"),
))

TRAJECTORY = Layout("Trajectory", "hugtot_trajectory",
                    "A planned move, times from t0 = 0: ramp up to t1, hold to t3, ramp down to t4, brake to t5.", (
    Field("regime", "int", "", "HUGTOT_NONE, HUGTOT_HOLD or HUGTOT_PEAK; HUGTOT_INVALID after an error"),
    Field("direction", "int", "", "+1 descent (z grows), -1 ascent, 0 no move"),
    Field("z0", "double", "m", "start depth"),
    Field("z5", "double", "m", "target depth"),
    Field("t1", "double", "s", "end of the buoyancy ramp up"),
    Field("t3", "double", "s", "start of the ramp down (buoyancy reversal)"),
    Field("t4", "double", "s", "neutral buoyancy reached: the thruster brakes from here"),
    Field("t5", "double", "s", "arrival at rest at z5"),
    Field("z1", "double", "m", "depth at t1"),
    Field("z3", "double", "m", "depth at t3"),
    Field("z4", "double", "m", "depth at t4"),
    Field("w1", "double", "m/s", "heave velocity at t1"),
    Field("w3", "double", "m/s", "heave velocity at t3"),
    Field("w4", "double", "m/s", "heave velocity at t4"),
    Field("peak_force", "double", "N", "largest net buoyancy force of the plan: f_max (hold) or P < f_max (peak)"),
))

STATE = Layout("State", "hugtot_state", "The vehicle's state and forces at one time.", (
    Field("z", "double", "m", "depth, positive down"),
    Field("w", "double", "m/s", "heave velocity, positive down"),
    Field("w_dot", "double", "m/s^2", "heave acceleration"),
    Field("f_buoyancy", "double", "N", "net buoyancy force"),
    Field("f_thrust", "double", "N", "thruster force"),
))

GAINS = Layout("Gains", "hugtot_smc_gains", "Sliding mode controller gains, eqs. (71)-(73) (paper Table 2).", (
    Field("lambda", "double", "1/s", "slope of the sliding surface s = (w - w_d) + lambda (z - z_d); paper: 2",
          py_name="lam"),
    Field("phi", "double", "m/s", "boundary layer width of sat(s/phi); paper: 0.1"),
    Field("D", "double", "N", "disturbance bound in the switching gain K; paper: 2"),
    Field("eta", "double", "m/s^2", "reaching margin in K (times a_max = a); paper: 0.01"),
))

CONTROLLER = Layout("Controller", "hugtot_controller",
                    "The online depth controller: its configuration (set by hugtot_controller_init) and its state "
                    "between steps. Fixed size, no allocation; treat as opaque.", (
    Field("a", "double", "kg", "nominal mass plus added mass"),
    Field("b", "double", "kg/m", "nominal quadratic heave damping"),
    Field("f_max", "double", "N", "nominal largest net buoyancy force"),
    Field("f_min", "double", "N", "nominal thruster force, negative"),
    Field("c_up", "double", "N/s", "nominal rate at which the buoyancy force may rise"),
    Field("c_down", "double", "N/s", "nominal rate at which the buoyancy force may fall"),
    Field("lambda", "double", "1/s", "the gains' lambda: the rate of the final hold", py_name="lam"),
    Field("phi", "double", "m/s", "the gains' boundary layer (kept with them)"),
    Field("D", "double", "N", "the gains' disturbance bound (kept with them)"),
    Field("eta", "double", "m/s^2", "the gains' reaching margin (kept with them)"),
    Field("z_target", "double", "m", "the target depth"),
    Field("assist", "int", "", "HUGTOT_ASSIST_NONE or HUGTOT_ASSIST_THRUSTER"),
    Field("mode", "int", "", "HUGTOT_MODE_CRUISE, _BRAKE, _HOLD or _SLOW"),
    Field("steps", "int", "", "steps taken (saturates): 0 before the first"),
    Field("z_start", "double", "m", "depth at the first step"),
    Field("t_prev", "double", "s", "time of the previous step"),
    Field("w_prev", "double", "m/s", "velocity measured at the previous step"),
    Field("fb_prev", "double", "N", "buoyancy force measured at the previous step"),
    Field("fb_cmd", "double", "N", "buoyancy command of the previous step"),
    Field("ft_cmd", "double", "N", "thrust command of the previous step"),
    Field("d_hat", "double", "N", "estimate of the lumped disturbance (current, swell, model error)"),
    Field("d_seen", "double", "N", "largest |d_hat| seen lately (decays): the plans' margin (assisted, its bound)"),
    Field("f_max_eff", "double", "N", "the engine's largest force as observed (at most the nominal)"),
    Field("c_up_eff", "double", "N/s", "the engine's rising rate as observed (at most the nominal)"),
    Field("c_down_eff", "double", "N/s", "the engine's falling rate as observed (at most the nominal)"),
    Field("rate_seen", "double", "N/s", "the previous step's move while short of its command (+ up, - down, 0 none)"),
    Field("fit_W", "double", "s", "the model fit's weight: its record's length, forgotten with its memory"),
    Field("fit_m1", "double", "", "the fit's weighted mean of the force regressor -f/f_max"),
    Field("fit_m2", "double", "", "the fit's weighted mean of the drag regressor -b |w| w/f_max"),
    Field("fit_my", "double", "", "the fit's weighted mean of the lumped force over f_max"),
    Field("fit_S11", "double", "s", "the fit's centered scatter of the force regressor"),
    Field("fit_S12", "double", "s", "the fit's centered scatter of the force and drag regressors"),
    Field("fit_S22", "double", "s", "the fit's centered scatter of the drag regressor"),
    Field("fit_S1y", "double", "s", "the fit's centered scatter of the force regressor and the lumped force"),
    Field("fit_S2y", "double", "s", "the fit's centered scatter of the drag regressor and the lumped force"),
    Field("fit_Syy", "double", "s", "the fit's centered scatter of the lumped force"),
    Field("fit_p", "double", "", "the fitted force-gain error: the model's mass is a/(1 - p)"),
    Field("fit_q", "double", "", "the fitted drag error: the model's damping is (1 + q) b/(1 - p)"),
    Field("fit_doubt", "double", "", "the force-gain error p the fit may hide (from its residual and its ridge)"),
    Field("d_slow", "double", "N", "the disturbance estimate as an engine at its learnt rates can follow it"),
    Field("d_fast_seen", "double", "N", "largest |d_hat - d_slow| seen lately (decays): what the engine cannot take"),
    Field("help_seen", "double", "N", "largest disturbance against the move seen lately (decays): help that may go"),
    Field("sched_t", "double", "s", "when the schedule the thruster keeps starts (the cruise's start)"),
    Field("sched_z", "double", "m", "depth the schedule starts from"),
    Field("sched_w", "double", "m/s", "velocity the schedule starts from"),
    Field("sched_fb", "double", "N", "buoyancy force the schedule starts from"),
    Field("ft_push", "double", "N", "the part of the last thrust command that pushed to keep the schedule"),
    Field("fit_p0", "double", "", "the force-gain error the fit's ridge returns to (0, or a slicker model learnt)"),
    Field("fit_q0", "double", "", "the drag error the fit's ridge returns to (0, or a slicker model learnt)"),
    Field("t_start", "double", "s", "time of the first step (the estimate converges from zero after it)"),
    Field("fast_side", "double", "", "the side (+1, -1; 0 none yet) the estimate's fast part was last seen beyond"),
    Field("fast_flip_t", "double", "s", "when the fast part last crossed to that side"),
    Field("swell_half", "double", "s", "the time between its last two crossings: the swell's half period (0: none)"),
    Field("swell_rho", "double", "", "a swell's share of the brake's reserve at the present speed (1: all of it)"),
    Field("help_slow", "double", "N", "the part of the disturbance against the move an engine at its rates follows"),
))

LAYOUTS = (VEHICLE, TRAJECTORY, STATE, GAINS, CONTROLLER)

#: The fields of a State that a replan starts from (the rest are the planner's to compute)
START = ("z", "w", "f_buoyancy")

#: What the paper's recipe returns besides its trajectory (hugtot_plan_paper's out-pointers, in order)
PAPER_EXTRAS = (
    Field("t2", "double", "s", "the recipe's end of segment 2 (its hold switches to the terminal-velocity line)"),
    Field("z5_exact_dynamics", "double", "m", "where the recipe's switching times stop the vehicle under eq. (2)"),
    Field("t5_exact_dynamics", "double", "s", "when they stop it"),
)


@dataclasses.dataclass(frozen=True)
class Enum:
    name: str  # flow language name (Regime.HOLD) and Python class name
    prefix: str  # of its members' names: Python module constants <prefix><MEMBER>, C HUGTOT_<prefix><MEMBER>
    c_type: str  # the C enum's tag
    doc: str
    members: tuple[tuple[str, int, str], ...]

    def py_name(self, member: str) -> str:
        return self.prefix + member

    def c_name(self, member: str) -> str:
        return "HUGTOT_" + self.prefix + member


REGIME = Enum("Regime", "", "hugtot_regime", "Which limits the plan reaches (Ruckig's ReachedLimits, in our words).", (
    ("INVALID", -1, "not a plan: what a failed call leaves in *out"),
    ("NONE", 0, "no move: z5 = z0"),
    ("HOLD", 1, "the buoyancy force reaches f_max and holds it (deep move)"),
    ("PEAK", 2, "the buoyancy force peaks at P < f_max and ramps down at once (short move, not in the paper)"),
))

ASSIST = Enum("Assist", "ASSIST_", "hugtot_assist", "What the online controller may use the thruster for.", (
    ("NONE", 0, "buoyancy first (the paper's philosophy): the thruster only brakes and holds at the end"),
    ("THRUSTER", 1, "the thruster also rejects the disturbance on the way"),
))

MODE = Enum("Mode", "MODE_", "hugtot_mode", "What the online controller is doing.", (
    ("CRUISE", 0, "following the plan from the measured state, replanned every step"),
    ("BRAKE", 1, "braking with the thruster to stop at the target"),
    ("HOLD", 2, "holding the target with the thruster, the buoyancy engine cancelling the disturbance"),
    ("SLOW", 3, "buoyancy first outside the hold zone: the engine braking past neutral, the thruster off"),
))

ENUMS = (REGIME, ASSIST, MODE)


@dataclasses.dataclass(frozen=True)
class Limit:
    """A tested range [lo, hi] of one input, with its unit and what it bounds."""

    name: str  # the flow language's constant prefix (RANGE_<NAME>_LO, _HI)
    lo: float
    hi: float
    unit: str
    what: str


#: The range over which every target is tested (property tests, reference set, fuzzing); inputs
#: outside are refused with an error naming the parameter and this range.
RANGES = (
    Limit("A", 1.0, 1e4, "kg", "a"),
    Limit("B", 0.1, 1e4, "kg/m", "b"),
    Limit("F_MAX", 0.01, 1e4, "N", "f_max"),
    Limit("F_MIN", -1e4, -0.01, "N", "f_min"),
    Limit("RAMP", 0.1, 3600.0, "s", "ramp time f_max/c_up or f_max/c_down"),
    Limit("DEPTH", -11000.0, 11000.0, "m", "depth"),
    # a move is none (0) or at least a nanometre: far below any depth sensor, far above where doubles
    # lose the ramp's x^3/6
    Limit("DISTANCE", 1e-9, 11000.0, "m", "move |z5 - z0| (or 0)"),
    # a moving start state (replanning) may be faster than the hold's terminal velocity sqrt(f_max/b),
    # after a disturbance or a thruster push, up to this many times it
    Limit("SPEED", 0.0, 10.0, "sqrt(f_max/b)", "heave velocity of a start state"),
)


def limit(name: str) -> Limit:
    return next(r for r in RANGES if r.name == name)


def _g(v: float) -> str:
    return f"{v:g}"


def _range_text(name: str) -> str:
    r = limit(name)
    return f"in [{_g(r.lo)}, {_g(r.hi)}] {r.unit}"


#: Error codes shared by every target: (code, name, message naming the parameter and its valid range).
ERRORS = (
    (-1, "A", f"a (mass plus added mass) must be {_range_text('A')}"),
    (-2, "B", f"b (quadratic damping) must be {_range_text('B')}"),
    (-3, "F_MAX", f"f_max (largest net buoyancy force) must be {_range_text('F_MAX')}"),
    (-4, "F_MIN", f"f_min (thruster braking force) must be {_range_text('F_MIN')}"),
    (-5, "C_UP", f"c_up (rate at which buoyancy may rise) must give a ramp time f_max/c_up {_range_text('RAMP')}"),
    (-6, "C_DOWN", f"c_down (rate at which buoyancy may fall) must give a ramp time f_max/c_down "
                   f"{_range_text('RAMP')}"),
    (-7, "Z0", f"z0 (start depth) must be {_range_text('DEPTH')}"),
    (-8, "Z5", f"z5 (target depth) must be {_range_text('DEPTH')}"),
    (-9, "NO_CONVERGENCE", "the junction solve did not converge"),
    (-10, "PAPER_SHORT", "the paper's recipe covers only deep moves (its t3 < t2); use the exact method"),
    (-11, "NULL", "a required pointer argument is NULL"),
    (-12, "STATE", "the state must move toward the target or rest (w >= 0 for a descent) at most "
                   f"{_g(limit('SPEED').hi)} sqrt(f_max/b), with a buoyancy force between 0 and f_max pushing "
                   "toward it, all finite"),
    (-13, "OVERSHOOT", "the target is closer than the minimum stopping distance from this state (overshoot)"),
    (-14, "DISTANCE", f"the move |z5 - z0| must be 0 or {_range_text('DISTANCE')}"),
    (-15, "TIME", "t (sample time) must be finite, s"),
    (-16, "TRAJECTORY", "the trajectory is not a valid plan for this vehicle (regime, times, depths or forces)"),
    (-17, "CHECK", "the plan failed its check (times ordered, depths inside the move, stop at the target): "
                   "please report the inputs"),
    (-18, "GAINS", "the SMC gains must be finite with lambda > 0 1/s, phi > 0 m/s, D >= 0 N and eta >= 0 m/s^2"),
    (-19, "SMC_STATE", "the SMC's measured state (z m, w m/s) and desired state (z, w, w_dot) must be finite and "
                       "give a finite force"),
    (-20, "ASSIST", "assist must be HUGTOT_ASSIST_NONE (0) or HUGTOT_ASSIST_THRUSTER (1)"),
    (-21, "TARGET", f"z_target (target depth) must be {_range_text('DEPTH')}"),
    (-22, "MEASURED", f"the measured state must be finite: z {_range_text('DEPTH')}, w m/s, f_buoyancy N"),
    (-23, "STEP_TIME", "t (s) must be finite and later than the previous step's"),
    (-24, "CONTROLLER", "the controller is not initialised (hugtot_controller_init) or was overwritten"),
)

ERROR_CODES = {name: code for code, name, _ in ERRORS}
