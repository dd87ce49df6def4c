"""cffi build script: compiles generated/c/hugtot.c into hugtot._cbackend (API mode, no compiler at import)."""
import pathlib
import re

from cffi import FFI

HEADER = pathlib.Path(__file__).resolve().parents[2] / "generated" / "c" / "hugtot.h"


def declarations(header: str) -> str:
    """The typedefs and prototypes of the generated header, for cffi's cdef (which takes no preprocessor)."""
    text = re.sub(r"/\*.*?\*/", "", header, flags=re.S)
    keep = [ln for ln in text.splitlines()
            if ln.strip() and not ln.lstrip().startswith("#") and ln.strip() not in ('extern "C" {', "}")]
    return "\n".join(keep) + "\n"


ffibuilder = FFI()
ffibuilder.cdef(declarations(HEADER.read_text()))
ffibuilder.set_source(
    "hugtot._cbackend",
    '#include "hugtot.h"\n',
    # relative to the project root, where setuptools runs the build
    sources=["generated/c/hugtot.c"],
    include_dirs=["generated/c"],
    libraries=["m"],
    extra_compile_args=["-std=c99", "-O2"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
