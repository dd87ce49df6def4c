"""Compile the audit with pdflatex and read its log: errors, overfull boxes, page count.

pdflatex runs until the cross-references settle (at most MAX_RUNS). A LaTeX error or an
overfull box wider than OVERFULL_PT fails the build, so text never prints over a margin or a
column unnoticed.
"""
from __future__ import annotations

import dataclasses
import os
import pathlib
import re
import shutil
import subprocess

MAX_RUNS = 4
OVERFULL_PT = 5.0
INSTALL_HINT = ("pdflatex not found: install TeX Live (Debian/Ubuntu: apt-get install texlive-latex-base "
                "texlive-latex-recommended texlive-latex-extra; macOS: MacTeX; elsewhere https://tug.org/texlive/)")
_OVERFULL = re.compile(r"^Overfull \\([hv])box \((\d+(?:\.\d+)?)pt too (?:wide|high)\)(.*)$")
_RERUN = re.compile(r"Rerun to get|Label\(s\) may have changed|Rerun LaTeX")
_PAGES = re.compile(r"Output written on .*? \((\d+) pages?")


class AuditBuildError(RuntimeError):
    """pdflatex failed, or the layout broke a margin by more than OVERFULL_PT."""


@dataclasses.dataclass
class Report:
    pdf: pathlib.Path
    runs: int
    pages: int
    overfull: list  # (kind 'h'/'v', points, where) of every overfull box
    errors: list

    @property
    def worst_overfull(self) -> float:
        return max((pt for _, pt, _ in self.overfull), default=0.0)


def pdflatex() -> str | None:
    return shutil.which("pdflatex")


def read_log(text: str) -> tuple[list, list, int, bool]:
    """(errors, overfull boxes, pages, rerun requested) from a pdflatex log."""
    errors, overfull = [], []
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("! ") or re.match(r"^[^\s:]+\.tex:\d+: ", line):
            errors.append(" ".join(lines[i:i + 3]))
        m = _OVERFULL.match(line)
        if m:
            overfull.append((m.group(1), float(m.group(2)), m.group(3).strip()))
    pages = _PAGES.search(text.replace("\n", ""))
    return errors, overfull, int(pages.group(1)) if pages else 0, bool(_RERUN.search(text))


def compile_pdf(tex: pathlib.Path, max_overfull: float = OVERFULL_PT) -> Report:
    """Run pdflatex on ``tex`` in its directory until stable; raise AuditBuildError on an error or bad box."""
    exe = pdflatex()
    if exe is None:
        raise AuditBuildError(INSTALL_HINT)
    tex = pathlib.Path(tex).resolve()
    env = dict(os.environ, SOURCE_DATE_EPOCH="0", FORCE_SOURCE_DATE="1")  # reproducible PDF metadata
    log = tex.with_suffix(".log")
    for run in range(1, MAX_RUNS + 1):
        proc = subprocess.run([exe, "-interaction=nonstopmode", "-halt-on-error", "-file-line-error", tex.name],
                              cwd=tex.parent, capture_output=True, text=True, errors="replace", env=env, timeout=300)
        text = log.read_text(errors="replace") if log.exists() else proc.stdout
        errors, overfull, pages, rerun = read_log(text)
        if proc.returncode != 0 or errors:
            raise AuditBuildError(f"pdflatex failed on {tex} (run {run}): " + ("; ".join(errors[:3]) or proc.stdout[-800:]))
        if not rerun:
            break
    report = Report(tex.with_suffix(".pdf"), run, pages, overfull, errors)
    bad = [(k, pt, where) for k, pt, where in overfull if pt > max_overfull]
    if bad:
        raise AuditBuildError(f"{len(bad)} overfull boxes wider than {max_overfull} pt in {tex}: "
                              + "; ".join(f"{k}box {pt} pt {where}" for k, pt, where in bad[:5]))
    return report
