"""Issue 7 (sizing part): the smallest engine or thruster for a deadline, and the design sweep."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import hugtot
from hugtot import PAPER_VEHICLE, ParameterError, cli, sizing


@pytest.mark.parametrize("vary,deadline", [("f_max", 80.0), ("c", 80.0), ("f_min", 87.0)])
def test_size_finds_the_smallest_sufficient_value(vary, deadline):
    r = sizing.size(PAPER_VEHICLE, 0.0, 40.0, deadline, vary)
    assert r.value is not None and r.arrival <= deadline
    assert math.isclose(r.arrival, deadline, rel_tol=1e-6)
    smaller = sizing._with(PAPER_VEHICLE, vary, r.value * (1 - 1e-6))
    assert hugtot.plan(smaller, 0.0, 40.0).t5 > deadline


def test_size_says_when_none_can():
    r = sizing.size(PAPER_VEHICLE, 0.0, 40.0, 60.0, "f_min")  # the thruster alone cannot make up the time
    assert r.value is None and r.best_arrival > 60.0


def test_size_bad_input():
    with pytest.raises(ParameterError):
        sizing.size(PAPER_VEHICLE, 0.0, 40.0, 80.0, "b")
    with pytest.raises(ParameterError):
        sizing.size(PAPER_VEHICLE, 0.0, 40.0, -1.0, "f_max")


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.sampled_from(["f_max", "c", "f_min"]), st.floats(1.01, 3.0), st.floats(math.log(0.05), math.log(2000)),
       st.floats(0.3, 3.0))
def test_relaxing_a_limit_never_slows_the_plan(vary, factor, logD, scale):
    """The premise of the bisection: t5 does not increase when f_max, the rates or |f_min| grow."""
    v = sizing._with(PAPER_VEHICLE, vary, sizing._current(PAPER_VEHICLE, vary) * scale)
    D = math.exp(logD)
    base = hugtot.plan(v, 0.0, D).t5
    more = hugtot.plan(sizing._with(v, vary, sizing._current(v, vary) * factor), 0.0, D).t5
    assert more <= base * (1 + 1e-12)


def test_plan_many_with_vehicle_arrays():
    F = np.array([[1.0, 3.43], [5.0, 8.0]])
    T = np.array([[20.0, 20.0], [10.0, 40.0]])
    out = hugtot.plan_many(PAPER_VEHICLE, 0.0, 40.0, f_max=F, c_up=F / T, c_down=F / T)
    for i in range(2):
        for j in range(2):
            v = PAPER_VEHICLE.replace(f_max=F[i, j], c_up=F[i, j] / T[i, j], c_down=F[i, j] / T[i, j])
            assert out["t5"][i, j] == hugtot.plan(v, 0.0, 40.0, backend="c").t5
    numpy = hugtot.plan_many(PAPER_VEHICLE, 0.0, 40.0, backend="numpy", f_max=F, c_up=F / T, c_down=F / T)
    np.testing.assert_allclose(numpy["t5"], out["t5"], rtol=1e-14)
    with pytest.raises(ParameterError, match="f_max"):
        hugtot.plan_many(PAPER_VEHICLE, 0.0, 40.0, f_max=-F)
    with pytest.raises(ParameterError):
        hugtot.plan_many(PAPER_VEHICLE, 0.0, 40.0, mass=F)


def test_cli_size(capsys):
    assert cli.main(["size", "--to", "40", "--deadline", "80", "--vary", "f_max"]) == 0
    out = capsys.readouterr().out
    assert "smallest f_max" in out and " N " in out
    assert cli.main(["size", "--to", "40", "--deadline", "60", "--vary", "f_min"]) == 1
    assert "no f_min reaches" in capsys.readouterr().out
    assert cli.main(["size", "--to", "40", "--deadline", "-3", "--vary", "c"]) == 2
    assert "deadline" in capsys.readouterr().err


def test_cli_sweep(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "sweep.png"
    assert cli.main(["sweep", "--to", "40", "--f-max", "1:8", "--ramp-time", "5:60", "--n", "12", "--out", str(out),
                     "--deadline", "80"]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert cli.main(["sweep", "--to", "40", "--f-max", "8:1", "--ramp-time", "5:60", "--out", str(out)]) == 2
