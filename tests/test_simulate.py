"""The SMC in closed loop reproduces the paper's Simulations 1 and 2."""
import json
import math

import numpy as np
import pytest

import hugtot
from hugtot import PAPER_VEHICLE, ParameterError, cli, disturbance, simulate
from hugtot import closed_loop as sim_mod

D_PAPER = "0.2*sin(2*t/pi)"


@pytest.fixture(scope="module")
def exact():
    return hugtot.plan(PAPER_VEHICLE, 0.0, 40.0)


@pytest.fixture(scope="module")
def paper():
    return hugtot.plan(PAPER_VEHICLE, 0.0, 40.0, method="paper")


def window(r, lo, hi):
    return (r.t >= lo) & (r.t <= hi)


@pytest.mark.parametrize("backend", ["numpy", "c"])
def test_simulation1_exact_plan_tracks_to_the_integrator(backend):
    tr = hugtot.plan(PAPER_VEHICLE, 0.0, 40.0, backend=backend)
    r = simulate(PAPER_VEHICLE, tr)
    assert r.metrics["max_abs_ez"] <= 1e-6
    assert r.metrics["max_abs_ew"] <= 1e-6
    assert abs(r.metrics["final_z"] - 40.0) <= 1e-6


def test_simulation1_paper_plan_error_comes_from_its_line(paper):
    """With the paper's own trajectory the error spikes where its reference jumps: at t2, by (1 - eps) V t2
    (erratum 10: the line z = V t + C3 with C3 from w2 = eps V). Between t4 and t5 it is consistent."""
    r = simulate(PAPER_VEHICLE, paper)
    eps = 1 - 1e-5  # the paper's eq. (48)
    jump = (1 - eps) * math.sqrt(PAPER_VEHICLE.f_max / PAPER_VEHICLE.b) * paper.t2
    peak = r.metrics["max_abs_ez"]
    assert 1e-4 <= peak <= 2e-3
    assert math.isclose(peak, jump, rel_tol=0.05)
    k = np.argmax(np.abs(r.e_z))
    assert abs(r.t[k] - paper.t2) < 0.5
    assert np.abs(r.e_z[window(r, paper.t4, paper.t5)]).max() < 1e-6


def test_figure6_spike_between_t4_and_t5_is_a_fixed_step_artefact(exact, paper):
    """The paper's Figure 6 spike (about 5e-4 m, 2e-3 m/s between t4 and t5) appears, for either plan,
    when the solver's fixed steps straddle t4, where the desired acceleration jumps by f_min/a."""
    for tr in (exact, paper):
        aligned = simulate(PAPER_VEHICLE, tr, dt=0.02)
        loose = simulate(PAPER_VEHICLE, tr, dt=0.02, align_steps=False)
        w = window(loose, tr.t4, tr.t5 + 2.0)
        spike = np.abs(loose.e_z[w]).max()
        assert 1e-4 <= spike <= 2e-3
        assert 2e-4 <= np.abs(loose.e_w[w]).max() <= 5e-3
        assert np.abs(aligned.e_z[window(aligned, tr.t4, tr.t5 + 2.0)]).max() < 1e-6


def test_simulation2_disturbance(exact):
    r = simulate(PAPER_VEHICLE, exact, disturbance=D_PAPER)
    m = r.metrics
    assert 3.15 <= m["buoyancy_hold_min"] <= 3.30 and 3.55 <= m["buoyancy_hold_max"] <= 3.70  # paper: 3.22..3.64
    assert 5e-4 <= m["max_abs_ez"] <= 5e-3  # a few millimetres
    assert m["max_abs_ew"] < 2e-3  # below 2 mm/s
    after = r.t >= exact.t5
    thrust = r.f_thrust[after]
    assert 0.15 <= m["thrust_after_max"] <= 0.3 and -0.3 <= m["thrust_after_min"] <= -0.15
    assert abs(thrust.mean()) < 0.05  # oscillates about 0 with the disturbance's amplitude
    # the applied input deviates from the plan by about the disturbance, in counter-phase (paper Sec. 6.2)
    hold = window(r, exact.t1 + 5, exact.t3)
    dev = r.f_buoyancy[hold] - exact.peak_force
    assert 0.17 <= np.abs(dev).max() <= 0.24
    assert np.corrcoef(dev, -r.d[hold])[0, 1] > 0.9


@pytest.mark.parametrize("controller", ["smc", "online"])
def test_limited_actuators_respect_their_limits(exact, controller):
    v = PAPER_VEHICLE
    r = simulate(v, exact, disturbance=D_PAPER, actuators="limited", controller=controller)
    assert np.all(np.abs(r.f_buoyancy) <= v.f_max + 1e-12)
    assert np.all(np.abs(r.f_thrust) <= abs(v.f_min) + 1e-12)
    slope = np.diff(r.f_buoyancy) / np.diff(r.t)
    assert slope.max() <= v.c_up * (1 + 1e-9) and slope.min() >= -v.c_down * (1 + 1e-9)
    assert set(r.limits) == {"buoyancy_saturated_s", "buoyancy_slew_s", "thrust_saturated_s"}
    if controller == "smc":  # the SMC asks for more than the engine has; the simulator holds it to its limits
        assert r.limits["buoyancy_slew_s"] > 0 and r.limits["buoyancy_saturated_s"] > 0
        assert r.metrics["overshoot"] > 0.3 and r.metrics["settle_time"] is None
    else:  # the online controller's commands are ones the engine can follow
        assert r.limits["buoyancy_saturated_s"] == 0 and r.limits["thrust_saturated_s"] == 0
        assert r.metrics["overshoot"] <= 0.02 and r.metrics["settle_time"] <= 1.05 * exact.t5


def test_plant_differs_from_the_planning_vehicle(exact):
    plant = PAPER_VEHICLE.replace(a=1.1 * PAPER_VEHICLE.a, b=0.9 * PAPER_VEHICLE.b)
    r = simulate(PAPER_VEHICLE, exact, plant=plant)
    assert 1e-4 < r.metrics["max_abs_ez"] < 0.05  # the SMC absorbs a 10 % model error
    assert abs(r.metrics["final_z"] - 40.0) < 0.01


def test_ascent_and_peak_moves_track():
    for z5 in (2.0, -30.0):
        tr = hugtot.plan(PAPER_VEHICLE, 0.0, z5)
        r = simulate(PAPER_VEHICLE, tr)
        assert r.metrics["max_abs_ez"] <= 1e-6 and abs(r.metrics["final_z"] - z5) <= 1e-6


def test_disturbance_expressions_are_parsed_safely():
    f = disturbance.parse(D_PAPER)
    assert math.isclose(f(1.0), 0.2 * math.sin(2 / math.pi))
    assert disturbance.parse("-0.1 + 2**2 * cos(t) + abs(-e)")(0.0) == pytest.approx(-0.1 + 4 + math.e)
    for bad in ("__import__('os').system('true')", "t.__class__", "open('x')", "lambda: 1", "[1][0]", "x + 1",
                "sin(t, key=1)", "1/0", ""):
        with pytest.raises(ParameterError) as exc:
            disturbance.parse(bad)
        assert exc.value.parameter == "disturbance"
    assert disturbance.as_function(lambda t: 2 * t)(3.0) == 6.0
    with pytest.raises(ParameterError):
        disturbance.as_function(3.0)


def test_callable_disturbance_matches_expression(exact):
    a = simulate(PAPER_VEHICLE, exact, disturbance=D_PAPER, t_end=30.0)
    b = simulate(PAPER_VEHICLE, exact, disturbance=lambda t: 0.2 * math.sin(2 * t / math.pi), t_end=30.0)
    np.testing.assert_array_equal(a.z, b.z)


@pytest.mark.parametrize("kw,name", [({"actuators": "magic"}, "actuators"), ({"dt": 0.0}, "dt"),
                                     ({"t_end": -1.0}, "t_end"), ({"gains": 3}, "gains"), ({"plant": "x"}, "plant")])
def test_bad_simulation_input(exact, kw, name):
    with pytest.raises(ParameterError) as exc:
        simulate(PAPER_VEHICLE, exact, **kw)
    assert exc.value.parameter == name


def test_bad_gains():
    with pytest.raises(ParameterError, match="phi"):
        hugtot.Gains(phi=0.0)


def test_progress_on_a_terminal(capsys, monkeypatch):
    bar = sim_mod._Progress(True)
    bar.start -= 5.0  # as if the run had taken 5 s already
    bar.update(0.5)
    bar.done()
    err = capsys.readouterr().err
    assert "simulating [" in err and "50.0%" in err
    quiet = sim_mod._Progress(False)
    quiet.start -= 5.0
    quiet.update(0.5)
    assert capsys.readouterr().err == ""


def test_cli_simulate_json(capsys):
    assert cli.main(["simulate", "--from", "0", "--to", "40", "--disturbance", D_PAPER, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert list(d) == ["max_abs_ez", "max_abs_ew", "max_abs_ea", "buoyancy_hold_min", "buoyancy_hold_max",
                       "thrust_after_min", "thrust_after_max", "final_z", "settle_time", "thruster_impulse",
                       "overshoot", "cruise_thruster_impulse"]
    assert 3.15 <= d["buoyancy_hold_min"] <= 3.3


def test_cli_simulate_table_csv_and_bad_input(tmp_path, capsys):
    out = tmp_path / "s.csv"
    assert cli.main(["simulate", "--from", "0", "--to", "10", "--actuators", "limited", "--csv", str(out)]) == 0
    text = capsys.readouterr().out
    assert "buoyancy_slew_s" in text and " m/s" in text
    assert out.read_text().split("\n")[0].startswith("t_s,z_m,w_m_per_s")
    assert cli.main(["simulate", "--from", "0", "--to", "10", "--disturbance", "os.system"]) == 2
    assert "disturbance" in capsys.readouterr().err


def test_cli_figures(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    assert cli.main(["figures", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == sorted(["fig2_plan.png", "fig5_tracking.png", "fig6_errors.png", "fig7_inputs.png",
                            "fig8_disturbed_tracking.png", "fig9_disturbed_errors.png", "fig10_disturbed_inputs.png",
                            "fig_exact_vs_paper.png", "fig_limited_smc_vs_online.png"])
    assert all((tmp_path / n).read_bytes()[:4] == b"\x89PNG" for n in names)
