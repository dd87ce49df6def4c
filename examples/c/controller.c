/* hugtot controller example: the online depth controller in a vehicle's 10 Hz loop.
 *
 *   hugtot_controller_example [Z_FROM Z_TO]      depths in m, positive down (default 0 40)
 *
 * The vehicle here is simulated (a heavier, draggier plant than the controller believes, a slower engine,
 * and a current with a swell) so that the example runs anywhere; on a vehicle, the three lines marked
 * SENSORS and ACTUATORS are its drivers. Prints one CSV row per second (time, depth, velocity, the engine's
 * force, the thrust, the controller's mode) and the arrival. Exit status 0 when the vehicle has settled
 * within 1 cm of the target, 1 when not (or on a controller error), 2 on bad arguments. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "hugtot.h"

#define LOOP_PERIOD_S 0.1     /* the control loop's period, s (10 Hz) */
#define DEPTH_LIMIT_M 11000.0 /* the deepest ocean, m */
#define RUN_S 200.0           /* how long the example flies, s */

static int parse_depth(const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    *out = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !(fabs(*out) <= DEPTH_LIMIT_M)) {
        fprintf(stderr, "hugtot_controller_example: a depth must be a number of m within +-%g m: '%s'\n",
                DEPTH_LIMIT_M, text);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    /* what the controller believes: the paper's vehicle (SI units, z and w positive down) */
    const hugtot_vehicle nominal = {50.5, 10.0, 3.43, -10.0, 0.1715, 0.1715};
    /* the gains: only lambda (1/s), the rate of the final hold, is the controller's */
    const hugtot_smc_gains gains = {2.0, 0.1, 2.0, 0.01};
    /* the simulated vehicle: 10 % heavier, 20 % draggier, an engine 10 % slower */
    const double a = 1.1 * nominal.a, b = 1.2 * nominal.b, c_rate = 0.9 * nominal.c_up;
    double z_from = 0.0, z_to = 40.0, z, w = 0.0, fb = 0.0, settled_at = -1.0;
    hugtot_controller ctl;
    hugtot_state measured = {0.0, 0.0, 0.0, 0.0, 0.0};
    int code;
    long k, n = (long)(RUN_S / LOOP_PERIOD_S);

    if (argc != 1 && argc != 3) {
        fprintf(stderr, "usage: hugtot_controller_example [Z_FROM Z_TO]   (depths in m, positive down)\n");
        return 2;
    }
    if (argc == 3 && (parse_depth(argv[1], &z_from) != 0 || parse_depth(argv[2], &z_to) != 0))
        return 2;
    code = hugtot_controller_init(&ctl, &nominal, &gains, z_to, HUGTOT_ASSIST_NONE);
    if (code != 0) {
        fprintf(stderr, "hugtot_controller_example: %s\n", hugtot_strerror(code));
        return 1;
    }
    z = z_from;
    printf("t_s,z_m,w_m_per_s,f_buoyancy_N,f_thrust_N,mode\n");
    for (k = 0; k <= n; ++k) {
        const double t = (double)k * LOOP_PERIOD_S;
        const double current = 0.15 + 0.1 * sin(0.2 * t); /* N, down */
        double fb_cmd, ft_cmd, step, h, sub;
        int i;
        /* SENSORS: the depth (m), the heave velocity (m/s), the engine's present net buoyancy force (N) */
        measured.z = z;
        measured.w = w;
        measured.f_buoyancy = fb;
        code = hugtot_controller_step(&ctl, t, &measured, &fb_cmd, &ft_cmd);
        if (code != 0) {
            fprintf(stderr, "hugtot_controller_example: %s\n", hugtot_strerror(code));
            return 1;
        }
        if (k % 10 == 0)
            printf("%.6g,%.6g,%.6g,%.6g,%.6g,%s\n", t, z, w, fb, ft_cmd,
                   ctl.mode == HUGTOT_MODE_CRUISE ? "cruise"
                   : ctl.mode == HUGTOT_MODE_SLOW ? "slow"
                   : ctl.mode == HUGTOT_MODE_BRAKE ? "brake" : "hold");
        if (fabs(z - z_to) > 0.01)
            settled_at = -1.0;
        else if (settled_at < 0.0)
            settled_at = t;
        /* ACTUATORS: the engine toward fb_cmd at its rate, the thruster at ft_cmd. Here: the simulated
         * vehicle over the period, in ten Euler substeps */
        step = fmin(fmax(fb_cmd - fb, -c_rate * LOOP_PERIOD_S), c_rate * LOOP_PERIOD_S);
        h = LOOP_PERIOD_S / 10.0;
        for (i = 0; i < 10; ++i) {
            sub = fb + step * (i + 0.5) / 10.0;
            w += h * (sub + ft_cmd + current - b * fabs(w) * w) / a;
            z += h * w;
        }
        fb += step;
    }
    if (settled_at < 0.0) {
        printf("# not settled within 1 cm of %g m after %g s (at %.4f m)\n", z_to, RUN_S, z);
        return 1;
    }
    printf("# settled within 1 cm of %g m from %.1f s on; at %.5f m after %g s\n", z_to, settled_at, z, RUN_S);
    return 0;
}
