/* The camera net's joint numbers (kernels/sampling/rng.h gj_rng_joint: the BSDF sample of a
 * path's first vertex that is not smooth only; gj_rng_joint_rr: the path's first Russian
 * roulette; both jointly stratified with the pixel position and the wavelength) leave the
 * estimator unbiased: on the Cornell box of tests/data/render, as
 * it is (diffuse) and with every material made a rough glTF metal (glossy first vertices),
 * the image mean and the mean of each quadrant agree with the sampling before
 * (-DGJ_DIM_JOINT=0) within 5 sigma, sigma estimated from two seeds of each (the pixels'
 * errors are independent: every pixel has its own scrambles). The joint pair lowers the noise
 * a little (bench/chroma.md): that is printed, not asserted. */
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
#include "common/test_util.h"
#include "film/film.h"
#include "render/render.h"
#include "scene/scene.h"

enum { W = 32, H = 32, SPP = 128, NPIX = W * H };

static void render(const gj_scene *s, const char *cl_options, unsigned seed, float *rgb)
{
    gj_render_options o;
    gj_render_options_default(&o);
    o.width = W;
    o.height = H;
    o.spp = SPP;
    o.camera = &s->cameras[0];
    o.seed = seed;
    o.cl_options = cl_options;
    char err[512] = "";
    gj_film *film = gj_film_create(W, H, err, sizeof err);
    assert_non_null(film);
    gj_render_stats st;
    int rc = gj_render(&g_cl, s, &o, film, &st, NULL, err, sizeof err);
    if (rc) fprintf(stderr, "render failed: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal(st.spp_done, SPP);
    assert_int_equal((int)st.nonfinite, 0);
    gj_film_resolve_rgb(film, rgb);
    gj_film_destroy(film);
}

static void compare(const char *what, gj_scene *s)
{
    static float img[2][2][NPIX * 3]; /* [joint off, on][seed] */
    const char *opts[2] = { "-DGJ_DIM_JOINT=0", NULL };
    for (int j = 0; j < 2; j++)
        for (int k = 0; k < 2; k++) render(s, opts[j], 11u + (unsigned)k, img[j][k]);
    double var_pix[2] = { 0, 0 };
    for (int r = 0; r < 5; r++)
        for (int c = 0; c < 3; c++) {
            double mean[2], var_mean[2];
            for (int j = 0; j < 2; j++) {
                double pixel_var;
                gj_test_pair_region_mean(img[j][0], img[j][1], W, H, r, c, &mean[j], &var_mean[j], &pixel_var);
                if (r == 0) var_pix[j] += pixel_var / 3.0;
            }
            double z = (mean[1] - mean[0]) / sqrt(var_mean[0] + var_mean[1]);
            if (r == 0 || fabs(z) > 3.0)
                printf("%s region %d channel %d: mean %.5f (joint) vs %.5f (before), z = %+.2f\n", what, r, c,
                       mean[1], mean[0], z);
            assert_true(fabs(z) < 5.0);
        }
    printf("%s: pixel variance at %d spp (mean over R, G, B) %.5g before, %.5g with the joint pair (x %.3f)\n",
           what, SPP, var_pix[0], var_pix[1], var_pix[1] / var_pix[0]);
}

static void test_joint_pair_unbiased_cornell(void **state)
{
    (void)state;
    gj_scene s;
    gj_test_load_scene("tests/data/render/cornell.gltf", &s);
    compare("cornell", &s);
    gj_scene_free(&s);
}

static void test_joint_pair_unbiased_rough_metal(void **state)
{
    (void)state;
    gj_scene s;
    gj_test_load_scene("tests/data/render/cornell.gltf", &s);
    gj_test_make_rough_metal(&s);
    compare("cornell, rough metal", &s);
    gj_scene_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_joint_pair_unbiased_cornell),
        cmocka_unit_test(test_joint_pair_unbiased_rough_metal),
    };
    return cmocka_run_group_tests_name("cl_joint_sampling", tests, gj_test_cl_setup, gj_test_cl_teardown);
}
