"""Run every derivation in order; everything downstream (emission, audit) starts here."""
from __future__ import annotations

import functools

from . import brake, control, errata, hold, junctions, model, paper, ramp, smc


@functools.lru_cache(maxsize=None)
def derive_all(oracles: bool = True) -> dict:
    """All derived results, each already checked by substitution (and, with ``oracles``, at 30 digits)."""
    model.heave_model()
    ramp.riccati_to_linear()
    ramp.airy_scaling()
    out = {"ramp_state": ramp.ramp_state_in_y(), "recurrence": ramp.taylor_recurrence(),
           "maclaurin": ramp.maclaurin_pair(), "paper_series": ramp.paper_four_term(),
           "asymptotic": ramp.asymptotic_airy(), "constants": ramp.airy_constants(),
           "anchors": ramp.airy_anchors(), "anchor_terms": ramp.anchor_taylor_terms(),
           "state_terms": ramp.state_taylor_terms(), "series_state": ramp.series_state(),
           "exponent_gap": ramp.exponent_gap(),
           "ramp_rest": ramp.ramp_from_rest(), "ramp_through": ramp.ramp_through(),
           "ramp_general": ramp.ramp_general_start(),
           "hold": hold.hold_solution(), "hold_paper_constants": hold.hold_constants_paper_form(),
           "lcr": hold.log_cosh_ratio(),
           "brake": brake.brake_stop(), "brake_solution": brake.brake_solution()}
    ramp.state_taylor_short_rise(out["state_terms"])
    junctions.down_partials()
    out["hold_residual"] = junctions.hold_residual()
    out["peak"] = junctions.peak_distance()
    out["hold_junction"] = junctions.hold_junction()
    out["hold_guess"] = junctions.hold_guess()
    out["hold_bracket"] = junctions.hold_bracket()
    out["peak_junction"] = junctions.peak_junction()
    out["smc"] = smc.smc_law()
    out["control_stop"] = control.stop_force()
    out["control_hold"] = control.hold_thrust()
    out["control_observer"] = control.observer()
    out["control_fit"] = control.fit()
    out["control_fit_model"] = control.fit_model()
    out["control_hold_rate"] = control.hold_rate_bounds()
    out["control_fade"] = control.engine_fade()
    out["control_reach"] = control.engine_reach()
    out["control_slow"] = control.brake_speed()
    out["control_swell"] = control.swell_bound()
    out["control_brake_time"] = control.brake_time_bound()
    out["paper"] = paper.paper_recipe()
    out["paper_segments"] = paper.paper_segments()
    if oracles:
        ramp.ramp_oracle_checks()
        hold.hold_oracle_checks()
        junctions.junction_oracle_checks()
        junctions.hold_oracle_check()
    out["errata"] = errata.errata()
    out["paper_figures"] = errata.paper_figures()
    return out
