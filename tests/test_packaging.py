"""The package builds the standard way: `python -m build` makes the sdist, then the wheel from the unpacked
sdist (so the sdist is complete); the wheel is abi3, carries the C kit, and installs into a fresh venv where
`hugtot plan` plans the paper's move and `hugtot export-c` copies the kit out. Runs in CI (about a minute)."""
import json
import pathlib
import subprocess
import sys
import tarfile
import tomllib
import zipfile

import pytest

import hugtot
from conftest import ROOT

pytestmark = pytest.mark.packaging


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    pytest.importorskip("build", reason="needs the 'build' package (pip install build; in hugtot[test])")
    out = tmp_path_factory.mktemp("dist")
    r = subprocess.run([sys.executable, "-m", "build", "--outdir", str(out), str(ROOT)], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return out


def test_pyproject_states_what_is_true():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert meta["requires-python"] == ">=3.11"  # tomllib and math.cbrt are used
    assert meta["license"] == "MIT" and (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert "hugtot developers" in (ROOT / "LICENSE").read_text()
    assert meta["version"] == hugtot.__version__  # one version: the C kit's CMake reads the header's, checked
    header = (ROOT / "generated" / "c" / "hugtot.h").read_text()  # by pkg-config --modversion in test_ckit
    if "HUGTOT_VERSION" in header:
        assert f'#define HUGTOT_VERSION "{hugtot.__version__}"' in header


def test_sdist_is_the_whole_source(dist):
    sdist = next(dist.glob("hugtot-*.tar.gz"))
    with tarfile.open(sdist) as tar:
        names = {n.split("/", 1)[1] for n in tar.getnames() if "/" in n}
    for p in (ROOT / "generated" / "c").iterdir():
        assert f"generated/c/{p.name}" in names
    for f in ("LICENSE", "CMakeLists.txt", "cmake/hugtot.pc.in", "examples/c/main.c", "examples/vehicles/paper.toml",
              "setup.py", "src/hugtot/_build_cffi.py", "derivations/__init__.py", "derivations/specs.py",
              "templates/c/hugtot.h.jinja"):
        assert f in names, f


def test_wheel_is_abi3_and_carries_the_c_kit(dist):
    wheel = next(dist.glob("hugtot-*.whl"))
    assert "-cp311-abi3-" in wheel.name, wheel.name
    with zipfile.ZipFile(wheel) as zf:
        names = set(zf.namelist())
        metadata = zf.read(f"hugtot-{hugtot.__version__}.dist-info/METADATA").decode()
    assert any(n.startswith("hugtot/_cbackend.abi3") for n in names)
    for p in (ROOT / "generated" / "c").iterdir():
        if p.suffix in (".c", ".h"):
            assert f"hugtot/c/{p.name}" in names
    assert {"hugtot/c/CMakeLists.txt", "hugtot/c/examples/c/main.c", "hugtot/c/LICENSE"} <= names
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    assert "Requires-Python: >=3.11" in metadata


def test_wheel_installs_in_a_fresh_venv_and_plans(dist, tmp_path):
    wheel = next(dist.glob("hugtot-*.whl"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300)
    pip = subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", str(wheel)],
                         capture_output=True, text=True, timeout=600)
    assert pip.returncode == 0, pip.stderr[-3000:]
    exe = venv / "bin" / "hugtot"
    r = subprocess.run([str(exe), "plan", "--from", "0", "--to", "40", "--json", "--backend", "c"], capture_output=True,
                       text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["t5"] == hugtot.plan(hugtot.PAPER_VEHICLE, 0.0, 40.0, backend="c").t5
    where = subprocess.run([str(venv / "bin" / "python"), "-c", "import hugtot; print(hugtot.__file__)"],
                           capture_output=True, text=True, timeout=60, cwd=tmp_path).stdout.strip()
    assert pathlib.Path(where).is_relative_to(venv)  # the installed copy, not this source tree
    kit = tmp_path / "kit"
    r = subprocess.run([str(exe), "export-c", str(kit), "--json"], capture_output=True, text=True, timeout=120,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    files = json.loads(r.stdout)["files"]
    for p in (ROOT / "generated" / "c").iterdir():
        if p.suffix in (".c", ".h"):
            assert p.name in files and (kit / p.name).read_bytes() == p.read_bytes()
    assert "CMakeLists.txt" in files and "examples/c/CMakeLists.txt" in files
