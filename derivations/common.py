"""Shared symbols, the substitution checks, and the registry the audit reads.

Every derived result passes through :func:`check_zero` (symbolic substitution)
and, where a closed form meets a transcendental function, through
:func:`check_numeric` (30-digit mpmath evaluation at seeded random points).
A failed check raises :class:`DerivationError`, which makes ``make derive``
and ``make audit`` fail.
"""
from __future__ import annotations

import dataclasses
import random
from typing import Callable, Iterable

import mpmath
import sympy as sp

#: Digits used by every numerical oracle in the derivations.
DPS = 30
#: Seed of every random parameter point, so that a failure reproduces.
SEED = 20240521

# Vehicle parameters (SPEC section 1). All positive except f_min.
a, b = sp.symbols("a b", positive=True)  # kg, kg/m
f_max = sp.Symbol("f_max", positive=True)  # N
f_min = sp.Symbol("f_min", negative=True)  # N
c = sp.Symbol("c", positive=True)  # N/s, magnitude of a buoyancy rate
t = sp.Symbol("t", real=True)  # s
x = sp.Symbol("x", nonnegative=True)  # Airy variable (dimensionless)


class DerivationError(AssertionError):
    """A derived result failed its substitution or numerical check."""


@dataclasses.dataclass(frozen=True)
class Result:
    """One derived result, as the audit shows it."""

    key: str
    title: str
    latex: str
    paper: str  # the paper equation it replaces, or "" if the paper has none
    note: str = ""


_REGISTRY: dict[str, Result] = {}
_CHECKS: list[str] = []


def register(key: str, title: str, latex: str, paper: str = "", note: str = "") -> None:
    """Record a checked result for the audit (last registration wins)."""
    _REGISTRY[key] = Result(key, title, latex, paper, note)


def registry() -> list[Result]:
    return list(_REGISTRY.values())


def checks_done() -> list[str]:
    return list(_CHECKS)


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


def check_zero(expr: sp.Expr, what: str) -> None:
    """Assert that ``expr`` reduces to zero; ``what`` names the check."""
    reduced = reduce(expr)
    if reduced != 0:
        raise DerivationError(f"substitution check failed: {what}: residual {reduced}")
    _CHECKS.append(what)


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
    _CHECKS.append(what)
    return worst
