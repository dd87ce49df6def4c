/* hugtot_sim: the online controller in closed loop against a true plant (see hugtot_sim.h). C99 and libm. */
#include "hugtot_sim.h"

#include <math.h>
#include <stddef.h>

static const double TWO_PI = 6.283185307179586;
/* classical RK4 is stable for h * rate <= 2.785 on a real negative eigenvalue (hugtot.closed_loop.RK4_STABLE) */
static const double RK4_STABLE = 2.78;
static const double SETTLE_BAND = 0.01; /* m */

/* d(t), summed in the order of the expression string hugtot.campaign writes (so both give the same bits) */
static double disturbance(const hugtot_sim_disturbance *d, double t)
{
    double f = d->current + d->step * (t - d->t_step >= 0.0 ? 1.0 : 0.0);
    int i;
    for (i = 0; i < d->n_sines; ++i) f = f + d->amp[i] * sin(TWO_PI * t / d->period[i] + d->phase[i]);
    return f;
}

/* heave acceleration of the plant under the net force f of the actuators and the disturbance dt (N) */
static double heave(const hugtot_vehicle *p, double dist, double w, double f)
{
    return (f + dist - p->b * fabs(w) * w) / p->a;
}

static int finite_positive(double x) { return isfinite(x) && x > 0.0; }

static int plant_ok(const hugtot_vehicle *p)
{
    return p && finite_positive(p->a) && finite_positive(p->b) && finite_positive(p->f_max) && isfinite(p->f_min)
           && p->f_min < 0.0 && finite_positive(p->c_up) && finite_positive(p->c_down);
}

static int disturbance_ok(const hugtot_sim_disturbance *d)
{
    int i;
    if (!d || !isfinite(d->current) || !isfinite(d->step) || !isfinite(d->t_step) || d->n_sines < 0
        || d->n_sines > HUGTOT_SIM_SINES)
        return 0;
    for (i = 0; i < d->n_sines; ++i)
        if (!isfinite(d->amp[i]) || !finite_positive(d->period[i]) || !isfinite(d->phase[i])) return 0;
    return 1;
}

static void clear(hugtot_sim_result *out, int code)
{
    out->code = code;
    out->settled = 0;
    out->commands_within_limits = 1;
    out->steps = 0;
    out->settle_time = NAN;
    out->overshoot = 0.0;
    out->final_error = NAN;
    out->thruster_impulse = 0.0;
    out->cruise_thruster_impulse = 0.0;
}

/* whether the commands keep the nominal limits: force within +-f_max and |f_min|, the buoyancy command within
 * a step's c_up, c_down of the measured force (to rounding) */
static int within_limits(const hugtot_vehicle *v, double dt, int first, double fb, double fb_cmd, double ft_cmd)
{
    if (fabs(fb_cmd) > v->f_max * (1 + 1e-12) || fabs(ft_cmd) > -v->f_min * (1 + 1e-12)) return 0;
    if (!first && (fb_cmd - fb > v->c_up * dt * (1 + 1e-9) + 1e-12 * v->f_max
                   || fb - fb_cmd > v->c_down * dt * (1 + 1e-9) + 1e-12 * v->f_max))
        return 0;
    return 1;
}

int hugtot_sim_online(const hugtot_vehicle *nominal, const hugtot_vehicle *plant, const hugtot_smc_gains *gains,
                      int assist, double z0, double w0, double fb0, double z_to, double dt, double t_end,
                      const hugtot_sim_disturbance *d, hugtot_sim_result *out, double *trace)
{
    hugtot_controller c;
    hugtot_state m;
    double t = 0.0, z = z0, w = w0, fb = fb0, s, zone, steps, d_start;
    long k, n;
    int code, settled;
    if (!out) return HUGTOT_SIM_E_ARGUMENT;
    clear(out, HUGTOT_SIM_E_ARGUMENT);
    if (!plant_ok(plant) || !disturbance_ok(d) || !isfinite(z0) || !isfinite(w0) || !isfinite(fb0)
        || fabs(fb0) > plant->f_max || !isfinite(z_to) || !finite_positive(dt) || !finite_positive(t_end))
        return out->code;
    steps = ceil(t_end / dt - 1e-9);
    if (!(steps <= (double)HUGTOT_SIM_MAX_STEPS)) return out->code;
    n = (long)steps;
    code = hugtot_controller_init(&c, nominal, gains, z_to, assist);
    if (code) {
        out->code = code;
        return code;
    }
    s = z_to >= z0 ? 1.0 : -1.0;
    zone = fmax(1.0, 0.05 * fabs(z_to - z0));
    settled = fabs(z - z_to) <= SETTLE_BAND;
    out->code = 0;
    out->settle_time = settled ? 0.0 : NAN;
    out->overshoot = fmax(0.0, s * (z - z_to));
    d_start = disturbance(d, t);
    for (k = 0;; ++k) {
        double fb_cmd, ft_cmd, ft, up, fb1, fm, d_mid, d_end, h = dt;
        double k1z, k1w, k2z, k2w, k3z, k3w, k4z, k4w;
        m.z = z;
        m.w = w;
        m.f_buoyancy = fb;
        m.w_dot = NAN;
        m.f_thrust = NAN;
        code = hugtot_controller_step(&c, t, &m, &fb_cmd, &ft_cmd);
        if (code) {
            out->code = code;
            break;
        }
        if (!within_limits(nominal, dt, k == 0, fb, fb_cmd, ft_cmd)) out->commands_within_limits = 0;
        /* the true thruster and engine */
        ft = fmin(fmax(ft_cmd, plant->f_min), -plant->f_min);
        if (trace) {
            double *row = trace + 7 * k;
            row[0] = t; row[1] = z; row[2] = w; row[3] = fb; row[4] = ft; row[5] = fb_cmd; row[6] = ft_cmd;
        }
        if (k == n) break;
        up = fmin(fmax(fb_cmd - fb, -plant->c_down * h), plant->c_up * h);
        fb1 = fmin(fmax(fb + up, -plant->f_max), plant->f_max);
        fm = 0.5 * (fb + fb1);
        out->thruster_impulse += fabs(ft) * h;
        if (fabs(z - z_to) > zone) out->cruise_thruster_impulse += fabs(ft) * h;
        /* classical RK4, the engine's force linear over the step, the thrust held; d at the step's start, middle
         * (both middle stages) and end, each evaluated once (hugtot.simulate evaluates the same times) */
        d_mid = disturbance(d, t + 0.5 * h);
        d_end = disturbance(d, t + h);
        k1z = w;
        k1w = heave(plant, d_start, w, fb + ft);
        k2z = w + 0.5 * h * k1w;
        k2w = heave(plant, d_mid, k2z, fm + ft);
        k3z = w + 0.5 * h * k2w;
        k3w = heave(plant, d_mid, k3z, fm + ft);
        k4z = w + h * k3w;
        k4w = heave(plant, d_end, k4z, fb1 + ft);
        z += h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
        w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
        fb = fb1;
        out->steps = k + 1;
        if (!(isfinite(z) && isfinite(w)) || 2.0 * plant->b * fabs(w) * h / plant->a > RK4_STABLE) {
            out->code = HUGTOT_SIM_E_DIVERGED;
            break;
        }
        /* the next step's start is (k + 1) dt, which rounding may put off t + h: then d is evaluated anew */
        d_start = (double)(k + 1) * dt == t + h ? d_end : disturbance(d, (double)(k + 1) * dt);
        t = (double)(k + 1) * dt;
        out->overshoot = fmax(out->overshoot, s * (z - z_to));
        if (fabs(z - z_to) > SETTLE_BAND) {
            settled = 0;
        } else if (!settled) {
            settled = 1;
            out->settle_time = t;
        }
    }
    out->final_error = fabs(z - z_to);
    out->settled = out->code == 0 && settled;
    if (!out->settled) out->settle_time = NAN;
    return out->code;
}
