"""Helpers to compile the generated C in the tests: strict flags, sanitizers, a block driver."""
from __future__ import annotations

import ctypes
import pathlib
import shutil
import subprocess

import hugtot_gen

from conftest import ROOT

C_DIR = ROOT / "generated" / "c"
STRICT = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g", "-O1"]


def gcc() -> str:
    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:  # pragma: no cover - the brief guarantees gcc
        raise RuntimeError("no C compiler")
    return cc


def compile_shared(out: pathlib.Path) -> pathlib.Path:
    lib = out / "libhugtot.so"
    subprocess.run([gcc(), *STRICT, "-fPIC", "-shared", str(C_DIR / "hugtot.c"), "-o", str(lib), "-lm"], check=True,
                   capture_output=True, text=True)
    return lib


def _struct(name, layout):
    """A ctypes struct of a generated layout (hugtot_gen, declared once in derivations/layouts.py)."""
    kinds = {"i4": ctypes.c_int, "f8": ctypes.c_double}
    dtype, c_names = getattr(hugtot_gen, f"{layout}_DTYPE"), getattr(hugtot_gen, f"{layout}_C_FIELDS")
    return type(name, (ctypes.Structure,), {"_fields_": [(n, kinds[dtype[k].str[1:]]) for n, k in zip(c_names, dtype.names)]})


Vehicle = _struct("Vehicle", "VEHICLE")
Trajectory = _struct("Trajectory", "TRAJECTORY")
State = _struct("State", "STATE")
Gains = _struct("Gains", "GAINS")


def load(lib: pathlib.Path):
    h = ctypes.CDLL(str(lib))
    h.hugtot_plan.argtypes = [ctypes.POINTER(Vehicle), ctypes.c_double, ctypes.c_double, ctypes.POINTER(Trajectory)]
    h.hugtot_plan.restype = ctypes.c_int
    h.hugtot_sample.argtypes = [ctypes.POINTER(Vehicle), ctypes.POINTER(Trajectory), ctypes.c_double,
                                ctypes.POINTER(State)]
    h.hugtot_sample.restype = ctypes.c_int
    h.hugtot_smc_force.argtypes = [ctypes.POINTER(Vehicle), ctypes.POINTER(Gains), ctypes.POINTER(State),
                                   ctypes.c_double, ctypes.c_double]
    h.hugtot_smc_force.restype = ctypes.c_double
    h.hugtot_strerror.argtypes = [ctypes.c_int]
    h.hugtot_strerror.restype = ctypes.c_char_p
    return h


def block_driver_source(printed_blocks) -> str:
    """A C program that includes hugtot.c and evaluates any block: stdin lines 'index arg...' -> outputs."""
    lines = ['#include "hugtot.c"', "#include <stdio.h>", "int main(void) {", "    int k;",
             "    while (scanf(\"%d\", &k) == 1) {", "        double in[32], out[16]; int i;"]
    for idx, b in enumerate(printed_blocks):
        n_in, n_out = len(b.args), len(b.outputs)
        lines.append(f"        if (k == {idx}) {{")
        lines.append(f"            for (i = 0; i < {n_in}; ++i) if (scanf(\"%lf\", &in[i]) != 1) return 3;")
        args = ", ".join(f"in[{i}]" for i in range(n_in))
        if n_out == 1:
            lines.append(f"            out[0] = {b.name}({args});")
        else:
            outs = ", ".join(f"&out[{i}]" for i in range(n_out))
            lines.append(f"            {b.name}({args}, {outs});")
        lines.append(f"            for (i = 0; i < {n_out}; ++i) printf(\"%.17g \", out[i]);")
        lines.append("            printf(\"\\n\");")
        lines.append("        }")
    lines += ["    }", "    return 0;", "}"]
    return "\n".join(lines) + "\n"


def compile_driver(source: str, out: pathlib.Path, sanitize: bool) -> pathlib.Path:
    src = out / "driver.c"
    src.write_text(source)
    exe = out / ("driver_san" if sanitize else "driver")
    flags = SANITIZE if sanitize else ["-O2"]
    subprocess.run([gcc(), "-std=c99", *flags, "-I", str(C_DIR), str(src), "-o", str(exe), "-lm"], check=True,
                   capture_output=True, text=True)
    return exe
