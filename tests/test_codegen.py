"""The emitted code is byte-stable, drift is caught, the C is strict C99 and agrees
with the NumPy module and with the symbolic expressions evaluated at 30 digits."""
import math
import os
import re
import random
import shutil
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp

import hugtot_gen
from hugtot_gen import _blocks_np, _blocks_py, _scalar

import cbuild
from conftest import ROOT
from derivations import control, emit, specs

GEN = ROOT / "generated"


def random_vehicle(rng: random.Random):
    """A vehicle and a move drawn log-uniformly over the planner's tested range."""
    lu = lambda lo, hi: lo * (hi / lo) ** rng.random()  # noqa: E731
    a, b, f_max, f_min = lu(1, 1e4), lu(0.1, 1e4), lu(0.01, 1e4), -lu(0.01, 1e4)
    c_up, c_down = f_max / lu(0.1, 3600), f_max / lu(0.1, 3600)
    D = lu(1e-3, 11000)
    z0 = rng.uniform(-100, 100)
    sign = rng.choice((1, -1))
    if abs(z0 + sign * D) > 11000:  # stay inside the tested depths
        sign = -sign
    return (a, b, f_max, f_min, c_up, c_down), z0, z0 + D * sign


@pytest.fixture(scope="module")
def printed_c():
    return [emit.print_block(b, "c") for b in specs.blocks().values() if "c" in b.targets]


def _fly(v, z0, z5, assist, steps=500):
    """The online controller over a move against its nominal plant (Euler, the engine at its rates, a current of
    5 % of f_max): its observer, brake and hold blocks with the arguments a flight gives them (assist: 0 buoyancy
    first, 1 the thruster assisting, whose brake counts the engine's reach outside the hold zone too)."""
    code, ctl = hugtot_gen.controller_init(v, (2.0, 0.1, 2.0, 0.01), z5, assist)
    assert code == 0
    a, b, f_max, f_min, c_up, c_down = v
    dt = max(0.05, 1.3 * hugtot_gen.plan(v, z0, z5)[1][hugtot_gen.FIELDS.index("t5")] / steps)
    z, w, fb = z0, 0.0, 0.0
    for k in range(steps):
        code, ctl, fb_cmd, ft_cmd = hugtot_gen.controller_step(ctl, k * dt, z, w, fb)
        if code:  # a step too long for Euler on a stiff vehicle: enough has been recorded
            break
        fb += min(max(fb_cmd - fb, -c_down * dt), c_up * dt)
        w += dt * (fb + ft_cmd + 0.05 * f_max - b * abs(w) * w) / a
        z += dt * w


@pytest.fixture(scope="module")
def recorded_calls():
    """Every block's arguments as the planner and sampler really call them, over seeded random moves."""
    calls = {name: [] for name in specs.blocks()}
    originals = {name: getattr(_blocks_py, name) for name in calls}

    def recorder(name):
        def wrapped(*args):
            calls[name].append(tuple(float(x) for x in args))
            return originals[name](*args)
        return wrapped

    rng = random.Random(7)
    try:
        for name in calls:
            setattr(_blocks_py, name, recorder(name))
        moves = [((50.5, 10.0, 3.43, -10.0, 0.1715, 0.1715), 0.0, 40.0)] + [random_vehicle(rng) for _ in range(40)]
        for v, z0, z5 in moves:
            code, traj = hugtot_gen.plan(v, z0, z5)
            assert code == 0, (v, z0, z5)
            t5 = traj[hugtot_gen.FIELDS.index("t5")]
            for t in np.linspace(0, t5, 9)[1:]:
                code, st = hugtot_gen.sample(v, traj, float(t))
                assert code == 0
                start = (st[0], st[1], st[3])
                code_f, traj_f = hugtot_gen.plan_from(v, start, z5)  # replanning from the plan
                if code_f == 0:
                    hugtot_gen.sample_from(v, start, traj_f, 0.25 * traj_f[hugtot_gen.FIELDS.index("t1")] + 0.01)
            code_p, traj_p = hugtot_gen.plan_paper(v, z0, z5)[:2]
            if code_p == 0:
                for t in np.linspace(0, traj_p[hugtot_gen.FIELDS.index("t5")], 23):
                    _scalar.paper_sample(*v, z0, z5, float(t))
            hugtot_gen.smc(v, (2.0, 0.1, 2.0, 0.01), (z0, 0.05, 0.001), z0 + 0.01, 0.1)
        for v, z0, z5 in moves[:4]:
            for assist in (0, 1):
                _fly(v, z0, z5, assist)
    finally:
        for name, f in originals.items():
            setattr(_blocks_py, name, f)
    sample = random.Random(11)
    return {k: (v if len(v) <= 60 else sample.sample(v, 60)) for k, v in calls.items()}


# --------------------------------------------------------------------------- drift and bytes
def test_generated_matches_derivations():
    diffs = emit.drift()
    assert diffs == [], "generated/ is stale: run `make derive`\n" + "".join(diffs)[:4000]


def test_drift_check_catches_a_hand_edit(tmp_path):
    copy = tmp_path / "generated"
    shutil.copytree(GEN, copy, ignore=shutil.ignore_patterns("__pycache__"))
    target = copy / "c" / "hugtot.c"
    target.write_text(target.read_text().replace("#define MAX_ITER 200", "#define MAX_ITER 201"))
    diffs = emit.drift(copy)
    assert len(diffs) == 1 and "hugtot.c" in diffs[0] and "+#define MAX_ITER 200" in diffs[0]
    out = subprocess.run([sys.executable, "-m", "derivations", "derive", "--check", "--out", str(copy)], cwd=ROOT,
                         capture_output=True, text=True, env={**os.environ, "PYTHONHASHSEED": "0"}, timeout=600)
    assert out.returncode == 1
    assert "make derive" in out.stderr and "MAX_ITER 201" in out.stdout


def test_regeneration_is_byte_stable_across_hash_seeds(tmp_path):
    """Two regenerations under different PYTHONHASHSEED give the committed bytes."""
    for seed in ("1", "12345"):
        out = tmp_path / seed
        subprocess.run([sys.executable, "-m", "derivations", "derive", "--out", str(out)], cwd=ROOT, check=True,
                       capture_output=True, env={**os.environ, "PYTHONHASHSEED": seed}, timeout=600)
        assert emit.compare_trees(out, GEN) == []


def test_every_generated_file_has_the_one_preamble():
    for template, rel, lang in emit.TARGETS:
        text = (GEN / rel).read_text()
        assert text.startswith(emit.preamble(template, "/*" if lang == "c" else "#")), rel
        assert "Do not edit by hand" in text
        head = "".join(text.splitlines(True)[:4])
        for word in ("2025", "2026", "sympy 1.", "SymPy 1.", "version"):  # no dates, no tool versions
            assert word not in head, rel


# --------------------------------------------------------------------------- the C
def test_c_compiles_strict_and_needs_only_libm(tmp_path):
    obj = tmp_path / "hugtot.o"
    subprocess.run([cbuild.gcc(), *cbuild.STRICT, "-c", str(cbuild.C_DIR / "hugtot.c"), "-o", str(obj)], check=True)
    nm = subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True).stdout.split("\n")
    undefined = {ln.split()[-1] for ln in nm if ln.strip().startswith("U ")}
    libm = {"sqrt", "cbrt", "exp", "expm1", "log", "log1p", "tanh", "tan", "cos", "atan", "fabs", "fmin", "fmax",
            "pow", "sin", "sinh", "cosh", "nextafter"}
    assert undefined <= libm, undefined - libm
    writable = [ln for ln in nm if len(ln.split()) == 3 and ln.split()[1] in "BbDdCc"]
    assert writable == [], f"global state: {writable}"
    src = (cbuild.C_DIR / "hugtot.c").read_text()
    for word in ("malloc", "calloc", "free(", "M_PI"):
        assert word not in src, word
    # integer powers are products (SymPy prints pow(x, 2) otherwise)
    assert not re.search(r"pow\([^;]*?, -?[0-9]+(\.0)?\)", src)


def _driver_inputs(printed, calls):
    lines, keys = [], []
    for idx, b in enumerate(printed):
        for args in calls[b.name]:
            lines.append(f"{idx} " + " ".join(repr(x) for x in args))
            keys.append((b.name, args))
    return "\n".join(lines) + "\n", keys


def _run_driver(exe, text):
    out = subprocess.run([str(exe)], input=text, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    return [[float(v) for v in ln.split()] for ln in out.stdout.strip().split("\n")]


def _close(x, ref, scale):
    return abs(x - ref) <= 1e-12 * abs(ref) + 1e-14 * scale


@pytest.fixture(scope="module")
def c_results(recorded_calls, printed_c, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("driver")
    src = cbuild.block_driver_source(printed_c)
    text, keys = _driver_inputs(printed_c, recorded_calls)
    plain = _run_driver(cbuild.compile_driver(src, tmp, sanitize=False), text)
    san = _run_driver(cbuild.compile_driver(src, tmp, sanitize=True), text)
    return keys, plain, san


def test_c_blocks_under_sanitizers_match_plain_build(c_results):
    keys, plain, san = c_results
    assert len(plain) == len(keys) > 500
    assert plain == san


#: the force inputs of the controller's blocks (derivations/control.py), N
CONTROL_FORCES = ("f_b", "dhat", "fb_prev", "ft_prev", "dhat_prev")


def _fit_solve_rounding(x: dict) -> list[float]:
    """The size each output of fit_solve rounds to at one call: its terms' magnitudes, times the conditioning
    of the 2 x 2 system (the determinant cancels when the force and drag regressors move together, as in a
    quasi-steady cruise: the solve is then ill conditioned, whatever formula is printed)."""
    A11, A22, A12 = x["S11"] + x["r_p"], x["S22"] + x["r_q"], x["S12"]
    det = A11 * A22 - A12**2
    kappa = A11 * A22 / abs(det)
    # the right-hand side with the ridge's anchor, and the size its own sum rounds to
    y1, y2 = x["S1y"] + x["r_p"] * x["p_0"], x["S2y"] + x["r_q"] * x["q_0"]
    Y1, Y2 = abs(x["S1y"]) + abs(x["r_p"] * x["p_0"]), abs(x["S2y"]) + abs(x["r_q"] * x["q_0"])
    p = (A22 * y1 - A12 * y2) / det
    q = (A11 * y2 - A12 * y1) / det
    # the numerator rounds to its terms, the determinant to kappa of itself: p's error is the sum
    size_p = (abs(A22) * Y1 + abs(A12) * Y2) / abs(det) + kappa * abs(p)
    size_q = (abs(A11) * Y2 + abs(A12) * Y1) / abs(det) + kappa * abs(q)
    size_c = abs(x["my"]) + abs(x["m1"]) * (abs(p) + size_p) + abs(x["m2"]) * (abs(q) + size_q)
    size_r = (x["Syy"] + 2 * abs(p * x["S1y"]) + 2 * abs(q * x["S2y"]) + p**2 * x["S11"] + 2 * abs(p * q * x["S12"])
              + q**2 * x["S22"]) + 2 * (abs(x["S1y"]) + abs(p * x["S11"]) + abs(q * x["S12"])) * size_p \
        + 2 * (abs(x["S2y"]) + abs(q * x["S22"]) + abs(p * x["S12"])) * size_q
    return [size_p, size_q, size_c, size_r, kappa * A22 / abs(det), kappa * abs(A12) / abs(det)]


def _mp_modules():
    return [{"log1p": lambda v: mpmath.log(1 + v), "expm1": lambda v: mpmath.expm1(v),
             "sat": lambda v: max(mpmath.mpf(-1), min(mpmath.mpf(1), v)), "cbrt": mpmath.cbrt,
             "Cbrt": mpmath.cbrt}, "mpmath"]


def test_blocks_agree_c_numpy_python_and_30_digit_symbolic(c_results, recorded_calls):
    keys, plain, _ = c_results
    blocks = specs.blocks()
    lam = {name: sp.lambdify(b.inputs, [e for _, e in b.outputs], modules=_mp_modules()) for name, b in blocks.items()}
    worst = {}
    by_block = {}
    for (name, args), c_out in zip(keys, plain):
        by_block.setdefault(name, []).append((args, c_out))
    for name, rows in by_block.items():
        py_all = [np.atleast_1d(getattr(_blocks_py, name)(*args)).astype(float) for args, _ in rows]
        scale = np.max(np.abs(np.array(py_all)), axis=0)
        names = [str(s_) for s_ in blocks[name].inputs]
        for k, (out, _) in enumerate(blocks[name].outputs):
            if out == "R" and "D" in names:  # a residual rounds to the size of its terms, the move D
                scale[k] = max(scale[k], max(abs(args[names.index("D")]) for args, _ in rows))
            # the controller's forces are sums of the forces handed in (the engine's cancels the estimate at
            # rest): they round to the size of those terms
            for force in (n_ for n_ in names if n_ in CONTROL_FORCES):
                scale[k] = max(scale[k], max(abs(args[names.index(force)]) for args, _ in rows))
        for (args, c_out), py in zip(rows, py_all):
            npv = np.atleast_1d(getattr(_blocks_np, name)(*[np.float64(a) for a in args])).astype(float)
            with mpmath.workdps(30):
                sym = [float(v) for v in lam[name](*[mpmath.mpf(a) for a in args])]
            row_scale = scale
            if name == "fit_solve":  # the model fit's solve rounds to its terms times its conditioning
                row_scale = np.maximum(scale, _fit_solve_rounding(dict(zip(names, args))))
            for k in range(len(py)):
                # C, NumPy and Python print the same formula: they agree to its own rounding, ill conditioned or not
                if c_out is not None:
                    assert _close(c_out[k], py[k], scale[k]), (name, k, args, c_out[k], py[k])
                assert _close(npv[k], py[k], scale[k]), (name, k, args, npv[k], py[k])
                assert _close(py[k], sym[k], row_scale[k]), (name, k, args, py[k], sym[k])
                worst[name] = max(worst.get(name, 0.0), abs(py[k] - sym[k]) / max(abs(sym[k]), 1e-300))
    assert set(by_block) == set(blocks)  # every block was exercised


def test_brake_speed_keeps_its_digits_near_a_stop():
    """The speed squared under a brake a short step on, where the brake's F/b is up to 1e8 times the speed squared
    w0^2 (the controller's foresight steps toward a stop): printed as w0^2 e^(-k) + (F/b) expm1(-k), it keeps its
    digits relative to u itself, against the stop's solution u = (w0^2 + F/b) e^(-k) - F/b at 30 digits (that
    form in doubles rounds to eps F/b: 1.4e-8 of u here)."""
    rng = random.Random(5)
    u_of = sp.lambdify(specs.blocks()["brake_speed"].inputs, control.speed_squared(), modules=_mp_modules())
    worst = 0.0
    for _ in range(200):
        a_, b_ = 10 ** rng.uniform(0, 4), 10 ** rng.uniform(-1, 4)
        F = rng.choice((1, -1)) * 10 ** rng.uniform(-2, 4)  # a brake, or a push the engine still gives
        w0_ = math.sqrt(abs(F) / b_) * 10 ** rng.uniform(-4, -2)
        x = a_ * w0_**2 / abs(F) * rng.uniform(0.01, 0.2)  # short of where the brake stops it
        args = (a_, b_, w0_, F, x)
        with mpmath.workdps(30):
            ref = float(u_of(*[mpmath.mpf(v) for v in args]))
        assert ref > 0.0
        for got in (_blocks_py.brake_speed(*args), float(_blocks_np.brake_speed(*[np.float64(v) for v in args]))):
            worst = max(worst, abs(got - ref) / ref)
    assert worst < 1e-13, worst


# --------------------------------------------------------------------------- public C API
@pytest.fixture(scope="module")
def clib(tmp_path_factory):
    return cbuild.load(cbuild.compile_shared(tmp_path_factory.mktemp("lib")))


def test_c_plan_and_sample_agree_with_numpy(clib):
    rng = random.Random(3)
    fields = [f for f in hugtot_gen.FIELDS if f not in ("regime", "direction")]
    for _ in range(150):
        v, z0, z5 = random_vehicle(rng)
        cv = cbuild.Vehicle(*v)
        ct = cbuild.Trajectory()
        assert clib.hugtot_plan(ctypes_ref(cv), z0, z5, ctypes_ref(ct)) == 0
        code, values = hugtot_gen.plan(v, z0, z5)
        assert code == 0
        ref = dict(zip(hugtot_gen.FIELDS, values))
        assert ct.regime == ref["regime"] and ct.direction == ref["direction"]
        for f in fields:
            assert _close(getattr(ct, f), ref[f], abs(ref["t5"]) + abs(ref["z5"]) + 1.0), f
        st = cbuild.State()
        for t in np.linspace(-1.0, ref["t5"] * 1.01, 13):
            assert clib.hugtot_sample(ctypes_ref(cv), ctypes_ref(ct), float(t), ctypes_ref(st)) == 0
            code, want = hugtot_gen.sample(v, values, float(t))
            got = (st.z, st.w, st.w_dot, st.f_buoyancy, st.f_thrust)
            for g, w_ in zip(got, want):
                assert _close(g, w_, abs(ref["z5"]) + abs(ref["z0"]) + 1.0 + abs(v[2]) + abs(v[3])), (t, got, want)


def test_c_errors_have_messages(clib):
    cv = cbuild.Vehicle(-1.0, 10.0, 3.43, -10.0, 0.1715, 0.1715)
    ct = cbuild.Trajectory()
    code = clib.hugtot_plan(ctypes_ref(cv), 0.0, 40.0, ctypes_ref(ct))
    assert code < 0
    assert b"a (mass plus added mass)" in clib.hugtot_strerror(code)
    assert clib.hugtot_plan(None, 0.0, 1.0, ctypes_ref(ct)) < 0
    assert clib.hugtot_strerror(0) == b"ok"


def ctypes_ref(obj):
    import ctypes

    return ctypes.byref(obj)
