"""Disturbance forces d(t) in N: None, a callable of t, or a safely parsed expression string of t.

The expression language is arithmetic on numbers, ``t`` (s), ``pi`` and ``e`` with ``+ - * / **``,
parentheses and the functions below; anything else (names, attributes, calls of other things,
subscripts, lambdas) is refused. Nothing is passed to ``eval``.
"""
from __future__ import annotations

import ast
import math
import operator

from .errors import ParameterError

FUNCTIONS = {"sin": math.sin, "cos": math.cos, "tan": math.tan, "exp": math.exp, "log": math.log,
             "sqrt": math.sqrt, "abs": abs, "tanh": math.tanh, "sinh": math.sinh, "cosh": math.cosh,
             "atan": math.atan, "min": min, "max": max}
CONSTANTS = {"pi": math.pi, "e": math.e}
_BIN = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
        ast.Pow: operator.pow, ast.Mod: operator.mod}
_UN = {ast.USub: operator.neg, ast.UAdd: operator.pos}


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
        raise ValueError(f"unknown name {node.id!r} (use t, pi, e)")
    if isinstance(node, ast.BinOp) and type(node.op) in _BIN:
        op, left, right = _BIN[type(node.op)], _compile(node.left), _compile(node.right)
        return lambda t: op(left(t), right(t))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UN:
        op, arg = _UN[type(node.op)], _compile(node.operand)
        return lambda t: op(arg(t))
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in FUNCTIONS
            and not node.keywords):
        fn, args = FUNCTIONS[node.func.id], [_compile(a) for a in node.args]
        return lambda t: fn(*(a(t) for a in args))
    raise ValueError(f"not allowed in a disturbance expression: {ast.dump(node)[:60]}")


def parse(expr: str):
    """A function of t (s) returning the disturbance force in N, from an expression such as '0.2*sin(2*t/pi)'."""
    if not isinstance(expr, str) or len(expr) > 500:
        raise ParameterError("disturbance", "an expression string of t of at most 500 characters", expr)
    try:
        fn = _compile(ast.parse(expr, mode="eval"))
        val = float(fn(0.0))
        if not math.isfinite(val):
            raise ValueError("not finite at t = 0")
    except (SyntaxError, ValueError, TypeError, ZeroDivisionError, OverflowError) as exc:
        raise ParameterError("disturbance", f"an expression of t in N, e.g. '0.2*sin(2*t/pi)' ({exc})", expr) from None
    return fn


def as_function(disturbance):
    """None -> no disturbance; a callable of t; or an expression string (parsed safely)."""
    if disturbance is None:
        return lambda t: 0.0
    if isinstance(disturbance, str):
        return parse(disturbance)
    if callable(disturbance):
        return disturbance
    raise ParameterError("disturbance", "None, a callable of t, or an expression string of t", disturbance)
