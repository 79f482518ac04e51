/* What the loader says about the extensions a user's file brings: the per-material report of
 * what was honoured, ignored or approximated (gj_scene.material_notes, render
 * --material-report), KHR_materials_variants (gj_scene_load_gltf_opts with a variant), and the
 * compressed meshes and textures gjpt cannot decode (Draco, meshopt, KTX2, WebP): refused with
 * the extension and the conversion named, or loaded from their fallback. The files are written by
 * the test (tests/common/gltf_writer.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "common/gltf_writer.h"
#include "common/test_util.h"
#include "scene/material_report.h"
#include "scene/scene.h"

static const char *g_dir;

static const gj_test_quad k_quad = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, 0};

static void write_bytes(const char *name, const void *data, size_t n)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", g_dir, name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    fwrite(data, 1, n, f);
    fclose(f);
}

/* A load that fails: the message names the file and contains every needle. */
static void expect_refused(const char *path, const char *const *needles)
{
    gj_scene s;
    char err[1024];
    int rc = gj_scene_load_gltf(path, &s, err, sizeof err);
    for (int i = 0; needles[i]; i++)
        if (rc == 0 || !strstr(err, needles[i])) fail_msg("%s: rc %d, message '%s', expected '%s'", path, rc, err, needles[i]);
    assert_non_null(strstr(err, path));
    gj_scene_free(&s);
}

static const char *note(const gj_scene *s, size_t m)
{
    assert_true(m < s->num_materials);
    assert_non_null(s->material_notes);
    assert_non_null(s->material_notes[m]);
    return s->material_notes[m];
}

static void assert_contains(const char *hay, const char *needle)
{
    if (!strstr(hay, needle)) fail_msg("'%s' not in:\n%s", needle, hay);
}

/* ---- --material-report ------------------------------------------------------------------- */

static void test_material_report(void **state)
{
    (void)state;
    gj_test_write_png(g_dir, "t.png", 4, 4, NULL, 0, 0);
    const char *mats =
        "[{\"name\":\"coated\",\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,"
        "\"extensions\":{\"KHR_texture_transform\":{\"scale\":[2,2]}}}},"
        "\"normalTexture\":{\"index\":0},\"occlusionTexture\":{\"index\":0},\"alphaMode\":\"BLEND\","
        "\"extensions\":{\"KHR_materials_clearcoat\":{\"clearcoatFactor\":1},"
        "\"KHR_materials_specular\":{\"specularFactor\":0.5,\"specularTexture\":{\"index\":0}},"
        "\"KHR_materials_sheen\":{}}},"
        "{\"name\":\"glass\",\"extensions\":{\"KHR_materials_transmission\":{\"transmissionFactor\":1},"
        "\"KHR_materials_ior\":{\"ior\":1.5},\"KHR_materials_dispersion\":{\"dispersion\":20}},"
        "\"emissiveTexture\":{\"index\":0}}]";
    const char *extra = "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"t.png\"}],"
                        "\"extensionsUsed\":[\"KHR_materials_clearcoat\",\"KHR_materials_specular\","
                        "\"KHR_materials_sheen\",\"KHR_materials_transmission\",\"KHR_materials_ior\","
                        "\"KHR_materials_dispersion\",\"KHR_texture_transform\"]";
    gj_test_quad q[2] = {k_quad, k_quad};
    q[1].material = 1;
    const char *path = gj_test_write_quads(g_dir, "report", q, 2, mats, extra, NULL);
    gj_scene s;
    gj_test_load_scene(path, &s);
    const char *a = note(&s, 0);
    assert_contains(a, "KHR_materials_clearcoat: honoured (a second dielectric interface, ior 1.5");
    assert_contains(a, "KHR_materials_sheen: honoured (Charlie sheen");
    assert_contains(a, "KHR_materials_specular: approximated");
    assert_contains(a, "baseColorTexture (texture 0 't.png', TEXCOORD_0, KHR_texture_transform): honoured");
    assert_contains(a, "normalTexture (texture 0 't.png', TEXCOORD_0): honoured");
    assert_contains(a, "occlusionTexture (texture 0 't.png', TEXCOORD_0): ignored");
    assert_contains(a, "specularTexture (texture 0 't.png', TEXCOORD_0): ignored");
    assert_contains(a, "alphaMode BLEND: approximated: rendered OPAQUE");
    const char *b = note(&s, 1);
    assert_contains(b, "KHR_materials_transmission: approximated");
    assert_contains(b, "KHR_materials_ior: honoured");
    assert_contains(b, "KHR_materials_dispersion: honoured");
    assert_contains(b, "emissiveTexture (texture 0 't.png', TEXCOORD_0): ignored: emissiveFactor is 0");
    assert_null(strstr(b, "clearcoat"));

    /* The printed report: a header, each material with its triangle count and its lines. */
    char rp[512];
    snprintf(rp, sizeof rp, "%s/report.txt", g_dir);
    FILE *f = fopen(rp, "w+");
    assert_non_null(f);
    gj_scene_material_report(&s, "report.gltf", f);
    rewind(f);
    char text[8192];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    assert_contains(text, "report.gltf: 2 material(s)\n");
    assert_contains(text, "material 0 'coated' (2 triangles):\n  pbrMetallicRoughness");
    assert_contains(text, "\n  KHR_materials_clearcoat: honoured");
    assert_contains(text, "material 1 'glass' (2 triangles):\n");
    gj_scene_free(&s);
}

/* A Khronos sample with clearcoat: the loader's notes on a real file (skipped without ../shared). */
static void test_material_report_clearcoat_sample(void **state)
{
    (void)state;
    const char *path = GJPT_SOURCE_DIR "/../shared/scenes-external/ClearCoatTest/glTF/ClearCoatTest.gltf";
    struct stat st;
    if (stat(path, &st) != 0) skip();
    gj_scene s;
    gj_test_load_scene(path, &s);
    assert_int_equal(s.num_materials, 19);
    size_t coated = 0, normal = 0;
    for (size_t m = 0; m < s.num_materials; m++) {
        if (strstr(note(&s, m), "KHR_materials_clearcoat: honoured")) coated++;
        if (strstr(note(&s, m), "normalTexture") && strstr(note(&s, m), "honoured (tangent space")) normal++;
    }
    assert_int_equal(coated, 6); /* the six *_Coated materials (the file's JSON) */
    assert_true(normal >= 1);    /* BaseNorm_Base */
    gj_scene_free(&s);
}

/* ---- KHR_materials_variants ------------------------------------------------------------- */

static const char *write_variants(void)
{
    const char *mats = "[{\"name\":\"red\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[1,0,0,1]}},"
                       "{\"name\":\"blue\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0,0,1,1]}},"
                       "{\"name\":\"green\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0,1,0,1]}}]";
    const char *extra = "\"extensionsUsed\":[\"KHR_materials_variants\"],"
                        "\"extensions\":{\"KHR_materials_variants\":{\"variants\":[{\"name\":\"Red\"},"
                        "{\"name\":\"Blue\"},{\"name\":\"Unmapped\"}]}}";
    const char *prim = "{\"KHR_materials_variants\":{\"mappings\":[{\"material\":0,\"variants\":[0]},"
                       "{\"material\":1,\"variants\":[1]}]}}";
    gj_test_quad q[2] = {k_quad, k_quad};
    q[0].material = 2; /* green by default */
    q[1].material = 2;
    return gj_test_write_quads(g_dir, "variants", q, 2, mats, extra, prim);
}

static int load_variant(const char *path, const char *variant, gj_scene *s, char *err, size_t n)
{
    gj_scene_load_options o = {0, variant};
    return gj_scene_load_gltf_opts(path, s, &o, err, n);
}

static void test_variants(void **state)
{
    (void)state;
    const char *path = write_variants();
    char err[1024];
    gj_scene s;
    /* no variant: the primitives' own material, the variants listed */
    assert_int_equal(load_variant(path, NULL, &s, err, sizeof err), 0);
    assert_int_equal(s.num_variants, 3);
    assert_string_equal(s.variant_names[0], "Red");
    assert_string_equal(s.variant_names[1], "Blue");
    assert_string_equal(s.variant_names[2], "Unmapped");
    assert_int_equal(s.variant, -1);
    assert_int_equal(s.num_triangles, 4);
    for (size_t t = 0; t < 4; t++) assert_int_equal(s.tri_material[t], 2);
    assert_null(s.warnings); /* KHR_materials_variants is supported */
    gj_scene_free(&s);
    /* each variant replaces the material of every triangle */
    const struct { const char *name; int material; } cases[] = {{"Red", 0}, {"Blue", 1}, {"Unmapped", 2}};
    for (size_t c = 0; c < 3; c++) {
        assert_int_equal(load_variant(path, cases[c].name, &s, err, sizeof err), 0);
        assert_int_equal(s.variant, (int)c);
        for (size_t t = 0; t < s.num_triangles; t++) assert_int_equal(s.tri_material[t], cases[c].material);
        gj_scene_free(&s);
    }
    /* an unknown name: its own return code, the variants named */
    assert_int_equal(load_variant(path, "Purple", &s, err, sizeof err), GJ_SCENE_UNKNOWN_VARIANT);
    assert_contains(err, path);
    assert_contains(err, "'Purple' is not one of the file's variants: 0 'Red', 1 'Blue', 2 'Unmapped'");
    assert_int_equal(s.num_triangles, 0);
    gj_scene_free(&s);
    /* a file without variants */
    const char *plain = gj_test_write_quads(g_dir, "plain", &k_quad, 1, "[{}]", "", NULL);
    assert_int_equal(load_variant(plain, "Red", &s, err, sizeof err), GJ_SCENE_UNKNOWN_VARIANT);
    assert_contains(err, "the file has no variants");
    gj_scene_free(&s);
}

/* A mapping to a material that is not there is a load error naming the primitive. */
static void test_variant_bad_mapping(void **state)
{
    (void)state;
    const char *extra = "\"extensions\":{\"KHR_materials_variants\":{\"variants\":[{\"name\":\"A\"}]}}";
    const char *prim = "{\"KHR_materials_variants\":{\"mappings\":[{\"material\":7,\"variants\":[0]}]}}";
    const char *path = gj_test_write_quads(g_dir, "badmap", &k_quad, 1, "[{}]", extra, prim);
    char err[1024];
    gj_scene s;
    assert_int_equal(load_variant(path, "A", &s, err, sizeof err), -1);
    assert_contains(err, "mappings[0]: material 7 out of range (1 materials)");
    gj_scene_free(&s);
}

/* ---- compressed meshes and textures ------------------------------------------------------- */

static void test_required_compression_refused(void **state)
{
    (void)state;
    const struct { const char *ext, *tool; } cases[] = {
        {"KHR_draco_mesh_compression", "gltf-transform/cli copy"},
        {"EXT_meshopt_compression", "gltf-transform/cli copy"},
        {"KHR_texture_basisu", "ktxdecompress"},
        {"EXT_texture_webp", "gltf-transform/cli png"},
    };
    for (size_t i = 0; i < 4; i++) {
        char extra[256];
        snprintf(extra, sizeof extra, "\"extensionsUsed\":[\"%s\"],\"extensionsRequired\":[\"%s\"]", cases[i].ext,
                 cases[i].ext);
        const char *path = gj_test_write_quads(g_dir, "required", &k_quad, 1, "[{}]", extra, NULL);
        const char *needles[] = {"required extension", cases[i].ext, cases[i].tool, "docs/scenes.md", NULL};
        expect_refused(path, needles);
    }
}

/* Draco only used, with the plain accessors as the fallback: the fallback is loaded. Without
 * data in them (POSITION without a bufferView) the primitive is refused. */
static void test_draco_fallback(void **state)
{
    (void)state;
    const char *extra = "\"extensionsUsed\":[\"KHR_draco_mesh_compression\"]";
    const char *prim = "{\"KHR_draco_mesh_compression\":{\"bufferView\":0,\"attributes\":{\"POSITION\":0}}}";
    const char *path = gj_test_write_quads(g_dir, "draco", &k_quad, 1, "[{}]", extra, prim);
    gj_scene s;
    gj_test_load_scene(path, &s);
    assert_int_equal(s.num_triangles, 2);
    gj_test_assert_close(s.positions[3], 1.0, 0.0);
    assert_non_null(s.warnings);
    assert_contains(s.warnings, "'KHR_draco_mesh_compression' is used but not supported: its uncompressed fallback");
    gj_scene_free(&s);
    /* the same with POSITION's bufferView removed (as a Draco-only file has it) */
    char p[512];
    snprintf(p, sizeof p, "%s/draco.gltf", g_dir);
    FILE *f = fopen(p, "rb");
    char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    char *at = strstr(buf, "{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"");
    assert_non_null(at);
    memmove(at + 1, at + 16, strlen(at + 16) + 1); /* drop "\"bufferView\":0," */
    write_bytes("draco_only.gltf", buf, strlen(buf));
    snprintf(p, sizeof p, "%s/draco_only.gltf", g_dir);
    const char *needles[] = {"KHR_draco_mesh_compression without an uncompressed fallback", "gltf-transform", NULL};
    expect_refused(p, needles);
}

/* EXT_meshopt_compression only used: a bufferView whose own buffer is the (empty) fallback. */
static void test_meshopt_without_fallback(void **state)
{
    (void)state;
    const char *extra = "\"extensionsUsed\":[\"EXT_meshopt_compression\"]";
    const char *path = gj_test_write_quads(g_dir, "meshopt", &k_quad, 1, "[{}]", extra, NULL);
    char buf[8192];
    FILE *f = fopen(path, "rb");
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    /* view 0 (POSITION) into a second buffer of 48 bytes that is only the compressed stream's fallback */
    char *at = strstr(buf, "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48}");
    assert_non_null(at);
    const char *repl = "{\"buffer\":1,\"byteOffset\":0,\"byteLength\":48,\"extensions\":{\"EXT_meshopt_compression\":"
                       "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48,\"byteStride\":12,\"count\":4,"
                       "\"mode\":\"ATTRIBUTES\"}}}";
    char out[16384];
    size_t pre = (size_t)(at - buf);
    const char *rest = at + strlen("{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48}");
    char *bufs = strstr(rest, "\"buffers\":[");
    assert_non_null(bufs);
    char *close = strchr(bufs, ']');
    snprintf(out, sizeof out, "%.*s%s%.*s,{\"byteLength\":48,\"extensions\":{\"EXT_meshopt_compression\":"
             "{\"fallback\":true}}}%s", (int)pre, buf, repl, (int)(close - rest), rest, close);
    write_bytes("meshopt_only.gltf", out, strlen(out));
    char p[512];
    snprintf(p, sizeof p, "%s/meshopt_only.gltf", g_dir);
    const char *needles[] = {"EXT_meshopt_compression", "gltf-transform", NULL};
    expect_refused(p, needles);
    /* a fallback buffer that loads but is shorter than the view: named by the loader itself */
    char *fb = strstr(out, "{\"byteLength\":48,\"extensions\":{\"EXT_meshopt_compression\":{\"fallback\":true}}}");
    assert_non_null(fb);
    char out2[16384];
    snprintf(out2, sizeof out2, "%.*s{\"uri\":\"data:application/octet-stream;base64,AAAA\",\"byteLength\":3}%s",
             (int)(fb - out), out, fb + strlen("{\"byteLength\":48,\"extensions\":{\"EXT_meshopt_compression\":"
                                              "{\"fallback\":true}}}"));
    write_bytes("meshopt_short.gltf", out2, strlen(out2));
    snprintf(p, sizeof p, "%s/meshopt_short.gltf", g_dir);
    const char *needles2[] = {"bufferView 0: EXT_meshopt_compression without uncompressed fallback data", "gltf-transform",
                              NULL};
    expect_refused(p, needles2);
}

static const unsigned char k_webp[16] = {'R', 'I', 'F', 'F', 8, 0, 0, 0, 'W', 'E', 'B', 'P', 'V', 'P', '8', 'L'};
static const unsigned char k_ktx2[16] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n', 0, 0, 0, 0};

/* WebP / KTX2 only used, the texture's "source" a PNG: the PNG is loaded. */
static void test_texture_fallback_loaded(void **state)
{
    (void)state;
    const int xy[2] = {1, 0};
    gj_test_write_png(g_dir, "fallback.png", 2, 1, xy, 1, 255);
    write_bytes("tex.webp", k_webp, sizeof k_webp);
    write_bytes("tex.ktx2", k_ktx2, sizeof k_ktx2);
    const char *exts[] = {"EXT_texture_webp", "KHR_texture_basisu"};
    const char *files[] = {"tex.webp", "tex.ktx2"};
    const char *mimes[] = {"image/webp", "image/ktx2"};
    for (int i = 0; i < 2; i++) {
        char extra[512];
        snprintf(extra, sizeof extra,
                 "\"extensionsUsed\":[\"%s\"],\"textures\":[{\"source\":0,\"extensions\":{\"%s\":{\"source\":1}}}],"
                 "\"images\":[{\"uri\":\"fallback.png\"},{\"uri\":\"%s\",\"mimeType\":\"%s\"}]",
                 exts[i], exts[i], files[i], mimes[i]);
        const char *path = gj_test_write_quads(g_dir, "texfallback", &k_quad, 1,
                                               "[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}}]",
                                               extra, NULL);
        gj_scene s;
        gj_test_load_scene(path, &s);
        assert_int_equal(s.num_textures, 1);
        assert_int_equal(s.textures[0].width, 2);
        assert_int_equal(s.textures[0].height, 1);
        assert_int_equal(s.textures[0].rgba[0], 0);
        assert_int_equal(s.textures[0].rgba[4], 255);
        assert_contains(s.warnings, "its uncompressed fallback is loaded");
        gj_scene_free(&s);
    }
}

/* A texture whose only image is WebP or KTX2 (no PNG/JPEG source) is refused, naming the image, the
 * format and the conversion; one with only the extension's source is white with a warning saying so. */
static void test_texture_without_fallback(void **state)
{
    (void)state;
    write_bytes("only.webp", k_webp, sizeof k_webp);
    write_bytes("only.ktx2", k_ktx2, sizeof k_ktx2);
    const char *files[] = {"only.webp", "only.ktx2"};
    const char *kinds[] = {"is WebP (EXT_texture_webp)", "is KTX2 (KHR_texture_basisu)"};
    for (int i = 0; i < 2; i++) {
        char extra[256];
        snprintf(extra, sizeof extra, "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"%s\"}]", files[i]);
        const char *path = gj_test_write_quads(g_dir, "texonly", &k_quad, 1,
                                               "[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}}]",
                                               extra, NULL);
        const char *needles[] = {files[i], kinds[i], "docs/scenes.md", NULL};
        expect_refused(path, needles);
    }
    const char *extra = "\"extensionsUsed\":[\"EXT_texture_webp\"],"
                        "\"textures\":[{\"extensions\":{\"EXT_texture_webp\":{\"source\":0}}}],"
                        "\"images\":[{\"uri\":\"only.webp\"}]";
    const char *path = gj_test_write_quads(g_dir, "webp_ext_only", &k_quad, 1,
                                           "[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}}]",
                                           extra, NULL);
    gj_scene s;
    gj_test_load_scene(path, &s);
    assert_int_equal(s.textures[0].width, 1);
    assert_contains(s.warnings, "texture 0: no image source we can decode (only a EXT_texture_webp source");
    assert_contains(note(&s, 0), "no decodable image: 1x1 white");
    gj_scene_free(&s);
}

int main(void)
{
    g_dir = gj_test_temp_dir("gltf_ext");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_material_report),
        cmocka_unit_test(test_material_report_clearcoat_sample),
        cmocka_unit_test(test_variants),
        cmocka_unit_test(test_variant_bad_mapping),
        cmocka_unit_test(test_required_compression_refused),
        cmocka_unit_test(test_draco_fallback),
        cmocka_unit_test(test_meshopt_without_fallback),
        cmocka_unit_test(test_texture_fallback_loaded),
        cmocka_unit_test(test_texture_without_fallback),
    };
    int failed = cmocka_run_group_tests_name("host_gltf_extensions", tests, NULL, NULL);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    if (!failed && system(cmd) != 0) fprintf(stderr, "could not remove %s\n", g_dir);
    return failed;
}
