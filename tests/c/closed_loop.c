/* A closed loop written in C: hugtot_controller_step against a true plant with a limited engine.
 *
 * The plant is a_p w' + b_p |w| w = f_b + f_t + d(t), integrated by classical RK4 over steps of dt. The
 * engine moves from its force toward the command at most c_up_p dt up or c_down_p dt down per step and
 * saturates at +-f_max_p, its force linear over the step; the thruster holds its command (saturated at
 * |f_min_p|) over the step. The controller is given the measured depth, velocity and the engine's force
 * at each step. The same plant is hugtot.simulate's (actuators="limited" with the online controller).
 *
 * stdin, one scenario per line (whitespace separated, C99 hex or decimal floats):
 *   nominal a b f_max f_min c_up c_down   plant a b f_max f_min c_up c_down   lambda phi D eta
 *   z0 z_to assist dt t_end   d0 step_amp step_t sin1_amp sin1_period sin2_amp sin2_period   trace
 * d(t) = d0 + step_amp [t >= step_t] + sin1_amp sin(2 pi t / sin1_period) + sin2_amp sin(2 pi t / sin2_period).
 * stdout: with trace 1, "t z w fb ft fb_cmd ft_cmd" for every step then "end"; always a line
 *   "result code settle overshoot final cruise_impulse impulse limit_violation"
 * with settle -1 when it never settles within 1 cm. */
#include "hugtot.h"

#include <math.h>
#include <stdio.h>

typedef struct {
    double d0, step_amp, step_t, s1, p1, s2, p2;
} disturbance;

static const double TWO_PI = 6.283185307179586;

static double dist(const disturbance *d, double t)
{
    double f = d->d0 + (t >= d->step_t ? d->step_amp : 0.0);
    if (d->p1 > 0.0) f += d->s1 * sin(TWO_PI * t / d->p1);
    if (d->p2 > 0.0) f += d->s2 * sin(TWO_PI * t / d->p2);
    return f;
}

static double accel(const hugtot_vehicle *p, const disturbance *d, double t, double w, double fb, double ft)
{
    return (fb + ft + dist(d, t) - p->b * fabs(w) * w) / p->a;
}

int main(void)
{
    hugtot_vehicle nom, pl;
    hugtot_smc_gains g;
    disturbance d;
    double z0, z_to, dt, t_end;
    int assist, trace;
    while (scanf("%lf %lf %lf %lf %lf %lf", &nom.a, &nom.b, &nom.f_max, &nom.f_min, &nom.c_up, &nom.c_down) == 6) {
        hugtot_controller c;
        hugtot_state m;
        double t = 0.0, z, w = 0.0, fb = 0.0, settle = 0.0, overshoot = 0.0, cruise = 0.0, impulse = 0.0;
        double zone, s;
        long k, n;
        int code, violation = 0, settled = 1;
        if (scanf("%lf %lf %lf %lf %lf %lf", &pl.a, &pl.b, &pl.f_max, &pl.f_min, &pl.c_up, &pl.c_down) != 6) return 2;
        if (scanf("%lf %lf %lf %lf", &g.lambda, &g.phi, &g.D, &g.eta) != 4) return 2;
        if (scanf("%lf %lf %d %lf %lf", &z0, &z_to, &assist, &dt, &t_end) != 5) return 2;
        if (scanf("%lf %lf %lf %lf %lf %lf %lf %d", &d.d0, &d.step_amp, &d.step_t, &d.s1, &d.p1, &d.s2, &d.p2,
                  &trace) != 8) return 2;
        code = hugtot_controller_init(&c, &nom, &g, z_to, assist);
        z = z0;
        s = z_to >= z0 ? 1.0 : -1.0;
        zone = fmax(1.0, 0.05 * fabs(z_to - z0));
        n = (long)ceil(t_end / dt - 1e-9);
        for (k = 0; k < n && code == 0; ++k) {
            double fb_cmd, ft_cmd, ft, up, fb1, h = dt;
            double k1z, k1w, k2z, k2w, k3z, k3w, k4z, k4w;
            m.z = z; m.w = w; m.f_buoyancy = fb; m.w_dot = NAN; m.f_thrust = NAN;
            code = hugtot_controller_step(&c, t, &m, &fb_cmd, &ft_cmd);
            if (code) break;
            /* the commands stay inside the nominal limits (to rounding) */
            if (fabs(fb_cmd) > nom.f_max * (1 + 1e-12) || fabs(ft_cmd) > -nom.f_min * (1 + 1e-12)) violation = 1;
            if (k > 0 && (fb_cmd - fb > nom.c_up * dt * (1 + 1e-9) + 1e-12 * nom.f_max
                          || fb - fb_cmd > nom.c_down * dt * (1 + 1e-9) + 1e-12 * nom.f_max)) violation = 1;
            if (trace) printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, z, w, fb, fmin(fmax(ft_cmd, pl.f_min), -pl.f_min),
                              fb_cmd, ft_cmd);
            /* the true engine and thruster */
            ft = fmin(fmax(ft_cmd, pl.f_min), -pl.f_min);
            up = fmin(fmax(fb_cmd - fb, -pl.c_down * h), pl.c_up * h);
            fb1 = fmin(fmax(fb + up, -pl.f_max), pl.f_max);
            if (fabs(z - z_to) > zone) cruise += fabs(ft) * h;
            impulse += fabs(ft) * h;
            /* RK4, the engine's force linear over the step */
            k1z = w;
            k1w = accel(&pl, &d, t, w, fb, ft);
            k2z = w + 0.5 * h * k1w;
            k2w = accel(&pl, &d, t + 0.5 * h, k2z, 0.5 * (fb + fb1), ft);
            k3z = w + 0.5 * h * k2w;
            k3w = accel(&pl, &d, t + 0.5 * h, k3z, 0.5 * (fb + fb1), ft);
            k4z = w + h * k3w;
            k4w = accel(&pl, &d, t + h, k4z, fb1, ft);
            z += h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
            w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
            fb = fb1;
            t = (double)(k + 1) * dt;
            overshoot = fmax(overshoot, s * (z - z_to));
            if (fabs(z - z_to) > 0.01) {
                settled = 0;
            } else if (!settled) {
                settled = 1;
                settle = t;
            }
        }
        if (trace) printf("end\n");
        printf("result %d %.17g %.17g %.17g %.17g %.17g %d\n", code, settled ? settle : -1.0, overshoot, fabs(z - z_to),
               cruise, impulse, violation);
        fflush(stdout);
    }
    return 0;
}
