"""Disturbance forces d(t) in N: None, a callable of t, or a safely parsed expression string of t.

The expression language is arithmetic on numbers, ``t`` (s), ``pi`` and ``e`` with ``+ - * / ** %``,
parentheses and the functions below (``step(x)`` is 1 for x >= 0, else 0: a step at T s is ``step(t - T)``); anything else (names, attributes, calls of other things,
subscripts, lambdas) is refused with a message that says what is allowed. Nothing is passed to ``eval``.

Every value is checked where it is used: a disturbance that fails or turns non-finite (or complex) at
some time of a run raises ParameterError naming the disturbance and that time.
"""
from __future__ import annotations

import ast
import math
import operator

from .errors import ParameterError

FUNCTIONS = {"sin": math.sin, "cos": math.cos, "tan": math.tan, "exp": math.exp, "log": math.log,
             "sqrt": math.sqrt, "abs": abs, "tanh": math.tanh, "sinh": math.sinh, "cosh": math.cosh,
             "atan": math.atan, "min": min, "max": max, "step": lambda x: 1.0 if x >= 0.0 else 0.0}
#: how many arguments each function takes (min and max: two or more)
ARITY = {name: (2, None) if name in ("min", "max") else (1, 1) for name in FUNCTIONS}
CONSTANTS = {"pi": math.pi, "e": math.e}
ALLOWED = f"numbers, t, pi, e, + - * / ** %, parentheses and {', '.join(FUNCTIONS)}"
_BIN = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
        ast.Pow: operator.pow, ast.Mod: operator.mod}
_UN = {ast.USub: operator.neg, ast.UAdd: operator.pos}


class DisturbanceError(ParameterError):
    """A disturbance that is not a valid expression, or that is not a finite real force at some time."""

    def __init__(self, shown, why: str):
        super().__init__("disturbance", "an expression of t (s) giving a finite force in N", shown)
        self.args = (f"disturbance {shown!r}: {why}",)


def _compile(node):
    """Turn an AST into a closure of t, refusing every node kind outside the language."""
    if isinstance(node, ast.Expression):
        return _compile(node.body)
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        v = float(node.value)
        return lambda t: v
    if isinstance(node, ast.Name):
        if node.id == "t":
            return lambda t: t
        if node.id in CONSTANTS:
            v = CONSTANTS[node.id]
            return lambda t: v
        raise ValueError(f"unknown name {node.id!r} (the names are t, pi, e)")
    if isinstance(node, ast.BinOp) and type(node.op) in _BIN:
        op, left, right = _BIN[type(node.op)], _compile(node.left), _compile(node.right)
        return lambda t: op(left(t), right(t))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UN:
        op, arg = _UN[type(node.op)], _compile(node.operand)
        return lambda t: op(arg(t))
    if isinstance(node, ast.Call):
        return _compile_call(node)
    raise ValueError(f"{_snippet(node)} is not allowed (allowed: {ALLOWED})")


def _snippet(node) -> str:
    text = ast.unparse(node)
    return repr(text if len(text) <= 40 else text[:37] + "...")


def _compile_call(node):
    """A call of one of FUNCTIONS with positional arguments of the right number."""
    if not isinstance(node.func, ast.Name):
        raise ValueError(f"{_snippet(node)} is not allowed (the functions are {', '.join(FUNCTIONS)})")
    name = node.func.id
    if name not in FUNCTIONS:
        raise ValueError(f"unknown function {name!r} (the functions are {', '.join(FUNCTIONS)})")
    if node.keywords or any(isinstance(a, ast.Starred) for a in node.args):
        raise ValueError(f"{name}() takes plain arguments only: {_snippet(node)}")
    lo, hi = ARITY[name]
    if len(node.args) < lo or (hi is not None and len(node.args) > hi):
        want = f"{lo}" if lo == hi else f"{lo} or more"
        raise ValueError(f"{name}() takes {want} argument{'s' if want != '1' else ''}, got {len(node.args)}")
    fn, args = FUNCTIONS[name], [_compile(a) for a in node.args]
    return lambda t: fn(*(a(t) for a in args))


def _checked(fn, shown):
    """fn, with every value checked: a real finite force in N, else DisturbanceError naming the time."""

    def d(t):
        t = float(t)  # Python floats: numpy's would warn on stderr and give NaN where Python raises
        try:
            raw = fn(t)
            v = float(raw) if isinstance(raw, (int, float)) and not isinstance(raw, bool) else math.nan
            why = "" if math.isfinite(v) else f"it is {raw!r}"
        except (ArithmeticError, ValueError, TypeError) as exc:
            why = f"{type(exc).__name__}: {exc}"
        if why:
            raise DisturbanceError(shown, f"not a finite real force at t = {t:.9g} s ({why})")
        return v

    return d


def parse(expr: str):
    """A function of t (s) returning the disturbance force in N, from an expression such as '0.2*sin(2*t/pi)'."""
    if not isinstance(expr, str) or len(expr) > 500:
        raise ParameterError("disturbance", "an expression string of t of at most 500 characters", expr)
    try:
        fn = _compile(ast.parse(expr, mode="eval"))
    except SyntaxError as exc:
        raise DisturbanceError(expr, f"not an expression of t (syntax error: {exc.msg}); e.g. '0.2*sin(2*t/pi)'") from None
    except (ValueError, RecursionError, MemoryError) as exc:
        raise DisturbanceError(expr, str(exc)) from None
    fn = _checked(fn, expr)
    fn(0.0)  # fails now, not in the middle of a run, if it is already wrong at the start
    return fn


def as_function(disturbance):
    """None -> no disturbance; a callable of t; or an expression string (parsed safely)."""
    if disturbance is None:
        return lambda t: 0.0
    if isinstance(disturbance, str):
        return parse(disturbance)
    if callable(disturbance):
        return _checked(disturbance, getattr(disturbance, "__name__", repr(disturbance)))
    raise ParameterError("disturbance", "None, a callable of t, or an expression string of t", disturbance)
