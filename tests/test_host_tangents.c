/* Vertex tangents (host/scene/tangents.c, the loader's TANGENT):
 *  - one triangle's tangent and bitangent from its UVs, against the hand-computed values;
 *  - generated on a quad: (1, 0, 0) with w = +1 for the plain UV map, (-1, 0, 0) with w = -1
 *    for the mirrored one (u -> 1 - u), an orthogonal unit tangent where the UVs are degenerate,
 *    none at all when no material needs them;
 *  - TANGENT from a glTF file, through a node's rotation (xyz) and a mirroring scale (w negated);
 *  - AnisotropyStrengthTest (Khronos, tangents in the file): the generated tangents against
 *    the file's (MikkTSpace) ones; NormalTangentTest (no TANGENT): generated,
 *    unit, orthogonal to the normals; KHR_materials_anisotropy read, no unsupported-extension
 *    warning. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "common/test_util.h"
#include "scene/scene.h"
#include "scene/tangents.h"

#define EXTERNAL GJPT_SOURCE_DIR "/../shared/scenes-external/"

static void test_triangle_tangent(void **state)
{
    (void)state;
    const float p0[3] = {0, 0, 0}, p1[3] = {2, 0, 0}, p2[3] = {2, 1, 0};
    const float u0[2] = {0, 1}, u1[2] = {1, 1}, u2[2] = {1, 0};
    double t[3], b[3];
    assert_int_equal(gj_triangle_tangent(p0, p1, p2, u0, u1, u2, t, b), 1);
    /* e1 = (2,0,0), e2 = (2,1,0); du = (1, 1), dv = (0, -1): dP/du = (2,0,0), dP/dv = (0,-1,0) */
    const double te[3] = {2, 0, 0}, be[3] = {0, 1, 0};
    for (int k = 0; k < 3; k++) {
        assert_true(fabs(t[k] - te[k]) < 1e-12);
        assert_true(fabs(b[k] - be[k]) < 1e-12);
    }
    const float z[2] = {0.3f, 0.3f};
    assert_int_equal(gj_triangle_tangent(p0, p1, p2, z, z, z, t, b), 0);
}

/* A quad in z = 0 (x in [0, 2], y in [0, 1]), normals +z, one material. */
static void make_quad(gj_scene *s, const float uv[4][2], float strength)
{
    memset(s, 0, sizeof *s);
    snprintf(s->path, sizeof s->path, "<quad>");
    const float P[12] = {0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0};
    const uint32_t I[6] = {0, 1, 2, 0, 2, 3};
    s->num_vertices = 4;
    s->positions = malloc(sizeof P);
    memcpy(s->positions, P, sizeof P);
    s->normals = calloc(12, sizeof(float));
    for (int v = 0; v < 4; v++) s->normals[3 * v + 2] = 1;
    s->texcoords0 = malloc(8 * sizeof(float));
    s->texcoords1 = malloc(8 * sizeof(float));
    for (int v = 0; v < 4; v++)
        for (int k = 0; k < 2; k++) s->texcoords0[2 * v + k] = s->texcoords1[2 * v + k] = uv[v][k];
    s->num_triangles = 2;
    s->indices = malloc(sizeof I);
    memcpy(s->indices, I, sizeof I);
    s->tri_material = calloc(2, sizeof(int32_t));
    s->num_materials = 1;
    s->materials = malloc(sizeof(gj_material));
    s->materials[0] = gj_test_lambert(0.5f);
    s->materials[0].anisotropy_strength = strength;
    s->tangents = calloc(16, sizeof(float)); /* as the loader leaves it: w = 0, none from the file */
}

static void expect_tangents(const gj_scene *s, double x, double y, double z, float w)
{
    for (size_t v = 0; v < s->num_vertices; v++) {
        gj_test_assert_vec3(s->tangents + 4 * v, x, y, z, 1e-6);
        assert_true(s->tangents[4 * v + 3] == w);
    }
}

static void test_generated_quad(void **state)
{
    (void)state;
    char err[256];
    /* glTF UVs: v grows downward, so y up is v decreasing */
    const float plain[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    const float mirrored[4][2] = {{1, 1}, {0, 1}, {0, 0}, {1, 0}};
    const float flat[4][2] = {{0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}};
    gj_scene s;
    make_quad(&s, plain, 0.5f);
    assert_int_equal(gj_scene_tangents(&s, err, sizeof err), 0);
    expect_tangents(&s, 1, 0, 0, 1.0f); /* bitangent cross(n, t) w = +y = -dP/dv */
    gj_scene_free(&s);
    make_quad(&s, mirrored, 0.5f);
    assert_int_equal(gj_scene_tangents(&s, err, sizeof err), 0);
    expect_tangents(&s, -1, 0, 0, -1.0f); /* cross(+z, -x) = -y: w = -1 keeps the bitangent +y */
    gj_scene_free(&s);
    make_quad(&s, flat, 0.5f);
    assert_int_equal(gj_scene_tangents(&s, err, sizeof err), 0);
    for (int v = 0; v < 4; v++) {
        const float *t = s.tangents + 4 * v;
        assert_true(fabsf(t[0] * t[0] + t[1] * t[1] + t[2] * t[2] - 1) < 1e-6f && fabsf(t[2]) < 1e-6f);
        assert_true(t[3] == 1.0f);
    }
    gj_scene_free(&s);
    make_quad(&s, plain, 0.0f); /* no normal map, no anisotropy: no tangents kept */
    assert_int_equal(gj_scene_tangents(&s, err, sizeof err), 0);
    assert_null(s.tangents);
    gj_scene_free(&s);
}

/* A glTF quad with TANGENT (1, 0, 0, +1) at 3 nodes: identity, rotated 90 deg about z, mirrored
 * in x; its material has KHR_materials_anisotropy. */
static void write_tangent_gltf(const char *dir, char *path, size_t n)
{
    char bin[512];
    snprintf(bin, sizeof bin, "%s/quad.bin", dir);
    snprintf(path, n, "%s/quad.gltf", dir);
    const float P[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, N[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const float T[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    const float TG[16] = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
    const uint32_t I[6] = {0, 1, 2, 0, 2, 3};
    FILE *f = fopen(bin, "wb");
    assert_non_null(f);
    fwrite(P, 4, 12, f);
    fwrite(N, 4, 12, f);
    fwrite(T, 4, 8, f);
    fwrite(TG, 4, 16, f);
    fwrite(I, 4, 6, f);
    fclose(f);
    f = fopen(path, "wb");
    assert_non_null(f);
    fprintf(f,
            "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_materials_anisotropy\"],\"scene\":0,"
            "\"scenes\":[{\"nodes\":[0,1,2]}],"
            "\"nodes\":[{\"mesh\":0},{\"mesh\":0,\"rotation\":[0,0,0.70710678,0.70710678],\"translation\":[3,0,0]},"
            "{\"mesh\":0,\"scale\":[-1,1,1],\"translation\":[-3,0,0]}],"
            "\"materials\":[{\"extensions\":{\"KHR_materials_anisotropy\":{\"anisotropyStrength\":0.6,"
            "\"anisotropyRotation\":0.25}}}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2,\"TANGENT\":3},"
            "\"indices\":4,\"material\":0}]}],"
            "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[0,0,0],"
            "\"max\":[1,1,0]},{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
            "{\"bufferView\":2,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
            "{\"bufferView\":3,\"componentType\":5126,\"count\":4,\"type\":\"VEC4\"},"
            "{\"bufferView\":4,\"componentType\":5125,\"count\":6,\"type\":\"SCALAR\"}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},{\"buffer\":0,\"byteOffset\":48,"
            "\"byteLength\":48},{\"buffer\":0,\"byteOffset\":96,\"byteLength\":32},{\"buffer\":0,\"byteOffset\":128,"
            "\"byteLength\":64},{\"buffer\":0,\"byteOffset\":192,\"byteLength\":24}],"
            "\"buffers\":[{\"uri\":\"quad.bin\",\"byteLength\":216}]}");
    fclose(f);
}

static void test_loaded_tangents(void **state)
{
    (void)state;
    char dir[] = "/tmp/gjpt_tangents_XXXXXX", path[600];
    assert_non_null(mkdtemp(dir));
    write_tangent_gltf(dir, path, sizeof path);
    gj_scene s;
    gj_test_load_scene(path, &s);
    assert_int_equal(s.num_vertices, 12);
    assert_non_null(s.tangents);
    assert_true(s.warnings == NULL || !strstr(s.warnings, "KHR_materials_anisotropy"));
    assert_true(fabsf(s.materials[0].anisotropy_strength - 0.6f) < 1e-7f);
    assert_true(fabsf(s.materials[0].anisotropy_rotation - 0.25f) < 1e-7f);
    assert_non_null(s.material_notes);
    assert_non_null(strstr(s.material_notes[0], "KHR_materials_anisotropy: honoured"));
    /* node 0: as in the file; node 1: rotated to +y; node 2: mirrored to -x with w = -1 */
    const double want[3][4] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {-1, 0, 0, -1}};
    for (int node = 0; node < 3; node++)
        for (int v = 0; v < 4; v++) {
            const float *t = s.tangents + 4 * (4 * node + v);
            gj_test_assert_vec3(t, want[node][0], want[node][1], want[node][2], 1e-6);
            assert_true(t[3] == (float)want[node][3]);
        }
    gj_scene_free(&s);
    unlink(path);
    char bin[600];
    snprintf(bin, sizeof bin, "%s/quad.bin", dir);
    unlink(bin);
    rmdir(dir);
}

/* Generated against the file's tangents: the angle between them per vertex, the w agreement. */
static void compare_with_file(const char *rel, double max_p95_deg, double min_w_agree)
{
    gj_scene s;
    gj_test_load_scene(rel, &s);
    assert_non_null(s.tangents);
    size_t nv = s.num_vertices;
    float *file = malloc(nv * 4 * sizeof(float));
    memcpy(file, s.tangents, nv * 4 * sizeof(float));
    for (size_t v = 0; v < nv; v++) s.tangents[4 * v + 3] = 0.0f; /* as if the file had none */
    char err[256];
    assert_int_equal(gj_scene_tangents(&s, err, sizeof err), 0);
    double *ang = malloc(nv * sizeof(double));
    size_t n = 0, agree = 0;
    for (size_t v = 0; v < nv; v++) {
        if (file[4 * v + 3] == 0.0f || s.tangents[4 * v + 3] == 0.0f) continue;
        double d = 0;
        for (int k = 0; k < 3; k++) d += (double)file[4 * v + k] * s.tangents[4 * v + k];
        ang[n++] = acos(fmin(1.0, fmax(-1.0, d))) * 180 / M_PI;
        agree += file[4 * v + 3] == s.tangents[4 * v + 3];
    }
    assert_true(n > 0);
    /* sort for the median and the 95th percentile */
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && ang[j - 1] > ang[j]; j--) {
            double t = ang[j];
            ang[j] = ang[j - 1];
            ang[j - 1] = t;
        }
    double med = ang[n / 2], p95 = ang[(size_t)(0.95 * (n - 1))];
    printf("%s: %zu vertices: generated vs file tangent angle median %.3f deg, 95%% %.3f deg, max %.2f deg; "
           "w agrees at %.2f%%\n", rel, n, med, p95, ang[n - 1], 100.0 * agree / n);
    assert_true(med < max_p95_deg && p95 < max_p95_deg);
    assert_true((double)agree / n >= min_w_agree);
    free(ang);
    free(file);
    gj_scene_free(&s);
}

static void test_against_khronos_tangents(void **state)
{
    (void)state;
    /* UV spheres without mirror seams: the same as mikktspace to its float output (measured 0.02 deg) */
    compare_with_file(EXTERNAL "AnisotropyStrengthTest/glTF/AnisotropyStrengthTest.gltf", 0.1, 1.0);
}

static void test_khronos_scenes(void **state)
{
    (void)state;
    gj_scene s;
    gj_test_load_scene(EXTERNAL "AnisotropyStrengthTest/glTF/AnisotropyStrengthTest.gltf", &s);
    assert_true(s.warnings == NULL || !strstr(s.warnings, "KHR_materials_anisotropy"));
    int aniso = 0;
    for (size_t m = 0; m < s.num_materials; m++) aniso += s.materials[m].anisotropy_strength > 0.0f;
    printf("AnisotropyStrengthTest: %d of %zu materials anisotropic\n", aniso, s.num_materials);
    assert_true(aniso > 0);
    gj_scene_free(&s);
    gj_test_load_scene(EXTERNAL "NormalTangentTest/glTF/NormalTangentTest.gltf", &s);
    assert_non_null(s.tangents); /* no TANGENT in the file: generated for the normal-mapped material */
    size_t bad = 0;
    for (size_t v = 0; v < s.num_vertices; v++) {
        const float *t = s.tangents + 4 * v, *nn = s.normals + 3 * v;
        double l = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), d = t[0] * nn[0] + t[1] * nn[1] + t[2] * nn[2];
        bad += fabs(l - 1) > 1e-5 || fabs(d) > 1e-5 || fabsf(fabsf(t[3]) - 1) != 0.0f;
    }
    assert_int_equal(bad, 0);
    gj_scene_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_triangle_tangent),
        cmocka_unit_test(test_generated_quad),
        cmocka_unit_test(test_loaded_tangents),
        cmocka_unit_test(test_against_khronos_tangents),
        cmocka_unit_test(test_khronos_scenes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
