"""The online controller's laws (not in the paper, whose Sec. 7 leaves real actuators to future work).

Three results, each checked by substitution into the heave model a w' + b |w| w = f + d:

* ``stop``: the constant decelerating force that brings a vehicle moving at w0 toward the target to rest
  exactly at it, D ahead, drag included. The brake of the online controller applies it, recomputed
  every step from the measured state, so that a braking started late or early still ends at the target.
* ``hold``: the thruster force that gives the depth error critically damped dynamics of rate lambda
  around the target, with the buoyancy force and the disturbance estimate fed forward.
* ``observer``: the lumped force a step of the measured motion implies, the plant solved for d over
  one step (trapezoidal in the forces); its first-order low-pass is the disturbance estimate.
"""
from __future__ import annotations

import sympy as sp
from sympy.codegen.cfunctions import expm1

from .common import a, b, check_zero, register, supports

# descent frame of the stop: u = w^2 as a function of the distance travelled x toward the target
x_s, w0, D_s, F_s = sp.symbols("x w_0 D F", positive=True)
lam = sp.Symbol("lambda", positive=True)
z, w, z_t, f_b, d_hat, f_t = sp.symbols("z w z_t f_b dhat f_t", real=True)
dt, tau = sp.symbols("Delta_t tau", positive=True)
w_prev, fb_prev, ft_prev, d_prev = sp.symbols("w_prev fb_prev ft_prev dhat_prev", real=True)


@supports("control.stop")
def stop_force() -> sp.Expr:
    """F = b w0^2 / expm1(2 b D / a): under a w' = -F - b w^2 (w > 0) the speed squared u = w^2 obeys
    (a/2) du/dx = -F - b u, so u = (w0^2 + F/b) exp(-2 b x / a) - F/b; u(D) = 0 gives F."""
    F = b * w0**2 / expm1(2 * b * D_s / a)  # expm1: no cancellation for D << a/b
    u = (w0**2 + F_s / b) * sp.exp(-2 * b * x_s / a) - F_s / b
    check_zero(a / 2 * u.diff(x_s) + F_s + b * u, r"$u=w^2$ solves $\frac{a}{2}u'=-F-bu$")
    check_zero(u.subs(x_s, 0) - w0**2, r"$u(0)=w_0^2$")
    check_zero(u.subs(F_s, F).subs(x_s, D_s), r"at the force $F$ the vehicle stops at $x=D$",
               how=lambda e: sp.simplify(e.replace(expm1, lambda y: sp.exp(y) - 1)))
    ut = sp.Function("u")(x_s)
    register("control.stop", "The brake that stops at the target",
             ode=(sp.Eq(a / 2 * ut.diff(x_s), -F_s - b * ut),), bare=(x_s,),
             conditions=((ut.subs(x_s, 0), w0**2), (ut.subs(x_s, D_s), 0)),
             solution=((ut, u), (F_s, F)),
             symbols=((x_s, "the distance travelled toward the target (m)"), (w0, "the speed toward it now (m/s)"),
                      (D_s, "the distance to the target (m)"), (F_s, "the constant decelerating force (N)"),
                      (ut, "the speed squared, $w^2$")),
             substituted=r"$u=w^2$, $\frac{\mathrm{d}u}{\mathrm{d}x}=2\dot w$ into $a\dot w=-F-bw^2$; the solution "
                         r"into the ODE and both conditions.",
             note=r"Not in the paper. Recomputed every step from the measured state: the thrust is $-F$ less the "
                  r"buoyancy force and the disturbance estimate, so a model error changes $F$, not where it stops.")
    return F


@supports("control.hold")
def hold_thrust() -> sp.Expr:
    """f_t = a (-2 lambda w - lambda^2 (z - z_t)) + b |w| w - f_b - dhat: with d = dhat the plant gives
    e'' + 2 lambda e' + lambda^2 e = 0 for e = z - z_t (a double pole at -lambda, no overshoot)."""
    ft = a * (-2 * lam * w - lam**2 * (z - z_t)) + b * sp.Abs(w) * w - f_b - d_hat
    wdot = (f_b + ft + d_hat - b * sp.Abs(w) * w) / a  # the plant with d = dhat
    check_zero(wdot + 2 * lam * w + lam**2 * (z - z_t), r"$\ddot e+2\lambda\dot e+\lambda^2e=0$ with $e=z-z_t$")
    register("control.hold", "Holding the target with the thruster",
             solution=((f_t, ft),),
             symbols=((z_t, "the target depth (m)"), (f_t, "the thruster force (N)"), (f_b, "the buoyancy force (N)"),
                      (d_hat, "the disturbance estimate (N)"), (lam, "the hold's rate (1/s): the gains' $\\lambda$")),
             substituted=r"$f_t$ into $a\dot w+b|w|w=f_b+f_t+\hat d$.",
             note=r"Not in the paper. The buoyancy engine is driven to $-\hat d$ meanwhile, so that the thruster's "
                  r"share of the hold decays to what the estimate misses.")
    return ft


@supports("control.observer")
def observer() -> dict[str, sp.Expr]:
    """The lumped force of one step, d = a (w - w_prev)/dt + b |wm| wm - (fb_prev + f_b)/2 - ft_prev with
    wm = (w_prev + w)/2, and its low-pass dhat = dhat_prev + dt/(tau + dt) (d - dhat_prev)."""
    wm = (w_prev + w) / 2
    d_step = a * (w - w_prev) / dt + b * sp.Abs(wm) * wm - (fb_prev + f_b) / 2 - ft_prev
    # the plant a w' + b |w| w = f + d over the step: w' by the difference, drag at the mean speed
    dd = sp.Symbol("d", real=True)
    plant = a * (w - w_prev) / dt + b * sp.Abs(wm) * wm - ((fb_prev + f_b) / 2 + ft_prev + dd)
    check_zero(plant.subs(dd, d_step), r"the step's lumped force solves the plant over the step")
    k = dt / (tau + dt)
    d_new = d_prev + k * (d_step - d_prev)
    # the low-pass is backward Euler of tau dhat' = d - dhat
    check_zero(tau * (d_new - d_prev) / dt - (dd - d_new).subs(dd, d_step), r"backward Euler of "
                                                                         r"$\tau\dot{\hat d}=d-\hat d$")
    register("control.observer", "The disturbance estimate",
             solution=((dd, d_step), (d_hat, d_new)),
             symbols=((dt, "the step (s)"), (tau, "the estimate's time constant (s)"),
                      ((w_prev, fb_prev, ft_prev), "the previous step's speed and forces"),
                      (d_prev, "the previous estimate"), (dd, "the lumped force the step implies (N)")),
             substituted=r"$d$ into $a\frac{w-w_{\mathrm{prev}}}{\Delta_t}+b|\bar w|\bar w=\bar f_b+f_{t,\mathrm{prev}}+d$, "
                         r"$\bar w$ the mean speed; $\hat d$ into backward Euler of $\tau\dot{\hat d}=d-\hat d$.",
             note=r"Not in the paper. $d$ lumps the current, the swell and the model's error in $a$ and $b$: the "
                  r"controller plans with the nominal model and lets replanning and the brake absorb the rest.")
    return {"d": d_step, "d_hat": d_new}
