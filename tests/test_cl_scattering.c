/* Scattering media (GJPT_materials_medium "scattering"; kernels/media/scatter.h,
 * kernels/shade/scatter_vertex.h) and next-event estimation inside and through media
 * (kernels/shade/next_event.h, kernels/stages/shadow.cl):
 *
 *  - kernel level: the free-flight distances have mean 1/sigma_s and P(t > d) =
 *    exp(-sigma_s d); sigma_s(lambda) follows its power law; each phase function's sampled
 *    cosines have the phase function's distribution (binned) and the returned pdf is the
 *    phase function; the dipole Jones matrix's ||J P(wi)||^2/2 is the Rayleigh phase function;
 *  - single Rayleigh scattering of an unpolarized directional beam seen at theta: linearly
 *    polarized perpendicular to the scattering plane, DoLP sin^2/(1 + cos^2) within 0.01;
 *  - white furnace: a non-absorbing scattering box (index 1, optical depth 3) in a uniform
 *    white environment renders 1: every sample's S0 within 1e-4 (weight-1 flights; Rayleigh's
 *    dipole sampling keeps the norm), S1..S3 per pixel within 5 standard errors of 0;
 *  - an emitting furnace: the same box inside an enclosure of emitting walls renders 1 (the
 *    mean within 4 standard errors): next-event estimation at the scattering points and the
 *    phase samples' light hits, MIS-weighted;
 *  - Beer-Lambert: unscattered light through a slab (scattering + absorption) is
 *    exp(-(sigma_a + sigma_s) d) of the bare emitter, by the paths' free flights (camera view
 *    of an emitter) and by the shadow rays' transmittance (a floor under the slab lit by a
 *    directional light: the test that fails before, when the slab's index-matched boundary
 *    blocked every shadow ray);
 *  - the loader: the "scattering" member's forms and its errors (each naming the file);
 *  - the scalar build passes the furnaces and the Beer-Lambert checks;
 *  - a lamp inside an index-1.0 box (sigma = 0) lights a floor outside it as without the box,
 *    and with the variance of the bare scene (NEE through the boundary), far below the
 *    BSDF-only variance of a box of index 1.0001 (a refracting boundary, which blocks NEE).
 * Per-sample values are divided by the white emission spectrum at the sample's wavelength. */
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
#include "common/gltf_writer.h"
#include "common/kernel_rows.h"
#include "film/film.h"
#include "kernels/optics/medium_desc.h"
#include "render/render.h"
#include "scene/scene.h"
#include "scene/optics.h"
#include "spectral/spectrum.h"
#include "common/test_util.h"

static int g_rr_depth = 5;   /* Russian roulette from this depth (furnaces: none) */
/* > 0: every path of render() at this wavelength (gj_render_options.fixed_lambda) */
static float g_fixed_lambda = 0.0f;
static int g_no_pol = 0;   /* the scalar build (GJ_NO_POLARIZATION) for the tests that take it */

/* ---- rendering with per-pixel statistics (tests/common/render_stats.h) ------ */

/* Renders scene s with this file's settings (g_rr_depth, g_fixed_lambda); env_white: a uniform
 * white environment. Returns the film (the caller frees it and the stats). */
static gj_film *render(const gj_scene *s, const gj_camera *cam, int w, int h, int spp, int env_white,
                       int max_depth, int no_pol, gj_test_stats *st)
{
    gj_test_stats_options opt = { g_rr_depth, no_pol, g_fixed_lambda, NULL, 0 };
    return gj_test_render_stats(s, cam, w, h, spp, env_white, max_depth, &opt, st);
}

static gj_material m_base(void) { return gj_test_lambert(0.0f); }

static gj_material m_emitter(void)
{
    gj_material m = m_base();
    m.emissive[0] = m.emissive[1] = m.emissive[2] = 1.0f;
    return m;
}

/* An isotropic medium of index n, absorption index kappa, scattering sigma_s (1/m,
 * constant) with phase model `phase` (HG: g). */
static gj_material m_scatter(double n, double kappa, double sigma_s, int phase, double g)
{
    gj_material m = m_base();
    m.optics.flags = GJ_OPTICS_MEDIUM;
    m.optics.medium_type = GJ_MEDIUM_TYPE_ISOTROPIC;
    gj_medium_desc *d = &m.optics.medium;
    memset(d, 0, sizeof(*d));
    d->kind = GJ_MEDIUM_PRINCIPAL;
    for (int k = 0; k < 3; k++) {
        d->axes[4 * k] = 1.0f;
        d->model[k] = GJ_IOR_CONSTANT;
        d->coef[k][0] = (float)n;
        d->kappa[k] = (float)kappa;
    }
    d->rot_lambda = 589.3f;
    d->phase = phase;
    d->scat[0] = (float)sigma_s;
    d->scat[1] = 550.0f;
    d->scat[3] = (float)g;
    return m;
}

static void add_directional(gj_test_builder *b, double dx, double dy, double dz, double lux)
{
    gj_scene *s = &b->s;
    s->lights = realloc(s->lights, (s->num_lights + 1) * sizeof(gj_light));
    gj_light *l = &s->lights[s->num_lights++];
    memset(l, 0, sizeof(*l));
    l->type = GJ_LIGHT_DIRECTIONAL;
    l->color[0] = l->color[1] = l->color[2] = 1.0f;
    l->intensity = (float)lux;
    double n = sqrt(dx * dx + dy * dy + dz * dz);
    l->direction[0] = (float)(dx / n);
    l->direction[1] = (float)(dy / n);
    l->direction[2] = (float)(dz / n);
}

/* A camera at `at` + dist * c looking along -c (c unit, in the xz plane), +y up. */
static gj_camera cam_xz(const double c[3], double dist, double yfov)
{
    gj_camera cam = gj_test_cam_at(dist * c[0], dist * c[1], dist * c[2], yfov, 1.0);
    /* columns: right = y x c = (c_z, 0, -c_x), up = y, back = c */
    cam.to_world[0] = (float)c[2]; cam.to_world[1] = 0.0f; cam.to_world[2] = (float)-c[0];
    cam.to_world[4] = 0.0f; cam.to_world[5] = 1.0f; cam.to_world[6] = 0.0f;
    cam.to_world[8] = (float)c[0]; cam.to_world[9] = (float)c[1]; cam.to_world[10] = (float)c[2];
    return cam;
}

/* Image means of S0..S3 (per-sample values / Le) and the standard error of S0's mean. */
static void image_means(const gj_test_stats *st, double m[4], double *se0, double *var_mean)
{
    int np = st->w * st->h;
    double var = 0.0, vm = 0.0;
    for (int j = 0; j < 4; j++) m[j] = 0.0;
    for (int p = 0; p < np; p++) {
        double n = st->n[p];
        for (int j = 0; j < 4; j++) m[j] += st->s[j][p] / n / np;
        double mp = st->s[0][p] / n, v = fmax(st->sq[0][p] / n - mp * mp, 0.0);
        var += v / n / ((double)np * np);
        vm += v / np;
    }
    *se0 = sqrt(var);
    if (var_mean) *var_mean = vm;
}

/* ---- kernel level --------------------------------------------------------- */

static gj_rows g_rows;

static double *run_rows(const char *kernel, const gj_medium_desc *m, const double *in, int n, int nin, int nout)
{
    cl_mem buf = NULL;
    if (m) {
        cl_int st;
        buf = clCreateBuffer(g_rows.cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(gj_medium_desc),
                             (void *)m, &st);
        assert_int_equal(st, CL_SUCCESS);
    }
    double *o = gj_rows_run(&g_rows, 0, kernel, buf, in, n, nin, nout);
    if (buf) clReleaseMemObject(buf);
    assert_non_null(o);
    return o;
}

/* Free flights: stratified u, so the estimates are nearly exact (the error of N = 2^16
 * strata is ~1e-5 relative, float logs ~1e-6): mean 1/sigma_s within 1e-3 relative, the
 * fraction beyond d within 1e-3 of exp(-sigma_s d); the power law sigma_s (550/lambda)^4. */
static void test_flight_distance(void **state)
{
    (void)state;
    enum { N = 1 << 16 };
    gj_material mm = m_scatter(1.0, 0.0, 2.5, GJ_PHASE_RAYLEIGH, 0.0);
    gj_medium_desc m = mm.optics.medium;
    m.scat[2] = 4.0f;
    double *in = malloc(2 * N * sizeof(double));
    for (int i = 0; i < N; i++) {
        in[2 * i] = (i + 0.5) / N;
        in[2 * i + 1] = 550.0;
    }
    in[1] = 440.0;
    double *o = run_rows("eval_flight", &m, in, N, 2, 2);
    double sum = 0.0, d = 0.3;
    long beyond = 0;
    for (int i = 1; i < N; i++) {
        sum += o[2 * i];
        beyond += o[2 * i] > d;
    }
    double mean = sum / (N - 1), frac = (double)beyond / (N - 1);
    double s440 = 2.5 * pow(550.0 / 440.0, 4.0);
    printf("  free flight sigma_s 2.5/m: mean %.5f m (1/sigma %.5f), P(t > %.1f) %.5f (exp %.5f); sigma_s(440) %.5f "
           "(expected %.5f)\n", mean, 1 / 2.5, d, frac, exp(-2.5 * d), o[1], s440);
    assert_true(fabs(mean * 2.5 - 1.0) < 1e-3);
    assert_true(fabs(frac - exp(-2.5 * d)) < 1e-3);
    assert_true(fabs(o[1] / s440 - 1.0) < 1e-5);
    free(o);
    free(in);
}

/* Sampled phase cosines binned in 40 bins of mu against the phase function's integral over
 * each bin (2 pi int p dmu), N = 2^18 stratified-by-row samples: each bin within 5 of its
 * binomial standard errors; the returned pdf equals the phase function at the sample. */
static void check_phase(const char *name, int phase, double g)
{
    enum { N = 1 << 18, NB = 40 };
    gj_material mm = m_scatter(1.0, 0.0, 1.0, phase, g);
    double *in = malloc(2 * N * sizeof(double));
    uint32_t h = 12345u;
    for (int i = 0; i < N; i++) {
        in[2 * i] = (i + 0.5) / N;
        h = h * 1664525u + 1013904223u;
        in[2 * i + 1] = (h >> 8) / 16777216.0;
    }
    double *o = run_rows("eval_phase", &mm.optics.medium, in, N, 2, 4);
    double cnt[NB] = { 0 }, worst_z = 0.0, worst_pdf = 0.0, worst_len = 0.0;
    for (int i = 0; i < N; i++) {
        double mu = o[4 * i];
        int b = (int)floor((mu + 1.0) * 0.5 * NB);
        if (b < 0) b = 0;
        if (b >= NB) b = NB - 1;
        cnt[b]++;
        worst_pdf = fmax(worst_pdf, fabs(o[4 * i + 1] / o[4 * i + 2] - 1.0));
        worst_len = fmax(worst_len, fabs(o[4 * i + 3] - 1.0));
    }
    for (int b = 0; b < NB; b++) {
        double a = -1.0 + 2.0 * b / NB, c = a + 2.0 / NB, p;
        if (phase == GJ_PHASE_RAYLEIGH) {
            p = 3.0 / 8.0 * ((c - a) + (c * c * c - a * a * a) / 3.0);
        } else if (phase == GJ_PHASE_HG) {
            /* 2 pi int p_HG dmu = (1 - g^2)/(2g) [ (1 + g^2 - 2 g mu)^(-1/2) ] from a to c */
            p = (1 - g * g) / (2 * g) * (1 / sqrt(1 + g * g - 2 * g * c) - 1 / sqrt(1 + g * g - 2 * g * a));
        } else {
            p = (c - a) / 2.0;
        }
        double e = N * p, z = fabs(cnt[b] - e) / sqrt(e * (1 - p));
        if (z > worst_z) worst_z = z;
    }
    printf("  phase %-18s: worst bin %.2f standard errors, |pdf/phase - 1| %.1e, ||wi| - 1| %.1e\n", name, worst_z,
           worst_pdf, worst_len);
    assert_true(worst_z < 5.0);
    assert_true(worst_pdf < 1e-5);
    assert_true(worst_len < 1e-5);
    free(o);
    free(in);
}

static void test_phase_sampling(void **state)
{
    (void)state;
    check_phase("rayleigh", GJ_PHASE_RAYLEIGH, 0.0);
    check_phase("isotropic", GJ_PHASE_ISOTROPIC, 0.0);
    check_phase("henyey-greenstein 0.7", GJ_PHASE_HG, 0.7);
    check_phase("henyey-greenstein -0.4", GJ_PHASE_HG, -0.4);
}

/* ||J P(wi)||_F^2 / 2 = 3/(16 pi)(1 + mu^2) for the dipole J at random direction pairs. */
static void test_rayleigh_jones_norm(void **state)
{
    (void)state;
    enum { N = 256 };
    double in[6 * N];
    uint32_t h = 777u;
    for (int i = 0; i < 2 * N; i++) {
        double v[3], l;
        do {
            for (int k = 0; k < 3; k++) {
                h = h * 1664525u + 1013904223u;
                v[k] = (h >> 8) / 8388608.0 - 1.0;
            }
            l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        } while (l < 0.1 || l > 1.0);
        for (int k = 0; k < 3; k++) in[3 * i + k] = v[k] / l;
    }
    double *o = run_rows("eval_rayleigh_jones", NULL, in, N, 6, 2);
    double worst = 0.0;
    for (int i = 0; i < N; i++) worst = fmax(worst, fabs(o[2 * i] / o[2 * i + 1] - 1.0));
    printf("  dipole ||J P(wi)||^2/2 against 3/(16 pi)(1 + mu^2): worst relative error %.1e\n", worst);
    assert_true(worst < 1e-5);
    free(o);
}

/* The dipole pattern of a polarized path state (gj_dipole_sample / gj_dipole_pdf, M =
 * [[a, b], [b, c]] in the basis (x, y) of wo = z): the sample means of x^2, x y, z^2 and
 * x^2 z^2 against the density 3/(8 pi) (tr M - wi^T M wi) / tr M integrated on a 400 x 800
 * grid (N = 2^18 samples: each mean within 5 standard errors), |wi| = 1, the pdf integrates
 * to 1 on the grid. */
static void test_dipole_sampling(void **state)
{
    (void)state;
    enum { N = 1 << 18 };
    const double cases[3][3] = { { 1, 0, 1 }, { 1, 0, 0 }, { 0.7, 0.3, 0.2 } };
    double *in = malloc(6 * N * sizeof(double));
    for (int k = 0; k < 3; k++) {
        const double a = cases[k][0], b = cases[k][1], c = cases[k][2];
        uint32_t h = 99u + k;
        for (int i = 0; i < N; i++) {
            in[6 * i] = a, in[6 * i + 1] = b, in[6 * i + 2] = c;
            for (int j = 3; j < 6; j++) {
                h = h * 1664525u + 1013904223u;
                in[6 * i + j] = (h >> 8) / 16777216.0;
            }
            in[6 * i + 4] = (i + 0.5) / N;
        }
        double *o = run_rows("eval_dipole", NULL, in, N, 6, 4);
        /* sample means and their variances of h_j(wi) */
        double sm[4] = { 0 }, sq[4] = { 0 }, worst_len = 0;
        for (int i = 0; i < N; i++) {
            double x = o[4 * i + 1], y = o[4 * i + 2], z = o[4 * i + 3];
            double hv[4] = { x * x, x * y, z * z, x * x * z * z };
            for (int j = 0; j < 4; j++) { sm[j] += hv[j] / N; sq[j] += hv[j] * hv[j] / N; }
            worst_len = fmax(worst_len, fabs(sqrt(x * x + y * y + z * z) - 1));
        }
        /* quadrature */
        double q[4] = { 0 }, norm = 0;
        const int NT = 400, NP = 800;
        for (int it = 0; it < NT; it++)
            for (int ip = 0; ip < NP; ip++) {
                double th = M_PI * (it + 0.5) / NT, ph = 2 * M_PI * (ip + 0.5) / NP;
                double x = sin(th) * cos(ph), y = sin(th) * sin(ph), z = cos(th);
                double dw = sin(th) * (M_PI / NT) * (2 * M_PI / NP);
                double p = 3 / (8 * M_PI) * ((a + c) - (a * x * x + 2 * b * x * y + c * y * y)) / (a + c) * dw;
                double hv[4] = { x * x, x * y, z * z, x * x * z * z };
                norm += p;
                for (int j = 0; j < 4; j++) q[j] += p * hv[j];
            }
        double worst_z = 0;
        for (int j = 0; j < 4; j++) {
            double se = sqrt(fmax(sq[j] - sm[j] * sm[j], 0) / N);
            worst_z = fmax(worst_z, fabs(sm[j] - q[j]) / se);
        }
        printf("  dipole pattern M = [[%.1f, %.1f], [%.1f, %.1f]]: <x^2> %.5f (%.5f), <xy> %.5f (%.5f), <z^2> %.5f "
               "(%.5f); worst %.1f se; pdf integral %.6f\n", a, b, b, c, sm[0], q[0], sm[1], q[1], sm[2], q[2], worst_z, norm);
        assert_true(worst_z < 5.0);
        assert_true(fabs(norm - 1) < 1e-4);
        assert_true(worst_len < 1e-5);
        free(o);
    }
    free(in);
}

/* ---- single Rayleigh scattering: degree and direction of polarization ----- */

/* A unit box of index-1 Rayleigh medium lit by an unpolarized directional beam travelling
 * along -x, seen from direction c at scattering angle theta (cos theta = dot(beam, c)) with a
 * narrow field of view (0.02 rad: theta within 0.6 deg over the image). max_depth 4 keeps
 * single scattering only: camera ray (1) to the box, the flight inside (2) ends at the
 * scattering vertex, whose shadow ray crosses the box (a vertex: 2 + 1 + 1 = 4); a second
 * scattering's shadow ray would be at depth 5. Each sample's Stokes vector then has the
 * analytic ratios, so the test is nearly noise-free. */
static void rayleigh_dolp(double theta_deg, double *dolp, double *s1n, double *s2n)
{
    gj_test_builder b;
    gj_tb_init(&b, "rayleigh single scattering");
    gj_material md = m_scatter(1.0, 0.0, 0.5, GJ_PHASE_RAYLEIGH, 0.0);
    double lo[3] = { -0.5, -0.5, -0.5 }, hi[3] = { 0.5, 0.5, 0.5 };
    gj_tb_box(&b, lo, hi, gj_tb_material(&b, &md));
    add_directional(&b, -1, 0, 0, 1.0);
    gj_tb_done(&b);
    double th = theta_deg * M_PI / 180.0;
    double c[3] = { -cos(th), 0.0, sin(th) };
    gj_camera cam = cam_xz(c, 6.0, 0.02);
    gj_test_stats st;
    const int W = 8;
    gj_film *film = render(&b.s, &cam, W, W, 64, 0, 4, 0, &st);
    double m[4], se;
    image_means(&st, m, &se, NULL);
    *dolp = sqrt(m[1] * m[1] + m[2] * m[2] + m[3] * m[3]) / m[0];
    *s1n = m[1] / m[0];
    *s2n = m[2] / m[0];
    gj_test_stats_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&b.s);
}

static void test_rayleigh_polarization(void **state)
{
    (void)state;
    const double thetas[] = { 90.0, 60.0, 30.0, 135.0 };
    for (int i = 0; i < 4; i++) {
        double dolp, s1, s2, ct = cos(thetas[i] * M_PI / 180.0);
        rayleigh_dolp(thetas[i], &dolp, &s1, &s2);
        double expect = (1 - ct * ct) / (1 + ct * ct);
        printf("  Rayleigh single scattering at %5.1f deg: DoLP %.5f (sin^2/(1+cos^2) %.5f), S1/S0 %.5f, S2/S0 %.1e\n",
               thetas[i], dolp, expect, s1, s2);
        assert_true(fabs(dolp - expect) < 0.01);
        /* perpendicular to the scattering plane (xz): along camera up (y), S1 < 0 */
        assert_true(fabs(s1 + expect) < 0.01);
        assert_true(fabs(s2) < 0.01);
    }
}

/* ---- white furnace -------------------------------------------------------- */

static void furnace(int phase, double g, const char *name)
{
    gj_test_builder b;
    gj_tb_init(&b, "scattering furnace");
    gj_material md = m_scatter(1.0, 0.0, 3.0, phase, g);   /* optical depth 3 across the box */
    double lo[3] = { -0.5, -0.5, -0.5 }, hi[3] = { 0.5, 0.5, 0.5 };
    gj_tb_box(&b, lo, hi, gj_tb_material(&b, &md));
    gj_tb_done(&b);
    gj_camera cam = gj_test_cam_at(0, 0, 3, 0.5, 1.0);
    gj_test_stats st;
    const int W = 8;
    g_rr_depth = 1000;
    gj_film *film = render(&b.s, &cam, W, W, 256, 1, 1000, g_no_pol, &st);
    g_rr_depth = 5;
    double m[4], se, worst = 0.0, worst_pol = 0.0;
    image_means(&st, m, &se, NULL);
    for (int p = 0; p < W * W; p++) {
        double n = st.n[p], mp = st.s[0][p] / n, sep = sqrt(fmax(st.sq[0][p] / n - mp * mp, 0.0) / n);
        (void)sep;
        worst = fmax(worst, fabs(mp - 1.0));
        for (int j = 1; j < 4; j++) {
            double mj = st.s[j][p] / n, sej = sqrt(fmax(st.sq[j][p] / n - mj * mj, 0.0) / n);
            worst_pol = fmax(worst_pol, fabs(mj) / fmax(sej, 1e-7));
            assert_true(fabs(mj) < 5 * sej + 1e-5);
        }
    }
    printf("  furnace %-22s: image mean S0 %.7f (se %.1e), worst pixel |S0 - 1| %.2e, worst |S1..3| %.1f se\n", name,
           m[0], se, worst, phase == GJ_PHASE_RAYLEIGH ? worst_pol : 0.0);
    /* every sample's S0 is 1 up to float rounding: weight-1 flights and phase samples, and for
     * Rayleigh the dipole pattern of the path's state keeps w ||T P||^2 / 2 at 1 (the
     * polarization of a single sample is not 0; its mean is, within 5 se) */
    assert_true(worst < 1e-4);
    gj_test_stats_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&b.s);
}

static void test_furnace_rayleigh(void **state) { (void)state; furnace(GJ_PHASE_RAYLEIGH, 0.0, "rayleigh"); }
static void test_furnace_isotropic(void **state) { (void)state; furnace(GJ_PHASE_ISOTROPIC, 0.0, "isotropic"); }
static void test_furnace_hg(void **state) { (void)state; furnace(GJ_PHASE_HG, 0.6, "henyey-greenstein 0.6"); }

/* An emitting furnace: the scattering box inside a closed enclosure of black walls that emit
 * radiance 1 inward (front faces in), the camera inside the enclosure. The radiance field is
 * uniform 1 and a non-absorbing medium leaves it so; here the light comes through next-event
 * estimation at every scattering point (the walls are area lights) and, MIS-weighted, through
 * the phase samples that reach a wall: the test of both strategies' weights (Rayleigh: with
 * the dipole pattern's pdf on both sides). The image mean within 4 standard errors of 1, every
 * pixel within 5. */
static void emitting_furnace(int phase, double g, const char *name)
{
    gj_test_builder b;
    gj_tb_init(&b, "emitting furnace");
    gj_material md = m_scatter(1.0, 0.0, 3.0, phase, g), em = m_emitter();
    double lo[3] = { -0.7, -0.7, -0.7 }, hi[3] = { 0.7, 0.7, 0.7 };
    gj_tb_box(&b, lo, hi, gj_tb_material(&b, &md));
    int me = gj_tb_material(&b, &em);
    for (int ax = 0; ax < 3; ax++)
        for (int sg = -1; sg <= 1; sg += 2) {   /* the faces of [-3, 3]^3, normals inward */
            int a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
            double fc[3] = { 0, 0, 0 }, u[3] = { 0, 0, 0 }, v[3] = { 0, 0, 0 };
            fc[ax] = 3.0 * sg;
            u[a1] = 3.0;
            v[a2] = -3.0 * sg;
            gj_tb_quad(&b, fc, u, v, me);
        }
    gj_tb_done(&b);
    gj_camera cam = gj_test_cam_at(0, 0, 2.5, 0.6, 1.0);
    gj_test_stats st;
    const int W = 8;
    g_rr_depth = 1000;
    gj_film *film = render(&b.s, &cam, W, W, 256, 0, 1000, 0, &st);
    g_rr_depth = 5;
    double m[4], se, worst = 0.0;
    image_means(&st, m, &se, NULL);
    for (int p = 0; p < W * W; p++) {
        double n = st.n[p], mp = st.s[0][p] / n, sep = sqrt(fmax(st.sq[0][p] / n - mp * mp, 0.0) / n);
        worst = fmax(worst, fabs(mp - 1.0) / fmax(sep, 1e-7));
    }
    printf("  emitting furnace %-22s: image mean S0 %.5f (se %.5f, %.1f se from 1), worst pixel %.1f se\n", name, m[0],
           se, fabs(m[0] - 1) / se, worst);
    assert_true(fabs(m[0] - 1.0) < 4 * se);
    assert_true(worst < 5.0);
    gj_test_stats_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&b.s);
}

static void test_emitting_furnace(void **state)
{
    (void)state;
    emitting_furnace(GJ_PHASE_ISOTROPIC, 0.0, "isotropic");
    emitting_furnace(GJ_PHASE_HG, 0.7, "henyey-greenstein 0.7");
    emitting_furnace(GJ_PHASE_RAYLEIGH, 0.0, "rayleigh");
}

/* ---- Beer-Lambert --------------------------------------------------------- */

/* A slab [-1, 1]^2 x [0, d] (index 1, sigma_s, absorption index kappa at 550 nm: sigma_a =
 * 4 pi kappa / lambda) over an emitter facing +z at z = -0.5; the camera above looks down.
 * max_depth 3: camera ray (1) to the slab, through it (2) to its far side, on (3) to the
 * emitter: only unscattered light (a scattered path meets the far side at depth 3 and ends;
 * its shadow ray would reach the emitter at depth 4), whose fraction is exp(-sigma_s d) by the flights and whose
 * Jones matrix carries exp(-sigma_a d). */
static const double k_slab_d = 0.4, k_sigma_s = 2.0, k_sigma_a = 0.75;

static double kappa_of(double sigma_a) { return sigma_a * 550e-9 / (4 * M_PI); }

static void test_beer_lambert_paths(void **state)
{
    (void)state;
    gj_test_builder b;
    gj_tb_init(&b, "slab over emitter");
    gj_material md = m_scatter(1.0, kappa_of(k_sigma_a), k_sigma_s, GJ_PHASE_HG, 0.3);
    gj_material em = m_emitter();
    double lo[3] = { -1, -1, 0 }, hi[3] = { 1, 1, k_slab_d };
    gj_tb_box(&b, lo, hi, gj_tb_material(&b, &md));
    double ce[3] = { 0, 0, -0.5 }, ue[3] = { 1.5, 0, 0 }, ve[3] = { 0, 1.5, 0 };
    gj_tb_quad(&b, ce, ue, ve, gj_tb_material(&b, &em));
    gj_tb_done(&b);
    gj_camera cam = gj_test_cam_at(0, 0, 3, 0.2, 1.0);
    gj_test_stats st;
    g_fixed_lambda = 550.0f;
    gj_film *film = render(&b.s, &cam, 8, 8, 512, 0, 3, g_no_pol, &st);
    g_fixed_lambda = 0.0f;
    double m[4], se;
    image_means(&st, m, &se, NULL);
    /* the camera rays are within 0.1 rad of the normal: the path length d / cos varies by up to
     * 0.5%; the mean of exp(-sigma_t d / cos) over the image's rays */
    double expect = 0.0;
    const int W = 8;
    for (int py = 0; py < W; py++)
        for (int px = 0; px < W; px++) {
            double x = ((px + 0.5) / W * 2 - 1) * tan(0.1), y = ((py + 0.5) / W * 2 - 1) * tan(0.1);
            double cosv = 1 / sqrt(1 + x * x + y * y);
            expect += exp(-(k_sigma_s + k_sigma_a) * k_slab_d / cosv) / (W * W);
        }
    printf("  Beer-Lambert, paths: unscattered transmittance %.5f (se %.5f), exp(-sigma_t d / cos) %.5f (%.1f se)\n",
           m[0], se, expect, fabs(m[0] - expect) / se);
    assert_true(fabs(m[0] - expect) < 4 * se + 2e-4);   /* 2e-4: the pixel-centre cosines */
    gj_test_stats_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&b.s);
}

/* A Lambert floor (albedo 0.8) at z = 0 under the same slab (z in [0.5, 0.5 + d]), lit by a
 * directional light of 1 lux shining straight down; the camera below the slab sees the floor
 * at 45 degrees. max_depth 4: the floor's shadow ray crosses the slab's two faces (vertices
 * 2 and 3, the light at 4), a path scattered in the slab (at depth >= 3) would reach the light
 * at depth >= 5 through the top face: the floor gets
 * exactly the unscattered beam, 0.8/pi exp(-sigma_t d) per sample (a delta light: no
 * noise). Before, the slab's boundary blocked every shadow ray (0). */
static void test_beer_lambert_shadow_rays(void **state)
{
    (void)state;
    gj_test_builder b;
    gj_tb_init(&b, "floor under a slab");
    gj_material md = m_scatter(1.0, kappa_of(k_sigma_a), k_sigma_s, GJ_PHASE_RAYLEIGH, 0.0);
    gj_material fl = m_base();
    fl.base_color[0] = fl.base_color[1] = fl.base_color[2] = 0.8f;
    double lo[3] = { -20, -20, 0.5 }, hi[3] = { 20, 20, 0.5 + k_slab_d };
    gj_tb_box(&b, lo, hi, gj_tb_material(&b, &md));
    double c0[3] = { 0, 0, 0 }, u[3] = { 10, 0, 0 }, v[3] = { 0, 10, 0 };
    gj_tb_quad(&b, c0, u, v, gj_tb_material(&b, &fl));
    add_directional(&b, 0, 0, -1, 1.0);
    gj_tb_done(&b);
    double c[3] = { 0.0, 0.0, 0.0 };
    gj_camera cam = gj_test_cam_at(0, 0, 0.3, 0.1, 1.0);
    /* looking down at 45 degrees toward -z, +x: rotate about y */
    c[0] = -sqrt(0.5), c[2] = sqrt(0.5);
    gj_camera rot = cam_xz(c, 0.0, 0.1);
    for (int k = 0; k < 12; k++) cam.to_world[k] = rot.to_world[k];
    gj_test_stats st;
    g_fixed_lambda = 550.0f;
    gj_film *film = render(&b.s, &cam, 8, 8, 16, 0, 4, g_no_pol, &st);
    g_fixed_lambda = 0.0f;
    double m[4], se;
    image_means(&st, m, &se, NULL);
    double expect = 0.8 / M_PI * exp(-(k_sigma_s + k_sigma_a) * k_slab_d);
    printf("  Beer-Lambert, shadow rays: floor %.6f (se %.1e), 0.8/pi exp(-sigma_t d) %.6f (relative error %.1e)\n",
           m[0], se, expect, fabs(m[0] / expect - 1));
    /* 1e-3: the Jakob-Hanika uplift of grey 0.8 is 0.8 to ~5e-4 at 550 nm (measured 5.2e-4
     * here; the transmittance in float is good to ~1e-6) */
    assert_true(fabs(m[0] / expect - 1) < 1e-3);
    gj_test_stats_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&b.s);
}

/* The scalar build (GJ_NO_POLARIZATION: media as exp(-2 k0 kappa l), every phase model
 * depolarizing): the furnaces and both Beer-Lambert checks with the same tolerances. */
static void test_scalar_build(void **state)
{
    g_no_pol = 1;
    furnace(GJ_PHASE_RAYLEIGH, 0.0, "rayleigh, scalar");
    furnace(GJ_PHASE_HG, -0.3, "henyey-greenstein -0.3, scalar");
    test_beer_lambert_paths(state);
    test_beer_lambert_shadow_rays(state);
    g_no_pol = 0;
}

/* ---- a lamp inside an index-matched box ----------------------------------- */

/* A floor (Lambert 0.8, z = 0) lit by a small emitter facing it at z = 1; box: 0 none, else
 * a closed box around the emitter only (z in [0.5, 1.5]) of index `n_box` and no scattering.
 * Returns the image mean of S0/Le, its standard error and the mean per-sample variance. */
static double lamp_in_box(int box, double n_box, double *se, double *var)
{
    gj_test_builder b;
    gj_tb_init(&b, "lamp in a box");
    gj_material fl = m_base(), em = m_emitter();
    fl.base_color[0] = fl.base_color[1] = fl.base_color[2] = 0.8f;
    gj_material md = m_scatter(n_box, 0.0, 0.0, GJ_PHASE_ISOTROPIC, 0.0);
    int mf = gj_tb_material(&b, &fl), me = gj_tb_material(&b, &em), mm = gj_tb_material(&b, &md);
    double c0[3] = { 0, 0, 0 }, u[3] = { 1.2, 0, 0 }, v[3] = { 0, 1.2, 0 };
    double ce[3] = { 0.6, 0, 1 }, ue[3] = { 0.3, 0, 0 }, ve[3] = { 0, -0.3, 0 };   /* faces -z */
    gj_tb_quad(&b, c0, u, v, mf);
    gj_tb_quad(&b, ce, ue, ve, me);
    if (box) {
        double lo[3] = { 0.0, -0.6, 0.5 }, hi[3] = { 1.2, 0.6, 1.5 };
        gj_tb_box(&b, lo, hi, mm);
    }
    gj_tb_done(&b);
    gj_camera cam = gj_test_cam_at(0, 0, 5, 0.5, 1.0);
    gj_test_stats st;
    const int W = 16;
    gj_film *film = render(&b.s, &cam, W, W, 128, 0, 8, 0, &st);
    double m[4];
    image_means(&st, m, se, var);
    gj_test_stats_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&b.s);
    return m[0];
}

static void test_lamp_inside_medium(void **state)
{
    (void)state;
    double se_bare, se_box, se_ref, var_bare, var_box, var_ref;
    double bare = lamp_in_box(0, 1.0, &se_bare, &var_bare);
    double boxed = lamp_in_box(1, 1.0, &se_box, &var_box);
    double refr = lamp_in_box(1, 1.0001, &se_ref, &var_ref);
    double se = sqrt(se_bare * se_bare + se_box * se_box);
    printf("  lamp: bare %.5f (se %.5f, variance %.4f); in an index-1 box %.5f (se %.5f, variance %.4f, %.1f se "
           "apart); in an index-1.0001 box (BSDF only) %.5f (se %.5f, variance %.4f)\n",
           bare, se_bare, var_bare, boxed, se_box, var_box, fabs(boxed - bare) / se, refr, se_ref, var_ref);
    assert_true(bare > 0.01);
    assert_true(fabs(boxed - bare) < 4.0 * se);
    /* NEE through the boundary: the variance of the bare scene (within 20%: it is the same
     * estimator), and far below BSDF sampling alone */
    assert_true(var_box < 1.2 * var_bare);
    assert_true(var_box < 0.2 * var_ref);
}

/* ---- the loader (host/scene/optics_gltf.cpp) ------------------------------ */

/* Writes a closed box with one GJPT_materials_medium material whose "scattering" member is
 * `scat` and loads it: returns the loader's code, the error in err, the medium in *m. */
static int load_scattering(const char *scat, char *err, size_t errlen, gj_medium_desc *m)
{
    static int n = 0;
    char name[64], mats[1024];
    snprintf(name, sizeof name, "scat%d", n++);
    snprintf(mats, sizeof mats,
             "[{\"name\":\"fog\",\"extensions\":{\"GJPT_materials_medium\":{\"kind\":\"isotropic\",\"ior\":1.0,"
             "\"scattering\":%s}}}]", scat);
    gj_test_quad q[6];
    const float lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
    gj_test_box_quads(lo, hi, 0, q);
    char dir[256];
    snprintf(dir, sizeof dir, "%s", gj_test_temp_dir("scatter"));
    const char *path = gj_test_write_quads(dir, name, q, 6, mats,
                                           "\"extensionsUsed\":[\"GJPT_materials_medium\"]", NULL);
    gj_scene sc;
    int rc = gj_scene_load_gltf(path, &sc, err, errlen);
    if (rc == 0) {
        *m = sc.materials[0].optics.medium;
        gj_scene_free(&sc);
    } else if (strncmp(err, path, strlen(path)) != 0) {
        fprintf(stderr, "the error does not name the file: %s\n", err);
        rc = -1000;
    }
    gj_test_remove_dir(dir);
    return rc;
}

static void test_loader(void **state)
{
    (void)state;
    char err[1024];
    gj_medium_desc m;
    assert_int_equal(load_scattering("{\"per_m\":2.5,\"wavelength_nm\":550,\"exponent\":4,\"phase\":\"rayleigh\"}", err,
                                     sizeof err, &m), 0);
    assert_int_equal(m.phase, GJ_PHASE_RAYLEIGH);
    assert_true(m.scat[0] == 2.5f && m.scat[1] == 550.0f && m.scat[2] == 4.0f);
    assert_int_equal(load_scattering("{\"per_m\":0.3,\"phase\":\"henyey_greenstein\",\"g\":-0.25}", err, sizeof err, &m), 0);
    assert_int_equal(m.phase, GJ_PHASE_HG);
    assert_true(m.scat[0] == 0.3f && m.scat[2] == 0.0f && m.scat[3] == -0.25f);
    assert_int_equal(load_scattering("{\"per_m\":1,\"phase\":\"isotropic\"}", err, sizeof err, &m), 0);
    assert_int_equal(m.phase, GJ_PHASE_ISOTROPIC);
    static const struct { const char *json, *what; } bad[] = {
        { "{\"per_m\":-1,\"phase\":\"isotropic\"}", "GJPT_materials_medium.scattering.per_m: -1 is not >= 0" },
        { "{\"per_m\":1,\"phase\":\"mie\"}", "GJPT_materials_medium.scattering.phase: unknown phase 'mie'" },
        { "{\"per_m\":1}", "GJPT_materials_medium.scattering: missing required member 'phase'" },
        { "{\"phase\":\"rayleigh\"}", "GJPT_materials_medium.scattering: missing required member 'per_m'" },
        { "{\"per_m\":1,\"phase\":\"henyey_greenstein\"}", "GJPT_materials_medium.scattering: missing required member 'g'" },
        { "{\"per_m\":1,\"phase\":\"henyey_greenstein\",\"g\":1}", "GJPT_materials_medium.scattering.g: 1 is not in (-1, 1)" },
        { "{\"per_m\":1,\"exponent\":4,\"phase\":\"rayleigh\"}", "exponent needs wavelength_nm" },
        { "{\"per_m\":1,\"wavelength_nm\":550,\"phase\":\"rayleigh\"}", "wavelength_nm without exponent" },
        { "{\"per_m\":1,\"wavelength_nm\":-5,\"exponent\":4,\"phase\":\"rayleigh\"}",
          "GJPT_materials_medium.scattering.wavelength_nm: must be > 0" },
        { "2.0", "GJPT_materials_medium.scattering: expected an object" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = 0;
        int rc = load_scattering(bad[i].json, err, sizeof err, &m);
        printf("  %-70s -> %s\n", bad[i].json, err);
        assert_true(rc != 0 && rc != -1000);
        assert_non_null(strstr(err, bad[i].what));
        assert_null(strchr(err, '\n'));
    }
}

int main(void)
{
    const struct CMUnitTest kernel_tests[] = {
        cmocka_unit_test(test_flight_distance),
        cmocka_unit_test(test_phase_sampling),
        cmocka_unit_test(test_rayleigh_jones_norm),
        cmocka_unit_test(test_dipole_sampling),
        cmocka_unit_test(test_loader),
    };
    const struct CMUnitTest render_tests[] = {
        cmocka_unit_test(test_rayleigh_polarization),
        cmocka_unit_test(test_furnace_isotropic),
        cmocka_unit_test(test_furnace_hg),
        cmocka_unit_test(test_furnace_rayleigh),
        cmocka_unit_test(test_emitting_furnace),
        cmocka_unit_test(test_beer_lambert_paths),
        cmocka_unit_test(test_beer_lambert_shadow_rays),
        cmocka_unit_test(test_lamp_inside_medium),
        cmocka_unit_test(test_scalar_build),
    };
    if (gj_rows_open(&g_rows, "tests/kernels/scatter_eval.cl") != 0) return 1;
    int rc = cmocka_run_group_tests_name("cl_scattering_kernels", kernel_tests, NULL, NULL);
    gj_rows_close(&g_rows);
    return rc | cmocka_run_group_tests_name("cl_scattering", render_tests, gj_test_cl_setup, gj_test_cl_teardown);
}
