"""The C kit: the generated C99 planner with its CMake build and example, for firmware.

The wheel carries the kit in ``hugtot/c/`` (setup.py copies it there at build time with the layout
declared here); ``hugtot export-c DIR`` (``export()``) copies it out. In a source tree (an editable
install) the kit is read from the repository itself. The kit's layout, flat:

    hugtot.h, hugtot.c, ...    every *.h and *.c of generated/c (a glob: nothing is listed by hand)
    CMakeLists.txt, cmake/     the library target hugtot::hugtot, install rules, pkg-config file
    examples/c/                a firmware-style example with its own CMakeLists.txt
    LICENSE

This module imports nothing from hugtot, so that setup.py can load it by path before hugtot is built.
"""
from __future__ import annotations

import io
import pathlib
import shutil
import tarfile

#: where the kit sits inside the installed package
PACKAGE_DIR = "c"


def repo_layout(root) -> list[tuple[pathlib.Path, str]]:
    """(file in the source tree, path inside the kit) for every file of the kit, sorted by kit path."""
    root = pathlib.Path(root)
    pairs = [(p, p.name) for pattern in ("*.h", "*.c") for p in (root / "generated" / "c").glob(pattern)]
    pairs += [(root / name, name) for name in ("CMakeLists.txt", "LICENSE")]
    for folder in ("cmake", "examples/c"):
        pairs += [(p, p.relative_to(root).as_posix()) for p in (root / folder).rglob("*")
                  if p.is_file() and "build" not in p.relative_to(root).parts and p.suffix not in (".o", ".pyc")]
    return sorted(pairs, key=lambda pair: pair[1])


def _source_root() -> pathlib.Path | None:
    root = pathlib.Path(__file__).resolve().parents[2]
    return root if (root / "generated" / "c").is_dir() and (root / "CMakeLists.txt").is_file() else None


def files() -> list[tuple[pathlib.Path, str]]:
    """The kit as shipped in the installed package, else as found in the source tree."""
    shipped = pathlib.Path(__file__).resolve().parent / PACKAGE_DIR
    if (shipped / "CMakeLists.txt").is_file():
        return sorted(((p, p.relative_to(shipped).as_posix()) for p in shipped.rglob("*") if p.is_file()),
                      key=lambda pair: pair[1])
    root = _source_root()
    if root is None:
        raise FileNotFoundError("the C kit is missing from this installation of hugtot (reinstall the wheel)")
    return repo_layout(root)


def export(dest) -> list[pathlib.Path]:
    """Copy the kit into the directory ``dest`` (created if needed; the kit's own files are overwritten)."""
    dest = pathlib.Path(dest)
    if dest.exists() and not dest.is_dir():
        raise NotADirectoryError(f"export-c: {dest} exists and is not a directory")
    written = []
    for src, rel in files():
        out = dest / rel
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, out)
        written.append(out)
    return written


def write_tar(stream) -> list[str]:
    """Write the kit as an uncompressed tar archive to a binary stream (``export-c -``); returns the names."""
    buf = io.BytesIO()
    names = []
    with tarfile.open(fileobj=buf, mode="w", format=tarfile.PAX_FORMAT) as tar:
        for src, rel in files():
            info = tar.gettarinfo(str(src), arcname=rel)
            info.uid = info.gid = 0
            info.uname = info.gname = ""
            info.mtime = 0  # the same bytes for the same kit
            with open(src, "rb") as fh:
                tar.addfile(info, fh)
            names.append(rel)
    stream.write(buf.getvalue())
    stream.flush()
    return names
