/* Fuzz driver for the generated C: every public function on edge inputs, under ASan and UBSan.
 *
 * stdin: one case per line, in C99 hex floats (%la: NaN, inf and denormals survive):
 *   a b f_max f_min c_up c_down z0 z5 w f_b t lambda phi D eta  regime direction  then 13 doubles of a
 *   garbage trajectory (z0 z5 t1 t3 t4 t5 z1 z3 z4 w1 w3 w4 peak_force)
 * stdout: one line per case with the codes (plan, smc, plan_from, plan_paper, sample_paper); "VIOLATION <what>"
 * for any broken promise of hugtot.h. */
#include "hugtot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int finite_plan(const hugtot_trajectory *p)
{
    const double f[] = {p->z0, p->z5, p->t1, p->t3, p->t4, p->t5, p->z1, p->z3, p->z4, p->w1, p->w3, p->w4,
                        p->peak_force};
    size_t i;
    for (i = 0; i < sizeof f / sizeof f[0]; ++i)
        if (!isfinite(f[i])) return 0;
    return 1;
}

static int finite_state(const hugtot_state *s)
{
    return isfinite(s->z) && isfinite(s->w) && isfinite(s->w_dot) && isfinite(s->f_buoyancy) && isfinite(s->f_thrust);
}

static int cleared(const hugtot_trajectory *p)
{
    return p->regime == HUGTOT_INVALID && p->t5 == 0.0 && p->z1 == 0.0 && p->peak_force == 0.0;
}

static int violations = 0;

static void violation(const char *what, int line)
{
    printf("VIOLATION %s (case %d)\n", what, line);
    ++violations;
}

/* A real plan with one field changed by more than its rounding is no plan of this vehicle. */
#define N_PERTURB 9
static void perturb(hugtot_trajectory *x, int which)
{
    const double scale = fabs(x->z5 - x->z0) + fabs(x->z0) + fabs(x->z5);
    switch (which) {
    case 0: x->t4 += 1e-6 * x->t5; break;                         /* the ramp down's length */
    case 1: x->t5 *= 1.0 + 1e-6; break;                           /* the brake's length */
    case 2: x->peak_force *= 1.0 - 1e-3; break;                   /* the peak force */
    case 3: x->w4 *= 1.0 + 1e-3; break;                           /* the brake's entry speed */
    case 4: x->z4 -= x->direction * 1e-6 * scale; break;          /* the brake's start */
    case 5: x->regime = x->regime == HUGTOT_HOLD ? HUGTOT_PEAK : HUGTOT_HOLD; break;
    case 6: x->direction = -x->direction; break;
    case 7: x->w1 = -x->w1 - x->direction; break;             /* moving away from the target */
    default: x->t1 = x->t3 * 1.5 + 1.0; break;                    /* times out of order */
    }
}

/* Sample a plan at edge times; a success must be finite, a non-finite time an error. */
static void sample_all(const hugtot_vehicle *v, const hugtot_trajectory *p, const hugtot_state *start, int line)
{
    const double times[] = {-1.0, 0.0, 1e-300, 0.5 * p->t1, p->t1, 0.5 * (p->t1 + p->t3), p->t3,
                            0.5 * (p->t3 + p->t4), p->t4, 0.5 * (p->t4 + p->t5), p->t5, 2.0 * p->t5 + 1.0, 1e308,
                            -1e308, NAN, INFINITY, -INFINITY};
    double z[17], w[17], wd[17], fb[17], ft[17];
    hugtot_state s;
    size_t i;
    int code;
    for (i = 0; i < 17; ++i) {
        code = start ? hugtot_sample_from(v, start, p, times[i], &s) : hugtot_sample(v, p, times[i], &s);
        if (code == 0 && !finite_state(&s)) violation("sample: success with a non-finite state", line);
        if (!isfinite(times[i]) && code != HUGTOT_E_TIME && code == 0) violation("sample: success at a non-finite time", line);
    }
    if (!start) {
        code = hugtot_sample_many(v, p, 17, times, z, w, wd, fb, ft);
        for (i = 0; i < 17; ++i)
            if (isfinite(times[i]) && code == 0 && !isfinite(z[i])) violation("sample_many: non-finite depth", line);
    }
}

/* The online controller: an init that fails leaves the struct as it was; a step either succeeds with finite
 * commands inside the nominal limits or returns a code, NaN commands and the struct as it was; a struct
 * overwritten with garbage is refused or stepped safely. */
static void control(const hugtot_vehicle *v, const hugtot_smc_gains *gains, const double *in, int assist, int line)
{
    hugtot_controller c, before;
    hugtot_state m;
    double fb, ft, t = in[10];
    int code, k;
    memset(&c, 0xa5, sizeof c);
    memcpy(&before, &c, sizeof c); /* memcpy, not assignment: the padding counts in memcmp */
    code = hugtot_controller_init(&c, v, gains, in[7], assist);
    if (code != 0) {
        if (memcmp(&c, &before, sizeof c) != 0) violation("controller_init: error that changes the struct", line);
        /* a struct init never made: garbage fields from the case */
        memcpy(&c, in + 15, sizeof c < 13 * sizeof in[0] ? sizeof c : 13 * sizeof in[0]);
    }
    m.w_dot = NAN;
    m.f_thrust = NAN;
    for (k = 0; k < 6; ++k) {
        m.z = k % 2 ? in[6] : in[7] + 0.5 * k;
        m.w = k % 3 ? in[8] : -in[8];
        m.f_buoyancy = k < 3 ? in[9] : 0.0;
        memcpy(&before, &c, sizeof c);
        code = hugtot_controller_step(&c, t, &m, &fb, &ft);
        if (code == 0) {
            if (!(isfinite(fb) && isfinite(ft))) violation("controller_step: success with a non-finite command", line);
            if (!(fabs(fb) <= v->f_max && fabs(ft) <= -v->f_min))
                violation("controller_step: a command beyond the nominal limits", line);
        } else {
            if (!(isnan(fb) && isnan(ft))) violation("controller_step: error with a number", line);
            if (memcmp(&c, &before, sizeof c) != 0) violation("controller_step: error that changes the struct", line);
        }
        t += k == 3 ? -1.0 : (k == 4 ? in[11] : 0.01);
    }
}

int main(void)
{
    double in[30];
    int line = 0, regime, direction;
    while (1) {
        hugtot_vehicle v;
        hugtot_trajectory p, q, g;
        hugtot_state now, des, s;
        hugtot_smc_gains gains;
        double t2, zx, tx, f, sv, t;
        int code, cplan, cf, cp, cs, i;
        for (i = 0; i < 15; ++i)
            if (scanf("%la", &in[i]) != 1) goto done;
        if (scanf("%d %d", &regime, &direction) != 2) goto done;
        for (i = 15; i < 28; ++i)
            if (scanf("%la", &in[i]) != 1) goto done;
        ++line;
        v.a = in[0]; v.b = in[1]; v.f_max = in[2]; v.f_min = in[3]; v.c_up = in[4]; v.c_down = in[5];
        t = in[10];
        /* plan from rest */
        memset(&p, 0x5a, sizeof p);
        cplan = hugtot_plan(&v, in[6], in[7], &p);
        if (cplan == 0) {
            if (!finite_plan(&p)) violation("plan: success with a non-finite field", line);
            if (hugtot_check_plan(&v, &p) != 0) violation("plan: success that fails its own check", line);
            if (!(0.0 <= p.t1 && p.t1 <= p.t3 && p.t3 <= p.t4 && p.t4 <= p.t5)) violation("plan: times out of order", line);
            sample_all(&v, &p, NULL, line);
            for (i = 0; i < N_PERTURB && p.regime != HUGTOT_NONE; ++i) {
                hugtot_trajectory x = p;
                perturb(&x, i);
                if (hugtot_check_plan(&v, &x) == 0 || hugtot_sample(&v, &x, 0.5 * p.t5, &s) != HUGTOT_E_TRAJECTORY) {
                    printf("changed field %d: ", i);
                    violation("a plan with a changed field passes its check or is sampled", line);
                }
            }
        } else if (!cleared(&p)) {
            violation("plan: error without clearing *out", line);
        }
        /* plan from a moving state, and sampling it */
        now.z = in[6]; now.w = in[8]; now.f_buoyancy = in[9]; now.w_dot = NAN; now.f_thrust = NAN;
        cf = hugtot_plan_from(&v, &now, in[7], &q);
        if (cf == 0) {
            if (!finite_plan(&q)) violation("plan_from: success with a non-finite field", line);
            sample_all(&v, &q, &now, line);
        } else if (cf != HUGTOT_E_OVERSHOOT && !cleared(&q)) {
            violation("plan_from: error without clearing *out", line);
        }
        /* the paper's recipe and its sampler */
        cp = hugtot_plan_paper(&v, in[6], in[7], &g, &t2, &zx, &tx);
        if (cp == 0 && (!finite_plan(&g) || !isfinite(t2) || !isfinite(zx) || !isfinite(tx)))
            violation("plan_paper: success with a non-finite field", line);
        cs = hugtot_sample_paper(&v, in[6], in[7], t, &s);
        if (cs == 0 && !finite_state(&s)) violation("sample_paper: success with a non-finite state", line);
        /* the SMC law: NaN (and a code) for any invalid input, finite otherwise */
        gains.lambda = in[11]; gains.phi = in[12]; gains.D = in[13]; gains.eta = in[14];
        des.z = in[7]; des.w = in[8]; des.w_dot = in[9]; des.f_buoyancy = 0.0; des.f_thrust = 0.0;
        code = hugtot_smc(&v, &gains, &des, in[6], in[8], &f, &sv);
        if (code == 0 && !(isfinite(f) && isfinite(sv))) violation("smc: success with a non-finite force", line);
        if (code != 0 && !(isnan(f) && isnan(sv))) violation("smc: error with a number", line);
        f = hugtot_smc_force(&v, &gains, &des, in[6], in[8]);
        if (!isnan(f) && code != 0) violation("smc_force: a number for invalid input", line);
        /* a garbage trajectory: checking and sampling it must not read out of bounds */
        g.regime = regime; g.direction = direction;
        g.z0 = in[15]; g.z5 = in[16]; g.t1 = in[17]; g.t3 = in[18]; g.t4 = in[19]; g.t5 = in[20]; g.z1 = in[21];
        g.z3 = in[22]; g.z4 = in[23]; g.w1 = in[24]; g.w3 = in[25]; g.w4 = in[26]; g.peak_force = in[27];
        if (hugtot_check_plan(&v, &g) == 0) sample_all(&v, &g, NULL, line);
        else if (hugtot_sample(&v, &g, t, &s) == 0) violation("sample: success on a plan that fails its check", line);
        (void)hugtot_sample_from(&v, &now, &g, t, &s);
        (void)hugtot_strerror(regime * 7 - direction);
        control(&v, &gains, in, direction, line);
        printf("%d %d %d %d %d %d\n", line, cplan, code, cf, cp, cs);
    }
done:
    /* NULL pointers are refused, never dereferenced */
    if (hugtot_plan(NULL, 0.0, 1.0, NULL) != HUGTOT_E_NULL || hugtot_sample(NULL, NULL, 0.0, NULL) != HUGTOT_E_NULL ||
        !isnan(hugtot_smc_force(NULL, NULL, NULL, 0.0, 0.0)) || hugtot_plan_from(NULL, NULL, 0.0, NULL) != HUGTOT_E_NULL)
        violation("NULL pointers", 0);
    printf("violations %d\n", violations);
    return violations != 0;
}
