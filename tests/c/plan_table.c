/* Test driver of the C kit: one plan per stdin line "a b f_max f_min c_up c_down z0 z5", printed
 * exactly (C99 hex floats), with the planned state at five fractions of the move. Built with CMake
 * for the host and for 32-bit ARM, to compare the two. */
#include <stdio.h>

#include "hugtot.h"

int main(void)
{
    hugtot_vehicle v;
    double z0, z5;
    while (scanf("%lf %lf %lf %lf %lf %lf %lf %lf", &v.a, &v.b, &v.f_max, &v.f_min, &v.c_up, &v.c_down, &z0,
                 &z5) == 8) {
        hugtot_trajectory p;
        const double frac[5] = {0.1, 0.3, 0.5, 0.7, 0.9};
        int i, code = hugtot_plan(&v, z0, z5, &p);
        printf("%d", code);
        if (code == 0) {
            printf(" %d %d %a %a %a %a %a %a %a %a %a %a %a %a %a", p.regime, p.direction, p.z0, p.z5, p.t1, p.t3,
                   p.t4, p.t5, p.z1, p.z3, p.z4, p.w1, p.w3, p.w4, p.peak_force);
            for (i = 0; i < 5; ++i) {
                hugtot_state s;
                hugtot_sample(&v, &p, frac[i] * p.t5, &s);
                printf(" %a %a %a %a %a", s.z, s.w, s.w_dot, s.f_buoyancy, s.f_thrust);
            }
        }
        printf("\n");
    }
    return 0;
}
