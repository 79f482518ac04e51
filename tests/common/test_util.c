/* Test helpers (see test_util.h). */
#include "test_util.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* GJPT_TEST_FILTER=PATTERN runs only the tests whose names match (cmocka's * and ?
 * wildcards), in every test binary: set before main, as cmocka reads it when a group starts
 * (tools/check_ub.sh runs single kernel tests under Oclgrind this way). */
__attribute__((constructor)) static void gj_test_filter_from_env(void)
{
    const char *pattern = getenv("GJPT_TEST_FILTER");
    if (pattern && *pattern)
        cmocka_set_test_filter(pattern);
}

double gj_test_rnd(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

void gj_test_assert_close(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol)) print_error("got %.9g, want %.9g (tol %g)\n", got, want, tol);
    assert_true(fabs(got - want) <= tol);
}

void gj_test_assert_vec3(const float *v, double x, double y, double z, double tol)
{
    gj_test_assert_close(v[0], x, tol);
    gj_test_assert_close(v[1], y, tol);
    gj_test_assert_close(v[2], z, tol);
}

void gj_test_keep_exrs(const char *path)
{
    const char *dest = getenv("GJPT_TEST_EXR_DIR");
    if (!dest || !*dest || strchr(path, '\''))
        return;
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "bash '%s/tests/keep_exrs.sh' '%s'", GJPT_SOURCE_DIR, path);
    if (system(cmd) != 0)
        fprintf(stderr, "gj_test_keep_exrs: %s failed\n", cmd);
}

void gj_test_remove_dir(const char *dir)
{
    gj_test_keep_exrs(dir);
    if (strchr(dir, '\''))
        return;
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "gj_test_remove_dir: %s failed\n", cmd);
}

void gj_test_load_scene(const char *path, gj_scene *s)
{
    char err[1024];
    int rc = gj_scene_load_gltf(path, s, err, sizeof err);
    if (rc != 0) print_error("load failed: %s\n", err);
    assert_int_equal(rc, 0);
    char verr[512];
    int vrc = gj_scene_validate(s, verr, sizeof verr);
    if (vrc != 0) print_error("%s\n", verr);
    assert_int_equal(vrc, 0);
}

void gj_test_make_rough_metal(gj_scene *s)
{
    for (size_t m = 0; m < s->num_materials; m++)
        if (!(s->materials[m].emissive[0] > 0.0f)) {
            s->materials[m].metallic = 1.0f;
            s->materials[m].roughness = 0.3f;
        }
}

void gj_test_pair_region_mean(const float *a, const float *b, int w, int h, int r, int c, double *mean,
                              double *var_mean, double *pixel_var)
{
    double m = 0, d2 = 0;
    int n = 0;
    for (int p = 0; p < w * h; p++) {
        int x = p % w, y = p / w;
        if (r != 0 && !((x >= w / 2) == ((r - 1) & 1) && (y >= h / 2) == ((r - 1) >> 1))) continue;
        double u = a[3 * p + c], v = b[3 * p + c];
        m += 0.5 * (u + v);
        d2 += (u - v) * (u - v);
        n++;
    }
    *mean = m / n;
    *var_mean = d2 / n / 2.0 / 2.0 / n;
    if (pixel_var) *pixel_var = d2 / n / 2.0;
}

gj_material gj_test_lambert(float albedo)
{
    gj_material m = gj_material_default();
    m.base_color[0] = m.base_color[1] = m.base_color[2] = albedo;
    m.base_color[3] = 1.0f;
    m.metallic = 0.0f;
    m.roughness = 1.0f;
    m.specular = 0.0f;
    m.double_sided = 0;
    m.emissive[0] = m.emissive[1] = m.emissive[2] = 0.0f;
    m.optics = gj_material_optics_none();
    return m;
}

gj_render_options gj_test_render_options(int w, int h, int spp, int max_depth, const gj_camera *camera)
{
    gj_render_options o;
    gj_render_options_default(&o);
    o.width = w;
    o.height = h;
    o.spp = spp;
    o.max_depth = max_depth;
    o.camera = camera;
    o.seed = 11;
    return o;
}
