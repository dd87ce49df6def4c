"""Every derivation is checked by substitution, and each check can fail."""
import subprocess
import sys

import mpmath
import pytest
import sympy as sp

from derivations import audit, brake, common, errata, hold, junctions, paper, pipeline, ramp, smc
from derivations.common import DerivationError

from conftest import ROOT


@pytest.fixture(scope="module")
def derived():
    return pipeline.derive_all()


def test_every_derivation_passes(derived):
    assert len(set(common.checks_done())) > 40
    assert derived["maclaurin"]["K"] == ramp.maclaurin_terms()


def test_check_zero_rejects_a_nonzero_residual():
    with pytest.raises(DerivationError):
        common.check_zero(sp.Symbol("x") + 1, "deliberately wrong")


def test_paper_eq20_as_printed_is_rejected():
    """Erratum 3: the printed eq. (20) does not solve a w' + b w^2 = f_max; the check says so."""
    w, t, _ = hold.paper_eq20_as_printed()
    with pytest.raises(DerivationError):
        common.check_zero((common.a * w.diff(t) + common.b * w**2 - common.f_max).rewrite(sp.exp), "eq. 20 as printed")


def test_wrong_hold_rate_is_rejected(monkeypatch):
    monkeypatch.setattr(hold, "hold_constants", lambda: (sp.sqrt(common.f_max / common.b),
                                                         sp.sqrt(common.b * common.f_max) / (2 * common.a)))
    with pytest.raises(DerivationError):
        hold.hold_solution()


def test_wrong_series_coefficient_is_rejected(monkeypatch):
    good = ramp.maclaurin_coefficients

    def bad(K):
        fk, gk = good(K)
        fk[3] = fk[3] * 2
        return fk, gk

    monkeypatch.setattr(ramp, "maclaurin_coefficients", bad)
    with pytest.raises(DerivationError):
        ramp.maclaurin_pair()


def test_wrong_brake_distance_is_rejected(monkeypatch):
    Vt, kt = brake.brake_constants()
    monkeypatch.setattr(brake, "brake_constants", lambda: (Vt, 2 * kt))
    with pytest.raises(DerivationError):
        brake.brake_stop()


def test_wrong_engine_fade_is_rejected(monkeypatch):
    """The brake's share of a fading push: a share off in either branch fails the integral's check."""
    from derivations import control
    r = control.r_fade
    good_short, good_long = control.fade_shares()
    for bad in ((r - r**2 / 2, good_long), (good_short, 1 - 1 / (2 * r))):
        monkeypatch.setattr(control, "fade_shares", lambda bad=bad: bad)
        with pytest.raises(DerivationError):
            control.engine_fade()


def test_wrong_smc_sign_is_rejected():
    """Eq. (72) with the sign of its lambda term flipped does not give a s' = d - K sat(s/phi)."""
    law = smc.smc_law()
    wrong = law["f"] + 2 * smc.lam * smc.a_hat * (smc.w - smc.w_d)
    with pytest.raises(DerivationError):
        common.check_zero(smc.closed_loop_residual(wrong), "SMC with a flipped sign")


def test_wrong_junction_partial_is_rejected(monkeypatch):
    """The hold residual's derivative is checked against a 30-digit difference: a wrong slope fails."""
    real = junctions.hold_residual

    def wrong():
        out = dict(real())
        out["dR"] = out["dR"] * 1.001
        return out

    monkeypatch.setattr(junctions, "hold_residual", wrong)
    with pytest.raises(DerivationError):
        junctions.hold_oracle_check(n=1)


def test_truncation_bound_really_bounds():
    """The proven Maclaurin tail bound at X_SWITCH is below 2^-56 and the omitted tail really is smaller."""
    K = ramp.maclaurin_terms()
    fk, _ = ramp.maclaurin_coefficients(K)
    X = mpmath.mpf(ramp.X_SWITCH)
    with mpmath.workdps(50):
        c1 = mpmath.airyai(0)
        f_true = (mpmath.airybi(X) / mpmath.sqrt(3) + mpmath.airyai(X)) / (2 * c1)
        f_trunc = sum(mpmath.mpf(q.numerator) / q.denominator * X ** (3 * k) for k, q in enumerate(fk))
        rel = (f_true - f_trunc) / f_true
    assert 0 < rel < 2.0**-56
    fk_short, _ = ramp.maclaurin_coefficients(K - 3)
    assert ramp._tail_bound(fk_short, 0, ramp.X_SWITCH, False) > 2.0**-56


def test_errata_all_confirmed_and_paper_figures_recomputed(derived):
    numbers = [e.number for e in derived["errata"]]
    assert numbers == list(range(1, 13))
    assert all(e.confirmed for e in derived["errata"])
    fig = derived["paper_figures"]
    # the paper's printed figures, to its printed digits, from its own recipe
    for key, printed in audit.PRINTED.items():
        assert round(fig[key], 4) == printed, key


def test_erratum_refuted_when_the_claim_is_false(monkeypatch):
    """If the corrected form were wrong too, the erratum would not be confirmed."""
    monkeypatch.setattr(errata, "_num", lambda expr, digits=12: sp.Float(20))
    assert not errata.e6_t4().confirmed


def test_paper_recipe_needs_its_eps(derived):
    """With eps = 1 - 1e-3 instead of 1 - 1e-5 the recipe misses the printed t3 (the figures depend on it)."""
    rec = paper.paper_recipe(eps=1 - sp.Rational(1, 1000))
    t3 = float(sp.N(rec["t3"].subs(errata.PAPER_SUBS), 15))
    assert round(t3, 4) != audit.PRINTED["t3"]


def test_audit_document(derived):
    doc = audit.document()
    assert doc.startswith(r"\documentclass")
    assert doc.rstrip().endswith(r"\end{document}")
    for title, _, keys in audit.SECTIONS:
        assert rf"\section{{{title}}}" in doc
        for key in keys:
            assert rf"\label{{res:{key}}}" in doc, key
    for key in ("ramp.rest", "ramp.through", "hold.solution", "brake", "junction.hold", "junction.peak", "smc.law"):
        assert any(r.key == key for r in common.registry()), key
    assert r"\section{Errata}" in doc
    for n in range(1, 13):
        assert f"\\item[{n}. " in doc


def test_audit_command_prints_latex():
    out = subprocess.run([sys.executable, "-m", "derivations", "audit"], cwd=ROOT, capture_output=True, text=True,
                         check=True, timeout=300)
    assert out.stdout.startswith(r"\documentclass")
    assert r"\section{Errata}" in out.stdout
