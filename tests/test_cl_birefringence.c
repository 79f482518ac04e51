/* Retarders off axis (kernels/render/sheet.h, kernels/optics/elements.h;
 * GJPT_materials_optical_element "off_axis"):
 *
 *  - a retarder of retardance delta (fast axis f in the sheet's plane) crossed by light
 *    along w at angle theta to its normal, between crossed polarizers at +-45 degrees to
 *    the projected axes f' = normalize(P(w) f), s' = w x f', transmits sin^2(delta'/2)
 *    with delta' = delta ("none", the default) or delta |cos theta| ("mitsuba": Mitsuba 3's
 *    retarder, src/bsdfs/retarder.cpp, "delta *= abs(cos_theta(wi))"); the phase of s'
 *    relative to f' is delta' exactly, the light's own direction is killed (J w = 0), and
 *    both modes agree at normal incidence. Oblique incidence up to 80 degrees, both sides
 *    of the sheet, a zero-order plate (delta scales as design/lambda) and an achromatic one.
 * Tolerance: float32 Jones matrices from cos/sin of delta/2 and normalized axes: 2e-6
 * (rounding of O(1) quantities, a few ulps each). */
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

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* u^T J v with J the kernel's row-major complex matrix. */
static double complex bilinear(const double *J, const double u[3], const double v[3])
{
    double complex a = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) a += u[i] * v[j] * (J[2 * (3 * i + j)] + I * J[2 * (3 * i + j) + 1]);
    return a;
}

typedef struct rcase {
    double theta_deg, phi_deg; /* incidence in the x-z plane; fast axis at phi in the sheet (z = 0) */
    double delta, design, lambda;
    int mitsuba, back;         /* off_axis mode; light from the back side */
} rcase;

static void test_retarder_off_axis(void **state)
{
    (void)state;
    enum { NC = 2 * 2 * 2 * 9 * 2 };
    rcase cs[NC];
    int n = 0;
    for (int mode = 0; mode < 2; mode++)
        for (int back = 0; back < 2; back++)
            for (int zo = 0; zo < 2; zo++)
                for (int t = 0; t < 9; t++)
                    for (int ph = 0; ph < 2; ph++) {
                        rcase c = { 10.0 * t, ph ? 30.0 : 0.0, zo ? 2 * M_PI * 0.25 : M_PI / 2 * 1.3,
                                    zo ? 550.0 : 0.0, zo ? 480.0 : 600.0, mode, back };
                        cs[n++] = c;
                    }
    gj_gpu_optics *rec = calloc(NC, sizeof(gj_gpu_optics));
    double *in = calloc(NC * 7, sizeof(double));
    for (int i = 0; i < n; i++) {
        const rcase *c = &cs[i];
        gj_gpu_optics *o = &rec[i];
        o->flags = GJ_OPT_SHEET | (c->mitsuba ? GJ_OPT_RETARDANCE_COS : 0);
        o->element = 2;
        o->medium = -1;
        o->axis[0] = (float)cos(c->phi_deg * M_PI / 180);
        o->axis[1] = (float)sin(c->phi_deg * M_PI / 180);
        o->t_pass = 1.0f;
        o->retardance = (float)c->delta;
        o->design_lambda = (float)c->design;
        double th = c->theta_deg * M_PI / 180, sg = c->back ? 1.0 : -1.0;
        double w[3] = { sin(th), 0, sg * cos(th) };   /* front light travels along -z */
        for (int k = 0; k < 3; k++) in[7 * i + k] = w[k];
        in[7 * i + 5] = 1.0;   /* ng = +z */
        in[7 * i + 6] = c->lambda;
    }
    cl_int st;
    cl_mem buf = clCreateBuffer(g.cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, NC * sizeof(gj_gpu_optics), rec, &st);
    assert_int_equal(st, CL_SUCCESS);
    double *J = gj_rows_run(&g, 0, "eval_sheet", buf, in, n, 7, 18);
    clReleaseMemObject(buf);
    double worst_I = 0, worst_phase = 0, worst_long = 0, worst_normal = 0;
    for (int i = 0; i < n; i++) {
        const rcase *c = &cs[i];
        const double *Ji = J + 18 * i;
        double w[3] = { in[7 * i], in[7 * i + 1], in[7 * i + 2] };
        double f[3] = { cos(c->phi_deg * M_PI / 180), sin(c->phi_deg * M_PI / 180), 0 };
        double fw = dot3(f, w), fp[3], sp[3];
        for (int k = 0; k < 3; k++) fp[k] = f[k] - fw * w[k];
        double l = sqrt(dot3(fp, fp));
        for (int k = 0; k < 3; k++) fp[k] /= l;
        cross3(w, fp, sp);
        double delta = c->delta * (c->design > 0 ? c->design / c->lambda : 1.0);
        double cos_t = fabs(w[2]);
        double d_eff = c->mitsuba ? delta * cos_t : delta;
        /* crossed polarizers at +-45 degrees to the projected axes */
        double pin[3], pout[3];
        for (int k = 0; k < 3; k++) {
            pin[k] = (fp[k] + sp[k]) / sqrt(2.0);
            pout[k] = (fp[k] - sp[k]) / sqrt(2.0);
        }
        double complex a = bilinear(Ji, pout, pin);
        double I_kernel = creal(a * conj(a)), I_analytic = pow(sin(0.5 * d_eff), 2);
        worst_I = fmax(worst_I, fabs(I_kernel - I_analytic));
        /* the relative phase of the slow axis: arg(J_ss / J_ff) = delta' */
        double complex jf = bilinear(Ji, fp, fp), js = bilinear(Ji, sp, sp);
        worst_phase = fmax(worst_phase, cabs(js / jf - cexp(I * d_eff)));
        /* transverse: J w = 0 and w^T J = 0 */
        double e[3] = { 1, 0, 0 }, ey[3] = { 0, 1, 0 }, ez[3] = { 0, 0, 1 };
        const double *basis[3] = { e, ey, ez };
        for (int k = 0; k < 3; k++)
            worst_long = fmax(worst_long, fmax(cabs(bilinear(Ji, basis[k], w)), cabs(bilinear(Ji, w, basis[k]))));
        if (c->theta_deg == 0 && c->mitsuba) {   /* normal incidence: the two modes are one */
            const double *Jn = J + 18 * (i - NC / 2);
            for (int k = 0; k < 18; k++) worst_normal = fmax(worst_normal, fabs(Ji[k] - Jn[k]));
        }
    }
    printf("  retarder off axis (0-80 deg, both sides, both modes): worst |I_crossed - sin^2(delta'/2)| %.2e, "
           "|J_ss/J_ff - e^{i delta'}| %.2e, |J w|, |w^T J| %.2e, modes at normal incidence %.2e\n",
           worst_I, worst_phase, worst_long, worst_normal);
    assert_true(worst_I < 2e-6);
    assert_true(worst_phase < 2e-6);
    assert_true(worst_long < 2e-6);
    assert_true(worst_normal < 1e-7);
    free(J);
    free(in);
    free(rec);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_retarder_off_axis),
    };
    return cmocka_run_group_tests_name("birefringence", tests, setup, teardown);
}
