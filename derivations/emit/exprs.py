"""SymPy expression printers of every target and the printing of one derived block.

All target-specific spelling of formulas lives in the printer subclasses below, never in string
edits of printed code. Expressions go through ``sympy.cse`` with a deterministic symbol
generator before printing.
"""
from __future__ import annotations

import dataclasses

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from .. import specs


# --------------------------------------------------------------------------- printers
class _LiteralMixin:
    """Printing rules shared by every target.

    * numbers: Rationals and Floats as ``repr(float)`` so that C and Python read
      the same double (pycode prints 15 digits and ccode 17 otherwise);
    * pi: a literal (``M_PI`` is not C99);
    * integer powers as products, x^(1/2), x^(1/3), x^(1/4) as sqrt/cbrt
      (``pow(x, 2)`` is slow and Python's ``x**(1/3)`` is NaN for x < 0);
    * ln(1 + X) as log1p(X), exact when X is tiny (millimetre moves);
    * sat(y) as a clip to [-1, 1].
    """

    fn_prefix = ""

    def _fn(self, name: str) -> str:
        return self.fn_prefix + name

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return repr(float(expr))

    def _print_Integer(self, expr):
        return repr(float(expr))

    def _print_Pi(self, expr):
        return repr(float(sp.pi))

    def _print_Exp1(self, expr):
        return repr(float(sp.E))

    def _paren(self, expr):
        s = self._print(expr)
        return s if expr.is_Atom else f"({s})"

    def _print_Pow(self, expr, rational=False):
        if expr.is_number:  # sqrt(3), sqrt(pi), ...: fold to one correctly rounded literal
            return repr(float(expr))
        base, ex = expr.as_base_exp()
        if ex.is_Integer and 1 <= abs(int(ex)) <= 16:
            text = "*".join([self._paren(base)] * abs(int(ex)))
            text = text if abs(int(ex)) == 1 else f"({text})"  # a Mul printer may put it after '/'

        elif abs(ex) == sp.Rational(1, 2):
            text = f"{self._fn('sqrt')}({self._print(base)})"
        elif abs(ex) == sp.Rational(1, 3):
            text = f"{self._fn('cbrt')}({self._print(base)})"
        elif abs(ex) == sp.Rational(1, 4):
            text = f"{self._fn('sqrt')}({self._fn('sqrt')}({self._print(base)}))"
        elif abs(ex) == sp.Rational(3, 2):
            text = f"({self._paren(base)}*{self._fn('sqrt')}({self._print(base)}))"
        else:
            return self._pow_general(base, ex)
        return text if ex > 0 else f"1.0/({text})"

    def _print_log(self, expr):
        arg = expr.args[0]
        if arg.is_Add and sp.S.One in arg.args:
            return f"{self._fn('log1p')}({self._print(arg - 1)})"
        return f"{self._fn('log')}({self._print(arg)})"

    def _print_Cbrt(self, expr):
        return f"{self._fn('cbrt')}({self._print(expr.args[0])})"

    def _print_sat(self, expr):
        return self._clip(self._print(expr.args[0]))


class PyMathPrinter(_LiteralMixin, PythonCodePrinter):
    fn_prefix = "math."

    def _pow_general(self, base, ex):
        return f"{self._paren(base)}**{self._paren(ex)}"

    def _clip(self, s):
        return f"min(max({s}, -1.0), 1.0)"

    def _print_Abs(self, expr):
        return f"abs({self._print(expr.args[0])})"

    def _print_atan(self, expr):
        return f"math.atan({self._print(expr.args[0])})"


class NumPyVecPrinter(_LiteralMixin, NumPyPrinter):
    fn_prefix = "numpy."

    def _pow_general(self, base, ex):
        return f"numpy.power({self._print(base)}, {self._print(ex)})"

    def _clip(self, s):
        return f"numpy.clip({s}, -1.0, 1.0)"

    def _print_Abs(self, expr):
        return f"numpy.abs({self._print(expr.args[0])})"


class CPrinter(_LiteralMixin, C99CodePrinter):
    fn_prefix = ""

    def _pow_general(self, base, ex):
        return f"pow({self._print(base)}, {self._print(ex)})"

    def _clip(self, s):
        return f"sat({s})"  # a helper of the C prelude: NaN stays NaN (fmin/fmax would drop it)

    def _print_Abs(self, expr):
        return f"fabs({self._print(expr.args[0])})"


PRINTERS = {"py": PyMathPrinter, "np": NumPyVecPrinter, "c": CPrinter}


# --------------------------------------------------------------------------- blocks
@dataclasses.dataclass
class PrintedBlock:
    name: str
    doc: str
    args: list[str]
    outputs: list[str]
    temps: list[tuple[str, str]]
    results: list[tuple[str, str]]
    n_temps: int
    n_ops: int


def print_block(block: specs.Block, lang: str) -> PrintedBlock:
    """cse the block's outputs jointly and print temporaries and results in one language."""
    printer = PRINTERS[lang]({} if lang == "c" else {"fully_qualified_modules": True})
    names = [n for n, _ in block.outputs]
    # ln(1 + X) -> log1p(X) before cse, which would otherwise hide the 1 + X in a temporary
    exprs = [specs.to_log1p(e) for _, e in block.outputs]
    reps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_tmp"), optimizations=None, order="canonical")
    temps = [(str(s), printer.doprint(e)) for s, e in reps]
    results = [(n, printer.doprint(e)) for n, e in zip(names, reduced)]
    n_ops = int(sum(sp.count_ops(e) for _, e in reps) + sum(sp.count_ops(e) for e in reduced))
    return PrintedBlock(block.name, block.doc, [str(s) for s in block.inputs], names, temps, results, len(reps), n_ops)
