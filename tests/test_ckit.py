"""The C kit: CMake builds the library and the example (from the repository, from an install through
find_package and pkg-config, from a kit exported with `hugtot export-c`), the example follows the Python
planner exactly, and 32-bit ARM (cross-compiled, run under qemu-arm) plans as the host does.

The tools come from Debian (cmake, pkg-config, gcc-arm-linux-gnueabihf, qemu-user); `.ci/run` installs
them and sets HUGTOT_REQUIRE_TOOLS=1, so that in CI a missing tool fails instead of skipping.
"""
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

import hugtot
from conftest import ROOT
from hugtot import PAPER_VEHICLE, ckit
from hugtot.vehicle import TESTED_RANGE

pytestmark = pytest.mark.ckit

MOVES = [(0.0, 40.0), (40.0, 0.0), (0.0, 3.0), (5.0, 5.0)]  # hold, ascent, peak, none


def need(*tools, install):
    missing = [t for t in tools if shutil.which(t) is None]
    if missing:
        msg = f"needs {', '.join(missing)}: install it with `apt-get install -y {install}` (Debian)"
        if os.environ.get("HUGTOT_REQUIRE_TOOLS") == "1":
            pytest.fail(msg + " (HUGTOT_REQUIRE_TOOLS=1: CI installs it)")
        pytest.skip(msg)


def cmake_build(source, build, *defines):
    """Configure and build with CMake; returns the build directory."""
    subprocess.run(["cmake", "-S", str(source), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release", *defines],
                   check=True, capture_output=True, text=True, timeout=120)
    subprocess.run(["cmake", "--build", str(build), "--parallel", "2"], check=True, capture_output=True, text=True,
                   timeout=300)
    return build


STRICT = "-DCMAKE_C_FLAGS=-Wall -Wextra -Werror -pedantic"


def run_example(exe, z_from, z_to, emulator=()):
    out = subprocess.run([*emulator, str(exe), repr(z_from), repr(z_to)], capture_output=True, text=True, timeout=60,
                         check=True).stdout
    comments = [ln for ln in out.splitlines() if ln.startswith("#")]
    rows = [ln for ln in out.splitlines() if ln and not ln.startswith("#")]
    assert rows[0] == "t_s,z_m,w_m_per_s,w_dot_m_per_s2,f_buoyancy_N,f_thrust_N"
    return comments, np.array([[float(x) for x in r.split(",")] for r in rows[1:]])


def assert_follows_the_python_planner(exe, emulator=()):
    """The example's 1 Hz rows are the Python plan (C backend) sampled at the same times, to the last bit."""
    for z_from, z_to in MOVES:
        comments, data = run_example(exe, z_from, z_to, emulator)
        traj = hugtot.plan(PAPER_VEHICLE, z_from, z_to, backend="c")
        assert f"t5 {traj.t5:.17g} s" in comments[1]
        t = data[:, 0]
        np.testing.assert_array_equal(t, np.arange(t.size, dtype=float))
        assert t[-1] >= traj.t5 > t[-1] - 1.0 or traj.t5 == 0.0  # one row per second until the arrival
        np.testing.assert_array_equal(data[:, 1:], np.column_stack(traj.sample(t)))


def test_example_builds_with_cmake_and_follows_the_python_planner(tmp_path):
    need("cmake", install="cmake")
    build = cmake_build(ROOT / "examples" / "c", tmp_path / "build", STRICT)
    assert_follows_the_python_planner(build / "hugtot_example")
    bad = subprocess.run([str(build / "hugtot_example"), "0", "1e308"], capture_output=True, text=True, timeout=10)
    assert bad.returncode == 2 and "11000" in bad.stderr and bad.stdout == ""
    # the controller example flies its simulated vehicle (heavier, draggier, a slower engine, a current) there
    for z_from, z_to in ((0.0, 40.0), (40.0, 10.0), (0.0, 1.0)):
        run = subprocess.run([str(build / "hugtot_controller_example"), str(z_from), str(z_to)], capture_output=True,
                             text=True, timeout=30)
        assert run.returncode == 0 and f"settled within 1 cm of {z_to:g} m" in run.stdout, run.stdout[-500:]


def test_installed_kit_through_find_package_and_pkg_config(tmp_path):
    need("cmake", "pkg-config", install="cmake pkg-config")
    prefix = tmp_path / "prefix"
    build = cmake_build(ROOT, tmp_path / "lib", STRICT)
    subprocess.run(["cmake", "--install", str(build), "--prefix", str(prefix)], check=True, capture_output=True,
                   timeout=60)
    installed = {p.relative_to(prefix).as_posix() for p in prefix.rglob("*") if p.is_file()}
    headers = {p.name for p in (ROOT / "generated" / "c").glob("*.h")}
    assert {f"include/{h}" for h in headers} <= installed
    libdir = next(p.parent for p in prefix.rglob("libhugtot.a"))
    for f in ("cmake/hugtot/hugtotConfig.cmake", "cmake/hugtot/hugtotConfigVersion.cmake",
              "cmake/hugtot/hugtotTargets.cmake", "pkgconfig/hugtot.pc"):
        assert (libdir / f).is_file(), f
    # find_package(hugtot CONFIG) gives hugtot::hugtot
    example = cmake_build(ROOT / "examples" / "c", tmp_path / "example", STRICT, "-DHUGTOT_USE_INSTALLED=ON",
                          f"-DCMAKE_PREFIX_PATH={prefix}")
    assert_follows_the_python_planner(example / "hugtot_example")
    # pkg-config: version, flags, and a plain compiler line that builds the example
    env = {**os.environ, "PKG_CONFIG_PATH": str(libdir / "pkgconfig")}
    pc = lambda *a: subprocess.run(["pkg-config", *a, "hugtot"], env=env, capture_output=True, text=True,  # noqa: E731
                                   check=True).stdout.split()
    assert pc("--modversion") == [hugtot.__version__]
    exe = tmp_path / "example_pc"
    subprocess.run(["gcc", "-std=c99", *pc("--cflags"), str(ROOT / "examples" / "c" / "main.c"), "-o", str(exe),
                    *pc("--libs")], check=True, capture_output=True, text=True, timeout=120)
    assert_follows_the_python_planner(exe)


def test_exported_kit_is_complete_and_builds(tmp_path):
    need("cmake", install="cmake")
    kit = tmp_path / "kit"
    written = ckit.export(kit)
    names = {p.relative_to(kit).as_posix() for p in written}
    generated = {p.name for p in (ROOT / "generated" / "c").iterdir() if p.suffix in (".c", ".h")}
    assert generated <= names  # every generated source and header, whatever their number
    assert {"CMakeLists.txt", "LICENSE", "cmake/hugtot.pc.in", "cmake/hugtotConfig.cmake.in",
            "examples/c/CMakeLists.txt", "examples/c/main.c"} <= names
    for name in generated:
        assert (kit / name).read_bytes() == (ROOT / "generated" / "c" / name).read_bytes()
    build = cmake_build(kit / "examples" / "c", tmp_path / "build", STRICT)
    assert_follows_the_python_planner(build / "hugtot_example")


def envelope_moves(n=1500, seed=13):
    """Vehicles and moves drawn log-uniformly over the whole tested range, both directions."""
    rng = np.random.default_rng(seed)
    lu = lambda lo, hi: np.exp(rng.uniform(math.log(lo), math.log(hi), n))  # noqa: E731
    a, b = lu(*TESTED_RANGE["a"]), lu(*TESTED_RANGE["b"])
    f_max = lu(*TESTED_RANGE["f_max"])
    f_min = -lu(-TESTED_RANGE["f_min"][1], -TESTED_RANGE["f_min"][0])
    c_up, c_down = f_max / lu(*TESTED_RANGE["ramp"]), f_max / lu(*TESTED_RANGE["ramp"])
    dist = lu(max(TESTED_RANGE["distance"][0], 1e-3), TESTED_RANGE["distance"][1])  # log-uniform: from 1 mm
    top = rng.uniform(0.0, 1.0, n) * (11000.0 - dist)  # both depths within 0..11000 m
    down = rng.random(n) < 0.5
    z0, z5 = np.where(down, top, top + dist), np.where(down, top + dist, top)
    rows = np.column_stack([a, b, f_max, f_min, c_up, c_down, z0, z5]).tolist()
    rows += [[*PAPER_VEHICLE.astuple(), z_from, z_to] for z_from, z_to in MOVES]
    return rows


def scaled_difference(host, target, vehicle):
    """Largest difference between two plan_table lines, each value relative to the scale of its kind."""
    h, g = host.split(), target.split()
    assert h[:3] == g[:3], (host, target)  # return code, regime, direction
    if h[0] != "0":
        return 0.0
    x, y = (np.array([float.fromhex(v) for v in s[3:]]) for s in (h, g))
    a, f_max, f_min = vehicle[0], vehicle[2], vehicle[3]
    force = max(f_max, -f_min)
    depth, time, speed = max(abs(x[0]), abs(x[1]), 1e-3), max(x[5], 1e-3), max(abs(x[9:12]).max(), 1e-12)
    plan_scale = [depth, depth, time, time, time, time, depth, depth, depth, speed, speed, speed, force]
    sample_scale = [depth, speed, force / a, force, force] * 5
    return float(np.max(np.abs(x - y) / np.array(plan_scale + sample_scale)))


def test_arm32_plans_match_the_host(tmp_path):
    """Cross-compiled for 32-bit ARM (hard float, static) and run under qemu-arm: the same return codes,
    regimes and directions, and every time, depth, velocity and force within 2e-15 of its scale, a few units
    in the last place (the two targets' libm differ in the last bit of a few functions; 5.8e-16 measured,
    in 7 of the 1,504 plans)."""
    need("cmake", "arm-linux-gnueabihf-gcc", "qemu-arm", install="cmake gcc-arm-linux-gnueabihf qemu-user")
    toolchain = ROOT / "cmake" / "toolchains" / "arm-linux-gnueabihf.cmake"
    arm = cmake_build(ROOT / "tests" / "c", tmp_path / "arm", f"-DCMAKE_TOOLCHAIN_FILE={toolchain}",
                      "-DCMAKE_EXE_LINKER_FLAGS=-static")
    host = cmake_build(ROOT / "tests" / "c", tmp_path / "host")
    moves = envelope_moves()
    text = "\n".join(" ".join(repr(float(v)) for v in m) for m in moves) + "\n"
    out = {}
    for name, cmd in (("host", [str(host / "plan_table")]), ("arm", ["qemu-arm", str(arm / "plan_table")])):
        out[name] = subprocess.run(cmd, input=text, capture_output=True, text=True, timeout=120,
                                   check=True).stdout.splitlines()
    assert len(out["host"]) == len(out["arm"]) == len(moves)
    assert sum(line.startswith("0 ") for line in out["host"]) == len(moves)  # every move of the range plans
    worst = max(scaled_difference(h, g, m) for h, g, m in zip(out["host"], out["arm"], moves))
    assert worst <= 2e-15, worst
    # and the example itself runs on the target
    example = cmake_build(ROOT / "examples" / "c", tmp_path / "arm_example", f"-DCMAKE_TOOLCHAIN_FILE={toolchain}",
                          "-DCMAKE_EXE_LINKER_FLAGS=-static")
    comments, data = run_example(example / "hugtot_example", 0.0, 40.0, emulator=("qemu-arm",))
    np.testing.assert_allclose(data[:, 1], hugtot.plan(PAPER_VEHICLE, 0.0, 40.0).sample(data[:, 0]).z, rtol=0,
                               atol=1e-12)
