/* hugtot_sim: the online controller flown in closed loop against a true plant, in C (campaigns, tests).
 *
 * Not firmware: this is the simulator's plant, written once in C so that thousands of closed-loop runs
 * cost milliseconds each. It is the plant of hugtot.simulate(..., actuators="limited") with the online
 * controller, step for step (the Python loop is its independent check):
 *
 *   a_p w' + b_p |w| w = f_b + f_t + d(t),   z' = w,
 *
 * classical RK4 over steps of dt; the engine moves from its force toward the command at most c_up_p dt up
 * and c_down_p dt down per step and saturates at +-f_max_p, its force linear over the step; the thruster
 * holds its command, saturated at |f_min_p|, over the step. The controller reads the measured depth,
 * velocity and the engine's force at every step t_k = k dt, k = 0 .. n, n = ceil(t_end / dt).
 *
 * The disturbance (N) is a current, a step and a sum of sinusoids, evaluated in this order:
 *   d(t) = current + step * [t - t_step >= 0] + sum_i amp_i sin(2 pi t / period_i + phase_i),
 * the same sums, in the same order, as the expression string hugtot.campaign writes for hugtot.simulate.
 */
#ifndef HUGTOT_SIM_H
#define HUGTOT_SIM_H

#include "hugtot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* at most this many sinusoids in a disturbance */
#define HUGTOT_SIM_SINES 8
/* at most this many steps in a run (a bound on the loop, about two minutes; nothing is allocated per step).
 * hugtot.campaign keeps its runs within hugtot.simulate's 1,000,000 so that every record can be rerun there. */
#define HUGTOT_SIM_MAX_STEPS 100000000L
/* codes beyond the controller's: a bad argument (named by the message) */
#define HUGTOT_SIM_E_ARGUMENT (-40)
/* the plant's state turned non-finite or too fast for the step (RK4 stability), the run is cut there */
#define HUGTOT_SIM_E_DIVERGED (-41)

typedef struct {
    double current; /* N: constant part */
    double step;    /* N: a step of this size ... */
    double t_step;  /* s: ... from this time on */
    int n_sines;    /* 0 .. HUGTOT_SIM_SINES */
    double amp[HUGTOT_SIM_SINES];    /* N */
    double period[HUGTOT_SIM_SINES]; /* s, > 0 */
    double phase[HUGTOT_SIM_SINES];  /* rad */
} hugtot_sim_disturbance;

typedef struct {
    int code;                       /* 0, a controller code, or HUGTOT_SIM_E_* */
    int settled;                    /* 1 if within 1 cm of the target from settle_time to the end */
    int commands_within_limits;     /* 1 if every command kept the nominal limits (to rounding) */
    long steps;                     /* steps integrated */
    double settle_time;             /* s: the first step point from which |z - z_to| <= 1 cm to the end; NaN if none */
    double overshoot;               /* m: largest distance past the target, >= 0 */
    double final_error;             /* m: |z - z_to| at t_end */
    double thruster_impulse;        /* N s: of the applied (held) thrust */
    double cruise_thruster_impulse; /* N s: of it while farther than max(1 m, 5 % of the move) from the target */
} hugtot_sim_result;

/* One run: the controller (nominal vehicle, gains, assist) from the plant state (z0 m, w0 m/s, fb0 N) toward
 * z_to (m), steps of dt (s) to t_end (s). trace: NULL, or room for (n + 1) rows of 7 doubles
 * (t, z, w, f_b, f_t, f_b_cmd, f_t_cmd) at every step point. Returns out->code; every argument is checked
 * (HUGTOT_SIM_E_ARGUMENT, or the controller's own codes), nothing is integrated past an error. */
int hugtot_sim_online(const hugtot_vehicle *nominal, const hugtot_vehicle *plant, const hugtot_smc_gains *gains,
                      int assist, double z0, double w0, double fb0, double z_to, double dt, double t_end,
                      const hugtot_sim_disturbance *d, hugtot_sim_result *out, double *trace);

#ifdef __cplusplus
}
#endif
#endif /* HUGTOT_SIM_H */
