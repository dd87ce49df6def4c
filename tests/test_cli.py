"""The command line: one line and exit status 2 on bad input, the table, --json, --csv, --plot."""
import csv
import json
import subprocess
import sys

import pytest

import hugtot
from hugtot import cli

JSON_KEYS = ["regime", "direction", "z0", "z5", "t1", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4",
             "peak_force"]


def run(*args):
    return subprocess.run([sys.executable, "-m", "hugtot", *args], capture_output=True, text=True, timeout=120)


def test_plan_table_has_units(capsys):
    assert cli.main(["plan", "--from", "0", "--to", "40"]) == 0
    out = capsys.readouterr().out
    assert "hold" in out and "reversal depth" in out
    for unit in (" s\n", " m\n", " m/s\n", " N"):
        assert unit in out
    assert f"{hugtot.plan(hugtot.PAPER_VEHICLE, 0, 40).t5:.6f}" in out


@pytest.mark.parametrize("backend", ["numpy", "c"])
def test_plan_json_keys(capsys, backend):
    assert cli.main(["plan", "--from", "0", "--to", "40", "--json", "--backend", backend]) == 0
    d = json.loads(capsys.readouterr().out)
    assert list(d) == JSON_KEYS
    assert d["regime"] == "hold" and d["direction"] == 1
    assert d["t5"] == hugtot.plan(hugtot.PAPER_VEHICLE, 0, 40, backend=backend).t5


def test_plan_json_paper_method(capsys):
    assert cli.main(["plan", "--from", "0", "--to", "40", "--json", "--method", "paper"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert list(d) == JSON_KEYS + ["t2", "z5_exact_dynamics"]
    assert round(d["t3"], 4) == 66.1899


def test_vehicle_overrides_and_toml(tmp_path, capsys):
    f = tmp_path / "v.toml"
    f.write_text("[vehicle]\na = 50.5\nb = 10\nf_max = 3.43\nf_min = -10\nc_up = 0.1715\nc_down = 0.1715\n")
    assert cli.main(["plan", "--from", "0", "--to", "40", "--vehicle", str(f), "--f-max", "5", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["peak_force"] == 5.0
    assert d["t5"] == hugtot.plan(hugtot.PAPER_VEHICLE.replace(f_max=5.0), 0, 40).t5


def test_csv(tmp_path, capsys):
    out = tmp_path / "t.csv"
    assert cli.main(["plan", "--from", "10", "--to", "0", "--csv", str(out), "--dt", "0.5"]) == 0
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["t_s", "z_m", "w_m_per_s", "w_dot_m_per_s2", "f_buoyancy_N", "f_thrust_N"]
    assert float(rows[1][1]) == 10.0 and abs(float(rows[-1][1])) < 1e-9
    assert float(rows[2][0]) - float(rows[1][0]) == 0.5


def test_plot(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "plan.png"
    assert cli.main(["plan", "--from", "0", "--to", "40", "--plot", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args,needle", [
    (["plan", "--from", "0", "--to", "40", "--a", "-1"], "a must be in [1, 10000] kg"),
    (["plan", "--from", "0", "--to", "40", "--f-min", "3"], "f_min must be in [-10000, -0.01] N"),
    (["plan", "--from", "0", "--to", "nan"], "--to"),
    (["plan", "--from", "0"], "--to"),
    (["plan", "--from", "0", "--to", "3", "--method", "paper"], "deep moves"),
    (["plan", "--from", "0", "--to", "4", "--vehicle", "/nonexistent.toml"], "vehicle"),
    (["plan", "--from", "0", "--to", "4", "--csv", "x.csv", "--dt", "0"], "--dt"),
    (["plan", "--from", "0", "--to", "4", "--backend", "gpu"], "backend"),
    (["frobnicate"], "invalid choice"),
])
def test_bad_input_is_one_line_and_exit_2(args, needle):
    r = run(*args)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().split("\n")
    assert len(lines) == 1 and lines[0].startswith("hugtot: error:") and needle in lines[0], r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""
