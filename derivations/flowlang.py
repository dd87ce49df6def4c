"""The flow language: the planner's control flow, written once, in a small typed subset of Python.

The formulas of the planner are SymPy blocks (``specs.py``); what ties them together (kernel
choice, the Newton solves and their brackets, regime choice, result assembly, sampling, the
paper's recipe, the checks) is written once in ``derivations/flow/*.py`` and compiled here into a
typed tree that :mod:`derivations.emit` prints for every target: scalar Python, NumPy (masked, many
moves or times at once) and C99. The source is parsed with :mod:`ast`, never imported or executed.

The language (everything else is refused with the file and line):

* types: ``float``, ``int``, ``bool``, structs (``class Fg(Struct)`` with annotated fields, or a
  layout of ``layouts.py``), ``tuple[...]`` as a return type;
* statements: assignment (to a local, a struct field, or several names from a call), augmented
  assignment, ``if``/``elif``/``else``, ``for i in range(N)`` with a constant ``N`` and ``break``,
  ``return``, ``pass``;
* expressions: numbers, ``+ - * /``, ``x**k`` for a small integer ``k``, comparisons (chained too),
  ``and``/``or``/``not``, ``a if c else b``, struct fields, struct constructors, calls of flow
  functions, of derived blocks ``B.name(...)``, of ``math.*`` functions and of the builtins
  ``min``, ``max`` (which ignore a NaN argument, as C's fmin and fmax), ``abs``, ``float``, ``ulp`` and
  ``table_index``, and reading a table
  ``TABLE[j]`` where ``j = table_index(x, len(TABLE))`` (so no target can read out of bounds);
* names: locals and parameters, module constants, the tables and scalars of ``specs.tables()``,
  ``RANGE_*`` limits, the enumerations of layouts.ENUMS (``Regime.*``, ``Mode.*``, ...) and ``E.*``
  (error codes).

Every local is assigned before it is read on every path, every function returns on every path,
and a variable keeps one type: the checks a C compiler and Python would each make only in part.
"""
from __future__ import annotations

import ast
import dataclasses
import pathlib
from typing import Union

from . import layouts

FLOAT, INT, BOOL = "float", "int", "bool"


class FlowError(Exception):
    """The flow source uses something outside the language (message has file and line)."""


# --------------------------------------------------------------------------- types
@dataclasses.dataclass(frozen=True)
class StructT:
    name: str
    c_name: str
    fields: tuple[tuple[str, "Type"], ...]
    doc: str
    public: bool = False  # a layout of layouts.py (declared in the C header)

    def field(self, name: str) -> "Type":
        for n, t in self.fields:
            if n == name:
                return t
        raise KeyError(name)

    def __str__(self):
        return self.name


@dataclasses.dataclass(frozen=True)
class TupleT:
    items: tuple["Type", ...]

    def __str__(self):
        return "tuple[" + ", ".join(map(str, self.items)) + "]"


Type = Union[str, StructT, TupleT]


def is_num(t) -> bool:
    return t in (FLOAT, INT)


def flat_fields(t: Type, prefix: str) -> list[tuple[str, str]]:
    """(flattened name, scalar type) of every scalar inside a value of type t named prefix."""
    if isinstance(t, StructT):
        out = []
        for n, ft in t.fields:
            out += flat_fields(ft, f"{prefix}_{n}")
        return out
    return [(prefix, t)]


def scalar_types(t: Type) -> list[str]:
    return [ty for _, ty in flat_fields(t, "x")]


# --------------------------------------------------------------------------- the tree
@dataclasses.dataclass
class Expr:
    type: Type = dataclasses.field(init=False, default=FLOAT)


@dataclasses.dataclass
class Num(Expr):
    value: object

    def __post_init__(self):
        self.type = BOOL if isinstance(self.value, bool) else (INT if isinstance(self.value, int) else FLOAT)


@dataclasses.dataclass
class Var(Expr):
    name: str
    vtype: Type

    def __post_init__(self):
        self.type = self.vtype


@dataclasses.dataclass
class Const(Expr):
    """A named constant: module constant, table scalar, range limit, regime or error code."""

    kind: str  # "const", "enum", "error", "math"
    name: str
    value: object

    def __post_init__(self):
        self.type = FLOAT if isinstance(self.value, float) else INT


@dataclasses.dataclass
class Attr(Expr):
    base: Expr
    field: str

    def __post_init__(self):
        self.type = self.base.type.field(self.field)


@dataclasses.dataclass
class Bin(Expr):
    op: str  # + - * /
    left: Expr
    right: Expr

    def __post_init__(self):
        both_int = self.left.type == INT and self.right.type == INT
        self.type = INT if both_int and self.op != "/" else FLOAT


@dataclasses.dataclass
class Neg(Expr):
    operand: Expr

    def __post_init__(self):
        self.type = self.operand.type


@dataclasses.dataclass
class Not(Expr):
    operand: Expr

    def __post_init__(self):
        self.type = BOOL


@dataclasses.dataclass
class Cmp(Expr):
    op: str  # < <= > >= == !=
    left: Expr
    right: Expr

    def __post_init__(self):
        self.type = BOOL


@dataclasses.dataclass
class Logic(Expr):
    op: str  # and, or
    items: list

    def __post_init__(self):
        self.type = BOOL


@dataclasses.dataclass
class Cond(Expr):
    test: Expr
    body: Expr
    orelse: Expr

    def __post_init__(self):
        self.type = FLOAT if FLOAT in (self.body.type, self.orelse.type) else self.body.type


@dataclasses.dataclass
class Call(Expr):
    kind: str  # "math", "block", "flow", "builtin"
    name: str
    args: list
    rtype: Type

    def __post_init__(self):
        self.type = self.rtype


@dataclasses.dataclass
class New(Expr):
    """A struct constructor; ``spread`` is a block call whose outputs fill the fields."""

    struct: StructT
    args: list
    spread: Call | None = None

    def __post_init__(self):
        self.type = self.struct


@dataclasses.dataclass
class Index(Expr):
    table: str
    index: Var


@dataclasses.dataclass
class Stmt:
    line: int


@dataclasses.dataclass
class Assign(Stmt):
    targets: list  # Var, Attr, or None (discarded); several only when value is a tuple-returning call
    value: Expr


@dataclasses.dataclass
class If(Stmt):
    test: Expr
    body: list
    orelse: list


@dataclasses.dataclass
class Loop(Stmt):
    var: str
    count: int
    body: list


@dataclasses.dataclass
class Break(Stmt):
    pass


@dataclasses.dataclass
class Return(Stmt):
    values: list


@dataclasses.dataclass
class Function:
    name: str
    doc: str
    params: list  # [(name, type)]
    ret: Type  # a scalar type, a struct, or a TupleT
    body: list
    locals: dict  # name -> type (params excluded), in order of first assignment
    assigned_params: set
    module: str
    line: int

    @property
    def returns(self) -> list:
        return list(self.ret.items) if isinstance(self.ret, TupleT) else [self.ret]


@dataclasses.dataclass
class Program:
    structs: dict  # name -> StructT (internal ones, in order)
    constants: dict  # name -> value (module constants)
    functions: dict  # name -> Function, in source order
    tables: dict  # name -> list of floats
    scalars: dict  # name -> number (specs.tables() scalars and range limits)

    def calls(self, fn: Function) -> set:
        out = set()

        def walk_expr(e):
            if isinstance(e, Call) and e.kind == "flow":
                out.add(e.name)
            for f in dataclasses.fields(e):
                v = getattr(e, f.name)
                for item in (v if isinstance(v, list) else [v]):
                    if isinstance(item, Expr):
                        walk_expr(item)

        def walk(stmts):
            for s in stmts:
                for f in dataclasses.fields(s):
                    v = getattr(s, f.name)
                    for item in (v if isinstance(v, list) else [v]):
                        if isinstance(item, Expr):
                            walk_expr(item)
                        elif isinstance(item, Stmt):
                            walk([item])

        walk(fn.body)
        return out

    def reachable(self, roots) -> list:
        """Functions reachable from roots, in source order (callees may come after callers)."""
        seen, todo = set(), list(roots)
        while todo:
            name = todo.pop()
            if name in seen:
                continue
            if name not in self.functions:
                raise FlowError(f"no flow function {name!r}")
            seen.add(name)
            todo += sorted(self.calls(self.functions[name]))
        return [f for n, f in self.functions.items() if n in seen]


# --------------------------------------------------------------------------- environment
MATH = {"sqrt": 1, "cbrt": 1, "exp": 1, "expm1": 1, "log": 1, "log1p": 1, "tanh": 1, "tan": 1, "atan": 1,
        "cos": 1, "sin": 1, "isfinite": 1}
MATH_CONSTS = ("nan", "inf", "pi")
BUILTINS = {"min": 2, "max": 2, "abs": 1, "float": 1, "ulp": 1, "table_index": 2}
C_KEYWORDS = {"auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else", "enum",
              "extern", "float", "for", "goto", "if", "inline", "int", "long", "register", "restrict", "return",
              "short", "signed", "sizeof", "static", "struct", "switch", "typedef", "union", "unsigned", "void",
              "volatile", "while", "lambda"}
#: names a target's printed code uses besides the program's own: modules, the blocks' namespace, libm and
#: the helpers of the C prelude, Python's builtins the printers call, C's NaN and infinity
RESERVED = ({"math", "numpy", "B", "E", "Struct", *(en.name for en in layouts.ENUMS), "sat", "fmin", "fmax", "NAN", "INFINITY", "len", "range",
             "int", "bool", "tuple", "print", "True", "False", "None"} | set(MATH) | set(BUILTINS) | set(MATH_CONSTS))
#: prefixes of the names the printers make up (out-pointers, discarded results, C types, the interface)
RESERVED_PREFIXES = ("_", "out_", "unused_", "hugtot_", "HUGTOT_", "E_")


def layout_struct(lay: layouts.Layout) -> StructT:
    return StructT(lay.name, lay.c_name, tuple((f.python, f.kind) for f in lay.fields), lay.doc, public=True)


@dataclasses.dataclass
class Env:
    blocks: dict  # name -> specs.Block
    tables: dict  # name -> list
    scalars: dict  # name -> number


# --------------------------------------------------------------------------- parsing
class _Checker:
    """Turns one function's AST into the typed tree, checking the rules of the language."""

    def __init__(self, prog: "_Loader", fdef: ast.FunctionDef, module: str):
        self.prog = prog
        self.fdef = fdef
        self.module = module
        self.params = []
        self.locals = {}
        self.assigned_params = set()
        self.loops = []  # loop variable names
        self.loop_names = set()  # every loop's variable, for the check of printed names

    # -- errors
    def fail(self, node, msg):
        raise FlowError(f"{self.module}.py:{getattr(node, 'lineno', self.fdef.lineno)}: {self.fdef.name}: {msg}")

    # -- names and types
    def type_of_var(self, name):
        for n, t in self.params:
            if n == name:
                return t
        if name in self.locals:
            return self.locals[name]
        if name in self.loops:
            return INT
        return None

    def check_name(self, node, name):
        if name in C_KEYWORDS or name in RESERVED or name.startswith(RESERVED_PREFIXES) or name.endswith("_t"):
            self.fail(node, f"{name!r} is not allowed as a variable name (a name the printed code uses)")

    def declare(self, node, name, t):
        self.check_name(node, name)
        if name in self.prog.functions_ast or name in self.prog.env.blocks:
            self.fail(node, f"{name!r} is the name of a function")
        old = self.type_of_var(name)
        if old is None:
            if name in self.prog.constants or name in self.prog.env.scalars or name in self.prog.env.tables:
                self.fail(node, f"{name!r} is a constant")
            self.locals[name] = t
            return t
        if name in self.loops:
            self.fail(node, f"the loop variable {name!r} is read-only")
        if old == t or (old == FLOAT and t == INT):
            if any(n == name for n, _ in self.params):
                if isinstance(old, StructT):
                    self.fail(node, f"the struct parameter {name!r} is read-only")
                self.assigned_params.add(name)
            return old
        self.fail(node, f"{name!r} is {old}, cannot hold {t}")

    # -- function
    def function(self) -> Function:
        f = self.fdef
        if f.decorator_list or f.args.vararg or f.args.kwarg or f.args.kwonlyargs or f.args.defaults:
            self.fail(f, "plain positional parameters only")
        for arg in f.args.args:
            if arg.annotation is None:
                self.fail(arg, f"parameter {arg.arg!r} needs a type")
            self.check_name(arg, arg.arg)
            self.params.append((arg.arg, self.prog.parse_type(arg.annotation, self, arg)))
        if f.returns is None:
            self.fail(f, "the return type is missing")
        ret = self.prog.parse_type(f.returns, self, f, allow_tuple=True)
        doc = ast.get_docstring(f) or ""
        body = f.body[1:] if doc else f.body
        self.ret = ret
        stmts = self.block(body)
        if not _always_returns(stmts):
            self.fail(f, "not every path returns")
        fn = Function(f.name, doc, self.params, ret, stmts, self.locals, self.assigned_params, self.module, f.lineno)
        self.check_flat_names(f)
        _check_definite_assignment(fn, self.fail)
        read = _names_read(stmts)
        for name in [n for n, _ in self.params] + list(self.locals):
            if name not in read:
                self.fail(f, f"{name!r} is never read (drop it, or discard it as _)")
        return fn

    def check_flat_names(self, node):
        """The Python printers spell a struct's fields as one name each (k.kd.L is k_kd_L): no two
        variables, fields or not, may print to the same name."""
        seen = {}
        for name, t in self.params + list(self.locals.items()) + [(n, INT) for n in sorted(self.loop_names)]:
            for flat in _flat_names(name, t):
                if flat in seen and seen[flat] != name:
                    self.fail(node, f"{name!r} and {seen[flat]!r} both print as {flat!r}: rename one")
                seen[flat] = name
            if isinstance(t, StructT) and name in seen and seen[name] != name:
                self.fail(node, f"{name!r} and {seen[name]!r} both print as {name!r}: rename one")

    def block(self, nodes) -> list:
        out = []
        for node in nodes:
            out += self.stmt(node)
        return out

    def stmt(self, node) -> list:
        if isinstance(node, ast.Pass):
            return []
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
            return []  # a comment string
        if isinstance(node, ast.Assign):
            if len(node.targets) != 1:
                self.fail(node, "one target per assignment")
            return [self.assign(node, node.targets[0], node.value)]
        if isinstance(node, ast.AnnAssign):
            if node.value is None:
                self.fail(node, "declare a variable by assigning it")
            want = self.prog.parse_type(node.annotation, self, node)
            st = self.assign(node, node.target, node.value)
            if st.targets[0].type != want:
                self.fail(node, f"annotated {want}, assigned {st.targets[0].type}")
            return [st]
        if isinstance(node, ast.AugAssign):
            ops = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/"}
            if type(node.op) not in ops or not isinstance(node.target, ast.Name):
                self.fail(node, "augmented assignment is +=, -=, *= or /= on a name")
            cur = self.expr(ast.Name(id=node.target.id, ctx=ast.Load(), lineno=node.lineno))
            val = Bin(ops[type(node.op)], cur, self.expr(node.value))
            t = self.declare(node, node.target.id, val.type)
            return [Assign(node.lineno, [Var(node.target.id, t)], val)]
        if isinstance(node, ast.If):
            test = self.condition(node.test)
            return [If(node.lineno, test, self.block(node.body), self.block(node.orelse))]
        if isinstance(node, ast.For):
            return [self.loop(node)]
        if isinstance(node, ast.Break):
            if not self.loops:
                self.fail(node, "break outside a loop")
            return [Break(node.lineno)]
        if isinstance(node, ast.Return):
            return [self.ret_stmt(node)]
        self.fail(node, f"statement not in the language: {type(node).__name__}")

    def loop(self, node: ast.For) -> Loop:
        if node.orelse:
            self.fail(node, "for ... else is not in the language")
        if not (isinstance(node.target, ast.Name) and isinstance(node.iter, ast.Call)
                and isinstance(node.iter.func, ast.Name) and node.iter.func.id == "range"
                and len(node.iter.args) == 1):
            self.fail(node, "loops are `for i in range(N)` with a constant N")
        count = self.const_int(node.iter.args[0])
        name = node.target.id
        self.check_name(node, name)
        if self.type_of_var(name) is not None:
            self.fail(node, f"loop variable {name!r} is already a variable")
        self.loops.append(name)
        self.loop_names.add(name)
        body = self.block(node.body)
        self.loops.pop()
        return Loop(node.lineno, name, count, body)

    def const_int(self, node) -> int:
        e = self.expr(node)
        val = _fold(e)
        if not isinstance(val, int) or isinstance(val, bool) or val < 0:
            self.fail(node, "the loop count must be a constant integer >= 0")
        return val

    def ret_stmt(self, node: ast.Return) -> Return:
        want = self.ret.items if isinstance(self.ret, TupleT) else (self.ret,)
        vals = node.value.elts if isinstance(node.value, ast.Tuple) else ([node.value] if node.value else [])
        if len(vals) == 1 and len(want) > 1:  # return f(...) of a function with the same results
            e = self.expr(vals[0])
            if isinstance(e, Call) and e.type == self.ret:
                return Return(node.lineno, [e])
        if len(vals) != len(want):
            self.fail(node, f"returns {len(vals)} values, the signature says {len(want)}")
        out = []
        for v, t in zip(vals, want):
            e = self.expr(v)
            if not _assignable(t, e.type):
                self.fail(node, f"returns {e.type} where the signature says {t}")
            out.append(e)
        return Return(node.lineno, out)

    def assign(self, node, target, value) -> Assign:
        if isinstance(target, ast.Tuple):
            call = self.expr(value)
            if not (isinstance(call, Call) and isinstance(call.type, TupleT)):
                self.fail(node, "several targets need a call that returns several values")
            if len(target.elts) != len(call.type.items):
                self.fail(node, f"{len(target.elts)} targets for {len(call.type.items)} values")
            targets = []
            for elt, t in zip(target.elts, call.type.items):
                if isinstance(elt, ast.Name) and elt.id == "_":
                    targets.append(None)
                elif isinstance(elt, ast.Name):
                    targets.append(Var(elt.id, self.declare(elt, elt.id, t)))
                else:
                    self.fail(elt, "unpack into plain names")
            self._no_alias(node, targets, call)
            return Assign(node.lineno, targets, call)
        val = self.expr(value)
        if isinstance(val.type, TupleT):
            self.fail(node, "a call returning several values must be unpacked")
        if isinstance(target, ast.Name):
            if target.id == "_":
                self.fail(node, "assign to a name")
            tgt = Var(target.id, self.declare(node, target.id, val.type))
        elif isinstance(target, ast.Attribute):
            tgt = self.expr(target)
            root = tgt
            while isinstance(root, Attr):
                root = root.base
            if not isinstance(root, Var) or root.name not in self.locals:
                self.fail(node, "only fields of local structs can be assigned")
            if not _assignable(tgt.type, val.type):
                self.fail(node, f"field is {tgt.type}, value is {val.type}")
        else:
            self.fail(node, "assign to a name or a field")
        if isinstance(val, Call):
            self._no_alias(node, [tgt], val)
        return Assign(node.lineno, [tgt], val)

    def _no_alias(self, node, targets, call):
        """A call's results may not land in a struct it reads (C passes structs by pointer)."""
        if call.kind != "flow":
            return
        names = {t.name for t in targets if isinstance(t, Var)}
        for a in call.args:
            root = a
            while isinstance(root, Attr):
                root = root.base
            if isinstance(a.type, StructT) and isinstance(root, Var) and root.name in names:
                self.fail(node, f"{root.name!r} is both read and written by the call")

    def condition(self, node) -> Expr:
        e = self.expr(node)
        if e.type != BOOL:
            self.fail(node, "a condition must be a comparison or a bool")
        return e

    # -- expressions
    def expr(self, node) -> Expr:
        if isinstance(node, ast.Constant):
            if isinstance(node.value, (bool, int, float)):
                return Num(node.value)
            self.fail(node, "only numbers and booleans are literals")
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.Attribute):
            return self.attribute(node)
        if isinstance(node, ast.BinOp):
            return self.binop(node)
        if isinstance(node, ast.UnaryOp):
            x = self.expr(node.operand)
            if isinstance(node.op, ast.USub) and is_num(x.type):
                return Neg(x)
            if isinstance(node.op, ast.UAdd) and is_num(x.type):
                return x
            if isinstance(node.op, ast.Not) and x.type == BOOL:
                return Not(x)
            self.fail(node, "unary operator on the wrong type")
        if isinstance(node, ast.Compare):
            return self.compare(node)
        if isinstance(node, ast.BoolOp):
            items = [self.expr(v) for v in node.values]
            if any(i.type != BOOL for i in items):
                self.fail(node, "and/or take bools")
            return Logic("and" if isinstance(node.op, ast.And) else "or", items)
        if isinstance(node, ast.IfExp):
            test, body, orelse = self.condition(node.test), self.expr(node.body), self.expr(node.orelse)
            if not (body.type == orelse.type or (is_num(body.type) and is_num(orelse.type))):
                self.fail(node, f"both sides of a conditional need one type ({body.type}, {orelse.type})")
            if isinstance(body.type, (StructT, TupleT)):
                self.fail(node, "conditional values are scalars")
            return Cond(test, body, orelse)
        if isinstance(node, ast.Call):
            return self.call(node)
        if isinstance(node, ast.Subscript):
            return self.subscript(node)
        self.fail(node, f"expression not in the language: {type(node).__name__}")

    def name(self, node) -> Expr:
        nm = node.id
        t = self.type_of_var(nm)
        if t is not None:
            return Var(nm, t)
        if nm in self.prog.constants:
            return Const("const", nm, self.prog.constants[nm])
        if nm in self.prog.env.scalars:
            return Const("const", nm, self.prog.env.scalars[nm])
        if nm in ("True", "False"):
            return Num(nm == "True")
        self.fail(node, f"unknown name {nm!r}")

    def attribute(self, node) -> Expr:
        if isinstance(node.value, ast.Name):
            base = node.value.id
            enum = next((en for en in layouts.ENUMS if en.name == base), None)
            if enum is not None and self.type_of_var(base) is None:
                members = {m: v for m, v, _ in enum.members}
                if node.attr not in members:
                    self.fail(node, f"no {base}.{node.attr}")
                return Const("enum", enum.py_name(node.attr), members[node.attr])
            if base == "E" and self.type_of_var(base) is None:
                if node.attr not in layouts.ERROR_CODES:
                    self.fail(node, f"no error code {node.attr}")
                return Const("error", node.attr, layouts.ERROR_CODES[node.attr])
            if base == "math" and self.type_of_var(base) is None:
                if node.attr in MATH_CONSTS:
                    return Const("math", node.attr, 0.0)
                self.fail(node, f"math.{node.attr} is not a constant of the language")
        if not isinstance(node.value, (ast.Name, ast.Attribute)):
            self.fail(node, "read the fields of a variable: assign the struct a call returns first")
        obj = self.expr(node.value)
        if not isinstance(obj.type, StructT):
            self.fail(node, f"{type(obj).__name__} of type {obj.type} has no fields")
        try:
            obj.type.field(node.attr)
        except KeyError:
            self.fail(node, f"{obj.type} has no field {node.attr!r}")
        return Attr(obj, node.attr)

    def binop(self, node) -> Expr:
        ops = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/"}
        left = self.expr(node.left)
        if isinstance(node.op, ast.Pow):
            k = _fold(self.expr(node.right))
            if not (isinstance(k, int) and 1 <= k <= 4) or not is_num(left.type):
                self.fail(node, "powers are x**k with a constant integer 1 <= k <= 4 (use math.* otherwise)")
            out = left
            for _ in range(k - 1):
                out = Bin("*", out, left)
            return out
        if type(node.op) not in ops:
            self.fail(node, "operator not in the language")
        right = self.expr(node.right)
        if not (is_num(left.type) and is_num(right.type)):
            self.fail(node, f"arithmetic on {left.type} and {right.type}")
        return Bin(ops[type(node.op)], left, right)

    def compare(self, node) -> Expr:
        ops = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==", ast.NotEq: "!="}
        items = [self.expr(node.left)] + [self.expr(c) for c in node.comparators]
        parts = []
        for op, l, r in zip(node.ops, items[:-1], items[1:]):
            if type(op) not in ops:
                self.fail(node, "comparison not in the language")
            if not ((is_num(l.type) and is_num(r.type)) or (l.type == r.type == BOOL and type(op) in (ast.Eq, ast.NotEq))):
                self.fail(node, f"cannot compare {l.type} and {r.type}")
            parts.append(Cmp(ops[type(op)], l, r))
        return parts[0] if len(parts) == 1 else Logic("and", parts)

    def call(self, node) -> Expr:
        if node.keywords:
            self.fail(node, "no keyword arguments")
        func = node.func
        spread = len(node.args) == 1 and isinstance(node.args[0], ast.Starred)
        if not spread and any(isinstance(a, ast.Starred) for a in node.args):
            self.fail(node, "*args only as the single argument of a struct constructor")
        if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) and func.value.id == "math":
            if func.attr not in MATH:
                self.fail(node, f"math.{func.attr} is not in the language")
            args = self.args(node, MATH[func.attr])
            if any(not is_num(a.type) for a in args):
                self.fail(node, f"math.{func.attr} takes numbers")
            return Call("math", func.attr, args, BOOL if func.attr == "isfinite" else FLOAT)
        if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) and func.value.id == "B":
            blk = self.prog.env.blocks.get(func.attr)
            if blk is None:
                self.fail(node, f"no derived block {func.attr!r} in specs.py")
            args = self.args(node, len(blk.inputs))
            for a, sym in zip(args, blk.inputs):
                if not is_num(a.type):
                    self.fail(node, f"block {blk.name}: argument for {sym} is {a.type}")
            n_out = len(blk.outputs)
            return Call("block", blk.name, args, FLOAT if n_out == 1 else TupleT((FLOAT,) * n_out))
        if not isinstance(func, ast.Name):
            self.fail(node, "calls are of flow functions, B.<block>, math.<fn> or builtins")
        name = func.id
        if name in self.prog.structs_all:
            st = self.prog.structs_all[name]
            if spread:
                inner = self.expr(node.args[0].value)
                if not (isinstance(inner, Call) and inner.kind == "block"):
                    self.fail(node, "*args of a struct constructor must be a block call")
                types = inner.type.items if isinstance(inner.type, TupleT) else (inner.type,)
                if len(types) != len(st.fields) or any(t != FLOAT for _, t in st.fields):
                    self.fail(node, f"block {inner.name} gives {len(types)} values for {len(st.fields)} fields")
                return New(st, [], inner)
            args = self.args(node, len(st.fields))
            for a, (fn, ft) in zip(args, st.fields):
                if not _assignable(ft, a.type):
                    self.fail(node, f"{st.name}.{fn} is {ft}, given {a.type}")
            return New(st, args)
        if spread:
            self.fail(node, "*args only in a struct constructor")
        if name in BUILTINS:
            return self.builtin(node, name)
        if name in self.prog.functions_ast:
            sig = self.prog.signature(name, node)
            params, ret = sig
            args = self.args(node, len(params))
            for a, (pn, pt) in zip(args, params):
                if not _assignable(pt, a.type):
                    self.fail(node, f"{name}: parameter {pn} is {pt}, given {a.type}")
                if isinstance(pt, StructT) and not isinstance(a, (Var, Attr)):
                    self.fail(node, f"{name}: pass the struct {pn} as a variable")
            return Call("flow", name, args, ret)
        self.fail(node, f"unknown function {name!r}")

    def builtin(self, node, name) -> Expr:
        if name == "table_index":
            if len(node.args) != 2:
                self.fail(node, "table_index(x, len(TABLE))")
            x = self.expr(node.args[0])
            n = node.args[1]
            if not (isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id == "len"
                    and len(n.args) == 1 and isinstance(n.args[0], ast.Name) and n.args[0].id in self.prog.env.tables):
                self.fail(node, "table_index(x, len(TABLE)) with a table name")
            if not is_num(x.type):
                self.fail(node, "table_index takes a number")
            return Call("builtin", "table_index", [x, Num(len(self.prog.env.tables[n.args[0].id]))], INT)
        args = self.args(node, BUILTINS[name])
        if any(not is_num(a.type) for a in args):
            self.fail(node, f"{name} takes numbers")
        if name in ("min", "max"):
            if any(a.type != FLOAT for a in args):
                self.fail(node, f"{name} takes floats")
            return Call("builtin", name, args, FLOAT)
        if name == "abs":
            return Call("builtin", "abs", args, args[0].type)
        return Call("builtin", name, args, FLOAT)  # float(), ulp()

    def args(self, node, n):
        if len(node.args) != n:
            self.fail(node, f"{n} arguments expected, {len(node.args)} given")
        return [self.expr(a) for a in node.args]

    def subscript(self, node) -> Expr:
        if not (isinstance(node.value, ast.Name) and node.value.id in self.prog.env.tables):
            self.fail(node, "only tables can be indexed")
        idx = node.slice
        if not isinstance(idx, ast.Name):
            self.fail(node, "index a table with a variable from table_index")
        var = self.expr(idx)
        src = self.index_source(idx.id)
        if src is None or len(self.prog.env.tables[src]) != len(self.prog.env.tables[node.value.id]):
            self.fail(node, f"{idx.id} must come from table_index(x, len(T)), T a table as long as {node.value.id}")
        return Index(node.value.id, var)

    def index_source(self, name):
        """The table a variable was bounded by, if every binding of it (assignment of any form, loop
        variable, parameter) is ``name = table_index(x, len(T))`` of one table T."""
        tables = set()
        if any(a.arg == name for a in self.fdef.args.args):
            return None
        for n in ast.walk(self.fdef):
            if isinstance(n, ast.Assign):
                bound = [t for t in n.targets if name in _bound_names(t)]
                if not bound:
                    continue
                v = n.value
                ok = (all(isinstance(t, ast.Name) for t in bound) and isinstance(v, ast.Call)
                      and isinstance(v.func, ast.Name) and v.func.id == "table_index" and len(v.args) == 2
                      and isinstance(v.args[1], ast.Call) and len(v.args[1].args) == 1
                      and isinstance(v.args[1].args[0], ast.Name))
                tables.add(v.args[1].args[0].id if ok else None)
            elif isinstance(n, (ast.AugAssign, ast.AnnAssign, ast.NamedExpr)) and name in _bound_names(n.target):
                return None
            elif isinstance(n, (ast.For, ast.comprehension)) and name in _bound_names(n.target):
                return None
        return tables.pop() if len(tables) == 1 else None


def _flat_names(name, t) -> list:
    """The names a variable prints as in Python: itself, or one per field of a struct (nested ones too)."""
    if not isinstance(t, StructT):
        return [name]
    return [n for f, ft in t.fields for n in _flat_names(f"{name}_{f}", ft)]


def _bound_names(target) -> set:
    """The variable names an assignment target binds (a tuple binds each of its names)."""
    return {n.id for n in ast.walk(target) if isinstance(n, ast.Name)}


def _assignable(want, got) -> bool:
    return want == got or (want == FLOAT and got == INT)


def _fold(e):
    """The value of a constant integer expression, else None."""
    if isinstance(e, Num):
        return e.value
    if isinstance(e, Const) and e.kind == "const":
        return e.value
    if isinstance(e, Bin) and e.op in "+-*":
        lv, rv = _fold(e.left), _fold(e.right)
        if isinstance(lv, int) and isinstance(rv, int):
            return {"+": lv + rv, "-": lv - rv, "*": lv * rv}[e.op]
    if isinstance(e, Neg):
        v = _fold(e.operand)
        return -v if isinstance(v, (int, float)) else None
    return None


def _names_read(stmts) -> set:
    """Every variable name an expression of stmts reads (a field counts as its struct)."""
    out = set()

    def expr(e):
        if isinstance(e, Var):
            out.add(e.name)
        for f in dataclasses.fields(e):
            v = getattr(e, f.name)
            for item in (v if isinstance(v, list) else [v]):
                if isinstance(item, Expr):
                    expr(item)

    def walk(ss):
        for s in ss:
            if isinstance(s, Assign):
                expr(s.value)
                for t in s.targets:
                    if isinstance(t, Attr):  # assigning a field reads the struct it belongs to
                        expr(t.base)
            elif isinstance(s, If):
                expr(s.test)
                walk(s.body)
                walk(s.orelse)
            elif isinstance(s, Loop):
                walk(s.body)
            elif isinstance(s, Return):
                for v in s.values:
                    expr(v)

    walk(stmts)
    return out



def _always_returns(stmts) -> bool:
    for s in stmts:
        if isinstance(s, Return):
            return True
        if isinstance(s, If) and _always_returns(s.body) and _always_returns(s.orelse):
            return True
    return False


def _check_definite_assignment(fn: Function, fail) -> None:
    """Every local is assigned on every path before it is read (Python and C would differ otherwise)."""
    params = {n for n, _ in fn.params}

    def reads(e, out):
        if isinstance(e, Var):
            out.add(e.name)
        for f in dataclasses.fields(e):
            v = getattr(e, f.name)
            for item in (v if isinstance(v, list) else [v]):
                if isinstance(item, Expr):
                    reads(item, out)
        return out

    def run(stmts, assigned, loops):
        """Returns the set assigned at the end, or None if the block never falls through."""
        for s in stmts:
            if isinstance(s, Assign):
                for name in reads(s.value, set()):
                    if name not in assigned and name not in params and name not in loops:
                        fail(_Node(s.line), f"{name!r} may be read before it is assigned")
                for t in s.targets:
                    if isinstance(t, Attr):
                        root = t
                        while isinstance(root, Attr):
                            root = root.base
                        if root.name not in assigned:
                            fail(_Node(s.line), f"field of {root.name!r} assigned before {root.name!r}")
                    elif isinstance(t, Var):
                        assigned = assigned | {t.name}
            elif isinstance(s, If):
                for name in reads(s.test, set()):
                    if name not in assigned and name not in params and name not in loops:
                        fail(_Node(s.line), f"{name!r} may be read before it is assigned")
                a = run(s.body, assigned, loops)
                b = run(s.orelse, assigned, loops)
                if a is None and b is None:
                    return None
                assigned = b if a is None else (a if b is None else a & b)
            elif isinstance(s, Loop):
                run(s.body, assigned, loops | {s.var})  # the body may run zero times: nothing new after it
            elif isinstance(s, Return):
                for v in s.values:
                    for name in reads(v, set()):
                        if name not in assigned and name not in params and name not in loops:
                            fail(_Node(s.line), f"{name!r} may be read before it is assigned")
                return None
            elif isinstance(s, Break):
                return None
        return assigned

    run(fn.body, set(), set())


@dataclasses.dataclass
class _Node:
    lineno: int


class _Loader:
    """Reads the flow modules: structs, constants, function signatures, then bodies."""

    def __init__(self, env: Env):
        self.env = env
        self.structs = {}
        self.structs_all = {lay.name: layout_struct(lay) for lay in layouts.LAYOUTS}
        self.constants = {}
        self.functions_ast = {}  # name -> (FunctionDef, module)
        self.signatures = {}

    def parse_type(self, node, checker, where, allow_tuple=False) -> Type:
        if isinstance(node, ast.Name):
            if node.id in (FLOAT, INT, BOOL):
                return node.id
            if node.id in self.structs_all:
                return self.structs_all[node.id]
        if (allow_tuple and isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name)
                and node.value.id == "tuple"):
            elts = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
            if len(elts) < 2:
                raise FlowError(f"line {node.lineno}: a tuple return has at least two values")
            return TupleT(tuple(self.parse_type(e, checker, where) for e in elts))
        msg = f"unknown type {ast.unparse(node)}"
        if checker is not None:
            checker.fail(where, msg)
        raise FlowError(msg)

    def add_module(self, name: str, source: str):
        tree = ast.parse(source, filename=f"{name}.py")
        for node in tree.body:
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                continue  # names documented for readers; the compiler resolves names itself
            if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
                continue  # docstrings
            if isinstance(node, ast.ClassDef):
                self.add_struct(name, node)
            elif isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
                val = node.value
                if not (isinstance(val, ast.Constant) and isinstance(val.value, (int, float))
                        and not isinstance(val.value, bool)):
                    raise FlowError(f"{name}.py:{node.lineno}: module constants are numbers")
                cname = node.targets[0].id
                if cname in self.constants or cname in self.env.scalars:
                    raise FlowError(f"{name}.py:{node.lineno}: {cname} defined twice")
                self.constants[cname] = val.value
            elif isinstance(node, ast.FunctionDef):
                if node.name in self.functions_ast or node.name in self.env.blocks:
                    raise FlowError(f"{name}.py:{node.lineno}: {node.name} defined twice (or a block's name)")
                self.functions_ast[node.name] = (node, name)
            else:
                raise FlowError(f"{name}.py:{node.lineno}: only structs, constants and functions at module level")

    def add_struct(self, module, node: ast.ClassDef):
        if [b.id for b in node.bases if isinstance(b, ast.Name)] != ["Struct"]:
            raise FlowError(f"{module}.py:{node.lineno}: classes are structs: class {node.name}(Struct)")
        doc = ast.get_docstring(node) or ""
        fields = []
        for item in node.body:
            if isinstance(item, ast.Expr) and isinstance(item.value, ast.Constant):
                continue
            if not (isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name) and item.value is None):
                raise FlowError(f"{module}.py:{item.lineno}: struct fields are `name: type`")
            fields.append((item.target.id, self.parse_type(item.annotation, None, item)))
        c_name = "".join("_" + ch.lower() if ch.isupper() and i else ch.lower()
                         for i, ch in enumerate(node.name)) + "_t"
        if len(fields) < 2:
            raise FlowError(f"{module}.py:{node.lineno}: a struct has at least two fields")
        st = StructT(node.name, c_name, tuple(fields), doc)
        if node.name in self.structs_all:
            raise FlowError(f"{module}.py:{node.lineno}: struct {node.name} defined twice")
        self.structs[node.name] = st
        self.structs_all[node.name] = st

    def signature(self, name, where=None):
        if name not in self.signatures:
            fdef, module = self.functions_ast[name]
            params = []
            for arg in fdef.args.args:
                if arg.annotation is None:
                    raise FlowError(f"{module}.py:{fdef.lineno}: {name}: parameter {arg.arg} needs a type")
                params.append((arg.arg, self.parse_type(arg.annotation, None, arg)))
            if fdef.returns is None:
                raise FlowError(f"{module}.py:{fdef.lineno}: {name}: the return type is missing")
            self.signatures[name] = (params, self.parse_type(fdef.returns, None, fdef, allow_tuple=True))
        return self.signatures[name]

    def program(self) -> Program:
        funcs = {}
        for name, (fdef, module) in self.functions_ast.items():
            funcs[name] = _Checker(self, fdef, module).function()
        scalars = dict(self.env.scalars)
        return Program(self.structs, self.constants, funcs, self.env.tables, scalars)


FLOW_DIR = pathlib.Path(__file__).resolve().parent / "flow"


def load(env: Env, modules=None) -> Program:
    """Parse and check the flow modules (all of derivations/flow/ in name order by default)."""
    loader = _Loader(env)
    paths = sorted(FLOW_DIR.glob("*.py")) if modules is None else [FLOW_DIR / f"{m}.py" for m in modules]
    for p in paths:
        if p.name.startswith("_"):
            continue
        loader.add_module(p.stem, p.read_text())
    return loader.program()


def load_source(env: Env, sources: dict) -> Program:
    """Parse modules given as {name: source} (the tests use this for small programs)."""
    loader = _Loader(env)
    for name, src in sources.items():
        loader.add_module(name, src)
    return loader.program()
