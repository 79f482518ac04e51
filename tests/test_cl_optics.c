/* Dispersion, metal indices, thin optical elements (polarizers, retarders, circular
 * polarizers) and media (uniaxial plates, optical rotation, dichroism) on the device,
 * against analytic optics. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kernels/optics/medium_desc.h"
#include "cl/runtime.h"
#include "common/kernel_rows.h"
#include "spectral/metals.h"

static gj_rows g;

static int setup(void **state)
{
    (void)state;
    return gj_rows_open(&g, "tests/kernels/optics_eval.cl");
}

static int teardown(void **state)
{
    (void)state;
    gj_rows_close(&g);
    return 0;
}

#define NPREC (g.prog[1] ? 2 : 1)
static const char *prec_name(int dbl) { return dbl ? "double" : "float "; }

/* Host double references. */
static double sellmeier_bk7(double lnm)
{
    double l2 = lnm * lnm * 1e-6;
    return sqrt(1 + 1.03961212 * l2 / (l2 - 0.00600069867) + 0.231792344 * l2 / (l2 - 0.0200179144) +
                1.01046945 * l2 / (l2 - 103.560653));
}

static void test_dispersion(void **state)
{
    (void)state;
    enum { N = 48 };
    double lam[N];
    for (int i = 0; i < N; i++)
        lam[i] = 360.0 + 470.0 * i / (N - 1);
    lam[0] = 587.5618; /* the d line */
    for (int dbl = 0; dbl < NPREC; dbl++) {
        double *o = gj_rows_run(&g, dbl, "eval_dispersion", NULL, lam, N, 1, 3);
        double tol = dbl ? 1e-12 : 2e-6;
        for (int i = 0; i < N; i++) {
            double l = lam[i], il2 = 1e6 / (l * l);
            assert_true(fabs(o[3 * i + 0] - sellmeier_bk7(l)) < tol);
            assert_true(fabs(o[3 * i + 1] - (1.5046 + 0.0042 * il2)) < tol);
            double abbe = 1.5168 + (0.5168 / 64.17) * (523655.0 / (l * l) - 1.5168);
            assert_true(fabs(o[3 * i + 2] - abbe) < tol);
        }
        /* N-BK7's catalogue n_d = 1.5168 (Schott), and the Abbe form passes through n_d and
         * spreads n_F - n_C = (n_d - 1)/V_d. */
        printf("  %s: BK7 Sellmeier n_d = %.6f, Abbe n_d = %.6f\n", prec_name(dbl), o[0], o[2]);
        assert_true(fabs(o[0] - 1.5168) < 1e-4);
        assert_true(fabs(o[2] - 1.5168) < 1e-5);
        free(o);
    }
    double nF = 1.5168 + (0.5168 / 64.17) * (523655.0 / (486.13 * 486.13) - 1.5168);
    double nC = 1.5168 + (0.5168 / 64.17) * (523655.0 / (656.27 * 656.27) - 1.5168);
    assert_true(fabs((nF - nC) - 0.5168 / 64.17) < 1e-6);
}

static void test_metals(void **state)
{
    (void)state;
    assert_int_equal(gj_metal_find("Au"), gj_metal_find("gold"));
    assert_int_equal(gj_metal_find("aluminum"), gj_metal_find("Al"));
    assert_int_equal(gj_metal_find("CU"), gj_metal_find("copper"));
    assert_true(gj_metal_find("Ag") >= 0);
    assert_int_equal(gj_metal_find("unobtainium"), -1);
    float *pack = gj_metal_pack();
    assert_non_null(pack);
    cl_int st;
    size_t bytes = sizeof(float) * (size_t)gj_metal_count * GJ_METAL_SAMPLES * 2;
    cl_mem nk = clCreateBuffer(g.cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes, pack, &st);
    assert_int_equal(st, CL_SUCCESS);
    enum { N = 400 };
    double in[4 * N];
    for (int i = 0; i < N; i++) {
        in[4 * i + 0] = i % gj_metal_count;
        in[4 * i + 1] = 355.0 + 480.0 * (i * 0.6180339887 - floor(i * 0.6180339887)); /* includes clamping */
        in[4 * i + 2] = 0.02 + 0.97 * ((i * 7) % 100) / 100.0;                         /* r */
        in[4 * i + 3] = ((i * 13) % 100) / 100.0;                                        /* edge tint */
    }
    for (int dbl = 0; dbl < NPREC; dbl++) {
        double *o = gj_rows_run(&g, dbl, "eval_metal", nk, in, N, 4, 3);
        double worst_nk = 0, worst_r = 0;
        for (int i = 0; i < N; i++) {
            float n, k;
            gj_metal_ior((int)in[4 * i], (float)in[4 * i + 1], &n, &k);
            worst_nk = fmax(worst_nk, fmax(fabs(o[3 * i] - n), fabs(o[3 * i + 1] - k)));
            worst_r = fmax(worst_r, fabs(o[3 * i + 2] - in[4 * i + 2]));
        }
        printf("  %s: metal tables |d(n,k)| %.2e, Gulbrandsen |R(0) - r| %.2e\n", prec_name(dbl), worst_nk,
               worst_r);
        assert_true(worst_nk < 1e-5);
        /* the mapping inverts R(0) exactly; float rounding near r -> 1 (n large) costs ~1e-5 */
        assert_true(worst_r < (dbl ? 1e-10 : 2e-5));
        free(o);
    }
    /* gold at 550 nm from the table (Johnson & Christy): 0.4241 + 2.4721i */
    float n, k;
    gj_metal_ior(gj_metal_find("gold"), 550.0f, &n, &k);
    assert_true(fabs(n - 0.424149) < 1e-4 && fabs(k - 2.47205) < 1e-4);
    clReleaseMemObject(nk);
    free(pack);
}

enum { EL_MALUS = 0, EL_HWP = 1, EL_QWP = 2, EL_CPOL_MIRROR = 3, EL_CPOL_FLIPPED = 4, EL_REAL_POL = 5 };

static void test_elements(void **state)
{
    (void)state;
    enum { N = 64 };
    double in[3 * N], expect[N];
    int n = 0;
    for (int tilt = 0; tilt <= 20; tilt += 20)
        for (int a = 0; a <= 90; a += 15) { /* Malus: 0.5 cos^2 */
            in[3 * n] = EL_MALUS;
            in[3 * n + 1] = a;
            in[3 * n + 2] = tilt == 0 ? 0 : -1; /* tilted rows are checked separately */
            expect[n++] = 0.5 * pow(cos(a * M_PI / 180.0), 2);
        }
    const double plates[][3] = {{EL_HWP, 45, 0.5}, {EL_HWP, 0, 0.0}, {EL_HWP, 22.5, 0.25},
                                {EL_QWP, 45, 0.25}, {EL_QWP, 0, 0.0}};
    for (int i = 0; i < 5; i++) {
        in[3 * n] = plates[i][0];
        in[3 * n + 1] = plates[i][1];
        in[3 * n + 2] = 0;
        expect[n++] = plates[i][2];
    }
    /* extinction ratio 1e3, crossed: 0.5 * (1/1000 + 1/1000) = 0.001; parallel 0.5 (1 + 1e-6) */
    in[3 * n] = EL_REAL_POL, in[3 * n + 1] = 90, in[3 * n + 2] = 0, expect[n++] = 0.001;
    in[3 * n] = EL_REAL_POL, in[3 * n + 1] = 0, in[3 * n + 2] = 0, expect[n++] = 0.5 * (1 + 1e-6);
    int n_cpol = n;
    in[3 * n] = EL_CPOL_MIRROR, in[3 * n + 1] = 0, in[3 * n + 2] = 5, expect[n++] = 0.0;
    in[3 * n] = EL_CPOL_FLIPPED, in[3 * n + 1] = 0, in[3 * n + 2] = 5, expect[n++] = 0.5;
    for (int i = 0; i < n; i++)
        if (in[3 * i + 2] < 0)
            in[3 * i + 2] = 20;
    for (int dbl = 0; dbl < NPREC; dbl++) {
        double *o = gj_rows_run(&g, dbl, "eval_elements", NULL, in, n, 3, 1);
        double worst = 0;
        for (int i = 0; i < n; i++) {
            if (in[3 * i] == EL_MALUS && in[3 * i + 2] != 0) {
                /* tilted Malus: both sheets project their axes onto the same transverse
                 * plane, so crossed stays dark and parallel passes 0.5 */
                if (in[3 * i + 1] == 0)
                    assert_true(fabs(o[i] - 0.5) < 1e-6);
                if (in[3 * i + 1] == 90)
                    assert_true(o[i] < 1e-6);
                continue;
            }
            if (i >= n_cpol)
                continue; /* checked below, as a ratio */
            worst = fmax(worst, fabs(o[i] - expect[i]));
        }
        printf("  %s: Malus / retarders / extinction worst |I - I_analytic| = %.2e; circular polarizer over "
               "a mirror %.2e vs flipped %.4f\n",
               prec_name(dbl), worst, o[n_cpol], o[n_cpol + 1]);
        assert_true(worst < (dbl ? 1e-12 : 1e-6));
        assert_true(o[n_cpol] < 0.01 * o[n_cpol + 1]);
        free(o);
    }
}

/* ---- media ---- */

static gj_medium_desc isotropic(double n)
{
    gj_medium_desc m;
    memset(&m, 0, sizeof m);
    m.kind = GJ_MEDIUM_PRINCIPAL;
    for (int k = 0; k < 3; k++) {
        m.model[k] = GJ_IOR_CONSTANT;
        m.axes[4 * k] = 1.0f; /* rows e_x, e_y, e_z */
        m.coef[k][0] = (float)n;
    }
    m.rot_lambda = 589.3f;
    return m;
}

/* Uniaxial, optic axis `c` (unit), constant n_o, n_e. */
static gj_medium_desc uniaxial(double no, double ne, const double c[3])
{
    gj_medium_desc m = isotropic(no);
    /* principal frame: a_2 = c, a_0, a_1 orthonormal to it */
    double h[3] = {fabs(c[0]) < 0.9 ? 1 : 0, fabs(c[0]) < 0.9 ? 0 : 1, 0};
    double d = h[0] * c[0] + h[1] * c[1] + h[2] * c[2];
    double a0[3] = {h[0] - d * c[0], h[1] - d * c[1], h[2] - d * c[2]};
    double l = sqrt(a0[0] * a0[0] + a0[1] * a0[1] + a0[2] * a0[2]);
    for (int i = 0; i < 3; i++)
        a0[i] /= l;
    double a1[3] = {c[1] * a0[2] - c[2] * a0[1], c[2] * a0[0] - c[0] * a0[2], c[0] * a0[1] - c[1] * a0[0]};
    for (int i = 0; i < 3; i++) {
        m.axes[i] = (float)a0[i];
        m.axes[3 + i] = (float)a1[i];
        m.axes[6 + i] = (float)c[i];
    }
    m.coef[2][0] = (float)ne;
    return m;
}

typedef struct cplxd {
    double re, im;
} cplxd;

static cplxd X(const double *o, int r, int c) { return (cplxd){o[2 * (3 * r + c)], o[2 * (3 * r + c) + 1]}; }

static double wrap_pi(double a) { return a - 2 * M_PI * floor((a + M_PI) / (2 * M_PI)); }

/* Runs n media (descs) with rows (w, lambda, l). */
static double *run_media(int dbl, const gj_medium_desc *m, const double *rows, int n)
{
    cl_int st;
    cl_mem buf = clCreateBuffer(g.cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(gj_medium_desc) * n,
                                (void *)m, &st);
    assert_int_equal(st, CL_SUCCESS);
    double *o = gj_rows_run(&g, dbl, "eval_medium", buf, rows, n, 5, 18);
    clReleaseMemObject(buf);
    return o;
}

/* A plate cut with its optic axis in the plate (x), travel along -z: retardance
 * k0 d (n_e - n_o) between the x and y polarizations; travel along the axis: none. */
static void test_uniaxial_plate(void **state)
{
    (void)state;
    const double cx_axis[3] = {1, 0, 0};
    const struct { double no, ne, d, lambda; } cases[] = {
        {1.544, 1.553, 1e-4, 550},   /* quartz, 100 um: 10.3 rad */
        {1.658, 1.486, 1e-5, 480},   /* calcite, 10 um: -22.5 rad */
        {1.544, 1.553, 3e-5, 633},   /* quartz, 30 um */
        {1.768, 1.760, 1e-3, 500},   /* sapphire, 1 mm: -100.5 rad */
        {2.616, 2.903, 2e-6, 700},   /* rutile, 2 um */
    };
    enum { NC = 5 };
    gj_medium_desc m[2 * NC];
    double rows[2 * NC * 5];
    for (int i = 0; i < NC; i++) {
        m[2 * i] = uniaxial(cases[i].no, cases[i].ne, cx_axis);
        m[2 * i + 1] = m[2 * i];
        double *r = rows + 10 * i;
        r[0] = 0, r[1] = 0, r[2] = -1, r[3] = cases[i].lambda, r[4] = cases[i].d; /* across the axis */
        r[5] = -1, r[6] = 0, r[7] = 0, r[8] = cases[i].lambda, r[9] = cases[i].d; /* along the axis */
    }
    for (int dbl = 0; dbl < NPREC; dbl++) {
        double *o = run_media(dbl, m, rows, 2 * NC);
        for (int i = 0; i < NC; i++) {
            const double *x = o + 36 * i, *xa = o + 36 * i + 18;
            double k0 = 2 * M_PI / (cases[i].lambda * 1e-9);
            /* the device gets float indices: compare with the retardance of those exact values */
            double expect = k0 * cases[i].d * ((double)(float)cases[i].ne - (double)(float)cases[i].no);
            cplxd e = X(x, 0, 0), ob = X(x, 1, 1);
            double got = atan2(e.im * ob.re - e.re * ob.im, e.re * ob.re + e.im * ob.im); /* arg(Xxx/Xyy) */
            double diff = fabs(wrap_pi(got - expect));
            /* lossless: |Xxx| = |Xyy| = 1, no coupling */
            double mag = fabs(hypot(e.re, e.im) - 1) + fabs(hypot(ob.re, ob.im) - 1);
            double off = hypot(X(x, 0, 1).re, X(x, 0, 1).im) + hypot(X(x, 1, 0).re, X(x, 1, 0).im);
            /* along the axis: both transverse modes (y, z) see n_o, no retardance */
            cplxd ya = X(xa, 1, 1), za = X(xa, 2, 2);
            double ret_axis = atan2(ya.im * za.re - ya.re * za.im, ya.re * za.re + ya.im * za.im);
            printf("  %s: n_o %.3f n_e %.3f d %.0e m: retardance %.6f (expected %.6f, |d| %.1e rel %.1e), along "
                   "the axis %.1e\n",
                   prec_name(dbl), cases[i].no, cases[i].ne, cases[i].d, got, wrap_pi(expect), diff,
                   diff / fabs(expect), ret_axis);
            assert_true(diff <= 1e-5 * fabs(expect));
            printf("    |1 - |X_ii|| %.1e, off-diagonal %.1e\n", mag, off);
            assert_true(mag < (dbl ? 1e-12 : 1e-5));
            assert_true(off < (dbl ? 1e-12 : 1e-5));
            assert_true(fabs(ret_axis) < (dbl ? 1e-12 : 1e-5));
        }
        free(o);
    }
}

/* An optically active isotropic medium turns linear polarization by rho * l, clockwise
 * seen facing the beam for rho > 0, whichever way the light goes. */
static void test_optical_rotation(void **state)
{
    (void)state;
    const struct { double rho, l, lambda; double w[3]; } cases[] = {
        {1.16, 0.2, 589.3, {0, 0, 1}},     /* sugar solution ~6.65 deg/dm, 20 cm */
        {1.16, 0.2, 589.3, {0, 0, -1}},    /* the other way */
        {378.0, 1e-3, 589.3, {0, 1, 0}},   /* quartz along its axis: 21.7 deg/mm */
        {-50.0, 0.01, 589.3, {0.6, 0, 0.8}},
        {10.0, 0.05, 450.0, {0, 0, 1}},    /* Biot's law: (589.3/450)^2 times stronger */
    };
    enum { NC = 5 };
    gj_medium_desc m[NC];
    double rows[5 * NC];
    for (int i = 0; i < NC; i++) {
        m[i] = isotropic(1.34);
        m[i].rot_power = (float)cases[i].rho;
        for (int k = 0; k < 3; k++)
            rows[5 * i + k] = cases[i].w[k];
        rows[5 * i + 3] = cases[i].lambda;
        rows[5 * i + 4] = cases[i].l;
    }
    for (int dbl = 0; dbl < NPREC; dbl++) {
        double *o = run_media(dbl, m, rows, NC);
        for (int i = 0; i < NC; i++) {
            const double *x = o + 18 * i;
            const double *w = cases[i].w;
            /* transverse basis (e1, e2 = w x e1) */
            double h[3] = {fabs(w[0]) < 0.9 ? 1 : 0, fabs(w[0]) < 0.9 ? 0 : 1, 0};
            double d = h[0] * w[0] + h[1] * w[1] + h[2] * w[2];
            double e1[3] = {h[0] - d * w[0], h[1] - d * w[1], h[2] - d * w[2]};
            double ln = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
            for (int k = 0; k < 3; k++)
                e1[k] /= ln;
            double e2[3] = {w[1] * e1[2] - w[2] * e1[1], w[2] * e1[0] - w[0] * e1[2], w[0] * e1[1] - w[1] * e1[0]};
            /* out = X e1; components along e1, e2 (real up to a global phase) */
            double o1r = 0, o1i = 0, o2r = 0, o2i = 0;
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    cplxd v = X(x, r, c);
                    o1r += e1[r] * v.re * e1[c], o1i += e1[r] * v.im * e1[c];
                    o2r += e2[r] * v.re * e1[c], o2i += e2[r] * v.im * e1[c];
                }
            /* the two components share one phase: angle = atan2(|o2| sign, |o1| sign) */
            double ang = atan2(o2r * o1r + o2i * o1i, o1r * o1r + o1i * o1i);
            /* with the float-exact inputs the device receives */
            double ratio = (double)589.3f / cases[i].lambda;
            double expect = -(double)(float)cases[i].rho * ratio * ratio * cases[i].l; /* right-handed about w */
            double diff = fabs(wrap_pi(ang - expect));
            printf("  %s: rho %.2f rad/m over %.3g m at %.0f nm: rotation %.6f rad (expected %.6f)\n", prec_name(dbl),
                   cases[i].rho, cases[i].l, cases[i].lambda, ang, expect);
            assert_true(diff < (dbl ? 1e-10 : 2e-5));
        }
        free(o);
    }
}

/* A retarder sheet and the thin uniaxial plate of the same retardance give the same
 * Jones matrix up to a global phase; a dichroic medium attenuates each axis by
 * e^{-k0 kappa_k l}. */
static void test_dichroism(void **state)
{
    (void)state;
    gj_medium_desc m = isotropic(1.5);
    m.kappa[0] = 1e-7f; /* along x */
    m.kappa[1] = 0.0f;
    m.kappa[2] = 0.0f;
    double rows[5] = {0, 0, -1, 500, 2e-2};
    for (int dbl = 0; dbl < NPREC; dbl++) {
        double *o = run_media(dbl, &m, rows, 1);
        double k0 = 2 * M_PI / 500e-9;
        double ax = hypot(X(o, 0, 0).re, X(o, 0, 0).im), ay = hypot(X(o, 1, 1).re, X(o, 1, 1).im);
        double ex = exp(-k0 * (double)1e-7f * 2e-2);
        printf("  %s: dichroic |Xxx| %.6f (expected %.6f), |Xyy| %.6f\n", prec_name(dbl), ax, ex, ay);
        assert_true(fabs(ax - ex) < (dbl ? 1e-10 : 1e-5));
        assert_true(fabs(ay - 1.0) < (dbl ? 1e-10 : 1e-5));
        free(o);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dispersion),     cmocka_unit_test(test_metals),
        cmocka_unit_test(test_elements),       cmocka_unit_test(test_uniaxial_plate),
        cmocka_unit_test(test_optical_rotation), cmocka_unit_test(test_dichroism),
    };
    return cmocka_run_group_tests_name("optics", tests, setup, teardown);
}
