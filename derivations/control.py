"""The online controller's laws (not in the paper, whose Sec. 7 leaves real actuators to future work).

The controller's results, each checked by substitution into the heave model a w' + b |w| w = f + d:

* ``stop``: the constant decelerating force that brings a vehicle moving at w0 toward the target to rest
  exactly at it, D ahead, drag included. The brake of the online controller applies it, recomputed
  every step from the measured state, so that a braking started late or early still ends at the target.
* ``hold``: the thruster force that gives the depth error critically damped dynamics of rate lambda
  around the target, with the buoyancy force and the disturbance estimate fed forward.
* ``hold_rate``: the largest rate of the hold whose error and speed terms each stay within a thrust F.
* ``observer``: the lumped force a step of the measured motion implies, the plant solved for d over
  one step (trapezoidal in the forces); its first-order low-pass is the disturbance estimate.
* ``slow``: the speed squared a distance on under a constant brake (the stop's solution before its end is
  fixed), with which the controller foresees the engine's brake ahead of the hold zone.
* ``fade``: the constant force that does the work of the engine's push as it ramps to neutral under the
  brake (its mean over the distance of a stop at constant deceleration).
* ``fit``: what the lumped force says about the model: with the true plant a/(1 - p), (1 + q) b/(1 - p)
  and a current, each step's lumped force is linear in (current, p, q) with the applied force and the
  drag as regressors (not the acceleration, which a swell drives: a regression on it would read the swell
  as mass); a least-squares fit with forgetting, kept as running weighted moments (West's update) and
  solved with a ridge that holds a parameter at its anchor (the nominal, or the model the motion last showed)
  until the motion has shown it.
"""
from __future__ import annotations

import sympy as sp
from sympy.codegen.cfunctions import expm1

from .common import DerivationError, a, b, check_zero, f_max as f_max_s, register, supports

# descent frame of the stop: u = w^2 as a function of the distance travelled x toward the target
x_s, w0, D_s, F_s = sp.symbols("x w_0 D F", positive=True)
lam = sp.Symbol("lambda", positive=True)
z, w, z_t, f_b, d_hat, f_t = sp.symbols("z w z_t f_b dhat f_t", real=True)
dt, tau = sp.symbols("Delta_t tau", positive=True)
w_prev, fb_prev, ft_prev, d_prev = sp.symbols("w_prev fb_prev ft_prev dhat_prev", real=True)


def speed_squared() -> sp.Expr:
    """u = w^2 under a w' = -F - b w^2 (w > 0) as a function of the distance x travelled: (a/2) du/dx = -F - b u,
    so u = (w0^2 + F/b) exp(-2 b x / a) - F/b; checked into the ODE and at x = 0."""
    u = (w0**2 + F_s / b) * sp.exp(-2 * b * x_s / a) - F_s / b
    check_zero(a / 2 * u.diff(x_s) + F_s + b * u, r"$u=w^2$ solves $\frac{a}{2}u'=-F-bu$")
    check_zero(u.subs(x_s, 0) - w0**2, r"$u(0)=w_0^2$")
    return u


def expm1_as_exp(e: sp.Expr) -> sp.Expr:
    """e with expm1(y) written as exp(y) - 1, simplified: how a check reduces a printed expm1 form."""
    return sp.simplify(e.replace(expm1, lambda y: sp.exp(y) - 1))


@supports("control.stop")
def stop_force() -> sp.Expr:
    """F = b w0^2 / expm1(2 b D / a): under a w' = -F - b w^2 (w > 0) the speed squared u = w^2 obeys
    (a/2) du/dx = -F - b u, so u = (w0^2 + F/b) exp(-2 b x / a) - F/b; u(D) = 0 gives F."""
    F = b * w0**2 / expm1(2 * b * D_s / a)  # expm1: no cancellation for D << a/b
    u = speed_squared()
    check_zero(u.subs(F_s, F).subs(x_s, D_s), r"at the force $F$ the vehicle stops at $x=D$", how=expm1_as_exp)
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


# the model fit: regressors of one step and the moments that carry the fit from step to step
T_fit, r_a, r_b = sp.symbols("T_fit r_p r_q", positive=True)
alpha, beta, c_fit = sp.symbols("p q c_fit", real=True)
p_0, q_0 = sp.symbols("p_0 q_0", real=True)  # the model the ridge holds the fit at where the record is silent
W_prev = sp.Symbol("W_prev", nonnegative=True)
MOMENTS = ("m1", "m2", "my", "S11", "S12", "S22", "S1y", "S2y", "Syy")
m_prev = dict(zip(MOMENTS, sp.symbols([n + "_prev" for n in MOMENTS], real=True)))
m_new = dict(zip(MOMENTS, sp.symbols(MOMENTS, real=True)))
W_new = sp.Symbol("W", nonnegative=True)


def regressors() -> tuple[sp.Expr, sp.Expr]:
    """The step's regressors, in units of f_max: x1 = -fbar/f_max, the applied force over the step as the
    observer takes it (what a force-gain error p adds to the lumped force per unit p), and x2 = -b |wm| wm/f_max
    at the observer's mean speed (a drag error's)."""
    wm = (w_prev + w) / 2
    return -((fb_prev + f_b) / 2 + ft_prev) / f_max_s, -b * sp.Abs(wm) * wm / f_max_s


def model_of(p: sp.Expr, q: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """The model the fit's errors (p, q) stand for: the mass plus added mass a/(1 - p) and the quadratic
    damping (1 + q) b/(1 - p) (kg, kg/m). p is the error of the force gain 1/a, so that the lumped force is
    linear in it; q that of the drag per unit force gain."""
    return a / (1 - p), (1 + q) * b / (1 - p)


k_a, k_b = sp.symbols("k_a k_b", positive=True)


@supports("control.fit_model")
def fit_model() -> dict[str, sp.Expr]:
    """The fitted model and back: the mass and drag of errors (p, q) (model_of), and the errors of a mass and a
    drag k_a a, k_b b, solved from the same definition. The fit clips the model to its design envelope in
    mass and drag (the shares k_a, k_b) and keeps the errors, so both ways are used; each is checked as the
    other's inverse by substitution."""
    a_fit, b_fit = model_of(alpha, beta)
    sol = sp.solve([sp.Eq(a_fit, k_a * a), sp.Eq(b_fit, k_b * b)], [alpha, beta], dict=True)
    if len(sol) != 1:
        raise DerivationError(f"control.fit_model: expected one solution for (p, q), got {sol}")
    p_of, q_of = sp.simplify(sol[0][alpha]), sp.simplify(sol[0][beta])
    fwd = {alpha: p_of, beta: q_of}
    check_zero(a_fit.subs(fwd) - k_a * a, r"the errors of $k_a a$, $k_b b$ give the mass $k_a a$")
    check_zero(b_fit.subs(fwd) - k_b * b, r"the errors of $k_a a$, $k_b b$ give the drag $k_b b$")
    back = {k_a: a_fit / a, k_b: b_fit / b}
    check_zero(p_of.subs(back) - alpha, r"the mass and drag of $(p,q)$ give back $p$")
    check_zero(q_of.subs(back) - beta, r"the mass and drag of $(p,q)$ give back $q$")
    register("control.fit_model", "The fitted model and its errors",
             solution=((sp.Symbol(r"\hat a"), a_fit), (sp.Symbol(r"\hat b"), b_fit), (alpha, p_of), (beta, q_of)),
             symbols=(((alpha, beta), "the model's errors (block fit_solve)"),
                      ((sp.Symbol(r"\hat a"), sp.Symbol(r"\hat b")), "the model's mass plus added mass (kg) and "
                                                                      "quadratic damping (kg/m)"),
                      ((k_a, k_b), "the model's mass and drag as shares of the nominal")),
             substituted=r"each map into the other, both ways.",
             note=r"Not in the paper. The fit bounds the model to its design envelope in $k_a$ and $k_b$ and "
                  r"keeps $(p,q)$; the plans, the brake and the hold use $\hat a$ and $\hat b$ (buoyancy first the "
                  r"plans raise $p$ by the fit's doubt and lower $\hat b$ by it).")
    return {"a_fit": a_fit, "b_fit": b_fit, "p": p_of, "q": q_of}


@supports("control.fit")
def fit() -> dict[str, sp.Expr]:
    """The fit's moment update and its solve.

    Update (exponential forgetting of memory T_fit, each step weighted by its length dt): W = l W_prev + dt
    with l = exp(-dt/T_fit), the weighted means m <- m + (dt/W) delta, the centered scatter
    S_ij <- l S_ij + (dt l W_prev / W) delta_i delta_j (delta = x - m_prev): West's update, which never forms
    the raw moments whose difference would cancel.
    Solve: (S + diag(r_p, r_q)) (p, q) = (S1y + r_p p_0, S2y + r_q q_0), c_fit = my - p m1 - q m2, the
    minimiser of the weighted squared residual plus r_p (p - p_0)^2 + r_q (q - q_0)^2: the ridge holds each
    parameter at its anchor (p_0, q_0) until the record shows it, and returns it there when the record has
    forgotten what showed it (a long steady cruise, where a drag error and a current look the same). The anchor
    is the nominal (0, 0) or the last model the record showed (the controller's choice). r (s) is a scatter: a
    regressor's variance times the seconds of record below which a parameter stays near its anchor (an
    information threshold, the same at the first step as after a memory's worth of record), and it bounds
    the condition number."""
    x1, x2 = regressors()
    d_s = sp.Symbol("d", real=True)
    y = d_s / f_max_s
    # the regressors: the lumped force of a step of the true plant is linear in (current, alpha, beta)
    cur = sp.Symbol("c_cur", real=True)
    wm = (w_prev + w) / 2
    f_bar = (fb_prev + f_b) / 2 + ft_prev
    plant_d = a * (w - w_prev) / dt + b * sp.Abs(wm) * wm - f_bar  # the observer's lumped force, nominal
    # a step of the true plant a_t w' + b_t |wm| wm = fbar + current, a_t = a/(1-p), b_t = (1+q) b/(1-p): its
    # applied force is fbar = a_t w' + b_t |wm| wm - current, which fixes f_b given the rest
    a_t, b_t = model_of(alpha, beta)
    fb_true = sp.solve(sp.Eq(f_bar, a_t * (w - w_prev) / dt + b_t * sp.Abs(wm) * wm - cur), f_b)[0]
    check_zero((plant_d - f_max_s * ((1 - alpha) * cur / f_max_s + alpha * x1 + beta * x2)).subs(f_b, fb_true),
               r"a step of the plant $a/(1-p)$, $(1+q)b/(1-p)$ with a current $c$ has the lumped force "
               r"$f_{\max}((1-p)c/f_{\max}+p x_1+q x_2)$")
    lf = sp.exp(-dt / T_fit)
    W = lf * W_prev + dt
    xs = {"1": x1, "2": x2, "y": y}
    mp = {k: m_prev["m" + k] for k in xs}
    delta = {k: xs[k] - mp[k] for k in xs}
    means = {k: mp[k] + dt / W * delta[k] for k in xs}
    scatter = {}
    for i, j in (("1", "1"), ("1", "2"), ("2", "2"), ("1", "y"), ("2", "y"), ("y", "y")):
        S_old = m_prev["S" + i + j]
        scatter["S" + i + j] = lf * S_old + dt * lf * W_prev / W * delta[i] * delta[j]
        # West's update is the forgetting recursion of the raw moments: S + W m m^T = l (S' + W' m' m'^T) + dt x x^T
        check_zero(scatter["S" + i + j] + W * means[i] * means[j]
                   - (lf * (S_old + W_prev * mp[i] * mp[j]) + dt * xs[i] * xs[j]),
                   rf"the scatter $S_{{{i}{j}}}$ and the means are those of the forgotten sums")
    for k in xs:
        check_zero(W * means[k] - (lf * W_prev * mp[k] + dt * xs[k]), rf"the mean $m_{k}$ of the forgotten sums")
    # the solve: substitution into the ridge objective's gradient
    M = {k: m_new[k] for k in MOMENTS}
    det = (M["S11"] + r_a) * (M["S22"] + r_b) - M["S12"] ** 2
    rhs1, rhs2 = M["S1y"] + r_a * p_0, M["S2y"] + r_b * q_0
    al = ((M["S22"] + r_b) * rhs1 - M["S12"] * rhs2) / det
    be = ((M["S11"] + r_a) * rhs2 - M["S12"] * rhs1) / det
    cf = M["my"] - al * M["m1"] - be * M["m2"]
    # J/W = (my - c - alpha m1 - beta m2)^2 + (Syy - 2 alpha S1y - 2 beta S2y + alpha^2 S11 + 2 alpha beta S12
    #       + beta^2 S22)/W + (r_alpha (alpha - p_0)^2 + r_beta (beta - q_0)^2)/W, the weighted mean squared residual
    #       with the ridge
    J_data = (W_new * (M["my"] - c_fit - alpha * M["m1"] - beta * M["m2"]) ** 2 + M["Syy"] - 2 * alpha * M["S1y"]
              - 2 * beta * M["S2y"] + alpha**2 * M["S11"] + 2 * alpha * beta * M["S12"] + beta**2 * M["S22"])
    J = J_data + r_a * (alpha - p_0)**2 + r_b * (beta - q_0)**2
    # J_data is the record's weighted squared residual: with the raw moments Q_ij = S_ij + W m_i m_j (the
    # forgotten sums of x_i x_j dt), sum (y - c - p x1 - q x2)^2 dt expands to exactly J_data
    Q = {ij: M["S" + ij] + W_new * M["m" + ij[0]] * M["m" + ij[1]] for ij in ("11", "12", "22", "1y", "2y", "yy")}
    raw = (Q["yy"] + c_fit**2 * W_new + alpha**2 * Q["11"] + beta**2 * Q["22"] - 2 * c_fit * W_new * M["my"]
           - 2 * alpha * Q["1y"] - 2 * beta * Q["2y"] + 2 * c_fit * alpha * W_new * M["m1"]
           + 2 * c_fit * beta * W_new * M["m2"] + 2 * alpha * beta * Q["12"])
    check_zero(raw - J_data, r"the data term of $J$ is the forgotten sum of the squared residuals")
    sol = {alpha: al, beta: be, c_fit: cf}
    for v_ in (c_fit, alpha, beta):
        check_zero(J.diff(v_).subs(sol), rf"$\partial J/\partial {sp.latex(v_)}=0$ at the solution")
    # what the fitted model leaves unexplained: the weighted squared residual of the record at the solution
    # (the mean term vanishes there), and the force-gain row (P11, P12) of the ridge-regularised inverse
    # scatter: R P11 bounds the force-gain error a residual persisting over the whole record can hide
    rss = (M["Syy"] - 2 * al * M["S1y"] - 2 * be * M["S2y"] + al**2 * M["S11"] + 2 * al * be * M["S12"]
           + be**2 * M["S22"])
    check_zero(rss - J_data.subs(sol), r"the residual sum $R$ is the data term of $J$ at the solution")
    P11 = (M["S22"] + r_b) / det
    P12 = -M["S12"] / det
    check_zero((M["S11"] + r_a) * P11 + M["S12"] * P12 - 1,
               r"$(P_{11},P_{12})$ is the inverse's first column: $(S+\mathrm{diag}(r))P=I$, row 1")
    check_zero(M["S12"] * P11 + (M["S22"] + r_b) * P12,
               r"$(P_{11},P_{12})$ is the inverse's first column: $(S+\mathrm{diag}(r))P=I$, row 2")
    register("control.fit", "The model fit",
             solution=((W_new, W), *((m_new["m" + k], means[k]) for k in xs),
                       *((m_new[k], scatter[k]) for k in scatter), (alpha, al), (beta, be), (c_fit, cf),
                       (sp.Symbol("R"), rss), (sp.Symbol("P_11"), P11), (sp.Symbol("P_12"), P12)),
             symbols=(((sp.Symbol("x_1"), sp.Symbol("x_2")), "the step's regressors: $-\\bar f/f_\\max$, "
                                                             "$-b|\\bar w|\\bar w/f_\\max$"),
                      (T_fit, "the fit's memory (s)"),
                      ((W_prev, *m_prev.values()), "the fit's weight (s), means and scatters before the step"), ((r_a, r_b), "the ridge (s): the scatter below which "
                                                                    "a parameter stays near its anchor"),
                      ((p_0, q_0), "the ridge's anchor: the nominal (0, 0) or the last model the record showed"),
                      ((alpha, beta), "the model's errors: the true plant is $a/(1-p)$, $(1+q)b/(1-p)$"),
                      (c_fit, "the current times $1-p$, in $f_\\max$"),
                      (sp.Symbol("R"), "the record's weighted squared residual at the solution, the force in "
                                       "$f_\\max$ (s)"),
                      ((sp.Symbol("P_11"), sp.Symbol("P_12")), "the force-gain row of the inverse of the scatter "
                                                                   "with the ridge (1/s)")),
             substituted=r"the true plant into the observer's lumped force; West's update into the forgotten sums; "
                         r"the solution into the gradient of the ridge objective and into its data term; $P$ into "
                         r"$(S+\mathrm{diag}(r))P=I$.",
             note=r"Not in the paper. The fitted $a/(1-p)$, $(1+q)b/(1-p)$ are the model the controller plans "
                  r"(buoyancy first raised by the fit's doubt), brakes and holds with; the disturbance estimate is then what that model misses. The regressors "
                  r"are the applied force and the drag, not the acceleration, which the swell drives.")
    return {"x1": x1, "x2": x2, "W": W, **{"m" + k: means[k] for k in xs}, **scatter, "p": al, "q": be, "c_fit": cf,
            "rss": rss, "P11": P11, "P12": P12}


# the engine's push fading under the brake: its ramp's time to neutral over the stop's time
r_fade, t_stop, t_time = sp.symbols("r t_s t", positive=True)
E0_s = sp.Symbol("E_0", positive=True)


def fade_shares() -> tuple[sp.Expr, sp.Expr]:
    """g(r) for a push that has faded before the stop (r <= 1) and for one that has not (r >= 1)."""
    return r_fade - r_fade**2 / 3, 1 - 1 / (3 * r_fade)


@supports("control.fade")
def engine_fade() -> dict[str, sp.Expr]:
    """The constant force that does the work of an engine push fading under the brake: at the brake's start
    the engine pushes E0 toward the target and ramps to neutral in t_e; the brake stops the vehicle in t_s at
    a near-constant deceleration, w = w0 (1 - t/t_s) over D = w0 t_s/2. The stop's energy balance asks for the
    work the push does over the distance, so the push counts as its mean over the distance travelled,
    E0 g(r), r = t_e/t_s: g = r - r^2/3 if the push has faded before the stop (r <= 1), 1 - 1/(3 r) if not.
    Counted as constant (g = 1), a slow engine's fading push asked the brake for more thrust than the stop
    needs, so the brake started early and the vehicle stopped short, to creep the rest."""
    g_short, g_long = fade_shares()
    t_e = r_fade * t_stop
    w_rel = 1 - t_time / t_stop  # w/w0
    dist = t_stop / 2  # D/w0
    push_short = sp.integrate(E0_s * (1 - t_time / t_e) * w_rel, (t_time, 0, t_e)) / dist
    push_long = sp.integrate(E0_s * (1 - t_time / t_e) * w_rel, (t_time, 0, t_stop)) / dist
    check_zero(push_short - E0_s * g_short, r"$\frac{1}{D}\int_0^{t_e}E\,w\,\mathrm{d}t=E_0(r-r^2/3)$ for $r\le1$")
    check_zero(push_long - E0_s * g_long, r"$\frac{1}{D}\int_0^{t_s}E\,w\,\mathrm{d}t=E_0(1-\frac{1}{3r})$ for $r\ge1$")
    check_zero(g_short.subs(r_fade, 1) - g_long.subs(r_fade, 1), r"the two forms meet at $r=1$")
    check_zero(sp.integrate(w_rel, (t_time, 0, t_stop)) - dist, r"$\int_0^{t_s}w\,\mathrm{d}t=D$")
    register("control.fade", "The engine's push fading under the brake",
             solution=((sp.Symbol("g_<"), g_short), (sp.Symbol("g_>"), g_long)),
             symbols=((E0_s, "the engine's push toward the target as the brake starts (N)"),
                      (r_fade, "the engine's time to neutral at its rate, over the stop's time $2D/w_0$"),
                      ((sp.Symbol("g_<"), sp.Symbol("g_>")), "the share of $E_0$ that does the push's work over "
                                                            "the stop, the push faded before it ($r\\le1$) or not")),
             substituted=r"$E=E_0(1-t/t_e)$ and $w=w_0(1-t/t_s)$ into $\frac{1}{D}\int E\,w\,\mathrm{d}t$, "
                         r"$D=w_0t_s/2$, integrated to the push's end or the stop's.",
             note=r"Not in the paper. The brake counts the engine's push as $E_0g$ instead of $E_0$: the stop's "
                  r"energy balance with the push's work over the distance.")
    return {"g_short": g_short, "g_long": g_long}


@supports("control.slow")
def brake_speed() -> sp.Expr:
    """u(x) = w0^2 e^(-k) + (F/b) expm1(-k), k = 2 b x / a: the speed squared a distance x on under a constant
    braking force F (the stop's solution, control.stop, before its end is fixed, u = (w0^2 + F/b) e^(-k) - F/b,
    rewritten so that F/b does not cancel against itself where it dwarfs w0^2: a short step near a stop, where the
    first form's rounding, eps F/b, is many times u). The controller foresees the engine's brake ahead of the hold
    zone with it, a step at a time with the force held over each step (slow_margin), where F may also be negative,
    a push the engine still gives as it ramps: the solution is checked for a real F too."""
    u = speed_squared()
    F_any = sp.Symbol("F", real=True)
    u_any = u.subs(F_s, F_any)
    check_zero(a / 2 * u_any.diff(x_s) + F_any + b * u_any, r"with a real $F$ (a push: $F<0$) too")
    k = 2 * b * x_s / a
    printed = w0**2 * sp.exp(-k) + F_any / b * expm1(-k)  # no cancellation of F/b where it dwarfs w0^2
    check_zero(printed - u_any, r"printed with $\operatorname{expm1}$: the same $u$", how=expm1_as_exp)
    ut = sp.Function("u")(x_s)
    register("control.slow", "The speed under a constant brake",
             ode=(sp.Eq(a / 2 * ut.diff(x_s), -F_s - b * ut),), bare=(x_s,),
             conditions=((ut.subs(x_s, 0), w0**2),),
             solution=((ut, printed.subs(F_any, F_s)),),
             symbols=((x_s, "the distance travelled toward the target (m)"),
                      (w0, "the speed toward it at its start (m/s)"),
                      (F_s, "the constant decelerating force (N), the drag's besides; negative, a push"),
                      (ut, "the speed squared, $w^2$")),
             substituted=r"$u=w^2$, $\frac{\mathrm{d}u}{\mathrm{d}x}=2\dot w$ into $a\dot w=-F-bw^2$; the solution "
                         r"into the ODE and its start; the printed form, with $\operatorname{expm1}$ so that "
                         r"$F/b$ does not cancel where it dwarfs $w_0^2$, against the solution.",
             note=r"Not in the paper. Buoyancy first, ahead of the hold zone, the controller foresees where the "
                  r"engine's brake, ramped on past neutral, brings the vehicle: a step of the distance at a time, the "
                  r"engine's force held over each at its value in the step's middle.")
    return printed.subs(F_any, F_s)


c_out, c_back, t_reach = sp.symbols("c_out c_back t_r", positive=True)


@supports("control.reach")
def engine_reach() -> dict[str, sp.Expr]:
    """The most the engine can brake with and still be back at its base in time: ramping against the move at
    c_out for tau, then back at c_back for t_r - tau, its force peaks at c_out tau where the two meet,
    c_out tau = c_back (t_r - tau): P = c_out c_back t_r / (c_out + c_back) (the brake counts it as part of the
    thrust's reserve, the controller's brake_due_shared)."""
    tau = sp.Symbol("tau", positive=True)
    tau_meet = sp.solve(sp.Eq(c_out * tau, c_back * (t_reach - tau)), tau)[0]
    peak = sp.simplify(c_out * tau_meet)
    check_zero(peak / c_out + peak / c_back - t_reach, r"$P/c_{out}+P/c_{back}=t_r$: out and back in $t_r$")
    register("control.reach", "The engine's reach under the brake",
             solution=((sp.Symbol("P"), peak),),
             symbols=((c_out, "the engine's rate against the move (N/s)"), (c_back, "its rate back (N/s)"),
                      (t_reach, "the time it has, out and back (s)"),
                      (sp.Symbol("P"), "the largest force against the move it can reach and come back from (N)")),
             substituted=r"$P$ into the ramp out's time $P/c_{out}$ and the ramp back's $P/c_{back}$.",
             note=r"Not in the paper, whose brake keeps the engine neutral (segment 5).")
    return {"peak": peak}


F_h, e_abs, w_abs = sp.symbols("F_h e_abs w_abs", positive=True)


@supports("control.hold_rate")
def hold_rate_bounds() -> dict[str, sp.Expr]:
    """The hold's thrust (control.hold) has an error term a lambda^2 (z - z_t) and a speed term 2 a lambda w: the
    rate at which each alone asks for exactly the thrust F_h is lambda_e = sqrt(F_h / (a |e|)) and
    lambda_w = F_h / (2 a |w|); below both, neither term alone saturates the thruster."""
    lam_e = sp.sqrt(F_h / (a * e_abs))
    lam_w = F_h / (2 * a * w_abs)
    ft = hold_thrust()  # the law itself (its checks are its own result's)
    err_term = a * lam**2 * e_abs  # |a (-lambda^2 (z - z_t))| with |z - z_t| = e_abs
    speed_term = 2 * a * lam * w_abs  # |a (-2 lambda w)| with |w| = w_abs
    # the two terms are the hold law's: with the buoyancy and the estimate set aside, the law at rest |e| off
    # the target is the error term alone, and at the target moving at |w| (its drag set aside) the speed term
    check_zero(ft.subs({z: z_t + e_abs, w: 0}) + f_b + d_hat + err_term,
               r"the hold's error term is $-a\lambda^2|e|$ at $z=z_t+|e|$, $w=0$")
    check_zero(ft.subs({z: z_t, w: w_abs}) + f_b + d_hat - b * w_abs**2 + speed_term,
               r"the hold's speed term is $-2a\lambda|w|$ at $z=z_t$, $w=|w|$")
    check_zero(err_term.subs(lam, lam_e) - F_h, r"$a\lambda_e^2|e|=F_h$")
    check_zero(speed_term.subs(lam, lam_w) - F_h, r"$2a\lambda_w|w|=F_h$")
    register("control.hold_rate", "The rate of a hold within the thrust",
             solution=((sp.Symbol("lambda_e"), lam_e), (sp.Symbol("lambda_w"), lam_w)),
             symbols=((F_h, "the thrust the hold may use (N): the thruster's less its reserve"),
                      (e_abs, "the distance from the target (m)"), (w_abs, "the speed (m/s)"),
                      ((sp.Symbol("lambda_e"), sp.Symbol("lambda_w")), "the rates at which the error term, "
                                                                        "the speed term, asks for $F_h$ (1/s)")),
             substituted=r"$\lambda_e$ into the error term $a\lambda^2|e|$, $\lambda_w$ into the speed term "
                         r"$2a\lambda|w|$ of the hold (control.hold).",
             note=r"Not in the paper. The hold runs at $\min(\lambda, \lambda_e, \lambda_w)$: a weak thruster "
                  r"holds with a slower, unsaturated loop instead of a bang-bang limit cycle.")
    return {"lam_e": lam_e, "lam_w": lam_w}


x_swell = sp.Symbol("x", positive=True)


@supports("control.swell")
def swell_bound() -> dict[str, sp.Expr]:
    """What a swell A sin(omega t + phi) can do to a brake of T seconds, against a constant force A: the
    displacement it adds, from no speed of its own at the brake's start, is (A/m) int_0^T (T - s) sin(omega s +
    phi) ds = (A/m) (alpha sin phi + beta cos phi), alpha = (1 - cos x)/omega^2, beta = (x - sin x)/omega^2, x =
    omega T; at its worst phase sqrt(alpha^2 + beta^2), against the constant's A T^2/(2 m): the share rho(x) =
    2 sqrt((1 - cos x)^2 + (x - sin x)^2)/x^2, 1 for a swell slow against the brake, about 2/x for a fast one (its
    push turns before it adds up). |sin| <= 1 under the integral makes rho <= 1. The brake's reserve keeps rho of
    a swell's share (the controller's swell_reserve_share); drag and the brake's own changing force are left out,
    as a bound of what the swell adds to the brake's distance, not a model of the brake."""
    t_s, s_s, om, amp, mass = sp.symbols("T s omega A m", positive=True)
    phi = sp.Symbol("phi", real=True)
    alpha = (1 - sp.cos(om * t_s)) / om**2
    beta = (om * t_s - sp.sin(om * t_s)) / om**2
    delta = amp / mass * (alpha * sp.sin(phi) + beta * sp.cos(phi))
    # the displacement's own ODE: the swell's acceleration, from no displacement and no speed at the brake's start
    check_zero(delta.diff(t_s, 2) - amp / mass * sp.sin(om * t_s + phi),
               r"$\ddot\delta=\frac{A}{m}\sin(\omega T+\phi)$")
    check_zero(delta.subs(t_s, 0), r"$\delta(0)=0$")
    check_zero(delta.diff(t_s).subs(t_s, 0), r"$\dot\delta(0)=0$")
    const = amp * t_s**2 / (2 * mass)
    check_zero(const.diff(t_s, 2) - amp / mass, r"a constant $A$: $\delta_c=\frac{AT^2}{2m}$")
    # the worst phase: (alpha sin phi + beta cos phi)^2 + (alpha cos phi - beta sin phi)^2 = alpha^2 + beta^2 for
    # every phi, so R = sqrt(alpha^2 + beta^2) bounds the first and is reached where the second vanishes
    big_r = sp.sqrt(alpha**2 + beta**2)
    check_zero((alpha * sp.sin(phi) + beta * sp.cos(phi))**2 + (alpha * sp.cos(phi) - beta * sp.sin(phi))**2
               - big_r**2, r"$(\alpha\sin\phi+\beta\cos\phi)^2\le\alpha^2+\beta^2$, reached at the worst phase")
    rho = (amp / mass * big_r / const).subs(om, x_swell / t_s)
    plain = 2 * sp.sqrt((1 - sp.cos(x_swell))**2 + (x_swell - sp.sin(x_swell))**2) / x_swell**2
    check_zero(rho - plain, r"$\rho=2\sqrt{(1-\cos x)^2+(x-\sin x)^2}/x^2$, $x=\omega T$")
    # printed with 1 - cos x = 2 sin^2(x/2): no cancellation for a short brake, where cos x is near 1
    printed = 2 * sp.sqrt(4 * sp.sin(x_swell / 2)**4 + (x_swell - sp.sin(x_swell))**2) / x_swell**2
    check_zero(printed - plain, r"printed with $4\sin^4(x/2)=(1-\cos x)^2$: the same $\rho$",
               how=lambda e: sp.simplify(sp.expand_trig(e.subs(x_swell, 2 * sp.Symbol("h", positive=True)))))
    if sp.limit(printed, x_swell, 0) != 1:
        raise DerivationError("the swell's share is not 1 for a swell slow against the brake")
    rho_s = sp.Symbol("rho")
    register("control.swell", "A swell's share of the brake's reserve",
             solution=((rho_s, printed),),
             symbols=((x_swell, r"the swell's phase over the brake, $\omega T$ (rad)"),
                      (rho_s, "the swell's worst added distance over the brake, against a constant force of its "
                              "amplitude's")),
             substituted=r"$\delta=\frac{A}{m}(\alpha\sin\phi+\beta\cos\phi)$ into $\ddot\delta=\frac{A}{m}"
                         r"\sin(\omega T+\phi)$ and its start; the worst phase into $\alpha\sin\phi+\beta\cos\phi$; "
                         r"the printed form against $\sqrt{\alpha^2+\beta^2}$ over $\frac{T^2}{2}$, and its limit 1 "
                         r"at $x\to0$.",
             note=r"Not in the paper. A bound: drag and the brake's own force are left out, and $\rho\le1$ since "
                  r"$|\sin|\le1$ under the integral.")
    return {"rho": printed}


@supports("control.brake_time")
def brake_time_bound() -> sp.Expr:
    """The shortest a brake on the constant force F (the drag's besides) can last from w0: a w0 / (F + b w0^2),
    the time the start's deceleration, the largest of the brake's (the drag falls with the speed), takes to stop
    it. The stop's own time, a atan(r) / sqrt(b F) with r = w0 sqrt(b / F), exceeds it by a / sqrt(b F) times the
    integral over (0, r) of 1/(1 + u^2) - 1/(1 + r^2), which is >= 0. The controller times a swell's share of the
    brake over it (swell_reserve_share): the shorter the brake, the more of the swell adds up over it."""
    t_lo = a * w0 / (F_s + b * w0**2)
    check_zero(w0 - (F_s + b * w0**2) / a * t_lo, r"the start's deceleration stops $w_0$ in $T_{lo}$")
    t_var = sp.Symbol("t", positive=True)
    r = w0 * sp.sqrt(b / F_s)
    w_t = sp.sqrt(F_s / b) * sp.tan(sp.atan(r) - sp.sqrt(b * F_s) / a * t_var)
    t_stop = a / sp.sqrt(b * F_s) * sp.atan(r)
    check_zero(a * w_t.diff(t_var) + F_s + b * w_t**2, r"$w(t)$ solves $a\dot w=-F-bw^2$")
    check_zero(w_t.subs(t_var, 0) - w0, r"$w(0)=w_0$")
    check_zero(w_t.subs(t_var, t_stop), r"$w(T)=0$ at $T=\frac{a}{\sqrt{bF}}\arctan r$")
    u, r_s = sp.symbols("u r", positive=True)
    gap = a / sp.sqrt(b * F_s) * sp.integrate(1 / (1 + u**2) - 1 / (1 + r_s**2), (u, 0, r_s))
    check_zero(gap.subs(r_s, r) - (t_stop - t_lo), r"$T-T_{lo}=\frac{a}{\sqrt{bF}}\int_0^r\left(\frac{1}{1+u^2}"
               r"-\frac{1}{1+r^2}\right)\mathrm{d}u\ge0$")
    register("control.brake_time", "The shortest brake",
             solution=((sp.Symbol("T_lo"), t_lo),),
             symbols=((w0, "the speed toward the target at the brake's start (m/s)"),
                      (F_s, "the constant decelerating force (N), the drag's besides"),
                      (sp.Symbol("T_lo"), "the least time the brake takes to stop (s)")),
             substituted=r"$T_{lo}$ into the start's deceleration; $w(t)=\sqrt{F/b}\tan(\arctan r-\sqrt{bF}t/a)$ "
                         r"into the ODE, its start and its stop at $T$; $T-T_{lo}$ against the integral of a "
                         r"non-negative integrand.",
             note=r"Not in the paper. The controller times a swell's share of the brake's reserve over $T_{lo}$.")
    return t_lo
