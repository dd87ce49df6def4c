"""The LaTeX audit: every derived result beside the paper equation it replaces, the paper case, the errata,
and the evidence (every check with its residual and tolerance).

Every formula is printed by :func:`derivations.latex.tex` from the SymPy object the derivation checked;
every number is computed when the audit is built. The build fails if a check fails, if a printed
formula uses a symbol no paragraph has defined, or (when compiled) on a LaTeX error or an overfull box.
"""
from __future__ import annotations

import pathlib
import re

import sympy as sp
from sympy.core.function import AppliedUndef

from . import audit_numbers, common, pipeline
from .common import DerivationError
from .latex import UPRIGHT, number, prose, tex

#: Kept for the tests and the command line: the paper's printed values (Sec. 6.1).
PRINTED = audit_numbers.PRINTED

#: (title, what the section is about, result keys in reading order)
SECTIONS = (
    ("The model", "The heave dynamics every segment solves, and its symbols.", ("model",)),
    ("Ramps: Airy's equation", "Segments 1 and 4 ramp the buoyancy force at a constant rate. Their Riccati "
     "equation is linear in disguise, and in the ramp's own scales it is Airy's equation.",
     ("ramp.riccati", "ramp.airy", "ramp.state", "ramp.recurrence", "ramp.maclaurin", "ramp.paper_series",
      "ramp.asymptotic", "ramp.kernels")),
    ("The five segments", "The policy, in order: ramp up, hold, ramp down to neutral buoyancy, brake with the "
     "thruster. Each paragraph states the segment's ODE and boundary conditions, then its solution.",
     ("ramp.rest", "hold.solution", "hold.constants", "hold.log_cosh", "ramp.through", "brake", "ramp.general",
      "ramp.exponent_gap")),
    ("Junctions", "Everything after $t_3$ depends only on $w_3$, so each regime has one unknown, fixed by one "
     "equation.", ("junction.partials", "junction.hold", "junction.hold_guess", "junction.hold_bracket",
      "junction.peak")),
    ("Sliding mode controller", "The tracking law of the paper's Sec. 5.", ("smc.law",)),
    ("The online controller", "The laws of the controller that replans from the measured state every step, for "
     "rate-limited actuators, model errors and currents (the paper's future work, its Sec. 7).",
     ("control.hold", "control.hold_rate", "control.observer", "control.fit", "control.fit_model", "control.stop", "control.fade",
      "control.reach", "control.slow", "control.swell", "control.brake_time")),
    ("The paper's recipe", "The paper's own method, computed as it prints it (with the corrections listed), so "
     "that its approximations can be measured.", ("paper.recipe", "paper.segments")),
)

#: The emitted blocks (derivations/specs.py) that use each result. A name missing from specs fails the build;
#: an emitted block missing here is listed in the audit as not linked.
EMITTED = {
    "ramp.airy": ("ramp_scales",), "ramp.recurrence": ("taylor_step",),
    "ramp.maclaurin": ("airy_series", "airy_series_short", "series_gap"),
    "ramp.asymptotic": ("airy_asymptotic_args", "airy_asymptotic", "fg_from_airy"),
    "ramp.kernels": ("bi_from_series", "ai_gap", "bi_gap"), "ramp.rest": ("ramp_rest",),
    "ramp.through": ("ramp_through", "ramp_down_coeffs", "ramp_down_state"), "ramp.general": ("ramp_state", "series_state"),
    "ramp.exponent_gap": ("exponent_gap",),
    "ramp.exponent_gap": ("exponent_gap",),
    "hold.solution": ("hold_args", "hold_state"), "hold.log_cosh": ("hold_trig_small", "hold_trig_large"),
    "brake": ("brake_stop", "brake_state", "brake_time"),
    "junction.hold": ("move_constants", "hold_args_k", "hold_residual"), "junction.hold_guess": ("hold_guess",),
    "junction.hold_bracket": ("hold_bracket",),
    "junction.peak": ("peak_lengths", "peak_distance"), "smc.law": ("smc_force",),
    "control.stop": ("stop_force",), "control.hold": ("hold_thrust",), "control.observer": ("observer_step",),
    "control.fit": ("fit_update", "fit_solve"), "control.fit_model": ("fit_model", "fit_errors"),
    "control.hold_rate": ("hold_rate_bounds",),
    "control.fade": ("engine_fade",), "control.reach": ("engine_reach",),
    "control.slow": ("brake_speed",), "control.swell": ("swell_bound",), "control.brake_time": ("brake_time_lo",), "paper.recipe": ("paper_recipe",),
    "paper.segments": tuple(f"paper_seg{i}" for i in range(1, 6)),
}

METHOD = {"symbolic": "symbolic", "oracle": "30-digit oracle", "bound": "bound", "refutes": "refutes the paper",
          "confirms": "confirms"}


# --------------------------------------------------------------------------- symbols and their definitions
def _keys(obj) -> set[str]:
    """The printed names an object uses: its free symbols, indexed bases and unknown functions."""
    if isinstance(obj, tuple):
        return set().union(*(_keys(o) for o in obj)) if obj else set()
    if isinstance(obj, str) or not isinstance(obj, sp.Basic):
        return set()
    out = set()
    for s in obj.free_symbols:
        if isinstance(s, sp.Symbol):
            out.add(tex(s))
        elif isinstance(s, sp.Indexed):
            out.add(tex(s.base.label))
    for f in obj.atoms(AppliedUndef):
        out.add(tex(sp.Symbol(f.func.__name__)) if f.func.__name__ not in UPRIGHT else UPRIGHT[f.func.__name__])
    return out


def _defines(lhs) -> set[str]:
    """What the left side of an equation defines: a symbol, a function, an indexed name."""
    if isinstance(lhs, sp.Symbol):
        return {tex(lhs)}
    if isinstance(lhs, AppliedUndef):
        return _keys(lhs) - _keys(lhs.args)
    if isinstance(lhs, sp.Indexed):
        return {tex(lhs.base.label)}
    return set()


def _lhs(eq):
    return eq[0] if isinstance(eq, tuple) else eq.lhs if isinstance(eq, sp.Eq) else None


def _symbol_keys(entry) -> set[str]:
    syms = entry if isinstance(entry, tuple) else (entry,)
    out = set()
    for s in syms:
        out |= _keys(s) if not isinstance(s, sp.Symbol) else {tex(s)}
        if isinstance(s, AppliedUndef):
            out -= _keys(s.args) - _defines(s)
    return out


# --------------------------------------------------------------------------- one paragraph per result
#: Above this many visible characters an equation is set by breqn, which breaks it across lines.
LONG = 95


def _width(latex: str) -> int:
    """A rough count of the characters a formula shows (commands, braces and scripts removed)."""
    return len(re.sub(r"\\(left|right|frac|mathrm|operatorname|sqrt|ln|cdot)|\\[a-zA-Z]+|[{}^_ ]", "", latex))


def _display(eqs, bare) -> list[str]:
    """Equations, short ones gathered (one per line), long ones set by breqn."""
    out, short = [], []

    def flush():
        if short:
            out.append(r"\begin{gather*}" + r"\\ ".join(short) + r"\end{gather*}")
            short.clear()
    for e in eqs:
        if isinstance(e, str):  # a heading inside a list of equations
            flush()
            out.append(r"\par\noindent " + prose(e))
            continue
        body = tex(e, bare=bare)
        if _width(body) > LONG:
            flush()
            out.append(r"\begin{dmath*}" + body + r"\end{dmath*}")
        else:
            short.append(body)
    flush()
    return out


def _inline_list(eqs, bare) -> str:
    """Short equations (boundary conditions) on one displayed line."""
    return r"\[" + r",\qquad ".join(tex(e, bare=bare) for e in eqs) + r"\]"


def _symbols_text(res: common.Result) -> str:
    items = []
    for entry, meaning in res.symbols:
        syms = entry if isinstance(entry, tuple) else (entry,)
        names = ", ".join(f"${tex(s, bare=res.bare)}$" for s in syms)
        items.append(f"{names}: {prose(meaning)}")
    return "; ".join(items) + "."


def check_summary(checks: list[common.Check]) -> str:
    """One sentence per kind of check: how many, the worst residual at 30 digits, the tolerance."""
    if not checks:
        return ""
    parts = []
    sym = [c for c in checks if c.method == "symbolic"]
    if sym:
        ev = [c for c in sym if c.residual is not None]
        worst = max((c.residual for c in ev), default=0.0)
        parts.append(f"{len(sym)} symbolic {'check' if len(sym) == 1 else 'checks'}, each reduced to exactly 0; "
                     f"unreduced, at {common.DPS} digits at {common.SYMBOLIC_POINTS} seeded points, the worst relative "
                     f"residual is ${number(worst)}$ (tolerance ${number(common.SYMBOLIC_TOL)}$)"
                     + ("" if len(ev) == len(sym) else f"; {len(sym) - len(ev)} not evaluable numerically"))
    for kind, label in (("oracle", "30-digit oracle"), ("bound", "bound")):
        cs = [c for c in checks if c.method == kind]
        if len(cs) > 2:  # many of a kind: the one closest to its tolerance
            c = max(cs, key=lambda c_: c_.residual / c_.tol)
            parts.append(f"{len(cs)} {label}s, the closest to its tolerance: {c.what}, "
                         f"${number(c.residual)}\\le {number(c.tol)}$")
            continue
        for c in cs:
            parts.append(f"{label}: {c.what}, ${number(c.residual)}\\le {number(c.tol)}$")
    return "Checks: " + "; ".join(parts) + "."


def paragraph(res: common.Result, checks: list[common.Check], defined: set[str], blocks: dict,
              problems: list, group: int) -> list[str]:
    """The LaTeX of one result; adds what it defines to ``defined``, and any undefined symbol to ``problems``."""
    new = set()
    for entry, _ in res.symbols:
        new |= _symbol_keys(entry)
    for eq in res.solution + res.constants:
        new |= _defines(_lhs(eq))
    used = _keys(res.ode) | _keys(res.conditions) | _keys(res.solution) | _keys(res.constants)
    missing = sorted(used - defined - new)
    if missing:
        problems.append(f"result {res.key} prints symbols no paragraph defines: {missing}")
    defined |= new
    out = [rf"\subsection{{{prose(res.title)}}}\label{{res:{res.key}}}",
           r"\noindent\textit{" + (f"Paper: eqs.~{res.paper}." if res.paper else "Not in the paper.") + "}"]
    if res.symbols:
        out.append(r"\textit{Symbols.} " + _symbols_text(res))
    if res.ode or res.conditions:
        out.append(r"\par\textbf{Problem.}")
        out += _display(res.ode, res.bare)
        if res.conditions:
            out.append(r"\noindent with" if res.ode else "")
            out.append(_inline_list(res.conditions, res.bare))
    if res.solution:
        out.append(r"\par\textbf{Solution.}")
        out += _display(res.solution, res.bare)
    if res.constants:
        out.append(r"\par\textbf{Constants.}")
        out += _display(res.constants, res.bare)
    if res.substituted or checks:
        sec = f"(each listed in Appendix A, group {group})"
        out.append(r"\par\textbf{Checked.} " + prose(f"Substituted: {res.substituted}") + " "
                   + check_summary(checks) + " " + sec)
    if res.note:
        out.append(r"\par " + prose(res.note))
    names = EMITTED.get(res.key, ())
    if names:
        stale = [n for n in names if n not in blocks]
        if stale:
            raise DerivationError(f"audit: result {res.key} names emitted blocks that do not exist: {stale}")
        out.append(r"\par\textit{Emitted as:} " + ", ".join(rf"\texttt{{{prose(n)}}}" for n in names) + ".")
    out.append("")
    return out


# --------------------------------------------------------------------------- tables
def paper_case_tables(case: dict) -> list[str]:
    cols = case["columns"]
    spec = "l" + "r" * len(cols)
    head = " & ".join([r"\textbf{quantity}"] + [rf"\textbf{{{c.title}}}" for c in cols]) + r" \\"
    out = [r"\begin{table}[h!]\centering\footnotesize\setlength{\tabcolsep}{3.5pt}",
           r"\caption{The paper case ($a=50.5$ kg, $b=10$ kg/m, $f_{\max}=3.43$ N, $f_{\min}=-10$ N, "
           r"$c_{\mathrm{up}}=c_{\mathrm{down}}=0.1715$ N/s, $z_0=0$, $z_5=40$ m), computed when this audit was "
           r"built. Empty cells: the source does not give that quantity (the exact plan has no $t_2$: its hold is "
           r"one arc).}\label{tab:case}",
           r"\begin{tabular}{" + spec + "}", r"\toprule",
           r"\shortstack[l]{\textbf{quantity}\\(unit)} & " + " & ".join(
               r"\shortstack[r]{" + c.title.replace(", ", r",\\") + "}" for c in cols) + r" \\", r"\midrule"]
    del head
    for q, unit in audit_numbers.QUANTITIES:
        cells = [f"${tex(sp.Symbol(q))}$ ({prose(unit)})"]
        for c in cols:
            v = c.values.get(q)
            cells.append("" if v is None else audit_numbers.mp(v, c.digits))
        out.append(" & ".join(cells) + r" \\")
    out += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    missing = [c for c in cols if not c.values]
    notes = [f"{prose(c.title)}: {prose(c.note)}" for c in cols if c.note]
    out.append(r"\noindent " + ("Sources: " + "; ".join(notes) + "." if notes else ""))
    if missing:
        out.append(r"\par\noindent\textbf{Not computed:} " + "; ".join(prose(c.title) for c in missing)
                   + r". Install the optional extra \texttt{hugtot[verify]} to fill these columns.")
    # differences from the 30-digit closed form
    diffs = audit_numbers.differences(case)
    keys = [q for q, _ in audit_numbers.QUANTITIES if any(q in d for _, d in diffs)]
    keys = [q for q in keys if q not in ("t1", "t4")]  # t4 - t3 is fixed: its difference is t3's
    out += [r"\begin{table}[h!]\centering\footnotesize\setlength{\tabcolsep}{3pt}",
            r"\caption{Each source minus the 30-digit closed form (units as in Table~\ref{tab:case}).}",
            r"\begin{tabular}{l" + "r" * len(keys) + "}", r"\toprule",
            "source & " + " & ".join(f"${tex(sp.Symbol(q))}$" for q in keys) + r" \\", r"\midrule"]
    for title, d in diffs:
        out.append(prose(title) + " & " + " & ".join(f"${number(d[q], 2)}$" if q in d else "" for q in keys) + r" \\")
    out += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    f = case["follow"]
    out += [r"\begin{table}[h!]\centering\footnotesize",
            r"\caption{Each plan's buoyancy reversal $t_3$ followed under the exact dynamics: a 30-digit Taylor "
            r"integration of the piecewise ODE (mpmath), the brake until $w=0$. No closed form enters.}",
            r"\begin{tabular}{lrrrr}", r"\toprule",
            r"plan & $t_3$ (s) & stops at (m) & at (s) & past the target (m) \\", r"\midrule"]
    for name, label in (("exact", "exact (30-digit $t_3$)"), ("paper", "paper's recipe")):
        r = f[name]
        out.append(f"{label} & {audit_numbers.mp(r['t3'], 8)} & {audit_numbers.mp(r['z_stop'], 10)} & "
                   f"{audit_numbers.mp(r['t_stop'], 8)} & ${number(float(r['z_stop'] - 40), 3)}$" + r" \\")
    out += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    return out


def errata_section(errata: list, errata_group: int) -> list[str]:
    out = [r"\section{Errata}\label{sec:errata}",
           f"Each erratum is confirmed by a computation (Appendix A, group {errata_group}): the printed form fails where the "
           "corrected one holds, and the effect is computed for the paper case. Printed and corrected forms are "
           "the SymPy objects of that computation.", r"\begin{description}"]
    for e in errata:
        status = "" if e.confirmed else " (refuted)"
        out.append(rf"\item[{e.number}. {prose(e.where)}{status}.]")
        out.append(r"\emph{Printed:}")
        out += _display(e.printed, ())
        out.append(r"\emph{Correct:}")
        out += _display(e.correct, ())
        out.append(r"\emph{Effect:} " + prose(e.effect) + ".")
    out.append(r"\end{description}")
    return out


def evidence_appendix(groups: list[tuple[str, str, list]]) -> list[str]:
    total = sum(len(cs) for _, _, cs in groups)
    failed = [c for _, _, cs in groups for c in cs if not c.passed]
    if failed:
        raise DerivationError(f"audit: {len(failed)} checks failed: {[c.what for c in failed][:5]}")
    out = [r"\section{Evidence: every check}\label{app:evidence}",
           f"{total} checks, all passed. Symbolic checks reduce the residual to exactly 0 and also evaluate it, "
           f"unreduced, at {common.DPS} digits at {common.SYMBOLIC_POINTS} seeded points (the residual column is its "
           "size relative to its terms; unknown functions are replaced by seeded smooth test functions). Oracles "
           "compare with an independent 30-digit computation; bounds are proven or measured; for the errata, "
           "``refutes'' means the paper's form misses by more than the threshold. Grouped by the result each "
           "supports.",
           r"\footnotesize", r"\begin{longtable}{@{}p{0.56\textwidth}lrr@{}}", r"\toprule",
           r"check & kind & residual & tolerance \\", r"\midrule", r"\endhead"]
    for i, (title, key, cs) in enumerate(groups, 1):
        out.append(rf"\multicolumn{{4}}{{@{{}}l}}{{\textbf{{{i}. {prose(title)}}} ({len(cs)} checks)}} \\")
        for c in cs:
            res = r"\textemdash" if c.residual is None else f"${number(c.residual, 2)}$"
            rel = "$>$" if c.relation == ">" else r"$\le$"
            kind = METHOD.get(c.method, c.method) + (f", {c.points} pts" if c.points > 1 else "")
            out.append(f"{prose(c.what)} & {kind} & {res} & {rel}\\,${number(c.tol, 2)}$" + r" \\")
    out += [r"\bottomrule", r"\end{longtable}", r"\normalsize"]
    return out


def _groups(results: dict) -> list[tuple[str, str, list]]:
    """Checks grouped by the result they support, in reading order; then the declarations and the errata."""
    ledger = common.ledger()
    by = {}
    for c in ledger:
        by.setdefault(c.section, []).append(c)
    groups = []
    for _, _, keys in SECTIONS:
        for k in keys:
            groups.append((results[k].title if k in results else k, k, by.pop(k, [])))
    errata = [c for s in sorted(by, key=lambda s: int(s.split(".")[1]) if s.startswith("errata.") else 0)
              if s.startswith("errata.") for c in by.pop(s)]
    specs_checks = [c for s in sorted(by) for c in by.pop(s)]
    if specs_checks:
        groups.append(("Declarations of the emitted code (derivations/specs.py)", "specs", specs_checks))
    groups.append(("Errata", "errata", errata))
    return groups


# --------------------------------------------------------------------------- the document
PREAMBLE = r"""\documentclass[10pt]{article}
\usepackage{amsmath,amssymb}
\usepackage[margin=2cm]{geometry}
\usepackage{longtable,booktabs,graphicx}
\usepackage{breqn}
\setlength{\parindent}{0pt}
\setlength{\parskip}{4pt}
\allowdisplaybreaks
\emergencystretch=2em
\title{hugtot derivation audit}
\author{generated by \texttt{python -m derivations audit}}
\date{}
"""

HOW_TO_READ = (r"\section*{How to read this audit}"
               "Every formula below is printed by SymPy's LaTeX printer from the very object the derivation checked "
               "(and, where one is named, emitted into the generated code); none is typed by hand. Each result has "
               "one paragraph: the \\textbf{problem} (its ODE and boundary conditions), the \\textbf{solution} and its "
               "\\textbf{constants}, what was \\textbf{checked} (what was substituted, the residual at 30 digits and "
               "its tolerance), the paper's equation numbers or ``not in the paper'', and the symbols it introduces. "
               "A symbol is defined in the paragraph where it first appears; the audit refuses to build otherwise. "
               "Section~\\ref{sec:case} compares the numbers for the paper's case, Section~\\ref{sec:errata} lists "
               "the paper's errata with their effect, and Appendix~\\ref{app:evidence} lists every check with its "
               "residual and tolerance. All numbers are computed when the audit is built.")


def document(figure: str | None = None, figure_note: str = "") -> str:
    """The audit as LaTeX; ``figure`` is the file name of the plan figure next to the .tex (or None)."""
    res = pipeline.derive_all()
    from . import specs

    blocks = specs.blocks()
    results = {r.key: r for r in common.registry()}
    by = {}
    for c in common.ledger():
        by.setdefault(c.section, []).append(c)
    lines = [PREAMBLE, r"\begin{document}", r"\maketitle", HOW_TO_READ, ""]
    defined: set[str] = set()
    problems: list[str] = []
    group = {k: i for i, (_, k, _) in enumerate(_groups(results), 1)}
    for title, intro, keys in SECTIONS:
        lines += [rf"\section{{{title}}}", prose(intro), ""]
        for k in keys:
            if k not in results:
                raise DerivationError(f"audit: no derivation registered the result {k}")
            lines += paragraph(results[k], by.get(k, []), defined, blocks, problems, group[k])
    if problems:
        raise DerivationError("audit: " + "; ".join(problems))
    linked = {n for names in EMITTED.values() for n in names}
    unlinked = sorted(set(blocks) - linked)
    if unlinked:
        lines.append(r"\paragraph{Emitted blocks not linked to a result.} "
                     + ", ".join(rf"\texttt{{{prose(n)}}}" for n in unlinked) + ".")
    case = audit_numbers.paper_case()
    lines += [r"\section{The paper case}\label{sec:case}",
              "The paper's printed values beside its recipe as computed here, hugtot's exact plan (the generated "
              "planner, double precision), the closed form at 30 digits, and the numerical optimum of the two-phase "
              "minimum-time problem (CasADi and IPOPT, RK4 multiple shooting with $N$ intervals). The recipe "
              "reproduces the printed values to their digits; the exact plan arrives "
              f"${number(float(case['columns'][1].values['t5'] - case['exact']['t5']), 3)}$ s earlier and stops at "
              "the target.", ""]
    lines += paper_case_tables(case)
    lines += [r"\clearpage", r"\section{The exact plan and the paper's plan}\label{sec:figure}"]
    if figure:
        lines += [prose(figure_note), r"\begin{figure}[h!]\centering", rf"\includegraphics[width=0.95\textwidth]{{{figure}}}",
                  r"\caption{Force, depth and velocity of the exact plan (blue) and of the paper's plan, its own desired "
                  r"trajectory (red), for the paper case, and their difference (bottom: depth in cm, velocity in mm/s); "
                  r"dotted lines mark the exact plan's $t_1$, $t_3$, $t_4$, $t_5$. "
                  r"Drawn from \texttt{hugtot.plan(..., method='exact')} and \texttt{method='paper'}.}",
                  r"\end{figure}", r"\clearpage"]
    else:
        lines.append(prose(f"The figure was not drawn: {figure_note or 'no figure requested'}."))
    groups = _groups(results)
    lines += errata_section(res["errata"], len(groups))
    lines += [r"\appendix"] + evidence_appendix(groups)
    lines.append(r"\end{document}")
    return "\n".join(lines) + "\n"


def build(out: pathlib.Path, pdf: bool = True) -> dict:
    """Write the .tex (and the figure) to ``out``; compile it with pdflatex if ``pdf`` and it is installed.

    Returns what was done: {'tex', 'figure', 'pdf' (a pdf.Report or None), 'skipped' (reasons)}.
    """
    from . import audit_figure
    from . import pdf as pdfmod

    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    skipped = []
    figure, note = None, ""
    why = audit_figure.available()
    if why:
        skipped.append(f"the figure: {why}")
        note = why
    else:
        fig_path = out.with_name("plan_vs_paper.pdf")
        shown = audit_figure.plan_vs_paper(fig_path)
        figure = fig_path.name
        note = (f"Under the exact dynamics the paper's switching times stop the vehicle at "
                f"{shown['paper_z5_exact']:.4f} m instead of 40 m (Table 3).")
    out.write_text(document(figure, note))
    report = None
    if pdf:
        if pdfmod.pdflatex() is None:
            skipped.append(f"the PDF: {pdfmod.INSTALL_HINT}")
        else:
            report = pdfmod.compile_pdf(out)
    return {"tex": out, "figure": figure, "pdf": report, "skipped": skipped}
