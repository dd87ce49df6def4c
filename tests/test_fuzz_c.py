"""The generated C on edge inputs under AddressSanitizer and UndefinedBehaviorSanitizer.

Every public function of hugtot.h is called on thousands of seeded cases mixing edge values (NaN, +-inf,
+-0, denormals, +-1e308, the ends of the tested range and just beyond, zero and negative limits) with
ordinary ones, and on garbage trajectories. Whatever comes back is sampled. The driver (tests/c/fuzz.c)
reports a violation for any success with a non-finite or unchecked result, any success at a non-finite
time, any error that leaves a plan that looks valid, and any number from the SMC for invalid input; the
sanitizers abort on any out-of-bounds read or undefined behaviour."""
import math
import random
import subprocess

import pytest

import cbuild
import hugtot_gen
from conftest import ROOT

R = hugtot_gen.RANGES
EDGES = [math.nan, math.inf, -math.inf, 0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, 1e308, -1e308,
         1.0, -1.0, 1e-9, 0.5e-9, 11000.0, 11000.000000000002, -11000.0, 1e4, 1.0001e4, 0.01, 0.0099, 0.1, 3600.0]


def _ordinary(rng, i):
    """A value of field i of a case from its ordinary range."""
    lu = lambda lo, hi: lo * (hi / lo) ** rng.random()  # noqa: E731
    fm = lu(*R["F_MAX"][:2])
    return [lu(*R["A"][:2]), lu(*R["B"][:2]), fm, -lu(0.01, 1e4), fm / lu(0.1, 3600), fm / lu(0.1, 3600),
            rng.uniform(-100, 100), rng.uniform(-200, 200), rng.uniform(-1, 1), rng.uniform(-5, 5),
            rng.uniform(-10, 200), 2.0, 0.1, 2.0, 0.01][i]


def cases(n, seed):
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        p_edge = rng.choice((0.0, 0.05, 0.3, 1.0))
        vals = [rng.choice(EDGES) if rng.random() < p_edge else _ordinary(rng, i) for i in range(15)]
        regime, direction = rng.randint(-3, 4), rng.randint(-2, 2)
        garbage = [rng.choice(EDGES) if rng.random() < 0.5 else rng.uniform(-100, 100) for _ in range(13)]
        out.append(" ".join(float(x).hex() for x in vals) + f" {regime} {direction} "
                   + " ".join(float(x).hex() for x in garbage))
    return out


@pytest.fixture(scope="module")
def fuzz_exe(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fuzz")
    exe = tmp / "fuzz"
    subprocess.run([cbuild.gcc(), "-std=c99", *cbuild.SANITIZE, "-I", str(cbuild.C_DIR), str(ROOT / "tests" / "c" / "fuzz.c"),
                    str(cbuild.C_DIR / "hugtot.c"), "-o", str(exe), "-lm"], check=True, capture_output=True, text=True)
    return exe


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_no_input_crashes_the_c_or_breaks_a_promise(fuzz_exe, seed):
    lines = cases(4000, seed)
    out = subprocess.run([str(fuzz_exe)], input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=600)
    assert "runtime error" not in out.stderr and "AddressSanitizer" not in out.stderr, out.stderr[-3000:]
    assert out.returncode == 0, (out.stdout[-3000:], out.stderr[-3000:])
    rows = [ln.split() for ln in out.stdout.splitlines() if ln and ln[0].isdigit()]
    assert len(rows) == len(lines) and out.stdout.rstrip().endswith("violations 0")
    codes = {int(r[1]) for r in rows}
    assert 0 in codes and len(codes) > 5  # both successes and many kinds of refusal were exercised


def test_python_targets_give_the_c_codes_on_edge_inputs(fuzz_exe):
    """The same edge cases through hugtot_gen (scalar and NumPy lanes): no exception, and the codes of the C."""
    import numpy as np

    lines = cases(1500, 4)
    out = subprocess.run([str(fuzz_exe)], input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=600)
    c_codes = [tuple(int(x) for x in ln.split()[1:]) for ln in out.stdout.splitlines() if ln and ln[0].isdigit()]
    vals = [[float.fromhex(x) for x in ln.split()[:15]] for ln in lines]
    for row, (c_plan, c_smc, c_from, c_paper, c_sample_paper) in zip(vals, c_codes):
        v, z0, z5, w, fb, t = tuple(row[:6]), row[6], row[7], row[8], row[9], row[10]
        code, traj = hugtot_gen.plan(v, z0, z5)
        assert code == c_plan, row
        if code == 0:
            assert all(math.isfinite(x) for x in traj)
        assert hugtot_gen.plan_from(v, (z0, w, fb), z5)[0] == c_from, row
        assert hugtot_gen.plan_paper(v, z0, z5)[0] == c_paper, row
        assert hugtot_gen.sample_paper_many(v, z0, z5, np.array([t]))[0][0] == c_sample_paper, row
        assert hugtot_gen.smc(v, tuple(row[11:15]), (z5, w, fb), z0, w)[0] == c_smc, row
    V = np.array([r[:6] for r in vals]).T
    codes, _ = hugtot_gen.plan_many(tuple(V), np.array([r[6] for r in vals]), np.array([r[7] for r in vals]))
    assert list(codes) == [hugtot_gen.plan(tuple(r[:6]), r[6], r[7])[0] for r in vals]
