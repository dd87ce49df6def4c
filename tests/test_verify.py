"""The closed form is the limit of the numerical minimum-time solutions, and nothing is faster."""
import numpy as np
import pytest

import hugtot
from hugtot import PAPER_VEHICLE, ParameterError, cli

pytest.importorskip("casadi")
from hugtot import verify  # noqa: E402

NODES = (50, 100, 200, 400)
CASES = {"hold": (0.0, 40.0), "peak": (0.0, 3.0), "ascent": (40.0, 10.0)}


def summary(r):
    return (f"N={r.nodes}: T={r.t_numeric:.9f} s, t3={r.t3_numeric:.6f}, t4={r.t4_numeric:.6f}; "
            f"z(end)={r.z[-1]:.6f}, max |f_b|={np.abs(r.f_buoyancy).max():.6f}")


@pytest.fixture(scope="module", params=list(CASES))
def runs(request):
    z0, z5 = CASES[request.param]
    return request.param, hugtot.plan(PAPER_VEHICLE, z0, z5), [verify.solve(PAPER_VEHICLE, z0, z5, n) for n in NODES]


def test_numerical_optimum_converges_to_the_closed_form(runs):
    name, ref, rs = runs
    assert all(r.status == "solved" for r in rs), [r.status for r in rs]
    diffs = [abs(r.difference) for r in rs]
    assert diffs[-1] < diffs[0] / 10, diffs  # shrinks with N
    assert diffs[-1] < 1e-3, diffs  # below 1e-3 s at N = 400
    if name == "hold":
        assert diffs[-1] < 3e-4  # the paper case: T* = 87.71065 s against 87.71051 s


def test_nothing_is_faster_than_the_closed_form(runs):
    """A feasible numerical solution faster than the closed form beyond its discretisation error would
    mean the paper's policy is not optimal: fail with both trajectories."""
    name, ref, rs = runs
    for r in rs:
        slack = 10 * abs(rs[-1].difference) + 1e-9
        assert r.t_numeric >= ref.t5 - slack, (
            f"{name}: numerical solution faster than the closed form\n  numeric: {summary(r)}\n"
            f"  closed form: t3={ref.t3:.6f}, t4={ref.t4:.6f}, t5={ref.t5:.9f}, peak={ref.peak_force:.6f} N")


def test_switching_structure_matches(runs):
    name, ref, rs = runs
    r = rs[-1]
    h = r.t4_numeric / r.nodes
    assert abs(r.t4_numeric - ref.t4) < 2e-3  # the thruster starts at t4
    assert abs(r.t3_numeric - ref.t3) < 3 * h  # the buoyancy starts to fall at t3 (to the grid)
    assert np.abs(r.f_buoyancy).max() <= PAPER_VEHICLE.f_max + 1e-9


def test_bad_input():
    with pytest.raises(ParameterError):
        verify.solve(PAPER_VEHICLE, 0.0, 0.0)
    with pytest.raises(ParameterError):
        verify.solve(PAPER_VEHICLE, 0.0, 10.0, nodes=2)


def test_cli_verify(capsys):
    assert cli.main(["verify", "--from", "0", "--to", "40", "--nodes", "50", "100"]) == 0
    out = capsys.readouterr().out
    assert "closed form" in out and "T - t5 (s)" in out and len(out.strip().split("\n")) == 5
