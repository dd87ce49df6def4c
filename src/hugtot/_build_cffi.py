"""cffi build script: compiles generated/c/hugtot.c (the generated planner and controller) and the closed-loop
simulator src/hugtot/csrc/hugtot_sim.c into hugtot._cbackend (API mode, no compiler at import)."""
import pathlib
import re

from cffi import FFI

ROOT = pathlib.Path(__file__).resolve().parents[2]
HEADER = ROOT / "generated" / "c" / "hugtot.h"
SIM_HEADER = ROOT / "src" / "hugtot" / "csrc" / "hugtot_sim.h"


def declarations(header: str, constants: bool = False) -> str:
    """The typedefs and prototypes of a header, for cffi's cdef (which takes no preprocessor); with constants,
    its integer #defines too, as `#define NAME ...`, and arrays sized by them as `[...]` (cffi reads both from
    the compiled code)."""
    text = re.sub(r"/\*.*?\*/", "", header, flags=re.S)
    if constants:
        text = re.sub(r"\[[A-Z_][A-Z0-9_]*\]", "[...]", text)
    keep = []
    for ln in text.splitlines():
        define = re.match(r"\s*#define\s+(\w+)\s+\(?-?\d+L?\)?\s*$", ln)
        if constants and define:
            keep.append(f"#define {define.group(1)} ...")
        elif ln.strip() and not ln.lstrip().startswith("#") and ln.strip() not in ('extern "C" {', "}"):
            keep.append(ln)
    return "\n".join(keep) + "\n"


ffibuilder = FFI()
ffibuilder.cdef(declarations(HEADER.read_text()) + declarations(SIM_HEADER.read_text(), constants=True))
ffibuilder.set_source(
    "hugtot._cbackend",
    '#include "hugtot.h"\n#include "hugtot_sim.h"\n',
    # relative to the project root, where setuptools runs the build
    sources=["generated/c/hugtot.c", "src/hugtot/csrc/hugtot_sim.c"],
    include_dirs=["generated/c", "src/hugtot/csrc"],
    libraries=["m"],
    extra_compile_args=["-std=c99", "-O2"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
