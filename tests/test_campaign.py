"""Dispersion campaigns: the same seed gives the same campaign, a record reruns with hugtot.simulate to the same
settle time and overshoot, the summary is the records', the draws stay inside the envelope they are given, the
closed loop in C refuses bad arguments without crashing, and over the controller's envelope the runs settle."""
from __future__ import annotations

import csv
import io
import json
import math
import random

import numpy as np
import pytest

import hugtot
from hugtot import backends, montecarlo
from hugtot.closed_loop import _Progress
from hugtot.disturbance import parse

V = hugtot.PAPER_VEHICLE
ISSUE_KEYS = ("plant", "disturbance", "assist", "t_end", "settle_time", "overshoot", "thruster_impulse",
              "cruise_thruster_impulse", "settle_ratio")


@pytest.fixture(scope="module")
def small():
    return hugtot.campaign(V, 0.0, 40.0, runs=16, seed=5)


# ---------------------------------------------------------------------------------------------- reproducible
def test_the_same_seed_gives_the_same_campaign(small):
    again = hugtot.campaign(V, 0.0, 40.0, runs=16, seed=5)
    assert again.runs == small.runs and again.summary == small.summary
    other = hugtot.campaign(V, 0.0, 40.0, runs=16, seed=6)
    assert [r["disturbance"] for r in other.runs] != [r["disturbance"] for r in small.runs]


def test_a_campaign_is_a_prefix_of_a_longer_one_and_does_not_depend_on_the_workers(small):
    """Run i draws from (seed, i): the first runs of a longer campaign are the shorter one's, whatever the
    number of processes."""
    longer = hugtot.campaign(V, 0.0, 40.0, runs=24, seed=5, workers=2)
    assert longer.runs[:16] == small.runs


def test_records_hold_what_a_rerun_needs(small):
    for r in small.runs:
        for key in ISSUE_KEYS:
            assert key in r
        assert set(r["plant"]) == {"a", "b", "f_max", "f_min", "c_up", "c_down"}
        hugtot.Vehicle(**r["plant"])
        parse(r["disturbance"])
        json.dumps(r, allow_nan=False)


# ---------------------------------------------------------------------------------------------- reruns
def _sampled(res, k, seed):
    picks = random.Random(seed).sample(range(len(res.runs)), k)
    return [res.runs[i] for i in picks] + [res.worst]


@pytest.mark.parametrize("z_from, z_to, assist", [(0.0, 40.0, "none"), (60.0, 20.0, "thruster"), (10.0, 13.0, "none")])
def test_a_record_reruns_with_simulate_to_the_same_settle_time_and_overshoot(z_from, z_to, assist):
    """A record's rerun, as the README gives it: hugtot.simulate with the record's plant, disturbance, t_end and assist, on
    the nominal plan (the Python plant and the generated Python controller, not the campaign's C loop)."""
    res = hugtot.campaign(V, z_from, z_to, runs=10, seed=3, assist=assist)
    for r in _sampled(res, 2, seed=int(z_to)):
        sim = hugtot.simulate(V, hugtot.plan(V, z_from, z_to), disturbance=r["disturbance"], actuators="limited",
                              plant=hugtot.Vehicle(**r["plant"]), t_end=r["t_end"], assist=r["assist"])
        m = sim.metrics
        assert r["settle_time"] is not None and m["settle_time"] is not None
        assert abs(m["settle_time"] - r["settle_time"]) <= 0.01
        assert abs(m["overshoot"] - r["overshoot"]) <= 1e-3
        # the same loop, so the rest agrees too
        assert m["thruster_impulse"] == pytest.approx(r["thruster_impulse"], rel=1e-9, abs=1e-9)
        assert m["cruise_thruster_impulse"] == pytest.approx(r["cruise_thruster_impulse"], rel=1e-9, abs=1e-9)
        assert abs(sim.z[-1] - z_to) == pytest.approx(r["final_error"], abs=1e-9)


# ---------------------------------------------------------------------------------------------- summary
def test_the_summary_is_the_records(small):
    s, runs = small.summary, small.runs
    assert s["runs"] == len(runs) == 16
    assert s["settled_share"] == sum(r["settle_time"] is not None for r in runs) / len(runs)
    assert s["holds_share"] == sum(r["holds"] for r in runs) / len(runs)
    for key in ("settle_ratio", "overshoot", "thruster_impulse", "cruise_thruster_impulse"):
        x = np.array([r[key] for r in runs if r[key] is not None])
        assert s[key]["p50"] == pytest.approx(np.median(x), rel=1e-12, abs=1e-15)
        assert s[key]["p95"] == pytest.approx(np.percentile(x, 95), rel=1e-12, abs=1e-15)
        assert s[key]["max"] == x.max()
        assert min(x) <= s[key]["p50"] <= s[key]["p95"] <= s[key]["max"]
    worst = s["worst"]
    assert worst in runs
    settled = [r for r in runs if r["settle_time"] is not None]
    if len(settled) == len(runs):
        assert worst["settle_ratio"] == max(r["settle_ratio"] for r in runs)
    for r in runs:
        assert r["settle_ratio"] == pytest.approx(r["settle_time"] / r["reference_t5"], rel=1e-15)


def test_a_record_holds_exactly_when_it_meets_every_bar(small):
    for r in small.runs:
        meets = (r["code"] == 0 and r["settle_ratio"] is not None and r["settle_ratio"] <= montecarlo.BARS[r["assist"]]
                 and r["final_error"] <= 0.005 and r["overshoot"] <= 0.02 and r["commands_within_limits"])
        if r["holds"]:
            assert meets
        elif meets:  # only the cruise thrust can have failed it
            assert r["cruise_thruster_impulse"] > montecarlo.CRUISE_IMPULSE_MAX


# ---------------------------------------------------------------------------------------------- the draws
def test_the_disturbances_stay_within_the_bound_and_simulate_reads_the_same_forces():
    disp = montecarlo.dispersions(V)
    D = disp.disturbance_bound
    assert D == pytest.approx(0.1 * V.f_max)
    t = np.linspace(0.0, 400.0, 4001)
    for i in range(200):
        _, dist = montecarlo.draw(np.random.default_rng([11, i]), V, disp, 90.0)
        assert 1 <= len(dist.sines) <= 3
        assert all(2.0 <= p <= 200.0 and 0.0 <= ph <= 2 * math.pi for _, p, ph in dist.sines)
        assert 0.0 <= dist.t_step <= 90.0
        assert dist.bound <= D and dist.bound == pytest.approx(D, rel=1e-4)  # the components share the bound
        expr = parse(dist.expression())
        values = np.array([dist(x) for x in t])
        assert np.array_equal(values, [expr(x) for x in t])  # the expression gives the same bits
        assert np.max(np.abs(values)) <= D


def test_the_plants_stay_within_the_errors_given():
    disp = montecarlo.dispersions(V, a_error=0.1, b_error=(-0.05, 0.2), f_max_error=(-0.1, 0.0), rate_error=0.05)
    boxes = {"a": disp.a, "b": disp.b, "f_max": disp.f_max, "c_up": disp.rates, "c_down": disp.rates}
    seen = {k: [] for k in boxes}
    for i in range(300):
        errors, _ = montecarlo.draw(np.random.default_rng([2, i]), V, disp, 90.0)
        plant = montecarlo.true_plant(V, errors)
        for k, (lo, hi) in boxes.items():
            assert lo <= errors[k] <= hi
            assert getattr(plant, k) == pytest.approx(getattr(V, k) * (1 + errors[k]), rel=1e-15)
            seen[k].append(errors[k])
        assert plant.f_min == V.f_min  # the thruster is the nominal one
    for k, (lo, hi) in boxes.items():  # the draws fill the box
        assert min(seen[k]) < lo + 0.1 * (hi - lo) and max(seen[k]) > hi - 0.1 * (hi - lo)


@pytest.mark.parametrize("kwargs, name", [
    ({"a_error": -0.1}, "a_error"), ({"b_error": (0.3, 0.1)}, "b_error"), ({"f_max_error": (-1.5, 0.0)}, "f_max_error"),
    ({"rate_error": "x:y"}, "rate_error"), ({"a_error": 0.9999}, "a_error"), ({"disturbance_bound": 3.2}, "disturbance_bound"),
    ({"disturbance_bound": -0.1}, "disturbance_bound"), ({"runs": 0}, "runs"), ({"runs": 2.5}, "runs"),
    ({"seed": -1}, "seed"), ({"assist": "sail"}, "assist"), ({"workers": -2}, "workers"), ({"dt": 0.0}, "dt"),
    ({"t_end": math.nan}, "t_end"), ({"t_end": 1e9}, "t_end"), ({"z_to": 0.0}, "z_to")])
def test_bad_campaign_arguments_are_named(kwargs, name):
    args = {"z_to": 40.0, "runs": 3, **kwargs}
    with pytest.raises(hugtot.ParameterError) as exc:
        hugtot.campaign(V, 0.0, args.pop("z_to"), **args)
    assert exc.value.parameter == name


# ---------------------------------------------------------------------------------------------- the C loop
def _sim_args(m, **over):
    ffi = m.ffi
    nom = ffi.new("hugtot_vehicle *", dict(zip(montecarlo.PLANT_KEYS, V.astuple())))
    pl = ffi.new("hugtot_vehicle *", dict(zip(montecarlo.PLANT_KEYS, V.astuple())))
    g = ffi.new("hugtot_smc_gains *", {"lambda": 2.0, "phi": 0.1, "D": 2.0, "eta": 0.01})
    d = ffi.new("hugtot_sim_disturbance *", {"current": 0.1, "n_sines": 1, "amp": [0.1], "period": [10.0]})
    out = ffi.new("hugtot_sim_result *")
    args = {"nominal": nom, "plant": pl, "gains": g, "assist": 0, "z0": 0.0, "w0": 0.0, "fb0": 0.0, "z_to": 5.0,
            "dt": 0.01, "t_end": 60.0, "d": d, "out": out, "trace": ffi.NULL}
    args.update(over)
    return args


def _bad_cases(m):
    ffi = m.ffi
    nan = math.nan
    return {
        "no result": {"out": ffi.NULL}, "no plant": {"plant": ffi.NULL}, "no disturbance": {"d": ffi.NULL},
        "no nominal": {"nominal": ffi.NULL}, "no gains": {"gains": ffi.NULL},
        "NaN start": {"z0": nan}, "infinite speed": {"w0": math.inf}, "engine beyond the plant's f_max": {"fb0": 4.0},
        "NaN target": {"z_to": nan}, "zero step": {"dt": 0.0}, "negative step": {"dt": -0.01}, "NaN end": {"t_end": nan},
        "too many steps": {"dt": 1e-9, "t_end": 1e4}, "bad assist": {"assist": 7},
        "nine sinusoids": {"d": ffi.new("hugtot_sim_disturbance *", {"n_sines": 9})},
        "negative sinusoids": {"d": ffi.new("hugtot_sim_disturbance *", {"n_sines": -1})},
        "zero period": {"d": ffi.new("hugtot_sim_disturbance *", {"n_sines": 1, "amp": [0.1], "period": [0.0]})},
        "NaN current": {"d": ffi.new("hugtot_sim_disturbance *", {"current": nan})},
        "plant without drag": {"plant": ffi.new("hugtot_vehicle *", {"a": 50.5, "b": 0.0, "f_max": 3.43, "f_min": -10.0,
                                                                     "c_up": 0.1715, "c_down": 0.1715})},
        "nominal outside the range": {"nominal": ffi.new("hugtot_vehicle *", {"a": -1.0, "b": 10.0, "f_max": 3.43,
                                                                             "f_min": -10.0, "c_up": 0.1715,
                                                                             "c_down": 0.1715})},
    }


def test_the_c_closed_loop_refuses_bad_arguments_without_crashing():
    m = backends._c()
    lib = m.lib
    ok = _sim_args(m)
    assert lib.hugtot_sim_online(*ok.values()) == 0 and ok["out"].settled == 1
    for name, over in _bad_cases(m).items():
        args = _sim_args(m, **over)
        code = lib.hugtot_sim_online(*args.values())
        assert code < 0, name
        if args["out"] != m.ffi.NULL:
            out = args["out"]
            assert out.code == code and out.settled == 0 and out.steps == 0 and math.isnan(out.settle_time), name


def test_a_diverging_plant_is_cut_with_its_code():
    """A plant whose drag is too stiff for the step (RK4 unstable) ends with HUGTOT_SIM_E_DIVERGED, as
    hugtot.simulate raises SimulationError."""
    m = backends._c()
    stiff = m.ffi.new("hugtot_vehicle *", {"a": 1.0, "b": 500.0, "f_max": 3.43, "f_min": -10.0, "c_up": 0.1715,
                                          "c_down": 0.1715})
    args = _sim_args(m, plant=stiff, w0=2.0, dt=0.1)
    assert m.lib.hugtot_sim_online(*args.values()) == m.lib.HUGTOT_SIM_E_DIVERGED
    with pytest.raises(hugtot.closed_loop.SimulationError):
        hugtot.simulate(V, hugtot.plan(V, 0.0, 5.0), actuators="limited", dt=0.1, t_end=60.0,
                        plant=hugtot.Vehicle(1.0, 500.0, 3.43, -10.0, 0.1715, 0.1715), start=(0.0, 2.0, 0.0))


# ---------------------------------------------------------------------------------------------- output
def test_csv_has_a_row_per_run_and_units_in_the_header(small):
    buf = io.StringIO()
    small.write_csv(buf)
    rows = list(csv.DictReader(io.StringIO(buf.getvalue())))
    assert len(rows) == 16
    assert "settle_time_s" in rows[0] and "overshoot_m" in rows[0] and "plant_c_up_N/s" in rows[0]
    for r, rec in zip(rows, small.runs):
        assert float(r["settle_time_s"]) == rec["settle_time"] and r["disturbance"] == rec["disturbance"]


def test_progress_bar_counts_runs(capsys):
    bar = _Progress(True, "campaign")
    bar.start -= 2.0  # shown once the work has taken a second
    bar.update(0.5, "8/16 runs")
    bar.done()
    err = capsys.readouterr().err
    assert "campaign [###" in err and "50.0%" in err and "8/16 runs" in err
    hugtot.campaign(V, 0.0, 5.0, runs=2, seed=1, progress=False)
    assert capsys.readouterr().err == ""


def test_plots_are_written(tmp_path, small):
    paths = small.plot(tmp_path / "plots")
    assert [p.name for p in paths] == ["campaign_settle_ratio.png", "campaign_dispersions.png", "campaign_worst_run.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


# ---------------------------------------------------------------------------------------------- the envelope
ENVELOPE_CAMPAIGNS = [
    # (z_from, z_to, assist, runs, the share of runs that must hold every bar): the paper's dive in full, and both
    # directions, short and long moves, both assists. A 1 m move is all ramps and ends before the model fit has
    # a record (docs/controller.md): its share is lower
    (0.0, 40.0, "none", 1000, 0.99),
    (40.0, 0.0, "none", 200, 0.99),
    (10.0, 11.0, "none", 200, 0.9),
    (0.0, 300.0, "none", 100, 0.99),
    (0.0, 40.0, "thruster", 200, 0.95),
    (120.0, 100.0, "thruster", 200, 0.95),
]


@pytest.mark.parametrize("z_from, z_to, assist, runs, holding", ENVELOPE_CAMPAIGNS)
def test_over_the_envelope_at_least_99_percent_settle(z_from, z_to, assist, runs, holding):
    """The default dispersions are the controller's envelope (a +-20 %, b +-30 %, f_max -10..+5 %, rates
    -20..+10 %, |d| <= 10 % of f_max, a current, a step and sinusoids of 2-200 s): at least 99 % of the runs
    settle within 1 cm and stay, none fails, none leaves the nominal limits, and none overshoots by more
    than 2 cm; and the share of runs that hold every bar (the settle-time bars against the reference among
    them) is at least the case's."""
    res = hugtot.campaign(V, z_from, z_to, runs=runs, seed=2026, assist=assist, workers=2)
    s = res.summary
    assert s["holds_share"] >= holding, json.dumps(s["worst"])
    assert s["settled_share"] >= 0.99, json.dumps(s["worst"])
    assert s["failed_runs"] == 0
    assert all(r["commands_within_limits"] for r in res.runs)
    assert s["overshoot"]["max"] <= montecarlo.OVERSHOOT_MAX, json.dumps(s["worst"])
    assert s["settle_ratio"]["p95"] <= 1.1, json.dumps(s["worst"])


def test_the_drift_of_a_current_against_the_move_is_the_heave_model_integrated():
    """drift_back against two oracles: without drag the motion is a polynomial (w = (c t^2/2 - C t)/a: at rest
    again at 2 C/c, 2 C^3 / (3 a c^2) away, net force C), and with drag scipy's solve_ivp (rtol 1e-11) to the
    instant the speed returns to zero."""
    from scipy.integrate import solve_ivp

    a, C, c = 134.0, 5.6, 0.58
    t_back, away, force = montecarlo.drift_back(a, 0.0, C, c)
    assert t_back == pytest.approx(2 * C / c, rel=1e-9)
    assert away == pytest.approx(2 * C**3 / (3 * a * c**2), rel=1e-9)
    assert force == pytest.approx(C, rel=1e-9)
    for a, b, C, c in ((134.0, 6.3, 5.6, 0.58), (50.5, 10.0, 0.343, 0.1715), (2286.0, 981.0, 2.02, 0.33)):
        def rhs(t, y):
            return [y[1], (c * t - C - b * abs(y[1]) * y[1]) / a]

        def back(t, y):
            return y[1] if t > C / c else -1.0
        back.terminal, back.direction = True, 1
        sol = solve_ivp(rhs, (0.0, 4 * C / c), [0.0, 0.0], events=back, rtol=1e-11, atol=1e-14)
        t_ref, x_ref = sol.t_events[0][0], sol.y_events[0][0][0]
        t_back, away, force = montecarlo.drift_back(a, b, C, c)
        assert t_back == pytest.approx(t_ref, rel=1e-8) and away == pytest.approx(-x_ref, rel=1e-8)
        assert force == pytest.approx(c * t_ref - C, rel=1e-8)


def test_a_current_against_the_move_moves_the_reference_by_its_drift():
    """Buoyancy first against a current, the reference is the drift back plus the exact plan from where the
    drift ends: later than the plan alone by at least the time the net force takes to turn, and for a current
    too small to move the vehicle (the paper's, 0.343 N against a 3.43 N engine) within 1 % of the ramp's
    delay alone, t5 + C / c_up."""
    plain, _ = montecarlo.reference(V, V, 0.0, 40.0, "none", 0.343, 0.0)
    drift, notes = montecarlo.reference(V, V, 0.0, 40.0, "none", 0.343, -0.343)
    assert "drift" in notes
    assert drift == pytest.approx(plain + 0.343 / V.c_up, rel=0.01)
    fast = hugtot.Vehicle(a=134.0, b=6.3, f_max=56.0, f_min=-114.0, c_up=11.0, c_down=0.58)
    plain, _ = montecarlo.reference(fast, fast, 25.0, 20.0, "none", 5.6, 0.0)
    drift, _ = montecarlo.reference(fast, fast, 25.0, 20.0, "none", 5.6, 5.6)
    assert drift > plain + 5.6 / 0.58


def test_a_slow_vehicle_with_a_weak_thruster_stops_at_the_target_when_a_current_helps_it_brake():
    """A slow vehicle (ramps of 100 s) whose thruster is a quarter of its engine, the thruster assisting: the
    campaign's run 1 (a plant 16 % heavier than believed, a current stepping to 40 % of the thrust against the
    dive) brakes with the current's help and must keep the reserve on the whole braking force (it passed the
    target by 11 cm when the reserve was kept on the thrust alone)."""
    v = hugtot.Vehicle(a=1130.6097438209847, b=14.343659921198336, f_max=0.11525297758689848,
                       f_min=-0.02637717907345275, c_up=0.0010330793945166812, c_down=0.0011095245185285163)
    res = hugtot.campaign(v, 0.0, 300.0, runs=2, seed=2, assist="thruster")
    run = res.runs[1]
    assert run["settle_time"] is not None and run["overshoot"] <= montecarlo.OVERSHOOT_MAX, json.dumps(run)


# ---------------------------------------------------------------------------------------------- the command line
def test_cli_campaign_json_holds_the_summary_and_the_records(capsys):
    from hugtot import cli

    assert cli.main(["campaign", "--to", "40", "--runs", "4", "--seed", "1", "--f-max-error", "-0.1:0.05",
                     "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["summary"]["runs"] == 4 and len(out["runs"]) == 4
    assert out["summary"]["dispersions"]["f_max_error"] == [-0.1, 0.05]
    assert out["runs"] == hugtot.campaign(V, 0.0, 40.0, runs=4, seed=1).runs


def test_cli_campaign_table_csv_and_plots(tmp_path, capsys):
    from hugtot import cli

    csv_path, plots = tmp_path / "runs.csv", tmp_path / "plots"
    assert cli.main(["campaign", "--from", "10", "--to", "13", "--runs", "3", "--assist", "thruster", "--csv",
                     str(csv_path), "--plot", str(plots)]) == 0
    text = capsys.readouterr().out
    assert "settled" in text and "worst run" in text and " m\n" in text and " N s\n" in text
    assert len(list(csv.DictReader(csv_path.open()))) == 3
    assert sorted(p.name for p in plots.iterdir()) == ["campaign_dispersions.png", "campaign_settle_ratio.png",
                                                       "campaign_worst_run.png"]


@pytest.mark.parametrize("args, option", [
    (["--runs", "0"], "--runs"), (["--a-error", "-0.2"], "--a-error"), (["--f-max-error", "0.1:-0.1"], "--f-max-error"),
    (["--rate-error", "1:2:3"], "--rate-error"), (["--disturbance-bound", "-1"], "--disturbance-bound"),
    (["--disturbance-bound", "nan"], "--disturbance-bound"), (["--workers", "-1"], "--workers"),
    (["--dt", "0"], "--dt"), (["--b-error", "0.995"], "--b-error"), (["--from", "40"], "--to")])
def test_cli_campaign_bad_input_is_one_line_and_status_2(args, option):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "hugtot", "campaign", "--to", "40", "--runs", "2", *args],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0] and "Traceback" not in r.stderr


def test_a_run_that_diverges_is_a_failed_record_and_the_json_stays_valid():
    """A stiff vehicle (drag b/a = 300 /m) at dt = 0.01 s leaves RK4's stability in some runs: they are recorded
    with the code, never as settled or holding, and the campaign's JSON has no NaN."""
    stiff = hugtot.Vehicle(2.0, 600.0, 100.0, -100.0, 50.0, 50.0)
    res = hugtot.campaign(stiff, 0.0, 40.0, runs=6, seed=1)
    failed = [r for r in res.runs if r["code"]]
    assert failed and res.summary["failed_runs"] == len(failed)
    assert all(r["code"] == backends._c().lib.HUGTOT_SIM_E_DIVERGED for r in failed)
    assert all(r["settle_time"] is None and not r["holds"] for r in failed)
    assert res.summary["worst"]["code"] != 0
    json.loads(res.to_json())
    assert "diverged" in montecarlo.failure_message(failed[0]["code"])


def test_a_run_longer_than_the_step_limit_asks_for_a_longer_step():
    slow = hugtot.Vehicle(74.0, 9.36, 0.0564, -0.024, 0.000479, 0.00412)  # 0.08 m/s: 1 km takes 3.6 h
    with pytest.raises(hugtot.ParameterError) as exc:
        hugtot.campaign(slow, 0.0, 1000.0, runs=2)
    assert exc.value.parameter == "dt" and "at least" in str(exc.value)
    res = hugtot.campaign(slow, 0.0, 1000.0, runs=1, dt=0.05)
    assert res.runs[0]["dt"] == 0.05


def test_a_small_thruster_whose_margin_leaves_the_range_still_has_a_reference():
    """f_min + D above the tested range's -0.01 N: the reference is the same motion scaled into the range."""
    small = hugtot.Vehicle(40.0, 8.0, 0.06, -0.012, 0.003, 0.003)
    res = hugtot.campaign(small, 0.0, 5.0, runs=2, seed=1, disturbance_bound=0.005)
    scaled = hugtot.Vehicle(40.0 * 4, 8.0 * 4, 0.06 * 4, -0.012 * 4, 0.003 * 4, 0.003 * 4)
    assert hugtot.plan(scaled, 0.0, 5.0).t5 == pytest.approx(hugtot.plan(small, 0.0, 5.0).t5, rel=1e-9)
    assert all(r["reference_t5"] > hugtot.plan(small, 0.0, 5.0).t5 for r in res.runs)
