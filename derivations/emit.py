"""The one place that emits code: printers, the Jinja environment, the preamble, the drift check.

Every block of :mod:`derivations.specs` becomes one function in each target
(scalar Python on ``math``, vectorised NumPy, C99) with the block's explicit
argument order. Expressions go through ``sympy.cse`` with a deterministic
symbol generator before printing, and all target-specific spelling lives in
the printer subclasses below, never in string edits of printed code.
"""
from __future__ import annotations

import dataclasses
import difflib
import filecmp
import os
import pathlib
import shutil
import sys
import tempfile

import jinja2
import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from . import specs

ROOT = pathlib.Path(__file__).resolve().parent.parent
TEMPLATES = ROOT / "templates"
GENERATED = ROOT / "generated"

#: (template, output path under generated/, language)
TARGETS = (
    ("numpy/blocks.py.jinja", "hugtot_gen/_blocks_py.py", "py"),
    ("numpy/blocks.py.jinja", "hugtot_gen/_blocks_np.py", "np"),
    ("numpy/vector.py.jinja", "hugtot_gen/_vector.py", "np"),
    ("numpy/scalar.py.jinja", "hugtot_gen/_scalar.py", "py"),
    ("numpy/init.py.jinja", "hugtot_gen/__init__.py", "py"),
    ("c/hugtot.h.jinja", "c/hugtot.h", "c"),
    ("c/hugtot.c.jinja", "c/hugtot.c", "c"),
)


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
        return f"fmin(fmax({s}, -1.0), 1.0)"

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


# --------------------------------------------------------------------------- templates
def preamble(template: str, comment: str) -> str:
    """The one header of every generated file: generator, template, do not edit. No dates, no versions."""
    lines = [f"This file was generated by `python -m derivations derive` from templates/{template}.",
             "Do not edit by hand: change the derivation or the template and run `make derive`."]
    if comment == "#":
        return "\n".join("# " + ln for ln in lines) + "\n"
    return "/*\n" + "".join(f" * {ln}\n" for ln in lines) + " */\n"


def environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), undefined=jinja2.StrictUndefined,
                              trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True,
                              autoescape=False)
    env.filters["float_repr"] = lambda v: repr(float(v))
    return env


def render_all(out_dir: pathlib.Path) -> list[pathlib.Path]:
    env = environment()
    blocks = specs.blocks()
    tables = specs.tables()
    written = []
    for template, rel, lang in TARGETS:
        printed = {name: print_block(blk, lang) for name, blk in blocks.items() if lang in blk.targets}
        text = env.get_template(template).render(blocks=printed, tables=tables, lang=lang, errors=specs.ERRORS,
                                                 preamble=preamble(template, "/*" if lang == "c" else "#"))
        path = out_dir / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        written.append(path)
    return written


def compare_trees(expected: pathlib.Path, actual: pathlib.Path) -> list[str]:
    """Unified diffs between two generated trees (empty when identical)."""
    diffs = []
    exp_files = {p.relative_to(expected) for p in expected.rglob("*") if p.is_file() and "__pycache__" not in p.parts}
    act_files = {p.relative_to(actual) for p in actual.rglob("*") if p.is_file() and "__pycache__" not in p.parts}
    for rel in sorted(exp_files | act_files, key=str):
        a_, b_ = expected / rel, actual / rel
        if rel not in act_files:
            diffs.append(f"only regenerated, missing from generated/: {rel}\n")
        elif rel not in exp_files:
            diffs.append(f"in generated/ but not produced by the derivations: {rel}\n")
        elif not filecmp.cmp(a_, b_, shallow=False):
            diffs.append("".join(difflib.unified_diff(b_.read_text().splitlines(True), a_.read_text().splitlines(True),
                                                      f"generated/{rel}", f"regenerated/{rel}")))
    return diffs


def drift(generated: pathlib.Path = GENERATED) -> list[str]:
    with tempfile.TemporaryDirectory() as tmp:
        render_all(pathlib.Path(tmp))
        return compare_trees(pathlib.Path(tmp), generated)


def main(out: pathlib.Path | None, check: bool) -> int:
    if os.environ.get("PYTHONHASHSEED") != "0":
        print("note: run with PYTHONHASHSEED=0 (make derive does) for byte-stable output", file=sys.stderr)
    if check:
        diffs = drift(out or GENERATED)
        if diffs:
            sys.stdout.write("".join(diffs))
            print("generated/ does not match the derivations: run `make derive` and commit the result", file=sys.stderr)
            return 1
        print("generated/ matches the derivations")
        return 0
    target = out or GENERATED
    with tempfile.TemporaryDirectory() as tmp:
        render_all(pathlib.Path(tmp))
        for _, rel, _ in TARGETS:
            dst = target / rel
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(pathlib.Path(tmp) / rel, dst)
    print(f"wrote {len(TARGETS)} files under {target}")
    return 0
