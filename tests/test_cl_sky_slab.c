/* The transported sky: a plane-parallel slab of Rayleigh-scattering medium (GJPT_materials_medium,
 * index 1, constant sigma_s, the dipole Jones matrix J = sqrt(3/(8 pi)) (I - w w^T) of
 * kernels/media/scatter.h) under a directional sun at 45 degrees elevation, seen from below the
 * slab at 45 degrees elevation in the opposite azimuth: 90 degrees from the sun, where the
 * analytic single-scattering sky (docs/sky.md, "For a transport comparison") is fully polarized
 * (d_max = 1 for the medium's Rayleigh phase matrix, which has no depolarization factor) with
 * the E-vector perpendicular to the scattering plane, at any optical depth.
 *
 * Orders of scattering are separated by max_depth: the camera ray's crossing of the slab's
 * lower face is vertex 1, each scattering one vertex, the shadow ray's crossing of the upper
 * face one more, the light the next: max_depth 4 keeps single scattering, 5 up to second
 * order, 64 (with Russian roulette) all orders. At vertical optical depth tau (mu = mu0 =
 * cos 45):
 *  - single scattering: DoLP 1 and AoLP 0 (E along z, the normal of the scattering plane, which
 *    is the camera's right) per sample; the radiance E p(90) (tau/mu) exp(-tau/mu), p(90) =
 *    3/(16 pi) (Chandrasekhar's slab solution at mu = mu0; docs/sky.md's gj_sky_path_factor);
 *  - second order: its Stokes vector against a quadrature of the same slab written here in
 *    double (the coherency (3/(8 pi))^2 P(v) P(w) P(s)/2 P(w) P(v) of two dipole events, the
 *    intermediate segment's extinction integrated in closed form along it);
 *  - all orders: the DoLP below 1 by the multiple-scattering share, within the statistical error
 *    of the second-order prediction plus the third order's allowance, and decreasing with tau.
 * Every path at 550 nm (fixed_lambda); per-sample values divided by the sun's spectrum there.
 * Standard errors from the spread of the 16 x 16 pixels (each an independent estimate of the
 * same value: the field is 0.2 degrees wide). */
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
#include "common/cl_fixture.h"
#include "common/render_stats.h"
#include "common/test_util.h"
#include "film/film.h"
#include "kernels/optics/medium_desc.h"
#include "render/render.h"
#include "scene/optics.h"
#include "scene/scene.h"
#include "spectral/spectrum.h"

#define SLAB_H 1.0      /* thickness (m) */
#define SLAB_HALF 1000.0 /* half width: e^-(tau 1000) of the horizontal light leaves by the sides */
#define MU 0.70710678118654752   /* cos 45: the view's and the sun's zenith cosines */
#define P90 (3.0 / (16.0 * M_PI))

/* ---- the scene (as tests/test_cl_scattering.c) ---------------------------------------- */

/* The slab y in [0, H], |x|, |z| < SLAB_HALF, of vertical optical depth tau; the sun (1 lux)
 * 45 degrees up toward -x (its light travels along (cos 45, -sin 45, 0)). */
static void slab_scene(gj_test_builder *b, double tau)
{
    memset(b, 0, sizeof(*b));
    snprintf(b->s.path, sizeof(b->s.path), "<rayleigh slab tau %g>", tau);
    gj_material m = gj_test_lambert(0.0f);
    m.optics.flags = GJ_OPTICS_MEDIUM;
    m.optics.medium_type = GJ_MEDIUM_TYPE_ISOTROPIC;
    gj_medium_desc *d = &m.optics.medium;
    memset(d, 0, sizeof(*d));
    d->kind = GJ_MEDIUM_PRINCIPAL;
    for (int k = 0; k < 3; k++) {
        d->axes[4 * k] = 1.0f;
        d->model[k] = GJ_IOR_CONSTANT;
        d->coef[k][0] = 1.0f;
    }
    d->rot_lambda = 589.3f;
    d->phase = GJ_PHASE_RAYLEIGH;
    d->scat[0] = (float)(tau / SLAB_H);
    d->scat[1] = 550.0f;
    b->s.materials = calloc(1, sizeof(gj_material));
    b->s.materials[0] = m;
    b->s.num_materials = 1;
    double lo[3] = { -SLAB_HALF, 0.0, -SLAB_HALF }, hi[3] = { SLAB_HALF, SLAB_H, SLAB_HALF };
    gj_tb_box(b, lo, hi, 0);
    b->s.lights = calloc(1, sizeof(gj_light));
    b->s.num_lights = 1;
    gj_light *l = &b->s.lights[0];
    l->type = GJ_LIGHT_DIRECTIONAL;
    l->color[0] = l->color[1] = l->color[2] = 1.0f;
    l->intensity = 1.0f;
    l->direction[0] = (float)MU;
    l->direction[1] = (float)-MU;
    l->direction[2] = 0.0f;
    gj_scene_compute_bounds(&b->s);
    gj_scene_update_emissive(&b->s);
}

/* Camera 1 cm under the slab looking along f = (cos 45, sin 45, 0): right +z (the normal of
 * the scattering plane), up (-sin 45, cos 45, 0), back -f. */
static gj_camera slab_camera(void)
{
    gj_camera c;
    memset(&c, 0, sizeof(c));
    const float r[3] = { 0, 0, 1 }, u[3] = { (float)-MU, (float)MU, 0 }, bk[3] = { (float)-MU, (float)-MU, 0 };
    for (int k = 0; k < 3; k++) {
        c.to_world[k] = r[k];
        c.to_world[4 + k] = u[k];
        c.to_world[8 + k] = bk[k];
    }
    c.to_world[13] = -0.01f;
    c.to_world[15] = 1.0f;
    c.yfov = (float)(0.2 * M_PI / 180.0);
    c.aspect = 1.0f;
    return c;
}

/* ---- rendering: per-pixel means of S0..S2 --------------------------------------------- */

#define W 16
typedef struct pix {
    double s[3][W * W];
    uint32_t n[W * W];
    float le_f, le_c[3];
    int bad;
} pix;

static void on_samples(const gj_spectral_sample *smp, size_t n, void *user)
{
    pix *px = user;
    for (size_t i = 0; i < n; i++) {
        uint32_t p = smp[i].pixel;
        if (p >= W * W || !isfinite(smp[i].stokes[0])) { px->bad++; continue; }
        double le = gj_emission_eval(px->le_f, px->le_c, smp[i].lambda);
        for (int j = 0; j < 3; j++) px->s[j][p] += smp[i].stokes[j] / le;
        px->n[p]++;
    }
}

static void render_slab(double tau, int max_depth, int spp, pix *px)
{
    gj_test_builder b;
    slab_scene(&b, tau);
    gj_camera cam = slab_camera();
    memset(px, 0, sizeof(*px));
    float white[3] = { 1.0f, 1.0f, 1.0f };
    assert_int_equal(gj_emission_params(white, &px->le_f, px->le_c), 0);
    gj_render_options o = gj_test_render_options(W, W, spp, max_depth, &cam);
    o.fixed_lambda = 550.0f;
    o.on_samples = on_samples;
    o.user = px;
    char err[1024] = "";
    gj_film *film = gj_film_create(W, W, err, sizeof(err));
    assert_non_null(film);
    gj_render_stats rs;
    int rc = gj_render(&g_cl, &b.s, &o, film, &rs, NULL, err, sizeof(err));
    if (rc) fprintf(stderr, "render %s failed: %s\n", b.s.path, err);
    assert_int_equal(rc, 0);
    assert_int_equal(px->bad, 0);
    for (int p = 0; p < W * W; p++) {
        assert_true(px->n[p] > 0);
        for (int j = 0; j < 3; j++) px->s[j][p] /= px->n[p];
    }
    gj_film_destroy(film);
    gj_scene_free(&b.s);
}

/* Mean over the pixels of a - b (b may be NULL) for Stokes component j, and its standard error. */
static double pix_mean(const pix *a, const pix *b, int j, double *se)
{
    double s = 0.0, q = 0.0;
    for (int p = 0; p < W * W; p++) {
        double v = a->s[j][p] - (b ? b->s[j][p] : 0.0);
        s += v;
        q += v * v;
    }
    double m = s / (W * W);
    *se = sqrt(fmax(q / (W * W) - m * m, 0.0) / (W * W - 1));
    return m;
}

/* DoLP = sqrt(S1^2 + S2^2)/S0 of the image means (S3 = 0: no retarder in the scene) and its
 * standard error from the pixels' spread (the ratio's first-order propagation, per pixel). */
static double pix_dolp(const pix *a, double *se, double *aolp_deg)
{
    double e0, e1, e2;
    double s0 = pix_mean(a, NULL, 0, &e0), s1 = pix_mean(a, NULL, 1, &e1), s2 = pix_mean(a, NULL, 2, &e2);
    double lin = sqrt(s1 * s1 + s2 * s2), d = lin / s0;
    double q = 0.0;
    for (int p = 0; p < W * W; p++) {
        double dv = (s1 * (a->s[1][p] - s1) + s2 * (a->s[2][p] - s2)) / (lin * s0) - d * (a->s[0][p] - s0) / s0;
        q += dv * dv;
    }
    *se = sqrt(q / (W * W) / (W * W - 1));
    *aolp_deg = 0.5 * atan2(s2, s1) * 180.0 / M_PI;
    return d;
}

/* ---- the analytic orders ---------------------------------------------------------------- */

/* Single scattering at mu = mu0 (Chandrasekhar's slab; docs/sky.md): E p(90) tau/mu e^-tau/mu. */
static double single_radiance(double tau) { return P90 * tau / MU * exp(-tau / MU); }

/* c = P(a) x (a unit), 3 x 3 row-major */
static void projector(const double a[3], double P[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) P[3 * i + j] = (i == j) - a[i] * a[j];
}

static void mul3(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0.0;
            for (int k = 0; k < 3; k++) s += A[3 * i + k] * B[3 * k + j];
            C[3 * i + j] = s;
        }
}

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n). */
static void gauss_legendre(int n, double *x, double *w)
{
    for (int i = 0; i < n; i++) {
        double z = cos(M_PI * (i + 0.75) / (n + 0.5)), pp = 0.0;
        for (int it = 0; it < 100; it++) {
            double p1 = 1.0, p2 = 0.0;
            for (int k = 1; k <= n; k++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * k - 1.0) * z * p2 - (k - 1.0) * p3) / k;
            }
            pp = n * (z * p1 - p2) / (z * z - 1.0);
            double dz = p1 / pp;
            z -= dz;
            if (fabs(dz) < 1e-15) break;
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * pp * pp);
    }
}

/* Second-order scattering toward the camera: (S0, S1, S2) in the camera frame (right +z).
 * I2 = int_0^H dy/mu  sigma e^(-sigma y/mu) e^(-sigma (H - y)/mu0)  int dw  S[(3/(8 pi))^2
 *      P(v) P(w) P(s) P(w) P(v) / 2]  g(y, w),
 * v the light's direction toward the camera, s the sun's, w the intermediate segment's
 * (light travels along w from the first event at y - t w_y to the second at y), and
 * g = int_0^tmax sigma e^(-sigma t k) dt = (1 - e^(-sigma k tmax))/k, k = 1 + w_y/mu0: the
 * first event's sun path is longer by t w_y/mu0. tmax: to the slab's lower face (w_y > 0),
 * upper face (w_y < 0); the slab is taken infinite sideways. Quadrature: Gauss-Legendre in y
 * (16), in w_y on panels graded geometrically toward 0 (the kink of g at w_y ~ tau), and in
 * the azimuth (48 over 2 pi). */
static void second_order(double tau, double S[3])
{
    const double sigma = tau / SLAB_H;
    const double v[3] = { -MU, -MU, 0.0 }, s[3] = { MU, -MU, 0.0 };
    double Pv[9], Ps[9];
    projector(v, Pv);
    projector(s, Ps);
    const double r[3] = { 0, 0, 1 }, u[3] = { -MU, MU, 0 };
    enum { NY = 16, NM = 12, NP = 48, NPAN = 24 };
    double xy[NY], wy[NY], xm[NM], wm[NM], xp[NP], wp[NP];
    gauss_legendre(NY, xy, wy);
    gauss_legendre(NM, xm, wm);
    gauss_legendre(NP, xp, wp);
    double edges[NPAN + 1];   /* |w_y| panels: 0, then 1e-6 * (1e6)^(i/NPAN) */
    edges[0] = 0.0;
    for (int i = 1; i <= NPAN; i++) edges[i] = 1e-6 * pow(1e6, (double)i / NPAN);
    for (int j = 0; j < 3; j++) S[j] = 0.0;
    for (int sg = -1; sg <= 1; sg += 2)
        for (int pan = 0; pan < NPAN; pan++)
            for (int im = 0; im < NM; im++) {
                double a = edges[pan], bnd = edges[pan + 1];
                double wyabs = 0.5 * (a + bnd) + 0.5 * (bnd - a) * xm[im], dwy = 0.5 * (bnd - a) * wm[im];
                double w_y = sg * wyabs, rho = sqrt(fmax(0.0, 1.0 - w_y * w_y));
                for (int ip = 0; ip < NP; ip++) {
                    double phi = M_PI * (1.0 + xp[ip]), dphi = M_PI * wp[ip];
                    double w[3] = { rho * cos(phi), w_y, rho * sin(phi) };
                    double Pw[9], A[9], B[9], C[9];
                    projector(w, Pw);
                    mul3(Pw, Ps, A);
                    mul3(A, Pw, B);   /* P(w) P(s) P(w) */
                    mul3(Pv, B, A);
                    mul3(A, Pv, C);   /* P(v) ... P(v) */
                    double k = 1.0 + w_y / MU;
                    double cr = 0, cu = 0, cru = 0;
                    for (int i = 0; i < 3; i++)
                        for (int jj = 0; jj < 3; jj++) {
                            cr += r[i] * C[3 * i + jj] * r[jj];
                            cu += u[i] * C[3 * i + jj] * u[jj];
                            cru += r[i] * C[3 * i + jj] * u[jj];
                        }
                    double amp = (3.0 / (8.0 * M_PI)) * (3.0 / (8.0 * M_PI)) * 0.5 * dwy * dphi;
                    for (int iy = 0; iy < NY; iy++) {
                        double y = 0.5 * SLAB_H * (1.0 + xy[iy]), dy = 0.5 * SLAB_H * wy[iy];
                        double tmax = w_y > 0.0 ? y / w_y : (SLAB_H - y) / -w_y;
                        double x = sigma * k * tmax;
                        double g = fabs(x) < 1e-8 ? sigma * tmax : -expm1(-x) / k;
                        double f = amp * g * dy / MU * sigma * exp(-sigma * y / MU - sigma * (SLAB_H - y) / MU);
                        S[0] += f * (cr + cu);
                        S[1] += f * (cr - cu);
                        S[2] += f * 2.0 * cru;
                    }
                }
            }
}

/* ---- the tests ---------------------------------------------------------------------------- */

static const double k_taus[] = { 0.02, 0.1, 0.4 };
#define N_TAU 3
static double g_dolp_all[N_TAU], g_dolp_se[N_TAU];

static void slab_at(int it)
{
    double tau = k_taus[it];
    const int spp = it == 0 ? 1024 : 256;   /* the thin slab scatters 2.8% of the paths */
    static pix p1, p2, pa;
    render_slab(tau, 4, spp, &p1);
    render_slab(tau, 5, spp, &p2);
    render_slab(tau, 64, spp, &pa);
    double se0, se1, se2, sed, aolp;
    /* single scattering */
    double I1 = pix_mean(&p1, NULL, 0, &se0), want1 = single_radiance(tau);
    double d1 = pix_dolp(&p1, &sed, &aolp);
    printf("  tau %.2f single: S0 %.6f +- %.6f (analytic %.6f, %+.1f se), DoLP %.6f, AoLP %+.4f deg\n", tau, I1, se0,
           want1, (I1 - want1) / se0, d1, aolp);
    assert_true(fabs(I1 - want1) < 4.0 * se0);
    assert_true(fabs(d1 - 1.0) < 1e-3);   /* per sample exact: float32 and the 0.2-degree field */
    assert_true(fabs(aolp) < 0.1);
    /* second order = (max_depth 5) - (max_depth 4): the same paths up to the second event */
    double Q[3];
    second_order(tau, Q);
    double I2 = pix_mean(&p2, &p1, 0, &se0), Q2 = pix_mean(&p2, &p1, 1, &se1), U2 = pix_mean(&p2, &p1, 2, &se2);
    printf("  tau %.2f second order: S0 %.6f +- %.6f (quadrature %.6f, %+.1f se; %.4f of single), S1 %.6f +- %.6f "
           "(%.6f), S2 %.1e +- %.1e (%.1e)\n",
           tau, I2, se0, Q[0], (I2 - Q[0]) / se0, Q[0] / want1, Q2, se1, Q[1], U2, se2, Q[2]);
    assert_true(fabs(I2 - Q[0]) < 4.0 * se0);
    assert_true(fabs(Q2 - Q[1]) < 4.0 * se1);
    assert_true(fabs(U2 - Q[2]) < 4.0 * se2 + 1e-9);
    /* all orders: the DoLP against single + second order. The third and higher orders add an
     * intensity R = S0(all) - S0(max_depth 5) (measured, >= 0) and change the polarized
     * intensity by at most R: DoLP within [(S1_12 - R), (S1_12 + R)] / (S0_12 + R), S_12 the
     * analytic first two orders, widened by 4 standard errors. By the mirror symmetry of the
     * scene about the scattering plane S2 = 0: the AoLP within 4 of its standard errors
     * (se(S2)/(2 S1)) of 0. */
    double Ia = pix_mean(&pa, NULL, 0, &se0);
    double Ua = pix_mean(&pa, NULL, 2, &se2), Qa = pix_mean(&pa, NULL, 1, &se1);
    double da = pix_dolp(&pa, &sed, &aolp);
    double I12 = want1 + Q[0], S12 = want1 + Q[1];
    double d12 = sqrt(S12 * S12 + Q[2] * Q[2]) / I12;
    double R = fmax(Ia - pix_mean(&p2, NULL, 0, &se1), 0.0);
    double lo = (S12 - R) / (I12 + R), hi = (S12 + R) / (I12 + R);
    double aolp_se = 0.5 * se2 / Qa * 180.0 / M_PI;
    printf("  tau %.2f all orders: S0 %.6f +- %.6f (%.4f of single; third and higher orders %.4f of all), DoLP %.5f +- "
           "%.5f (1 - DoLP = %.2f tau; single + second order %.5f, with the higher orders within [%.5f, %.5f]), AoLP "
           "%+.3f +- %.3f deg (S2 %.1e)\n",
           tau, Ia, se0, Ia / want1, R / Ia, da, sed, (1.0 - da) / tau, d12, lo, hi, aolp, aolp_se, Ua);
    assert_true(da > lo - 4.0 * sed && da < hi + 4.0 * sed);
    assert_true(fabs(aolp) < 4.0 * aolp_se);
    g_dolp_all[it] = da;
    g_dolp_se[it] = sed;
}

static void test_slab_thin(void **state) { (void)state; slab_at(0); }
static void test_slab_mid(void **state) { (void)state; slab_at(1); }
static void test_slab_thick(void **state) { (void)state; slab_at(2); }

/* The DoLP falls monotonically with the optical depth (beyond the noise: 3 se apart). */
static void test_slab_monotonic(void **state)
{
    (void)state;
    for (int i = 0; i + 1 < N_TAU; i++) {
        double se = sqrt(g_dolp_se[i] * g_dolp_se[i] + g_dolp_se[i + 1] * g_dolp_se[i + 1]);
        printf("  DoLP tau %.2f %.5f > tau %.2f %.5f (%.1f se)\n", k_taus[i], g_dolp_all[i], k_taus[i + 1],
               g_dolp_all[i + 1], (g_dolp_all[i] - g_dolp_all[i + 1]) / se);
        assert_true(g_dolp_all[i] - g_dolp_all[i + 1] > 3.0 * se);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slab_thin),
        cmocka_unit_test(test_slab_mid),
        cmocka_unit_test(test_slab_thick),
        cmocka_unit_test(test_slab_monotonic),
    };
    return cmocka_run_group_tests_name("cl_sky_slab", tests, gj_test_cl_setup, gj_test_cl_teardown);
}
