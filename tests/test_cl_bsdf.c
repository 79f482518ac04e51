/* Polarization BSDFs (kernels/materials/bsdf.h) on their own, on the OpenCL device (float):
 *  - smooth dielectric: the reflect/refract sampling estimator reproduces R and T of the
 *    Fresnel reference for polarized incident states, R + T = 1, TIR gives R = 1;
 *  - uniform unpolarized environment (white furnace): a lossless interface is invisible
 *    (S0 = environment, S1 = S2 = S3 = 0), Lambert and specularFactor-0 coated diffuse are
 *    exactly rho, rough lobes lose energy but never gain it, and BSDF sampling agrees with
 *    eval / pdf under uniform sampling (and the pdf integrates to the sampled fraction);
 *  - Brewster's angle, gold's normal reflectance from the metal table, Gulbrandsen's R(0);
 *  - coated diffuse: exit polarization (T_p > T_s: p-polarized, S1 < 0 in the (s, p) frame)
 *    and unpolarized at normal exit; the white furnace of the glTF base (coat over a white
 *    base) within 1% of 1 and never above it, at roughness 0 to 1 and ior 1.3 to 2;
 *  - thin films: the soap / TiO2 rows of tests/data/optics/thin_films.csv.
 * Statistical tolerances are 5 standard errors from the per-sample variance (derived in
 * closed form where the estimator is known, else measured), plus float rounding. */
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

#include "common/cl_fixture.h"
#include "common/test_util.h"
#include "cl/runtime.h"
#include "device/bsdfs.h"
#include "spectral/metals.h"
#include "spectral/spectrum.h"

#define IN_STRIDE 20
#define OUT_STRIDE 12

static gj_cl cl;
static cl_program prog;
static cl_mem metal_buf;

static int setup(void **state)
{
    (void)state;
    if (gj_test_cl_open_program(&cl, "bsdf_eval.cl", "", &prog)) return -1;
    float *nk = gj_metal_pack();
    cl_int st;
    metal_buf = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                               sizeof(float) * 2 * GJ_METAL_SAMPLES * (size_t)gj_metal_count, nk, &st);
    CHECK(st);
    free(nk);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    clReleaseMemObject(metal_buf);
    clReleaseProgram(prog);
    gj_cl_close(&cl);
    return 0;
}

/* Runs `kernel` over n rows of IN_STRIDE floats; returns n * OUT_STRIDE floats (malloc'd). */
static float *run(const char *kernel, const gj_gpu_bsdf *recs, int nrec, const float *in, int n)
{
    cl_int st;
    cl_kernel k = clCreateKernel(prog, kernel, &st);
    CHECK(st);
    cl_mem brec = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof *recs * (size_t)nrec,
                                 (void *)recs, &st);
    CHECK(st);
    cl_mem bin = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                sizeof(float) * IN_STRIDE * (size_t)n, (void *)in, &st);
    CHECK(st);
    cl_mem bout = clCreateBuffer(cl.context, CL_MEM_WRITE_ONLY, sizeof(float) * OUT_STRIDE * (size_t)n, NULL, &st);
    CHECK(st);
    CHECK(clSetKernelArg(k, 0, sizeof brec, &brec));
    CHECK(clSetKernelArg(k, 1, sizeof metal_buf, &metal_buf));
    CHECK(clSetKernelArg(k, 2, sizeof bin, &bin));
    CHECK(clSetKernelArg(k, 3, sizeof bout, &bout));
    CHECK(clSetKernelArg(k, 4, sizeof n, &n));
    size_t g = (size_t)n;
    CHECK(clEnqueueNDRangeKernel(cl.queue, k, 1, NULL, &g, NULL, 0, NULL, NULL));
    float *out = malloc(sizeof(float) * OUT_STRIDE * (size_t)n);
    assert_non_null(out);
    CHECK(clEnqueueReadBuffer(cl.queue, bout, CL_TRUE, 0, sizeof(float) * OUT_STRIDE * (size_t)n, out, 0, NULL,
                              NULL));
    clReleaseMemObject(brec);
    clReleaseMemObject(bin);
    clReleaseMemObject(bout);
    clReleaseKernel(k);
    return out;
}

/* ---- records -------------------------------------------------------------------- */
static gj_gpu_bsdf rec_base(void)
{
    gj_gpu_bsdf r;
    memset(&r, 0, sizeof r);
    r.alpha = 1e-3f;
    r.spec_factor = 1.0f;
    r.ior_model = 0; /* GJ_IOR_CONSTANT */
    r.ior_coef[0] = 1.5f;
    r.metal = -1;
    const float white[3] = {1, 1, 1};
    assert_int_equal(gj_rgb_to_sigmoid(white, r.spec_color), 0);
    return r;
}

static gj_gpu_bsdf rec_glass(float ior, float alpha)
{
    gj_gpu_bsdf r = rec_base();
    r.transmission = 1.0f;
    r.ior_coef[0] = ior;
    r.alpha = alpha;
    return r;
}

/* One input row: wo at angle theta (deg) from +z in the xz plane (from below when theta > 90). */
static void row(float *a, int rec, float lambda, float rho, double theta_deg, int mode, int ns, int seed, float env_in)
{
    memset(a, 0, sizeof(float) * IN_STRIDE);
    double t = theta_deg * M_PI / 180.0;
    a[0] = (float)rec;
    a[1] = lambda;
    a[2] = rho;
    a[3] = 1.0f;
    a[4] = (float)sin(t);
    a[5] = 0.0f;
    a[6] = (float)cos(t);
    a[7] = 0.0f;
    a[8] = 0.0f;
    a[9] = 1.0f;
    a[10] = (float)mode;
    a[11] = (float)ns;
    a[12] = (float)seed;
    a[13] = env_in;
}

/* ---- double-precision Fresnel reference (PHYSICS.md s. 3) ------------------------- */
typedef struct ref_fresnel {
    double Rs, Rp, Ts, Tp;
} ref_fresnel;

static ref_fresnel ref_interface(double ni, double complex nt, double cos_i)
{
    double sin2 = 1.0 - cos_i * cos_i;
    double complex kzi = ni * cos_i;
    double complex kzt = csqrt(nt * nt - ni * ni * sin2);
    if (cimag(kzt) < 0 || (cimag(kzt) == 0 && creal(kzt) < 0))
        kzt = -kzt;
    double complex rs = (kzi - kzt) / (kzi + kzt);
    double complex rp = (nt * nt * kzi - ni * ni * kzt) / (nt * nt * kzi + ni * ni * kzt);
    ref_fresnel f;
    f.Rs = cabs(rs) * cabs(rs);
    f.Rp = cabs(rp) * cabs(rp);
    f.Ts = cimag(nt) == 0 ? 1.0 - f.Rs : NAN;
    f.Tp = cimag(nt) == 0 ? 1.0 - f.Rp : NAN;
    return f;
}

/* ---- smooth dielectric: the sampling estimator ------------------------------------ */
static void test_dielectric_estimator(void **state)
{
    (void)state;
    const double n = 1.5;
    gj_gpu_bsdf rec = rec_glass((float)n, 1e-3f);
    /* wo angles: outside (< 90) and inside (> 90: 180 - 50 is beyond the critical 41.8 deg). */
    const double ang[] = {0, 30, 60, 80, 89, 180, 160, 140, 139, 130, 110};
    const int na = (int)(sizeof ang / sizeof ang[0]);
    /* incident states (a, b) in the (s, p_in) basis: s, p, right circular, +45 linear */
    const double st[4][4] = {{1, 0, 0, 0}, {0, 0, 1, 0}, {M_SQRT1_2, 0, 0, M_SQRT1_2}, {M_SQRT1_2, 0, M_SQRT1_2, 0}};
    const int ns = 20000;
    int nrows = na * 4;
    float *in = calloc((size_t)nrows * IN_STRIDE, sizeof(float));
    for (int i = 0; i < na; i++)
        for (int s = 0; s < 4; s++) {
            float *a = in + IN_STRIDE * (4 * i + s);
            row(a, 0, 550.0f, 1.0f, ang[i], 2, ns, 17 + i * 4 + s, 1.0f);
            for (int k = 0; k < 4; k++)
                a[14 + k] = (float)st[s][k];
        }
    float *o = run("bsdf_furnace", &rec, 1, in, nrows);
    double worst = 0;
    for (int i = 0; i < na; i++) {
        int inside = ang[i] > 90;
        double c = fabs(cos(ang[i] * M_PI / 180));
        double n_o = inside ? n : 1.0, n_x = inside ? 1.0 : n;
        ref_fresnel f = ref_interface(n_o, n_x, c);
        int tir = n_o * n_o * (1 - c * c) >= n_x * n_x;
        if (tir)
            f.Rs = f.Rp = 1, f.Ts = f.Tp = 0;
        double Pr = 0.5 * (f.Rs + f.Rp), Pt = 1 - Pr;
        for (int s = 0; s < 4; s++) {
            double ws = st[s][0] * st[s][0] + st[s][1] * st[s][1], wp = st[s][2] * st[s][2] + st[s][3] * st[s][3];
            double Rpol = ws * f.Rs + wp * f.Rp, Tpol = ws * f.Ts + wp * f.Tp;
            const float *r = o + OUT_STRIDE * (4 * i + s);
            double tot = r[0], tr = r[8], refl = tot - tr;
            /* per-sample value: Rpol/Pr w.p. Pr, Tpol/Pt w.p. Pt */
            double var_t = Pt > 0 ? Tpol * Tpol * (1 - Pt) / Pt : 0;
            double var_tot = (Pr > 0 ? Rpol * Rpol / Pr : 0) + (Pt > 0 ? Tpol * Tpol / Pt : 0) - 1.0;
            /* float floor: the transmitted sample's |t'|^2 is computed from the far side at its own
             * angle, which for grazing wo lies next to the critical angle, where float32 Fresnel is
             * good to 6e-6 in amplitude (tests/data/optics README), ~1.5e-5 in power, and the
             * estimator divides it by P_t (or P_r). */
            double floor = 2e-5 + 1.5e-5 / fmax(fmin(Pr, Pt), 0.02);
            double tol_t = 5 * sqrt(fmax(var_t, 0) / ns) + floor, tol = 5 * sqrt(fmax(var_tot, 0) / ns) + floor;
            if (s == 0 || s == 2)
                printf("  wo %5.1f deg state %d: R %.5f (ref %.5f)  T %.5f (ref %.5f)  R+T %.5f  tol %.1e%s\n", ang[i],
                       s, refl, Rpol, tr, Tpol, tot, tol, tir ? "  TIR" : "");
            assert_true(fabs(tot - 1.0) <= tol);
            assert_true(fabs(tr - Tpol) <= tol_t);
            assert_true(fabs(refl - Rpol) <= tol_t + tol);
            if (tir) {
                assert_true(fabs(refl - 1.0) <= 2e-5);
                assert_true(tr == 0.0);
            }
            worst = fmax(worst, fabs(tot - 1.0));
        }
    }
    printf("  worst |R + T - 1| (MC, 20000 samples) = %.2e\n", worst);
    free(in);
    free(o);
}

/* ---- furnaces --------------------------------------------------------------------- */
/* Smooth dielectric in a uniform unpolarized environment of radiance n_side^2 on each side
 * (the equilibrium radiance of a medium): the leaving light must be n_o^2, unpolarized. */
static void test_dielectric_invisible(void **state)
{
    (void)state;
    const double n = 1.5;
    gj_gpu_bsdf rec = rec_glass((float)n, 1e-3f);
    const double ang[] = {0, 20, 45, 70, 85, 180, 165, 145, 135, 100};
    const int na = (int)(sizeof ang / sizeof ang[0]);
    const int ns = 20000;
    float *in = calloc((size_t)na * IN_STRIDE, sizeof(float));
    for (int i = 0; i < na; i++)
        row(in + IN_STRIDE * i, 0, 550.0f, 1.0f, ang[i], 0, ns, 101 + i, (float)(n * n));
    float *o = run("bsdf_furnace", &rec, 1, in, na);
    for (int i = 0; i < na; i++) {
        int inside = ang[i] > 90;
        double c = fabs(cos(ang[i] * M_PI / 180));
        double n_o = inside ? n : 1.0, n_x = inside ? 1.0 : n;
        ref_fresnel f = ref_interface(n_o, n_x, c);
        if (n_o * n_o * (1 - c * c) >= n_x * n_x)
            f.Rs = f.Rp = 1, f.Ts = f.Tp = 0;
        double Pr = 0.5 * (f.Rs + f.Rp), Pt = 1 - Pr;
        double L = n_o * n_o;
        /* S1 per sample: L (Rs - Rp)/(2 Pr) w.p. Pr, L (Ts - Tp)/(2 Pt) w.p. Pt; mean 0 */
        double v1 = L * L * ((Pr > 0 ? pow(f.Rs - f.Rp, 2) / (4 * Pr) : 0) + (Pt > 0 ? pow(f.Ts - f.Tp, 2) / (4 * Pt) : 0));
        double tol1 = 5 * sqrt(v1 / ns) + 1e-5 * L;
        const float *r = o + OUT_STRIDE * i;
        printf("  wo %5.1f deg: S0 %.6f (env %.4f)  S1 %+.1e S2 %+.1e S3 %+.1e (tol %.1e)\n", ang[i], r[0], L, r[1],
               r[2], r[3], tol1);
        assert_true(fabs(r[0] - L) <= 2e-5 * L);   /* every sample gives exactly L: float rounding only */
        assert_true(fabs(r[1]) <= tol1);
        assert_true(fabs(r[2]) <= 1e-5 * L);
        assert_true(fabs(r[3]) <= 1e-5 * L);
        assert_true(fabs(r[10] - 1.0) < 1e-6);
    }
    free(in);
    free(o);
}

/* Lambert: specularFactor 0 is exactly rho, unpolarized; also by eval + uniform sampling. */
static void test_lambert_exact(void **state)
{
    (void)state;
    gj_gpu_bsdf rec = rec_base();
    rec.spec_factor = 0.0f;
    const double ang[] = {0, 40, 80};
    const int ns = 20000;
    float in[6 * IN_STRIDE];
    for (int i = 0; i < 3; i++) {
        row(in + IN_STRIDE * i, 0, 550.0f, 0.7f, ang[i], 0, ns, 7 + i, 1.0f);
        row(in + IN_STRIDE * (3 + i), 0, 550.0f, i == 0 ? 1.0f : 0.7f, ang[i], 1, ns, 70 + i, 1.0f);
    }
    float *o = run("bsdf_furnace", &rec, 1, in, 6);
    for (int i = 0; i < 3; i++) {
        const float *s = o + OUT_STRIDE * i, *e = o + OUT_STRIDE * (3 + i);
        double rho_e = i == 0 ? 1.0 : 0.7;
        double sig = sqrt(fmax(e[9] - e[0] * e[0], 0) / ns);
        printf("  Lambert wo %2.0f: sampled S0 %.7f (rho 0.7) S1 %.1e; eval S0 %.5f (rho %.1f, +-%.1e), pdf integral %.4f\n",
               ang[i], s[0], s[1], e[0], rho_e, sig, e[10]);
        assert_true(fabs(s[0] - 0.7) <= 1e-6);
        assert_true(fabs(s[1]) <= 1e-6 && fabs(s[2]) <= 1e-6 && fabs(s[3]) <= 1e-6);
        assert_true(s[11] == 0.0f);
        assert_true(fabs(e[0] - rho_e) <= 5 * sig + 1e-6);
        assert_true(fabs(e[1]) <= 1e-6 && fabs(e[2]) <= 1e-6);
        /* the cosine pdf integrates to 1; per-sample value 4 cos (upper half) or 0 */
        assert_true(fabs(e[10] - 1.0) <= 5 * sqrt(3.0 / ns));
    }
    free(o);
}

/* Rough and coated lobes: energy <= 1 (the environment level), sampling agrees with eval and
 * its pdf at the sampled directions (mode 3: exactly, up to float rounding), and with eval +
 * uniform sphere sampling (wide lobes only: a narrow lobe is a heavy-tailed target for the
 * uniform estimator); the pdf integrates to the fraction of samples that are not absorbed. */
static void test_furnace_rough(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[5];
    recs[0] = rec_glass(1.5f, 0.09f);   /* rough glass, roughness 0.3 */
    recs[1] = rec_glass(1.5f, 0.36f);   /* roughness 0.6 */
    recs[2] = rec_base();               /* rough gold */
    recs[2].metallic = 1.0f;
    recs[2].conductor = GJ_BSDF_METAL_TABLE;
    recs[2].metal = gj_metal_find("Au");
    recs[2].alpha = 0.25f;
    recs[3] = rec_base();               /* rough coated diffuse */
    recs[3].alpha = 0.25f;
    recs[4] = rec_base();               /* smooth coated diffuse, white */
    assert_true(recs[2].metal >= 0);
    const char *name[5] = {"rough glass a=0.09", "rough glass a=0.36", "rough gold a=0.25", "coated diffuse a=0.25",
                           "coated diffuse smooth"};
    const int wide[5] = {0, 1, 1, 1, 1};
    const double ang[] = {10, 50, 75, 170, 130};
    const int na = 5, ns = 40000;
    int nrows = 5 * na * 3;
    float *in = calloc((size_t)nrows * IN_STRIDE, sizeof(float));
    int k = 0;
    for (int m = 0; m < 5; m++)
        for (int i = 0; i < na; i++)
            for (int mode = 0; mode < 4; mode++) {
                if (mode == 2)
                    continue;
                double a = ang[i];
                if (m >= 2 && a > 90) a = 180 - a + 5;   /* opaque: two-sided, same as the front */
                row(in + IN_STRIDE * k, m, 550.0f, m >= 3 ? 0.8f : 1.0f, a, mode, ns, 1000 + k, m < 2 ? 2.25f : 1.0f);
                k++;
            }
    float *o = run("bsdf_furnace", recs, 5, in, nrows);
    k = 0;
    for (int m = 0; m < 5; m++)
        for (int i = 0; i < na; i++, k += 3) {
            const float *s = o + OUT_STRIDE * k, *e = o + OUT_STRIDE * (k + 1), *c = o + OUT_STRIDE * (k + 2);
            double a = in[IN_STRIDE * k + 6];
            double L = (m < 2 && a < 0) ? 2.25 : 1.0;   /* n_o^2: the invisible level */
            double ss = sqrt(fmax(s[9] - s[0] * s[0], 0) / ns), se = sqrt(fmax(e[9] - e[0] * e[0], 0) / ns);
            /* smooth coat: its delta lobe is only in the sampled estimate */
            double s0 = s[0] - (m == 4 ? s[11] : 0);
            printf("  %-22s cos_o %+.3f: albedo/env sampled %.4f (+-%.4f) eval %.4f (+-%.4f); S1 %+.4f / %+.4f; "
                   "valid %.4f pdf-int %.4f; at samples: pdf %.1e weight %.1e J %.1e (%d)\n",
                   name[m], a, s[0] / L, ss / L, e[0] / L, se / L, s[1] / L, e[1] / L, s[10], e[10], c[0], c[1],
                   c[2], (int)c[3]);
            assert_true(s[0] <= L * (1 + 1e-5) + 5 * ss);
            assert_true(c[3] > 0.5 * ns * s[10] * (m == 4 ? 0.5 : 1.0));
            assert_true(c[0] < 2e-3 && c[1] < 2e-3 && c[2] < 1e-3);
            if (!wide[m])
                continue;
            assert_true(fabs(s0 - e[0]) <= 5 * sqrt(ss * ss + se * se) + 1e-5);
            if (m != 4) {
                assert_true(fabs(s[1] - e[1]) <= 5 * sqrt(s[9] / ns + e[9] / ns) + 1e-5);
                assert_true(fabs(s[10] - e[10]) <= 5 * sqrt(e[9] / ns / (L * L)) + 0.02);
            }
        }
    free(in);
    free(o);
}

/* Thin-walled transmission (materials/thin_dielectric.h) in a white environment on both sides, tint 1: the
 * smooth sheet is lossless (R' + T' = 1 per polarization: the albedo is 1 within 1%, never above), the
 * rough one loses what single scattering loses and never gains; sampling agrees with eval and its pdf at
 * the sampled directions, and with eval + uniform sphere sampling; the sheet has the same albedo from
 * both sides. */
static void test_furnace_thin_walled(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[3];
    const float alphas[3] = {1e-3f, 0.09f, 0.36f};
    for (int m = 0; m < 3; m++) {
        recs[m] = rec_glass(1.5f, alphas[m]);
        recs[m].flags = GJ_BSDF_REC_THIN_WALLED;
    }
    const char *name[3] = {"thin smooth", "thin rough a=0.09", "thin rough a=0.36"};
    const double ang[] = {10, 50, 75, 170, 130};
    const int na = 5, ns = 40000;
    int nrows = 3 * na * 3;
    float *in = calloc((size_t)nrows * IN_STRIDE, sizeof(float));
    int k = 0;
    for (int m = 0; m < 3; m++)
        for (int i = 0; i < na; i++)
            for (int mode = 0; mode < 4; mode++) {
                if (mode == 2) continue;
                row(in + IN_STRIDE * k, m, 550.0f, 1.0f, ang[i], mode, ns, 3000 + k, 1.0f);
                k++;
            }
    float *o = run("bsdf_furnace", recs, 3, in, nrows);
    k = 0;
    for (int m = 0; m < 3; m++)
        for (int i = 0; i < na; i++, k += 3) {
            const float *s = o + OUT_STRIDE * k, *e = o + OUT_STRIDE * (k + 1), *c = o + OUT_STRIDE * (k + 2);
            double a = in[IN_STRIDE * k + 6];
            double ss = sqrt(fmax(s[9] - s[0] * s[0], 0) / ns), se = sqrt(fmax(e[9] - e[0] * e[0], 0) / ns);
            printf("  %-18s cos_o %+.3f: albedo sampled %.4f (+-%.4f) eval %.4f (+-%.4f); S1 %+.4f; valid %.4f; "
                   "at samples: pdf %.1e weight %.1e J %.1e (%d)\n",
                   name[m], a, s[0], ss, e[0], se, s[1], s[10], c[0], c[1], c[2], (int)c[3]);
            assert_true(s[0] <= 1.0 + 1e-5 + 5 * ss);
            if (m == 0) {
                assert_true(fabs(s[0] - 1.0) < 0.01);
                continue;
            }
            assert_true(c[3] > 0.5 * ns * s[10]);
            assert_true(c[0] < 2e-3 && c[1] < 2e-3 && c[2] < 1e-3);
            if (m == 2) assert_true(fabs(s[0] - e[0]) <= 5 * sqrt(ss * ss + se * se) + 1e-5);
        }
    free(in);
    free(o);
}

/* The thin slab's unpolarized reflectance R' = (2 Rs / (1 + Rs) + 2 Rp / (1 + Rp)) / 2 (thin_dielectric.h). */
static double slab_r(double n, double cos_i)
{
    ref_fresnel f = ref_interface(1.0, n, cos_i);
    return 0.5 * (2 * f.Rs / (1 + f.Rs) + 2 * f.Rp / (1 + f.Rp));
}

/* KHR_materials_specular on a thin-walled sheet (GJ_BSDF_REC_SPEC_GLASS, materials/thin_dielectric.h), in a
 * white environment on both sides, tint 1: specularFactor 0.5 halves the smooth sheet's reflection
 * (against the slab's R' in double precision) and the rest is transmitted (albedo 1 within 1%, never
 * above); specularColorFactor 0.5 reflects as the sheet of index n' with F0' = 0.04 x 0.5; a rough sheet's
 * reflection is halved too and its albedo stays <= 1; the sheet without the flag is glTF's default. */
static void test_thin_walled_specular(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[5];
    const float alphas[5] = {1e-3f, 1e-3f, 1e-3f, 0.09f, 0.09f};
    for (int m = 0; m < 5; m++) {
        recs[m] = rec_glass(1.5f, alphas[m]);
        recs[m].flags = GJ_BSDF_REC_THIN_WALLED;
    }
    recs[1].spec_factor = recs[4].spec_factor = 0.5f;
    recs[1].flags |= GJ_BSDF_REC_SPEC_GLASS;
    recs[4].flags |= GJ_BSDF_REC_SPEC_GLASS;
    const float grey[3] = {0.5f, 0.5f, 0.5f};
    assert_int_equal(gj_rgb_to_sigmoid(grey, recs[2].spec_color), 0);
    recs[2].flags |= GJ_BSDF_REC_SPEC_F0 | GJ_BSDF_REC_SPEC_GLASS;
    double sc = gj_sigmoid_spectrum(recs[2].spec_color, 550.0f);
    double sq = 0.2 * sqrt(sc), n2 = (1 + sq) / (1 - sq);
    const char *name[5] = {"smooth, default", "smooth, factor 0.5", "smooth, colour 0.5", "rough, default",
                           "rough, factor 0.5"};
    const double ang[4] = {10, 60, 80, 170};
    const int na = 4, ns = 40000, nrows = 5 * na;
    float *in = calloc((size_t)nrows * IN_STRIDE, sizeof(float));
    for (int m = 0; m < 5; m++)
        for (int i = 0; i < na; i++)
            row(in + IN_STRIDE * (m * na + i), m, 550.0f, 1.0f, ang[i], 0, ns, 9100 + m * na + i, 1.0f);
    float *o = run("bsdf_furnace", recs, 5, in, nrows);
    int bad = 0;
    for (int i = 0; i < na; i++) {
        double ci = fabs(cos(ang[i] * M_PI / 180.0));
        double refl[5], tot[5], sig[5];
        for (int m = 0; m < 5; m++) {
            const float *r = o + OUT_STRIDE * (m * na + i);
            tot[m] = r[0];
            refl[m] = r[0] - r[8];
            sig[m] = sqrt(fmax(r[9], 0) / ns);   /* bounds the error of the total and of its reflected part */
        }
        double want[3] = {slab_r(1.5, ci), 0.5 * slab_r(1.5, ci), slab_r(n2, ci)};
        for (int m = 0; m < 5; m++) {
            printf("  thin sheet %-18s %3.0f deg: albedo %.5f (+-%.5f), reflected %.5f", name[m], ang[i], tot[m], sig[m],
                   refl[m]);
            if (m < 3) {
                /* smooth: each sample carries 1, reflected with probability R': binomial error */
                double sb = sqrt(want[m] * (1 - want[m]) / ns);
                printf(" (want %.5f +-%.5f)", want[m], sb);
                bad += !(fabs(refl[m] - want[m]) < 5 * sb + 1e-5);
                bad += !(fabs(tot[m] - 1.0) < 0.01);
            }
            printf("\n");
            bad += !(tot[m] <= 1.0 + 1e-5 + 5 * sig[m]);
        }
        double sr = sqrt(sig[3] * sig[3] * 0.25 + sig[4] * sig[4]);
        printf("    rough: factor 0.5 reflects %.5f, half the default's %.5f (+-%.5f)\n", refl[4], 0.5 * refl[3], sr);
        bad += !(fabs(refl[4] - 0.5 * refl[3]) < 5 * sr);
        bad += !(tot[4] >= tot[3] - 5 * sqrt(sig[3] * sig[3] + sig[4] * sig[4]));   /* less reflected, more through */
    }
    assert_int_equal(bad, 0);
    free(in);
    free(o);
}

/* KHR_materials_specular's colour scales F0 only (GJ_BSDF_REC_SPEC_F0, materials/bsdf_impl.h
 * gj_bsdf_specular): a smooth coat of ior 1.5 with specularColorFactor 0.5 over a black base reflects as
 * the interface of index n' with ((n'-1)/(n'+1))^2 = 0.04 x 0.5, at every angle (normal incidence 0.02,
 * rising to 1 at grazing, untinted), where scaling the whole reflectance would give 0.5 R_1.5 (80 deg:
 * 0.195 instead of R_n'); over a white base the layer keeps its energy (furnace 1 within 1%). */
static void test_specular_color_f0(void **state)
{
    (void)state;
    gj_gpu_bsdf rec = rec_base();
    const float grey[3] = {0.5f, 0.5f, 0.5f};
    assert_int_equal(gj_rgb_to_sigmoid(grey, rec.spec_color), 0);
    rec.flags = GJ_BSDF_REC_SPEC_F0;
    double sc = gj_sigmoid_spectrum(rec.spec_color, 550.0f);
    double s = 0.2 * sqrt(sc), n2 = (1 + s) / (1 - s);
    const double ang[3] = {1, 60, 80};
    const int ns = 20000;
    float in[6 * IN_STRIDE];
    for (int i = 0; i < 3; i++) {
        row(in + IN_STRIDE * i, 0, 550.0f, 0.0f, ang[i], 0, ns, 500 + i, 1.0f);
        row(in + IN_STRIDE * (3 + i), 0, 550.0f, 1.0f, ang[i], 0, ns, 600 + i, 1.0f);
    }
    float *o = run("bsdf_furnace", &rec, 1, in, 6);
    for (int i = 0; i < 3; i++) {
        ref_fresnel f = ref_interface(1.0, n2, cos(ang[i] * M_PI / 180.0));
        double want = 0.5 * (f.Rs + f.Rp), f15 = 0.5 * (ref_interface(1.0, 1.5, cos(ang[i] * M_PI / 180.0)).Rs +
                                                          ref_interface(1.0, 1.5, cos(ang[i] * M_PI / 180.0)).Rp);
        const float *b = o + OUT_STRIDE * i, *w = o + OUT_STRIDE * (3 + i);
        double sw = sqrt(fmax(w[9] - w[0] * w[0], 0) / ns);
        printf("  specular colour 0.5 (F0 only, n' %.4f), %2.0f deg: black base %.5f (want %.5f; whole-coat scale "
               "%.5f), white base %.4f (+-%.4f)\n", n2, ang[i], b[0], want, sc * f15, w[0], sw);
        gj_test_assert_close(b[0], want, 1e-4);
        assert_true(fabs(w[0] - 1.0) < 0.01 && w[0] <= 1.0 + 1e-5 + 5 * sw);
    }
    free(o);
}

/* KHR_materials_diffuse_transmission on the coated base (white transmission colour): in a white
 * environment on both sides the albedo is 1 within 1% (the light the coat lets through goes to the far
 * side instead), never above; with the far side black, the factor-1 base shows only the coat's reflection
 * (the albedo of the same coat over a black base), and the rough lobe's eval (uniform sphere) agrees with
 * its sampling; from behind the surface is the same (two-sided). */
static void test_furnace_diffuse_transmission(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[3];
    const float white[3] = {1, 1, 1};
    for (int m = 0; m < 3; m++) {
        recs[m] = rec_base();
        assert_int_equal(gj_rgb_to_sigmoid(white, recs[m].dt_color), 0);
    }
    recs[0].dt_factor = 1.0f;              /* smooth coat, all transmitted */
    recs[1].dt_factor = 0.5f;              /* rough coat, half */
    recs[1].alpha = 0.25f;
    recs[2].alpha = 0.25f;                 /* reference: the rough coat over a black base */
    const double ang[3] = {10, 60, 170};
    const int ns = 40000;
    enum { NR = 2 * 3 * 2 * 2 };
    float *in = calloc((size_t)NR * IN_STRIDE, sizeof(float));
    int k = 0;
    for (int m = 0; m < 2; m++)
        for (int i = 0; i < 3; i++)
            for (int env = 0; env < 2; env++)
                for (int mode = 0; mode < 2; mode++, k++)
                    row(in + IN_STRIDE * k, m, 550.0f, 1.0f, ang[i], mode, ns, 7000 + k, env ? 1.0f : 0.0f);
    float *o = run("bsdf_furnace", recs, 3, in, NR);
    float ref_in[3 * IN_STRIDE];
    for (int i = 0; i < 3; i++) row(ref_in + IN_STRIDE * i, 2, 550.0f, 0.0f, ang[i] > 90 ? 180 - ang[i] : ang[i], 0,
                                    ns, 8000 + i, 1.0f);
    float *ro = run("bsdf_furnace", recs, 3, ref_in, 3);
    k = 0;
    for (int m = 0; m < 2; m++)
        for (int i = 0; i < 3; i++)
            for (int env = 0; env < 2; env++, k += 2) {
                const float *sm = o + OUT_STRIDE * k, *ev = o + OUT_STRIDE * (k + 1);
                double ss = sqrt(fmax(sm[9] - sm[0] * sm[0], 0) / ns), se = sqrt(fmax(ev[9] - ev[0] * ev[0], 0) / ns);
                printf("  diffuse transmission %.1f %s, %3.0f deg, below the normal %s: albedo sampled %.4f (+-%.4f) eval %.4f "
                       "(+-%.4f)\n", recs[m].dt_factor, m ? "rough" : "smooth", ang[i], env ? "white" : "black",
                       sm[0], ss, ev[0], se);
                assert_true(sm[0] <= 1.0 + 1e-5 + 5 * ss);
                if (env) assert_true(fabs(sm[0] - 1.0) < 0.01);
                if (m == 1) assert_true(fabs(sm[0] - ev[0]) <= 5 * sqrt(ss * ss + se * se) + 1e-4);
                if (m == 1 && !env) {
                    /* env_in lights the side below the normal: from the front, that black far side leaves the
                     * coat's reflection + half of 1 - it; from behind (wo's own side black), the half of 1 - it
                     * that crosses from the white front */
                    double rc = ro[OUT_STRIDE * i];
                    double want = ang[i] > 90 ? 0.5 * (1.0 - rc) : rc + 0.5 * (1.0 - rc);
                    printf("    coat alone %.4f: want %.4f\n", rc, want);
                    assert_true(fabs(sm[0] - want) < 0.01);
                }
            }
    free(in);
    free(o);
    free(ro);
}

/* The glTF base (coated diffuse) at albedo 1 in a uniform white environment: energy is
 * conserved (issue 14: the coat's internal reflections were lost, 0.88-0.91 for ior 1.5), at
 * every roughness and index, within 1% of 1 and never above 1 (beyond 5 standard errors and
 * float rounding). Roughness 0 is the smooth coat (its delta lobe included by sampling). */
static void test_furnace_coated_base(void **state)
{
    (void)state;
    const float rough[] = {0.0f, 0.25f, 0.5f, 1.0f}, ior[] = {1.3f, 1.5f, 2.0f};
    const double ang[] = {0, 45, 75, 85};
    enum { NRO = 4, NIO = 3, NA = 4 };
    const int ns = 40000;
    gj_gpu_bsdf recs[NRO * NIO];
    float in[NRO * NIO * NA * IN_STRIDE];
    for (int a = 0; a < NRO; a++)
        for (int b = 0; b < NIO; b++) {
            int m = a * NIO + b;
            recs[m] = rec_base();
            recs[m].alpha = gj_ggx_alpha(rough[a]);
            recs[m].ior_coef[0] = ior[b];
            for (int i = 0; i < NA; i++)
                row(in + IN_STRIDE * (m * NA + i), m, 550.0f, 1.0f, ang[i], 0, ns, 5000 + m * NA + i, 1.0f);
        }
    float *o = run("bsdf_furnace", recs, NRO * NIO, in, NRO * NIO * NA);
    double worst = 0;
    int bad = 0;
    for (int a = 0; a < NRO; a++)
        for (int b = 0; b < NIO; b++) {
            printf("  coated base roughness %.2f ior %.1f: albedo", rough[a], ior[b]);
            for (int i = 0; i < NA; i++) {
                const float *r = o + OUT_STRIDE * ((a * NIO + b) * NA + i);
                double sig = sqrt(fmax(r[9] - r[0] * r[0], 0) / ns);
                printf(" %.0f deg %.4f (+-%.4f)%s", ang[i], r[0], sig, i + 1 < NA ? "," : "\n");
                worst = fmax(worst, fabs(r[0] - 1.0));
                /* unpolarized light stays unpolarized in S2, S3 (S1: the coat's diattenuation) */
                bad += !(fabs(r[0] - 1.0) < 0.01) + !(r[0] <= 1.0 + 5 * sig + 1e-5) +
                       !(fabs(r[2]) <= 5 * sig + 1e-5 && fabs(r[3]) <= 5 * sig + 1e-5);
            }
        }
    printf("  worst |albedo - 1| = %.4f\n", worst);
    assert_int_equal(bad, 0);
    free(o);
}

/* ---- deterministic checks ----------------------------------------------------------- */
static void test_brewster(void **state)
{
    (void)state;
    gj_gpu_bsdf rec = rec_glass(1.5f, 1e-3f);
    float in[2 * IN_STRIDE];
    row(in, 0, 550.0f, 1.0f, atan(1.5) * 180 / M_PI, 0, 0, 0, 1.0f);
    row(in + IN_STRIDE, 0, 550.0f, 1.0f, 180.0 - atan(1 / 1.5) * 180 / M_PI, 0, 0, 0, 1.0f);
    in[10] = in[IN_STRIDE + 10] = 0.0f; /* u_lobe = 0: reflection */
    float *o = run("bsdf_one", &rec, 1, in, 2);
    for (int i = 0; i < 2; i++) {
        const float *r = o + OUT_STRIDE * i;
        double Rp = r[2] * r[2] + r[3] * r[3], Rs = r[0] * r[0] + r[1] * r[1];
        printf("  Brewster (%s): R_p = %.2e, R_s = %.5f, flags %d\n", i ? "inside" : "outside", Rp, Rs, (int)r[6]);
        assert_true(Rp < 1e-6);
        assert_true(Rs > 0.01);
        assert_true(((int)r[6] & 2) == 0);
    }
    free(o);
}

static void test_conductors(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[2];
    recs[0] = rec_base();
    recs[0].metallic = 1.0f;
    recs[0].conductor = GJ_BSDF_METAL_TABLE;
    recs[0].metal = gj_metal_find("Au");
    recs[1] = rec_base();
    recs[1].metallic = 1.0f; /* Gulbrandsen from the base colour */
    assert_true(recs[0].metal >= 0);
    /* rho from an uplifted gold-like base colour at three wavelengths */
    const float rgb[3] = {1.0f, 0.766f, 0.336f};
    float c[3];
    assert_int_equal(gj_rgb_to_sigmoid(rgb, c), 0);
    const float lam[3] = {450, 550, 650};
    float in[4 * IN_STRIDE];
    row(in, 0, 550.0f, 1.0f, 0, 0, 0, 0, 1.0f);
    for (int i = 0; i < 3; i++)
        row(in + IN_STRIDE * (1 + i), 1, lam[i], gj_sigmoid_spectrum(c, lam[i]), 0, 0, 0, 0, 1.0f);
    float *o = run("bsdf_one", recs, 2, in, 4);
    float n, k;
    gj_metal_ior(recs[0].metal, 550.0f, &n, &k);
    double R0 = ((n - 1.0) * (n - 1.0) + k * k) / ((n + 1.0) * (n + 1.0) + k * k);
    double Rs = o[0] * o[0] + o[1] * o[1], Rp = o[2] * o[2] + o[3] * o[3];
    printf("  gold 550 nm: n %.4f k %.4f: R(0) %.6f, BSDF |r_s|^2 %.6f |r_p|^2 %.6f, delta %d\n", n, k, R0, Rs, Rp,
           ((int)o[6] & 1));
    assert_true(fabs(Rs - R0) < 1e-5 && fabs(Rp - R0) < 1e-5);
    assert_true(((int)o[6] & 1) == 1);
    assert_true(o[4] == 1.0f);
    for (int i = 0; i < 3; i++) {
        const float *r = o + OUT_STRIDE * (1 + i);
        double rho = in[IN_STRIDE * (1 + i) + 2];
        double R = r[0] * r[0] + r[1] * r[1];
        printf("  Gulbrandsen %3.0f nm: uplifted rho %.6f, R(0) %.6f\n", lam[i], rho, R);
        assert_true(fabs(R - rho) < 2e-5);
    }
    free(o);
}

/* Coated diffuse (white base, ior 1.5, smooth coat): the diffuse lobe's exit Stokes. */
static void test_coated_polarization(void **state)
{
    (void)state;
    gj_gpu_bsdf rec = rec_base();
    const double ang[] = {0, 45, 70, 85};
    const int ns = 20000;
    float in[4 * IN_STRIDE];
    for (int i = 0; i < 4; i++)
        row(in + IN_STRIDE * i, 0, 550.0f, 1.0f, ang[i], 0, ns, 300 + i, 1.0f);
    float *o = run("bsdf_furnace", &rec, 1, in, 4);
    /* spec_k as the kernel computes it */
    double k = gj_sigmoid_spectrum(rec.spec_color, 550.0f);
    k = fmin(fmax(k, 0), 1);
    /* expected diffuse albedo T(wo) * rho * 2 int T(theta) cos sin / (1 - k E_avg), with E_avg =
     * 2 int R(theta) cos sin the coat's hemispherical reflectance (albedo scaling, coated_diffuse.h):
     * T(wo) rho */
    double avg = 0, e_avg = 0;
    const int nq = 4000;
    for (int q = 0; q < nq; q++) {
        double t = (q + 0.5) * (M_PI / 2) / nq;
        ref_fresnel f = ref_interface(1.0, 1.5, cos(t));
        avg += (1 - k * 0.5 * (f.Rs + f.Rp)) * 2 * cos(t) * sin(t) * (M_PI / 2) / nq;
        e_avg += 0.5 * (f.Rs + f.Rp) * 2 * cos(t) * sin(t) * (M_PI / 2) / nq;
    }
    avg /= 1 - k * e_avg;
    for (int i = 0; i < 4; i++) {
        const float *r = o + OUT_STRIDE * i;
        ref_fresnel f = ref_interface(1.0, 1.5, cos(ang[i] * M_PI / 180));
        double Ts = 1 - k * f.Rs, Tp = 1 - k * f.Rp;
        double dop = (Ts - Tp) / (Ts + Tp);   /* expected S1/S0 in the (s, p) frame */
        double e_alb = 0.5 * (Ts + Tp) * avg;
        double sig = sqrt(fmax(r[9] - r[0] * r[0], 0) / ns);
        printf("  coated diffuse wo %2.0f deg: diffuse S0 %.4f (ref %.4f), S1/S0 %+.5f (ref (Ts-Tp)/(Ts+Tp) %+.5f), "
               "S2/S0 %+.1e S3/S0 %+.1e; total %.4f\n",
               ang[i], r[4], e_alb, r[5] / r[4], dop, r[6] / r[4], r[7] / r[4], r[0]);
        assert_true(fabs(r[5] / r[4] - dop) < 1e-4);
        assert_true(fabs(r[6] / r[4]) < 1e-5 && fabs(r[7] / r[4]) < 1e-5);
        if (ang[i] == 0)
            assert_true(fabs(r[5] / r[4]) < 1e-5);
        else
            assert_true(r[5] < 0); /* p-polarized: more p than s leaves the coat */
        /* the diffuse part (its variance comes from J_enter only) */
        assert_true(fabs(r[4] - e_alb) <= 5 * sig + 1e-4);
        assert_true(r[0] <= 1.0 + 5 * sig);
    }
    free(o);
}

/* Thin films from tests/data/optics/thin_films.csv: single layer, lossless, on a lossless
 * substrate (the soap films in air and TiO2 on glass), as a smooth dielectric of the
 * substrate's index carrying the film. */
static void test_thin_film(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/tests/data/optics/thin_films.csv", GJPT_SOURCE_DIR);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    int cap = 4096, n = 0;
    gj_gpu_bsdf *recs = calloc((size_t)cap, sizeof *recs);
    float *in = calloc((size_t)cap * IN_STRIDE, sizeof(float));
    double *ref = calloc((size_t)cap * 2, sizeof(double));
    while (fgets(line, sizeof line, f) && n < cap) {
        char name[64];
        double v[23];
        char *p = strchr(line, ',');
        if (!p)
            continue;
        snprintf(name, sizeof name, "%.*s", (int)(p - line), line);
        int c = 0;
        for (char *t = p + 1; c < 23 && t; c++) {
            v[c] = strtod(t, NULL);
            t = strchr(t, ',');
            if (t)
                t++;
        }
        assert_int_equal(c, 23);
        /* columns after the case: 0 lambda, 1 angle, 2 n_amb, 3-4 n_L1, 5 d_L1, 6-7 n_L2, 8 d_L2, 9-10 n_sub, ... 19 Rs 20 Rp */
        if (v[2] != 1.0 || v[4] != 0 || v[8] != 0 || v[10] != 0)
            continue;
        gj_gpu_bsdf r = rec_glass((float)v[9], 1e-3f);
        r.irid_factor = 1.0f;
        r.irid_ior = (float)v[3];
        r.irid_thickness[0] = r.irid_thickness[1] = (float)v[5];
        recs[n] = r;
        row(in + IN_STRIDE * n, n, (float)v[0], 1.0f, v[1], 0, 0, 0, 1.0f);
        in[IN_STRIDE * n + 10] = 0.0f;   /* u_lobe 0: reflection */
        ref[2 * n] = v[19];
        ref[2 * n + 1] = v[20];
        n++;
    }
    fclose(f);
    assert_true(n > 2000);
    float *o = run("bsdf_one", recs, n, in, n);
    double worst = 0;
    int wr = 0;
    for (int i = 0; i < n; i++) {
        const float *r = o + OUT_STRIDE * i;
        double Rs = r[0] * r[0] + r[1] * r[1], Rp = r[2] * r[2] + r[3] * r[3];
        double e = fmax(fabs(Rs - ref[2 * i]), fabs(Rp - ref[2 * i + 1]));
        if (e > worst)
            worst = e, wr = i;
    }
    printf("  thin films: %d rows, worst |dR| %.2e (row %d: %.0f nm, %.0f deg)\n", n, worst, wr, in[IN_STRIDE * wr + 1],
           acos(in[IN_STRIDE * wr + 6]) * 180 / M_PI);
    assert_true(worst < 1e-4);
    free(o);
    free(recs);
    free(in);
    free(ref);
}

/* Dispersion (KHR_materials_dispersion's Abbe form, Sellmeier) reaches the interface, and
 * a refraction reports eta = n(wi side)/n(wo side). R(0) = ((n-1)/(n+1))^2. */
static void test_dispersion_eta(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[2];
    recs[0] = rec_glass(1.5168f, 1e-3f);
    recs[0].ior_model = 3; /* GJ_IOR_ABBE: n_d, 20 / V_d */
    recs[0].ior_coef[1] = 20.0f / 64.17f;
    recs[1] = rec_glass(1.5f, 1e-3f);
    recs[1].ior_model = 2; /* GJ_IOR_SELLMEIER, N-BK7 (Schott) */
    const float bk7[6] = {1.03961212f, 0.231792344f, 1.01046945f, 0.00600069867f, 0.0200179144f, 103.560653f};
    memcpy(recs[1].ior_coef, bk7, sizeof bk7);
    const double lam[3] = {486.13, 587.56, 656.27};
    float in[12 * IN_STRIDE];
    for (int m = 0; m < 2; m++)
        for (int i = 0; i < 3; i++)
            for (int t = 0; t < 2; t++) {
                float *a = in + IN_STRIDE * (6 * m + 2 * i + t);
                row(a, m, (float)lam[i], 1.0f, t ? 180.0 : 0.0, 0, 0, 0, 1.0f);
                a[10] = t ? 0.999f : 0.0f;   /* t = 1: refraction from inside */
            }
    float *o = run("bsdf_one", recs, 2, in, 12);
    for (int m = 0; m < 2; m++)
        for (int i = 0; i < 3; i++) {
            double n;
            if (m == 0) {
                n = 1.5168 + (1.5168 - 1) / 64.17 * (523655.0 / (lam[i] * lam[i]) - 1.5168);
            } else {
                double l2 = lam[i] * lam[i] * 1e-6;
                n = sqrt(1 + bk7[0] * l2 / (l2 - bk7[3]) + bk7[1] * l2 / (l2 - bk7[4]) + bk7[2] * l2 / (l2 - bk7[5]));
            }
            const float *r = o + OUT_STRIDE * (6 * m + 2 * i), *t = r + OUT_STRIDE;
            double R = r[0] * r[0] + r[1] * r[1], Rref = pow((n - 1) / (n + 1), 2);
            printf("  %s %.2f nm: n %.6f, R(0) %.7f (ref %.7f); refraction from inside: eta %.6f flags %d wi.z %+.3f\n",
                   m ? "N-BK7 Sellmeier" : "Abbe n_d 1.5168 V_d 64.17", lam[i], n, R, Rref, t[7], (int)t[6], t[10]);
            assert_true(fabs(R - Rref) < 2e-6);
            assert_true(((int)t[6] & 3) == 3);   /* DELTA | TRANSMISSION */
            assert_true(fabs(t[7] - 1.0 / n) < 2e-6);
            assert_true(t[10] > 0.999f);
        }
    free(o);
}

/* A thin film over a metal (KHR_materials_iridescence on a conductor) at normal incidence:
 * the Airy sum r = (r01 + r12 e^{2i beta}) / (1 + r01 r12 e^{2i beta}), beta = 2 pi n1 d / lambda,
 * in double on the host with gold's table index. */
static void test_film_on_metal(void **state)
{
    (void)state;
    gj_gpu_bsdf rec = rec_base();
    rec.metallic = 1.0f;
    rec.conductor = GJ_BSDF_METAL_TABLE;
    rec.metal = gj_metal_find("Au");
    rec.irid_factor = 1.0f;
    rec.irid_ior = 1.4f;
    rec.irid_thickness[0] = rec.irid_thickness[1] = 250.0f;
    const float lam[4] = {420, 500, 580, 700};
    float in[4 * IN_STRIDE];
    for (int i = 0; i < 4; i++)
        row(in + IN_STRIDE * i, 0, lam[i], 1.0f, 0, 0, 0, 0, 1.0f);
    float *o = run("bsdf_one", &rec, 1, in, 4);
    for (int i = 0; i < 4; i++) {
        float n, k;
        gj_metal_ior(rec.metal, lam[i], &n, &k);
        double complex n2 = n + I * k, n1 = 1.4;
        double complex r01 = (1 - n1) / (1 + n1), r12 = (n1 - n2) / (n1 + n2);
        double complex ph = cexp(2 * I * 2 * M_PI * 1.4 * 250.0 / lam[i]);
        double complex r = (r01 + r12 * ph) / (1 + r01 * r12 * ph);
        double R = cabs(r) * cabs(r);
        const float *q = o + OUT_STRIDE * i;
        double Rs = q[0] * q[0] + q[1] * q[1];
        printf("  film n 1.4, 250 nm on gold, %.0f nm: R %.6f (Airy %.6f; bare gold %.4f)\n", lam[i], Rs, R,
               (pow(n - 1, 2) + k * k) / (pow(n + 1, 2) + k * k));
        assert_true(fabs(Rs - R) < 1e-5);
    }
    free(o);
}

/* specularFactor 0 reproduces today's Lambert lobe of stages/shade.cl bit for bit (direction,
 * weight, pdf), for random normals, shading normals, wo on either side and rho. */
static void test_lambert_bits(void **state)
{
    (void)state;
    gj_gpu_bsdf rec = rec_base();
    rec.spec_factor = 0.0f;
    rec.alpha = 0.3f;
    float in[8 * IN_STRIDE];
    memset(in, 0, sizeof in);
    for (int i = 0; i < 8; i++) {
        in[IN_STRIDE * i + 1] = (float)(900 + i);
        in[IN_STRIDE * i + 2] = 4000.0f;
    }
    float *o = run("lambert_bits", &rec, 1, in, 8);
    double bad[4] = {0, 0, 0, 0}, trials = 0;
    for (int i = 0; i < 8; i++) {
        for (int k = 0; k < 4; k++)
            bad[k] += o[OUT_STRIDE * i + k];
        trials += o[OUT_STRIDE * i + 4];
    }
    printf("  %.0f Lambert samples: mismatches wi %.0f, weight %.0f, pdf %.0f, flags/alive %.0f\n", trials, bad[0],
           bad[1], bad[2], bad[3]);
    assert_true(trials > 30000);
    for (int k = 0; k < 4; k++)
        assert_true(bad[k] == 0);
    free(o);
}

/* gj_material -> gj_gpu_bsdf. */
static void test_material_record(void **state)
{
    (void)state;
    gj_material m;
    memset(&m, 0, sizeof m);
    snprintf(m.name, sizeof m.name, "test");
    m.base_color[0] = m.base_color[1] = m.base_color[2] = m.base_color[3] = 1;
    m.roughness = 0.5f;
    m.specular = 0.0f;
    m.specular_color[0] = m.specular_color[1] = m.specular_color[2] = 1;
    m.ior = 1.5f;
    m.optics = gj_material_optics_none();
    gj_gpu_bsdf r;
    char err[256];
    assert_int_equal(gj_bsdf_gpu_from_material(&m, &r, err, sizeof err), 0);
    assert_true(r.spec_factor == 0.0f && r.metallic == 0.0f && r.transmission == 0.0f);
    assert_true(fabsf(r.alpha - 0.25f) < 1e-7f && r.ior_model == 0 && r.ior_coef[0] == 1.5f);
    m.dispersion = 20.0f / 64.17f;
    m.transmission = 1.0f;
    assert_int_equal(gj_bsdf_gpu_from_material(&m, &r, err, sizeof err), 0);
    assert_true(r.ior_model == 3 && r.transmission == 1.0f && r.ior_coef[1] == m.dispersion);
    m.optics.flags |= GJ_OPTICS_CONDUCTOR;
    m.optics.conductor.kind = GJ_CONDUCTOR_TABULATED;
    m.optics.conductor.metal = gj_metal_find("Au");
    assert_int_equal(gj_bsdf_gpu_from_material(&m, &r, err, sizeof err), 0);
    assert_true(r.metallic == 1.0f && r.conductor == GJ_BSDF_METAL_TABLE && r.metal == m.optics.conductor.metal);
    m.optics.conductor.metal = 9999;
    assert_int_equal(gj_bsdf_gpu_from_material(&m, &r, err, sizeof err), -1);
    printf("  bad metal: %s\n", err);
    assert_non_null(strstr(err, "test"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_material_record),
        cmocka_unit_test(test_brewster),
        cmocka_unit_test(test_conductors),
        cmocka_unit_test(test_thin_film),
        cmocka_unit_test(test_dispersion_eta),
        cmocka_unit_test(test_film_on_metal),
        cmocka_unit_test(test_dielectric_estimator),
        cmocka_unit_test(test_dielectric_invisible),
        cmocka_unit_test(test_lambert_exact),
        cmocka_unit_test(test_lambert_bits),
        cmocka_unit_test(test_coated_polarization),
        cmocka_unit_test(test_furnace_rough),
        cmocka_unit_test(test_furnace_coated_base),
        cmocka_unit_test(test_furnace_thin_walled),
        cmocka_unit_test(test_specular_color_f0),
        cmocka_unit_test(test_furnace_diffuse_transmission),
        cmocka_unit_test(test_thin_walled_specular),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
