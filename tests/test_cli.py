"""The command line for people and for scripts: the table, --json everywhere, --out/--plot with '-' for stdout,
a quiet end when the reader of a pipe goes away, --version, the same --from default everywhere, negative
numbers in any notation, and one line on stderr with exit status 2 for every bad input (never a traceback)."""
import csv
import io
import json
import math
import re
import subprocess
import sys
import tarfile

import numpy as np
import pytest

import hugtot
from conftest import ROOT
from hugtot import PAPER_VEHICLE, cli

JSON_KEYS = ["regime", "direction", "z0", "z5", "t1", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4",
             "peak_force"]
PAPER_TABLE = "a = 50.5\nb = 10\nf_max = 3.43\nf_min = -10\nc_up = 0.1715\nc_down = 0.1715\n"


def run(*args, **kw):
    return subprocess.run([sys.executable, "-m", "hugtot", *args], capture_output=True, timeout=120, **kw)


def run_text(*args):
    return subprocess.run([sys.executable, "-m", "hugtot", *args], capture_output=True, text=True, timeout=120)


# --------------------------------------------------------------------------------------------- plan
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
    f.write_text('[vehicle]\nname = "tank glider"\nnotes = "from the tank test"\n' + PAPER_TABLE)
    assert cli.main(["plan", "--from", "0", "--to", "40", "--vehicle", str(f), "--f-max", "5", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["peak_force"] == 5.0
    assert d["t5"] == hugtot.plan(hugtot.PAPER_VEHICLE.replace(f_max=5.0), 0, 40).t5
    assert cli.main(["plan", "--to", "40", "--vehicle", str(f)]) == 0
    assert "vehicle 'tank glider'" in capsys.readouterr().out.split("\n")[0]


def test_example_vehicle_file(capsys):
    assert cli.main(["plan", "--to", "40", "--json", "--vehicle", str(ROOT / "examples" / "vehicles" / "paper.toml")]) == 0
    assert json.loads(capsys.readouterr().out)["t5"] == hugtot.plan(PAPER_VEHICLE, 0, 40).t5


def test_out_csv(tmp_path, capsys):
    out = tmp_path / "t.csv"
    assert cli.main(["plan", "--from", "10", "--to", "0", "--out", str(out), "--dt", "0.5"]) == 0
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["t_s", "z_m", "w_m_per_s", "w_dot_m_per_s2", "f_buoyancy_N", "f_thrust_N"]
    assert float(rows[1][1]) == 10.0 and abs(float(rows[-1][1])) < 1e-9
    assert float(rows[2][0]) - float(rows[1][0]) == 0.5


def test_plot(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "plan.png"
    assert cli.main(["plan", "--from", "0", "--to", "40", "--plot", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# --------------------------------------------------------------------------------------------- conventions
def test_version_and_bare_help():
    r = run_text("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"hugtot {hugtot.__version__}" and r.stderr == ""
    r = run_text()
    assert r.returncode == 0 and r.stdout.startswith("usage: hugtot") and r.stderr == ""
    for name in ("plan", "simulate", "campaign", "verify", "size", "sweep", "figures", "export-c"):
        assert name in r.stdout


def _subparsers():
    parser = cli.build_parser()
    return parser._subparsers._group_actions[0].choices  # noqa: SLF001 - the parser's own table of commands


def test_every_subcommand_has_json_and_the_same_from_default():
    for name, sub in _subparsers().items():
        opts = {s: a for a in sub._actions for s in a.option_strings}  # noqa: SLF001
        assert "--json" in opts, name
        if "--from" in opts:
            assert opts["--from"].default == 0.0 and not opts["--from"].required, name
        for flag in ("--out", "--plot"):  # one meaning each: a CSV file, a PNG file ('-': stdout)
            if name == "campaign" and flag == "--plot":  # three figures: a directory, as `figures DIR`
                assert opts[flag].metavar == "DIR" and "into DIR" in opts[flag].help
                continue
            if flag in opts:
                assert opts[flag].metavar == ("FILE.csv" if flag == "--out" else "FILE.png"), (name, flag)
                assert "'-': stdout" in opts[flag].help, (name, flag)


def test_negative_numbers_in_scientific_notation(capsys):
    assert cli.main(["plan", "--to", "40", "--f-min", "-1e4", "--json"]) == 0
    spaced = json.loads(capsys.readouterr().out)
    assert cli.main(["plan", "--to", "40", "--f-min=-1e4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == spaced
    assert spaced["t5"] == hugtot.plan(PAPER_VEHICLE.replace(f_min=-1e4), 0, 40).t5
    assert cli.main(["plan", "--from", "-2.5E1", "--to", "-1e1", "--json"]) == 0  # above the reference depth
    assert json.loads(capsys.readouterr().out)["z0"] == -25.0


@pytest.mark.parametrize("args", [["plan", "--from", "0", "--to", "40"],
                                  ["plan", "--to", "40", "--out", "-", "--dt", "0.001"],
                                  ["simulate", "--to", "40", "--out", "-"],
                                  ["export-c", "-"]])
def test_a_closed_pipe_ends_quietly(args):
    """`hugtot plan --from 0 --to 40 | head -1`: the reader leaves after one line; exit 0, nothing on stderr."""
    p = subprocess.Popen([sys.executable, "-m", "hugtot", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = p.stdout.readline()
    p.stdout.close()
    err = p.stderr.read()
    assert p.wait(timeout=120) == 0, err
    assert first and err == b""


def test_stdout_for_every_output():
    r = run("plan", "--to", "40", "--out", "-", "--dt", "1")
    rows = np.loadtxt(io.StringIO(r.stdout.decode()), delimiter=",", skiprows=1)
    assert r.returncode == 0 and rows.shape[1] == 6  # only the CSV: no table before it
    np.testing.assert_array_equal(rows[:, 1], hugtot.plan(PAPER_VEHICLE, 0, 40).sample(rows[:, 0]).z)
    r = run("simulate", "--to", "10", "--out", "-")
    assert r.returncode == 0 and r.stdout.decode().startswith("t_s,z_m,w_m_per_s,w_dot_m_per_s2,z_d_m")
    r = run("sweep", "--to", "40", "--f-max", "1:8", "--ramp-time", "5:60", "--n", "3", "--out", "-")
    assert r.returncode == 0 and len(r.stdout.decode().strip().split("\n")) == 1 + 9
    r = run("export-c", "-")
    names = tarfile.open(fileobj=io.BytesIO(r.stdout)).getnames()
    assert r.returncode == 0 and "hugtot.h" in names and "CMakeLists.txt" in names


def test_plots_to_stdout():
    pytest.importorskip("matplotlib")
    for args in (["plan", "--to", "40"], ["simulate", "--to", "10"],
                 ["sweep", "--to", "40", "--f-max", "1:8", "--ramp-time", "5:60", "--n", "4"]):
        r = run(*args, "--plot", "-")
        assert r.returncode == 0 and r.stdout[:8] == b"\x89PNG\r\n\x1a\n" and r.stderr == b"", args


def test_one_output_on_stdout_at_a_time(capsys):
    for args in (["plan", "--to", "40", "--out", "-", "--json"], ["plan", "--to", "40", "--out", "-", "--plot", "-"],
                 ["export-c", "-", "--json"]):
        assert cli.main(args) == 2
        assert "stdout" in capsys.readouterr().err


def test_json_on_every_subcommand(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    calls = {
        "simulate": ["simulate", "--to", "10", "--json", "--replan-every", "5"],
        "size": ["size", "--to", "40", "--deadline", "80", "--vary", "f_max", "--json"],
        "sweep": ["sweep", "--to", "40", "--f-max", "1:8", "--ramp-time", "5:60", "--n", "5", "--json",
                  "--deadline", "80"],
        "figures": ["figures", str(tmp_path / "figs"), "--json"],
        "export-c": ["export-c", str(tmp_path / "kit"), "--json"],
    }
    for name, args in calls.items():
        assert cli.main(args) == 0, name
        d = json.loads(capsys.readouterr().out)
        assert isinstance(d, dict), name
    assert cli.main(calls["simulate"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["replans"] >= 0 and abs(d["final_z"] - 10.0) < 1e-3
    assert cli.main(calls["export-c"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert "hugtot.h" in d["files"] and (tmp_path / "kit" / "hugtot.h").is_file()


def test_verify_json(capsys):
    pytest.importorskip("casadi")
    assert cli.main(["verify", "--to", "3", "--nodes", "20", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["runs"][0]["nodes"] == 20 and d["runs"][0]["status"] == "solved"
    assert d["closed_form"]["t5"] == hugtot.plan(PAPER_VEHICLE, 0, 3).t5


def test_simulate_plot_is_one_figure(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "run.png"
    assert cli.main(["simulate", "--to", "10", "--disturbance", "0.2*sin(2*t/pi)", "--plot", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"


def test_non_finite_results_are_never_printed(monkeypatch, capsys):
    """Should a plan come back with an infinite field, the command line refuses to print it."""
    from hugtot import planner

    real = planner.plan

    class Broken:  # a real plan whose t3 is infinite
        def __init__(self, traj):
            self._traj = traj

        def __getattr__(self, name):
            return math.inf if name == "t3" else getattr(self._traj, name)

        def as_dict(self):
            return {**self._traj.as_dict(), "t3": math.inf}

    def broken(*args, **kw):
        return Broken(real(*args, **kw))

    monkeypatch.setattr(planner, "plan", broken)
    for args in (["plan", "--to", "40"], ["plan", "--to", "40", "--json"]):
        assert cli.main(args) == 2
        captured = capsys.readouterr()
        assert captured.out == "" and "t3" in captured.err and "not finite" in captured.err
    with pytest.raises(ValueError):
        cli._print_json({"t5": math.inf})  # noqa: SLF001 - the last guard: no Infinity in JSON


# --------------------------------------------------------------------------------------------- bad input
def _named(name):
    """The parameter's name as a word of the message: 'a', 'vehicle.a in FILE', '--to', ..."""
    return re.compile(r"(^|[\s.'(-])" + re.escape(name) + r"($|[\s'.:,)])")


def _toml(tmp_path, line):
    rows = [r for r in PAPER_TABLE.splitlines() if not r.startswith(line.split(" ")[0] + " ")]
    f = tmp_path / "v.toml"
    f.write_text("[vehicle]\n" + "\n".join(rows + [line]) + "\n")
    return str(f)


BAD = [
    (["plan", "--to", "40", "--a", "1e308"], ["a"]),
    (["plan", "--to", "40", "--f-max", "1e-300"], ["f_max"]),
    (["plan", "--to", "5e-324"], ["--to"]),
    (["plan", "--to", "1e308"], ["--to"]),
    (["plan", "--to", "40", "--vehicle", "TOML:a = 1e308"], ["a"]),
    (["plan", "--to", "40", "--vehicle", 'TOML:a = "50.5"'], ["vehicle.a"]),
    (["plan", "--to", "40", "--vehicle", "TOML:a = true"], ["vehicle.a"]),
    (["plan", "--to", "40", "--vehicle", "TOML:mass = 3"], ["vehicle.mass"]),
    (["plan", "--to", "40", "--a", "-1"], ["a"]),
    (["plan", "--to", "40", "--f-min", "3"], ["f_min"]),
    (["plan", "--to", "40", "--f-min", "-1e-300"], ["f_min"]),
    (["plan", "--to", "40", "--c-up", "1e-9"], ["c_up"]),
    (["plan", "--from", "0", "--to", "nan"], ["--to"]),
    (["plan", "--from", "0"], ["--to"]),
    (["plan", "--from", "0", "--to", "3", "--method", "paper"], ["deep moves"]),
    (["plan", "--to", "4", "--vehicle", "/nonexistent.toml"], ["vehicle"]),
    (["plan", "--to", "4", "--out", "x.csv", "--dt", "0"], ["--dt"]),
    (["plan", "--to", "40", "--out", "-", "--dt", "1e-9"], ["--dt"]),
    (["plan", "--to", "4", "--backend", "gpu"], ["backend"]),
    (["plan", "--to", "4", "--out", "plan.png"], ["--plot"]),
    (["simulate", "--to", "40", "--disturbance", "exp(10*t)"], ["disturbance", "t = "]),
    (["simulate", "--to", "40", "--disturbance", "1/(t-1)"], ["disturbance", "t = 1 s"]),
    (["simulate", "--to", "40", "--disturbance", "(100-t)**0.5"], ["disturbance", "t = 100"]),
    (["simulate", "--to", "40", "--disturbance", "randn(t)"], ["disturbance", "unknown function 'randn'"]),
    (["simulate", "--to", "40", "--disturbance", "os.system"], ["disturbance", "not allowed"]),
    (["simulate", "--to", "40", "--dt", "1e-9"], ["dt"]),
    (["simulate", "--to", "40", "--dt", "50"], ["dt"]),
    (["simulate", "--to", "40", "--t-end", "1e12"], ["t_end"]),
    (["simulate", "--to", "40", "--replan-every", "1e-300"], ["replan_every"]),
    (["simulate", "--to", "40", "--phi", "0"], ["phi"]),
    (["sweep", "--to", "40", "--f-max", "1:8", "--ramp-time", "5:60", "--n", "0"], ["--n"]),
    (["sweep", "--to", "40", "--f-max", "1:8", "--ramp-time", "5:60", "--n", "1"], ["--n"]),
    (["size", "--to", "40", "--deadline", "nan", "--vary", "f_max"], ["--deadline"]),
    (["export-c", "README.md"], ["README.md"]),
    (["frobnicate"], ["invalid choice"]),
    (["--json"], ["--json"]),
]


@pytest.mark.parametrize("args,needles", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_is_one_line_and_exit_2(tmp_path, args, needles):
    args = [(_toml(tmp_path, a[5:]) if a.startswith("TOML:") else a) for a in args]
    r = subprocess.run([sys.executable, "-m", "hugtot", *args], capture_output=True, text=True, timeout=120,
                       cwd=ROOT)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().split("\n")
    assert len(lines) == 1 and lines[0].startswith("hugtot: error:"), r.stderr
    for needle in needles:
        assert (_named(needle).search(lines[0]) if re.fullmatch(r"[\w.-]+", needle) else needle in lines[0]), r.stderr
    assert "Traceback" not in r.stderr and "Call(" not in r.stderr and r.stdout == ""


def test_size_with_an_unreachable_deadline_is_not_the_bottom_of_the_search():
    r = run_text("size", "--to", "40", "--deadline", "1e308", "--vary", "f_max", "--json")
    d = json.loads(r.stdout)
    assert r.returncode == 1 and d["status"] == "below_range" and d["value"] is None
