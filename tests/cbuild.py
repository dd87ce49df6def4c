"""Helpers to compile the generated C in the tests: strict flags, sanitizers, a block driver."""
from __future__ import annotations

import ctypes
import pathlib
import shutil
import subprocess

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


class Vehicle(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("a", "b", "f_max", "f_min", "c_up", "c_down")]


class Trajectory(ctypes.Structure):
    _fields_ = [("regime", ctypes.c_int), ("direction", ctypes.c_int)] + [
        (n, ctypes.c_double) for n in ("z0", "z5", "t1", "t3", "t4", "t5", "z1", "z3", "z4", "w1", "w3", "w4",
                                       "peak_force")]


class State(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("z", "w", "w_dot", "f_buoyancy", "f_thrust")]


class Gains(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("lambda", "phi", "D", "eta")]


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
