"""The flow language printed as Python: scalar on the math module, and NumPy over many lanes at once.

Structs do not exist in the printed Python: a struct value is its scalar fields, flattened into
locals named ``k_L``, ``k_fm1``, ... (nested structs join their field names), passed and returned
as tuples. That keeps the scalar target at plain-local speed and lets the NumPy target treat
every value as one array.

The NumPy target runs the same statements for many lanes (moves, times, states) at once. A branch
becomes two masks, both sides run on the lanes they own; an assignment under a mask is a
``numpy.where`` that keeps the other lanes; ``return`` and ``break`` retire their lanes (the
``_live`` mask of the function and the mask of each loop), and a loop stops when no lane is left
in it. Lanes outside a function's entry mask are never looked at by the caller, so they may hold
anything (NaN, inf): the module runs under ``numpy.errstate(all="ignore")`` and every table index
goes through ``table_index``, which keeps it inside the table.
"""
from __future__ import annotations

from .. import flowlang as L

PY_PREC = {"cond": 1, "or": 2, "and": 3, "not": 4, "cmp": 5, "+": 6, "-": 6, "*": 7, "/": 7, "neg": 8, "atom": 10}


def _num(v) -> str:
    if isinstance(v, bool):
        return "True" if v else "False"
    if isinstance(v, int):
        return str(v)
    text = repr(float(v))
    if text in ("inf", "-inf", "nan"):
        raise L.FlowError(f"a literal must be finite: {v}")
    return text


class Lines:
    def __init__(self):
        self.out = []
        self.depth = 0
        self.n_tmp = 0

    def line(self, text: str) -> None:
        self.out.append("    " * self.depth + text)

    def tmp(self, stem="_t") -> str:
        self.n_tmp += 1
        return f"{stem}{self.n_tmp}"


class ScalarPrinter:
    """One flow function as a Python function on floats (the math module)."""

    fn = "math."
    name = "py"

    def __init__(self, program: L.Program):
        self.prog = program

    # ------------------------------------------------------------ names
    @staticmethod
    def path(e) -> str | None:
        """The flattened name of a variable or a field path, or None for other expressions."""
        if isinstance(e, L.Var):
            return e.name
        if isinstance(e, L.Attr):
            base = ScalarPrinter.path(e.base)
            return None if base is None else f"{base}_{e.field}"
        return None

    def flat_names(self, prefix: str, t) -> list[str]:
        return [n for n, _ in L.flat_fields(t, prefix)]

    def params(self, fn: L.Function) -> list[str]:
        out = []
        for n, t in fn.params:
            out += self.flat_names(n, t)
        return out

    # ------------------------------------------------------------ expressions
    def expr(self, e, need=0) -> str:
        text, prec = self._expr(e)
        return f"({text})" if prec < need else text

    def _expr(self, e):
        P = PY_PREC
        if isinstance(e, L.Num):
            return _num(e.value), P["atom"] if not (isinstance(e.value, (int, float)) and e.value < 0) else P["neg"]
        if isinstance(e, (L.Var, L.Attr)):
            if isinstance(e.type, L.StructT):
                raise L.FlowError("a struct is not a scalar expression")
            return self.path(e), P["atom"]
        if isinstance(e, L.Const):
            return self.const(e), P["atom"]
        if isinstance(e, L.Bin):
            p = P[e.op]
            return f"{self.expr(e.left, p)} {e.op} {self.expr(e.right, p + 1)}", p
        if isinstance(e, L.Neg):
            return f"-{self.expr(e.operand, P['neg'] + 1)}", P["neg"]
        if isinstance(e, L.Not):
            return self.not_(e), P["not"]
        if isinstance(e, L.Cmp):
            return f"{self.expr(e.left, P['cmp'] + 1)} {e.op} {self.expr(e.right, P['cmp'] + 1)}", P["cmp"]
        if isinstance(e, L.Logic):
            return self.logic(e)
        if isinstance(e, L.Cond):
            return self.cond(e)
        if isinstance(e, L.Call):
            return self.call(e), P["atom"]
        if isinstance(e, L.Index):
            return f"{e.table}[{e.index.name}]", P["atom"]
        raise L.FlowError(f"cannot print {type(e).__name__} here")

    def const(self, e: L.Const) -> str:
        if e.kind == "enum":
            return e.name
        if e.kind == "error":
            return f"E_{e.name}"
        if e.kind == "math":
            return f"{self.fn}{e.name}"
        return e.name

    def not_(self, e):
        return f"not {self.expr(e.operand, PY_PREC['not'])}"

    def logic(self, e):
        p = PY_PREC[e.op]
        return f" {e.op} ".join(self.expr(i, p + 1) for i in e.items), p

    def cond(self, e):
        p = PY_PREC["cond"]
        return f"{self.expr(e.body, p + 1)} if {self.expr(e.test, p + 1)} else {self.expr(e.orelse, p)}", p

    def args(self, args) -> list[str]:
        out = []
        for a in args:
            out += self.values(a) if isinstance(a.type, L.StructT) else [self.expr(a)]
        return out

    def call(self, e: L.Call) -> str:
        if e.kind == "math":
            return f"{self.fn}{e.name}({', '.join(self.expr(a) for a in e.args)})"
        if e.kind == "block":
            return f"B.{e.name}({', '.join(self.expr(a) for a in e.args)})"
        if e.kind == "flow":
            return f"{e.name}({', '.join(self.flow_args(e))})"
        return self.builtin(e)

    def flow_args(self, e) -> list[str]:
        return self.args(e.args)

    def builtin(self, e) -> str:
        a = [self.expr(x) for x in e.args]
        return {"min": lambda: f"_fmin({a[0]}, {a[1]})", "max": lambda: f"_fmax({a[0]}, {a[1]})",
                "abs": lambda: f"abs({a[0]})", "float": lambda: f"float({a[0]})", "ulp": lambda: f"math.ulp({a[0]})",
                "table_index": lambda: f"_table_index({a[0]}, {a[1]})"}[e.name]()

    def values(self, e) -> list[str]:
        """The scalar values of an expression (a struct gives one per flattened field)."""
        if isinstance(e.type, L.TupleT):
            return [f"*{self.call(e)}"]
        if not isinstance(e.type, L.StructT):
            return [self.expr(e)]
        name = self.path(e)
        if name is not None:
            return self.flat_names(name, e.type)
        if isinstance(e, L.New):
            if e.spread is not None:
                return [f"*{self.call(e.spread)}"]
            return self.args(e.args)
        if isinstance(e, L.Call):
            return [f"*{self.call(e)}"]
        raise L.FlowError(f"cannot flatten {type(e).__name__}")

    def rhs(self, e) -> str:
        """The right-hand side that gives every scalar of a value as one tuple (or one scalar)."""
        if isinstance(e, L.Call) and (isinstance(e.type, (L.StructT, L.TupleT))):
            return self.call(e)
        if isinstance(e, L.New) and e.spread is not None:
            return self.call(e.spread)
        vals = self.values(e)
        return vals[0] if len(vals) == 1 and not vals[0].startswith("*") else ", ".join(vals) + ("," if len(vals) == 1 else "")

    def target_names(self, targets, types) -> list[str]:
        out = []
        for t, ty in zip(targets, types):
            if t is None:
                out += ["_"] * len(L.scalar_types(ty))
            else:
                out += self.flat_names(self.path(t), t.type)
        return out

    # ------------------------------------------------------------ statements
    def function(self, fn: L.Function) -> list[str]:
        self.fn_ = fn
        ln = Lines()
        self.ln = ln
        ln.line(f"def {fn.name}({', '.join(self.signature(fn))}):")
        ln.depth += 1
        ln.line(f'"""{fn.doc}"""' if "\n" not in fn.doc else '"""' + fn.doc.replace("\n", "\n    ") + '\n    """')
        self.prologue(fn)
        self.block(fn.body, self.top_context())
        self.epilogue(fn)
        return ln.out

    def signature(self, fn):
        return self.params(fn)

    def prologue(self, fn):
        pass

    def epilogue(self, fn):
        pass

    def top_context(self):
        return None

    def block(self, stmts, ctx):
        if not stmts:
            self.ln.line("pass")
        for s in stmts:
            getattr(self, "stmt_" + type(s).__name__.lower())(s, ctx)

    def stmt_assign(self, s: L.Assign, ctx):
        types = s.value.type.items if isinstance(s.value.type, L.TupleT) else (s.value.type,)
        names = self.target_names(s.targets, types)
        lhs = ", ".join(names) + ("," if len(names) == 1 and len(self.values_count(s.value)) == 1
                                  and isinstance(s.value.type, (L.StructT, L.TupleT)) else "")
        self.ln.line(f"{lhs} = {self.rhs(s.value)}")

    @staticmethod
    def values_count(e):
        t = e.type.items if isinstance(e.type, L.TupleT) else (e.type,)
        out = []
        for ty in t:
            out += L.scalar_types(ty)
        return out

    def stmt_if(self, s: L.If, ctx, keyword="if"):
        self.ln.line(f"{keyword} {self.expr(s.test)}:")
        self.ln.depth += 1
        self.block(s.body, ctx)
        self.ln.depth -= 1
        if len(s.orelse) == 1 and isinstance(s.orelse[0], L.If):
            self.stmt_if(s.orelse[0], ctx, "elif")
        elif s.orelse:
            self.ln.line("else:")
            self.ln.depth += 1
            self.block(s.orelse, ctx)
            self.ln.depth -= 1

    def stmt_loop(self, s: L.Loop, ctx):
        self.ln.line(f"for {s.var} in range({s.count}):")
        self.ln.depth += 1
        self.block(s.body, ctx)
        self.ln.depth -= 1

    def stmt_break(self, s, ctx):
        self.ln.line("break")

    def stmt_return(self, s: L.Return, ctx):
        vals = []
        for v in s.values:
            vals += self.values(v)
        if len(vals) == 1 and (vals[0].startswith("*") or not isinstance(self.fn_.ret, (L.StructT, L.TupleT))):
            self.ln.line(f"return {vals[0].lstrip('*')}")
        else:
            self.ln.line(f"return {', '.join(vals)}" + ("," if len(vals) == 1 else ""))


class NumPyPrinter(ScalarPrinter):
    """One flow function over many lanes: every value an array (or a scalar that broadcasts)."""

    fn = "numpy."
    name = "np"

    # ------------------------------------------------------------ expressions
    def not_(self, e):
        return f"numpy.logical_not({self.expr(e.operand)})"

    def logic(self, e):
        fn = "numpy.logical_and" if e.op == "and" else "numpy.logical_or"
        text = self.expr(e.items[0])
        for item in e.items[1:]:
            text = f"{fn}({text}, {self.expr(item)})"
        return text, PY_PREC["atom"]

    def cond(self, e):
        return f"numpy.where({self.expr(e.test)}, {self.expr(e.body)}, {self.expr(e.orelse)})", PY_PREC["atom"]

    def call(self, e):
        # Off the entry mask, a call runs on the lanes of its mask only (gathered, then scattered back by
        # _on_lanes): a branch or a loop costs what its own lanes cost, not what all lanes cost.
        entry = self.ctx[1]
        if e.kind == "flow":
            if entry:
                return f"{e.name}({', '.join([self.mask] + self.flow_args(e))})"
            return f"_on_lanes({e.name}, True, {', '.join([self.mask] + self.flow_args(e))})"
        if e.kind == "block" and not entry:
            return f"_on_lanes(B.{e.name}, False, {', '.join([self.mask] + [self.expr(a) for a in e.args])})"
        return super().call(e)

    def builtin(self, e):
        a = [self.expr(x) for x in e.args]
        return {"min": lambda: f"numpy.fmin({a[0]}, {a[1]})", "max": lambda: f"numpy.fmax({a[0]}, {a[1]})",
                "abs": lambda: f"numpy.abs({a[0]})", "float": lambda: f"numpy.asarray({a[0]}, dtype=float)",
                "ulp": lambda: f"numpy.spacing(numpy.abs({a[0]}))",
                "table_index": lambda: f"_table_index({a[0]}, {a[1]})"}[e.name]()

    # ------------------------------------------------------------ masks
    # A context is (mask variable, whether it is still the entry mask, the enclosing loop masks).
    def signature(self, fn):
        return ["_m"] + self.params(fn)

    def top_context(self):
        return ("_live", True, ())

    def prologue(self, fn):
        ln = self.ln
        ln.line("_live = _m")
        # every local and result starts as a zero array, so that a masked assignment has lanes to keep
        zero = {L.FLOAT: "numpy.zeros(numpy.shape(_m))", L.INT: "numpy.zeros(numpy.shape(_m), dtype=numpy.int64)",
                L.BOOL: "numpy.zeros(numpy.shape(_m), dtype=bool)"}
        for name, t in list(fn.locals.items()) + [(f"_r{i}", t) for i, t in enumerate(fn.returns)]:
            for n, ty in L.flat_fields(t, name):
                ln.line(f"{n} = {zero[ty]}")
        self.returned = False

    def epilogue(self, fn):
        if not (fn.body and isinstance(fn.body[-1], L.Return)):
            self.emit_results(fn)

    def emit_results(self, fn):
        names = []
        for i, t in enumerate(fn.returns):
            names += self.flat_names(f"_r{i}", t)
        if len(names) == 1 and not isinstance(fn.ret, (L.StructT, L.TupleT)):
            self.ln.line(f"return {names[0]}")
        else:
            self.ln.line(f"return {', '.join(names)}" + ("," if len(names) == 1 else ""))

    @property
    def mask(self):
        return self.ctx[0]

    def block(self, stmts, ctx):
        saved = getattr(self, "ctx", None)
        self.ctx = ctx
        for s in stmts:
            getattr(self, "stmt_" + type(s).__name__.lower())(s, self.ctx)
        if not stmts:
            self.ln.line("pass")
        self.ctx = saved

    def assign_values(self, names, rhs_values, single_rhs=None):
        """names[i] = rhs_values[i] on the lanes of the current mask."""
        mask, entry, _ = self.ctx
        if entry:
            lhs = ", ".join(names) + ("," if len(names) == 1 and single_rhs is not None and single_rhs[1] else "")
            self.ln.line(f"{lhs} = {single_rhs[0] if single_rhs else ', '.join(rhs_values)}")
            return
        if single_rhs is not None:
            tmps = [self.ln.tmp() for _ in names]
            lhs = ", ".join(t if n != "_" else "_" for t, n in zip(tmps, names))
            self.ln.line(f"{lhs}{',' if len(names) == 1 and single_rhs[1] else ''} = {single_rhs[0]}")
            rhs_values = tmps
        elif len(names) > 1:  # all values first: a value may read a name assigned before it (p = P(p.hi, p.lo))
            tmps = [self.ln.tmp() for _ in names]
            self.ln.line(f"{', '.join(tmps)} = {', '.join(rhs_values)}")
            rhs_values = tmps
        for n, v in zip(names, rhs_values):
            if n != "_":
                self.ln.line(f"{n} = numpy.where({mask}, {v}, {n})")

    def stmt_assign(self, s: L.Assign, ctx):
        types = s.value.type.items if isinstance(s.value.type, L.TupleT) else (s.value.type,)
        names = self.target_names(s.targets, types)
        v = s.value
        if isinstance(v, L.Call) and isinstance(v.type, (L.StructT, L.TupleT)):
            self.assign_values(names, None, (self.call(v), len(names) == 1))
        elif isinstance(v, L.New) and v.spread is not None:
            self.assign_values(names, None, (self.call(v.spread), len(names) == 1))
        else:
            vals = self.values(v)
            if any(x.startswith("*") for x in vals):
                self.assign_values(names, None, (joined(vals), False))
            else:
                self.assign_values(names, vals)

    def stmt_if(self, s: L.If, ctx, keyword="if"):
        mask, entry, loops = ctx
        c = self.ln.tmp("_c")
        self.ln.line(f"{c} = {self.expr(s.test)}")
        for branch, test in ((s.body, c), (s.orelse, f"numpy.logical_not({c})")):
            if not branch:
                continue
            m = self.ln.tmp("_m")
            self.ln.line(f"{m} = numpy.logical_and({mask}, {test})")
            self.ln.line(f"if {m}.any():")
            self.ln.depth += 1
            self.block(branch, (m, False, loops))
            self.ln.depth -= 1
        self.after_exits(s, ctx)

    def after_exits(self, s, ctx):
        """Lanes that returned or broke inside s leave the current block's mask."""
        mask, entry, loops = ctx
        rets, brks = _exits(s)
        keep = (["_live"] if rets else []) + ([loops[-1]] if brks and loops and loops[-1] != mask else [])
        if rets and mask == "_live":
            keep.remove("_live")
        for k in keep:
            self.ln.line(f"{mask} = numpy.logical_and({mask}, {k})")
        if rets or brks:
            self.ctx = (mask, False, loops)

    def stmt_loop(self, s: L.Loop, ctx):
        mask, entry, loops = ctx
        lm = self.ln.tmp("_loop")
        self.ln.line(f"{lm} = {mask}")
        self.ln.line(f"for {s.var} in range({s.count}):")
        self.ln.depth += 1
        self.ln.line(f"if not numpy.any({lm}):")
        self.ln.line("    break")
        self.block(s.body, (lm, False, loops + (lm,)))
        self.ln.depth -= 1
        rets, _ = _exits(s)
        if rets and mask != "_live":
            self.ln.line(f"{mask} = numpy.logical_and({mask}, _live)")
        if rets:
            self.ctx = (mask, False, loops)

    def stmt_break(self, s, ctx):
        mask, entry, loops = ctx
        if mask != loops[-1]:
            self.ln.line(f"{loops[-1]} = numpy.logical_and({loops[-1]}, numpy.logical_not({mask}))")
        else:
            self.ln.line(f"{loops[-1]} = numpy.zeros_like({mask})")

    def stmt_return(self, s: L.Return, ctx):
        mask, entry, loops = ctx
        vals = []
        for v in s.values:
            vals += self.values(v)
        if mask == "_live" and entry:
            if len(vals) == 1 and vals[0].startswith("*"):
                self.ln.line(f"return {vals[0][1:]}")
            else:
                self.ln.line(f"return {', '.join(vals)}" + ("," if len(vals) == 1 and isinstance(
                    self.fn_.ret, (L.StructT, L.TupleT)) else ""))
            return
        names = []
        for i, t in enumerate(self.fn_.returns):
            names += self.flat_names(f"_r{i}", t)
        if vals_star(vals):
            tmps = [self.ln.tmp() for _ in names]
            self.ln.line(f"{', '.join(tmps)}{',' if len(tmps) == 1 else ''} = {joined(vals)}")
            vals = tmps
        for n, v in zip(names, vals):
            self.ln.line(f"{n} = numpy.where({mask}, {v}, {n})")
        if mask == "_live":
            self.emit_results(self.fn_)
            return
        self.ln.line(f"_live = numpy.logical_and(_live, numpy.logical_not({mask}))")
        for lm in loops:
            self.ln.line(f"{lm} = numpy.logical_and({lm}, numpy.logical_not({mask}))")


def joined(vals) -> str:
    """Values as one tuple expression: a lone starred call is the call itself."""
    if len(vals) == 1 and vals[0].startswith("*"):
        return vals[0][1:]
    return ", ".join(vals)


def vals_star(vals) -> bool:
    return any(v.startswith("*") for v in vals)


def _exits(s) -> tuple[bool, bool]:
    """(contains a return, contains a break of the innermost enclosing loop) anywhere inside s."""
    rets = brks = False

    def walk(stmts, in_loop):
        nonlocal rets, brks
        for x in stmts:
            if isinstance(x, L.Return):
                rets = True
            elif isinstance(x, L.Break) and not in_loop:
                brks = True
            elif isinstance(x, L.If):
                walk(x.body, in_loop)
                walk(x.orelse, in_loop)
            elif isinstance(x, L.Loop):
                walk(x.body, True)

    if isinstance(s, L.If):
        walk(s.body, False)
        walk(s.orelse, False)
    elif isinstance(s, L.Loop):
        walk(s.body, True)
    return rets, brks
