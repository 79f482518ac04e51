/* glTF scene loading (host/scene/scene.h): the public Khronos sample scenes, the
 * benchmark scenes, hand-made feature files and bad input.
 *
 * Expected numbers were read from the files independently of the loader (the
 * JSON and .bin read with Python's json/struct, PNGs decoded with zlib), as the
 * comments say. Data: tests/data/scenes/ (see its README.md). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "scene/scene.h"
#include "common/test_util.h"

#define DATA GJPT_SOURCE_DIR "/tests/data/scenes/"

static void load_ok(const char *rel, gj_scene *s)
{
    char path[1024];
    snprintf(path, sizeof path, "%s%s", DATA, rel);
    gj_test_load_scene(path, s);
}

/* A bad file: non-zero return, one line naming the file and containing `what`. */
static void load_bad(const char *rel, const char *what)
{
    char path[1024], err[1024];
    snprintf(path, sizeof path, "%s%s", DATA, rel);
    gj_scene s;
    memset(&s, 0x5a, sizeof s); /* the loader must not trust what is there */
    int rc = gj_scene_load_gltf(path, &s, err, sizeof err);
    if (rc == 0 || !strstr(err, what) || !strstr(err, path) || strchr(err, '\n'))
        print_error("%s: rc %d, message \"%s\", expected to contain \"%s\"\n", rel, rc, err, what);
    assert_int_not_equal(rc, 0);
    assert_non_null(strstr(err, path));
    assert_non_null(strstr(err, what));
    assert_null(strchr(err, '\n'));
    assert_int_equal(s.num_triangles, 0);
    assert_null(s.positions);
    gj_scene_free(&s); /* harmless after a failed load */
}

#define assert_close gj_test_assert_close
#define assert_vec3 gj_test_assert_vec3

static void assert_counts(const gj_scene *s, size_t verts, size_t tris, size_t mats, size_t texs,
                          size_t lights, size_t cams)
{
    if (s->num_vertices != verts || s->num_triangles != tris || s->num_materials != mats ||
        s->num_textures != texs || s->num_lights != lights || s->num_cameras != cams)
        print_error("counts v%zu t%zu m%zu x%zu l%zu c%zu\n", s->num_vertices, s->num_triangles,
                    s->num_materials, s->num_textures, s->num_lights, s->num_cameras);
    assert_int_equal(s->num_vertices, verts);
    assert_int_equal(s->num_triangles, tris);
    assert_int_equal(s->num_materials, mats);
    assert_int_equal(s->num_textures, texs);
    assert_int_equal(s->num_lights, lights);
    assert_int_equal(s->num_cameras, cams);
}

/* Every normal unit length; every triangle's stored normals on the front side
 * of cross(p1-p0, p2-p0) when the file's normals are consistent with its winding. */
static void assert_unit_normals(const gj_scene *s)
{
    for (size_t v = 0; v < s->num_vertices; ++v) {
        const float *n = &s->normals[3 * v];
        assert_close(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-5);
    }
}

static int front_facing(const gj_scene *s, size_t t)
{
    const uint32_t *i = &s->indices[3 * t];
    const float *p0 = &s->positions[3 * i[0]], *p1 = &s->positions[3 * i[1]], *p2 = &s->positions[3 * i[2]];
    double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    double g[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const float *n = &s->normals[3 * i[0]];
    return g[0] * n[0] + g[1] * n[1] + g[2] * n[2] > 0.0;
}

/* ---- Khronos sample scenes ------------------------------------------------------ */

/* Box: one mesh (24 vertices with normals, 36 indices), under a node with matrix
 * [1,0,0,0, 0,0,-1,0, 0,1,0,0, 0,0,0,1] (column-major), so world = (x, z, -y).
 * Vertex 0 = (-0.5,-0.5,0.5), normal (0,0,1); material "Red" baseColorFactor
 * (0.8,0,0,1), metallicFactor 0, roughness absent (1). */
static void test_box(void **state)
{
    (void)state;
    gj_scene a, b;
    load_ok("external/Box/glTF/Box.gltf", &a);
    load_ok("external/Box/glTF-Binary/Box.glb", &b);
    assert_counts(&a, 24, 12, 1, 0, 0, 0);
    assert_counts(&b, 24, 12, 1, 0, 0, 0);
    assert_vec3(&a.positions[0], -0.5, 0.5, 0.5, 1e-6);
    assert_vec3(&a.normals[0], 0.0, 1.0, 0.0, 1e-6);
    assert_vec3(a.bounds_min, -0.5, -0.5, -0.5, 1e-6);
    assert_vec3(a.bounds_max, 0.5, 0.5, 0.5, 1e-6);
    /* indices 0 1 2 3 2 1 */
    assert_int_equal(a.indices[0], 0);
    assert_int_equal(a.indices[3], 3);
    assert_int_equal(a.indices[5], 1);
    for (size_t t = 0; t < a.num_triangles; ++t) assert_true(front_facing(&a, t));
    assert_unit_normals(&a);
    const gj_material *m = &a.materials[0];
    assert_string_equal(m->name, "Red");
    assert_close(m->base_color[0], 0.8, 1e-6);
    assert_close(m->base_color[1], 0.0, 0.0);
    assert_close(m->base_color[3], 1.0, 0.0);
    assert_close(m->metallic, 0.0, 0.0);
    assert_close(m->roughness, 1.0, 0.0);
    assert_close(m->specular, 1.0, 0.0);
    assert_close(m->ior, 1.5, 0.0);
    assert_int_equal(m->alpha_mode, GJ_ALPHA_OPAQUE);
    assert_int_equal(m->double_sided, 0);
    assert_int_equal(m->base_color_tex.texture, -1);
    assert_string_equal(m->extras_json, "");
    assert_int_equal(a.has_emissive_triangles, 0);
    assert_null(a.warnings);
    /* .gltf and .glb hold the same data */
    assert_memory_equal(a.positions, b.positions, 3 * sizeof(float) * a.num_vertices);
    assert_memory_equal(a.normals, b.normals, 3 * sizeof(float) * a.num_vertices);
    assert_memory_equal(a.indices, b.indices, 3 * sizeof(uint32_t) * a.num_triangles);
    gj_scene_free(&a);
    gj_scene_free(&b);
}

/* BoxTextured: Box plus TEXCOORD_0 (vertex 0 = (6, 0)) and CesiumLogoFlat.png
 * (256x256 palette PNG; pixel (0,0) = (220,220,220), (200,37) = (108,173,223),
 * opaque), sampler magFilter 9729 (linear), wrap 10497 both. */
static void test_box_textured(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("external/BoxTextured/glTF/BoxTextured.gltf", &s);
    assert_counts(&s, 24, 12, 1, 1, 0, 0);
    assert_close(s.texcoords0[0], 6.0, 0.0);
    assert_close(s.texcoords0[1], 0.0, 0.0);
    assert_close(s.texcoords1[0], 6.0, 0.0); /* no TEXCOORD_1: copy of set 0 */
    const gj_material *m = &s.materials[0];
    assert_string_equal(m->name, "Texture");
    assert_int_equal(m->base_color_tex.texture, 0);
    assert_int_equal(m->base_color_tex.texcoord, 0);
    assert_close(m->base_color_tex.transform[0], 1.0, 0.0);
    assert_close(m->base_color_tex.transform[2], 0.0, 0.0);
    assert_close(m->base_color_tex.transform[4], 1.0, 0.0);
    const gj_texture *t = &s.textures[0];
    assert_int_equal(t->width, 256);
    assert_int_equal(t->height, 256);
    assert_int_equal(t->wrap_s, 10497);
    assert_int_equal(t->wrap_t, 10497);
    assert_int_equal(t->nearest, 0);
    const uint8_t *p00 = &t->rgba[0];
    const uint8_t *p = &t->rgba[4 * (37 * 256 + 200)];
    assert_int_equal(p00[0], 220);
    assert_int_equal(p00[1], 220);
    assert_int_equal(p00[2], 220);
    assert_int_equal(p00[3], 255);
    assert_int_equal(p[0], 108);
    assert_int_equal(p[1], 173);
    assert_int_equal(p[2], 223);
    assert_int_equal(p[3], 255);
    gj_scene_free(&s);
}

/* Cameras: a 2-triangle square without normals or material under rotation
 * quaternion (-0.383, 0, 0, 0.92375) (normalized: R(0,1,0) = (0, 0.706623, -0.707590));
 * camera 0 perspective (aspect 1, yfov 0.7, znear 0.01, zfar 100) at (0.5,0.5,3);
 * camera 1 orthographic (skipped with a warning). */
static void test_cameras(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("external/Cameras/glTF/Cameras.gltf", &s);
    /* flat normals: every triangle gets its own 3 vertices; plus the default material */
    assert_counts(&s, 6, 2, 1, 0, 0, 1);
    assert_string_equal(s.materials[0].name, "default");
    assert_int_equal(s.tri_material[0], 0);
    assert_int_equal(s.tri_material[1], 0);
    /* triangle 0 = indices (0,1,2) = (0,0,0), (1,0,0), (0,1,0) rotated */
    assert_vec3(&s.positions[0], 0, 0, 0, 1e-6);
    assert_vec3(&s.positions[3], 1, 0, 0, 1e-6);
    assert_vec3(&s.positions[6], 0, 0.706623, -0.707590, 1e-5);
    /* flat normal = R (0,0,1) = (0, 0.707590, 0.706623) */
    for (int v = 0; v < 6; ++v) assert_vec3(&s.normals[3 * v], 0, 0.707590, 0.706623, 1e-5);
    for (size_t t = 0; t < s.num_triangles; ++t) assert_true(front_facing(&s, t));
    const gj_camera *c = &s.cameras[0];
    assert_close(c->yfov, 0.7, 1e-7);
    assert_close(c->aspect, 1.0, 0.0);
    assert_close(c->znear, 0.01, 1e-9);
    assert_close(c->zfar, 100.0, 0.0);
    assert_vec3(&c->to_world[12], 0.5, 0.5, 3.0, 0.0);
    assert_close(c->to_world[0], 1.0, 0.0);
    assert_close(c->to_world[5], 1.0, 0.0);
    assert_non_null(s.warnings);
    assert_non_null(strstr(s.warnings, "orthographic"));
    gj_scene_free(&s);
}

/* DirectionalLight (glb): 3 meshes of 5374 vertices each... totals from the JSON:
 * 16122 vertices, 31800 triangles, 3 materials (baseColor 0.6 grey); light "Sun"
 * directional, colour (0.9,0.8,0.1), intensity 1, node rotation identity ->
 * direction (0,0,-1); camera yfov 0.65, aspect 1.777, znear 0.3, zfar 5 at (0,0,2).
 * KHR_lights_punctual is in extensionsRequired (supported). */
static void test_directional_light(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("external/DirectionalLight/glTF-Binary/DirectionalLight.glb", &s);
    assert_counts(&s, 16122, 31800, 3, 0, 1, 1);
    const gj_light *l = &s.lights[0];
    assert_int_equal(l->type, GJ_LIGHT_DIRECTIONAL);
    assert_vec3(l->color, 0.9, 0.8, 0.1, 1e-7);
    assert_close(l->intensity, 1.0, 0.0);
    assert_vec3(l->direction, 0, 0, -1, 1e-7);
    const gj_camera *c = &s.cameras[0];
    assert_close(c->yfov, 0.65, 1e-7);
    assert_close(c->aspect, 1.777, 1e-6);
    assert_close(c->znear, 0.3, 1e-7);
    assert_close(c->zfar, 5.0, 0.0);
    assert_vec3(&c->to_world[12], 0, 0, 2, 0.0);
    assert_close(s.materials[0].base_color[0], 0.6, 1e-6);
    assert_unit_normals(&s);
    gj_scene_free(&s);
}

/* IridescenceSuzanne (glb): 9963 vertices, 11808 triangles, 3 materials:
 *  0: ior 2.0, iridescence 1, iridescenceIor 1.33, thickness max 400 (min default 100),
 *     transmission 0, volume thickness 2, metallic 0, roughness 0.1, baseColor 0.4
 *  1: no ior (1.5), iridescence 1 / 1.33 / [100,400], metallic 1
 *  2: ior 1.5, iridescence 1 / 1.8 / [200,600] with thickness texture 0, transmission 1
 * one texture "noise" 1024x1024 (embedded PNG); one directional light, intensity 2, at (5,5,5). */
static void test_iridescence_suzanne(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("external/IridescenceSuzanne/glTF-Binary/IridescenceSuzanne.glb", &s);
    assert_counts(&s, 9963, 11808, 3, 1, 1, 0);
    const gj_material *m = s.materials;
    assert_close(m[0].ior, 2.0, 0.0);
    assert_close(m[1].ior, 1.5, 0.0);
    assert_close(m[2].ior, 1.5, 0.0);
    for (int i = 0; i < 3; ++i) {
        assert_close(m[i].iridescence, 1.0, 0.0);
        assert_close(m[i].thickness, 2.0, 0.0);
        assert_true(isinf(m[i].attenuation_distance));
    }
    assert_close(m[0].iridescence_ior, 1.33, 1e-6);
    assert_close(m[0].iridescence_thickness[0], 100.0, 0.0);
    assert_close(m[0].iridescence_thickness[1], 400.0, 0.0);
    assert_close(m[2].iridescence_ior, 1.8, 1e-6);
    assert_close(m[2].iridescence_thickness[0], 200.0, 0.0);
    assert_close(m[2].iridescence_thickness[1], 600.0, 0.0);
    assert_int_equal(m[2].iridescence_thickness_tex.texture, 0);
    assert_int_equal(m[0].iridescence_thickness_tex.texture, -1);
    assert_close(m[0].transmission, 0.0, 0.0);
    assert_close(m[2].transmission, 1.0, 0.0);
    assert_close(m[0].roughness, 0.1, 1e-7);
    assert_close(m[1].metallic, 1.0, 0.0);
    assert_close(m[0].base_color[0], 0.4, 1e-7);
    assert_int_equal(s.textures[0].width, 1024);
    assert_int_equal(s.textures[0].height, 1024);
    assert_int_equal(s.lights[0].type, GJ_LIGHT_DIRECTIONAL);
    assert_close(s.lights[0].intensity, 2.0, 0.0);
    assert_vec3(s.lights[0].position, 5, 5, 5, 0.0);
    assert_unit_normals(&s);
    gj_scene_free(&s);
}

/* MetalRoughSpheresNoTextures (glb): 528291 vertices, 1040409 triangles, 98 materials
 * (all doubleSided) and one primitive without material (-> the default, 99th). */
static void test_metal_rough_spheres(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("external/MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb", &s);
    assert_counts(&s, 528291, 1040409, 99, 0, 0, 0);
    for (int i = 0; i < 98; ++i) assert_int_equal(s.materials[i].double_sided, 1);
    assert_string_equal(s.materials[98].name, "default");
    assert_int_equal(s.materials[98].double_sided, 0);
    gj_scene_free(&s);
}

/* TextureCoordinateTest: 20 vertices, 10 triangles, 5 doubleSided materials
 * (BottomLeftMat = 1: baseColor (0, 0.16, 0.8, 1), texture 0), one 512x512 texture. */
static void test_texture_coordinate(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("external/TextureCoordinateTest/glTF/TextureCoordinateTest.gltf", &s);
    assert_counts(&s, 20, 10, 5, 1, 0, 0);
    for (int i = 0; i < 5; ++i) assert_int_equal(s.materials[i].double_sided, 1);
    assert_string_equal(s.materials[1].name, "BottomLeftMat");
    assert_close(s.materials[1].base_color[1], 0.16, 1e-7);
    assert_close(s.materials[1].base_color[2], 0.8, 1e-7);
    assert_int_equal(s.materials[1].base_color_tex.texture, 0);
    assert_int_equal(s.materials[0].base_color_tex.texture, -1);
    assert_int_equal(s.textures[0].width, 512);
    assert_int_equal(s.textures[0].height, 512);
    gj_scene_free(&s);
}

/* TransmissionTest (glb): 66902 vertices, 128775 triangles, 14 materials, 9 textures,
 * 1 camera (yfov 0.6024156808853149, aspect 1.3333333730697632); KHR_xmp used (warned).
 *  3 BlueTransWithMask: MASK (cutoff default 0.5), transmission 1 with texture 1,
 *    baseColor texture 2, doubleSided, roughness 0
 *  5 RedTransTextureRough: roughness absent (1), metallicRoughness texture 4
 *  13 LabelMaterial: emissiveFactor (1,1,1), emissive texture 8, roughness 0.9 */
static void test_transmission(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("external/TransmissionTest/glTF-Binary/TransmissionTest.glb", &s);
    assert_counts(&s, 66902, 128775, 14, 9, 0, 1);
    const gj_material *m = s.materials;
    assert_string_equal(m[3].name, "BlueTransWithMask");
    assert_int_equal(m[3].alpha_mode, GJ_ALPHA_MASK);
    assert_close(m[3].alpha_cutoff, 0.5, 0.0);
    assert_close(m[3].transmission, 1.0, 0.0);
    assert_int_equal(m[3].transmission_tex.texture, 1);
    assert_int_equal(m[3].base_color_tex.texture, 2);
    assert_int_equal(m[3].double_sided, 1);
    assert_close(m[3].roughness, 0.0, 0.0);
    assert_close(m[5].roughness, 1.0, 0.0);
    assert_int_equal(m[5].metallic_roughness_tex.texture, 4);
    assert_int_equal(m[0].double_sided, 0);
    assert_close(m[0].transmission, 0.0, 0.0);
    assert_string_equal(m[13].name, "LabelMaterial");
    assert_vec3(m[13].emissive, 1, 1, 1, 0.0);
    assert_int_equal(m[13].emissive_tex.texture, 8);
    assert_close(m[13].roughness, 0.9, 1e-7);
    assert_int_equal(s.has_emissive_triangles, 1);
    assert_close(s.cameras[0].yfov, 0.6024156808853149, 1e-7);
    assert_close(s.cameras[0].aspect, 1.3333333730697632, 1e-7);
    assert_non_null(s.warnings);
    assert_non_null(strstr(s.warnings, "KHR_xmp"));
    assert_string_equal(s.textures[0].name, "texture28577");
    assert_int_equal(s.textures[0].width, 2048);
    gj_scene_free(&s);
}

/* ---- benchmark scenes (shared/bench/scenes, copied) -------------------------------- */

/* cornell: 8 meshes of 4 or 24 vertices (72), 36 triangles; materials white, red,
 * green, light, all with KHR_materials_specular specularFactor 0; light emissive
 * (1, 0.7607168107902321, 0.36730135421765375) x strength 18.387; camera at
 * (0,0,3.9), yfov 0.6860478 (39.3077 deg), aspect 1. Light quad: y = 0.99. */
static void test_cornell(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("bench/cornell.gltf", &s);
    assert_counts(&s, 72, 36, 4, 0, 0, 1);
    const char *names[4] = {"white", "red", "green", "light"};
    for (int i = 0; i < 4; ++i) {
        assert_string_equal(s.materials[i].name, names[i]);
        assert_close(s.materials[i].specular, 0.0, 0.0);
        assert_close(s.materials[i].metallic, 0.0, 0.0);
        assert_close(s.materials[i].roughness, 1.0, 0.0);
        assert_int_equal(s.materials[i].double_sided, 0);
        assert_non_null(strstr(s.materials[i].extras_json, "\"mitsuba\""));
    }
    assert_vec3(s.materials[0].base_color, 0.885809, 0.698859, 0.666422, 1e-7);
    assert_vec3(s.materials[1].base_color, 0.570068, 0.0430135, 0.0443706, 1e-7);
    assert_vec3(s.materials[2].base_color, 0.105421, 0.37798, 0.076425, 1e-7);
    assert_vec3(s.materials[3].emissive, 18.387, 18.387 * 0.7607168107902321, 18.387 * 0.36730135421765375, 2e-6);
    assert_vec3(s.materials[0].emissive, 0, 0, 0, 0.0);
    assert_int_equal(s.has_emissive_triangles, 1);
    /* the last two triangles are the light's */
    assert_int_equal(s.tri_material[34], 3);
    assert_int_equal(s.tri_material[35], 3);
    assert_close(s.positions[3 * s.indices[3 * 35] + 1], 0.99, 1e-6);
    for (size_t t = 0; t < s.num_triangles; ++t) assert_true(front_facing(&s, t));
    assert_vec3(&s.cameras[0].to_world[12], 0, 0, 3.9, 1e-6);
    assert_close(s.cameras[0].yfov, 39.3077 * M_PI / 180.0, 1e-6);
    assert_close(s.cameras[0].aspect, 1.0, 0.0);
    assert_vec3(s.bounds_min, -1, -1.01, -1, 1e-6); /* large box: y = -0.4 - 0.61 */
    assert_vec3(s.bounds_max, 1, 1, 1, 1e-6);
    gj_scene_free(&s);
}

/* scenes/cornell_box.gltf (tools/make_cornell_box.py) is the same scene as the
 * benchmark's cornell.gltf: same triangles to float32 rounding (1.2e-7), materials,
 * emission and camera. */
static void test_default_scene(void **state)
{
    (void)state;
    gj_scene ours, ref;
    char path[1024], err[512];
    snprintf(path, sizeof path, "%s/scenes/cornell_box.gltf", GJPT_SOURCE_DIR);
    int rc = gj_scene_load_gltf(path, &ours, err, sizeof err);
    if (rc != 0) print_error("%s\n", err);
    assert_int_equal(rc, 0);
    load_ok("bench/cornell.gltf", &ref);
    assert_counts(&ours, 72, 36, 4, 0, 0, 1);
    assert_null(ours.warnings);
    for (size_t i = 0; i < 3 * ref.num_vertices; ++i) {
        assert_close(ours.positions[i], ref.positions[i], 2.4e-7);
        assert_close(ours.normals[i], ref.normals[i], 2e-7);
    }
    assert_memory_equal(ours.indices, ref.indices, 3 * sizeof(uint32_t) * ref.num_triangles);
    assert_memory_equal(ours.tri_material, ref.tri_material, sizeof(int32_t) * ref.num_triangles);
    assert_memory_equal(ours.texcoords0, ref.texcoords0, 2 * sizeof(float) * ref.num_vertices);
    for (int m = 0; m < 4; ++m) {
        assert_string_equal(ours.materials[m].name, ref.materials[m].name);
        assert_memory_equal(ours.materials[m].base_color, ref.materials[m].base_color, sizeof(float) * 4);
        assert_close(ours.materials[m].specular, 0.0, 0.0);
        for (int k = 0; k < 3; ++k) assert_close(ours.materials[m].emissive[k], ref.materials[m].emissive[k], 2e-6);
    }
    assert_memory_equal(ours.cameras[0].to_world, ref.cameras[0].to_world, sizeof(float) * 16);
    assert_close(ours.cameras[0].yfov, ref.cameras[0].yfov, 0.0);
    assert_int_equal(ours.has_emissive_triangles, 1);
    gj_scene_free(&ours);
    gj_scene_free(&ref);
}

/* polarizers: the sheet parameters survive in extras_json (up to ~260 bytes). */
static void test_polarizer_extras(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("bench/polarizers/crossed_hwp45.gltf", &s);
    assert_counts(&s, 16, 8, 4, 0, 0, 1);
    assert_null(s.warnings); /* nothing cut */
    assert_string_equal(s.materials[2].name, "mid_retarder");
    assert_non_null(strstr(s.materials[2].extras_json, "\"retardance_deg\":180.0"));
    assert_non_null(strstr(s.materials[3].extras_json,
                           "\"transmission_axis_world\":[6.123233995736766e-17,-1.0,0.0]"));
    assert_int_equal(s.materials[3].extras_json[strlen(s.materials[3].extras_json) - 1], '}');
    assert_vec3(s.materials[0].emissive, 1, 1, 1, 0.0);
    gj_scene_free(&s);

    load_ok("bench/polarizers/d045.gltf", &s);
    assert_counts(&s, 12, 6, 3, 0, 0, 1);
    assert_non_null(strstr(s.materials[2].extras_json, "\"theta_deg\":45.0"));
    assert_close(s.cameras[0].yfov, M_PI / 6.0, 1e-7);
    gj_scene_free(&s);
}

/* ---- hand-made feature files (synthetic/make_synthetic.py) -------------------------- */

/* modes.gltf: strip (4 vertices -> 2), fan (5 -> 3), non-indexed list (6 -> 2),
 * ubyte-indexed list (-> 2), POINTS (skipped). No normals: flat, unwelded. */
static void test_modes(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("synthetic/modes.gltf", &s);
    assert_counts(&s, 27, 9, 1, 0, 0, 0);
    assert_non_null(s.warnings);
    assert_non_null(strstr(s.warnings, "POINTS"));
    /* strip triangle 1 = {v1, v3, v2} (spec: v_i, v_{i+2}, v_{i+1} for odd i) */
    assert_vec3(&s.positions[9 + 0], 1, 0, 0, 0.0);
    assert_vec3(&s.positions[9 + 3], 1, 1, 0, 0.0);
    assert_vec3(&s.positions[9 + 6], 0, 1, 0, 0.0);
    /* fan triangle 0 = {v1, v2, v0}: (1,0,1), (1,1,1), (0,0,1) */
    assert_vec3(&s.positions[18 + 0], 1, 0, 1, 0.0);
    assert_vec3(&s.positions[18 + 3], 1, 1, 1, 0.0);
    assert_vec3(&s.positions[18 + 6], 0, 0, 1, 0.0);
    for (size_t t = 0; t < s.num_triangles; ++t) {
        assert_true(front_facing(&s, t));
        assert_vec3(&s.normals[9 * t], 0, 0, 1, 0.0); /* all counter-clockwise seen from +z */
    }
    gj_scene_free(&s);
}

/* hierarchy.gltf (scene 1 of 2):
 *  grandchild: T(1,2,3) R_z(90 deg) S(2) * [translate (0,0,5)]: (x,y,z) -> (1-2y, 2+2x, 3+2(z+5))
 *  mirror: S(-1,1,1), T(0,0,-4): winding flipped, normal stays (0,0,1)
 *  sparse: vertex 2 replaced by (0,2,0), T(0,0,-8), no material (default)
 *  sparse-zero: sparse accessor without bufferView (zeros; vertices 1, 2 set to (1,0,0),
 *    (0,1,0)), T(0,0,-12); NORMAL of vertex 1 is (0,0,0): replaced by the face normal (0,0,1)
 * texcoords: ubyte normalized (255,0),(0,51) -> (1,0),(0,0.2); ushort (65535,0),(0,13107) -> (1,0),(0,0.2) */
static void test_hierarchy(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("synthetic/hierarchy.gltf", &s);
    assert_counts(&s, 12, 4, 2, 0, 0, 0);
    assert_non_null(strstr(s.warnings, "loading scene 1"));
    assert_non_null(strstr(s.warnings, "1 zero-length normals replaced"));
    /* grandchild */
    assert_vec3(&s.positions[0], 1, 2, 13, 1e-6);
    assert_vec3(&s.positions[3], 1, 4, 13, 1e-6);
    assert_vec3(&s.positions[6], -1, 2, 13, 1e-6);
    assert_vec3(&s.normals[0], 0, 0, 1, 1e-6);
    assert_true(front_facing(&s, 0));
    assert_close(s.texcoords0[2], 1.0, 0.0);
    assert_close(s.texcoords0[5], 0.2, 1e-7);
    assert_close(s.texcoords1[2], 1.0, 0.0);
    assert_close(s.texcoords1[5], 0.2, 1e-7);
    /* mirror: x negated, normal by the inverse transpose (still +z), winding swapped */
    assert_vec3(&s.positions[9 + 3], -1, 0, -4, 0.0);
    assert_vec3(&s.normals[9], 0, 0, 1, 0.0);
    assert_int_equal(s.indices[3], 3);
    assert_int_equal(s.indices[4], 5);
    assert_int_equal(s.indices[5], 4);
    assert_true(front_facing(&s, 1));
    /* sparse */
    assert_vec3(&s.positions[18 + 6], 0, 2, -8, 0.0);
    assert_vec3(&s.positions[18 + 3], 1, 0, -8, 0.0);
    assert_int_equal(s.tri_material[2], 1);
    assert_string_equal(s.materials[1].name, "default");
    assert_int_equal(s.tri_material[0], 0);
    /* sparse without bufferView, regenerated normal */
    assert_vec3(&s.positions[27], 0, 0, -12, 0.0);
    assert_vec3(&s.positions[30], 1, 0, -12, 0.0);
    assert_vec3(&s.positions[33], 0, 1, -12, 0.0);
    assert_vec3(&s.normals[30], 0, 0, 1, 0.0);
    assert_true(front_facing(&s, 3));
    assert_vec3(s.bounds_min, -1, 0, -12, 0.0);
    assert_vec3(s.bounds_max, 1, 4, 13, 1e-6);
    gj_scene_free(&s);
}

/* materials_lights.gltf: every material extension read, KHR_texture_transform
 * (offset (0.5,0.25), rotation pi/2, scale (2,3), texCoord 1 -> M = [0 3 0.5; -2 0 0.25]),
 * extras of 1511 bytes (cut, warned), a 2x1 data-URI PNG ((255,0,0,255), (0,128,255,64))
 * with clamp/mirror wrap and NEAREST, and three lights. */
static void test_materials_lights(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("synthetic/materials_lights.gltf", &s);
    assert_counts(&s, 6, 2, 2, 1, 3, 0);
    const gj_material *m = &s.materials[0];
    assert_vec3(m->base_color, 0.25, 0.5, 0.75, 0.0);
    assert_close(m->base_color[3], 0.9, 1e-7);
    assert_close(m->metallic, 0.125, 0.0);
    assert_close(m->roughness, 0.375, 0.0);
    assert_vec3(m->emissive, 4, 2, 1, 0.0);
    assert_close(m->specular, 0.7, 1e-7);
    assert_vec3(m->specular_color, 0.9, 0.8, 0.6, 1e-7);
    assert_close(m->ior, 1.7, 1e-7);
    assert_close(m->transmission, 0.6, 1e-7);
    assert_int_equal(m->transmission_tex.texture, 0);
    assert_close(m->thickness, 0.2, 1e-7);
    assert_close(m->attenuation_distance, 3.5, 0.0);
    assert_vec3(m->attenuation_color, 0.5, 0.6, 0.7, 1e-7);
    assert_close(m->dispersion, 0.05, 1e-8);
    assert_close(m->iridescence, 0.8, 1e-7);
    assert_close(m->iridescence_ior, 1.4, 1e-7);
    assert_close(m->iridescence_thickness[0], 150, 0.0);
    assert_close(m->iridescence_thickness[1], 500, 0.0);
    assert_int_equal(m->alpha_mode, GJ_ALPHA_MASK);
    assert_close(m->alpha_cutoff, 0.3, 1e-7);
    assert_int_equal(m->double_sided, 1);
    assert_int_equal(m->normal_tex.texture, 0);
    assert_close(m->normal_scale, 0.5, 0.0);
    assert_int_equal(m->emissive_tex.texture, 0);
    assert_int_equal(m->metallic_roughness_tex.texture, 0);
    const gj_texref *bt = &m->base_color_tex;
    assert_int_equal(bt->texture, 0);
    assert_int_equal(bt->texcoord, 1);
    const double want[6] = {0, 3, 0.5, -2, 0, 0.25};
    for (int k = 0; k < 6; ++k) assert_close(bt->transform[k], want[k], 1e-6);
    /* extras: cut to fit, still a C string, warned */
    assert_int_equal(strlen(m->extras_json), GJ_EXTRAS_JSON_MAX - 1);
    assert_memory_equal(m->extras_json, "{\"note\":\"xxx", 12);
    assert_non_null(strstr(s.warnings, "extras JSON (1511 bytes) cut"));
    assert_null(strstr(s.warnings, "KHR_materials_clearcoat")); /* honoured (kernels/materials/clearcoat_layer.h) */
    assert_close(m->clearcoat, 1.0, 0.0);
    assert_int_equal(s.materials[1].alpha_mode, GJ_ALPHA_BLEND);
    assert_string_equal(s.materials[1].extras_json, "{\"polarizer\":{\"theta_deg\":45.0}}");
    assert_int_equal(s.has_emissive_triangles, 1);
    /* texture */
    const gj_texture *t = &s.textures[0];
    assert_string_equal(t->name, "two-pixels");
    assert_int_equal(t->width, 2);
    assert_int_equal(t->height, 1);
    const uint8_t want_px[8] = {255, 0, 0, 255, 0, 128, 255, 64};
    assert_memory_equal(t->rgba, want_px, 8);
    assert_int_equal(t->wrap_s, 33071);
    assert_int_equal(t->wrap_t, 33648);
    assert_int_equal(t->nearest, 1);
    /* lights (node order: point, spot, sun) */
    const gj_light *l = s.lights;
    assert_int_equal(l[0].type, GJ_LIGHT_POINT);
    assert_vec3(l[0].color, 1, 0.5, 0.25, 0.0);
    assert_close(l[0].intensity, 100, 0.0);
    assert_close(l[0].range, 10, 0.0);
    assert_vec3(l[0].position, 1, 2, 3, 0.0);
    assert_int_equal(l[1].type, GJ_LIGHT_SPOT);
    assert_vec3(l[1].color, 1, 1, 1, 0.0);
    assert_close(l[1].range, 0.0, 0.0);
    assert_close(l[1].inner_cone, 0.2, 1e-7);
    assert_close(l[1].outer_cone, 0.6, 1e-7);
    assert_vec3(l[1].position, 0, -1, 0, 0.0);
    assert_vec3(l[1].direction, 0, 1, 0, 1e-6); /* -Z rotated +90 deg about x */
    assert_int_equal(l[2].type, GJ_LIGHT_DIRECTIONAL);
    assert_close(l[2].intensity, 3, 0.0);
    assert_vec3(l[2].direction, 0, 0, -1, 0.0);
    gj_scene_free(&s);
}

static void test_defaults(void **state)
{
    (void)state;
    gj_material m = gj_material_default();
    assert_close(m.ior, 1.5, 0.0);
    assert_close(m.specular, 1.0, 0.0);
    assert_true(isinf(m.attenuation_distance));
    assert_int_equal(m.base_color_tex.texture, -1);
    assert_close(m.base_color_tex.transform[0], 1.0, 0.0);

    gj_scene s;
    load_ok("bench/cornell.gltf", &s);
    gj_camera c = gj_scene_default_camera(&s, 1.0f);
    /* centred on the bounds, looking down -Z from outside the bounding sphere */
    assert_close(c.to_world[12], 0.0, 1e-6);
    assert_close(c.to_world[13], -0.005, 1e-6);
    double r = sqrt(1.0 + 1.005 * 1.005 + 1.0);
    assert_close(c.to_world[14], r / sin(0.5 * c.yfov), 1e-4);
    assert_close(c.to_world[10], 1.0, 0.0);
    gj_scene_free(&s);
}

/* ---- bad input ----------------------------------------------------------------------- */

static void test_bad_input(void **state)
{
    (void)state;
    load_bad("synthetic/no_such_file.gltf", "cannot open file");
    load_bad("synthetic/bad_malformed.gltf", "parse error");
    load_bad("synthetic/bad_missing_buffer.gltf", "File not found");
    load_bad("synthetic/bad_missing_buffer.gltf", "does_not_exist.bin");
    load_bad("synthetic/bad_short_buffer.gltf", "File size mismatch");
    load_bad("synthetic/bad_view_range.gltf", "buffer too short");
    load_bad("synthetic/bad_accessor_range.gltf", "accessor 1 (NORMAL of mesh 'tri' primitive 0)");
    load_bad("synthetic/bad_accessor_range.gltf", "out of range");
    load_bad("synthetic/bad_accessor_index.gltf", "accessor 42 out of range");
    load_bad("synthetic/bad_index_range.gltf", "index 2 is 7, out of range (3 vertices)");
    load_bad("synthetic/bad_nan_position.gltf", "accessor 0 (POSITION of mesh 'tri' primitive 0): component 4");
    load_bad("synthetic/bad_nan_position.gltf", "is NaN");
    load_bad("synthetic/bad_inf_normal.gltf", "(NORMAL of mesh 'tri' primitive 0): component 5 (element 1) is infinite");
    load_bad("synthetic/bad_nan_texcoord.gltf", "(TEXCOORD_0 of mesh 'tri' primitive 0): component 2 (element 1) is NaN");
    load_bad("synthetic/bad_missing_texture.gltf", "no_such_texture.png");
    load_bad("synthetic/bad_missing_texture.gltf", "could not be loaded");
    load_bad("synthetic/bad_required_extension.gltf",
             "required extension 'KHR_draco_mesh_compression' is not supported");
    load_bad("synthetic/bad_node_cycle.gltf", "reached twice");
    load_bad("synthetic/bad_material_index.gltf", "material 5 out of range");
    load_bad("synthetic/bad_huge_accessor.gltf", "count 100000000 without a bufferView is too large");
    load_bad("synthetic/bad_light_index.gltf", "light -1 out of range");

    /* NULL path and a tiny message buffer do not crash */
    gj_scene s;
    char small[8];
    assert_int_not_equal(gj_scene_load_gltf(NULL, &s, small, sizeof small), 0);
    assert_true(strlen(small) < sizeof small);
    gj_scene_free(&s);
    assert_int_not_equal(gj_scene_load_gltf(DATA "synthetic/bad_malformed.gltf", &s, NULL, 0), 0);
    gj_scene_free(&s);
}

/* A one-triangle glTF whose buffer has the given uri. */
static void write_triangle_gltf(const char *path, const char *buffer_uri)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fprintf(f,
            "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
            "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
            "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
            "\"min\":[0,0,0],\"max\":[1,1,0]},{\"bufferView\":1,\"componentType\":5125,\"count\":3,\"type\":\"SCALAR\"}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":36},{\"buffer\":0,\"byteOffset\":36,\"byteLength\":12}],"
            "\"buffers\":[{\"uri\":\"%s\",\"byteLength\":48}]}",
            buffer_uri);
    fclose(f);
}

/* Buffer uris resolving outside the scene's folder (../, an absolute path) are refused,
 * naming the uri, unless allowed (render --allow-outside-paths); inside ones load. */
static void test_outside_paths_refused(void **state)
{
    (void)state;
    char dir[] = "/tmp/gjpt_paths_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char sub[256], bin[512], inner[512], gltf[512], uri[512], err[1024];
    snprintf(sub, sizeof sub, "%s/scene", dir);
    assert_int_equal(mkdir(sub, 0777), 0);
    float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint32_t idx[3] = {0, 1, 2};
    snprintf(bin, sizeof bin, "%s/outside.bin", dir);
    snprintf(inner, sizeof inner, "%s/inside.bin", sub);
    for (int k = 0; k < 2; k++) {
        FILE *f = fopen(k ? inner : bin, "wb");
        assert_non_null(f);
        fwrite(p, 4, 9, f);
        fwrite(idx, 4, 3, f);
        fclose(f);
    }
    snprintf(gltf, sizeof gltf, "%s/t.gltf", sub);
    gj_scene s;
    write_triangle_gltf(gltf, "inside.bin");
    assert_int_equal(gj_scene_load_gltf(gltf, &s, err, sizeof err), 0);
    gj_scene_free(&s);
    for (int k = 0; k < 2; k++) {
        if (k) snprintf(uri, sizeof uri, "%s", bin);
        else snprintf(uri, sizeof uri, "../outside.bin");
        write_triangle_gltf(gltf, uri);
        int rc = gj_scene_load_gltf(gltf, &s, err, sizeof err);
        printf("uri %s: %s\n", uri, err);
        assert_int_not_equal(rc, 0);
        assert_non_null(strstr(err, gltf));
        assert_non_null(strstr(err, uri));
        assert_non_null(strstr(err, "outside the scene's folder"));
        assert_non_null(strstr(err, "--allow-outside-paths"));
        gj_scene_free(&s);
        rc = gj_scene_load_gltf_ex(gltf, &s, 1, err, sizeof err);
        if (rc) printf("allowed: %s\n", err);
        assert_int_equal(rc, 0);
        assert_int_equal(s.num_triangles, 1);
        gj_scene_free(&s);
    }
    unlink(gltf);
    unlink(inner);
    unlink(bin);
    rmdir(sub);
    rmdir(dir);
}

/* Cameras that would render a silently wrong image are refused: a zero matrix, a zero scale,
 * an aspect ratio of 1e30; a regular small camera loads. */
static void test_degenerate_cameras(void **state)
{
    (void)state;
    char dir[] = "/tmp/gjpt_cams_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char bin[256], gltf[256], err[1024];
    snprintf(bin, sizeof bin, "%s/inside.bin", dir);
    float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint32_t idx[3] = {0, 1, 2};
    FILE *f = fopen(bin, "wb");
    assert_non_null(f);
    fwrite(p, 4, 9, f);
    fwrite(idx, 4, 3, f);
    fclose(f);
    snprintf(gltf, sizeof gltf, "%s/cam.gltf", dir);
    const char *cases[][3] = {
        {"\"matrix\":[0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0]", "1.5", "singular"},
        {"\"scale\":[0,0,0],\"translation\":[0,0,3]", "1.5", "singular"},
        {"\"scale\":[1,0,1],\"translation\":[0,0,3]", "1.5", "singular"},
        {"\"translation\":[0,0,3]", "1e30", "aspectRatio 1e+30"},
        {"\"translation\":[0,0,3]", "-2", "aspectRatio -2"},
        {"\"scale\":[1e-3,1e-3,1e-3],\"translation\":[0,0,3]", "1.5", NULL},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        f = fopen(gltf, "wb");
        assert_non_null(f);
        fprintf(f,
                "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],"
                "\"nodes\":[{\"mesh\":0},{\"camera\":0,%s}],"
                "\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":0.8,\"znear\":0.01,\"aspectRatio\":%s}}],"
                "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
                "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
                "\"min\":[0,0,0],\"max\":[1,1,0]},{\"bufferView\":1,\"componentType\":5125,\"count\":3,\"type\":\"SCALAR\"}],"
                "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":36},{\"buffer\":0,\"byteOffset\":36,\"byteLength\":12}],"
                "\"buffers\":[{\"uri\":\"inside.bin\",\"byteLength\":48}]}",
                cases[k][0], cases[k][1]);
        fclose(f);
        gj_scene s;
        int rc = gj_scene_load_gltf(gltf, &s, err, sizeof err);
        printf("camera case %zu: rc %d %s\n", k, rc, rc ? err : "");
        if (cases[k][2]) {
            assert_int_not_equal(rc, 0);
            assert_non_null(strstr(err, gltf));
            assert_non_null(strstr(err, cases[k][2]));
        } else {
            assert_int_equal(rc, 0);
            assert_int_equal(s.num_cameras, 1);
        }
        gj_scene_free(&s);
    }
    unlink(gltf);
    unlink(bin);
    rmdir(dir);
}

/* Geometry at 1e30 (which disappeared from the image) is refused, naming the vertex. */
static void test_far_geometry_refused(void **state)
{
    (void)state;
    char dir[] = "/tmp/gjpt_far_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char bin[256], gltf[256], err[1024];
    snprintf(bin, sizeof bin, "%s/inside.bin", dir);
    snprintf(gltf, sizeof gltf, "%s/far.gltf", dir);
    float p[9] = {1e30f, 0, 0, 1e30f + 1e24f, 0, 0, 1e30f, 1e24f, 0};
    uint32_t idx[3] = {0, 1, 2};
    FILE *f = fopen(bin, "wb");
    assert_non_null(f);
    fwrite(p, 4, 9, f);
    fwrite(idx, 4, 3, f);
    fclose(f);
    write_triangle_gltf(gltf, "inside.bin");
    gj_scene s;
    int rc = gj_scene_load_gltf(gltf, &s, err, sizeof err);
    printf("far: %s\n", err);
    assert_int_not_equal(rc, 0);
    assert_non_null(strstr(err, gltf));
    assert_non_null(strstr(err, "vertex 0 is 1e+30"));
    gj_scene_free(&s);
    unlink(gltf);
    unlink(bin);
    rmdir(dir);
}

/* A glTF whose extras nest `depth` arrays deep (inside a string when quoted), as .gltf or .glb. */
static void write_nested(const char *path, int depth, int quoted, int glb)
{
    size_t cap = (size_t)depth * 2 + 256;
    char *j = malloc(cap);
    size_t n = (size_t)snprintf(j, cap, "{\"asset\":{\"version\":\"2.0\"},\"extras\":%s", quoted ? "\"" : "");
    for (int i = 0; i < depth; i++) j[n++] = '[';
    for (int i = 0; i < depth; i++) j[n++] = ']';
    n += (size_t)snprintf(j + n, cap - n, "%s}", quoted ? "\"" : "");
    while (glb && n % 4) j[n++] = ' ';
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    if (glb) {
        uint32_t head[5] = {0x46546C67u, 2, (uint32_t)(20 + n), (uint32_t)n, 0x4E4F534Au}; /* glTF, JSON */
        fwrite(head, 4, 5, f);
    }
    fwrite(j, 1, n, f);
    fclose(f);
    free(j);
}

/* JSON nested 50,000 deep (which overflowed the parser's stack: SIGSEGV) is refused before
 * parsing, in a .gltf and in a .glb's JSON chunk, naming the file and the depth; brackets in a
 * string and moderate nesting are not. */
static void test_deep_json_refused(void **state)
{
    (void)state;
    char dir[] = "/tmp/gjpt_deep_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256], err[1024];
    for (int glb = 0; glb < 2; glb++) {
        snprintf(path, sizeof path, "%s/deep.%s", dir, glb ? "glb" : "gltf");
        write_nested(path, 50000, 0, glb);
        gj_scene s;
        int rc = gj_scene_load_gltf(path, &s, err, sizeof err);
        printf("deep %s: %s\n", glb ? "glb" : "gltf", err);
        assert_int_not_equal(rc, 0);
        assert_non_null(strstr(err, path));
        assert_non_null(strstr(err, "nested 50001 deep"));
        gj_scene_free(&s);
        /* the same brackets in a string, and 100 deep: no depth complaint */
        write_nested(path, 50000, 1, glb);
        gj_scene_load_gltf(path, &s, err, sizeof err);
        assert_null(strstr(err, "nested"));
        gj_scene_free(&s);
        write_nested(path, 100, 0, glb);
        gj_scene_load_gltf(path, &s, err, sizeof err);
        assert_null(strstr(err, "nested"));
        gj_scene_free(&s);
        unlink(path);
    }
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_box),
        cmocka_unit_test(test_box_textured),
        cmocka_unit_test(test_cameras),
        cmocka_unit_test(test_directional_light),
        cmocka_unit_test(test_iridescence_suzanne),
        cmocka_unit_test(test_metal_rough_spheres),
        cmocka_unit_test(test_texture_coordinate),
        cmocka_unit_test(test_transmission),
        cmocka_unit_test(test_cornell),
        cmocka_unit_test(test_default_scene),
        cmocka_unit_test(test_polarizer_extras),
        cmocka_unit_test(test_modes),
        cmocka_unit_test(test_hierarchy),
        cmocka_unit_test(test_materials_lights),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_deep_json_refused),
        cmocka_unit_test(test_outside_paths_refused),
        cmocka_unit_test(test_degenerate_cameras),
        cmocka_unit_test(test_far_geometry_refused),
    };
    return cmocka_run_group_tests_name("host_scene", tests, NULL, NULL);
}
