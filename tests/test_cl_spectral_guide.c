/* The guided wavelength pdf (--spectral-guide: kernels/spectral/wavelength_guide.h, the guide
 * from a pilot render, host/film/spectral_guide.c) leaves the estimator unbiased and the
 * render deterministic:
 *  - on the Cornell box of tests/data/render (saturated red and green walls), and with every
 *    material a rough metal, the image mean and the mean of each quadrant, per channel, with
 *    the guide on agree with those with it off within 5 sigma (sigma from two seeds of each;
 *    every pixel has its own scrambles, so the pixels' errors are independent);
 *  - a white furnace (a Lambertian box of albedo 1 in a uniform white environment: every
 *    path's S0 is the environment's Le(lambda) before the guide's weight p0 / p) stays white:
 *    the image mean within 1% per channel (the test_cl_render.c furnace bound), the mean of
 *    the samples' S0 / Le (the weights' mean, 1 in expectation) within 1%, none above 1/alpha;
 *  - the guide depends on the seed and options only: samples 64..127 rendered alone
 *    (first_sample 64, as --samples 64:128 or a resume) and added to a film of samples
 *    0..63 give the film of one 128-spp render bit for bit.
 * The per-sample noise is printed (bench/chroma.md has the measured figures), not asserted. */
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
#include "common/gltf_writer.h"
#include "common/test_util.h"
#include "film/film.h"
#include "render/render.h"
#include "scene/scene.h"
#include "spectral/spectrum.h"

enum { W = 32, H = 32, SPP = 128, NPIX = W * H };

static int g_rr_depth = 1;   /* the renderer's default; the furnace sets 5 */

static void render_into(const gj_scene *s, gj_film *film, int guide, unsigned seed, unsigned first, int spp,
                        const gj_env_options *env, void (*cb)(const gj_spectral_sample *, size_t, void *), void *user)
{
    gj_render_options o;
    gj_render_options_default(&o);
    o.width = W;
    o.height = H;
    o.spp = spp;
    o.first_sample = first;
    o.camera = &s->cameras[0];
    o.seed = seed;
    o.rr_depth = g_rr_depth;
    o.spectral_guide = guide;
    if (env) o.env = *env;
    o.on_samples = cb;
    o.user = user;
    char err[512] = "";
    gj_render_stats st;
    int rc = gj_render(&g_cl, s, &o, film, &st, NULL, err, sizeof err);
    if (rc) fprintf(stderr, "render failed: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal(st.spp_done, spp);
    assert_int_equal((int)st.nonfinite, 0);
}

static void render(const gj_scene *s, int guide, unsigned seed, float *rgb)
{
    char err[256];
    gj_film *film = gj_film_create(W, H, err, sizeof err);
    assert_non_null(film);
    render_into(s, film, guide, seed, 0, SPP, NULL, NULL, NULL);
    gj_film_resolve_rgb(film, rgb);
    gj_film_destroy(film);
}

static void compare(const char *what, const gj_scene *s)
{
    static float img[2][2][NPIX * 3]; /* [guide off, on][seed] */
    for (int j = 0; j < 2; j++)
        for (int k = 0; k < 2; k++) render(s, j, 11u + (unsigned)k, img[j][k]);
    double var_pix[2] = { 0, 0 }, var_chroma[2] = { 0, 0 };
    for (int j = 0; j < 2; j++)
        for (int p = 0; p < NPIX; p++) {
            double d[3], dy = 0.0;
            for (int c = 0; c < 3; c++) d[c] = img[j][0][3 * p + c] - img[j][1][3 * p + c];
            dy = 0.2126 * d[0] + 0.7152 * d[1] + 0.0722 * d[2];
            for (int c = 0; c < 3; c++) {
                var_pix[j] += SPP * d[c] * d[c] / 2.0 / (3.0 * NPIX);
                var_chroma[j] += SPP * (d[c] - dy) * (d[c] - dy) / 2.0 / (3.0 * NPIX);
            }
        }
    double zmax = 0.0;
    for (int r = 0; r < 5; r++)
        for (int c = 0; c < 3; c++) {
            double mean[2], var_mean[2];
            for (int j = 0; j < 2; j++)
                gj_test_pair_region_mean(img[j][0], img[j][1], W, H, r, c, &mean[j], &var_mean[j], NULL);
            double z = (mean[1] - mean[0]) / sqrt(var_mean[0] + var_mean[1]);
            if (fabs(z) > zmax) zmax = fabs(z);
            if (r == 0 || fabs(z) > 3.0)
                printf("%s region %d channel %d: mean %.5f (guided) vs %.5f (p0), z = %+.2f\n", what, r, c, mean[1],
                       mean[0], z);
            assert_true(fabs(z) < 5.0);
        }
    printf("%s: largest |z| %.2f; per-sample variance RGB %.5g -> %.5g (x %.3f), chroma %.5g -> %.5g (x %.3f)\n",
           what, zmax, var_pix[0], var_pix[1], var_pix[1] / var_pix[0], var_chroma[0], var_chroma[1],
           var_chroma[1] / var_chroma[0]);
}

static void test_guide_unbiased_cornell(void **state)
{
    (void)state;
    gj_scene s;
    gj_test_load_scene("tests/data/render/cornell.gltf", &s);
    compare("cornell", &s);
    gj_scene_free(&s);
}

static void test_guide_unbiased_rough_metal(void **state)
{
    (void)state;
    gj_scene s;
    gj_test_load_scene("tests/data/render/cornell.gltf", &s);
    gj_test_make_rough_metal(&s);
    compare("cornell, rough metal", &s);
    gj_scene_free(&s);
}

typedef struct s0_sum {
    double sum, max;
    size_t n;
    float le_f, le_c[3];   /* the environment's emission (gj_emission_params of white) */
} s0_sum;

static void add_s0(const gj_spectral_sample *s, size_t n, void *user)
{
    s0_sum *a = user;
    for (size_t i = 0; i < n; i++) {
        /* S0 over the white environment's spectrum (D65 times the uplift of white: rho = 1 to
         * 0.2% for the box's white, test_cl_render.c) is the guide's weight p0 / p */
        double r = s[i].stokes[0] / gj_emission_eval(a->le_f, a->le_c, s[i].lambda);
        a->sum += r;
        if (r > a->max) a->max = r;
    }
    a->n += n;
}

static void test_guide_white_furnace(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("guide_furnace");
    gj_test_quad box[6];
    const float lo[3] = { -0.5f, -0.5f, -0.5f }, hi[3] = { 0.5f, 0.5f, 0.5f };
    gj_test_box_quads(lo, hi, 0, box);
    const char *path = gj_test_write_quads(dir, "box", box, 6, "[{\"name\": \"white\"}]", "", NULL);
    gj_scene s;
    gj_test_load_scene(path, &s);
    s.materials[0] = gj_test_lambert(1.0f);
    gj_camera cam = gj_scene_default_camera(&s, 1.0f);
    cam.yfov = 0.25f;   /* the box fills the frame */
    gj_camera *cams = s.cameras;
    s.cameras = &cam;
    gj_env_options env;
    memset(&env, 0, sizeof env);
    env.type = GJ_ENV_UNIFORM;
    env.color[0] = env.color[1] = env.color[2] = 1.0f;
    char err[256];
    gj_film *film = gj_film_create(W, H, err, sizeof err);
    s0_sum a = { 0, 0, 0, 0, { 0, 0, 0 } };
    const float white[3] = { 1.0f, 1.0f, 1.0f };
    assert_int_equal(gj_emission_params(white, &a.le_f, a.le_c), 0);
    g_rr_depth = 5;   /* the convex furnace's paths end before: S0 = 1 exactly before the weight */
    render_into(&s, film, 1, 7u, 0, 64, &env, add_s0, &a);
    g_rr_depth = 1;
    float *rgb = malloc(sizeof(float) * 3 * NPIX);
    gj_film_resolve_rgb(film, rgb);
    double mean[3] = { 0, 0, 0 };
    for (int p = 0; p < NPIX; p++)
        for (int c = 0; c < 3; c++) mean[c] += rgb[3 * p + c] / NPIX;
    printf("guided white furnace: mean RGB %.5f %.5f %.5f, mean weight S0 / Le %.5f, largest %.3f (1/alpha = 2)\n", mean[0],
           mean[1], mean[2], a.sum / a.n, a.max);
    for (int c = 0; c < 3; c++) assert_true(fabs(mean[c] - 1.0) < 0.01);
    assert_true(fabs(a.sum / a.n - 1.0) < 0.01);
    assert_true(a.max <= 2.0 + 1e-4);
    free(rgb);
    gj_film_destroy(film);
    s.cameras = cams;
    gj_scene_free(&s);
    gj_test_remove_dir(dir);
}

static void test_guide_split_bit_exact(void **state)
{
    (void)state;
    gj_scene s;
    gj_test_load_scene("tests/data/render/cornell.gltf", &s);
    char err[256];
    gj_film *whole = gj_film_create(W, H, err, sizeof err), *split = gj_film_create(W, H, err, sizeof err);
    render_into(&s, whole, 1, 3u, 0, 32, NULL, NULL, NULL);
    render_into(&s, split, 1, 3u, 0, 16, NULL, NULL, NULL);
    render_into(&s, split, 1, 3u, 16, 16, NULL, NULL, NULL);
    static float a[NPIX * 3], b[NPIX * 3], c[NPIX * 3];
    gj_film_resolve_rgb(whole, a);
    gj_film_resolve_rgb(split, b);
    assert_memory_equal(a, b, sizeof a);
    /* and the guide changes the image (it is on) */
    gj_film *off = gj_film_create(W, H, err, sizeof err);
    render_into(&s, off, 0, 3u, 0, 32, NULL, NULL, NULL);
    gj_film_resolve_rgb(off, c);
    assert_true(memcmp(a, c, sizeof a) != 0);
    gj_film_destroy(whole);
    gj_film_destroy(split);
    gj_film_destroy(off);
    gj_scene_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_guide_unbiased_cornell),
        cmocka_unit_test(test_guide_unbiased_rough_metal),
        cmocka_unit_test(test_guide_white_furnace),
        cmocka_unit_test(test_guide_split_bit_exact),
    };
    return cmocka_run_group_tests_name("cl_spectral_guide", tests, gj_test_cl_setup, gj_test_cl_teardown);
}
