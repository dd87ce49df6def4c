"""LaTeX for the audit: SymPy's printer with the paper's names, and prose helpers.

Every formula in the audit goes through :func:`tex`, i.e. through ``sp.latex`` with
:class:`AuditPrinter`, from the very object that was checked. The printer only chooses
names and notation (f_max -> f_\\max, Derivative(w(s), s) -> \\dot w, airyai -> Ai); it never
rewrites the mathematics.
"""
from __future__ import annotations

import re

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.latex import LatexPrinter

#: Display names of symbols (by SymPy name); anything else prints with SymPy's default rules.
NAMES = {
    "f_max": r"f_{\max}", "f_min": r"f_{\min}", "a_max": r"a_{\max}",
    "c_up": r"c_{\mathrm{up}}", "c_down": r"c_{\mathrm{down}}", "c_max": r"c_{\max}", "c_min": r"c_{\min}",
    "t_zero": r"t_{\mathrm{zero}}", "w_in": r"w_{\mathrm{in}}", "z_in": r"z_{\mathrm{in}}",
    "theta": r"\vartheta", "theta1": r"\vartheta_1",
    "T_u": r"T_{\mathrm{up}}", "V_u": r"V_{\mathrm{up}}", "T_d": r"T_{\mathrm{down}}", "V_d": r"V_{\mathrm{down}}",
    "X_u": r"X_{\mathrm{up}}", "X_d": r"X_{\mathrm{down}}", "V_h": "V", "k_h": "k", "V_t": "V_t",
    "dz_up": r"\Delta z_{\mathrm{up}}", "w_P": r"w_P",
    "a_hat": r"\hat a", "b_hat": r"\hat b", "wdot_d": r"\dot w_d", "w2c": r"w_{2c}",
    "lam": r"\lambda", "c_np2": "c_{n+2}", "e": "e_u", "kdd": r"\ddot k", "kdd0": r"\ddot k_0", "kdd1": r"\ddot k_1",
    "f_min3": r"f_{\min_3}", "w_max": r"\max w", "t_at_max": r"t_{\max w}", "dz43": r"\Delta z_{43}", "dz54": r"\Delta z_{54}", "sdot": r"\dot s", "C2p": "C_2'", "c_nm1": "c_{n-1}", "eps": r"\varepsilon", "t_2c": r"t_{2c}",
    "fX": "f(X)", "fpX": "f'(X)", "gX": "g(X)", "gpX": "g'(X)",
    "dr_dX": r"\frac{\partial r}{\partial X}", "dr_dbeta": r"\frac{\partial r}{\partial \beta}",
    "dlnM_dX": r"\frac{\partial \ln M}{\partial X}", "dlnM_dbeta": r"\frac{\partial \ln M}{\partial \beta}",
    "Ai0": r"\operatorname{Ai}(x_0)", "Aip0": r"\operatorname{Ai}'(x_0)", "Bi0": r"\operatorname{Bi}(x_0)",
    "Bip0": r"\operatorname{Bi}'(x_0)",
}
#: Names of functions printed upright (the Airy functions and the boundary-layer saturation).
UPRIGHT = {"Ai": r"\operatorname{Ai}", "Bi": r"\operatorname{Bi}", "sat": r"\operatorname{sat}", "Dist": r"\mathrm{Dist}",
           "log_cosh_ratio": r"\ell"}
#: Variables whose derivatives are time derivatives (printed with a dot).
TIME_LIKE = {"t", "s", "r", "tau"}


def _name(name: str) -> str:
    """t1 -> t_1, C12 -> C_{12}, w_d -> w_d; otherwise SymPy's own rule (Greek letters, subscripts)."""
    if name in NAMES:
        return NAMES[name]
    m = re.fullmatch(r"([A-Za-z]+?)(\d+)", name)
    if m and m.group(1) not in ("u", "k"):
        base = LatexPrinter()._print(sp.Symbol(m.group(1)))
        return f"{base}_{{{m.group(2)}}}"
    return LatexPrinter()._print(sp.Symbol(name))


class AuditPrinter(LatexPrinter):
    """LaTeX with the paper's names; ``bare`` names the independent variables that applied functions
    may omit (the ODE of a segment is written a\\dot w + b w^2 = F rather than a\\dot w(s) + b w(s)^2)."""

    def __init__(self, settings=None, bare=()):
        settings = dict(settings or {})
        settings.setdefault("ln_notation", True)
        settings.setdefault("inv_trig_style", "full")
        settings.setdefault("fold_frac_powers", True)
        settings.setdefault("order", "old")  # t_4 - t and 1 + s^3/6 + ..., as a reader writes them
        super().__init__(settings)
        self._bare = {str(v) for v in bare}

    def _print_Symbol(self, expr, style="plain"):
        return _name(expr.name)

    def _fname(self, func) -> str:
        name = func.__name__
        return UPRIGHT.get(name, _name(name))

    def _args(self, expr) -> str:
        return ", ".join(self._print(a) for a in expr.args)

    def _print_undef(self, expr) -> str:
        head = self._fname(expr.func)
        if len(expr.args) == 1 and str(expr.args[0]) in self._bare:
            return head
        return f"{head}({self._args(expr)})"

    def _print_Function(self, expr, exp=None):
        if isinstance(expr, AppliedUndef) or expr.func.__name__ in UPRIGHT:
            out = self._print_undef(expr)
            return f"{out}^{{{exp}}}" if exp is not None else out
        return super()._print_Function(expr, exp)

    def _print_Pow(self, expr):
        base = expr.base
        if isinstance(base, AppliedUndef) and expr.exp.is_Integer and expr.exp > 0:
            return f"{self._print_undef(base)}^{{{self._print(expr.exp)}}}"
        if isinstance(base, sp.Derivative) and expr.exp.is_Integer and expr.exp > 0:
            return rf"\left({self._print(base)}\right)^{{{self._print(expr.exp)}}}"
        return super()._print_Pow(expr)

    def _print_Derivative(self, expr):
        fn = expr.expr
        if isinstance(fn, AppliedUndef) and len(expr.variable_count) == 1:
            var, n = expr.variable_count[0]
            head = self._fname(fn.func)
            if str(var) in TIME_LIKE and n <= 2:
                body = (r"\dot{%s}" if n == 1 else r"\ddot{%s}") % head
            else:
                body = head + "'" * n if n <= 3 else f"{head}^{{({n})}}"
            if len(fn.args) == 1 and str(fn.args[0]) in self._bare:
                return body
            return f"{body}({self._args(fn)})"
        if len(expr.variable_count) == 1 and expr.variable_count[0][1] == 1:
            # the derivative of a quantity in one of its parameters: a partial derivative
            var = expr.variable_count[0][0]
            return rf"\frac{{\partial {self._print(fn)}}}{{\partial {self._print(var)}}}"
        return super()._print_Derivative(expr)

    def _print_Subs(self, expr):
        """f'(x) at x = 0 -> f'(0); Ai(x) at x = 0 -> Ai(0) (a value the reader knows by name)."""
        inner = expr.expr
        if (isinstance(inner, sp.Derivative) and isinstance(inner.expr, AppliedUndef)
                and len(expr.variables) == 1 and inner.expr.args == tuple(expr.variables)):
            var, n = inner.variable_count[0]
            head = self._fname(inner.expr.func)
            body = head + "'" * n if n <= 3 else f"{head}^{{({n})}}"
            return f"{body}({self._print(expr.point[0])})"
        if len(expr.variables) == 1 and isinstance(inner, sp.Function) and inner.args == tuple(expr.variables):
            return self._print(inner.xreplace({expr.variables[0]: sp.Symbol(self._print(expr.point[0]))}))
        return super()._print_Subs(expr)

    def _print_airyai(self, expr, exp=None):
        return self._airy(r"\operatorname{Ai}", expr, exp)

    def _print_airybi(self, expr, exp=None):
        return self._airy(r"\operatorname{Bi}", expr, exp)

    def _print_airyaiprime(self, expr, exp=None):
        return self._airy(r"\operatorname{Ai}'", expr, exp)

    def _print_airybiprime(self, expr, exp=None):
        return self._airy(r"\operatorname{Bi}'", expr, exp)

    def _airy(self, head, expr, exp):
        out = f"{head}({self._print(expr.args[0])})"
        return f"{out}^{{{exp}}}" if exp is not None else out


def tex(expr, bare=(), **settings) -> str:
    """LaTeX of a SymPy object (an expression, an Eq, or a (lhs, rhs) pair printed as an equation)."""
    if isinstance(expr, tuple) and len(expr) == 2:
        return f"{tex(expr[0], bare, **settings)} = {tex(expr[1], bare, **settings)}"
    if isinstance(expr, str):
        return expr
    return AuditPrinter(settings, bare=bare).doprint(expr)


def sym(name: str, **assumptions) -> str:
    """Inline LaTeX of a symbol by its SymPy name, for prose."""
    return "$" + tex(sp.Symbol(name, **assumptions)) + "$"


_SPECIAL = {"\\": r"\textbackslash{}", "_": r"\_", "%": r"\%", "&": r"\&", "#": r"\#", "^": r"\^{}",
            "<": r"\textless{}", ">": r"\textgreater{}", "~": r"\textasciitilde{}", "{": r"\{", "}": r"\}"}


def prose(text: str) -> str:
    """Escape prose for LaTeX, leaving $...$ math alone (so a plain-text '>' never becomes an inverted '?')."""
    parts = text.split("$")
    for i in range(0, len(parts), 2):
        parts[i] = "".join(_SPECIAL.get(ch, ch) for ch in parts[i])
    return "$".join(parts)


def number(v: float, digits: int = 3) -> str:
    """A float as LaTeX math: 2.1e-31 -> 2.1\\cdot 10^{-31}; 0 -> 0."""
    v = float(v)
    if v == 0:
        return "0"
    m, e = f"{v:.{digits - 1}e}".split("e")
    e = int(e)
    if -3 <= e <= 4:
        return f"{v:.{max(digits - 1 - e, 0)}f}"
    if float(m) in (1.0, -1.0):
        return ("-" if v < 0 else "") + f"10^{{{e}}}"
    return rf"{m}\cdot 10^{{{e}}}"
