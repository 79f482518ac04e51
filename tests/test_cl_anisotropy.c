/* Anisotropic GGX (kernels/materials/anisotropic_ggx.h, KHR_materials_anisotropy through
 * gj_bsdf_set_anisotropy) and normal maps (kernels/materials/normal_map.h) on the OpenCL
 * device (float):
 *  - ax == ay is bit-identical to the isotropic ggx.h functions (isotropic materials unchanged);
 *  - the normalisation of D: integral of D(m) cos(theta_m) over the hemisphere = 1;
 *  - VNDF sampling (Heitz 2018) of the anisotropic conductor: a chi-square test of the sampled
 *    directions against the pdf of gj_bsdf_eval, and per sample pdf = eval's pdf and
 *    weight = value / pdf;
 *  - reciprocity f(wo, wi) = f(wi, wo) (scalar part and unpolarized Fresnel);
 *  - white furnace of a lossless anisotropic conductor: energy <= 1, the single-scattering
 *    loss printed (no multiple-scattering compensation);
 *  - the lobe seen from the normal: elongated along the (rotated) tangent for strength > 0,
 *    its elongation growing with strength, its axis at anisotropyRotation;
 *  - normal maps: a flat texel gives the vertex normal, a tilted one tilts it (and the mirror
 *    direction by twice the angle), the bitangent sign w, the valid-reflection bend
 *    (Cycles' ensure_valid_specular_reflection); furnaces of a normal-mapped white Lambert and
 *    smooth white conductor: never above 1, and no absorbed sample (black facet) on the mirror.
 * Statistical tolerances are 5 standard errors of the measured per-sample variance. */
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
#include "cl/runtime.h"
#include "device/bsdfs.h"
#include "spectral/metals.h"
#include "spectral/spectrum.h"

#define IN_STRIDE 20
#define OUT_STRIDE 8

static gj_cl cl;
static cl_program prog;
static cl_mem metal_buf;

static int setup(void **state)
{
    (void)state;
    if (gj_test_cl_open_program(&cl, "aniso_eval.cl", "", &prog)) return -1;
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

/* Runs `kernel` over n rows; recs NULL: a kernel (in, out, n). Returns n * per_row floats. */
static float *run(const char *kernel, const gj_gpu_bsdf *recs, int nrec, const float *in, int n, size_t per_row)
{
    cl_int st;
    cl_kernel k = clCreateKernel(prog, kernel, &st);
    CHECK(st);
    cl_mem brec = NULL;
    if (recs) {
        brec = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof *recs * (size_t)nrec,
                              (void *)recs, &st);
        CHECK(st);
    }
    cl_mem bin = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                sizeof(float) * IN_STRIDE * (size_t)n, (void *)in, &st);
    CHECK(st);
    size_t out_bytes = sizeof(float) * per_row * (size_t)n;
    cl_mem bout = clCreateBuffer(cl.context, CL_MEM_WRITE_ONLY, out_bytes, NULL, &st);
    CHECK(st);
    int a = 0;
    if (recs) {
        CHECK(clSetKernelArg(k, a++, sizeof brec, &brec));
        CHECK(clSetKernelArg(k, a++, sizeof metal_buf, &metal_buf));
    }
    CHECK(clSetKernelArg(k, a++, sizeof bin, &bin));
    CHECK(clSetKernelArg(k, a++, sizeof bout, &bout));
    CHECK(clSetKernelArg(k, a++, sizeof n, &n));
    size_t g = (size_t)n;
    CHECK(clEnqueueNDRangeKernel(cl.queue, k, 1, NULL, &g, NULL, 0, NULL, NULL));
    float *out = malloc(out_bytes);
    assert_non_null(out);
    CHECK(clEnqueueReadBuffer(cl.queue, bout, CL_TRUE, 0, out_bytes, out, 0, NULL, NULL));
    if (brec) clReleaseMemObject(brec);
    clReleaseMemObject(bin);
    clReleaseMemObject(bout);
    clReleaseKernel(k);
    return out;
}

/* ---- records and rows --------------------------------------------------------------- */
static gj_gpu_bsdf rec_base(void)
{
    gj_gpu_bsdf r;
    memset(&r, 0, sizeof r);
    r.alpha = 1e-3f;
    r.ior_model = 0;
    r.ior_coef[0] = 1.5f;
    r.metal = -1;
    const float white[3] = {1, 1, 1};
    assert_int_equal(gj_rgb_to_sigmoid(white, r.spec_color), 0);
    return r;
}

/* A conductor of constant index n + ik; n = 0, k = 1000: lossless (|r_s| = |r_p| = 1). */
static gj_gpu_bsdf rec_metal(float alpha, float n, float k)
{
    gj_gpu_bsdf r = rec_base();
    r.metallic = 1.0f;
    r.conductor = GJ_BSDF_METAL_CONSTANT;
    r.metal_n = n;
    r.metal_k = k;
    r.alpha = alpha;
    return r;
}

/* Bare Lambert (specularFactor 0). */
static gj_gpu_bsdf rec_lambert(void)
{
    gj_gpu_bsdf r = rec_base();
    r.alpha = 1.0f;
    r.spec_factor = 0.0f;
    return r;
}

static gj_gpu_bsdf rec_glass(float alpha)
{
    gj_gpu_bsdf r = rec_base();
    r.transmission = 1.0f;
    r.alpha = alpha;
    return r;
}

static void set3(float *a, double x, double y, double z)
{
    a[0] = (float)x;
    a[1] = (float)y;
    a[2] = (float)z;
}

/* wo at polar angle theta, azimuth phi (degrees) about +z. */
static void dir_deg(double theta, double phi, double d[3])
{
    double t = theta * M_PI / 180, p = phi * M_PI / 180;
    d[0] = sin(t) * cos(p);
    d[1] = sin(t) * sin(p);
    d[2] = cos(t);
}

/* A BSDF row: record, strength, rotation (rad), wo, n = ng = +z unless given. */
static void bsdf_row(float *a, int rec, double strength, double rot, const double wo[3], int ns, int seed)
{
    memset(a, 0, sizeof(float) * IN_STRIDE);
    a[0] = (float)rec;
    a[1] = 550.0f;
    a[2] = 1.0f;
    a[3] = (float)strength;
    a[4] = (float)rot;
    set3(a + 5, wo[0], wo[1], wo[2]);
    set3(a + 8, 0, 0, 1);
    set3(a + 11, 0, 0, 1);
    a[14] = (float)ns;
    a[15] = (float)seed;
}

static double urand(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* ---- ax == ay: bit for bit the isotropic functions ------------------------------------ */
static void test_isotropic_bit_identical(void **state)
{
    (void)state;
    const int n = 256;
    float *in = calloc((size_t)n * IN_STRIDE, sizeof(float));
    uint64_t s = 7;
    for (int i = 0; i < n; i++) {
        float *a = in + IN_STRIDE * i;
        double al = 1e-3 + urand(&s), m[3], w[3];
        dir_deg(89.0 * urand(&s), 360.0 * urand(&s), m);
        dir_deg(89.0 * urand(&s), 360.0 * urand(&s), w);
        a[0] = a[1] = (float)al;
        set3(a + 2, m[0], m[1], m[2]);
        set3(a + 5, w[0], w[1], w[2]);
        a[8] = (float)urand(&s);
        a[9] = (float)urand(&s);
    }
    float *o1 = run("aggx_funcs", NULL, 0, in, n, OUT_STRIDE), *o2 = run("ggx_funcs", NULL, 0, in, n, OUT_STRIDE);
    assert_memory_equal(o1, o2, sizeof(float) * OUT_STRIDE * (size_t)n);
    free(o1);
    free(o2);
    free(in);
}

/* ---- D normalisation ------------------------------------------------------------------ */
static void test_d_normalised(void **state)
{
    (void)state;
    const double ab[][2] = {{0.1, 0.1}, {0.5, 0.1}, {1.0, 0.05}, {0.3, 0.8}, {1.0, 1.0}, {0.7, 0.2}};
    const int n = (int)(sizeof ab / sizeof ab[0]);
    float in[6 * IN_STRIDE] = {0};
    for (int i = 0; i < n; i++) {
        in[IN_STRIDE * i] = (float)ab[i][0];
        in[IN_STRIDE * i + 1] = (float)ab[i][1];
        in[IN_STRIDE * i + 2] = 4000;
        in[IN_STRIDE * i + 3] = 720;
    }
    float *o = run("aggx_d_integral", NULL, 0, in, n, OUT_STRIDE);
    double worst = 0;
    for (int i = 0; i < n; i++) {
        double e = fabs(o[OUT_STRIDE * i] - 1.0);
        printf("  D normalisation ax %.2f ay %.2f: integral D cos = %.6f\n", ab[i][0], ab[i][1], o[OUT_STRIDE * i]);
        if (e > worst) worst = e;
    }
    /* Midpoint rule (4000 x 720 points) and float sums: measured below 1e-4; 1e-3 allows the
     * quadrature's error at ay = 0.05 (the narrowest lobe). */
    assert_true(worst < 1e-3);
    free(o);
}

/* ---- VNDF sampling: chi-square against eval's pdf, per-sample consistency ------------------ */
/* Wilson-Hilferty: the chi-square quantile of df degrees of freedom at the normal quantile z. */
static double chi2_quantile(int df, double z)
{
    double k = 2.0 / (9.0 * df);
    return df * pow(1.0 - k + z * sqrt(k), 3.0);
}

#define NZ 12
#define NP 24
#define SUB 12

static void chi2_case(const gj_gpu_bsdf *rec, double strength, double rot, const double wo[3], int seed,
                      const char *what)
{
    const int ns = 200000;
    float row[IN_STRIDE];
    bsdf_row(row, 0, strength, rot, wo, ns, seed);
    float *smp = run("aniso_sample", rec, 1, row, 1, (size_t)OUT_STRIDE * ns);
    /* Histogram of the sampled directions over (cos theta, phi) bins. */
    static double obs[NZ][NP], expct[NZ][NP];
    memset(obs, 0, sizeof obs);
    int valid = 0;
    for (int k = 0; k < ns; k++) {
        const float *o = smp + OUT_STRIDE * (size_t)k;
        if (!(o[4] > 0.0f)) continue;
        valid++;
        double z = o[2], phi = atan2(o[1], o[0]);
        if (phi < 0) phi += 2 * M_PI;
        int iz = (int)(z * NZ), ip = (int)(phi / (2 * M_PI) * NP);
        if (iz >= NZ) iz = NZ - 1;
        if (ip >= NP) ip = NP - 1;
        if (iz < 0) iz = 0;
        obs[iz][ip] += 1;
    }
    /* Expected: the eval pdf integrated over each bin (midpoint rule, SUB x SUB points, dOmega = dz dphi). */
    int npts = NZ * NP * SUB * SUB;
    float *in = calloc((size_t)npts * IN_STRIDE, sizeof(float));
    for (int iz = 0; iz < NZ; iz++)
        for (int ip = 0; ip < NP; ip++)
            for (int a = 0; a < SUB; a++)
                for (int b = 0; b < SUB; b++) {
                    double z = (iz + (a + 0.5) / SUB) / NZ, phi = 2 * M_PI * (ip + (b + 0.5) / SUB) / NP;
                    double r = sqrt(fmax(0.0, 1 - z * z));
                    float *q = in + IN_STRIDE * (size_t)(((iz * NP + ip) * SUB + a) * SUB + b);
                    bsdf_row(q, 0, strength, rot, wo, 0, 0);
                    set3(q + 17, r * cos(phi), r * sin(phi), z);
                }
    float *ev = run("aniso_eval", rec, 1, in, npts, OUT_STRIDE);
    double dA = (1.0 / NZ) * (2 * M_PI / NP) / (SUB * SUB), total = 0;
    for (int iz = 0; iz < NZ; iz++)
        for (int ip = 0; ip < NP; ip++) {
            double e = 0;
            for (int q = 0; q < SUB * SUB; q++) e += ev[OUT_STRIDE * (size_t)((iz * NP + ip) * SUB * SUB + q) + 1];
            expct[iz][ip] = e * dA * ns;
            total += e * dA;
        }
    /* Pool bins with fewer than 5 expected samples. */
    double chi2 = 0, pool_o = 0, pool_e = 0;
    int df = 0;
    for (int iz = 0; iz < NZ; iz++)
        for (int ip = 0; ip < NP; ip++) {
            if (expct[iz][ip] < 5) {
                pool_o += obs[iz][ip];
                pool_e += expct[iz][ip];
                continue;
            }
            double d = obs[iz][ip] - expct[iz][ip];
            chi2 += d * d / expct[iz][ip];
            df++;
        }
    if (pool_e > 0) {
        chi2 += (pool_o - pool_e) * (pool_o - pool_e) / fmax(pool_e, 1.0);
        df++;
    }
    double lim = chi2_quantile(df - 1, 3.719); /* p = 1e-4 */
    /* Per sample: the sampler's pdf and weight against eval at the sampled direction. */
    const int nchk = 2000;
    float *in2 = calloc((size_t)nchk * IN_STRIDE, sizeof(float));
    int nc = 0;
    for (int k = 0; k < ns && nc < nchk; k++) {
        const float *o = smp + OUT_STRIDE * (size_t)k;
        if (!(o[4] > 0.0f)) continue;
        bsdf_row(in2 + IN_STRIDE * nc, 0, strength, rot, wo, 0, 0);
        set3(in2 + IN_STRIDE * nc + 17, o[0], o[1], o[2]);
        nc++;
    }
    float *ev2 = run("aniso_eval", rec, 1, in2, nc, OUT_STRIDE);
    double worst_pdf = 0, worst_w = 0;
    nc = 0;
    for (int k = 0; k < ns && nc < nchk; k++) {
        const float *o = smp + OUT_STRIDE * (size_t)k;
        if (!(o[4] > 0.0f)) continue;
        const float *e = ev2 + OUT_STRIDE * nc++;
        worst_pdf = fmax(worst_pdf, fabs(e[1] / o[3] - 1));
        worst_w = fmax(worst_w, fabs(e[0] / e[1] / o[4] - 1));
    }
    printf("  VNDF %s: chi2 %.1f (df %d, limit %.1f at p = 1e-4), pdf integral %.4f vs sampled fraction %.4f; "
           "worst |pdf_eval/pdf - 1| %.2e, |value/pdf/weight - 1| %.2e\n",
           what, chi2, df - 1, lim, total, (double)valid / ns, worst_pdf, worst_w);
    assert_true(chi2 < lim);
    /* the integral of the pdf is the probability of a valid sample (5 sigma + quadrature 2e-3) */
    double p = (double)valid / ns;
    assert_true(fabs(total - p) < 5 * sqrt(p * (1 - p) / ns) + 2e-3);
    /* float: wi recomputed from the sampled normal differs in the last bits */
    assert_true(worst_pdf < 2e-3);
    assert_true(worst_w < 2e-3);
    free(ev2);
    free(in2);
    free(ev);
    free(in);
    free(smp);
}

static void test_vndf_chi2(void **state)
{
    (void)state;
    double wo[3];
    gj_gpu_bsdf r = rec_metal(0.1f, 0.2f, 3.0f);
    dir_deg(40, 20, wo);
    chi2_case(&r, 0.8, 0.5, wo, 11, "alpha 0.1 strength 0.8 rot 0.5, wo 40 deg");
    dir_deg(0, 0, wo);
    chi2_case(&r, 0.5, 0.0, wo, 12, "alpha 0.1 strength 0.5, wo normal");
    gj_gpu_bsdf r2 = rec_metal(0.3f, 0.2f, 3.0f);
    dir_deg(70, 200, wo);
    chi2_case(&r2, 1.0, 1.2, wo, 13, "alpha 0.3 strength 1 rot 1.2, wo 70 deg");
    gj_gpu_bsdf r3 = rec_metal(0.04f, 0.2f, 3.0f);
    dir_deg(55, 90, wo);
    chi2_case(&r3, 0.6, -0.7, wo, 14, "alpha 0.04 strength 0.6 rot -0.7, wo 55 deg");
}

/* ---- reciprocity ---------------------------------------------------------------------- */
static void test_reciprocity(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[3] = {rec_metal(0.2f, 0.2f, 3.0f), rec_glass(0.3f), rec_base()};
    recs[2].alpha = 0.25f; /* coated diffuse: its specular lobe */
    recs[2].spec_factor = 1.0f;
    const int n = 600;
    float *in = calloc((size_t)2 * n * IN_STRIDE, sizeof(float));
    uint64_t s = 3;
    for (int i = 0; i < n; i++) {
        double wo[3], wi[3];
        dir_deg(85 * urand(&s), 360 * urand(&s), wo);
        dir_deg(85 * urand(&s), 360 * urand(&s), wi);
        int rec = i % 3;
        double st = urand(&s), rot = 6.28 * urand(&s);
        float *a = in + IN_STRIDE * (2 * i), *b = a + IN_STRIDE;
        bsdf_row(a, rec, st, rot, wo, 0, 0);
        set3(a + 17, wi[0], wi[1], wi[2]);
        bsdf_row(b, rec, st, rot, wi, 0, 0);
        set3(b + 17, wo[0], wo[1], wo[2]);
    }
    float *o = run("aniso_eval", recs, 3, in, 2 * n, OUT_STRIDE);
    double worst = 0, worst_f = 0;
    int count = 0;
    for (int i = 0; i < n; i++) {
        const float *a = o + OUT_STRIDE * (2 * i), *b = a + OUT_STRIDE;
        const float *ia = in + IN_STRIDE * (2 * i);
        double co = ia[7], ci = ia[19]; /* wo.z, wi.z (unit by construction) */
        if (!(a[0] > 0.0f) && !(b[0] > 0.0f)) continue;
        double fa = a[0] / ci, fb = b[0] / co;
        double e = fabs(fa - fb) / fmax(fa, fb);
        if (fmax(fa, fb) < 1e-3) continue; /* far in the tails float relative error means nothing */
        worst = fmax(worst, e);
        worst_f = fmax(worst_f, fabs(a[2] - b[2]));
        count++;
    }
    printf("  reciprocity: %d pairs, worst relative |f(wo,wi) - f(wi,wo)| %.2e, worst Fresnel difference %.2e\n",
           count, worst, worst_f);
    assert_true(count > 300);
    assert_true(worst < 1e-3); /* float: D, G2 and the half vector each a few ulp */
    assert_true(worst_f < 1e-4);
    free(o);
    free(in);
}

/* ---- white furnace of a lossless anisotropic conductor -------------------------------- */
static void test_furnace(void **state)
{
    (void)state;
    const float alphas[] = {0.05f, 0.3f, 0.7f};
    const double strengths[] = {0.0, 0.5, 1.0}, thetas[] = {0, 45, 75};
    gj_gpu_bsdf recs[3];
    for (int a = 0; a < 3; a++) recs[a] = rec_metal(alphas[a], 0.0f, 1000.0f);
    const int ns = 40000, nrows = 27;
    float in[27 * IN_STRIDE];
    int r = 0;
    for (int a = 0; a < 3; a++)
        for (int si = 0; si < 3; si++)
            for (int t = 0; t < 3; t++) {
                double wo[3];
                dir_deg(thetas[t], 30, wo);
                bsdf_row(in + IN_STRIDE * r, a, strengths[si], 0.3, wo, ns, 100 + r);
                r++;
            }
    float *o = run("aniso_sample", recs, 3, in, nrows, (size_t)OUT_STRIDE * ns);
    r = 0;
    double worst_loss = 0;
    for (int a = 0; a < 3; a++)
        for (int si = 0; si < 3; si++) {
            printf("  furnace alpha %.2f strength %.1f:", alphas[a], strengths[si]);
            for (int t = 0; t < 3; t++, r++) {
                double sum = 0, sq = 0;
                for (int k = 0; k < ns; k++) {
                    const float *q = o + (size_t)OUT_STRIDE * ((size_t)r * ns + k);
                    double v = q[4] * q[5];
                    sum += v;
                    sq += v * v;
                }
                double m = sum / ns, se = sqrt(fmax(0.0, sq / ns - m * m) / ns);
                printf(" wo %2.0f deg E %.4f", thetas[t], m);
                assert_true(m <= 1.0 + 5 * se + 1e-5);
                worst_loss = fmax(worst_loss, 1 - m);
            }
            printf("\n");
        }
    printf("  single-scattering loss (no Kulla-Conty compensation): worst 1 - E = %.3f\n", worst_loss);
    free(o);
}

/* ---- the lobe: elongated along the rotated tangent ------------------------------------- */
/* Second moments of value_jones over wi near the mirror direction of wo = +z (a grid in the
 * projected disk |wi.xy| < 0.9): the highlight a viewer along the normal sees under a moving light. */
static void lobe_axes(const gj_gpu_bsdf *rec, double strength, double rot, double *angle, double *ratio)
{
    const int g = 81;
    float *in = calloc((size_t)g * g * IN_STRIDE, sizeof(float));
    double wo[3] = {0, 0, 1};
    for (int j = 0; j < g; j++)
        for (int i = 0; i < g; i++) {
            double x = 0.9 * (2.0 * (i + 0.5) / g - 1), y = 0.9 * (2.0 * (j + 0.5) / g - 1);
            double z2 = 1 - x * x - y * y;
            float *a = in + IN_STRIDE * (j * g + i);
            bsdf_row(a, 0, strength, rot, wo, 0, 0);
            set3(a + 17, x, y, z2 > 1e-4 ? sqrt(z2) : 1e-2);
        }
    float *o = run("aniso_eval", rec, 1, in, g * g, OUT_STRIDE);
    double sxx = 0, syy = 0, sxy = 0;
    for (int j = 0; j < g; j++)
        for (int i = 0; i < g; i++) {
            double x = 0.9 * (2.0 * (i + 0.5) / g - 1), y = 0.9 * (2.0 * (j + 0.5) / g - 1);
            if (x * x + y * y > 0.81) continue;
            double v = o[OUT_STRIDE * (j * g + i)];
            sxx += v * x * x;
            syy += v * y * y;
            sxy += v * x * y;
        }
    double tr = sxx + syy, det = sxx * syy - sxy * sxy, d = sqrt(fmax(0.0, tr * tr / 4 - det));
    double l1 = tr / 2 + d, l2 = tr / 2 - d;
    *angle = 0.5 * atan2(2 * sxy, sxx - syy);
    *ratio = sqrt(l1 / l2);
    free(o);
    free(in);
}

static void test_highlight_elongated_and_rotated(void **state)
{
    (void)state;
    gj_gpu_bsdf rec = rec_metal(0.15f, 0.2f, 3.0f);
    double prev = 0;
    const double strengths[] = {0.0, 0.25, 0.5, 0.75, 1.0};
    for (int s = 0; s < 5; s++) {
        double ang, ratio;
        lobe_axes(&rec, strengths[s], 0.0, &ang, &ratio);
        printf("  strength %.2f rotation 0: highlight axis %.2f deg, elongation (sqrt of the moment ratio) %.3f\n",
               strengths[s], ang * 180 / M_PI, ratio);
        if (s == 0) assert_true(fabs(ratio - 1) < 1e-3);
        else {
            assert_true(ratio > prev);               /* monotonic in strength */
            assert_true(fabs(ang) < 0.5 * M_PI / 180); /* along the tangent (+x) */
        }
        prev = ratio;
    }
    const double rots[] = {0.3, 1.0, -0.6, 2.0};
    for (int k = 0; k < 4; k++) {
        double ang, ratio;
        lobe_axes(&rec, 0.7, rots[k], &ang, &ratio);
        double want = remainder(rots[k], M_PI), err = fabs(remainder(ang - want, M_PI));
        printf("  strength 0.7 rotation %.2f rad: axis %.4f rad (error %.1e), elongation %.3f\n", rots[k], ang, err,
               ratio);
        assert_true(err < 0.5 * M_PI / 180); /* the 81x81 grid's square symmetry: measured < 1e-3 rad */
    }
}

/* ---- normal maps -------------------------------------------------------------------- */
static void nmap_row(float *a, const double n[3], const double t[4], const double rgb[3], double scale,
                     const double wo[3], const double ng[3])
{
    memset(a, 0, sizeof(float) * IN_STRIDE);
    set3(a, n[0], n[1], n[2]);
    for (int k = 0; k < 4; k++) a[3 + k] = (float)t[k];
    set3(a + 7, rgb[0], rgb[1], rgb[2]);
    a[10] = (float)scale;
    set3(a + 11, wo[0], wo[1], wo[2]);
    set3(a + 14, ng[0], ng[1], ng[2]);
}

static void test_normal_map_apply(void **state)
{
    (void)state;
    const double z[3] = {0, 0, 1}, tx[4] = {1, 0, 0, 1}, txm[4] = {1, 0, 0, -1};
    const double th = 20 * M_PI / 180;
    const double flat[3] = {0.5, 0.5, 1.0}, flat8[3] = {128 / 255.0, 128 / 255.0, 1.0};
    const double tilt_t[3] = {(sin(th) + 1) / 2, 0.5, (cos(th) + 1) / 2};
    const double tilt_b[3] = {0.5, (sin(th) + 1) / 2, (cos(th) + 1) / 2};
    float in[6 * IN_STRIDE];
    nmap_row(in, z, tx, flat, 1, z, z);
    nmap_row(in + IN_STRIDE, z, tx, flat8, 1, z, z);
    nmap_row(in + 2 * IN_STRIDE, z, tx, tilt_t, 1, z, z);
    nmap_row(in + 3 * IN_STRIDE, z, tx, tilt_b, 1, z, z);
    nmap_row(in + 4 * IN_STRIDE, z, txm, tilt_b, 1, z, z);
    nmap_row(in + 5 * IN_STRIDE, z, tx, tilt_t, 0.5, z, z);
    float *o = run("nmap", NULL, 0, in, 6, OUT_STRIDE);
    /* flat texel: the vertex normal */
    assert_true(fabs(o[0]) < 1e-6 && fabs(o[1]) < 1e-6 && fabs(o[2] - 1) < 1e-6);
    /* 8-bit flat (128, 128, 255): 1/255 off centre in x and y, a tilt of atan(sqrt(2)/255.) */
    double t8 = acos(o[OUT_STRIDE + 2]);
    printf("  8-bit flat texel tilt %.5f rad (expected %.5f)\n", t8, atan(sqrt(2.0) * (1.0 / 255) / 1.0));
    assert_true(fabs(t8 - atan(sqrt(2.0) / 255)) < 2e-4);
    /* tilted 20 deg toward t: n = (sin, 0, cos); the mirror direction of wo = n_vertex moves by 40 deg */
    const float *m = o + 2 * OUT_STRIDE;
    assert_true(fabs(m[0] - sin(th)) < 1e-5 && fabs(m[1]) < 1e-6 && fabs(m[2] - cos(th)) < 1e-5);
    double c = m[2], refl = acos(2 * c * c - 1);
    printf("  tilted normal map 20 deg: normal tilt %.4f deg, highlight (mirror direction) moved %.4f deg\n",
           acos(c) * 180 / M_PI, refl * 180 / M_PI);
    assert_true(fabs(refl - 2 * th) < 1e-4);
    /* toward the bitangent cross(n, t) w: +y for w = +1, -y for w = -1 */
    assert_true(fabs(o[3 * OUT_STRIDE + 1] - sin(th)) < 1e-5);
    assert_true(fabs(o[4 * OUT_STRIDE + 1] + sin(th)) < 1e-5);
    /* scale 0.5 halves x, y before normalizing */
    double x = 0.5 * sin(th), zz = cos(th), l = sqrt(x * x + zz * zz);
    assert_true(fabs(o[5 * OUT_STRIDE] - x / l) < 1e-5);
    free(o);
}

/* The bend toward ng: the mirror direction stays >= min(0.9 wo.ng, 0.01) above the surface;
 * normals that are already valid pass bit for bit. */
static void test_valid_reflection(void **state)
{
    (void)state;
    const int n = 4000;
    float *in = calloc((size_t)n * IN_STRIDE, sizeof(float));
    uint64_t s = 5;
    const double flat[3] = {0.5, 0.5, 1.0}, tz[4] = {1, 0, 0, 1};
    for (int i = 0; i < n; i++) {
        double nn[3], wo[3], ng[3] = {0, 0, 1};
        dir_deg(80 * urand(&s), 360 * urand(&s), nn);
        dir_deg(89.9 * urand(&s), 360 * urand(&s), wo);
        if (i % 2) for (int k = 0; k < 3; k++) { wo[k] = -wo[k]; } /* the back side */
        double tt[4] = {tz[0], tz[1], tz[2], tz[3]};
        /* tangent orthogonal to nn */
        double d = nn[0];
        tt[0] = 1 - d * nn[0];
        tt[1] = -d * nn[1];
        tt[2] = -d * nn[2];
        nmap_row(in + IN_STRIDE * i, nn, tt, flat, 1, wo, ng);
    }
    float *o = run("nmap", NULL, 0, in, n, OUT_STRIDE);
    int bent = 0;
    double worst = 1;
    for (int i = 0; i < n; i++) {
        const float *q = o + OUT_STRIDE * i, *a = in + IN_STRIDE * i;
        double iz = fabs(a[13]), th = fmin(0.9 * iz, 0.01);
        int changed = q[0] != q[3] || q[1] != q[4] || q[2] != q[5];
        bent += changed;
        worst = fmin(worst, q[6] - th);
        if (!(q[6] >= th - 2e-4))
            printf("    n (%.4f %.4f %.4f) wo (%.4f %.4f %.4f): bent (%.4f %.4f %.4f) margin %.3e th %.3e\n", a[0], a[1],
                   a[2], a[11], a[12], a[13], q[3], q[4], q[5], q[6] - th, th);
        assert_true(q[6] >= th - 1e-4); /* float: the closed-form root, measured 6.4e-5 below at worst */
        assert_true(q[7] * (a[13] < 0 ? -1 : 1) > 0.0f); /* wo above the bent normal's horizon */
        if (changed) assert_true(fabs(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] - 1) < 1e-5);
    }
    printf("  valid reflection: %d of %d normals bent; worst margin above the threshold %.2e\n", bent, n, worst);
    assert_true(bent > n / 20);
    free(o);
    free(in);
}

/* Furnaces of normal-mapped surfaces: a white Lambert and a smooth lossless conductor with the
 * shading normal tilted 30 and 60 deg from ng, wo from normal to grazing, with the bend (and the
 * mirror without it, to show the black facets the bend removes). */
static void test_normal_mapped_furnace(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[2] = {rec_lambert(), rec_metal(1e-3f, 0.0f, 1000.0f)};
    const double tilts[] = {30, 60}, thetas[] = {0, 40, 70, 85}, phis[] = {0, 180, 90};
    const int ns = 20000;
    int nrows = 2 * 2 * 4 * 3 * 2;
    float *in = calloc((size_t)nrows * IN_STRIDE, sizeof(float));
    int r = 0;
    for (int m = 0; m < 2; m++)
        for (int t = 0; t < 2; t++)
            for (int w = 0; w < 4; w++)
                for (int p = 0; p < 3; p++)
                    for (int fix = 0; fix < 2; fix++) {
                        double wo[3], nn[3];
                        dir_deg(thetas[w], phis[p], wo);
                        dir_deg(tilts[t], 0, nn);
                        float *a = in + IN_STRIDE * r++;
                        bsdf_row(a, m, 0.0, 0.0, wo, ns, 300 + r);
                        set3(a + 8, nn[0], nn[1], nn[2]);
                        a[16] = (float)fix;
                    }
    float *o = run("aniso_sample", recs, 2, in, nrows, (size_t)OUT_STRIDE * ns);
    double emax[2] = {0, 0};
    int black_fixed = 0, black_unfixed = 0;
    for (r = 0; r < nrows; r++) {
        int m = r / 48, fix = r % 2;
        double sum = 0, sq = 0;
        int absorbed = 0;
        for (int k = 0; k < ns; k++) {
            const float *q = o + (size_t)OUT_STRIDE * ((size_t)r * ns + k);
            double v = q[4] * q[5];
            sum += v;
            sq += v * v;
            absorbed += !(q[4] > 0.0f);
        }
        double e = sum / ns, se = sqrt(fmax(0.0, sq / ns - e * e) / ns);
        assert_true(e <= 1.0 + 5 * se + 1e-5);
        if (fix) emax[m] = fmax(emax[m], e);
        if (m == 1) {
            if (fix) black_fixed += absorbed;
            else black_unfixed += absorbed;
        }
    }
    printf("  normal-mapped furnace: white Lambert max E %.4f, smooth white conductor max E %.6f; mirror samples "
           "lost below the surface: %d with the bend, %d without\n",
           emax[0], emax[1], black_fixed, black_unfixed);
    assert_int_equal(black_fixed, 0);
    assert_true(black_unfixed > 0);
    free(o);
    free(in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isotropic_bit_identical),
        cmocka_unit_test(test_d_normalised),
        cmocka_unit_test(test_vndf_chi2),
        cmocka_unit_test(test_reciprocity),
        cmocka_unit_test(test_furnace),
        cmocka_unit_test(test_highlight_elongated_and_rotated),
        cmocka_unit_test(test_normal_map_apply),
        cmocka_unit_test(test_valid_reflection),
        cmocka_unit_test(test_normal_mapped_furnace),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
