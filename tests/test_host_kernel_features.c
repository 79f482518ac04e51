/* The kernel feature groups a scene's render program keeps (host/device/kernel_features.c,
 * kernels/render/kernel_features.h): each group is found from the very fields its kernel code
 * tests at run time, and a scene without any of them gets none. On the host only: the scene's
 * arrays as gj_scene_arrays_build makes them for the upload. Scenes: the shipped ones, one
 * textured test scene, and the Cornell box with one property changed at a time (a layer, thin
 * walls, a vertex colour, an environment). That the images do not change is
 * tests/test_cl_path_loop.c's. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "device/scene_arrays.h"
#include "device/scene_device.h"
#include "kernels/render/frame.h"
#include "kernels/render/kernel_features.h"
#include "scene/scene.h"
#include "common/test_util.h"

#define SRC GJPT_SOURCE_DIR "/"
#define CORNELL SRC "scenes/cornell_box.gltf"

/* The groups of scene s with environment env (NULL: none given). */
static int features_of(const gj_scene *s, const gj_env_options *env)
{
    gj_env_options none;
    memset(&none, 0, sizeof none);
    gj_scene_arrays a;
    gj_scene_gpu g;
    char err[512] = "";
    int rc = gj_scene_arrays_build(s, env ? env : &none, &a, &g, err, sizeof err);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    gj_scene_arrays_free(&a);
    return g.kernel_features;
}

static int features_of_file(const char *path)
{
    gj_scene s;
    gj_test_load_scene(path, &s);
    int f = features_of(&s, NULL);
    printf("  %-48s textures %d layers %d lights %d sheets %d\n", strrchr(path, '/') + 1,
           !!(f & GJ_FEATURE_TEXTURES), !!(f & GJ_FEATURE_LAYERS), !!(f & GJ_FEATURE_LIGHTS),
           !!(f & GJ_FEATURE_SHEETS));
    gj_scene_free(&s);
    return f;
}

/* Scenes that use one group, or none. */
static void test_shipped_scenes(void **state)
{
    (void)state;
    assert_int_equal(features_of_file(CORNELL), 0);   /* lit by its emissive triangles */
    assert_int_equal(features_of_file(SRC "scenes/metal_spheres.gltf"), 0);
    assert_int_equal(features_of_file(SRC "scenes/polarizers.gltf"), GJ_FEATURE_SHEETS);
    assert_int_equal(features_of_file(SRC "scenes/rayleigh_sky.gltf"), GJ_FEATURE_LIGHTS);
    assert_int_equal(features_of_file(SRC "tests/data/render/textures/mr.gltf"), GJ_FEATURE_TEXTURES);
    int oil = features_of_file(SRC "scenes/oil_slick.gltf");   /* a thin film over a textured base */
    assert_true(oil & GJ_FEATURE_LAYERS);
    assert_false(oil & (GJ_FEATURE_LIGHTS | GJ_FEATURE_SHEETS));
}

/* The Cornell box with one material property or the environment changed: that group, and only it. */
static void test_one_change_at_a_time(void **state)
{
    (void)state;
    for (int k = 0; k < 7; k++) {
        gj_scene s;
        gj_test_load_scene(CORNELL, &s);
        assert_true(s.num_materials > 0);
        gj_material *m = &s.materials[0];
        gj_env_options env;
        memset(&env, 0, sizeof env);
        int want = GJ_FEATURE_LAYERS;
        switch (k) {
        case 0: m->clearcoat = 0.5f; break;
        case 1: m->sheen_color[1] = 0.2f; break;
        case 2: m->iridescence = 1.0f; m->iridescence_ior = 1.3f; m->iridescence_thickness[1] = 400.0f; break;
        case 3: m->diffuse_transmission = 0.3f; break;
        case 4: m->transmission = 1.0f; m->thickness = 0.0f; break;   /* thin-walled glass */
        case 5:   /* COLOR_0 other than white on every vertex */
            s.colors = malloc(sizeof(float) * 4 * s.num_vertices);
            assert_non_null(s.colors);
            for (size_t v = 0; v < 4 * s.num_vertices; v++) s.colors[v] = (v % 4 == 1) ? 0.5f : 1.0f;
            want = GJ_FEATURE_TEXTURES;
            break;
        default:   /* a uniform environment besides the emitters */
            env.type = GJ_ENV_UNIFORM;
            env.color[0] = env.color[1] = env.color[2] = 0.5f;
            want = GJ_FEATURE_LIGHTS;
            break;
        }
        int f = features_of(&s, &env);
        printf("  change %d: features %d (want %d)\n", k, f, want);
        assert_int_equal(f, want);
        gj_scene_free(&s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_scenes),
        cmocka_unit_test(test_one_change_at_a_time),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
