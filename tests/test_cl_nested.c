/* Nested dielectrics on the device (kernels/render/medium_stack.h, medium_boundary.h):
 *
 *  - a ray through a glass of water, the water's surface modelled inside the glass wall
 *    (overlapping faces): with default priorities, and with either medium's priority
 *    raised, the stack makes exactly the true interfaces air -> glass, glass -> water,
 *    water -> glass, glass -> air (the two others are false: passed without a vertex);
 *  - at the glass -> water interface (n 1.5 -> 1.333) the boundary's Jones amplitudes
 *    are the Fresnel values of that pair: r_s, r_p and the flux-normalized, radiance-
 *    compressed t_s, t_p against the closed form in double, to 1e-5 at 0-89 degrees
 *    (total internal reflection past 62.7 degrees included), R + T = 1 to 1e-5, the event
 *    probability the unpolarized R, the directions by Snell's law. The double closed form
 *    is checked first against shared/reference/optics/interfaces.csv (tests/data/optics)
 *    to 1e-12, which has no glass -> water rows.
 * Tolerances: float32 closed-form Fresnel reproduces r, t to 6e-6 (shared/reference/README
 * section 5); the amplitudes here go through a 3x3 Jones matrix and back (a few roundings
 * more): 1e-5. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cl/runtime.h"
#include "common/kernel_rows.h"
#include "kernels/render/optics_gpu.h"
#include "kernels/render/path_state.h"

static gj_rows g;

static int setup(void **state)
{
    (void)state;
    return gj_rows_open(&g, "tests/kernels/nested_eval.cl");
}

static int teardown(void **state)
{
    (void)state;
    gj_rows_close(&g);
    return 0;
}

/* ---- the closed form in double (PHYSICS.md s. 3, kernels/optics/fresnel.h) ---------- */

typedef struct fres {
    double complex rs, rp, ts, tp, kz_i, kz_t;
} fres;

static double complex kz_branch(double complex n, double complex nsin2)
{
    double complex w = csqrt(n * n - nsin2);
    if (cimag(w) < 0 || (cimag(w) == 0 && creal(w) < 0)) w = -w;
    return w;
}

static fres fresnel(double complex ni, double complex nt, double cos_i)
{
    fres f;
    double sin2 = fmax(0.0, 1.0 - cos_i * cos_i);
    f.kz_i = ni * cos_i;
    f.kz_t = kz_branch(nt, ni * ni * sin2);
    f.rs = (f.kz_i - f.kz_t) / (f.kz_i + f.kz_t);
    f.ts = 2 * f.kz_i / (f.kz_i + f.kz_t);
    double complex a = nt * nt * f.kz_i, b = ni * ni * f.kz_t;
    f.rp = (a - b) / (a + b);
    f.tp = 2 * ni * nt * f.kz_i / (a + b);
    return f;
}

/* The closed form against the reference rows (r, t of every dielectric interface). */
static void test_closed_form_reference(void **state)
{
    (void)state;
    char path[1024], line[4096];
    snprintf(path, sizeof path, "%s/tests/data/optics/interfaces.csv", GJPT_SOURCE_DIR);
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    assert_non_null(fgets(line, sizeof line, fp));   /* n_i,n_t_re,n_t_im,angle_deg,rs..tp (re, im),R,T */
    double worst = 0;
    int rows = 0;
    while (fgets(line, sizeof line, fp)) {
        double v[16];
        char *p = line;
        for (int k = 0; k < 16; k++) {
            v[k] = strtod(p, &p);
            if (*p == ',') p++;
        }
        fres f = fresnel(v[0], v[1] + I * v[2], cos(v[3] * M_PI / 180.0));
        double complex ref[4] = { v[4] + I * v[5], v[6] + I * v[7], v[8] + I * v[9], v[10] + I * v[11] };
        double complex got[4] = { f.rs, f.rp, f.ts, f.tp };
        for (int k = 0; k < 4; k++) worst = fmax(worst, cabs(got[k] - ref[k]));
        rows++;
    }
    fclose(fp);
    printf("  closed form (double) vs interfaces.csv: %d rows, worst |dr|, |dt| = %.2e\n", rows, worst);
    assert_true(rows > 300);
    assert_true(worst < 1e-12);
}

/* ---- the glass of water ----------------------------------------------------------- */

#define N_GLASS 1.5
#define N_WATER 1.333
#define NOUT 31

/* Runs the kernel for angles 0..89 degrees with the given priorities. */
static double *glass_of_water(int prio_glass, int prio_water, int n)
{
    size_t rec = 4 * sizeof(gj_gpu_optics);
    size_t blocks = ((size_t)n + GJ_STATE_BLOCK - 1) / GJ_STATE_BLOCK;
    size_t bytes = rec + blocks * GJ_STATE_BLOCK * GJ_STATE_FIELDS * sizeof(float);
    char *host = calloc(1, bytes);
    gj_gpu_optics *o = (gj_gpu_optics *)host;
    o[0].flags = o[1].flags = GJ_OPT_MEDIUM;
    o[0].medium = 0;
    o[1].medium = 1;
    o[0].priority = prio_glass;
    o[1].priority = prio_water;
    o[0].att[0] = (float)N_GLASS;   /* the kernel's stand-in for the medium table */
    o[1].att[0] = (float)N_WATER;
    cl_int st;
    cl_mem buf = clCreateBuffer(g.cl.context, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, bytes, host, &st);
    assert_int_equal(st, CL_SUCCESS);
    double *in = calloc((size_t)n * 3, sizeof(double));
    for (int r = 0; r < n; r++) in[3 * r] = cos(r * M_PI / 180.0);
    double *out = gj_rows_run(&g, 0, "eval_glass_of_water", buf, in, n, 3, NOUT);
    clReleaseMemObject(buf);
    free(in);
    free(host);
    return out;
}

static void check_glass_of_water(int prio_glass, int prio_water)
{
    const int n = 90;
    double *out = glass_of_water(prio_glass, prio_water, n);
    /* the true interfaces: (inside, across) per crossing, -2 for a false one */
    const int expect[3][6][2] = {
        /* equal: the later entered wins the overlap */
        { { -1, 0 }, { 0, 1 }, { -2, -2 }, { 1, 0 }, { -2, -2 }, { 0, -1 } },
        /* glass higher: the interface at the wall's inner face */
        { { -1, 0 }, { -2, -2 }, { 0, 1 }, { 1, 0 }, { -2, -2 }, { 0, -1 } },
        /* water higher: at the water's surface */
        { { -1, 0 }, { 0, 1 }, { -2, -2 }, { -2, -2 }, { 1, 0 }, { 0, -1 } },
    };
    int which = prio_glass == prio_water ? 0 : (prio_glass > prio_water ? 1 : 2);
    double worst_amp = 0, worst_energy = 0, worst_pr = 0, worst_dir = 0;
    for (int r = 0; r < n; r++) {
        const double *o = out + NOUT * r;
        for (int c = 0; c < 6; c++) {
            int t = (int)o[3 * c];
            if (expect[which][c][0] == -2) {
                assert_int_equal(t, 0);
            } else {
                assert_int_equal(t, 1);
                assert_int_equal((int)o[3 * c + 1], expect[which][c][0]);
                assert_int_equal((int)o[3 * c + 2], expect[which][c][1]);
            }
        }
        double ci = cos(r * M_PI / 180.0);
        fres f = fresnel(N_GLASS, N_WATER, ci);
        double Rr = 0.5 * (cabs(f.rs) * cabs(f.rs) + cabs(f.rp) * cabs(f.rp));
        double complex rs = o[18] + I * o[19], rp = o[20] + I * o[21];
        worst_amp = fmax(worst_amp, fmax(cabs(rs - f.rs), cabs(rp - f.rp)));
        worst_pr = fmax(worst_pr, fabs(o[22] - Rr));
        worst_dir = fmax(worst_dir, fabs(o[28] - ci));   /* mirror direction */
        double sin_t = N_GLASS / N_WATER * sqrt(1 - ci * ci);
        int tir = sin_t >= 1.0;
        assert_int_equal((int)o[30], !tir);
        if (tir) {
            assert_true(fabs(cabs(f.rs) - 1) < 1e-12);
            continue;
        }
        /* transmission: light from water into glass (the reverse of the camera ray), the
         * flux-normalized amplitudes times the radiance compression n_glass / n_water */
        double cos_t = sqrt(1 - sin_t * sin_t);
        fres b = fresnel(N_WATER, N_GLASS, cos_t);
        double flux = sqrt(creal(b.kz_t) / creal(b.kz_i)), eta = N_GLASS / N_WATER;
        double complex ts = o[23] + I * o[24], tp = o[25] + I * o[26];
        worst_amp = fmax(worst_amp, fmax(cabs(ts - b.ts * flux * eta), cabs(tp - b.tp * flux * eta)));
        worst_dir = fmax(worst_dir, fabs(o[29] - cos_t));   /* Snell */
        /* R + T = 1 per polarization with the kernel's own amplitudes */
        double Ts = cabs(ts) * cabs(ts) / (eta * eta), Tp = cabs(tp) * cabs(tp) / (eta * eta);
        worst_energy = fmax(worst_energy, fmax(fabs(cabs(rs) * cabs(rs) + Ts - 1), fabs(cabs(rp) * cabs(rp) + Tp - 1)));
        assert_true(fabs(o[27] * (1 - Rr) - 1) < 1e-5);   /* weight 1 / (1 - p_r) */
    }
    printf("  glass of water (priorities glass %d, water %d): interfaces as expected at 90 angles; "
           "glass -> water worst |d amplitude| %.2e, |R + T - 1| %.2e, |p_r - R| %.2e, |d cos| %.2e\n",
           prio_glass, prio_water, worst_amp, worst_energy, worst_pr, worst_dir);
    assert_true(worst_amp < 1e-5);
    assert_true(worst_energy < 1e-5);
    assert_true(worst_pr < 1e-5);
    assert_true(worst_dir < 1e-5);
    free(out);
}

static void test_glass_of_water_default(void **state)
{
    (void)state;
    check_glass_of_water(0, 0);
}

static void test_glass_of_water_priorities(void **state)
{
    (void)state;
    check_glass_of_water(1, 0);
    check_glass_of_water(0, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_form_reference),
        cmocka_unit_test(test_glass_of_water_default),
        cmocka_unit_test(test_glass_of_water_priorities),
    };
    return cmocka_run_group_tests_name("nested media", tests, setup, teardown);
}
