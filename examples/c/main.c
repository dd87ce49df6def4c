/* hugtot example: plan a time-optimal dive, then run the vehicle's 1 Hz loop along the plan.
 *
 *   hugtot_example [Z_FROM Z_TO]      depths in m, positive down (default 0 40)
 *
 * Prints the plan as "#" comment lines, then one CSV row per second: the planned depth, heave
 * velocity, acceleration and the two actuator forces (the same columns as `hugtot plan --out -`).
 * Exit status 0, or 1 with the planner's message on stderr, or 2 on bad arguments. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "hugtot.h"

#define LOOP_PERIOD_S 1.0  /* the control loop's period, s (1 Hz) */
#define DEPTH_LIMIT_M 11000.0 /* the deepest ocean, m: commands beyond are refused, not planned */

/* a depth argument: a number of metres within +-DEPTH_LIMIT_M, else -1 */
static int parse_depth(const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    *out = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !(fabs(*out) <= DEPTH_LIMIT_M)) {
        fprintf(stderr, "hugtot_example: a depth must be a number of m within +-%g m: '%s'\n", DEPTH_LIMIT_M,
                text);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    /* the paper's vehicle (Vu et al., Table 2): SI units, z and w positive down */
    const hugtot_vehicle vehicle = {
        50.5,   /* a: mass plus added mass, kg */
        10.0,   /* b: quadratic heave damping, kg/m */
        3.43,   /* f_max: largest net buoyancy force, N */
        -10.0,  /* f_min: thruster braking force, N (< 0) */
        0.1715, /* c_up: rate at which the buoyancy force may rise, N/s */
        0.1715, /* c_down: rate at which it may fall, N/s */
    };
    double z_from = 0.0, z_to = 40.0;
    hugtot_trajectory plan;
    hugtot_state desired;
    int code;
    long k;

    if (argc != 1 && argc != 3) {
        fprintf(stderr, "usage: hugtot_example [Z_FROM Z_TO]   (depths in m, positive down)\n");
        return 2;
    }
    if (argc == 3 && (parse_depth(argv[1], &z_from) != 0 || parse_depth(argv[2], &z_to) != 0))
        return 2;

    /* once per move (about a microsecond): the whole time-optimal plan */
    code = hugtot_plan(&vehicle, z_from, z_to, &plan);
    if (code != 0) {
        fprintf(stderr, "hugtot_example: %s\n", hugtot_strerror(code));
        return 1;
    }
    printf("# plan %.17g m -> %.17g m, regime %d (0 none, 1 hold, 2 peak), direction %+d\n", plan.z0, plan.z5,
           plan.regime, plan.direction);
    printf("# t1 %.17g s  t3 %.17g s  t4 %.17g s  t5 %.17g s  peak buoyancy force %.17g N\n", plan.t1, plan.t3,
           plan.t4, plan.t5, plan.peak_force);
    printf("t_s,z_m,w_m_per_s,w_dot_m_per_s2,f_buoyancy_N,f_thrust_N\n");

    /* the control loop, one pass per period until the planned arrival */
    for (k = 0;; ++k) {
        const double t = (double)k * LOOP_PERIOD_S; /* time since the start of the move, s */
        if (hugtot_sample(&vehicle, &plan, t, &desired) != 0)
            return 1;
        /* A vehicle with ideal actuators could track `desired` with the paper's SMC
         * (hugtot_smc_force(&vehicle, &gains, &desired, z, w), eqs. 71-73); a real one runs the online
         * controller instead, which replans from the measured state every step: controller.c.
         * This example only prints the plan. */
        printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, desired.z, desired.w, desired.w_dot,
               desired.f_buoyancy, desired.f_thrust);
        if (t >= plan.t5)
            break; /* arrived: at rest at z5 from here on */
    }
    return 0;
}
