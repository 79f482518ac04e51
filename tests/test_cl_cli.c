/* The `render` command line, run as a child process: bad input gives its
 * message (naming the file) and documented exit code (docs/cli.md), no crash;
 * a good render writes an EXR with the expected channels and a PNG; the time
 * limit and SIGINT stop with the passes completed written.
 * The binary is $GJPT_RENDER (default <source dir>/build/render). */
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>
#include <openexr.h>

#include "cl/runtime.h"
#include "core/hash.h"
#include "common/gltf_writer.h"
#include "common/test_util.h"
#include "common/render_child.h"
#include "image/exr.h"
#include "image/pfm.h"
#include "render/render_metadata.h"

static char g_dir[256];
static char g_render[1024];
static char g_cornell[1024];

/* Runs render with argv (NULL-terminated, argv[0] excluded); stderr into
 * *err_out (malloc'd). kill_after > 0: signal sig after that many seconds.
 * Returns the exit code, or 1000 + signal when it died of a signal. */
static int run_render_signal(const char *const *args, char **err_out, double kill_after, int sig)
{
    return gj_test_run_child(g_render, g_dir, args, err_out, kill_after, sig);
}

static int run_render(const char *const *args, char **err_out, double kill_after)
{
    return run_render_signal(args, err_out, kill_after, SIGINT);
}

static void expect(const char *const *args, int code, const char *needle)
{
    char *err = NULL;
    int rc = run_render(args, &err, 0);
    if (rc != code || (needle && !strstr(err, needle)))
        fprintf(stderr, "render %s ...: exit %d (expected %d), stderr:\n%s\n", args[0], rc, code, err);
    assert_int_equal(rc, code);
    if (needle) assert_non_null(strstr(err, needle));
    assert_true(strlen(err) > 0);
    free(err);
}

static void write_file(const char *name, const void *data, size_t n)
{
    char p[512];
    snprintf(p, sizeof(p), "%s/%s", g_dir, name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    fwrite(data, 1, n, f);
    fclose(f);
}

/* A one-triangle glTF; bin = file name of its buffer, byte_length as declared. */
static void write_gltf(const char *name, const char *bin, int byte_length, const char *extra_material)
{
    char j[4096];
    snprintf(j, sizeof(j),
             "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
             "\"nodes\":[{\"mesh\":0}],"
             "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,\"material\":0}]}],"
             "\"materials\":[{%s}],%s"
             "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
             "\"min\":[0,0,0],\"max\":[1,1,0]},"
             "{\"bufferView\":1,\"componentType\":5125,\"count\":3,\"type\":\"SCALAR\"}],"
             "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":36},"
             "{\"buffer\":0,\"byteOffset\":36,\"byteLength\":12}],"
             "\"buffers\":[{\"uri\":\"%s\",\"byteLength\":%d}]}",
             extra_material ? extra_material : "",
             extra_material && strstr(extra_material, "baseColorTexture")
                 ? "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"missing_texture.png\"}],"
                 : "",
             bin, byte_length);
    write_file(name, j, strlen(j));
}

static void write_bin(const char *name, float first_x, uint32_t third_index, size_t bytes)
{
    unsigned char buf[48];
    float p[9] = { first_x, 0, 0, 1, 0, 0, 0, 1, 0 };
    uint32_t idx[3] = { 0, 1, third_index };
    memcpy(buf, p, 36);
    memcpy(buf + 36, idx, 12);
    write_file(name, buf, bytes);
}

static void path_in_dir(char *out, size_t n, const char *name) { snprintf(out, n, "%s/%s", g_dir, name); }

static void test_usage_errors(void **state)
{
    (void)state;
    const char *a0[] = { NULL };
    expect(a0, 1, "no scene");
    const char *a1[] = { g_cornell, NULL };
    expect(a1, 1, "-o");
    const char *a2[] = { g_cornell, "-o", "x.exr", "--bogus", NULL };
    expect(a2, 1, "--bogus");
    const char *a3[] = { g_cornell, "-o", "x.exr", "--spp", "abc", NULL };
    expect(a3, 1, "abc");
    const char *a4[] = { g_cornell, "-o", "x.exr", "--env-color", "1,2", NULL };
    expect(a4, 1, "--env-color");
    const char *a5[] = { g_cornell, "-o", "x.exr", "--camera", "5", NULL };
    expect(a5, 1, "camera");
}

static void test_bad_scenes(void **state)
{
    (void)state;
    char p[512], out[512];
    path_in_dir(out, sizeof(out), "bad.exr");
    path_in_dir(p, sizeof(p), "does_not_exist.gltf");
    const char *a[] = { p, "-o", out, "--quiet", NULL };
    expect(a, 2, "does_not_exist.gltf");

    write_file("malformed.gltf", "{ \"asset\": { \"version\": ", 24);
    path_in_dir(p, sizeof(p), "malformed.gltf");
    expect(a, 2, "malformed.gltf");

    write_gltf("nobuffer.gltf", "nothere.bin", 48, NULL);
    path_in_dir(p, sizeof(p), "nobuffer.gltf");
    expect(a, 2, "nothere.bin");

    write_bin("short.bin", 0.0f, 2, 40);
    write_gltf("short.gltf", "short.bin", 48, NULL);
    path_in_dir(p, sizeof(p), "short.gltf");
    expect(a, 2, "short.gltf");

    write_bin("range.bin", 0.0f, 7, 48);
    write_gltf("range.gltf", "range.bin", 48, NULL);
    path_in_dir(p, sizeof(p), "range.gltf");
    expect(a, 2, "range.gltf");

    write_bin("nan.bin", NAN, 2, 48);
    write_gltf("nan.gltf", "nan.bin", 48, NULL);
    path_in_dir(p, sizeof(p), "nan.gltf");
    expect(a, 2, "nan.gltf");

    write_bin("tex.bin", 0.0f, 2, 48);
    write_gltf("tex.gltf", "tex.bin", 48, "\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}");
    path_in_dir(p, sizeof(p), "tex.gltf");
    expect(a, 2, "missing_texture.png");

    /* A good scene with a missing environment map. */
    char env[512];
    path_in_dir(env, sizeof(env), "no_env.exr");
    const char *b[] = { g_cornell, "-o", out, "--quiet", "--env", env, NULL };
    expect(b, 2, "no_env.exr");
}

static void test_bad_device(void **state)
{
    (void)state;
    char out[512];
    path_in_dir(out, sizeof(out), "dev.exr");
    const char *a[] = { g_cornell, "-o", out, "--quiet", "--device", "no-such-device-xyz", NULL };
    expect(a, 3, "no-such-device-xyz");
    /* No OpenCL platform at all (the ICD loader finds no vendor file): exit 3
     * and the runtime's hint on installing PoCL. */
    const char *vendors = getenv("OCL_ICD_VENDORS");   /* make test's, kept for the later runs */
    char saved[1024];
    snprintf(saved, sizeof saved, "%s", vendors ? vendors : "");
    setenv("OCL_ICD_VENDORS", "/nonexistent_gjpt_vendors", 1);
    const char *b[] = { g_cornell, "-o", out, "--quiet", NULL };
    expect(b, 3, "pocl");
    if (vendors) setenv("OCL_ICD_VENDORS", saved, 1);
    else unsetenv("OCL_ICD_VENDORS");
    /* A kernel that does not compile: exit 3 with the build log naming the file. */
    char kdir[512], cmd[1200];
    path_in_dir(kdir, sizeof(kdir), "kernels");
    snprintf(cmd, sizeof(cmd), "mkdir -p '%s/stages'", kdir);
    assert_int_equal(system(cmd), 0);
    write_file("kernels/stages/render.cl", "__kernel void gj_generate( { this is not C }\n", 45);
    setenv("GJPT_KERNEL_DIR", kdir, 1);
    setenv("GJPT_NO_CACHE", "1", 1);
    expect(b, 3, "render.cl");
    unsetenv("GJPT_KERNEL_DIR");
    unsetenv("GJPT_NO_CACHE");
}

/* A scene that does not fit the device: exit 4 with a message naming the
 * scene (the device is made small with GJPT_DEVICE_MEM_LIMIT). */
static void test_device_memory(void **state)
{
    (void)state;
    char out[512];
    path_in_dir(out, sizeof(out), "mem.exr");
    setenv("GJPT_DEVICE_MEM_LIMIT", "4096", 1);
    const char *a[] = { g_cornell, "-o", out, "--quiet", NULL };
    expect(a, 4, "cornell.gltf");
    unsetenv("GJPT_DEVICE_MEM_LIMIT");
}

static void test_render_outputs(void **state)
{
    (void)state;
    char out[512], png[512], js[512];
    path_in_dir(out, sizeof(out), "good.exr");
    path_in_dir(png, sizeof(png), "good.png");
    path_in_dir(js, sizeof(js), "prof.json");
    const char *a[] = { g_cornell, "-o", out, "--png", png, "--spp", "2", "--width", "24", "--height", "16",
                        "--stokes", "--xyz", "--profile-json", js, "--quiet", NULL };
    char *err = NULL;
    int rc = run_render(a, &err, 0);
    if (rc) fprintf(stderr, "%s\n", err);
    free(err);
    assert_int_equal(rc, 0);
    char list[2048], e[512];
    int count = 0;
    assert_int_equal(gj_exr_channel_list(out, list, sizeof(list), &count, e, sizeof(e)), 0);
    const char *want[] = { "R", "G", "B", "XYZ.X", "XYZ.Y", "XYZ.Z", "S0.R", "S1.G", "S2.B", "S3.R" };
    for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); i++) {
        char key[32];
        snprintf(key, sizeof(key), ",%s,", want[i]);
        char padded[2100];
        snprintf(padded, sizeof(padded), ",%s,", list);
        if (!strstr(padded, key)) fprintf(stderr, "channel %s missing in '%s'\n", want[i], list);
        assert_non_null(strstr(padded, key));
    }
    assert_int_equal(count, 3 + 3 + 12);
    gj_exr_image img;
    assert_int_equal(gj_exr_read(out, &img, e, sizeof(e)), 0);
    assert_int_equal(img.width, 24);
    assert_int_equal(img.height, 16);
    assert_int_equal(img.spp, 2);
    assert_true(img.has_chromaticities);
    double mean = 0.0;
    for (int i = 0; i < img.width * img.height * img.channels; i++) {
        assert_true(isfinite(img.pixels[i]));
        mean += img.pixels[i];
    }
    assert_true(mean > 0.0);
    gj_exr_image_free(&img);
    struct stat sb;
    assert_int_equal(stat(png, &sb), 0);
    assert_true(sb.st_size > 100);
    assert_int_equal(stat(js, &sb), 0);
    assert_true(sb.st_size > 100);
}

/* --analyzer, --polarization-camera, --aolp, --dolp (PNG and float EXR). The cornell box is unpolarized
 * (Lambertian, specularFactor 0, unpolarized emission), so every analyzer image is
 * exactly half the intensity image rendered with the same seed. */
static void test_polarimetric_outputs(void **state)
{
    (void)state;
    char plain[512], an[512], aolp[512], dolp[512], png[512];
    path_in_dir(plain, sizeof(plain), "plain.exr");
    path_in_dir(an, sizeof(an), "an.exr");
    path_in_dir(aolp, sizeof(aolp), "aolp.png");
    path_in_dir(dolp, sizeof(dolp), "dolp.png");
    path_in_dir(png, sizeof(png), "an.png");
    const char *a[] = { g_cornell, "-o", plain, "--spp", "2", "--width", "16", "--height", "16", "--exr-float",
                        "--quiet", NULL };
    const char *b[] = { g_cornell, "-o", an, "--spp", "2", "--width", "16", "--height", "16", "--exr-float",
                        "--analyzer", "30", "--polarization-camera", "--png", png, "--aolp", aolp, "--dolp", dolp,
                        "--quiet", NULL };
    char *err = NULL;
    assert_int_equal(run_render(a, &err, 0), 0);
    free(err);
    err = NULL;
    int rc = run_render(b, &err, 0);
    if (rc) fprintf(stderr, "%s\n", err);
    free(err);
    assert_int_equal(rc, 0);
    gj_exr_image p0, p1;
    char e[512];
    assert_int_equal(gj_exr_read(plain, &p0, e, sizeof(e)), 0);
    assert_int_equal(gj_exr_read(an, &p1, e, sizeof(e)), 0);
    assert_int_equal(p0.width * p0.height * p0.channels, p1.width * p1.height * p1.channels);
    for (int i = 0; i < p0.width * p0.height * p0.channels; i++) {
        if (!(fabsf(p1.pixels[i] - 0.5f * p0.pixels[i]) <= 1e-5f * (1.0f + fabsf(p0.pixels[i]))))
            fprintf(stderr, "pixel value %d: analyzer %g, plain %g\n", i, p1.pixels[i], p0.pixels[i]);
        assert_true(fabsf(p1.pixels[i] - 0.5f * p0.pixels[i]) <= 1e-5f * (1.0f + fabsf(p0.pixels[i])));
    }
    gj_exr_image_free(&p1);
    const char *suffix[] = { "an_pol000.exr", "an_pol045.exr", "an_pol090.exr", "an_pol135.exr", "an_mosaic.exr",
                             "an_pol000.png", "an_mosaic.png", "aolp.png", "dolp.png" };
    for (size_t k = 0; k < sizeof(suffix) / sizeof(suffix[0]); k++) {
        char f[512];
        struct stat sb;
        path_in_dir(f, sizeof(f), suffix[k]);
        if (stat(f, &sb) != 0) fprintf(stderr, "missing %s\n", f);
        assert_int_equal(stat(f, &sb), 0);
        assert_true(sb.st_size > 50);
        if (k == 2) { /* the 90-degree analyzer image: also half of the plain one */
            assert_int_equal(gj_exr_read(f, &p1, e, sizeof(e)), 0);
            for (int i = 0; i < p0.width * p0.height * p0.channels; i++)
                assert_true(fabsf(p1.pixels[i] - 0.5f * p0.pixels[i]) <= 1e-5f * (1.0f + fabsf(p0.pixels[i])));
            gj_exr_image_free(&p1);
        }
    }
    gj_exr_image_free(&p0);
    /* FILE.exr (any case): the numbers as one float channel Y, named in the header; the box is
     * unpolarized, so DoLP is 0 to the analyzer images' rounding above. */
    path_in_dir(aolp, sizeof(aolp), "aolp.EXR");
    path_in_dir(dolp, sizeof(dolp), "dolp.exr");
    const char *c[] = { g_cornell, "-o", an, "--spp", "2", "--width", "16", "--height", "16", "--aolp", aolp,
                        "--dolp", dolp, "--quiet", NULL };
    err = NULL;
    rc = run_render(c, &err, 0);
    if (rc) fprintf(stderr, "%s\n", err);
    free(err);
    assert_int_equal(rc, 0);
    const char *files[2] = { aolp, dolp }, *quantity[2] = { "AoLP", "DoLP" }, *units[2] = { "radians", "1" };
    for (int k = 0; k < 2; k++) {
        char list[64], buf[64];
        int n;
        assert_int_equal(gj_exr_channel_list(files[k], list, sizeof list, &n, e, sizeof e), 0);
        assert_string_equal(list, "Y");
        assert_int_equal(gj_exr_read_string_attr(files[k], "gjpt/quantity", buf, sizeof buf, e, sizeof e), 0);
        assert_string_equal(buf, quantity[k]);
        assert_int_equal(gj_exr_read_string_attr(files[k], "gjpt/units", buf, sizeof buf, e, sizeof e), 0);
        assert_string_equal(buf, units[k]);
        assert_int_equal(gj_exr_read(files[k], &p1, e, sizeof(e)), 0);
        for (int i = 0; i < p1.width * p1.height * p1.channels; i++) {
            float v = p1.pixels[i];
            assert_true(k == 0 ? (v > -1.5708f && v <= 1.5708f) : (v >= 0.0f && v <= 1e-4f));
        }
        gj_exr_image_free(&p1);
    }
}

static void test_time_limit_and_interrupt(void **state)
{
    (void)state;
    char out[512], e[512];
    path_in_dir(out, sizeof(out), "tl.exr");
    const char *a[] = { g_cornell, "-o", out, "--spp", "1000000", "--width", "16", "--height", "16",
                        "--time-limit", "0.5", "--quiet", NULL };
    char *err = NULL;
    assert_int_equal(run_render(a, &err, 0), 0);
    assert_non_null(strstr(err, "time limit"));
    free(err);
    gj_exr_image img;
    assert_int_equal(gj_exr_read(out, &img, e, sizeof(e)), 0);
    assert_true(img.spp > 0 && img.spp < 1000000);
    gj_exr_image_free(&img);

    path_in_dir(out, sizeof(out), "int.exr");
    const char *b[] = { g_cornell, "-o", out, "--spp", "1000000", "--width", "16", "--height", "16", "--quiet", NULL };
    int rc = run_render(b, &err, 2.0);
    if (rc != 130) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 130);
    assert_non_null(strstr(err, "interrupted"));
    free(err);
    assert_int_equal(gj_exr_read(out, &img, e, sizeof(e)), 0);
    assert_true(img.spp > 0);
    gj_exr_image_free(&img);
}

/* Every output path is checked before the scene is read: exit 5 at once, naming the path,
 * and nothing written (a copy of the scene given as -o keeps its bytes); so is one file given
 * as two outputs. */
static void test_output_paths_checked_first(void **state)
{
    (void)state;
    char good[512], missing[512], dir[512], dir_exr[512], scene[512], notdir[512], ro[512], cmd[4096];
    path_in_dir(good, sizeof good, "first.exr");
    path_in_dir(missing, sizeof missing, "no_such_folder/out.exr");
    path_in_dir(dir, sizeof dir, "a_folder");
    path_in_dir(dir_exr, sizeof dir_exr, "a_folder.exr"); /* -o needs an extension (exit 1 without) */
    path_in_dir(notdir, sizeof notdir, "plain_file/out.exr");
    path_in_dir(scene, sizeof scene, "scene_copy.gltf");
    snprintf(cmd, sizeof cmd, "mkdir -p '%s' '%s' && cp '%s' '%s' && cp '%.*s.bin' '%s/cornell.bin'", dir, dir_exr,
             g_cornell, scene, (int)strlen(g_cornell) - 5, g_cornell, g_dir);
    assert_int_equal(system(cmd), 0);
    write_file("plain_file", "x", 1);
    size_t scene_bytes = 0;
    char *before = gj_read_file(scene, &scene_bytes);
    assert_non_null(before);
    /* No such device: a check made after the device is opened gives exit 3 instead. */
#define LONG "--device", "no-such-device-xyz", "--quiet"
    const char *a1[] = { g_cornell, "-o", missing, LONG, NULL };
    expect(a1, 5, "no_such_folder");
    const char *a2[] = { g_cornell, "-o", dir_exr, LONG, NULL };
    expect(a2, 5, "a_folder.exr: cannot write: it is a directory");
    const char *a3[] = { g_cornell, "-o", notdir, LONG, NULL };
    expect(a3, 5, "plain_file");
    const char *a4[] = { scene, "-o", scene, LONG, NULL }; /* the scene as -o: refused by its extension */
    expect(a4, 1, "scene_copy.gltf: unknown output extension '.gltf'");
    const char *a5[] = { g_cornell, "-o", good, "--png", missing, LONG, NULL };
    expect(a5, 5, "no_such_folder");
    const char *a6[] = { g_cornell, "-o", good, "--aolp", dir, LONG, NULL };
    expect(a6, 5, "a_folder");
    const char *a7[] = { g_cornell, "-o", good, "--profile-json", missing, LONG, NULL };
    expect(a7, 5, "no_such_folder");
    /* The polarization camera's files: OUT_pol045.exr is a directory. */
    char pol[512];
    path_in_dir(pol, sizeof pol, "first_pol045.exr");
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", pol);
    assert_int_equal(system(cmd), 0);
    const char *a8[] = { g_cornell, "-o", good, "--polarization-camera", LONG, NULL };
    expect(a8, 5, "first_pol045.exr");
    /* One file as two outputs (the later write would replace the earlier): refused, naming both options. */
    char aolp_exr[512], aolp_dot[512];
    path_in_dir(aolp_exr, sizeof aolp_exr, "pa.exr");
    snprintf(aolp_dot, sizeof aolp_dot, "%s/./pa.exr", g_dir);
    const char *d1[] = { g_cornell, "-o", aolp_exr, "--aolp", aolp_exr, LONG, NULL };
    expect(d1, 5, "of -o and of --aolp");
    const char *d2[] = { g_cornell, "-o", good, "--aolp", aolp_exr, "--dolp", aolp_dot, LONG, NULL };
    expect(d2, 5, "of --aolp and of --dolp");
    path_in_dir(pol, sizeof pol, "first_pol090.exr");
    const char *d3[] = { g_cornell, "-o", good, "--polarization-camera", "--dolp", pol, LONG, NULL };
    expect(d3, 5, "first_pol090.exr");
    const char *a9[] = { g_cornell, "-o", good, "--env", good, LONG, NULL };
    write_file("first.exr", "x", 1);
    expect(a9, 5, "first.exr");
    if (geteuid() != 0) {
        path_in_dir(ro, sizeof ro, "read_only.exr");
        write_file("read_only.exr", "x", 1);
        assert_int_equal(chmod(ro, 0444), 0);
        const char *a10[] = { g_cornell, "-o", ro, LONG, NULL };
        expect(a10, 5, "read_only.exr");
    } else {
        fprintf(stderr, "test_output_paths_checked_first: running as root: the unwritable-file case is skipped\n");
    }
#undef LONG
    size_t after_bytes = 0;
    char *after = gj_read_file(scene, &after_bytes);
    assert_non_null(after);
    assert_int_equal(after_bytes, scene_bytes);
    assert_memory_equal(after, before, scene_bytes);
    free(before);
    free(after);
    struct stat sb;
    assert_int_equal(stat(good, &sb), 0);
    assert_int_equal(sb.st_size, 1); /* never written */
}

/* A buffer uri outside the scene's folder: exit 2 naming the uri; --allow-outside-paths lets
 * it load (then the missing device gives exit 3). */
static void test_outside_paths(void **state)
{
    (void)state;
    char sub[512], scene[600], out[512], cmd[1400];
    path_in_dir(sub, sizeof sub, "inner");
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", sub);
    assert_int_equal(system(cmd), 0);
    write_bin("up.bin", 0.0f, 2, 48);
    write_gltf("inner/up.gltf", "../up.bin", 48, NULL);
    snprintf(scene, sizeof scene, "%s/up.gltf", sub);
    path_in_dir(out, sizeof out, "up.exr");
    const char *a[] = { scene, "-o", out, "--quiet", "--device", "no-such-device-xyz", NULL };
    expect(a, 2, "'../up.bin' is outside");
    const char *b[] = { scene, "-o", out, "--quiet", "--device", "no-such-device-xyz", "--allow-outside-paths", NULL };
    expect(b, 3, "no-such-device-xyz");
}

/* Messages that name the file and the problem: a directory as the scene (was "out of memory"),
 * a file that is not glTF (printed its raw bytes), an undecodable texture (named no uri), an
 * invalid KHR_materials_ior (named no file). */
static void test_messages_name_the_problem(void **state)
{
    (void)state;
    char p[512], out[512];
    path_in_dir(out, sizeof out, "msg.exr");
    const char *a[] = { p, "-o", out, "--quiet", "--spp", "1", "--width", "8", "--height", "8", NULL };
    snprintf(p, sizeof p, "%s", g_dir);
    expect(a, 2, "is a directory");
    const unsigned char junk[8] = { 0x89, 0x01, 0xfe, 'x', 0x00, 0x7f, 0xc3, 0x28 };
    write_file("junk.gltf", junk, sizeof junk);
    path_in_dir(p, sizeof p, "junk.gltf");
    char *err = NULL;
    assert_int_equal(run_render(a, &err, 0), 2);
    assert_non_null(strstr(err, "junk.gltf: not a glTF file"));
    for (const char *c = err; *c; c++) assert_true(*c == '\n' || (*c >= 0x20 && *c < 0x7f));
    free(err);
    write_bin("msg.bin", 0.0f, 2, 48);
    char mat[256];
    snprintf(mat, sizeof mat, "\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}");
    write_gltf("msg_tex.gltf", "msg.bin", 48, mat);
    /* write_gltf names its texture missing_texture.png: give it the broken bytes */
    write_file("missing_texture.png", "\x89PNG\r\n\x1a\ngarbage garbage garbage", 31);
    path_in_dir(p, sizeof p, "msg_tex.gltf");
    expect(a, 2, "'missing_texture.png'");
    write_gltf("msg_ior.gltf", "msg.bin", 48, "\"extensions\":{\"KHR_materials_ior\":{\"ior\":0.5}}");
    path_in_dir(p, sizeof p, "msg_ior.gltf");
    expect(a, 2, "msg_ior.gltf: material");
    expect(a, 2, "KHR_materials_ior");
}

/* Polarimetric outputs with scalar transport (--no-polarization or GJPT_NO_POLARIZATION=1)
 * are refused (they were written, silently unpolarized). */
static void test_polarimetry_needs_polarization(void **state)
{
    (void)state;
    char out[512], png[512];
    path_in_dir(out, sizeof out, "scalar.exr");
    path_in_dir(png, sizeof png, "scalar_aolp.png");
    const char *opt[][2] = { { "--stokes", NULL }, { "--analyzer", "30" }, { "--polarization-camera", NULL },
                             { "--aolp", png }, { "--dolp", png } };
    for (int k = 0; k < 5; k++) {
        const char *a[] = { g_cornell, "-o", out, "--quiet", "--no-polarization", opt[k][0], opt[k][1], NULL };
        expect(a, 1, opt[k][0]);
    }
    setenv("GJPT_NO_POLARIZATION", "1", 1);
    const char *b[] = { g_cornell, "-o", out, "--quiet", "--stokes", NULL };
    expect(b, 1, "GJPT_NO_POLARIZATION");
    unsetenv("GJPT_NO_POLARIZATION");
}

/* The pixel type of an EXR's first channel. */
static exr_pixel_type_t exr_first_pixel_type(const char *path)
{
    exr_context_t ctxt;
    assert_int_equal(exr_start_read(&ctxt, path, NULL), EXR_ERR_SUCCESS);
    const exr_attr_chlist_t *chl;
    assert_int_equal(exr_get_channels(ctxt, 0, &chl), EXR_ERR_SUCCESS);
    exr_pixel_type_t t = chl->entries[0].pixel_type;
    for (int c = 0; c < chl->num_channels; c++) assert_int_equal(chl->entries[c].pixel_type, t);
    exr_finish(&ctxt);
    return t;
}

/* The EXR is float by default (as Mitsuba's and Cycles'); --exr-half writes half and warns,
 * with a count, when values above 65504 became inf. */
static void test_exr_float_default_half_warns(void **state)
{
    (void)state;
    char scene[512], fl[512], hf[512], e[512];
    write_bin("bright.bin", 0.0f, 2, 48);
    write_gltf("bright.gltf", "bright.bin", 48, NULL);
    path_in_dir(scene, sizeof scene, "bright.gltf");
    path_in_dir(fl, sizeof fl, "bright_float.exr");
    path_in_dir(hf, sizeof hf, "bright_half.exr");
    const char *a[] = { scene, "-o", fl, "--spp", "1", "--width", "8", "--height", "8", "--env-color",
                        "100000,100000,100000", "--quiet", NULL };
    const char *b[] = { scene, "-o", hf, "--spp", "1", "--width", "8", "--height", "8", "--env-color",
                        "100000,100000,100000", "--exr-half", "--quiet", NULL };
    char *err = NULL;
    int rc = run_render(a, &err, 0);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    assert_null(strstr(err, "65504"));
    free(err);
    assert_int_equal(exr_first_pixel_type(fl), EXR_PIXEL_FLOAT);
    gj_exr_image img;
    assert_int_equal(gj_exr_read(fl, &img, e, sizeof e), 0);
    float hi = 0.0f;
    for (int i = 0; i < img.width * img.height * img.channels; i++) {
        assert_true(isfinite(img.pixels[i]));
        if (img.pixels[i] > hi) hi = img.pixels[i];
    }
    assert_true(hi > 65504.0f);
    gj_exr_image_free(&img);
    rc = run_render(b, &err, 0);
    if (rc || !strstr(err, "65504")) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    assert_non_null(strstr(err, "warning"));
    assert_non_null(strstr(err, "65504"));
    assert_non_null(strstr(err, "bright_half.exr"));
    free(err);
    assert_int_equal(exr_first_pixel_type(hf), EXR_PIXEL_HALF);
    unlink(hf); /* its inf values are meant: not for the suite's every-EXR-is-finite check */
}

/* SIGTERM (timeout, Slurm, Kubernetes) and SIGHUP stop as SIGINT does: the passes
 * completed are written, exit 128 + the signal. */
static void test_sigterm_sighup(void **state)
{
    (void)state;
    const int sigs[2] = { SIGTERM, SIGHUP };
    const int codes[2] = { 143, 129 };
    const char *names[2] = { "SIGTERM", "SIGHUP" };
    for (int k = 0; k < 2; k++) {
        char out[512], e[512];
        path_in_dir(out, sizeof(out), k ? "hup.exr" : "term.exr");
        const char *b[] = { g_cornell, "-o", out, "--spp", "1000000", "--width", "16", "--height", "16",
                            "--quiet", NULL };
        char *err = NULL;
        int rc = run_render_signal(b, &err, 2.0, sigs[k]);
        if (rc != codes[k]) fprintf(stderr, "%s: exit %d, stderr:\n%s\n", names[k], rc, err);
        assert_int_equal(rc, codes[k]);
        assert_non_null(strstr(err, names[k]));
        free(err);
        gj_exr_image img;
        assert_int_equal(gj_exr_read(out, &img, e, sizeof(e)), 0);
        assert_true(img.spp > 0);
        gj_exr_image_free(&img);
    }
}

/* -o's extension picks the format; an unknown one, none, or an EXR-only option with a PNG or
 * PFM is a usage error (exit 1) found before the scene is read: the scene here does not exist,
 * which would be exit 2. Nothing is written. */
static void test_output_extension_refused_first(void **state)
{
    (void)state;
    char jpg[512], none[512], png[512], pfm[512];
    path_in_dir(jpg, sizeof jpg, "out.jpg");
    path_in_dir(none, sizeof none, "out");
    path_in_dir(png, sizeof png, "refused.png");
    path_in_dir(pfm, sizeof pfm, "refused.pfm");
    const char *missing = "/nonexistent/scene.gltf";
    const char *a1[] = { missing, "-o", jpg, "--quiet", NULL };
    expect(a1, 1, "out.jpg: unknown output extension '.jpg' (accepted: .exr, .png, .pfm)");
    const char *a2[] = { missing, "-o", none, "--quiet", NULL };
    expect(a2, 1, "has no extension (accepted: .exr, .png, .pfm)");
    const char *a3[] = { missing, "-o", png, "--xyz", "--quiet", NULL };
    expect(a3, 1, "refused.png: --xyz is written only into an EXR");
    const char *a4[] = { missing, "-o", png, "--stokes", "--quiet", NULL };
    expect(a4, 1, "--stokes is written only into an EXR");
    const char *a5[] = { missing, "-o", pfm, "--exr-half", "--quiet", NULL };
    expect(a5, 1, "refused.pfm: --exr-half is written only into an EXR; a PFM file");
    const char *a6[] = { missing, "-o", png, "--quiet", NULL }; /* a good extension: on to the scene */
    expect(a6, 2, "scene.gltf");
    /* the film's state goes only into an EXR */
    const char *a7[] = { missing, "-o", png, "--keep-state", "--quiet", NULL };
    expect(a7, 1, "refused.png: --keep-state keeps the film's state, which only an EXR holds");
    const char *a8[] = { missing, "-o", pfm, "--samples", "0:2", "--quiet", NULL };
    expect(a8, 1, "--samples keeps the film's state");
    const char *a9[] = { missing, "-o", png, "--resume", missing, "--quiet", NULL };
    expect(a9, 1, "--resume keeps the film's state");
    const char *a10[] = { "merge", missing, "-o", png, NULL };
    expect(a10, 1, "refused.png: the merge's output is an .exr");
    const char *names[] = { jpg, none, png, pfm };
    for (int k = 0; k < 4; k++) {
        struct stat sb;
        assert_int_not_equal(stat(names[k], &sb), 0);
    }
}

static void render_ok(const char *const *args)
{
    char *err = NULL;
    int rc = run_render(args, &err, 0);
    if (rc) fprintf(stderr, "render: exit %d\n%s\n", rc, err);
    free(err);
    assert_int_equal(rc, 0);
}

static char *metadata_value(const char *path, const char *key)
{
    gj_render_metadata m;
    char e[1024];
    if (gj_render_metadata_read(path, &m, e, sizeof e)) fail_msg("%s", e);
    const char *v = gj_metadata_get(&m, key);
    if (!v) fail_msg("%s: no %s", path, key);
    char *copy = strdup(v);
    gj_metadata_free(&m);
    return copy;
}

static void expect_metadata(const char *path, const char *key, const char *want)
{
    char *v = metadata_value(path, key);
    if (strcmp(v, want)) fprintf(stderr, "%s: %s = '%s', expected '%s'\n", path, key, v, want);
    assert_string_equal(v, want);
    free(v);
}

/* The same render (seed, device) as an EXR with a --png preview, as -o X.PNG (upper case) and
 * as -o X.pfm: the PNG is the preview byte for byte (pixels and header record), the PFM holds
 * the EXR's values bit for bit; the polarization camera's files take -o's format. */
static void test_output_png_and_pfm(void **state)
{
    (void)state;
    char exr[512], prev[512], png[512], pfm[512], pol[512], f[512];
    path_in_dir(exr, sizeof exr, "fmt.exr");
    path_in_dir(prev, sizeof prev, "fmt_preview.png");
    path_in_dir(png, sizeof png, "FMT.PNG");
    path_in_dir(pfm, sizeof pfm, "fmt.pfm");
    path_in_dir(pol, sizeof pol, "polcam.png");
#define SAME "--spp", "2", "--width", "16", "--height", "12", "--seed", "3", "--exposure", "1", "--quiet"
    const char *a[] = { g_cornell, "-o", exr, "--png", prev, SAME, NULL };
    const char *b[] = { g_cornell, "-o", png, SAME, NULL };
    const char *c[] = { g_cornell, "-o", pfm, SAME, "--polarization-camera", NULL };
    const char *d[] = { g_cornell, "-o", pol, SAME, "--polarization-camera", NULL };
#undef SAME
    render_ok(a);
    render_ok(b);
    render_ok(c);
    render_ok(d);
    size_t n1, n2;
    char *p1 = gj_read_file(prev, &n1), *p2 = gj_read_file(png, &n2);
    assert_non_null(p1);
    assert_non_null(p2);
    assert_memory_equal(p2, "\x89PNG\r\n\x1a\n", 8);
    assert_int_equal(n1, n2);
    assert_memory_equal(p1, p2, n1);
    free(p1);
    free(p2);
    expect_metadata(png, "gjpt/exposure", "1");
    expect_metadata(png, "gjpt/spp", "2");
    gj_exr_image img;
    char e[1024];
    assert_int_equal(gj_exr_read(exr, &img, e, sizeof e), 0);
    int w = 0, h = 0;
    float *rgb = NULL;
    assert_int_equal(gj_pfm_read(pfm, &w, &h, &rgb, e, sizeof e), 0);
    assert_int_equal(w, 16);
    assert_int_equal(h, 12);
    assert_int_equal(img.channels, 3);
    assert_memory_equal(rgb, img.pixels, (size_t)w * h * 3 * sizeof(float));
    double sum = 0;
    for (int i = 0; i < w * h * 3; i++) sum += rgb[i];
    assert_true(sum > 0.0);
    free(rgb);
    gj_exr_image_free(&img);
    gj_render_metadata m;
    assert_int_not_equal(gj_render_metadata_read(pfm, &m, e, sizeof e), 0);
    assert_non_null(strstr(e, "PFM file has no room for metadata"));
    const char *pfms[] = { "fmt_pol000.pfm", "fmt_pol045.pfm", "fmt_pol090.pfm", "fmt_pol135.pfm", "fmt_mosaic.pfm" };
    for (int k = 0; k < 5; k++) {
        path_in_dir(f, sizeof f, pfms[k]);
        assert_int_equal(gj_pfm_read(f, &w, &h, &rgb, e, sizeof e), 0);
        free(rgb);
    }
    /* each polarization-camera image records its own analyzer */
    const char *pngs[] = { "polcam_pol000.png", "polcam_pol045.png", "polcam_pol090.png", "polcam_pol135.png",
                           "polcam_mosaic.png" };
    const char *analyzer[] = { "0", "45", "90", "135", "mosaic" };
    for (int k = 0; k < 5; k++) {
        path_in_dir(f, sizeof f, pngs[k]);
        char *o = metadata_value(f, "gjpt/options"), v[32];
        assert_int_equal(gj_options_get(o, "analyzer", v, sizeof v), 0);
        assert_string_equal(v, analyzer[k]);
        free(o);
    }
    char *o = metadata_value(pol, "gjpt/options");
    assert_non_null(strstr(o, " analyzer=none "));
    free(o);
}

/* The FNV-1a chain over the files, as render_metadata.h states it, computed here. */
static uint64_t hash_files(const char *const *paths, int n)
{
    uint64_t h = GJ_FNV1A64_INIT;
    for (int i = 0; i < n; i++) {
        size_t size = 0;
        char *d = gj_read_file(paths[i], &size);
        if (!d) fail_msg("cannot read %s", paths[i]);
        h = gj_hash_file_part(h, d, size);
        free(d);
    }
    return h;
}

/* The header record of an EXR and a PNG: version, seed, spp, the canonical options exactly, the
 * scene, its hash over the glTF, its buffer and the environment map, the device. */
static void test_header_metadata(void **state)
{
    (void)state;
    char out[512], png[512], env[512], bin[1024], out2[512], e[1024];
    path_in_dir(out, sizeof out, "meta.exr");
    path_in_dir(png, sizeof png, "meta.png");
    path_in_dir(out2, sizeof out2, "meta2.exr");
    path_in_dir(env, sizeof env, "sky.exr");
    snprintf(bin, sizeof bin, "%.*s.bin", (int)strlen(g_cornell) - 5, g_cornell);
    float sky[4 * 2 * 3];
    for (int i = 0; i < 24; i++) sky[i] = 0.1f * (float)(i % 5);
    assert_int_equal(gj_exr_write(env, 4, 2, sky, NULL, e, sizeof e), 0);
    const char *a[] = { g_cornell, "-o", out, "--png", png, "--spp", "2", "--width", "16", "--height", "8",
                        "--seed", "9", "--max-depth", "3", "--rr-depth", "2", "--env", env, "--quiet", NULL };
    render_ok(a);
    const char *files[3] = { g_cornell, bin, env };
    char hash[32];
    gj_hash_format(hash_files(files, 3), hash, sizeof hash);
    const char *files_outputs[2] = { out, png };
    for (int k = 0; k < 2; k++) {
        const char *f = files_outputs[k];
        expect_metadata(f, "gjpt/version", GJPT_VERSION);
        expect_metadata(f, "gjpt/seed", "9");
        expect_metadata(f, "gjpt/spp", "2");
        expect_metadata(f, "gjpt/sppRequested", "2");
        expect_metadata(f, "gjpt/options", "width=16 height=8 camera=0 max-depth=3 rr-depth=2 polarization=1 "
                                           "analyzer=none env=map fixed-lambda=0 cl-options=");
        expect_metadata(f, "gjpt/scene", g_cornell);
        expect_metadata(f, "gjpt/sceneHash", hash);
        expect_metadata(f, "gjpt/env", env);
        char *dev = metadata_value(f, "gjpt/device");
        assert_non_null(strstr(dev, " / "));
        free(dev);
    }
    /* the scene alone without --env; a colour and an analyzer in the options */
    const char *b[] = { g_cornell, "-o", out2, "--spp", "1", "--width", "8", "--height", "8", "--env-color",
                        "0.5,0.25,1", "--analyzer", "30", "--quiet", NULL };
    render_ok(b);
    gj_hash_format(hash_files(files, 2), hash, sizeof hash);
    expect_metadata(out2, "gjpt/sceneHash", hash);
    expect_metadata(out2, "gjpt/options", "width=8 height=8 camera=0 max-depth=8 rr-depth=1 polarization=1 "
                                          "analyzer=30 env=color:0.5,0.25,1 fixed-lambda=0 cl-options=");
    expect_metadata(out2, "gjpt/seed", "0");
    gj_render_metadata m;
    assert_int_equal(gj_render_metadata_read(out2, &m, e, sizeof e), 0);
    assert_null(gj_metadata_get(&m, "gjpt/env"));
    gj_metadata_free(&m);
}

static int setup(void **state)
{
    (void)state;
    snprintf(g_dir, sizeof(g_dir), "/tmp/gjpt_cli_XXXXXX");
    if (!mkdtemp(g_dir)) return -1;
    const char *r = getenv("GJPT_RENDER");
    snprintf(g_render, sizeof(g_render), "%s", r ? r : GJPT_SOURCE_DIR "/build/render");
    snprintf(g_cornell, sizeof(g_cornell), "%s/tests/data/render/cornell.gltf", GJPT_SOURCE_DIR);
    /* the options in the header record would show these */
    unsetenv("GJPT_CL_OPTIONS");
    unsetenv("GJPT_FIXED_LAMBDA");
    unsetenv("GJPT_NO_POLARIZATION");
    if (access(g_render, X_OK)) {
        fprintf(stderr, "test_cl_cli: %s is not built (make build/render)\n", g_render);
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

/* --spectral: bad values refused with exit 1 naming the option and the value; S0..S3
 * channels of the bins' centres with polarization, S0 alone and no handedness without;
 * a warning with --analyzer. */
static void test_spectral_option(void **state)
{
    (void)state;
    char out[512];
    path_in_dir(out, sizeof out, "spectral.exr");
    const char *bad[] = { "0", "4701", "abc", "300:700:10", "400:700:7", "700:400:10", "400:700:0", "1:2" };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        const char *a[] = { g_cornell, "-o", out, "--quiet", "--spectral", bad[k], NULL };
        char quoted[64];
        snprintf(quoted, sizeof quoted, "--spectral: '%s'", bad[k]);
        expect(a, 1, quoted);
    }
    const char *none[] = { g_cornell, "-o", out, "--spectral", NULL };
    expect(none, 1, "--spectral needs a value");

    char list[4096], err[512], val[64];
    int n = 0;
    const char *pol[] = { g_cornell, "-o", out, "--quiet", "--width", "8", "--height", "8", "--spp", "1",
                          "--spectral", "400:700:100", NULL };
    char *e = NULL;
    assert_int_equal(run_render(pol, &e, 0), 0);
    free(e);
    assert_int_equal(gj_exr_channel_list(out, list, sizeof list, &n, err, sizeof err), 0);
    assert_int_equal(n, 3 + 12);
    for (int j = 0; j < 4; j++)
        for (int c = 450; c <= 650; c += 100) {
            char name[32];
            snprintf(name, sizeof name, "S%d.%dnm", j, c);
            if (!strstr(list, name)) fail_msg("%s: no channel %s in %s", out, name, list);
        }
    assert_int_equal(gj_exr_read_string_attr(out, "spectralLayoutVersion", val, sizeof val, err, sizeof err), 0);
    assert_string_equal(val, "1.0");
    assert_int_equal(gj_exr_read_string_attr(out, "emissiveUnits", val, sizeof val, err, sizeof err), 0);
    assert_string_equal(val, "W.m^-2.sr^-1");
    assert_int_equal(gj_exr_read_string_attr(out, "polarisationHandedness", val, sizeof val, err, sizeof err), 0);
    assert_string_equal(val, "left");

    const char *scalar[] = { g_cornell, "-o", out, "--quiet", "--width", "8", "--height", "8", "--spp", "1",
                             "--spectral", "400:700:100", "--no-polarization", NULL };
    assert_int_equal(run_render(scalar, &e, 0), 0);
    free(e);
    assert_int_equal(gj_exr_channel_list(out, list, sizeof list, &n, err, sizeof err), 0);
    assert_int_equal(n, 3 + 3);
    assert_non_null(strstr(list, "S0.550nm"));
    assert_null(strstr(list, "S1."));
    assert_int_not_equal(gj_exr_read_string_attr(out, "polarisationHandedness", val, sizeof val, err, sizeof err), 0);

    const char *an[] = { g_cornell, "-o", out, "--quiet", "--width", "8", "--height", "8", "--spp", "1",
                         "--spectral", "4", "--analyzer", "30", NULL };
    expect(an, 0, "--spectral with --analyzer");
}

/* ---- The glTF material model's CLI (default lighting line, --material-report, variants) ---- */

/* Runs render with args; stdout and stderr into *out and *err (malloc'd). Returns the exit code. */
static int run_render_stdout(const char *const *args, char **out, char **err)
{
    return gj_test_run_child_io(g_render, g_dir, args, out, err, 0, 0);
}

static void assert_has(const char *hay, const char *needle)
{
    if (!strstr(hay, needle)) fprintf(stderr, "'%s' not in:\n%s\n", needle, hay);
    assert_non_null(strstr(hay, needle));
}

/* render says which rule lit the scene: a glow-only emissive texture (WaterBottle-like) gets the
 * white environment, always said; the Cornell box its own light, said unless --quiet. */
static void test_lighting_rule_line(void **state)
{
    (void)state;
    const int xy[4] = {2, 3, 9, 12};
    gj_test_write_png(g_dir, "glow.png", 16, 16, xy, 2, 255);
    const float lo[3] = {-0.05f, 0.0f, -0.05f}, hi[3] = {0.05f, 0.26f, 0.05f};
    gj_test_quad q[6];
    gj_test_box_quads(lo, hi, 0, q);
    const char *scene = gj_test_write_quads(g_dir, "glow", q, 6,
                                            "[{\"emissiveFactor\":[1,1,1],\"emissiveTexture\":{\"index\":0}}]",
                                            "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"glow.png\"}]", NULL);
    char path[512], exr[512];
    snprintf(path, sizeof path, "%s", scene);
    path_in_dir(exr, sizeof exr, "glow.exr");
    char *out, *err;
    const char *a[] = { path, "-o", exr, "--spp", "4", "--width", "8", "--height", "8", "--quiet", NULL };
    assert_int_equal(run_render_stdout(a, &out, &err), 0);
    assert_has(err, "glow.gltf has no light bright enough (emitters: 12 triangles");
    assert_has(err, "lit by a uniform white environment");
    free(out);
    free(err);
    /* the bottle is lit: its mean is well above what its 2 lit texels of 256 emit */
    gj_exr_image img;
    char e[256];
    assert_int_equal(gj_exr_read(exr, &img, e, sizeof e), 0);
    double mean = 0.0;
    for (int i = 0; i < img.width * img.height * img.channels; i++) mean += img.pixels[i];
    mean /= img.width * img.height * img.channels;
    gj_exr_image_free(&img);
    assert_true(mean > 0.1);

    path_in_dir(exr, sizeof exr, "cb_rule.exr");
    const char *b[] = { g_cornell, "-o", exr, "--spp", "1", "--width", "8", "--height", "8", NULL };
    assert_int_equal(run_render_stdout(b, &out, &err), 0);
    assert_has(err, "is lit by its emitters (2 triangles, brightest material's mean radiance");
    assert_null(strstr(err, "white environment\n"));
    free(out);
    free(err);
    const char *c[] = { g_cornell, "-o", exr, "--spp", "1", "--width", "8", "--height", "8", "--quiet", NULL };
    assert_int_equal(run_render_stdout(c, &out, &err), 0);
    assert_null(strstr(err, "lit by"));
    free(out);
    free(err);
}

/* --material-report: without -o it prints (stdout) and exits 0 without a device; with -o it also
 * renders. */
static void test_material_report_cli(void **state)
{
    (void)state;
    const gj_test_quad q = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, 0};
    const char *scene = gj_test_write_quads(g_dir, "report", &q, 1,
                                            "[{\"name\":\"cc\",\"extensions\":{\"KHR_materials_clearcoat\":{}}}]",
                                            "\"extensionsUsed\":[\"KHR_materials_clearcoat\"]", NULL);
    char path[512], exr[512];
    snprintf(path, sizeof path, "%s", scene);
    path_in_dir(exr, sizeof exr, "report.exr");
    unlink(exr);
    char *out, *err;
    const char *a[] = { path, "--material-report", NULL };
    assert_int_equal(run_render_stdout(a, &out, &err), 0);
    assert_has(out, "report.gltf: 1 material(s)\nmaterial 0 'cc' (2 triangles):\n");
    assert_has(out, "  KHR_materials_clearcoat: honoured (a second dielectric interface, ior 1.5, GGX of "
                    "clearcoatRoughness, over the whole base; clearcoatTexture, clearcoatRoughnessTexture and "
                    "clearcoatNormalTexture per hit)\n");
    free(out);
    free(err);
    struct stat sb;
    assert_int_not_equal(stat(exr, &sb), 0);
    const char *b[] = { path, "--material-report", "-o", exr, "--spp", "1", "--width", "4", "--height", "4",
                        "--quiet", NULL };
    assert_int_equal(run_render_stdout(b, &out, &err), 0);
    assert_has(out, "material 0 'cc'");
    assert_int_equal(stat(exr, &sb), 0);
    free(out);
    free(err);
}

/* --list-variants, --variant NAME (the quad's colour changes), an unknown name (exit 1). */
static void test_variants_cli(void **state)
{
    (void)state;
    const gj_test_quad q = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, 0};
    const char *scene = gj_test_write_quads(
        g_dir, "variants", &q, 1,
        "[{\"name\":\"red\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.9,0.05,0.05,1]}},"
        "{\"name\":\"blue\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.05,0.05,0.9,1]}}]",
        "\"extensionsUsed\":[\"KHR_materials_variants\"],\"extensions\":{\"KHR_materials_variants\":"
        "{\"variants\":[{\"name\":\"Crimson\"},{\"name\":\"Navy\"}]}}",
        "{\"KHR_materials_variants\":{\"mappings\":[{\"material\":1,\"variants\":[1]}]}}");
    char path[512], exr[512];
    snprintf(path, sizeof path, "%s", scene);
    char *out, *err;
    const char *a[] = { path, "--list-variants", NULL };
    assert_int_equal(run_render_stdout(a, &out, &err), 0);
    assert_has(out, "2 variant(s)");
    assert_has(out, "\n  0 Crimson\n  1 Navy\n");
    free(out);
    free(err);
    path_in_dir(exr, sizeof exr, "variant.exr");
    const char *b[] = { path, "-o", exr, "--variant", "Teal", NULL };
    assert_int_equal(run_render_stdout(b, &out, &err), 1);
    assert_has(err, "--variant 'Teal' is not one of the file's variants: 0 'Crimson', 1 'Navy'");
    free(out);
    free(err);
    /* red by default and under Crimson (unmapped), blue under Navy */
    const char *names[] = { NULL, "Crimson", "Navy" };
    for (int v = 0; v < 3; v++) {
        const char *c[16] = { path, "-o", exr, "--spp", "64", "--width", "8", "--height", "8", "--quiet" };
        if (names[v]) { c[10] = "--variant"; c[11] = names[v]; }
        assert_int_equal(run_render_stdout(c, &out, &err), 0);
        free(out);
        free(err);
        gj_exr_image img;
        char e[256];
        assert_int_equal(gj_exr_read(exr, &img, e, sizeof e), 0);
        double r = 0.0, bl = 0.0; /* the central 2 x 2 pixels: the quad (around it, the white environment) */
        for (int y = 3; y <= 4; y++)
            for (int x = 3; x <= 4; x++) {
                const float *px = img.pixels + ((size_t)y * img.width + x) * img.channels;
                r += px[0];
                bl += px[2];
            }
        gj_exr_image_free(&img);
        if (v < 2) assert_true(r > 3.0 * bl);
        else assert_true(bl > 3.0 * r);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_bad_scenes),
        cmocka_unit_test(test_bad_device),
        cmocka_unit_test(test_device_memory),
        cmocka_unit_test(test_render_outputs),
        cmocka_unit_test(test_polarimetric_outputs),
        cmocka_unit_test(test_time_limit_and_interrupt),
        cmocka_unit_test(test_sigterm_sighup),
        cmocka_unit_test(test_output_paths_checked_first),
        cmocka_unit_test(test_exr_float_default_half_warns),
        cmocka_unit_test(test_outside_paths),
        cmocka_unit_test(test_messages_name_the_problem),
        cmocka_unit_test(test_polarimetry_needs_polarization),
        cmocka_unit_test(test_spectral_option),
        cmocka_unit_test(test_output_extension_refused_first),
        cmocka_unit_test(test_output_png_and_pfm),
        cmocka_unit_test(test_header_metadata),
        cmocka_unit_test(test_lighting_rule_line),
        cmocka_unit_test(test_material_report_cli),
        cmocka_unit_test(test_variants_cli),
    };
    return cmocka_run_group_tests_name("cl_cli", tests, setup, teardown);
}
