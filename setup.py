"""setuptools hooks that pyproject.toml cannot declare: the cffi extension, the abi3 wheel tag, the C kit.

* cffi compiles generated/c/hugtot.c into hugtot._cbackend with the stable ABI (abi3), so the wheel is
  tagged cp311-abi3 and serves every CPython >= 3.11.
* build_py copies the C kit (sources, CMake files, example; layout in src/hugtot/ckit.py) into the
  package as hugtot/c/, for `hugtot export-c`.
"""
import importlib.util
import pathlib

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = pathlib.Path(__file__).resolve().parent


def _ckit():
    spec = importlib.util.spec_from_file_location("_hugtot_ckit", ROOT / "src" / "hugtot" / "ckit.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class build_py_with_c_kit(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads the kit from the source tree
        ckit = _ckit()
        dest = pathlib.Path(self.build_lib) / "hugtot" / ckit.PACKAGE_DIR
        for src, rel in ckit.repo_layout(ROOT):
            out = dest / rel
            out.parent.mkdir(parents=True, exist_ok=True)
            self.copy_file(str(src), str(out))


setup(
    cffi_modules=["src/hugtot/_build_cffi.py:ffibuilder"],
    cmdclass={"build_py": build_py_with_c_kit},
    options={"bdist_wheel": {"py_limited_api": "cp311"}},
)
