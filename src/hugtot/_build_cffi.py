"""cffi build script: compiles generated/c/hugtot.c into hugtot._cbackend (API mode, no compiler at import)."""
from cffi import FFI

ffibuilder = FFI()
ffibuilder.cdef("""
typedef struct { double a, b, f_max, f_min, c_up, c_down; } hugtot_vehicle;
typedef struct {
    int regime; int direction; double z0, z5; double t1, t3, t4, t5;
    double z1, z3, z4; double w1, w3, w4; double peak_force;
} hugtot_trajectory;
typedef struct { double z, w, w_dot, f_buoyancy, f_thrust; } hugtot_state;
typedef struct { double lambda, phi, D, eta; } hugtot_smc_gains;
int hugtot_plan(const hugtot_vehicle *v, double z0, double z5, hugtot_trajectory *out);
int hugtot_sample(const hugtot_vehicle *v, const hugtot_trajectory *p, double t, hugtot_state *out);
double hugtot_smc_force(const hugtot_vehicle *v, const hugtot_smc_gains *g, const hugtot_state *desired, double z, double w);
const char *hugtot_strerror(int code);
int hugtot_plan_paper(const hugtot_vehicle *v, double z0, double z5, hugtot_trajectory *out,
                      double *t2, double *z5_exact_dynamics, double *t5_exact_dynamics);
size_t hugtot_plan_many(const hugtot_vehicle *v, size_t n, const double *z0, const double *z5,
                        hugtot_trajectory *out, int *codes);
int hugtot_sample_many(const hugtot_vehicle *v, const hugtot_trajectory *p, size_t n, const double *t,
                       double *z, double *w, double *w_dot, double *f_buoyancy, double *f_thrust);
""")
ffibuilder.set_source(
    "hugtot._cbackend",
    '#include "hugtot.h"\n',
    # relative to the project root, where setuptools runs the build
    sources=["generated/c/hugtot.c"],
    include_dirs=["generated/c"],
    libraries=["m"],
    extra_compile_args=["-std=c99", "-O2"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
