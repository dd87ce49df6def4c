"""The audit a reviewer signs: printed from the checked objects, compiled without layout faults, evidence complete."""
import functools
import re

import pytest
import sympy as sp

from derivations import __main__ as cli
from derivations import audit, audit_numbers, brake, common, errata, pdf, pipeline
from derivations.common import DerivationError
from derivations.latex import tex

NEEDS_PDFLATEX = pytest.mark.skipif(
    pdf.pdflatex() is None,
    reason="pdflatex is not installed: apt-get install texlive-latex-base texlive-latex-recommended "
           "texlive-latex-extra (Debian/Ubuntu), or MacTeX / TeX Live elsewhere")


@pytest.fixture(scope="module")
def derived():
    return pipeline.derive_all()


@pytest.fixture(scope="module")
def built(derived, tmp_path_factory):
    """The whole audit, built once: .tex, figure and (where pdflatex exists) the PDF."""
    out = tmp_path_factory.mktemp("audit") / "derivations.tex"
    return audit.build(out, pdf=pdf.pdflatex() is not None)


@NEEDS_PDFLATEX
def test_audit_compiles_without_errors_or_overfull_boxes(built):
    rep = built["pdf"]
    assert rep is not None and rep.pdf.exists() and rep.pdf.stat().st_size > 50_000
    assert rep.pages >= 10
    assert rep.worst_overfull <= pdf.OVERFULL_PT
    assert rep.runs <= pdf.MAX_RUNS
    log = rep.pdf.with_suffix(".log").read_text(errors="replace")
    errors, overfull, pages, rerun = pdf.read_log(log)
    assert not errors and not rerun and pages == rep.pages


@NEEDS_PDFLATEX
def test_overfull_box_wider_than_the_limit_fails_the_build(tmp_path):
    tex_file = tmp_path / "wide.tex"
    tex_file.write_text("\\documentclass{article}\\begin{document}\n"
                        "\\noindent\\hbox to 1.2\\textwidth{wide}\n\\end{document}\n")
    with pytest.raises(pdf.AuditBuildError, match="overfull"):
        pdf.compile_pdf(tex_file)
    narrow = tmp_path / "narrow.tex"
    narrow.write_text("\\documentclass{article}\\begin{document}\n"
                      "\\noindent\\hbox to \\dimexpr\\textwidth+3pt\\relax{almost}\n\\end{document}\n")
    rep = pdf.compile_pdf(narrow)  # 3 pt over the margin is below the 5 pt limit
    assert 0 < rep.worst_overfull <= pdf.OVERFULL_PT


@NEEDS_PDFLATEX
def test_latex_error_fails_the_build(tmp_path):
    bad = tmp_path / "bad.tex"
    bad.write_text("\\documentclass{article}\\begin{document}$\\frac{1}$\\end{document}\n")
    with pytest.raises(pdf.AuditBuildError, match="pdflatex failed"):
        pdf.compile_pdf(bad)


def test_log_reader_sees_boxes_errors_and_reruns():
    log = ("Overfull \\hbox (12.5pt too wide) in paragraph at lines 3--4\n"
           "Overfull \\vbox (1.0pt too high) has occurred while \\output is active\n"
           "! Undefined control sequence.\nl.7 \\foo\n\n"
           "LaTeX Warning: Label(s) may have changed. Rerun to get cross-references right.\n"
           "Output written on x.pdf (3 pages, 1234 bytes).\n")
    errors, overfull, pages, rerun = pdf.read_log(log)
    assert [(k, pt) for k, pt, _ in overfull] == [("h", 12.5), ("v", 1.0)]
    assert len(errors) == 1 and "Undefined control sequence" in errors[0]
    assert pages == 3 and rerun


def test_every_formula_is_printed_from_a_checked_object(built):
    """Each result paragraph prints its objects through the printer, and every result is supported by checks."""
    text = built["tex"].read_text()
    sections = {c.section for c in common.ledger()}
    for res in common.registry():
        assert res.key in sections, f"{res.key} prints results that no check supports"
        for eq in res.solution + res.constants:
            if isinstance(eq, str):
                continue
            assert tex(eq, bare=res.bare) in text, (res.key, eq)


def test_erratum_5_prints_the_n0_dependence_the_check_computes(derived):
    e5 = next(e for e in derived["errata"] if e.number == 5)
    a, b = common.a, common.b
    n0, beta, l1, l2, z4 = sp.symbols("n_0 beta l_1 l_2 z_4", positive=True)
    z3_printed = a / b * sp.log(n0 * l1 + beta * n0 * l2) + z4 - sp.log(n0)
    slope = sp.simplify(n0 * sp.diff(z3_printed, n0))
    assert sp.simplify(slope - (a / b - 1)) == 0
    assert tex(slope) in e5.effect  # the printed factor is the computed one, (a/b - 1), not (1 - a/b)


def test_evidence_appendix_counts_every_check_and_all_passed(built):
    text = built["tex"].read_text()
    n = len(common.ledger())
    assert f"{n} checks, all passed." in text
    assert all(c.passed for c in common.ledger())
    groups = re.findall(r"\\textbf\{\d+\. .*?\} \((\d+) checks\)", text)
    assert sum(int(g) for g in groups) == n


def test_a_failed_check_fails_the_audit(monkeypatch):
    """A wrong brake rate (twice k_t) makes its substitution check fail, and the audit refuses to build."""
    monkeypatch.setattr(pipeline, "derive_all", functools.lru_cache(maxsize=None)(pipeline.derive_all.__wrapped__))
    Vt, kt = brake.brake_constants()
    monkeypatch.setattr(brake, "brake_constants", lambda: (Vt, 2 * kt))
    with pytest.raises(DerivationError, match="brake|substitution"):
        audit.document()


def test_a_recorded_failure_fails_the_evidence_appendix():
    bad = common.Check("brake", "a residual above its tolerance", "oracle", 1e-3, 1e-20, 4)
    with pytest.raises(DerivationError, match="checks failed"):
        audit.evidence_appendix([("Segment 5", "brake", [bad])])


def test_a_symbol_no_paragraph_defines_fails_the_audit(derived):
    res = common.Result("demo", "A result with an undefined symbol", solution=((sp.Symbol("y_defined"), 2 * sp.Symbol("q_undefined")),))
    problems = []
    audit.paragraph(res, [], set(), {}, problems, 1)
    assert problems and tex(sp.Symbol("q_undefined")) in problems[0]


def test_paper_case_is_computed_and_matches_the_printed_digits(derived):
    case = audit_numbers.paper_case()
    cols = {c.title: c for c in case["columns"]}
    recipe = cols["paper's recipe, computed"].values
    for key, printed in audit_numbers.PRINTED.items():
        assert round(recipe[key], 4) == printed, key
    plan, exact = cols["hugtot plan (float64)"].values, case["exact"]
    for key in ("t3", "t5", "z3", "w4"):
        assert abs(plan[key] - float(exact[key])) < 1e-9, key
    # the 30-digit Taylor integration under the exact plan's t3 stops at the target, the paper's 2.9 cm past it
    assert abs(float(case["follow"]["exact"]["z_stop"]) - 40) < 1e-20
    assert 0.02 < float(case["follow"]["paper"]["z_stop"]) - 40 < 0.04


def test_missing_casadi_leaves_a_column_that_says_why(monkeypatch):
    from hugtot import verify
    from hugtot.errors import ParameterError

    def no_casadi(*args, **kwargs):
        raise ParameterError("verify", "used with CasADi installed (pip install 'hugtot[verify]')")

    monkeypatch.setattr(verify, "solve", no_casadi)
    col = audit_numbers.casadi_column(100)
    assert col.values == {} and "not computed" in col.note and "CasADi" in col.note


def test_without_pdflatex_the_audit_writes_the_tex_and_says_what_to_install(derived, monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(pdf, "pdflatex", lambda: None)
    code = cli._audit(audit, tmp_path / "derivations.tex", pdf=True)
    out = capsys.readouterr().out
    assert code == 0
    assert (tmp_path / "derivations.tex").read_text().startswith(r"\documentclass")
    assert not (tmp_path / "derivations.pdf").exists()
    assert "skipped the PDF" in out and "texlive-latex-base" in out


def test_prose_escapes_plain_text_comparisons():
    from derivations.latex import prose
    assert prose("z5 >= 3 and x <= 1") == r"z5 \textgreater{}= 3 and x \textless{}= 1"
    assert prose("$w^2$ and w_1") == r"$w^2$ and w\_1"
    assert errata.e8_fmin3().confirmed
