"""The flow language: what it refuses, and that its three printers (scalar Python, NumPy lanes, C) give
the same results on a program whose control flow exercises every construct (nested loops with break,
early returns inside loops and branches, struct fields, table reads, conditional values)."""
import math
import subprocess

import numpy as np
import pytest

import cbuild
from derivations import flowlang as L
from derivations.emit import flow_c, flow_py

TABLE = [0.5, 1.5, 2.5, 3.5]
ENV = L.Env(blocks={}, tables={"TAB": TABLE}, scalars={"LIMIT": 10.0})

PROGRAM = '''
class Pair(Struct):
    lo: float
    hi: float


class Both(Struct):
    p: Pair
    n: int


def count_up(x: float, n: int) -> tuple[float, int]:
    """Add 1.5 until past x (at most 10 times), then cap the count at n."""
    acc = 0.0
    k = 0
    for i in range(10):
        if acc > x:
            break
        acc = acc + 1.5
        k = k + 1
    if k > n:
        return acc, n
    return acc, k


def pick(x: float) -> Pair:
    if x < 0.0:
        return Pair(-x, x)
    elif x < 1.0:
        p = Pair(x, 1.0)
        p.hi = p.hi + x
        return p
    q = Pair(x, x * x)
    if x > 2.0:
        q = Pair(q.hi, q.lo)  # a struct built from itself: every field is read before any is written
    return q


def nested(x: float) -> float:
    s = 0.0
    for i in range(5):
        for j in range(4):
            if float(j) > x:
                break
            s = s + float(i * j)
            if s > 7.0 and j == 2:
                q = pick(s)
                s = s + lookup(s) - q.lo  # calls inside a branch inside nested loops
        if s > LIMIT:
            return s
    return -s


def lookup(x: float) -> float:
    j = table_index(x, len(TAB))
    return TAB[j] if x == x else -1.0


def combine(x: float, n: int) -> Both:
    acc, k = count_up(x, n)
    q = pick(x - 2.0)
    b = Both(q, k)
    if acc > 6.0 and not (k < 2):
        b.n = b.n + 100
    return b


def entry(x: float, n: int) -> tuple[float, float, float, int, float, float]:
    b = combine(x, n)
    return nested(x), lookup(x), b.p.lo + b.p.hi, b.n, max(min(x, 3.0), -3.0), abs(x) / 2.0
'''

INPUTS = [(x, n) for x in (-3.0, -0.5, 0.0, 0.25, 0.99, 1.0, 2.0, 2.5, 3.0, 4.75, 7.0, 20.0, math.nan) for n in (0, 3, 50)]


@pytest.fixture(scope="module")
def program():
    return L.load_source(ENV, {"test": PROGRAM})


def _python_module(program, printer_cls, lang):
    pr = printer_cls(program)
    head = ["import math", "import numpy"]
    if lang == "np":
        ns = {}
        exec(compile("\n".join(head), "<np>", "exec"), ns)
        # the NumPy module's helpers come from the template: take them from the generated module itself
        from hugtot_gen import _vector
        ns["_on_lanes"] = _vector._on_lanes
        ns["_table_index"] = _vector._table_index
    else:
        ns = {}
        exec(compile("\n".join(head), "<py>", "exec"), ns)
        from hugtot_gen import _scalar
        ns["_table_index"] = _scalar._table_index
        ns["_fmin"], ns["_fmax"] = _scalar._fmin, _scalar._fmax
    ns.update({"TAB": numpy_table() if lang == "np" else tuple(TABLE), "LIMIT": 10.0})
    src = "\n\n".join("\n".join(pr.function(f)) for f in program.functions.values())
    exec(compile(src, f"<flow {lang}>", "exec"), ns)
    return ns


def numpy_table():
    return np.array(TABLE)


def test_scalar_python_runs_the_program(program):
    ns = _python_module(program, flow_py.ScalarPrinter, "py")
    # by hand: nested adds i j for j <= 2: 3 after i = 1, 9 at i = 2, j = 2, where the branch adds TAB[3] = 3.5
    # and takes pick(9).lo = 81 (the swap of (9, 81)): -68.5; then -59.5, -47.5, never past 10, returned as
    # 47.5; TAB[2]; count_up stops at 3.0 after 2 steps; pick(0.0) is (0, 1 + 0)
    assert ns["entry"](2.0, 3)[:4] == (47.5, 2.5, 1.0, 2)
    assert ns["pick"](3.0) == (9.0, 3.0)  # the struct built from itself
    assert ns["entry"](-1.0, 3)[0] == -0.0  # j = 0 > -1 breaks at once: s stays 0, returned as -s
    assert ns["count_up"](7.0, 50) == (7.5, 5)
    assert ns["pick"](0.5) == (0.5, 1.5)  # a field assigned after the constructor


def test_numpy_lanes_match_scalar(program):
    py = _python_module(program, flow_py.ScalarPrinter, "py")
    vec = _python_module(program, flow_py.NumPyPrinter, "np")
    xs = np.array([x for x, _ in INPUTS])
    ns = np.array([n for _, n in INPUTS])
    with np.errstate(all="ignore"):
        out = vec["entry"](np.ones(xs.size, dtype=bool), xs, ns)
    out = [np.broadcast_to(o, xs.shape) for o in out]
    for i, (x, n) in enumerate(INPUTS):
        want = py["entry"](x, n)
        got = tuple(o[i] for o in out)
        for w, g in zip(want, got):
            assert (w == g) or (math.isnan(w) and math.isnan(g)), (x, n, want, got)


def test_numpy_lanes_outside_the_mask_are_not_computed_into_results(program):
    vec = _python_module(program, flow_py.NumPyPrinter, "np")
    xs = np.array([1.0, 2.0, 3.0])
    with np.errstate(all="ignore"):
        full = vec["count_up"](np.ones(3, dtype=bool), xs, np.array([50, 50, 50]))
        part = vec["count_up"](np.array([True, False, True]), xs, np.array([50, 50, 50]))
    assert np.array_equal(np.broadcast_to(full[0], 3)[[0, 2]], np.broadcast_to(part[0], 3)[[0, 2]])


def _c_results(program, tmp_path):
    pr = flow_c.CPrinter(program)
    funcs = program.reachable(["entry"])
    lines = ["#include <math.h>", "#include <stdio.h>", "#define LIMIT 10.0",
             "static const double TAB[4] = {0.5, 1.5, 2.5, 3.5};", flow_c.PRELUDE]
    lines += ["\n".join(pr.struct(st)) for st in program.structs.values()]
    lines += [pr.prototype(f) + ";" for f in funcs]
    lines += ["\n".join(pr.function(f)) for f in funcs]
    lines += ["int main(void) {", "    double x, a, b, c, e, f; int n, d;",
              "    while (scanf(\"%lf %d\", &x, &n) == 2) {",
              "        entry(x, n, &a, &b, &c, &d, &e, &f);",
              "        printf(\"%.17g %.17g %.17g %d %.17g %.17g\\n\", a, b, c, d, e, f);", "    }",
              "    return 0;", "}"]
    src = tmp_path / "flow_test.c"
    src.write_text("\n".join(lines) + "\n")
    exe = tmp_path / "flow_test"
    # -Wno-unused-function: this program calls only some of the prelude's helpers (hugtot.c calls them all)
    subprocess.run([cbuild.gcc(), *cbuild.STRICT, "-Wno-unused-function", *cbuild.SANITIZE, str(src), "-o", str(exe), "-lm"],
                   check=True,
                   capture_output=True, text=True)
    text = "".join(f"{x!r} {n}\n".replace("nan", "nan") for x, n in INPUTS)
    out = subprocess.run([str(exe)], input=text, capture_output=True, text=True, check=True, timeout=60)
    assert out.stderr == ""
    return [[float(v) for v in ln.split()] for ln in out.stdout.strip().split("\n")]


def test_c_matches_scalar_under_sanitizers(program, tmp_path):
    py = _python_module(program, flow_py.ScalarPrinter, "py")
    rows = _c_results(program, tmp_path)
    for (x, n), row in zip(INPUTS, rows):
        want = py["entry"](x, n)
        for w, g in zip(want, row):
            assert (w == g) or (math.isnan(w) and math.isnan(g)), (x, n, want, row)


@pytest.mark.parametrize("source,message", [
    ("def f(x: float) -> float:\n    return y\n", "unknown name"),
    ("def f(x: float) -> float:\n    if x > 0.0:\n        y = 1.0\n    return y\n", "read before it is assigned"),
    ("def f(x: float) -> float:\n    if x > 0.0:\n        return 1.0\n", "not every path returns"),
    ("def f(x: float) -> float:\n    y = 1\n    y = True\n    return x\n", "cannot hold"),
    ("def f(x: float) -> float:\n    return TAB[1]\n", "table_index"),
    ("def f(x: float) -> float:\n    for i in range(x):\n        pass\n    return x\n", "constant integer"),
    ("def f(x: float) -> float:\n    while x > 0.0:\n        x = x - 1.0\n    return x\n", "not in the language"),
    ("def f(x: float) -> float:\n    y = x\n    return x\n", "never read"),
    ("def f(x: float) -> float:\n    return x ** 0.5\n", "powers are"),
    ("def f(x: float) -> float:\n    return math.gamma(x)\n", "math.gamma"),
    ("def f(x: float, n: int) -> float:\n    return x if n else 0.0\n", "condition"),
    ("def f(x) -> float:\n    return x\n", "needs a type"),
    # a table index must be table_index(x, len(TAB)) at every binding
    ("def f(x: float) -> float:\n    j = table_index(x, len(TAB))\n    j += 7\n    return TAB[j]\n", "table_index"),
    ("def f(x: float) -> float:\n    j = table_index(x, len(TAB))\n    if x > 1.0:\n        j: int = 9\n"
     "    return TAB[j]\n", "table_index"),
    ("def g(x: float) -> tuple[int, float]:\n    return 12, x\n\n\ndef f(x: float) -> float:\n"
     "    j = table_index(x, len(TAB))\n    if x > 1.0:\n        j, y = g(x)\n    return TAB[j] + y\n", "table_index"),
    ("class P(Struct):\n    lo: float\n    hi: float\n\n\ndef g(x: float) -> P:\n    return P(x, x)\n\n\n"
     "def f(x: float) -> float:\n    return g(x).lo\n", "assign the struct"),
    # names the printers make up or use
    ("def f(x: float) -> float:\n    numpy = x\n    return numpy\n", "not allowed"),
    ("def f(x: float) -> float:\n    exp = x\n    return exp\n", "not allowed"),
    ("def f(x: float) -> float:\n    unused_0 = x\n    return unused_0\n", "not allowed"),
    ("def f(math: float) -> float:\n    return math\n", "not allowed"),
    ("def f(x: float) -> float:\n    y = 0.0\n    for sqrt in range(3):\n        y = y + float(sqrt)\n"
     "    return y\n", "not allowed"),
    # a struct's fields print as one name each: k.lo is k_lo
    ("class P(Struct):\n    lo: float\n    hi: float\n\n\ndef f(x: float) -> float:\n    k = P(x, 1.0)\n"
     "    k_lo = 5.0\n    return k.lo + k_lo + k.hi\n", "both print as"),
])
def test_the_language_refuses(source, message):
    with pytest.raises(L.FlowError, match=message):
        L.load_source(ENV, {"bad": source})
