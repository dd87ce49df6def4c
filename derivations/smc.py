"""Sliding mode tracking controller, paper Sec. 5, eqs. (71)-(73)."""
from __future__ import annotations

import sympy as sp

from .common import a, b, check_zero, register

z, w, z_d, w_d, wdot_d, d = sp.symbols("z w z_d w_d wdot_d d", real=True)
lam, phi, D, eta = sp.symbols("lambda phi D eta", positive=True)
a_hat, b_hat, a_max = sp.symbols("a_hat b_hat a_max", positive=True)
Delta_a, Delta_b = sp.symbols("Delta_a Delta_b", nonnegative=True)


class sat(sp.Function):
    """sat(y) = y for |y| <= 1, sign(y) otherwise (the boundary layer of eq. 72)."""

    nargs = 1

    def _eval_rewrite_as_Piecewise(self, y, **kwargs):
        return sp.Piecewise((sp.Integer(-1), y < -1), (sp.Integer(1), y > 1), (y, True))


def sliding_variable() -> sp.Expr:
    """Eq. (71)."""
    return (w - w_d) + lam * (z - z_d)


def gain() -> sp.Expr:
    """Eq. (73)."""
    return Delta_b * w**2 + Delta_a * sp.Abs(wdot_d - lam * (w - w_d)) + D + eta * a_max


def closed_loop_residual(f: sp.Expr) -> sp.Expr:
    """a s' - (d - K sat(s/phi)) under the plant (70) with a_hat = a, b_hat = b; zero for the law (72)."""
    s = sliding_variable()
    wdot = (f + d - b * sp.Abs(w) * w) / a  # plant (70): a w' = f + d - b |w| w
    sdot = wdot - wdot_d + lam * (w - w_d)
    return (a * sdot - (d - gain() * sat(s / phi))).subs({a_hat: a, b_hat: b})


def smc_law() -> dict[str, sp.Expr]:
    """s (71), f (72) and K (73). Checked: with a_hat = a, b_hat = b the closed loop is a s' = d - K sat(s/phi)."""
    s = sliding_variable()
    K = gain()
    f = b_hat * w * sp.Abs(w) + a_hat * wdot_d - lam * a_hat * (w - w_d) - K * sat(s / phi)
    check_zero(closed_loop_residual(f), "SMC closed loop: a s' = d - K sat(s/phi) with exact model")
    register("smc.law", "Sliding mode controller",
             r"s=(w-w_d)+\lambda(z-z_d),\; f=\hat b w|w|+\hat a\dot w_d-\lambda\hat a(w-w_d)-K\,\mathrm{sat}(s/\phi),\;"
             r"K=\Delta_b w^2+\Delta_a|\dot w_d-\lambda(w-w_d)|+D+\eta a_{max}",
             "(71)-(73)", r"With $\hat a=a,\hat b=b$: $a\dot s=d-K\,\mathrm{sat}(s/\phi)$, so outside the boundary "
                          r"layer $s\dot s\le-\eta|s|$ whenever $|d|\le D$ and $a\le a_{max}$.")
    return {"s": s, "K": K, "f": f}
