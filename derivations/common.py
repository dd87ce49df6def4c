"""Shared symbols, the substitution checks, and the ledger the audit reads.

Every derived result passes through :func:`check_zero` (symbolic substitution,
then the same unreduced residual evaluated at :data:`DPS` digits at seeded
points) and, where a closed form meets a transcendental function, through
:func:`check_numeric` (a 30-digit oracle at seeded random points). Each check
is recorded with its residual, its tolerance and the result it supports (the
key of the innermost :func:`supports` in force), so the audit can print the
evidence beside the formula. A failed check raises :class:`DerivationError`,
which makes ``make derive`` and ``make audit`` fail.
"""
from __future__ import annotations

import dataclasses
import functools
import random
import sys
from typing import Callable, Iterable

import mpmath
import sympy as sp
from sympy.core.function import AppliedUndef

#: Digits used by every numerical oracle in the derivations.
DPS = 30
#: Seed of every random parameter point, so that a failure reproduces.
SEED = 20240521
#: Points at which a symbolic check's unreduced residual is also evaluated at DPS digits.
SYMBOLIC_POINTS = 3
#: Relative tolerance of that evaluation: |residual| over the magnitude of its terms (DPS = 30 leaves
#: five digits for rounding in the evaluation itself).
SYMBOLIC_TOL = 1e-25

# Vehicle parameters (SPEC section 1). All positive except f_min.
a, b = sp.symbols("a b", positive=True)  # kg, kg/m
f_max = sp.Symbol("f_max", positive=True)  # N
f_min = sp.Symbol("f_min", negative=True)  # N
c = sp.Symbol("c", positive=True)  # N/s, magnitude of a buoyancy rate
t = sp.Symbol("t", real=True)  # s
x = sp.Symbol("x", nonnegative=True)  # Airy variable (dimensionless)


class DerivationError(AssertionError):
    """A derived result failed its substitution or numerical check."""


def heave_ode(w, var, force) -> sp.Eq:
    """Eq. (2) for motion in the direction of the force (w >= 0 on a descent): a dw/dvar + b w^2 = force."""
    return sp.Eq(a * sp.Derivative(w, var) + b * w**2, force)


# --------------------------------------------------------------------------- the results the audit prints
@dataclasses.dataclass(frozen=True)
class Result:
    """One derived result, as the audit shows it: every formula is a SymPy object that was checked.

    ``ode`` and ``conditions`` state the problem, ``solution`` and ``constants`` the answer (each an
    ``sp.Eq`` or a tuple ``(lhs, rhs)``), ``symbols`` defines what first appears here (symbol,
    meaning with its unit), ``substituted`` says in prose what was substituted into what, ``paper``
    gives the paper's equation numbers ("" when the paper has none), ``emitted`` pairs a printed
    object with the names under which the code generator uses it.
    """

    key: str
    title: str
    paper: str = ""
    ode: tuple = ()
    conditions: tuple = ()
    solution: tuple = ()
    constants: tuple = ()
    symbols: tuple = ()
    substituted: str = ""
    note: str = ""
    bare: tuple = ()  # independent variables the printer may omit in w(s), y(t)


_REGISTRY: dict[str, Result] = {}


def register(key: str, title: str, **parts) -> Result:
    """Record a checked result for the audit (last registration wins)."""
    res = Result(key, title, **parts)
    _REGISTRY[key] = res
    return res


def registry() -> list[Result]:
    return list(_REGISTRY.values())


# --------------------------------------------------------------------------- the ledger of checks
@dataclasses.dataclass
class Check:
    """One check as the evidence appendix prints it."""

    section: str  # key of the result it supports
    what: str  # what was checked (prose with $...$ math)
    method: str  # "symbolic", "oracle" (30-digit reference) or "bound" (a proven or measured bound)
    residual: float | None  # worst residual at DPS digits (relative for symbolic checks); None if not evaluable
    tol: float
    points: int  # seeded points evaluated
    calls: int = 1
    relation: str = "<="  # ">" for a refutation: the paper's printed form must fail by more than tol

    @property
    def passed(self) -> bool:
        if self.residual is None:
            return self.relation == "<="
        return self.residual <= self.tol if self.relation == "<=" else self.residual > self.tol


_LEDGER: dict[tuple[str, str], Check] = {}
_SECTION: list[str] = []


class supports:
    """Every check made inside attributes to the result ``key``: a decorator or a ``with`` block."""

    def __init__(self, key: str):
        self.key = key

    def __enter__(self):
        _SECTION.append(self.key)
        return self

    def __exit__(self, *exc):
        _SECTION.pop()
        return False

    def __call__(self, fn):
        @functools.wraps(fn)
        def wrapper(*args, **kwargs):
            with self:
                return fn(*args, **kwargs)
        return wrapper


def _current_section() -> str:
    if _SECTION:
        return _SECTION[-1]
    # a check outside any derivation (the declarations in specs.py): name it after its caller
    frame = sys._getframe(3)  # _current_section <- _record <- check_* <- the caller
    module = frame.f_globals.get("__name__", "?").rsplit(".", 1)[-1]
    return f"{module}.{frame.f_code.co_name}"


def _record(what: str, method: str, residual, tol: float, points: int, relation: str = "<=",
            section: str | None = None) -> None:
    key = (section or _current_section(), what)
    old = _LEDGER.get(key)
    if old is None:
        _LEDGER[key] = Check(key[0], what, method, residual, tol, points, relation=relation)
        return
    old.calls += 1
    if residual is not None and (old.residual is None or residual > old.residual):
        old.residual = residual


def ledger() -> list[Check]:
    return list(_LEDGER.values())


def checks_done() -> list[str]:
    return [chk.what for chk in _LEDGER.values()]


def reduce(expr: sp.Expr) -> sp.Expr:
    """Reduce an expression that should vanish: expand, cancel as a rational function, then simplify."""
    e = sp.expand(expr)
    if e == 0:
        return e
    e = sp.cancel(sp.together(e))
    if e == 0:
        return e
    return sp.simplify(e)


def is_zero(expr: sp.Expr) -> bool:
    return reduce(expr) == 0


# --------------------------------------------------------------------------- 30-digit evaluation of a residual
def _magnitude(e: sp.Expr) -> sp.Expr:
    """The size of a residual's terms: its sums and products with every term made positive."""
    if e.is_Add:
        return sp.Add(*[_magnitude(t_) for t_ in e.args])
    if e.is_Mul:
        return sp.Mul(*[_magnitude(t_) for t_ in e.args])
    if e.is_Pow and e.exp.is_Integer and e.exp > 0:
        return _magnitude(e.base) ** e.exp
    return sp.Abs(e)


def _test_functions(expr: sp.Expr, rng: random.Random) -> sp.Expr:
    """Replace every unknown function by a smooth positive one with seeded coefficients, then evaluate the
    derivatives: a residual that vanishes for every function Y must vanish for this one."""
    for app in sorted(expr.atoms(AppliedUndef), key=str):
        n = len(app.args)
        us = sp.symbols(f"_u0:{n}")
        cs = [sp.Rational(rng.randint(3, 9), 10) for _ in range(2 * n + 2)]
        body = cs[0] * sp.exp(sum(ci * ui for ci, ui in zip(cs[1:n + 1], us))) + \
            sum(ci * ui**2 for ci, ui in zip(cs[n + 1:2 * n + 1], us)) + cs[-1]
        expr = expr.replace(app.func, sp.Lambda(us, body))
    return expr.doit()


def _point_value(s: sp.Symbol, rng: random.Random) -> sp.Rational:
    v = sp.Rational(rng.randint(30, 90), 100)  # inside (0, 1): valid for every ratio and rate we use
    return -v if s.is_negative or s.is_nonpositive else v


def numeric_residual(expr: sp.Expr, n: int = SYMBOLIC_POINTS, seed: int = SEED) -> tuple[float | None, int]:
    """Worst |expr| / magnitude of its terms at ``n`` seeded points, at DPS digits; (None, 0) if not evaluable."""
    rng = random.Random(f"{seed}:{sp.srepr(expr)[:200]}")
    try:
        concrete = _test_functions(sp.sympify(expr), rng)
    except Exception:  # noqa: BLE001 - a form SymPy cannot evaluate stays symbolic-only
        return None, 0
    if concrete.atoms(AppliedUndef, sp.Derivative, sp.Subs):
        return None, 0
    syms = sorted(concrete.free_symbols, key=str)
    mods = [{"sat": lambda y: max(-1, min(1, y))}, "mpmath"]
    try:
        f_val = sp.lambdify(syms, concrete, mods)
        f_mag = sp.lambdify(syms, _magnitude(concrete), mods)
    except Exception:  # noqa: BLE001
        return None, 0
    worst, done = 0.0, 0
    with mpmath.workdps(DPS):
        for _ in range(n):
            pt = [mpmath.mpf(v.p) / v.q for v in (_point_value(s, rng) for s in syms)]
            try:
                val, mag = f_val(*pt), f_mag(*pt)
            except (ZeroDivisionError, ValueError, OverflowError):
                continue
            if isinstance(val, mpmath.mpc) or isinstance(mag, mpmath.mpc):
                continue
            mag = abs(mag)
            rel = abs(val) / mag if mag > 0 else abs(val)
            worst = max(worst, float(rel))
            done += 1
    return (worst if done else None), done


def check_zero(expr: sp.Expr, what: str, how: Callable[[sp.Expr], sp.Expr] | None = None) -> None:
    """Assert that ``expr`` vanishes: reduced by ``how`` (default :func:`reduce`) to exactly 0, and, evaluated
    unreduced at DPS digits at seeded points, below SYMBOLIC_TOL relative to its terms."""
    reduced = (how or reduce)(expr)
    if how is not None and reduced != 0:
        reduced = reduce(reduced)
    if reduced != 0:
        raise DerivationError(f"substitution check failed: {what}: residual {reduced}")
    worst, points = numeric_residual(expr)
    if worst is not None and not worst <= SYMBOLIC_TOL:
        raise DerivationError(f"substitution check failed at {DPS} digits: {what}: relative residual {worst:.3g}")
    _record(what, "symbolic", worst, SYMBOLIC_TOL, points)


def check_bound(value, bound, what: str) -> None:
    """Assert a proven or measured bound: ``value`` (e.g. a truncation tail) must not exceed ``bound``."""
    v = float(value)
    if not v <= float(bound):
        raise DerivationError(f"bound check failed: {what}: {v:.3g} > {float(bound):.3g}")
    _record(what, "bound", v, float(bound), 1)


def record_refutation(section: str, what: str, value, floor) -> bool:
    """Record that the paper's printed form fails: ``value`` (its residual or effect) must exceed ``floor``.

    Returns whether it does; the errata module raises if any erratum is not confirmed.
    """
    _record(what, "refutes", float(value), float(floor), 1, relation=">", section=section)
    return float(value) > float(floor)


def record_confirmation(section: str, what: str, value, bound) -> bool:
    """Record a computed confirmation of a correction: ``value`` must not exceed ``bound``."""
    _record(what, "confirms", float(value), float(bound), 1, section=section)
    return float(value) <= float(bound)


def random_points(symbols: Iterable[sp.Symbol], ranges: dict[sp.Symbol, tuple[float, float]], n: int,
                  seed: int = SEED) -> list[dict[sp.Symbol, mpmath.mpf]]:
    """Seeded random points, log-uniform inside ``ranges`` (sign kept)."""
    rng = random.Random(seed)
    points = []
    for _ in range(n):
        pt = {}
        for s in symbols:
            lo, hi = ranges[s]
            sign = -1 if hi < 0 else 1
            lo, hi = sorted((abs(lo), abs(hi)))
            u = rng.random()
            pt[s] = sign * mpmath.mpf(lo) * (mpmath.mpf(hi) / lo) ** u
        points.append(pt)
    return points


def check_numeric(residual: Callable[[dict], mpmath.mpf], points: list[dict], what: str,
                  tol: float = 1e-20) -> float:
    """Evaluate ``residual`` at each point at :data:`DPS` digits; all must be below ``tol``."""
    worst = 0.0
    with mpmath.workdps(DPS):
        for pt in points:
            r = abs(residual(pt))
            worst = max(worst, float(r))
            if not r <= tol:
                raise DerivationError(f"numerical check failed: {what}: residual {mpmath.nstr(r, 5)} at {pt}")
    _record(what, "oracle", worst, tol, len(points))
    return worst
