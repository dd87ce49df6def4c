"""Scenarios for the online controller across its envelope, and the closed loop in C that runs them.

A scenario is a nominal vehicle, the true plant (its a, b, engine force and rates off the nominal), a move,
a disturbance (constant currents, steps, sinusoids of period 2-200 s and sums, |d| <= 10 % of f_max), the
assist mode and the step. ``run`` feeds them to tests/c/closed_loop.c; ``reference`` computes the arrival
time each bar is measured against, and says why where physics moves it.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import random
import subprocess

import numpy as np

import cbuild
import hugtot
import hugtot_gen
from hugtot import montecarlo
from conftest import ROOT

#: the envelope of the true plant around the nominal: (low, high) factors (the campaigns' default errors)
ENVELOPE = {k: (1.0 + lo, 1.0 + hi) for k, (lo, hi) in montecarlo.DEFAULT_ERRORS.items()}
D_FRACTION = montecarlo.DEFAULT_BOUND_FRACTION  # |d| <= 10 % of f_max
BAR = montecarlo.BARS
FINAL_BAND, OVERSHOOT_MAX = montecarlo.FINAL_BAND, montecarlo.OVERSHOOT_MAX


@dataclasses.dataclass(frozen=True)
class Disturbance:
    """d(t) = d0 + step [t >= t_step] + s1 sin(2 pi t / p1) + s2 sin(2 pi t / p2), N (p = 0: no sinusoid): the
    campaigns' disturbance (hugtot.montecarlo.Disturbance) with at most two sinusoids of phase 0."""

    d0: float = 0.0
    step: float = 0.0
    t_step: float = 0.0
    s1: float = 0.0
    p1: float = 0.0
    s2: float = 0.0
    p2: float = 0.0

    @functools.cached_property
    def general(self) -> montecarlo.Disturbance:
        sines = tuple((s, p, 0.0) for s, p in ((self.s1, self.p1), (self.s2, self.p2)) if p > 0.0)
        return montecarlo.Disturbance(self.d0, self.step, self.t_step, sines)

    def __call__(self, t):
        return self.general(t)

    @property
    def bound(self) -> float:
        return self.general.bound

    @property
    def constant(self) -> bool:
        return self.step == 0.0 and self.s1 == 0.0 and self.s2 == 0.0


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    nominal: hugtot.Vehicle
    plant: hugtot.Vehicle
    z0: float
    z_to: float
    dist: Disturbance
    assist: str = "none"
    dt: float = 0.01

    @property
    def move(self) -> float:
        return abs(self.z_to - self.z0)


def disturbances(f_max: float, rng: random.Random) -> dict:
    """Each shape of the envelope at its bound (10 % of f_max), with a seeded phase of the sums."""
    D = D_FRACTION * f_max
    p_short, p_long = rng.uniform(2.0, 20.0), rng.uniform(20.0, 200.0)
    return {"none": Disturbance(), "current+": Disturbance(d0=D), "current-": Disturbance(d0=-D),
            "step+": Disturbance(step=D, t_step=rng.uniform(5.0, 40.0)),
            "step-": Disturbance(step=-D, t_step=rng.uniform(5.0, 40.0)),
            "sin2": Disturbance(s1=D, p1=2.0), "sin10": Disturbance(s1=D, p1=10.0),
            "sin200": Disturbance(s1=D, p1=200.0),
            "sum+": Disturbance(d0=0.5 * D, s1=0.25 * D, p1=p_short, s2=0.25 * D, p2=p_long),
            "sum-": Disturbance(d0=-0.5 * D, s1=0.25 * D, p1=p_short, s2=0.25 * D, p2=p_long)}


def plant_errors() -> dict:
    """The corners of the envelope that matter (each factor at an end) and the nominal plant."""
    lo = {k: v[0] for k, v in ENVELOPE.items()}
    hi = {k: v[1] for k, v in ENVELOPE.items()}
    return {"nominal": {"a": 1.0, "b": 1.0, "f_max": 1.0, "rates": 1.0},
            "slow": {"a": hi["a"], "b": hi["b"], "f_max": lo["f_max"], "rates": lo["rates"]},
            "fast": {"a": lo["a"], "b": lo["b"], "f_max": hi["f_max"], "rates": hi["rates"]},
            "heavy, slick": {"a": hi["a"], "b": lo["b"], "f_max": 1.0, "rates": 1.0},
            "light, draggy": {"a": lo["a"], "b": hi["b"], "f_max": 1.0, "rates": 1.0},
            "weak engine": {"a": 1.0, "b": 1.0, "f_max": lo["f_max"], "rates": lo["rates"]},
            "strong engine": {"a": 1.0, "b": 1.0, "f_max": hi["f_max"], "rates": hi["rates"]}}


def true_plant(v: hugtot.Vehicle, e: dict) -> hugtot.Vehicle:
    return hugtot.Vehicle(v.a * e["a"], v.b * e["b"], v.f_max * e["f_max"], v.f_min, v.c_up * e["rates"],
                          v.c_down * e["rates"])


def random_vehicle(rng: random.Random) -> hugtot.Vehicle:
    """A vehicle from the tested range whose hold speed sqrt(f_max/b) is 0.05-3 m/s (a glider) and whose
    thruster can brake it (|f_min| >= f_max / 5)."""
    R = hugtot_gen.RANGES
    lu = lambda lo, hi: lo * (hi / lo) ** rng.random()  # noqa: E731
    while True:
        f_max = lu(0.05, 500.0)
        b = lu(max(R["B"][0], f_max / 9.0), min(R["B"][1], f_max / 0.0025, R["A"][1] / 2.0))
        a = lu(max(R["A"][0], 2.0 * b), min(R["A"][1], 400.0 * b))
        f_min = -min(lu(f_max / 5.0, 5.0 * f_max), -R["F_MIN"][0])
        ramp = lu(2.0, 120.0)
        v = hugtot.Vehicle(a, b, f_max, f_min, f_max / ramp, f_max / lu(2.0, 120.0))
        if 0.05 <= math.sqrt(f_max / b) <= 3.0:
            return v


def step_for(v: hugtot.Vehicle, move: float) -> float:
    """A control step a vehicle's firmware would run: 10 ms, or finer for a quick vehicle (1/200 of its
    time constant a/sqrt(b f_max) or of the shortest ramp)."""
    tc = v.a / math.sqrt(v.b * v.f_max)
    return min(0.01, tc / 200.0, v.ramp_up_time / 200.0, v.ramp_down_time / 200.0)


def matrix(n_vehicles: int, seed: int, moves=(1.0, 5.0, 40.0, 300.0, 1000.0), assist="none", per_vehicle=None):
    """Scenarios over the envelope: the paper's vehicle and n_vehicles random ones, moves both ways, every
    disturbance shape and plant corner (per_vehicle: a seeded sample of that many per vehicle)."""
    rng = random.Random(seed)
    vehicles = [hugtot.PAPER_VEHICLE] + [random_vehicle(rng) for _ in range(n_vehicles)]
    out = []
    for iv, v in enumerate(vehicles):
        cases = []
        for move in moves:
            for sign in (1.0, -1.0):
                z0 = rng.uniform(0.0, 100.0) + (move if sign < 0 else 0.0)
                for dn, d in disturbances(v.f_max, rng).items():
                    for en, e in plant_errors().items():
                        cases.append(Scenario(f"vehicle {iv} {en} {dn} {sign * move:g} m", v, true_plant(v, e), z0,
                                              z0 + sign * move, d, assist, step_for(v, move)))
        if per_vehicle is not None and per_vehicle < len(cases):
            cases = rng.sample(cases, per_vehicle)
        out += cases
    return out


def named(seed: int, assist: str, *names: str) -> list[Scenario]:
    """The scenarios of the matrix the tests name (three random vehicles beside the paper's, a seed, 100 per
    vehicle) with these names, in the matrix's order; each name must be there."""
    cases = [sc for sc in matrix(3, seed, assist=assist, per_vehicle=100) if sc.name in names]
    assert len(cases) == len(names), (names, [sc.name for sc in cases])
    return cases


def reference(sc: Scenario) -> tuple[float, str]:
    """The arrival time a bar is measured against, and what moved it from the exact plan of the true plant
    (hugtot.montecarlo.reference: the campaigns' and these tests' one definition)."""
    return montecarlo.reference(sc.nominal, sc.plant, sc.z0, sc.z_to, sc.assist, sc.dist.bound, sc.dist.d0)


def cruise_floor(sc: Scenario) -> tuple[float, str]:
    """The thruster impulse the exact plan itself spends outside the cruise zone (hugtot.montecarlo.cruise_floor)."""
    floor = montecarlo.cruise_floor(sc.plant, sc.z0, sc.z_to)
    return floor, "the plan itself brakes outside the cruise zone" if floor else ""


def t_end(sc: Scenario) -> float:
    return 1.5 * reference(sc)[0] + 30.0


def exe(tmp_path) -> str:
    """The closed-loop driver, compiled once per session directory."""
    out = tmp_path / "closed_loop"
    if not out.exists():
        sim = ROOT / "src" / "hugtot" / "csrc"
        subprocess.run([cbuild.gcc(), "-std=c99", "-O2", "-I", str(cbuild.C_DIR), "-I", str(sim),
                        str(ROOT / "tests" / "c" / "closed_loop.c"), str(sim / "hugtot_sim.c"), str(cbuild.C_DIR / "hugtot.c"),
                        "-o", str(out), "-lm"], check=True, capture_output=True, text=True)
    return str(out)


def _line(sc: Scenario, end: float, trace: int) -> str:
    v, p = sc.nominal, sc.plant
    g = hugtot.PAPER_GAINS
    vals = [v.a, v.b, v.f_max, v.f_min, v.c_up, v.c_down, p.a, p.b, p.f_max, p.f_min, p.c_up, p.c_down,
            g.lam, g.phi, g.D, g.eta, sc.z0, sc.z_to]
    head = " ".join(float(x).hex() for x in vals)
    d = sc.dist.general
    tail = " ".join([float(d.current).hex(), float(d.step).hex(), float(d.t_step).hex(), str(len(d.sines))]
                    + [float(x).hex() for sine in d.sines for x in sine])
    return f"{head} {1 if sc.assist == 'thruster' else 0} {float(sc.dt).hex()} {float(end).hex()} {tail} {trace}"


@dataclasses.dataclass
class Outcome:
    code: int
    settle: float | None
    overshoot: float
    final: float
    cruise_impulse: float
    impulse: float
    violation: bool
    trace: np.ndarray | None = None


def run(exe_path: str, scenarios, trace: bool = False, ends=None) -> list[Outcome]:
    """Run scenarios through the C closed loop (t_end each: 1.5 reference + 30 s unless given)."""
    ends = ends or [t_end(sc) for sc in scenarios]
    text = "\n".join(_line(sc, e, int(trace)) for sc, e in zip(scenarios, ends)) + "\n"
    out = subprocess.run([exe_path], input=text, capture_output=True, text=True, timeout=3000, check=True).stdout
    results, rows = [], []
    for ln in out.splitlines():
        if ln.startswith("result"):
            f = ln.split()
            settle = float(f[2])
            results.append(Outcome(int(f[1]), None if settle < 0 else settle, float(f[3]), float(f[4]), float(f[5]),
                                   float(f[6]), f[7] != "0", np.array(rows) if trace else None))
            rows = []
        elif ln == "end":
            continue
        elif trace:
            rows.append([float(x) for x in ln.split()])
    return results


def verdict(sc: Scenario, o: Outcome) -> tuple[bool, str]:
    """Whether the outcome holds every bar, and the figures."""
    t_ref, why = reference(sc)
    bar = BAR[sc.assist]
    floor, why_floor = cruise_floor(sc) if sc.assist == "none" else (0.0, "")
    ratio = o.settle / t_ref if o.settle is not None else math.inf
    ok = montecarlo.holds(sc.assist, o.code, ratio if o.settle is not None else None, o.final, o.overshoot, not o.violation,
                          o.cruise_impulse, floor)
    why = "; ".join(x for x in (why, why_floor) if x)
    return ok, (f"{sc.name}: settle/reference {ratio:.4f} (bar {bar}{'; ' + why if why else ''}), overshoot "
                f"{o.overshoot * 100:.2f} cm, final {o.final * 1000:.2f} mm, cruise impulse {o.cruise_impulse:.3f} N s"
                f"{', limits exceeded' if o.violation else ''}{f', code {o.code}' if o.code else ''}")
