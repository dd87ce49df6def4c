"""The heave model every segment solves (paper eq. 2) and its mirror for ascent."""
from __future__ import annotations

import sympy as sp

from .common import a, b, check_zero, register, supports, t


@supports("model")
def heave_model() -> sp.Eq:
    """a w' + b |w| w = f + d, z' = w (eq. 2); on a descent w >= 0, so b |w| w = b w^2 (the segments' form).

    Checked: the mirror (z, w, f, d) -> (-z, -w, -f, -d) maps the model onto itself, so an ascent is a
    descent with the signs of depth and force reversed; for w >= 0 the drag term is b w^2.
    """
    W, Z, f, d = sp.Function("w")(t), sp.Function("z")(t), sp.Function("f")(t), sp.Function("d")(t)
    model = sp.Eq(a * W.diff(t) + b * sp.Abs(W) * W, f + d)
    mirrored = (model.lhs - model.rhs).subs({W: -W, f: -f, d: -d})
    check_zero(mirrored.doit() + (model.lhs - model.rhs), r"the mirror $(z,w,f,d)\to(-z,-w,-f,-d)$ maps eq. (2) "
                                                           r"onto itself (ascent = mirrored descent)")
    wp = sp.Symbol("w", nonnegative=True)
    check_zero(sp.Abs(wp) * wp - wp**2, r"$b|w|w=bw^2$ for $w\ge0$ (descent)")
    register("model", "The heave model", paper="(1)-(2)", bare=(t,),
             ode=(model, sp.Eq(Z.diff(t), W)),
             symbols=((Z, "the depth (m), positive down"), (W, "the heave velocity (m/s)"), (t, "time (s)"),
                      (a, "mass plus added mass, $m-Z_{\\dot w}$ (kg)"),
                      (b, "the quadratic damping, $-Z_{w|w|}$ (kg/m)"),
                      (f, "the net control force (N): the buoyancy engine's $f_b$ plus the thruster's $f_t$"),
                      (d, "a bounded disturbance (N), zero when the trajectory is planned")),
             substituted="the mirrored state into the model.",
             note=r"Every segment of a descent has $w\ge0$, so it solves $a\dot w+bw^2=F(t)$ with its own force $F$; "
                  r"an ascent is planned as the mirrored descent. The paper's Table 2 lists $Z_{w|w|}=0.0356$ beside "
                  r"$b=10$; hugtot uses $a$ and $b$ directly.")
    return model
