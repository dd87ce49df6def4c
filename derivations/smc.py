"""Sliding mode tracking controller, paper Sec. 5, eqs. (71)-(73)."""
from __future__ import annotations

import sympy as sp

from .common import a, b, check_zero, register, supports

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


@supports("smc.law")
def smc_law() -> dict[str, sp.Expr]:
    """s (71), f (72) and K (73). Checked: with a_hat = a, b_hat = b the closed loop is a s' = d - K sat(s/phi)."""
    s = sliding_variable()
    K = gain()
    f = b_hat * w * sp.Abs(w) + a_hat * wdot_d - lam * a_hat * (w - w_d) - K * sat(s / phi)
    check_zero(closed_loop_residual(f), r"with $\hat a=a$, $\hat b=b$ the plant (70) under the law (72) gives "
                                        r"$a\dot s=d-K\operatorname{sat}(s/\phi)$")
    ss, Ks, fs, tt = sp.Symbol("s"), sp.Symbol("K"), sp.Symbol("f"), sp.Symbol("t")
    f_shown = b_hat * w * sp.Abs(w) + a_hat * wdot_d - lam * a_hat * (w - w_d) - Ks * sat(ss / phi)
    check_zero(f_shown.subs(Ks, K).subs(ss, s) - f, r"the printed law with $K$ (73) and $s$ (71) substituted is the "
                                                    r"emitted one")
    wt = sp.Function("w")(tt)
    register("smc.law", "The sliding mode tracking controller", paper="(70)-(73)",
             ode=(sp.Eq(a * wt.diff(tt) + b * sp.Abs(wt) * wt, fs + d),), bare=(tt,),
             solution=((ss, s), (fs, f_shown), (Ks, K), (a * sp.Symbol("sdot"), d - Ks * sat(ss / phi))),
             symbols=((sp.Symbol("sdot"), "$\\mathrm{d}s/\\mathrm{d}t$"), (d, "the disturbance force (N), $|d|\\le D$"), ((z_d, w_d, wdot_d), "the desired "
                                                                        "trajectory (m, m/s, m/s$^2$)"),
                      (lam, "the sliding surface's slope (1/s)"), (phi, "the boundary layer (m/s)"),
                      ((a_hat, b_hat), "the model's $a$, $b$"), (D, "the disturbance bound (N)"),
                      (eta, "the reaching rate (m/s$^2$)"), (a_max, "the largest $a$ the model allows (kg)"),
                      ((Delta_a, Delta_b), "the model's uncertainty in $a$ and $b$"),
                      (sat(ss), "$y$ for $|y|\\le1$, $\\operatorname{sign}y$ otherwise")),
             substituted=r"the law (72) into the plant (70), with $\dot s=\dot w-\dot w_d+\lambda(w-w_d)$; "
                         r"the residual against $d-K\operatorname{sat}(s/\phi)$.",
             note=r"Outside the boundary layer $s\dot s\le-\eta a_{\max}|s|/a\le-\eta|s|$ whenever $|d|\le D$ "
                  r"and $a\le a_{\max}$. Here $D$ is the disturbance bound, not the distance of the move.")
    return {"s": s, "K": K, "f": f}
