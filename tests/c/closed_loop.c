/* A closed loop written in C: hugtot_controller_step against a true plant with a limited engine, through
 * hugtot_sim_online (src/hugtot/csrc/hugtot_sim.c: the RK4 plant, the limited engine and thruster, the
 * settle, overshoot and impulse figures), driven from stdin for the tests.
 *
 * stdin, one scenario per line (whitespace separated, C99 hex or decimal floats):
 *   nominal a b f_max f_min c_up c_down   plant a b f_max f_min c_up c_down   lambda phi D eta
 *   z0 z_to assist dt t_end   current step t_step n_sines (amp period phase) x n_sines   trace
 * d(t) = current + step [t >= t_step] + sum amp_i sin(2 pi t / period_i + phase_i).
 * stdout: with trace 1, "t z w fb ft fb_cmd ft_cmd" for every step point (t = 0 .. t_end) then "end";
 *   always a line "result code settle overshoot final cruise_impulse impulse limit_violation"
 * with settle -1 when it never settles within 1 cm. */
#include "hugtot_sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int read_vehicle(hugtot_vehicle *v)
{
    return scanf("%lf %lf %lf %lf %lf %lf", &v->a, &v->b, &v->f_max, &v->f_min, &v->c_up, &v->c_down) == 6;
}

int main(void)
{
    hugtot_vehicle nom, pl;
    hugtot_smc_gains g;
    hugtot_sim_disturbance d;
    hugtot_sim_result r;
    double z0, z_to, dt, t_end;
    int assist, trace, i;
    while (read_vehicle(&nom)) {
        double *rows = NULL;
        long k, n;
        if (!read_vehicle(&pl)) return 2;
        if (scanf("%lf %lf %lf %lf", &g.lambda, &g.phi, &g.D, &g.eta) != 4) return 2;
        if (scanf("%lf %lf %d %lf %lf", &z0, &z_to, &assist, &dt, &t_end) != 5) return 2;
        if (scanf("%lf %lf %lf %d", &d.current, &d.step, &d.t_step, &d.n_sines) != 4) return 2;
        if (d.n_sines < 0 || d.n_sines > HUGTOT_SIM_SINES) return 2;
        for (i = 0; i < d.n_sines; ++i)
            if (scanf("%lf %lf %lf", &d.amp[i], &d.period[i], &d.phase[i]) != 3) return 2;
        if (scanf("%d", &trace) != 1) return 2;
        n = (long)ceil(t_end / dt - 1e-9);
        if (trace) {
            if (n < 0 || n > HUGTOT_SIM_MAX_STEPS || !(rows = malloc(sizeof(double) * 7 * (size_t)(n + 1)))) return 2;
        }
        hugtot_sim_online(&nom, &pl, &g, assist, z0, 0.0, 0.0, z_to, dt, t_end, &d, &r, rows);
        if (trace) {
            long last = r.code ? r.steps : n; /* the rows written before an error */
            for (k = 0; k <= last; ++k) {
                const double *row = rows + 7 * k;
                printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", row[0], row[1], row[2], row[3], row[4], row[5],
                       row[6]);
            }
            printf("end\n");
            free(rows);
        }
        printf("result %d %.17g %.17g %.17g %.17g %.17g %d\n", r.code, r.settled ? r.settle_time : -1.0, r.overshoot,
               r.final_error, r.cruise_thruster_impulse, r.thruster_impulse, !r.commands_within_limits);
        fflush(stdout);
    }
    return 0;
}
