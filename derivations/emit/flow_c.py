"""The flow language printed as C99: static functions, structs passed by pointer, no allocation.

A function that returns one value returns it (a struct by value); one that returns several writes
them through out-pointers ``out_0, out_1, ...``. Struct parameters are ``const T *``; locals are
declared at the top of the function with zero initializers (every one is assigned before it is
read, which the flow checker proves; the initializers only keep compilers quiet). Only functions
reachable from the public entry points are printed, so nothing is unused.
"""
from __future__ import annotations

from .. import flowlang as L
from .. import layouts
from .flow_py import Lines, _num

C_PREC = {"cond": 1, "or": 2, "and": 3, "eq": 4, "rel": 5, "+": 6, "-": 6, "*": 7, "/": 7, "unary": 8, "atom": 10}
C_TYPES = {L.FLOAT: "double", L.INT: "int", L.BOOL: "int"}
#: C field names of the public layouts where Python spells them differently (lambda -> lam)
C_FIELD = {(lay.name, f.python): f.name for lay in layouts.LAYOUTS for f in lay.fields}

#: helpers the printed code calls; each is a builtin of the flow language or of the block printer
PRELUDE = r"""/* x in [0, n - 1] as an index: the floor of x, clamped; NaN gives 0 (no target can read out of bounds). */
static int table_index(const double x, const int n)
{
    return x >= 0.0 ? (x < (double)(n - 1) ? (int)x : n - 1) : 0;
}

/* The spacing of doubles at |x| (Python's math.ulp). */
static double ulp(const double x)
{
    return nextafter(fabs(x), INFINITY) - fabs(x);
}

/* The boundary layer of eq. (72): y clamped to [-1, 1], NaN stays NaN. */
static double sat(const double y)
{
    return y > 1.0 ? 1.0 : (y < -1.0 ? -1.0 : y);
}
"""


def ctype(t) -> str:
    return t.c_name if isinstance(t, L.StructT) else C_TYPES[t]


def zero(t) -> str:
    if isinstance(t, L.StructT):
        return "{" + ", ".join(zero(ft) for _, ft in t.fields) + "}"
    return "0.0" if t == L.FLOAT else "0"


def field_name(struct: L.StructT, name: str) -> str:
    return C_FIELD.get((struct.name, name), name) if struct.public else name


class CPrinter:
    """One flow function as a static C function."""

    def __init__(self, program: L.Program):
        self.prog = program

    # ------------------------------------------------------------ declarations
    def struct(self, st: L.StructT) -> list[str]:
        out = [f"/* {st.doc} */" if st.doc else f"/* {st.name} */", "typedef struct {"]
        for n, t in st.fields:
            out.append(f"    {ctype(t)} {n};")
        out.append(f"}} {st.c_name};")
        return out

    def prototype(self, fn: L.Function) -> str:
        params = []
        for n, t in fn.params:
            if isinstance(t, L.StructT):
                params.append(f"const {ctype(t)} *{n}")
            else:
                params.append(f"{'' if n in fn.assigned_params else 'const '}{ctype(t)} {n}")
        if isinstance(fn.ret, L.TupleT):
            params += [f"{ctype(t)} *out_{i}" for i, t in enumerate(fn.ret.items)]
            head = "void"
        else:
            head = ctype(fn.ret)
        return f"static {head} {fn.name}({', '.join(params) or 'void'})"

    # ------------------------------------------------------------ expressions
    def is_pointer(self, e) -> bool:
        return isinstance(e, L.Var) and isinstance(e.type, L.StructT) and any(
            n == e.name for n, _ in self.fn.params)

    def lvalue(self, e) -> str:
        if isinstance(e, L.Var):
            return e.name
        base = e.base
        sep = "->" if self.is_pointer(base) else "."
        return f"{self.lvalue(base)}{sep}{field_name(base.type, e.field)}"

    def address(self, e) -> str:
        """A pointer to a struct-valued variable or field."""
        if self.is_pointer(e):
            return e.name
        return f"&{self.lvalue(e)}"

    def struct_value(self, e) -> str:
        if isinstance(e, L.New):
            return f"({ctype(e.struct)}){{{', '.join(self.struct_value(a) if isinstance(a.type, L.StructT) else self.expr(a) for a in e.args)}}}"
        if self.is_pointer(e):
            return f"*{e.name}"
        if isinstance(e, (L.Var, L.Attr)):
            return self.lvalue(e)
        if isinstance(e, L.Call):
            return self.call(e)
        raise L.FlowError(f"cannot print a struct value of {type(e).__name__}")

    def expr(self, e, need=0) -> str:
        text, prec = self._expr(e)
        return f"({text})" if prec < need else text

    def _expr(self, e):
        P = C_PREC
        if isinstance(e, L.Num):
            if isinstance(e.value, bool):
                return ("1" if e.value else "0"), P["atom"]
            return _num(e.value), P["atom"] if e.value >= 0 else P["unary"]
        if isinstance(e, (L.Var, L.Attr)):
            return self.lvalue(e), P["atom"]
        if isinstance(e, L.Const):
            return self.const(e), P["atom"]
        if isinstance(e, L.Bin):
            p = P[e.op]
            left = self.expr(e.left, p)
            if e.op == "/" and e.left.type == L.INT and e.right.type == L.INT:
                left = f"(double){self.expr(e.left, P['unary'])}"
            return f"{left} {e.op} {self.expr(e.right, p + 1)}", p
        if isinstance(e, L.Neg):
            return f"-{self.expr(e.operand, P['unary'] + 1)}", P["unary"]
        if isinstance(e, L.Not):
            return f"!{self.expr(e.operand, P['unary'])}", P["unary"]
        if isinstance(e, L.Cmp):
            p = P["eq"] if e.op in ("==", "!=") else P["rel"]
            return f"{self.expr(e.left, P['rel'] + 1)} {e.op} {self.expr(e.right, P['rel'] + 1)}", p
        if isinstance(e, L.Logic):
            p = P[e.op]
            op = " && " if e.op == "and" else " || "
            need = p + 1 if e.op == "and" else P["and"] + 1  # (a && b) || c: parenthesised, as -Wparentheses asks
            return op.join(self.expr(i, need) for i in e.items), p
        if isinstance(e, L.Cond):
            p = P["cond"]
            return f"{self.expr(e.test, p + 1)} ? {self.expr(e.body, p + 1)} : {self.expr(e.orelse, p)}", p
        if isinstance(e, L.Call):
            return self.call(e), P["atom"]
        if isinstance(e, L.Index):
            return f"{e.table}[{e.index.name}]", P["atom"]
        raise L.FlowError(f"cannot print {type(e).__name__} in C")

    def const(self, e: L.Const) -> str:
        if e.kind == "enum":
            return f"HUGTOT_{e.name}"
        if e.kind == "error":
            return f"HUGTOT_E_{e.name}"
        if e.kind == "math":
            return {"nan": "NAN", "inf": "INFINITY", "pi": repr(3.141592653589793)}[e.name]
        return e.name

    def arg(self, a) -> str:
        return self.address(a) if isinstance(a.type, L.StructT) else self.expr(a)

    def call(self, e: L.Call, outs=()) -> str:
        args = [self.arg(a) for a in e.args] + list(outs)
        if e.kind == "builtin":
            return self.builtin(e)
        return f"{e.name}({', '.join(args)})"

    def builtin(self, e) -> str:
        a = [self.expr(x) for x in e.args]
        if e.name == "abs":
            return f"fabs({a[0]})" if e.args[0].type == L.FLOAT else f"({a[0]} < 0 ? -{a[0]} : {a[0]})"
        return {"min": lambda: f"fmin({a[0]}, {a[1]})", "max": lambda: f"fmax({a[0]}, {a[1]})",
                "float": lambda: f"(double)({a[0]})", "ulp": lambda: f"ulp({a[0]})",
                "table_index": lambda: f"table_index({a[0]}, {a[1]})"}[e.name]()

    # ------------------------------------------------------------ statements
    def function(self, fn: L.Function) -> list[str]:
        self.fn = fn
        self.dummies = []
        ln = Lines()
        self.ln = ln
        ln.depth = 1
        self.block(fn.body)
        body = ln.out
        decls = []
        loops = sorted(_loop_vars(fn.body))
        for n, t in fn.locals.items():
            decls.append(f"    {ctype(t)} {n} = {zero(t)};")
        for n, t in self.dummies:
            decls.append(f"    {ctype(t)} {n} = {zero(t)};")
        if loops:
            decls.append(f"    int {', '.join(loops)};")
        doc = fn.doc.replace("*/", "* /").split("\n")
        head = ["/* " + doc[0]] + [" * " + d if d else " *" for d in doc[1:]]
        head[-1] += " */"
        return head + [self.prototype(fn), "{"] + decls + body + ["}"]

    def block(self, stmts):
        for s in stmts:
            getattr(self, "stmt_" + type(s).__name__.lower())(s)

    def dummy(self, t) -> str:
        name = f"unused_{len(self.dummies)}"
        self.dummies.append((name, t))
        return name

    def stmt_assign(self, s: L.Assign):
        v = s.value
        if isinstance(v.type, L.TupleT):
            outs = []
            for t, ty in zip(s.targets, v.type.items):
                outs.append(f"&{self.dummy(ty)}" if t is None else self.address(t) if isinstance(ty, L.StructT)
                            else f"&{self.lvalue(t)}")
            self.ln.line(self.call(v, outs) + ";")
            return
        tgt = s.targets[0]
        if isinstance(v, L.New) and v.spread is not None:
            outs = [f"&{self.lvalue(tgt)}.{field_name(v.struct, n)}" for n, _ in v.struct.fields]
            self.ln.line(self.call(v.spread, outs) + ";")
            return
        if isinstance(v.type, L.StructT):
            self.ln.line(f"{self.lvalue(tgt)} = {self.struct_value(v)};")
            return
        self.ln.line(f"{self.lvalue(tgt)} = {self.expr(v)};")

    def stmt_if(self, s: L.If, keyword="if"):
        self.ln.line(f"{keyword} ({self.expr(s.test)}) {{")
        self.ln.depth += 1
        self.block(s.body)
        self.ln.depth -= 1
        if len(s.orelse) == 1 and isinstance(s.orelse[0], L.If):
            self.stmt_if(s.orelse[0], "} else if")
            return
        if s.orelse:
            self.ln.line("} else {")
            self.ln.depth += 1
            self.block(s.orelse)
            self.ln.depth -= 1
        self.ln.line("}")

    def stmt_loop(self, s: L.Loop):
        self.ln.line(f"for ({s.var} = 0; {s.var} < {s.count}; ++{s.var}) {{")
        self.ln.depth += 1
        self.block(s.body)
        self.ln.depth -= 1
        self.ln.line("}")

    def stmt_break(self, s):
        self.ln.line("break;")

    def stmt_return(self, s: L.Return):
        if isinstance(self.fn.ret, L.TupleT) and len(s.values) == 1:  # return f(...): f writes our outputs
            self.ln.line(self.call(s.values[0], [f"out_{i}" for i in range(len(self.fn.ret.items))]) + ";")
            self.ln.line("return;")
            return
        if isinstance(self.fn.ret, L.TupleT):
            for i, (v, t) in enumerate(zip(s.values, self.fn.ret.items)):
                val = self.struct_value(v) if isinstance(t, L.StructT) else self.expr(v)
                self.ln.line(f"*out_{i} = {val};")
            self.ln.line("return;")
        elif isinstance(self.fn.ret, L.StructT):
            self.ln.line(f"return {self.struct_value(s.values[0])};")
        else:
            self.ln.line(f"return {self.expr(s.values[0])};")


def _loop_vars(stmts) -> set:
    out = set()
    for s in stmts:
        if isinstance(s, L.Loop):
            out.add(s.var)
            out |= _loop_vars(s.body)
        elif isinstance(s, L.If):
            out |= _loop_vars(s.body) | _loop_vars(s.orelse)
    return out
