/* Shadow rays through the medium boundaries a straight ray crosses (kernels/media/shadow_crossing.h,
 * kernels/stages/shadow.cl): a floor (Lambert 0.8) lit by a small emitter at z = 1 facing it,
 * the emitter inside media of index 1 without scattering, in the arrangements the shadow walk
 * blocked before (only one medium entered beyond the path's stack, no false interface):
 *  - two nested index-1 boxes around the lamp (two media entered along the shadow ray);
 *  - two overlapping index-1 boxes, the lamp in the upper one only: the shadow ray from the
 *    floor enters the lower, then the upper (the top of the stack, render/medium_stack.h), then
 *    leaves the lower, which is not the top: a false interface.
 * Each renders the bare scene's mean within 4 standard errors, with the bare scene's per-sample
 * variance (within 20%: next-event estimation reaches the lamp; BSDF sampling alone, as through
 * a box of index 1.0001, has several times that variance). Where the blocked shadow ray was
 * MIS-weighted as if it had passed, the mean fell below the bare scene's (a bias, not noise).
 * With absorption in the overlapping boxes, a floor under them lit by a directional light
 * straight down, seen straight down: its radiance in closed form (the attenuation of the
 * segments along the shadow ray through the false interface, the overlap counted once), in the
 * polarized and the scalar build.
 * And light leaving an absorbing medium through an oblique boundary (kernels/optics/fresnel.h
 * gj_kz): an emitter seen through an absorbing glass slab against the incoherent slab formula.
 * Every path at 550 nm.
 * Per-sample values divided by the white emission spectrum there. */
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

/* An isotropic medium of index n and absorption index kappa, no scattering. */
static gj_material m_medium(double n, double kappa)
{
    gj_material m = gj_test_lambert(0.0f);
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
    return m;
}

/* ---- per-pixel statistics ----------------------------------------------------------------- */

#define W 16
typedef struct stats {
    double s[W * W], sq[W * W];
    uint32_t n[W * W];
    float le_f, le_c[3];
    int bad;
} stats;

static void on_samples(const gj_spectral_sample *smp, size_t n, void *user)
{
    stats *st = user;
    for (size_t i = 0; i < n; i++) {
        uint32_t p = smp[i].pixel;
        if (p >= W * W || !isfinite(smp[i].stokes[0])) { st->bad++; continue; }
        double v = smp[i].stokes[0] / gj_emission_eval(st->le_f, st->le_c, smp[i].lambda);
        st->s[p] += v;
        st->sq[p] += v * v;
        st->n[p]++;
    }
}

enum { BARE, NESTED, OVERLAP };

/* The floor z = 0 (|x|, |y| < 1.2), the emitter (0.6 x 0.6, centre (0.6, 0, 1), facing -z);
 * arrangement: BARE, NESTED (boxes [0, 1.2] x [-0.6, 0.6] x [0.5, 1.5] around
 * [0.1, 1.1] x [-0.5, 0.5] x [0.7, 1.3]) or OVERLAP (lower [-0.1, 1.3] x [-0.7, 0.7] x [0.2, 0.8],
 * upper [0, 1.2] x [-0.6, 0.6] x [0.5, 1.5]: the lamp in the upper only), of index n, absorption
 * index kappa. Returns the image mean, its standard error and the mean per-sample variance. */
static double lamp(int arrangement, double n, double kappa, double *se, double *var)
{
    gj_test_builder b;
    memset(&b, 0, sizeof(b));
    snprintf(b.s.path, sizeof(b.s.path), "<lamp in media %d, n %g>", arrangement, n);
    gj_material fl = gj_test_lambert(0.8f), em = gj_test_lambert(0.0f);
    em.emissive[0] = em.emissive[1] = em.emissive[2] = 1.0f;
    int mf = gj_tb_material(&b, &fl), me = gj_tb_material(&b, &em);
    double c0[3] = { 0, 0, 0 }, u[3] = { 1.2, 0, 0 }, v[3] = { 0, 1.2, 0 };
    double ce[3] = { 0.6, 0, 1 }, ue[3] = { 0.3, 0, 0 }, ve[3] = { 0, -0.3, 0 };
    gj_tb_quad(&b, c0, u, v, mf);
    gj_tb_quad(&b, ce, ue, ve, me);
    if (arrangement != BARE) {
        gj_material ma = m_medium(n, kappa), mb = m_medium(n, kappa);
        int ia = gj_tb_material(&b, &ma), ib = gj_tb_material(&b, &mb);
        double olo[3] = { 0.0, -0.6, 0.5 }, ohi[3] = { 1.2, 0.6, 1.5 };
        double ilo[3] = { 0.1, -0.5, 0.7 }, ihi[3] = { 1.1, 0.5, 1.3 };
        double llo[3] = { -0.1, -0.7, 0.2 }, lhi[3] = { 1.3, 0.7, 0.8 };
        gj_tb_box(&b, olo, ohi, ia);
        if (arrangement == NESTED) gj_tb_box(&b, ilo, ihi, ib);
        else gj_tb_box(&b, llo, lhi, ib);
    }
    gj_scene_compute_bounds(&b.s);
    gj_scene_update_emissive(&b.s);
    gj_camera cam;
    memset(&cam, 0, sizeof(cam));
    for (int k = 0; k < 16; k++) cam.to_world[k] = (k % 5 == 0) ? 1.0f : 0.0f;
    cam.to_world[14] = 5.0f;   /* above the floor looking down -z */
    cam.yfov = 0.5f;
    cam.aspect = 1.0f;
    static stats st;
    memset(&st, 0, sizeof(st));
    float white[3] = { 1.0f, 1.0f, 1.0f };
    assert_int_equal(gj_emission_params(white, &st.le_f, st.le_c), 0);
    gj_render_options o = gj_test_render_options(W, W, 128, 16, &cam);
    o.fixed_lambda = 550.0f;
    o.on_samples = on_samples;
    o.user = &st;
    char err[1024] = "";
    gj_film *film = gj_film_create(W, W, err, sizeof(err));
    assert_non_null(film);
    gj_render_stats rs;
    int rc = gj_render(&g_cl, &b.s, &o, film, &rs, NULL, err, sizeof(err));
    if (rc) fprintf(stderr, "render %s failed: %s\n", b.s.path, err);
    assert_int_equal(rc, 0);
    assert_int_equal(st.bad, 0);
    double m = 0.0, vs = 0.0, vm = 0.0;
    for (int p = 0; p < W * W; p++) {
        double np = st.n[p], mp = st.s[p] / np, vp = fmax(st.sq[p] / np - mp * mp, 0.0);
        m += mp / (W * W);
        vs += vp / np / ((double)W * W * W * W);
        vm += vp / (W * W);
    }
    *se = sqrt(vs);
    *var = vm;
    gj_film_destroy(film);
    gj_scene_free(&b.s);
    return m;
}

static double g_bare, g_se_bare, g_var_bare;

static void check_like_bare(int arrangement, const char *name)
{
    double se, var, ref_se, ref_var;
    double m = lamp(arrangement, 1.0, 0.0, &se, &var);
    double ref = lamp(arrangement, 1.0001, 0.0, &ref_se, &ref_var);
    double s = sqrt(se * se + g_se_bare * g_se_bare);
    printf("  %s: %.5f +- %.5f (bare %.5f, %+.1f se), per-sample variance %.3g (bare %.3g; at index 1.0001, BSDF "
           "sampling only: %.5f +- %.5f, variance %.3g)\n",
           name, m, se, g_bare, (m - g_bare) / s, var, g_var_bare, ref, ref_se, ref_var);
    assert_true(fabs(m - g_bare) < 4.0 * s);
    assert_true(var < 1.2 * g_var_bare && var > g_var_bare / 1.2);
    assert_true(var < 0.5 * ref_var);
}

static void test_bare(void **state)
{
    (void)state;
    g_bare = lamp(BARE, 1.0, 0.0, &g_se_bare, &g_var_bare);
    printf("  bare lamp: %.5f +- %.5f, per-sample variance %.3g\n", g_bare, g_se_bare, g_var_bare);
    assert_true(g_bare > 0.01);
}

static void test_nested_index_matched(void **state) { (void)state; check_like_bare(NESTED, "nested index-1 boxes"); }

static void test_false_interface(void **state) { (void)state; check_like_bare(OVERLAP, "overlapping index-1 boxes"); }

/* The absorbing case, in closed form: the floor under the overlapping boxes (absorption index
 * kappa: sigma_a = 4 pi kappa / lambda = 1.5 / m at 550 nm, both), lit by a 1-lux directional
 * light straight down and seen straight down (0.02 rad field at the floor's point (0.6, 0, 0)):
 * the shadow ray enters the lower box (z 0.2), the upper (0.5), leaves the lower (0.8: the
 * false interface) and the upper (1.5); the camera ray the same way down. Radiance
 * 0.8/pi exp(-2 sigma_a 1.3): the union's 1.3 m each way, the overlap counted once (both boxes'
 * lengths, 1.6 m, would give 0.41 of it). Before, the false interface blocked the shadow ray: 0. */
/* The floor's radiance (mean and standard error) with (boxes) or without the boxes. */
static double sun_floor(int boxes, double kappa, int no_pol, double *se)
{
    gj_test_builder b;
    memset(&b, 0, sizeof(b));
    snprintf(b.s.path, sizeof(b.s.path), "<floor under absorbing overlapping boxes %d>", boxes);
    gj_material fl = gj_test_lambert(0.8f), ma = m_medium(1.0, kappa), mb = m_medium(1.0, kappa);
    int mf = gj_tb_material(&b, &fl), ia = gj_tb_material(&b, &ma), ib = gj_tb_material(&b, &mb);
    double c0[3] = { 0, 0, 0 }, u[3] = { 3, 0, 0 }, v[3] = { 0, 3, 0 };
    gj_tb_quad(&b, c0, u, v, mf);
    if (boxes) {
        double ulo[3] = { 0.0, -0.6, 0.5 }, uhi[3] = { 1.2, 0.6, 1.5 };
        double llo[3] = { -0.1, -0.7, 0.2 }, lhi[3] = { 1.3, 0.7, 0.8 };
        gj_tb_box(&b, ulo, uhi, ia);
        gj_tb_box(&b, llo, lhi, ib);
    }
    b.s.lights = calloc(1, sizeof(gj_light));
    b.s.num_lights = 1;
    b.s.lights[0].type = GJ_LIGHT_DIRECTIONAL;
    b.s.lights[0].color[0] = b.s.lights[0].color[1] = b.s.lights[0].color[2] = 1.0f;
    b.s.lights[0].intensity = 1.0f;
    b.s.lights[0].direction[2] = -1.0f;
    gj_scene_compute_bounds(&b.s);
    gj_scene_update_emissive(&b.s);
    gj_camera cam;
    memset(&cam, 0, sizeof(cam));
    for (int k = 0; k < 16; k++) cam.to_world[k] = (k % 5 == 0) ? 1.0f : 0.0f;
    cam.to_world[12] = 0.6f;
    cam.to_world[14] = 5.0f;
    cam.yfov = 0.004f;
    cam.aspect = 1.0f;
    static stats st;
    memset(&st, 0, sizeof(st));
    float white[3] = { 1.0f, 1.0f, 1.0f };
    assert_int_equal(gj_emission_params(white, &st.le_f, st.le_c), 0);
    gj_render_options o = gj_test_render_options(W, W, 16, 16, &cam);
    o.no_polarization = no_pol;
    o.fixed_lambda = 550.0f;
    o.on_samples = on_samples;
    o.user = &st;
    char err[1024] = "";
    gj_film *film = gj_film_create(W, W, err, sizeof(err));
    assert_non_null(film);
    gj_render_stats rs;
    int rc = gj_render(&g_cl, &b.s, &o, film, &rs, NULL, err, sizeof(err));
    if (rc) fprintf(stderr, "render %s failed: %s\n", b.s.path, err);
    assert_int_equal(rc, 0);
    assert_int_equal(st.bad, 0);
    double sum = 0.0, sq = 0.0, cnt = 0.0;
    for (int p = 0; p < W * W; p++) {
        sum += st.s[p];
        sq += st.sq[p];
        cnt += st.n[p];
    }
    double m = sum / cnt;
    *se = sqrt(fmax(sq / cnt - m * m, 0.0) / cnt);
    gj_film_destroy(film);
    gj_scene_free(&b.s);
    return m;
}

static void test_false_interface_absorbing(void **state)
{
    (void)state;
    const double sigma_a = 1.5, kappa = sigma_a * 550e-9 / (4.0 * M_PI);
    const double want = exp(-2.0 * sigma_a * 1.3);
    for (int no_pol = 0; no_pol <= 1; no_pol++) {   /* and the scalar build (GJ_NO_POLARIZATION) */
        double se0, se1;
        double bare = sun_floor(0, kappa, no_pol, &se0), boxed = sun_floor(1, kappa, no_pol, &se1);
        double got = boxed / bare;
        double se = got * sqrt((se0 / bare) * (se0 / bare) + (se1 / boxed) * (se1 / boxed));
        printf("  absorbing overlapping boxes, sun straight down%s: floor %.6f, bare floor %.6f (0.8/pi %.6f: the "
               "uplifted grey), ratio %.6f +- %.1e (exp(-2 sigma_a 1.3) = %.6f, relative %+.1e)\n",
               no_pol ? " (scalar build)" : "", boxed, bare, 0.8 / M_PI, got, se, want, got / want - 1.0);
        /* every sample is the same deterministic product (the Lambert lobe's NEE at one point,
         * the float32 segment matrices: exp of -3.9 to a few 1e-6): 1e-4 */
        assert_true(fabs(got / want - 1.0) < 1e-4 + 4.0 * se / want);
    }
}

/* Light leaving an absorbing medium through an oblique boundary (kernels/optics/fresnel.h
 * gj_kz): an emitter (z = 0, radiance 1) seen at 45 degrees through a slab of n 1.5 with
 * absorption index kappa (sigma_a 0.75/m at 550 nm), z in [0.5, 0.9]. The slab's transmittance,
 * incoherent over its internal reflections, per polarization (R the Fresnel reflectance at 45
 * degrees, the same from inside at the refracted angle; a = sigma_a d / cos theta_t):
 * T = (1 - R)^2 e^-a / (1 - R^2 e^-2a); the unpolarized emitter gives (T_s + T_p)/2. Before,
 * the reverse interface (the light from the absorbing slab into air) took the root of
 * kz = sqrt(1 - n^2 sin^2) with a negative real part (its imaginary part, ~1e-8 from kappa, is
 * negative), so T_s, T_p < 0: no light came out (0). */
static void test_absorbing_slab_oblique(void **state)
{
    (void)state;
    const double sigma_a = 0.75, d = 0.4, n = 1.5, kappa = sigma_a * 550e-9 / (4.0 * M_PI);
    gj_test_builder b;
    memset(&b, 0, sizeof(b));
    snprintf(b.s.path, sizeof(b.s.path), "<emitter under an absorbing slab>");
    gj_material em = gj_test_lambert(0.0f), md = m_medium(n, kappa);
    em.emissive[0] = em.emissive[1] = em.emissive[2] = 1.0f;
    int me = gj_tb_material(&b, &em), mm = gj_tb_material(&b, &md);
    double c0[3] = { 0, 0, 0 }, u[3] = { 20, 0, 0 }, v[3] = { 0, 20, 0 };
    gj_tb_quad(&b, c0, u, v, me);
    double lo[3] = { -10, -10, 0.5 }, hi[3] = { 10, 10, 0.5 + d };
    gj_tb_box(&b, lo, hi, mm);
    gj_scene_compute_bounds(&b.s);
    gj_scene_update_emissive(&b.s);
    /* camera at (-3, 0, 3.9) looking along (1, 0, -1)/sqrt2 (45 degrees), up +y */
    gj_camera cam;
    memset(&cam, 0, sizeof(cam));
    const double h = sqrt(0.5);
    const float right[3] = { (float)h, 0, (float)h }, up[3] = { 0, 1, 0 }, back[3] = { (float)-h, 0, (float)h };
    for (int k = 0; k < 3; k++) {
        cam.to_world[k] = right[k];
        cam.to_world[4 + k] = up[k];
        cam.to_world[8 + k] = back[k];
    }
    cam.to_world[12] = -3.0f;
    cam.to_world[14] = 3.9f;
    cam.to_world[15] = 1.0f;
    cam.yfov = 0.02f;
    cam.aspect = 1.0f;
    static stats st;
    memset(&st, 0, sizeof(st));
    float white[3] = { 1.0f, 1.0f, 1.0f };
    assert_int_equal(gj_emission_params(white, &st.le_f, st.le_c), 0);
    gj_render_options o = gj_test_render_options(W, W, 64, 32, &cam);
    o.rr_depth = 64;   /* no roulette: the internal reflections' weights stay 1 */
    o.fixed_lambda = 550.0f;
    o.on_samples = on_samples;
    o.user = &st;
    char err[1024] = "";
    gj_film *film = gj_film_create(W, W, err, sizeof(err));
    assert_non_null(film);
    gj_render_stats rs;
    int rc = gj_render(&g_cl, &b.s, &o, film, &rs, NULL, err, sizeof(err));
    if (rc) fprintf(stderr, "render %s failed: %s\n", b.s.path, err);
    assert_int_equal(rc, 0);
    assert_int_equal(st.bad, 0);
    double sum = 0.0, sq = 0.0, cnt = 0.0;
    for (int p = 0; p < W * W; p++) {
        sum += st.s[p];
        sq += st.sq[p];
        cnt += st.n[p];
    }
    double m = sum / cnt, se = sqrt(fmax(sq / cnt - m * m, 0.0) / cnt);
    double ci = h, si = h, st_ = si / n, ct = sqrt(1.0 - st_ * st_);
    double rs_ = (ci - n * ct) / (ci + n * ct), rp_ = (n * ci - ct) / (n * ci + ct);
    double a = sigma_a * d / ct, e = exp(-a), want = 0.0, lossless = 0.0;
    const double R[2] = { rs_ * rs_, rp_ * rp_ };
    for (int k = 0; k < 2; k++) {
        want += 0.5 * (1 - R[k]) * (1 - R[k]) * e / (1 - R[k] * R[k] * e * e);
        lossless += 0.5 * (1 - R[k]) / (1 + R[k]);
    }
    printf("  emitter through an absorbing slab (n 1.5, sigma_a 0.75/m) at 45 degrees: %.5f +- %.5f (closed form "
           "%.5f, %+.1f se; lossless %.5f)\n",
           m, se, want, (m - want) / se, lossless);
    gj_film_destroy(film);
    gj_scene_free(&b.s);
    assert_true(fabs(m - want) < 4.0 * se + 1e-5);
}

int main(void)
{

    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bare),
        cmocka_unit_test(test_nested_index_matched),
        cmocka_unit_test(test_false_interface),
        cmocka_unit_test(test_false_interface_absorbing),
        cmocka_unit_test(test_absorbing_slab_oblique),
    };
    return cmocka_run_group_tests_name("cl_media_shadow", tests, gj_test_cl_setup, gj_test_cl_teardown);
}
