/* The two ways the render follows its paths give the same image bit for bit, with the real
 * binary on the test's device (docs/rendering.md, "Path loop"), and so do the two programs it can
 * build (kernels/render/kernel_features.h):
 * - GJPT_PATH_LOOP=wavefront: the five stage kernels, one launch each per segment (GPUs'
 *   default);
 * - GJPT_PATH_LOOP=fused: kernels/stages/paths.cl, one work-item following its paths from
 *   the camera ray to the sample (CPUs' default);
 * - the wavefront renders with GJPT_KERNEL_FEATURES=all (every kernel feature group in the
 *   program), the fused ones with the scene's groups only (the default), so that each
 *   comparison checks both: a scene without any group, one with sheets only, one with
 *   lights (a medium's beam), one with textures only and one with layers and lights.
 * A sample is a function of its pixel, sample index and seed only, and both loops call the
 * same per-slot functions in the same order, so every channel (RGB, XYZ, Stokes) must be equal,
 * and so must the ray counts of --profile-json (camera, extension, shadow). Scenes: the test
 * Cornell box with the spectral guide on (its pilot renders through the same loop), the
 * polarizers (sheets crossed by extension rays; no next-event rays there) and a scattering
 * medium in a beam (medium segments, scattering vertices, the shadow stage's walk with media), a
 * textured metallic-roughness scene and spheres with a thin film under the sky. Since the CPUs of the test
 * suite render fused by default, this is also what keeps the GPUs' wavefront checked on them. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>
#include <cmocka.h>

#include "common/render_child.h"
#include "common/test_util.h"
#include "image/exr.h"

static char g_dir[256];
static char g_render[1024];

/* Renders scene (relative to the source tree) with loop ("wavefront" or "fused") and extra
 * args to OUT-loop.exr and its profile to OUT-loop.json in the test folder. */
static void render_with(const char *scene, const char *loop, const char *out, const char *const *extra)
{
    char path[1024], exr[512], js[512];
    snprintf(path, sizeof path, "%s/%s", GJPT_SOURCE_DIR, scene);
    snprintf(exr, sizeof exr, "%s/%s-%s.exr", g_dir, out, loop);
    snprintf(js, sizeof js, "%s/%s-%s.json", g_dir, out, loop);
    const char *argv[40] = { path, "-o", exr, "--width", "24", "--height", "16", "--spp", "8", "--seed", "3",
                             "--stokes", "--xyz", "--quiet", "--checkpoint", "0", "--profile-json", js };
    int n = 18;
    for (int i = 0; extra && extra[i] && n < 38; i++) argv[n++] = extra[i];
    argv[n] = NULL;
    setenv("GJPT_PATH_LOOP", loop, 1);
    int all = !strcmp(loop, "wavefront");
    setenv("GJPT_KERNEL_FEATURES", all ? "all" : "scene", 1);   /* whatever tests/run_tests.sh set */
    char *err = NULL;
    int rc = gj_test_run_child(g_render, g_dir, argv, &err, 0, 0);
    unsetenv("GJPT_PATH_LOOP");
    if (rc) fprintf(stderr, "render %s (GJPT_PATH_LOOP=%s, GJPT_KERNEL_FEATURES=%s): exit %d\n%s\n", scene, loop,
                    all ? "all" : "scene", rc, err ? err : "");
    free(err);
    assert_int_equal(rc, 0);
}

/* The number under rays.KEY of a profile JSON. */
static double profile_rays(const char *path, const char *key)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    cJSON *root = cJSON_Parse(buf);
    assert_non_null(root);
    cJSON *v = cJSON_GetObjectItem(cJSON_GetObjectItem(root, "rays"), key);
    assert_non_null(v);
    double x = v->valuedouble;
    cJSON_Delete(root);
    return x;
}

/* Renders scene both ways and compares every channel bit for bit and the ray counts. */
static void check_equal(const char *scene, const char *name, const char *const *extra)
{
    render_with(scene, "wavefront", name, extra);
    render_with(scene, "fused", name, extra);
    char a[512], b[512], list[4096], err[1024];
    snprintf(a, sizeof a, "%s/%s-wavefront.exr", g_dir, name);
    snprintf(b, sizeof b, "%s/%s-fused.exr", g_dir, name);
    int count = 0;
    assert_int_equal(gj_exr_channel_list(a, list, sizeof list, &count, err, sizeof err), 0);
    const char *names[64];
    int n = 0;
    for (char *s = strtok(list, ","); s && n < 64; s = strtok(NULL, ",")) names[n++] = s;
    assert_int_equal(n, count);
    assert_true(n >= 3 + 3 + 12);
    float *pa, *pb;
    int wa, ha, wb, hb;
    if (gj_exr_read_channels(a, names, n, &wa, &ha, &pa, err, sizeof err)) fail_msg("%s", err);
    if (gj_exr_read_channels(b, names, n, &wb, &hb, &pb, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(wa, wb);
    assert_int_equal(ha, hb);
    size_t values = (size_t)wa * ha * n, differ = 0;
    double sum = 0.0;
    for (size_t i = 0; i < values; i++) {
        differ += memcmp(&pa[i], &pb[i], sizeof(float)) != 0;
        sum += fabs(pa[i]);
    }
    printf("%-16s %d channels, %zu values: %zu differ; image sum %.6g\n", name, n, values, differ, sum);
    assert_int_equal(differ, 0);
    assert_true(sum > 0.0);
    free(pa);
    free(pb);
    static const char *const rays[] = { "camera", "extension", "shadow" };
    for (int i = 0; i < 3; i++) {
        char ja[512], jb[512];
        snprintf(ja, sizeof ja, "%s/%s-wavefront.json", g_dir, name);
        snprintf(jb, sizeof jb, "%s/%s-fused.json", g_dir, name);
        double ra = profile_rays(ja, rays[i]), rb = profile_rays(jb, rays[i]);
        printf("%-16s %s rays: wavefront %.0f, fused %.0f\n", name, rays[i], ra, rb);
        assert_true(ra == rb);
        if (i < 2) assert_true(ra > 0.0);
    }
}

static void test_cornell_guided(void **state)
{
    (void)state;
    const char *extra[] = { "--spectral-guide", "on", NULL };
    check_equal("tests/data/render/cornell.gltf", "cornell_guided", extra);
}

static void test_polarizers(void **state)
{
    (void)state;
    check_equal("scenes/polarizers.gltf", "polarizers", NULL);
}

static void test_scattering_medium(void **state)
{
    (void)state;
    check_equal("scenes/rayleigh_beam.gltf", "rayleigh_beam", NULL);
}

static void test_textures(void **state)
{
    (void)state;
    check_equal("tests/data/render/textures/mr.gltf", "textures", NULL);
}

static void test_layers_and_sky(void **state)
{
    (void)state;
    check_equal("scenes/sky_spheres.gltf", "sky_spheres", NULL);
}

static int setup(void **state)
{
    (void)state;
    snprintf(g_dir, sizeof g_dir, "/tmp/gjpt_path_loop_XXXXXX");
    if (!mkdtemp(g_dir)) return -1;
    const char *r = getenv("GJPT_RENDER");
    snprintf(g_render, sizeof g_render, "%s", r ? r : GJPT_SOURCE_DIR "/build/render");
    if (access(g_render, X_OK)) {
        fprintf(stderr, "test_cl_path_loop: %s is not built (make build/render)\n", g_render);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    gj_test_remove_dir(g_dir);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cornell_guided),
        cmocka_unit_test(test_polarizers),
        cmocka_unit_test(test_scattering_medium),
        cmocka_unit_test(test_textures),
        cmocka_unit_test(test_layers_and_sky),
    };
    return cmocka_run_group_tests_name("cl_path_loop", tests, setup, teardown);
}
