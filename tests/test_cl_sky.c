/* The analytic polarized sky of --sky (kernels/lights/sky.h, docs/sky.md), rendered:
 *
 *  - d_max (gj_sky_dolp_90) against an independent evaluation of the turbidity model, and
 *    (1 - rho)/(1 + rho) for pure air;
 *  - AoLP: a camera looking up at the sky; per pixel, the angle of linear polarization of the
 *    render against the analytic angle of the scattering plane's normal e = d x s in the
 *    sensor frame;
 *  - DoLP: a strip of pixels along the solar meridian (a great circle through the sun):
 *    d_max sin^2 gamma / (1 + cos^2 gamma) per pixel, and S0 against the model's radiance;
 *  - colour: blue at the zenith under a high sun (B > G > R), red toward the horizon under a
 *    low sun (air mass);
 *  - a white Lambertian ground lit by sun and sky at direct lighting (max depth 2): its
 *    radiance against rho/pi (E_sun cos + the sky's irradiance, integrated here by quadrature):
 *    checks the sun's and the sky's light sampling and their MIS weights at the misses together;
 *  - bad --sky values: a message and exit code 1 (the render binary as a child process).
 * The sky tests render at one wavelength (gj_render_options.fixed_lambda) and see only sky:
 * each sample's Stokes vector is then a deterministic function of its position in the pixel,
 * and the reference is the analytic Stokes vector averaged over a 16 x 16 grid of the pixel
 * (the render's mean is a Sobol estimate of the same pixel integral). */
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
#include "common/render_child.h"
#include "common/test_util.h"
#include "device/sky.h"
#include "film/film.h"
#include "kernels/lights/sky_model.h"
#include "render/render.h"
#include "scene/optics.h"
#include "scene/scene.h"
#include "spectral/spectrum.h"

/* ---- a scene of a few triangles ------------------------------------------------ */

static void add_tri(gj_scene *s, const double p[3][3], int mat)
{
    size_t v0 = s->num_vertices, t = s->num_triangles;
    s->positions = realloc(s->positions, (v0 + 3) * 3 * sizeof(float));
    s->normals = realloc(s->normals, (v0 + 3) * 3 * sizeof(float));
    s->texcoords0 = realloc(s->texcoords0, (v0 + 3) * 2 * sizeof(float));
    s->texcoords1 = realloc(s->texcoords1, (v0 + 3) * 2 * sizeof(float));
    s->indices = realloc(s->indices, (t + 1) * 3 * sizeof(uint32_t));
    s->tri_material = realloc(s->tri_material, (t + 1) * sizeof(int32_t));
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) { e1[k] = p[1][k] - p[0][k]; e2[k] = p[2][k] - p[0][k]; }
    double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0] };
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int v = 0; v < 3; v++) {
        for (int k = 0; k < 3; k++) {
            s->positions[3 * (v0 + v) + k] = (float)p[v][k];
            s->normals[3 * (v0 + v) + k] = (float)(n[k] / l);
        }
        s->texcoords0[2 * (v0 + v)] = s->texcoords0[2 * (v0 + v) + 1] = 0.0f;
        s->texcoords1[2 * (v0 + v)] = s->texcoords1[2 * (v0 + v) + 1] = 0.0f;
        s->indices[3 * t + v] = (uint32_t)(v0 + v);
    }
    s->tri_material[t] = mat;
    s->num_vertices += 3;
    s->num_triangles++;
}

/* A scene with one Lambertian material; ground: a 400 m white square at y = 0 facing up, else
 * one small triangle far below the horizon (a scene needs a triangle; it is never seen). */
static void make_scene(gj_scene *s, int ground)
{
    memset(s, 0, sizeof *s);
    snprintf(s->path, sizeof s->path, "<sky test>");
    s->materials = calloc(1, sizeof(gj_material));
    s->materials[0] = gj_test_lambert(1.0f);
    s->num_materials = 1;
    if (ground) {
        const double a[3][3] = { { -200, 0, 200 }, { 200, 0, 200 }, { 200, 0, -200 } };
        const double b[3][3] = { { -200, 0, 200 }, { 200, 0, -200 }, { -200, 0, -200 } };
        add_tri(s, a, 0);
        add_tri(s, b, 0);
    } else {
        const double a[3][3] = { { 0, -100, 0 }, { 1, -100, 0 }, { 0, -100, 1 } };
        add_tri(s, a, 0);
    }
    gj_scene_compute_bounds(s);   /* the scene's radius: the ray offset and the lights' power estimates */
}

/* A pinhole camera at o with the given right and up axes (unit, orthogonal): it looks along
 * up x right (glTF: down its local -z, right x up). */
static gj_camera camera(const double o[3], const double right[3], const double up[3], double yfov, double aspect)
{
    gj_camera c;
    memset(&c, 0, sizeof c);
    double back[3] = { right[1] * up[2] - right[2] * up[1], right[2] * up[0] - right[0] * up[2],
                       right[0] * up[1] - right[1] * up[0] };
    for (int k = 0; k < 3; k++) {
        c.to_world[k] = (float)right[k];
        c.to_world[4 + k] = (float)up[k];
        c.to_world[8 + k] = (float)back[k];
        c.to_world[12 + k] = (float)o[k];
    }
    c.to_world[15] = 1.0f;
    c.yfov = (float)yfov;
    c.aspect = (float)aspect;
    return c;
}

/* ---- per-pixel sums of the samples -------------------------------------------- */

/* extra build options of the render program (GJ_SKY_NEE_ONLY), or NULL */
static const char *g_cl_options;

typedef struct sums {
    int w, h, bad;
    double *s[4], *s0sq;
    uint32_t *n;
} sums;

static void on_samples(const gj_spectral_sample *smp, size_t n, void *user)
{
    sums *st = user;
    for (size_t i = 0; i < n; i++) {
        uint32_t p = smp[i].pixel;
        if (p >= (uint32_t)(st->w * st->h) || !isfinite(smp[i].stokes[0])) { st->bad++; continue; }
        for (int j = 0; j < 4; j++) st->s[j][p] += smp[i].stokes[j];
        st->s0sq[p] += (double)smp[i].stokes[0] * smp[i].stokes[0];
        st->n[p]++;
    }
}

static gj_film *render_sky(const gj_scene *s, const gj_camera *cam, int w, int h, int spp, int max_depth,
                           const float sky[4], float fixed_lambda, sums *st)
{
    memset(st, 0, sizeof *st);
    st->w = w;
    st->h = h;
    for (int j = 0; j < 4; j++) st->s[j] = calloc((size_t)w * h, sizeof(double));
    st->s0sq = calloc((size_t)w * h, sizeof(double));
    st->n = calloc((size_t)w * h, sizeof(uint32_t));
    gj_render_options o = gj_test_render_options(w, h, spp, max_depth, cam);
    o.env.type = GJ_ENV_SKY;
    memcpy(o.env.sky, sky, 4 * sizeof(float));
    o.fixed_lambda = fixed_lambda;
    o.cl_options = g_cl_options;
    o.on_samples = on_samples;
    o.user = st;
    char err[1024] = "";
    gj_film *film = gj_film_create(w, h, err, sizeof err);
    assert_non_null(film);
    gj_render_stats rs;
    int rc = gj_render(&g_cl, s, &o, film, &rs, NULL, err, sizeof err);
    if (rc) fprintf(stderr, "render failed: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal(st->bad, 0);
    assert_int_equal((int)rs.nonfinite, 0);
    return film;
}

static void sums_free(sums *st)
{
    for (int j = 0; j < 4; j++) free(st->s[j]);
    free(st->s0sq);
    free(st->n);
}

/* ---- the reference ---------------------------------------------------------------- */

static void v_norm(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; k++) v[k] /= l;
}
static double v_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void v_cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* d_max of the turbidity model written out again in double, from docs/sky.md's formulas (an
 * independent check of the float code in kernels/lights/sky_model.h). */
static double dmax_ref(double lambda, double turbidity)
{
    double l = lambda * 1e-3, rho = 0.0279, gp = rho / (2 - rho), g = 0.7;
    double tr = 0.008569 * pow(l, -4) * (1 + 0.0113 * pow(l, -2) + 0.00013 * pow(l, -4));
    double beta = fmax(0.04608 * turbidity - 0.04586, 0.0), ta = beta * pow(l, -1.3);
    double pr90 = 0.75 * (1 + 3 * gp) / (1 + 2 * gp), pol90 = 0.75 * (1 - gp) / (1 + 2 * gp);
    double pa90 = (1 - g * g) / pow(1 + g * g, 1.5);
    return tr * pol90 / (tr * pr90 + ta * pa90);
}

/* The camera's ray through film position (fx, fy) in pixels (as kernels/render/camera.h). */
static void ray_dir(const gj_camera *c, int w, int h, double fx, double fy, double d[3])
{
    double t = tan(0.5 * c->yfov), a = (double)w / h;
    double sx = (2 * fx / w - 1) * t * a, sy = (1 - 2 * fy / h) * t;
    for (int k = 0; k < 3; k++) d[k] = sx * c->to_world[k] + sy * c->to_world[4 + k] - c->to_world[8 + k];
    v_norm(d);
}

/* The analytic Stokes vector (sensor frame, relative radiance) of the sky toward d. */
static void sky_stokes(const gj_camera *c, const double d[3], const double sun[3], double beta, double m0,
                       double dmax, double lambda, double S[3])
{
    double cg = v_dot(d, sun);
    double L = gj_sky_relative_radiance((float)beta, (float)m0, (float)d[1], (float)cg, (float)lambda);
    double D = dmax * (1 - cg * cg) / (1 + cg * cg);
    double e[3], right[3] = { c->to_world[0], c->to_world[1], c->to_world[2] }, ex[3], ey[3], md[3];
    v_cross(d, sun, e);
    v_norm(e);
    double rd = v_dot(right, d);
    for (int k = 0; k < 3; k++) { ex[k] = right[k] - rd * d[k]; md[k] = -d[k]; }
    v_norm(ex);
    v_cross(md, ex, ey);
    double a = v_dot(e, ex), b = v_dot(e, ey);
    S[0] = L;
    S[1] = D * L * (a * a - b * b);
    S[2] = D * L * 2 * a * b;
}

/* The reference averaged over a 16 x 16 grid of pixel (px, py). */
static void pixel_ref(const gj_camera *c, int w, int h, int px, int py, const double sun[3], double beta, double m0,
                      double dmax, double lambda, double S[3])
{
    S[0] = S[1] = S[2] = 0;
    for (int j = 0; j < 16; j++)
        for (int i = 0; i < 16; i++) {
            double d[3], s[3];
            ray_dir(c, w, h, px + (i + 0.5) / 16, py + (j + 0.5) / 16, d);
            sky_stokes(c, d, sun, beta, m0, dmax, lambda, s);
            for (int k = 0; k < 3; k++) S[k] += s[k] / 256;
        }
}

static double aolp_deg(double s1, double s2) { return 0.5 * atan2(s2, s1) * 180.0 / M_PI; }

/* ---- tests ------------------------------------------------------------------------- */

static void test_dmax(void **state)
{
    (void)state;
    const float lams[3] = { 400, 550, 700 }, turb[4] = { 1, 2, 5, 10 };
    for (int i = 0; i < 3; i++)
        for (int t = 0; t < 4; t++) {
            double got = gj_sky_dolp_90(lams[i], turb[t]), want = dmax_ref(lams[i], turb[t]);
            printf("  d_max(%3.0f nm, T = %2.0f) = %.5f (reference %.5f)\n", lams[i], turb[t], got, want);
            gj_test_assert_close(got, want, 2e-5);   /* float32 evaluation of the same formula */
        }
    /* pure air: (1 - rho)/(1 + rho) */
    gj_test_assert_close(gj_sky_dolp_90_depths(0.1f, 0.0f), (1 - 0.0279) / (1 + 0.0279), 1e-6);
    /* more haze, less polarization; the haze's share grows toward the red (alpha 1.3 < 4) */
    assert_true(gj_sky_dolp_90(550, 5) < gj_sky_dolp_90(550, 2));
    assert_true(gj_sky_dolp_90(700, 3) < gj_sky_dolp_90(400, 3));
}

/* Looking up (forward +y), 90 degree field, sun at elevation 35 to -z: the band of maximum
 * polarization crosses the picture. AoLP against the scattering plane's normal. */
static void test_aolp_pattern(void **state)
{
    (void)state;
    const int W = 48;
    const float lambda = 550.0f, sky[4] = { 35.0f, 0.0f, 2.0f, 3.14159265f };
    gj_scene s;
    make_scene(&s, 0);
    const double o[3] = { 0, 0, 0 }, right[3] = { 1, 0, 0 }, up[3] = { 0, 0, 1 };   /* looking up */
    gj_camera cam = camera(o, right, up, M_PI / 2, 1.0);
    sums st;
    gj_film *film = render_sky(&s, &cam, W, W, 16, 8, sky, lambda, &st);
    float sunf[3];
    gj_sky_sun_direction(sky[0], sky[1], sunf);
    double sun[3] = { sunf[0], sunf[1], sunf[2] };
    double beta = gj_sky_angstrom_beta(sky[2]), m0 = gj_sky_air_mass(sunf[1]);
    double dmax = dmax_ref(lambda, sky[2]);
    double worst = 0, worst_dolp = 0;
    int n = 0;
    for (int y = 0; y < W; y++)
        for (int x = 0; x < W; x++) {
            int p = y * W + x;
            assert_true(st.n[p] > 0);
            double S[3];
            pixel_ref(&cam, W, W, x, y, sun, beta, m0, dmax, lambda, S);
            double r0 = st.s[0][p] / st.n[p], r1 = st.s[1][p] / st.n[p], r2 = st.s[2][p] / st.n[p];
            double dolp = sqrt(r1 * r1 + r2 * r2) / r0, dolp_ref = sqrt(S[1] * S[1] + S[2] * S[2]) / S[0];
            if (dolp_ref < 0.05) continue;   /* the angle of nearly unpolarized light is not defined */
            double da = fabs(aolp_deg(r1, r2) - aolp_deg(S[1], S[2]));
            if (da > 90) da = 180 - da;
            if (da > worst) worst = da;
            if (fabs(dolp - dolp_ref) > worst_dolp) worst_dolp = fabs(dolp - dolp_ref);
            n++;
        }
    printf("  AoLP of %d sky pixels (DoLP >= 0.05): largest error %.4f deg; DoLP largest error %.5f\n", n, worst,
           worst_dolp);
    assert_true(n > W * W / 2);
    /* the render's mean over a pixel is a 16-sample Sobol estimate of the same integral as the
     * 256-point grid: the angle varies by < 2 deg across a pixel here, so both agree well below 0.1 deg */
    assert_true(worst < 0.1);
    assert_true(worst_dolp < 2e-3);
    sums_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&s);
}

/* A 1-pixel-high strip along the solar meridian (sun at elevation 30 toward -z; the strip
 * from 20 to 160 degrees of elevation through the zenith): DoLP = d_max sin^2/(1 + cos^2),
 * S0 = the model's radiance, and at gamma = 90 degrees DoLP = d_max. */
static void test_dolp_great_circle(void **state)
{
    (void)state;
    const int W = 256;
    const float lambda = 500.0f, sky[4] = { 30.0f, 0.0f, 3.0f, 2.0f };
    gj_scene s;
    make_scene(&s, 0);
    /* forward: elevation 90 (zenith), right: toward -z (the sun's side), up: +x */
    const double o[3] = { 0, 0, 0 }, right[3] = { 0, 0, -1 }, up[3] = { 1, 0, 0 };
    double hfov = 140.0 * M_PI / 180.0, aspect = W;
    double yfov = 2 * atan(tan(0.5 * hfov) / aspect);
    gj_camera cam = camera(o, right, up, yfov, aspect);
    double fwd[3];
    v_cross(up, right, fwd);
    assert_true(fabs(fwd[1] - 1) < 1e-12);
    sums st;
    gj_film *film = render_sky(&s, &cam, W, 1, 32, 8, sky, lambda, &st);
    float sunf[3];
    gj_sky_sun_direction(sky[0], sky[1], sunf);
    double sun[3] = { sunf[0], sunf[1], sunf[2] };
    double beta = gj_sky_angstrom_beta(sky[2]), m0 = gj_sky_air_mass(sunf[1]);
    double dmax = dmax_ref(lambda, sky[2]);
    /* the spectral radiance of a relative radiance of 1 at lambda */
    size_t nd;
    const float *d65 = gj_d65_table(&nd);
    double scale = sky[3] * d65[(int)((lambda - 360) / 5)] * 0.010101273599490354;
    double worst_rel = 0, worst_s0 = 0, at90 = -1, best90 = 1e9;
    for (int x = 0; x < W; x++) {
        double S[3], d[3];
        pixel_ref(&cam, W, 1, x, 0, sun, beta, m0, dmax, lambda, S);
        ray_dir(&cam, W, 1, x + 0.5, 0.5, d);
        double gamma = acos(v_dot(d, sun)) * 180 / M_PI;
        double r0 = st.s[0][x] / st.n[x], r1 = st.s[1][x] / st.n[x], r2 = st.s[2][x] / st.n[x];
        double dolp = sqrt(r1 * r1 + r2 * r2) / r0, dolp_ref = sqrt(S[1] * S[1] + S[2] * S[2]) / S[0];
        double rs0 = fabs(r0 / (scale * S[0]) - 1);
        if (gamma > 2 && rs0 > worst_s0) worst_s0 = rs0;   /* the pixel of the sun's disk has the sun too */
        if (gamma > 10) {   /* where the DoLP is not ~0 (it is gamma^2/2 at the sun) */
            double rel = fabs(dolp / dolp_ref - 1);
            if (rel > worst_rel) worst_rel = rel;
        }
        if (fabs(gamma - 90) < best90) { best90 = fabs(gamma - 90); at90 = dolp; }
        /* on the meridian the E-vector is horizontal, perpendicular to the strip: AoLP +-90 */
        if (dolp_ref > 0.05) assert_true(fabs(fabs(aolp_deg(r1, r2)) - 90) < 0.1);
    }
    double g90 = 90 - best90;
    printf("  meridian: DoLP/reference - 1 at most %.2e (gamma > 10 deg), S0/model - 1 at most %.2e;"
           " DoLP %.5f at gamma ~ %.2f deg, d_max %.5f\n", worst_rel, worst_s0, at90, g90, dmax);
    assert_true(worst_rel < 0.01);
    assert_true(worst_s0 < 2e-3);   /* the D65 table read at a node here, interpolated in the kernel: equal */
    double c = cos(g90 * M_PI / 180);
    gj_test_assert_close(at90, dmax * (1 - c * c) / (1 + c * c), 0.01 * dmax);
    sums_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&s);
}

/* RGB of a small view of the sky toward (elevation, azimuth), all wavelengths. */
static void sky_rgb(float sun_elev, float view_elev, float view_azim, double rgb[3])
{
    const int W = 8;
    const float sky[4] = { sun_elev, 0.0f, 2.0f, 3.14159265f };
    gj_scene s;
    make_scene(&s, 0);
    float df[3];
    gj_sky_sun_direction(view_elev, view_azim, df);
    double fwd[3] = { df[0], df[1], df[2] }, right[3], up[3], wup[3] = { 0, 1, 0 };
    if (view_elev > 89) { wup[0] = 0; wup[1] = 0; wup[2] = -1; }
    v_cross(fwd, wup, right);
    v_norm(right);
    v_cross(right, fwd, up);
    const double o[3] = { 0, 0, 0 };
    gj_camera cam = camera(o, right, up, 2.0 * M_PI / 180, 1.0);
    sums st;
    gj_film *film = render_sky(&s, &cam, W, W, 64, 8, sky, 0.0f, &st);
    float *px = malloc((size_t)W * W * 3 * sizeof(float));
    gj_film_resolve_rgb(film, px);
    rgb[0] = rgb[1] = rgb[2] = 0;
    for (int i = 0; i < W * W; i++)
        for (int k = 0; k < 3; k++) rgb[k] += px[3 * i + k] / (W * W);
    free(px);
    sums_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&s);
}

static void test_sky_colour(void **state)
{
    (void)state;
    double zen[3], hor_low[3], zen_low[3];
    sky_rgb(70.0f, 90.0f, 0.0f, zen);
    sky_rgb(3.0f, 3.0f, 25.0f, hor_low);   /* 25 degrees beside the low sun, just above the horizon */
    sky_rgb(3.0f, 90.0f, 0.0f, zen_low);
    printf("  zenith, sun at 70 deg: RGB %.4f %.4f %.4f\n", zen[0], zen[1], zen[2]);
    printf("  horizon 25 deg beside the sun at 3 deg: RGB %.4f %.4f %.4f\n", hor_low[0], hor_low[1], hor_low[2]);
    printf("  zenith, sun at 3 deg: RGB %.4f %.4f %.4f\n", zen_low[0], zen_low[1], zen_low[2]);
    assert_true(zen[2] > zen[1] && zen[1] > zen[0] && zen[0] > 0);
    /* the low sun's light crosses ~17 air masses: the horizon under it is red */
    assert_true(hor_low[0] > hor_low[1] && hor_low[1] > hor_low[2]);
    assert_true(hor_low[0] / hor_low[2] > 3 * zen[0] / zen[2]);
}

/* A white Lambertian ground, direct light only (max depth 2), at one wavelength: radiance =
 * (E_sun cos(theta_s) + E_sky) / pi, E_sky = the model's radiance times cos over the upper
 * hemisphere (quadrature, 2000 x 1000 midpoints in (cos, phi)). */
static void test_ground_irradiance(void **state)
{
    (void)state;
    const int W = 16;
    const float lambda = 450.0f, sky[4] = { 40.0f, 30.0f, 3.0f, 2.0f };
    gj_scene s;
    make_scene(&s, 1);
    const double o[3] = { 0, 1, 0 }, right[3] = { 1, 0, 0 }, up[3] = { 0, 0, -1 };   /* looking down */
    gj_camera cam = camera(o, right, up, 20.0 * M_PI / 180, 1.0);
    sums st;
    gj_film *film = render_sky(&s, &cam, W, W, 64, 2, sky, lambda, &st);
    float sunf[3];
    gj_sky_sun_direction(sky[0], sky[1], sunf);
    double sun[3] = { sunf[0], sunf[1], sunf[2] };
    float beta = gj_sky_angstrom_beta(sky[2]), m0 = gj_sky_air_mass(sunf[1]);
    double e_sky = 0;
    const int NM = 2000, NP = 1000;
    for (int i = 0; i < NM; i++) {
        double mu = (i + 0.5) / NM, st_ = sqrt(1 - mu * mu);
        for (int j = 0; j < NP; j++) {
            double ph = 2 * M_PI * (j + 0.5) / NP, d[3] = { st_ * cos(ph), mu, st_ * sin(ph) };
            e_sky += gj_sky_relative_radiance(beta, m0, (float)mu, (float)v_dot(d, sun), lambda) * mu;
        }
    }
    e_sky *= 2 * M_PI / ((double)NM * NP);
    double e_sun = gj_sky_sun_transmittance(beta, m0, lambda) * sunf[1];
    size_t nd;
    const float *d65 = gj_d65_table(&nd);
    double scale = sky[3] * d65[(int)((lambda - 360) / 5)] * 0.010101273599490354;
    double want = scale * (e_sun + e_sky) / M_PI;
    double sum = 0, sq = 0;
    long n = 0;
    for (int p = 0; p < W * W; p++) {
        sum += st.s[0][p];
        sq += st.s0sq[p];
        n += st.n[p];
    }
    double mean = sum / n, se = sqrt(fmax(sq / n - mean * mean, 0) / n);
    printf("  ground: %.5f +- %.5f (1 s.e.), expected %.5f (sun %.5f, sky %.5f of it); %+.2f s.e.\n", mean, se, want,
           scale * e_sun / M_PI, scale * e_sky / M_PI, (mean - want) / se);
    assert_true(fabs(mean - want) < 4 * se + 1e-4 * want);
    /* a bare Lambertian surface depolarizes: no polarization left */
    double s1 = 0, s2 = 0;
    for (int p = 0; p < W * W; p++) { s1 += st.s[1][p]; s2 += st.s[2][p]; }
    assert_true(fabs(s1) < 1e-6 * sum && fabs(s2) < 1e-6 * sum);
    sums_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&s);
}

/* The sky seen through an ideal linear polarizer sheet (camera looking up, the sheet 0.5 m
 * above it filling the view, pass axis world x, then world z): S0 = a^T C_e a, a the pass
 * axis made transverse to the ray (the sheet's off-axis rule, kernels/optics/elements.h),
 * i.e. L ((1 - D)/2 + D (e.a)^2): the sky's coherency through a Jones matrix T != I at the
 * miss (gj_coherency_anchor). (Off axis the two projected pass axes are not orthogonal: the
 * two images do not add up to the sky's S0.) */
static void test_through_polarizer(void **state)
{
    (void)state;
    const int W = 32;
    const float lambda = 600.0f, sky[4] = { 30.0f, 20.0f, 1.5f, 3.14159265f };   /* the sun outside the view */
    float sunf[3];
    gj_sky_sun_direction(sky[0], sky[1], sunf);
    double sun[3] = { sunf[0], sunf[1], sunf[2] };
    double beta = gj_sky_angstrom_beta(sky[2]), m0 = gj_sky_air_mass(sunf[1]), dmax = dmax_ref(lambda, sky[2]);
    const double o[3] = { 0, 0, 0 }, right[3] = { 1, 0, 0 }, up[3] = { 0, 0, 1 };   /* looking up */
    gj_camera cam = camera(o, right, up, M_PI / 2, 1.0);
    double *total = calloc((size_t)W * W, sizeof(double));
    double worst = 0;
    for (int k = 0; k < 2; k++) {
        double ax[3] = { k == 0, 0, k == 1 };
        gj_scene s;
        make_scene(&s, 0);
        s.materials = realloc(s.materials, 2 * sizeof(gj_material));
        gj_material m = gj_test_lambert(0.0f);
        m.optics.flags = GJ_OPTICS_ELEMENT;
        m.optics.element.type = GJ_ELEMENT_LINEAR_POLARIZER;
        for (int j = 0; j < 3; j++) m.optics.element.axis[j] = (float)ax[j];
        m.optics.element.t_pass = 1.0f;
        m.optics.element.t_block = 0.0f;
        m.double_sided = 1;
        s.materials[1] = m;
        s.num_materials = 2;
        const double a[3][3] = { { -3, 0.5, -3 }, { 3, 0.5, -3 }, { 3, 0.5, 3 } };
        const double b[3][3] = { { -3, 0.5, -3 }, { 3, 0.5, 3 }, { -3, 0.5, 3 } };
        add_tri(&s, a, 1);
        add_tri(&s, b, 1);
        gj_scene_compute_bounds(&s);
        sums st;
        gj_film *film = render_sky(&s, &cam, W, W, 64, 8, sky, lambda, &st);
        size_t nd;
        const float *d65 = gj_d65_table(&nd);
        double scale = sky[3] * d65[(int)((lambda - 360) / 5)] * 0.010101273599490354;
        for (int y = 0; y < W; y++)
            for (int x = 0; x < W; x++) {
                double want = 0;
                for (int j = 0; j < 16; j++)
                    for (int i = 0; i < 16; i++) {
                        double d[3], e[3], pa[3];
                        ray_dir(&cam, W, W, x + (i + 0.5) / 16, y + (j + 0.5) / 16, d);
                        double cg = v_dot(d, sun);
                        double L = gj_sky_relative_radiance((float)beta, (float)m0, (float)d[1], (float)cg, lambda);
                        double D = dmax * (1 - cg * cg) / (1 + cg * cg);
                        v_cross(d, sun, e);
                        v_norm(e);
                        double ad = v_dot(ax, d);
                        for (int q = 0; q < 3; q++) pa[q] = ax[q] - ad * d[q];
                        v_norm(pa);
                        double ea = v_dot(e, pa);
                        want += L * ((1 - D) / 2 + D * ea * ea) / 256;
                    }
                int p = y * W + x;
                double got = st.s[0][p] / st.n[p] / scale;
                total[p] += got;
                double rel = fabs(got / want - 1);
                if (rel > worst) worst = rel;
            }
        sums_free(&st);
        gj_film_destroy(film);
        gj_scene_free(&s);
    }
    free(total);
    printf("  through a polarizer (axis x, then z): S0 / a^T C a - 1 at most %.2e\n", worst);
    /* what is left is the 64-sample Sobol estimate of each pixel's integral (the intensity
     * changes by a few % across a pixel of ~3 degrees): 1.8e-3 at 16 spp, 2.3e-4 at 64 */
    assert_true(worst < 1e-3);
}

/* A white Lambertian ground under an ideal linear polarizer sheet (pass axis x, 400 m wide at
 * 2 m: the ground sees the sky through it; max depth 4 lets the shadow ray cross it): the
 * radiance is (E_sun/2 cos + E_sky,filtered)/pi, E_sky,filtered = the sky's L ((1 - D)/2 +
 * D (e.a)^2) cos over the hemisphere (unfiltered where a ray from the centre passes beside
 * the sheet). Checks the shadow stage's walk with the sky's coherency (J_sh C_e J_sh^H) and a
 * miss through the sheet after a depolarizing vertex. */
static void test_ground_under_polarizer(void **state)
{
    (void)state;
    const int W = 16;
    const float lambda = 450.0f, sky[4] = { 40.0f, 30.0f, 1.0f, 2.0f };
    gj_scene s;
    make_scene(&s, 1);
    s.materials = realloc(s.materials, 2 * sizeof(gj_material));
    gj_material m = gj_test_lambert(0.0f);
    m.optics.flags = GJ_OPTICS_ELEMENT;
    m.optics.element.type = GJ_ELEMENT_LINEAR_POLARIZER;
    m.optics.element.axis[0] = 1.0f;
    m.optics.element.t_pass = 1.0f;
    m.optics.element.t_block = 0.0f;
    m.double_sided = 1;
    s.materials[1] = m;
    s.num_materials = 2;
    const double a[3][3] = { { -200, 2, -200 }, { 200, 2, -200 }, { 200, 2, 200 } };
    const double b[3][3] = { { -200, 2, -200 }, { 200, 2, 200 }, { -200, 2, 200 } };
    add_tri(&s, a, 1);
    add_tri(&s, b, 1);
    gj_scene_compute_bounds(&s);
    const double o[3] = { 0, 1, 0 }, right[3] = { 1, 0, 0 }, up[3] = { 0, 0, -1 };   /* looking down */
    gj_camera cam = camera(o, right, up, 20.0 * M_PI / 180, 1.0);
    sums st;
    gj_film *film = render_sky(&s, &cam, W, W, 256, 4, sky, lambda, &st);
    float sunf[3];
    gj_sky_sun_direction(sky[0], sky[1], sunf);
    double sun[3] = { sunf[0], sunf[1], sunf[2] };
    float beta = gj_sky_angstrom_beta(sky[2]), m0 = gj_sky_air_mass(sunf[1]);
    double dmax = dmax_ref(lambda, sky[2]), e_sky = 0, e_unpol = 0;
    const int NM = 2000, NP = 1000;
    for (int i = 0; i < NM; i++) {
        double mu = (i + 0.5) / NM, st_ = sqrt(1 - mu * mu);
        for (int j = 0; j < NP; j++) {
            double ph = 2 * M_PI * (j + 0.5) / NP, d[3] = { st_ * cos(ph), mu, st_ * sin(ph) };
            double cg = v_dot(d, sun);
            double L = gj_sky_relative_radiance(beta, m0, (float)mu, (float)cg, lambda), f = 1;
            double t = 2 / mu;   /* to the sheet's plane */
            if (fabs(t * d[0]) < 200 && fabs(t * d[2]) < 200) {
                double D = dmax * (1 - cg * cg) / (1 + cg * cg), e[3], pa[3] = { 1 - d[0] * d[0], -d[0] * d[1], -d[0] * d[2] };
                v_cross(d, sun, e);
                v_norm(e);
                v_norm(pa);
                double ea = v_dot(e, pa);
                f = (1 - D) / 2 + D * ea * ea;
            }
            e_sky += L * f * mu;
            e_unpol += L * (f < 1 ? 0.5 : 1) * mu;
        }
    }
    e_sky *= 2 * M_PI / ((double)NM * NP);
    e_unpol *= 2 * M_PI / ((double)NM * NP);
    double e_sun = 0.5 * gj_sky_sun_transmittance(beta, m0, lambda) * sunf[1];
    size_t nd;
    const float *d65 = gj_d65_table(&nd);
    double scale = sky[3] * d65[(int)((lambda - 360) / 5)] * 0.010101273599490354;
    double want = scale * (e_sun + e_sky) / M_PI;
    double sum = 0, sq = 0;
    long n = 0;
    for (int p = 0; p < W * W; p++) {
        sum += st.s[0][p];
        sq += st.s0sq[p];
        n += st.n[p];
    }
    double mean = sum / n, se = sqrt(fmax(sq / n - mean * mean, 0) / n);
    printf("  ground under a polarizer: %.5f +- %.5f (1 s.e.), expected %.5f (sun %.5f, sky %.5f); %+.2f s.e.\n", mean,
           se, want, scale * e_sun / M_PI, scale * e_sky / M_PI, (mean - want) / se);
    assert_true(fabs(mean - want) < 4 * se + 1e-4 * want);
    /* the test sees the sky's polarization: an unpolarized sky would give this */
    double unpol = scale * (e_sun + e_unpol) / M_PI;
    printf("  (with an unpolarized sky: %.5f, %+.1f s.e. away)\n", unpol, (unpol - want) / se);
    assert_true(fabs(unpol - want) > 8 * se);
    sums_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&s);
}

/* Mean Stokes vector (S0, S1, S2 and their standard errors) of a black glossy dielectric
 * ground (glTF's coat, ior 1.5, roughness `rough`) seen at 60 degrees from the normal, direct
 * light only; nee_only: the program built with GJ_SKY_NEE_ONLY (the sky by next-event
 * estimation alone). */
static void glossy_ground(float rough, int nee_only, double mean[3], double se[3])
{
    const int W = 16;
    const float lambda = 550.0f, sky[4] = { 35.0f, 180.0f, 2.0f, 2.0f };   /* the sun behind the camera */
    gj_scene s;
    make_scene(&s, 1);
    s.materials[0].specular = 1.0f;
    s.materials[0].roughness = rough;
    s.materials[0].base_color[0] = s.materials[0].base_color[1] = s.materials[0].base_color[2] = 0.0f;
    /* looking down -z at 30 degrees below the horizon */
    const double o[3] = { 0, 1, 3 }, right[3] = { 1, 0, 0 }, up[3] = { 0, 0.8660254037844386, -0.5 };
    gj_camera cam = camera(o, right, up, 10.0 * M_PI / 180, 1.0);
    sums st;
    g_cl_options = nee_only ? "-DGJ_SKY_NEE_ONLY" : NULL;
    gj_film *film = render_sky(&s, &cam, W, W, 256, 2, sky, lambda, &st);
    g_cl_options = NULL;
    double sum[3] = { 0, 0, 0 }, sq = 0;
    long n = 0;
    for (int p = 0; p < W * W; p++) {
        for (int j = 0; j < 3; j++) sum[j] += st.s[j][p];
        sq += st.s0sq[p];
        n += st.n[p];
    }
    /* S1, S2's standard errors bounded by S0's spread (|S1|, |S2| <= S0 in every sample) */
    for (int j = 0; j < 3; j++) {
        mean[j] = sum[j] / n;
        se[j] = sqrt(fmax(sq / n - (sum[0] / n) * (sum[0] / n), 0) / n);
    }
    sums_free(&st);
    gj_film_destroy(film);
    gj_scene_free(&s);
}

/* The glossy (Jones) lobe's light from the polarized sky by two estimators: MIS of next-event
 * estimation and BSDF rays (the BSDF rays take most of it at this roughness: their misses
 * apply T J C_e J^H T^H), and next-event estimation alone (the shadow stage's M C_e M^H,
 * M = T J in sh_M): the means must agree. The sky's light is polarized here (E horizontal,
 * s-polarized for the ground), so a shadow stage using C = P/2 fails it. */
static void test_glossy_nee_only(void **state)
{
    (void)state;
    const float roughs[2] = { 0.3f, 0.6f };
    for (int r = 0; r < 2; r++) {
        double a[3], sa[3], b[3], sb[3];
        glossy_ground(roughs[r], 0, a, sa);
        glossy_ground(roughs[r], 1, b, sb);
        for (int j = 0; j < 2; j++) {
            double z = (a[j] - b[j]) / sqrt(sa[j] * sa[j] + sb[j] * sb[j]);
            printf("  glossy ground (roughness %.1f) S%d: MIS %.6f +- %.6f, sky by NEE alone %.6f +- %.6f: %+.2f s.e.\n",
                   roughs[r], j, a[j], sa[j], b[j], sb[j], z);
            assert_true(fabs(z) < 4.5);
        }
        assert_true(fabs(a[1]) > 0.05 * a[0]);   /* the light reflected is polarized */
    }
}

static void test_bad_options(void **state)
{
    (void)state;
    char render[1024], dir[] = "/tmp/gjpt-sky-XXXXXX", scene[1024], out[1200];
    const char *r = getenv("GJPT_RENDER");
    snprintf(render, sizeof render, "%s", r ? r : GJPT_SOURCE_DIR "/build/render");
    assert_non_null(mkdtemp(dir));
    snprintf(scene, sizeof scene, "%s/scenes/sky_spheres.gltf", GJPT_SOURCE_DIR);
    snprintf(out, sizeof out, "%s/x.exr", dir);
    const struct { const char *v, *extra, *needle; } cases[] = {
        { "abc", NULL, "is not ELEVATION,AZIMUTH" },
        { "30", NULL, "is not ELEVATION,AZIMUTH" },
        { "30,0,2,3,4", NULL, "is not ELEVATION,AZIMUTH" },
        { "30;0", NULL, "is not ELEVATION,AZIMUTH" },
        { "95,0", NULL, "elevation 95 is not in [0, 90]" },
        { "-5,0", NULL, "elevation -5 is not in [0, 90]" },
        { "30,400", NULL, "azimuth 400" },
        { "30,0,0.5", NULL, "turbidity 0.5 is not in [1, 20]" },
        { "30,0,2,-1", NULL, "illuminance -1" },
        { "30,0,nan", NULL, "not a finite number" },
        { "30,0", "--env-color", "--sky excludes --env" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *args[] = { scene, "-o", out, "--sky", cases[i].v, cases[i].extra, cases[i].extra ? "1,1,1" : NULL,
                               NULL };
        char *err = NULL;
        int rc = gj_test_run_child(render, dir, args, &err, 0, 0);
        if (rc != 1 || !strstr(err, cases[i].needle))
            fprintf(stderr, "--sky %s: exit %d, stderr:\n%s\n", cases[i].v, rc, err);
        assert_int_equal(rc, 1);
        assert_non_null(strstr(err, cases[i].needle));
        free(err);
    }
    gj_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dmax),
        cmocka_unit_test(test_bad_options),
        cmocka_unit_test(test_aolp_pattern),
        cmocka_unit_test(test_dolp_great_circle),
        cmocka_unit_test(test_sky_colour),
        cmocka_unit_test(test_ground_irradiance),
        cmocka_unit_test(test_through_polarizer),
        cmocka_unit_test(test_ground_under_polarizer),
        cmocka_unit_test(test_glossy_nee_only),
    };
    return cmocka_run_group_tests_name("cl_sky", tests, gj_test_cl_setup, gj_test_cl_teardown);
}
