/* Test helpers shared by several test files: a reproducible random number stream, cmocka
 * assertions with a tolerance, the plain materials and render options the render tests
 * start from, temporary folders removed (their EXRs kept on request). */
#ifndef GJ_TEST_UTIL_H
#define GJ_TEST_UTIL_H

#include <stdint.h>

#include "render/render.h"
#include "scene/scene.h"

/* splitmix64 of *state, as a double in [0, 1). */
double gj_test_rnd(uint64_t *state);

/* |got - want| <= tol (a cmocka failure naming both values otherwise). */
void gj_test_assert_close(double got, double want, double tol);
void gj_test_assert_vec3(const float *v, double x, double y, double z, double tol);

/* When GJPT_TEST_EXR_DIR is set (make test: build/test-exr), copies the EXRs gjpt's writer made
 * at path (a folder, to any depth, or one file) there, for the suite's last check that every one
 * opens in oiiotool (tests/keep_exrs.sh, tests/clients/test_every_exr_opens.py). Call it before
 * removing them; a test that writes a non-finite value on purpose removes that file first. */
void gj_test_keep_exrs(const char *path);

/* gj_test_keep_exrs(dir), then removes dir and everything in it. */
void gj_test_remove_dir(const char *dir);

/* Loads a glTF file that must load and validate (cmocka failures with the loader's message). */
void gj_test_load_scene(const char *path, gj_scene *s);

/* Every material that does not emit made a rough metal (metallic 1, roughness 0.3): the Cornell
 * box's all-rough-metal twin of the sampling tests. */
void gj_test_make_rough_metal(gj_scene *s);

/* Two renders a and b (w x h RGB floats, independent seeds) of one setting, channel c over
 * region r (0: the whole image, 1..4: its quadrants): *mean the mean of the pair, *var_mean its
 * variance from the pair's difference (one render's pixel variance is E[(a - b)^2] / 2, the
 * pair's mean over n pixels has a quarter of it over n), *pixel_var (if not NULL) one render's
 * pixel variance E[(a - b)^2] / 2. */
void gj_test_pair_region_mean(const float *a, const float *b, int w, int h, int r, int c, double *mean,
                              double *var_mean, double *pixel_var);

/* A one-sided Lambertian material of the given albedo: no coat (specular 0), roughness 1, no
 * emission, no optics. */
gj_material gj_test_lambert(float albedo);

/* Render options of w x h pixels, spp, max_depth, the camera, seed 11; the rest defaults. */
gj_render_options gj_test_render_options(int w, int h, int spp, int max_depth, const gj_camera *camera);

#endif
