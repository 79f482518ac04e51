/* Builds the RGB -> sigmoid-polynomial coefficient table of Jakob & Hanika 2019
 * ("A Low-Dimensional Function Space for Efficient Spectral Upsampling", CGF
 * 38(2)) for linear Rec.709 / sRGB primaries under D65, written from the paper:
 *
 *   s(l) = 1/2 + x / (2 sqrt(1 + x^2)),  x = c0 t^2 + c1 t + c2,  t = (l - 360)/470
 *
 * For every grid RGB, Gauss-Newton finds c minimising the CIELAB (CIE 1976)
 * distance between the colour of the reflectance s under D65 and the target:
 *   XYZ(s) = sum_l s(l) D65(l) cmf(l) dl / sum_l D65(l) ybar(l) dl     (1 nm, trapezoid)
 *   target = RGB -> XYZ with host/spectral/cie_tables.c gj_linear_srgb_to_xyz,
 * both mapped to Lab with the white point XYZ(s = 1). The Jacobian is analytic.
 *
 * Grid (the paper's section 4): for each m = index of the largest component,
 * brightness z = rgb[m] on res points scale[k] = smoothstep(smoothstep(k/(res-1)))
 * and the other two components as fractions x/(res-1), y/(res-1) of z
 * (rgb[(m+1)%3] and rgb[(m+2)%3]). Each (m, x, y) column is solved from the middle
 * brightness k = res/5 (starting at c = 0, a flat 0.5 spectrum) upwards and then
 * downwards, each point starting from its neighbour's solution.
 *
 * The coefficients are stored converted to l in nm (c0 nm^-2, c1 nm^-1, c2), as
 * kernels/spectral/uplift.h evaluates them. Output format: see host/spectral/spectrum.c
 * (gj_uplift_init).
 *
 *   rgb2spec_opt OUT.bin [res=64] [threads=2]
 */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "spectral/spectrum.h"

#define NL GJ_CIE_COUNT

static double wl_t[NL];        /* normalised wavelength t in [0, 1] */
static double wl_w[NL][3];     /* D65 * cmf * trapezoid weight / Y(D65) */
static double white[3];        /* XYZ of s = 1 */
static double rgb_to_xyz[3][3];

static int res;
static float *scale;
static float *table; /* [3][res][res][res][3] */
static double worst_residual;
static long long total_iters;
static pthread_mutex_t stats_lock = PTHREAD_MUTEX_INITIALIZER;

static double d65_at(int nm)
{
    /* The 5 nm table linearly interpolated, as the renderer does. */
    int i = (nm - 360) / 5, r = (nm - 360) % 5;
    if (i >= GJ_D65_COUNT - 1) return gj_d65_5nm[GJ_D65_COUNT - 1];
    return gj_d65_5nm[i] + (gj_d65_5nm[i + 1] - gj_d65_5nm[i]) * (r / 5.0);
}

static void init_weights(void)
{
    double ysum = 0.0;
    for (int i = 0; i < NL; i++) {
        double tw = (i == 0 || i == NL - 1) ? 0.5 : 1.0, d = d65_at(360 + i) * tw;
        wl_t[i] = i / (double)(NL - 1);
        wl_w[i][0] = d * gj_cie1931_xbar[i];
        wl_w[i][1] = d * gj_cie1931_ybar[i];
        wl_w[i][2] = d * gj_cie1931_zbar[i];
        ysum += wl_w[i][1];
    }
    white[0] = white[1] = white[2] = 0.0;
    for (int i = 0; i < NL; i++)
        for (int k = 0; k < 3; k++) {
            wl_w[i][k] /= ysum;
            white[k] += wl_w[i][k];
        }
    memcpy(rgb_to_xyz, gj_linear_srgb_to_xyz, sizeof rgb_to_xyz);
}

/* CIELAB helper f and its derivative (CIE 15). */
static double lab_f(double v, double *dv)
{
    const double d = 6.0 / 29.0;
    if (v > d * d * d) {
        double c = cbrt(v);
        *dv = 1.0 / (3.0 * c * c);
        return c;
    }
    *dv = 1.0 / (3.0 * d * d);
    return v / (3.0 * d * d) + 4.0 / 29.0;
}

/* Lab of xyz and d(Lab)/d(XYZ). */
static void xyz_to_lab(const double xyz[3], double lab[3], double j[3][3])
{
    double f[3], df[3];
    for (int k = 0; k < 3; k++) {
        f[k] = lab_f(xyz[k] / white[k], &df[k]);
        df[k] /= white[k];
    }
    lab[0] = 116.0 * f[1] - 16.0;
    lab[1] = 500.0 * (f[0] - f[1]);
    lab[2] = 200.0 * (f[1] - f[2]);
    if (j) {
        memset(j, 0, 9 * sizeof(double));
        j[0][1] = 116.0 * df[1];
        j[1][0] = 500.0 * df[0];
        j[1][1] = -500.0 * df[1];
        j[2][1] = 200.0 * df[1];
        j[2][2] = -200.0 * df[2];
    }
}

/* Residual Lab(c) - target and its Jacobian d(residual)/dc. */
static double residual(const double c[3], const double target[3], double r[3], double jac[3][3])
{
    double xyz[3] = {0, 0, 0}, dxyz[3][3] = {{0}};
    for (int i = 0; i < NL; i++) {
        double t = wl_t[i], x = (c[0] * t + c[1]) * t + c[2];
        double q = 1.0 / sqrt(1.0 + x * x);
        double s = 0.5 + 0.5 * x * q, ds = 0.5 * q * q * q; /* ds/dx */
        double g[3] = {ds * t * t, ds * t, ds};
        for (int k = 0; k < 3; k++) {
            double w = wl_w[i][k];
            xyz[k] += w * s;
            dxyz[k][0] += w * g[0];
            dxyz[k][1] += w * g[1];
            dxyz[k][2] += w * g[2];
        }
    }
    double lab[3], jl[3][3];
    xyz_to_lab(xyz, lab, jl);
    double n2 = 0.0;
    for (int k = 0; k < 3; k++) {
        r[k] = lab[k] - target[k];
        n2 += r[k] * r[k];
        if (jac)
            for (int p = 0; p < 3; p++)
                jac[k][p] = jl[k][0] * dxyz[0][p] + jl[k][1] * dxyz[1][p] + jl[k][2] * dxyz[2][p];
    }
    return sqrt(n2);
}

/* Solves a x = b (3x3, partial pivoting); 0 on success. */
static int solve3(double a[3][3], double b[3], double x[3])
{
    int p[3] = {0, 1, 2};
    for (int col = 0; col < 3; col++) {
        int best = col;
        for (int r = col + 1; r < 3; r++)
            if (fabs(a[p[r]][col]) > fabs(a[p[best]][col])) best = r;
        int tmp = p[col]; p[col] = p[best]; p[best] = tmp;
        double piv = a[p[col]][col];
        if (fabs(piv) < 1e-300) return 1;
        for (int r = col + 1; r < 3; r++) {
            double f = a[p[r]][col] / piv;
            for (int k = col; k < 3; k++) a[p[r]][k] -= f * a[p[col]][k];
            b[p[r]] -= f * b[p[col]];
        }
    }
    for (int r = 2; r >= 0; r--) {
        double s = b[p[r]];
        for (int k = r + 1; k < 3; k++) s -= a[p[r]][k] * x[k];
        x[r] = s / a[p[r]][r];
    }
    return !(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]));
}

/* Gauss-Newton with step halving; c holds the start and the result. */
static double optimise(const double rgb[3], double c[3], int *iters)
{
    double xyz[3], target[3], r[3], jac[3][3];
    for (int k = 0; k < 3; k++)
        xyz[k] = rgb_to_xyz[k][0] * rgb[0] + rgb_to_xyz[k][1] * rgb[1] + rgb_to_xyz[k][2] * rgb[2];
    xyz_to_lab(xyz, target, NULL);
    double err = residual(c, target, r, jac);
    int it;
    for (it = 0; it < 50 && err > 1e-6; it++) {
        double rhs[3] = {-r[0], -r[1], -r[2]}, step[3];
        if (solve3(jac, rhs, step)) break;
        double f = 1.0, cn[3], rn[3], jn[3][3], en = err;
        int ok = 0;
        for (int h = 0; h < 30; h++, f *= 0.5) {
            for (int k = 0; k < 3; k++) cn[k] = c[k] + f * step[k];
            en = residual(cn, target, rn, jn);
            if (en < err) { ok = 1; break; }
        }
        if (!ok) break;
        memcpy(c, cn, sizeof cn);
        memcpy(r, rn, sizeof rn);
        memcpy(jac, jn, sizeof jn);
        err = en;
    }
    *iters = it;
    return err;
}

static void store(int m, int z, int y, int x, const double c[3])
{
    /* t = (l - 360) / 470: x = A l^2 + B l + C with */
    double s = 1.0 / (GJ_CIE_LAST_NM - GJ_CIE_FIRST_NM), o = GJ_CIE_FIRST_NM;
    double A = c[0] * s * s, B = c[1] * s - 2.0 * c[0] * o * s * s,
           C = c[0] * o * o * s * s - c[1] * o * s + c[2];
    float *p = table + 3 * ((((size_t)m * res + z) * res + y) * res + x);
    p[0] = (float)A;
    p[1] = (float)B;
    p[2] = (float)C;
}

typedef struct job { int first, step; } job;

static void *worker(void *arg)
{
    job *jb = arg;
    double worst = 0.0;
    long long iters = 0;
    /* One column (m, y, x) at a time; columns are dealt round robin. */
    for (int col = jb->first; col < 3 * res * res; col += jb->step) {
        int m = col / (res * res), y = (col / res) % res, x = col % res;
        int start = res / 5;
        double c[3] = {0, 0, 0}, c_start[3];
        for (int pass = 0; pass < 2; pass++) {
            int k0 = pass == 0 ? start : start - 1, dk = pass == 0 ? 1 : -1;
            if (pass == 1) memcpy(c, c_start, sizeof c);
            for (int k = k0; k >= 0 && k < res; k += dk) {
                double z = scale[k], rgb[3];
                rgb[m] = z;
                rgb[(m + 1) % 3] = x / (double)(res - 1) * z;
                rgb[(m + 2) % 3] = y / (double)(res - 1) * z;
                int it;
                double e = optimise(rgb, c, &it);
                iters += it;
                /* Black and near-black cannot be reached (s > 0); do not count them. */
                if (z > 0.01 && e > worst) worst = e;
                store(m, k, y, x, c);
                if (k == start) memcpy(c_start, c, sizeof c);
            }
        }
    }
    pthread_mutex_lock(&stats_lock);
    if (worst > worst_residual) worst_residual = worst;
    total_iters += iters;
    pthread_mutex_unlock(&stats_lock);
    return NULL;
}

static double smoothstep(double x) { return x * x * (3.0 - 2.0 * x); }

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s OUT.bin [res=64] [threads=2]\n", argv[0]);
        return 2;
    }
    res = argc > 2 ? atoi(argv[2]) : 64;
    int nthreads = argc > 3 ? atoi(argv[3]) : 2;
    if (res < 4 || res > 256 || nthreads < 1 || nthreads > 64) {
        fprintf(stderr, "%s: bad resolution %d or thread count %d\n", argv[0], res, nthreads);
        return 2;
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    init_weights();
    scale = malloc(res * sizeof *scale);
    table = malloc((size_t)9 * res * res * res * sizeof *table);
    if (!scale || !table) {
        fprintf(stderr, "%s: out of memory\n", argv[0]);
        return 1;
    }
    for (int k = 0; k < res; k++) scale[k] = (float)smoothstep(smoothstep(k / (double)(res - 1)));

    pthread_t th[64];
    job jobs[64];
    for (int i = 0; i < nthreads; i++) {
        jobs[i].first = i;
        jobs[i].step = nthreads;
        if (pthread_create(&th[i], NULL, worker, &jobs[i])) {
            fprintf(stderr, "%s: cannot start thread\n", argv[0]);
            return 1;
        }
    }
    for (int i = 0; i < nthreads; i++) pthread_join(th[i], NULL);

    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", argv[1]);
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        perror(tmp);
        return 1;
    }
    uint32_t hdr[2] = {1, (uint32_t)res};
    size_t n = (size_t)9 * res * res * res;
    int bad = fwrite("GJR2SPEC", 1, 8, f) != 8 || fwrite(hdr, sizeof hdr[0], 2, f) != 2 ||
              fwrite(scale, sizeof *scale, res, f) != (size_t)res ||
              fwrite(table, sizeof *table, n, f) != n;
    if (fclose(f) != 0 || bad || rename(tmp, argv[1]) != 0) {
        fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[1]);
        remove(tmp);
        return 1;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    printf("rgb2spec_opt: %s, res %d, %lld Gauss-Newton iterations, worst residual %.3g (Lab, "
           "brightness > 0.01), %.1f s\n", argv[1], res, total_iters, worst_residual,
           (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec));
    free(scale);
    free(table);
    return 0;
}
