"""The Airy kernels against mpmath at 40 digits: the measured error bound of every range.

The derivation proves the truncation bounds (2^-56 relative); these tests measure what
double precision really delivers, series range, anchor range and asymptotic range, in
both generated Python modules. The bound asserted is what the README states.
"""
import mpmath
import numpy as np
import pytest

from hugtot_gen import _scalar, _vector

#: measured: worst relative error of the kernels over the grids below (README, audit)
BOUND = 2e-14
#: the gaps sqrt(x) - f'/f and sqrt(x) + Ai'/Ai are differences in the series range (up to 1.6 digits lost
#: at x = 11); they only enter accelerations
GAP_BOUND = 1.5e-13
GAPS = ("rgap", "agap/ai")

GRID = sorted(set(np.concatenate([np.linspace(0.0, 12.0, 241), np.geomspace(1e-6, 1e6, 300),
                                   [10.999, 11.0, 11.000001, 0.25, 0.2500001, 0.7499999]]).tolist()))


def exact(x):
    with mpmath.workdps(40):
        X = mpmath.mpf(x)
        c1, c2 = mpmath.airyai(0), -mpmath.airyai(0, 1)
        ai, aip, bi, bip = mpmath.airyai(X), mpmath.airyai(X, 1), mpmath.airybi(X), mpmath.airybi(X, 1)
        s3 = mpmath.sqrt(3)
        f, fp = (bi / s3 + ai) / (2 * c1), (bip / s3 + aip) / (2 * c1)
        g, gp = (bi / s3 - ai) / (2 * c2), (bip / s3 - aip) / (2 * c2)
        return {"lnf": mpmath.log(f), "rho": fp / f, "g/f": g / f, "gp/f": gp / f, "rgap": mpmath.sqrt(X) - fp / f,
                "lnai": mpmath.log(ai), "aip/ai": aip / ai, "agap/ai": (mpmath.sqrt(X) * ai + aip) / ai,
                "lnbi": mpmath.log(bi), "bip/bi": bip / bi, "f-1": f - 1, "gp-1": gp - 1}


def rel(a, b):
    b = float(b)
    return abs(a - b) / max(abs(b), 1e-300)


@pytest.fixture(scope="module")
def reference():
    return {x: exact(x) for x in GRID}


def _check(values, ref, worst):
    for key, got in values.items():
        err = rel(got, ref[key])
        worst[key] = max(worst.get(key, 0.0), err)


@pytest.mark.parametrize("module", ["scalar", "vector"])
def test_kernels_match_mpmath(module, reference):
    worst = {}
    if module == "vector":  # the whole grid at once: every lane takes its own branch of each kernel
        xs, lanes = np.array(GRID), np.ones(len(GRID), dtype=bool)
        with np.errstate(all="ignore"):
            vec = [np.array(np.broadcast_arrays(*fn(lanes, xs))).T
                   for fn in (_vector.airy_fg, _vector.airy_ai, _vector.airy_bi)]
    for i, x in enumerate(GRID):
        if module == "scalar":
            L, fm1, fp, g, gpm1, rgap, W = _scalar.airy_fg(x)
            La, ai, aip, agap = _scalar.airy_ai(x)
            Lb, bi, bip, _ = _scalar.airy_bi(x)
        else:
            L, fm1, fp, g, gpm1, rgap, W = (float(v) for v in vec[0][i])
            La, ai, aip, agap = (float(v) for v in vec[1][i])
            Lb, bi, bip, _ = (float(v) for v in vec[2][i])
        ref = reference[x]
        assert W == (1.0 if L == 0.0 else W) and abs(W - np.exp(-2.0 * L)) <= 4e-16 * np.exp(-2.0 * L)  # Wronskian scale
        f = 1.0 + fm1
        vals = {"rho": fp / f, "gp/f": (1.0 + gpm1) / f, "aip/ai": aip / ai, "bip/bi": bip / bi}
        if x > 0:  # at 0 the reference g and the gaps are exact zeros
            vals["g/f"] = g / f
            vals["rgap"] = rgap
            vals["agap/ai"] = agap / ai
        # logarithms: compare the absolute error relative to max(1, |ln|) (they carry the depth)
        for key, got in (("lnf", L + np.log1p(fm1)), ("lnai", -La + np.log(ai)), ("lnbi", Lb + np.log(bi))):
            worst[key] = max(worst.get(key, 0.0), abs(got - float(ref[key])) / max(1.0, abs(float(ref[key]))))
        if L == 0.0 and x > 0:
            vals["f-1"] = fm1
            vals["gp-1"] = gpm1
        _check(vals, ref, worst)
    bad = {k: v for k, v in worst.items() if not v <= (GAP_BOUND if k in GAPS else BOUND)}
    assert not bad, f"kernel errors above the measured bounds: {bad}"


def test_no_overflow_for_hour_long_ramps():
    """Airy argument 1e9 (far beyond the tested ramps): finite values, exponent carried in L."""
    L, fm1, fp, g, gpm1, rgap, W = _scalar.airy_fg(1e9)
    assert np.isfinite([L, fm1, fp, g, gpm1, rgap, W]).all() and L > 1e13 and rgap > 0 and W == 0.0
    La, ai, aip, agap = _scalar.airy_ai(1e9)
    assert np.isfinite([La, ai, aip, agap]).all()
