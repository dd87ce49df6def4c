"""Sizing: the smallest engine or thruster for a deadline, searched inside the tested range, and the design sweep."""
import json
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
    assert r.status == "none" and r.value is None and r.best_arrival > 60.0


@pytest.mark.parametrize("vary", ["f_max", "c", "f_min"])
def test_size_searches_only_the_tested_range(vary):
    """A deadline every tested value meets is not answered with the bottom of the search."""
    lo, hi = sizing.search_range(PAPER_VEHICLE, vary)
    for value in (lo, hi):  # both ends plan: they are inside the tested range, ramp times included
        v = sizing._with(PAPER_VEHICLE, vary, value)
        assert 0.1 <= v.ramp_up_time <= 3600 and 0.1 <= v.ramp_down_time <= 3600
        assert 0.01 <= v.f_max <= 1e4 and 0.01 <= -v.f_min <= 1e4
    r = sizing.size(PAPER_VEHICLE, 0.0, 40.0, 1e308, vary)
    assert r.status == "below_range" and r.value is None and r.searched == (lo, hi)
    assert r.slowest_arrival == hugtot.plan(sizing._with(PAPER_VEHICLE, vary, lo), 0.0, 40.0).t5
    found = sizing.size(PAPER_VEHICLE, 0.0, 40.0, 0.5 * (r.best_arrival + r.slowest_arrival), vary)
    assert found.status == "found" and lo <= found.value <= hi


def test_search_range_of_f_max_follows_the_ramp_times():
    v = PAPER_VEHICLE.replace(c_up=0.5, c_down=0.2)
    lo, hi = sizing.search_range(v, "f_max")
    assert math.isclose(lo, 0.1 * 0.5, rel_tol=1e-9) and math.isclose(hi, 3600 * 0.2, rel_tol=1e-9)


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
    assert "smallest f_max" in out and " N " in out and "tested range" in out
    assert cli.main(["size", "--to", "40", "--deadline", "60", "--vary", "f_min"]) == 1
    assert "no f_min in the tested range" in capsys.readouterr().out
    assert cli.main(["size", "--to", "40", "--deadline", "1e308", "--vary", "f_max"]) == 1
    out = capsys.readouterr().out
    assert "every f_max in the tested range" in out and "below the tested range" in out
    assert cli.main(["size", "--to", "40", "--deadline", "-3", "--vary", "c"]) == 2
    assert "deadline" in capsys.readouterr().err


def test_cli_size_json(capsys):
    assert cli.main(["size", "--to", "40", "--deadline", "80", "--vary", "c", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["status"] == "found" and d["unit"] == "N/s" and d["arrival"] <= 80.0
    assert d["value"] == sizing.size(PAPER_VEHICLE, 0.0, 40.0, 80.0, "c").value
    assert cli.main(["size", "--to", "40", "--deadline", "1e308", "--vary", "f_min", "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["status"] == "below_range" and d["value"] is None and d["searched"][0] >= 0.01


def test_cli_sweep(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    png, data = tmp_path / "sweep.png", tmp_path / "sweep.csv"
    assert cli.main(["sweep", "--to", "40", "--f-max", "1:8", "--ramp-time", "5:60", "--n", "12", "--plot", str(png),
                     "--out", str(data), "--deadline", "80"]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    rows = np.loadtxt(data, delimiter=",", skiprows=1)
    assert data.read_text().split("\n")[0] == "f_max_N,ramp_time_s,c_N_per_s,t5_s" and rows.shape == (144, 4)
    v = PAPER_VEHICLE.replace(f_max=rows[5, 0], c_up=rows[5, 2], c_down=rows[5, 2])
    assert rows[5, 3] == hugtot.plan(v, 0.0, 40.0, backend="c").t5
    assert "deadline 80 s met at" in capsys.readouterr().out
    assert cli.main(["sweep", "--to", "40", "--f-max", "8:1", "--ramp-time", "5:60", "--plot", str(png)]) == 2
    assert cli.main(["sweep", "--to", "40", "--f-max", "1:8", "--ramp-time", "5:60", "--out", str(png)]) == 2
    assert "--plot" in capsys.readouterr().err


@pytest.mark.parametrize("args,name", [(["--f-max", "1e-3:8"], "f_max"), (["--ramp-time", "0.01:60"], "ramp_time"),
                                       (["--n", "1"], "--n"), (["--n", "0"], "--n"), (["--n", "5000"], "--n")])
def test_cli_sweep_refuses_grids_outside_the_tested_range(capsys, args, name):
    base = {"--f-max": "1:8", "--ramp-time": "5:60"}
    base.update(dict(zip(args[::2], args[1::2])))
    assert cli.main(["sweep", "--to", "40", *sum(([k, v] for k, v in base.items()), [])]) == 2
    err = capsys.readouterr().err.strip().split("\n")
    assert len(err) == 1 and name in err[0]
