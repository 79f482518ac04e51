/* Renderer tests of the glTF surface inputs of docs/scenes.md on PoCL: doubleSided, COLOR_0 and
 * every TEXCOORD_n. The scenes are one quad written by the test (tests/common/gltf_writer.c) in
 * front of the camera, a Lambertian (KHR_materials_specular specularFactor 0, roughness 1) under a
 * uniform white environment of radiance 1, so that every pixel's expectation is the base colour
 * itself (the quad sees only the environment: one bounce, L = rho); the spectral film's colour
 * noise (one wavelength per path) is what the tolerances allow for.
 *
 *  - doubleSided false: the quad seen from behind renders as from the front (a path tracer does
 *    not cull: the back face is the material seen from that side), while a one-sided emitter's back
 *    face is black (the benchmark's one-sided area lights);
 *  - COLOR_0 as float VEC3, normalized unsigned byte VEC4 and normalized unsigned short VEC4: the
 *    loaded colours are the file's, and the render equals the quad whose baseColorFactor is that
 *    colour (no COLOR_0);
 *  - a base-colour texture read through TEXCOORD_2 (TEXCOORD_0 is constant): the quad's two halves
 *    show the texture's two texels (set 0 would give one colour everywhere); a material with two
 *    textures on TEXCOORD_2 and TEXCOORD_3;
 *  - the Khronos samples BoxVertexColors (vertex colour = vertex position, README) and MultiUVTest
 *    (two sets) load with their colours and sets, and render without a warning. */
#include <dirent.h>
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

#define W 16
#define H 16

/* The camera at the origin looking down -Z (glTF's default orientation), 0.5 rad field of view. */
static gj_camera test_camera(void)
{
    gj_camera c;
    memset(&c, 0, sizeof c);
    for (int k = 0; k < 4; k++) c.to_world[5 * k] = 1.0f;
    c.yfov = 0.5f;
    c.aspect = 1.0f;
    c.znear = 0.01f;
    return c;
}

/* The quad z = -2 covering the view, counter-clockwise seen from the camera (front) or not. */
static void quad_corners(int facing_camera, float p[4][3])
{
    const float a[4][3] = {{-1, -1, -2}, {1, -1, -2}, {1, 1, -2}, {-1, 1, -2}};
    for (int c = 0; c < 4; c++)
        memcpy(p[c], a[facing_camera ? c : 3 - c], sizeof p[c]);
}

static void load(const char *path, gj_scene *s)
{
    char err[512] = "";
    int rc = gj_scene_load_gltf(path, s, err, sizeof err);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
}

/* Renders s from cam under a uniform environment of radiance env; the W x H linear RGB image. */
static float *render(const gj_scene *s, const gj_camera *cam, float env, int spp)
{
    gj_render_options o = gj_test_render_options(W, H, spp, 4, cam);
    o.env.type = GJ_ENV_UNIFORM;
    o.env.color[0] = o.env.color[1] = o.env.color[2] = env;
    char err[512] = "";
    gj_film *film = gj_film_create(W, H, err, sizeof err);
    assert_non_null(film);
    gj_render_stats st;
    int rc = gj_render(&g_cl, s, &o, film, &st, NULL, err, sizeof err);
    if (rc) fprintf(stderr, "render failed: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal((int)st.nonfinite, 0);
    float *rgb = malloc(sizeof(float) * 3 * W * H);
    assert_non_null(rgb);
    gj_film_resolve_rgb(film, rgb);
    gj_film_destroy(film);
    return rgb;
}

/* Mean RGB over columns [x0, x1). */
static void mean_rgb(const float *rgb, int x0, int x1, double m[3])
{
    m[0] = m[1] = m[2] = 0.0;
    for (int y = 0; y < H; y++)
        for (int x = x0; x < x1; x++)
            for (int k = 0; k < 3; k++) m[k] += rgb[3 * (y * W + x) + k];
    for (int k = 0; k < 3; k++) m[k] /= (double)(H * (x1 - x0));
}

static double max_abs_diff(const double a[3], const double b[3])
{
    double d = 0.0;
    for (int k = 0; k < 3; k++) d = fmax(d, fabs(a[k] - b[k]));
    return d;
}

static const char *kLambert = "[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[%g,%g,%g,1],\"metallicFactor\":0,"
                              "\"roughnessFactor\":1},\"extensions\":{\"KHR_materials_specular\":{\"specularFactor\":0}}%s}]";
static const char *kSpecularExt = "\"extensionsUsed\":[\"KHR_materials_specular\"]";

static const char *write_lambert(const char *dir, const char *name, int front, float r, float g, float b,
                                 const gj_test_attr *attrs, size_t na, const char *more)
{
    char mats[1024];
    snprintf(mats, sizeof mats, kLambert, r, g, b, more);
    float p[4][3];
    quad_corners(front, p);
    return gj_test_write_quad_attrs(dir, name, p, attrs, na, mats, kSpecularExt);
}

static void test_double_sided_false_back_face(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("gltf_sided");
    gj_camera cam = test_camera();
    double m[2][3];
    for (int front = 1; front >= 0; front--) {
        gj_scene s;
        load(write_lambert(dir, front ? "front" : "back", front, 0.5f, 0.5f, 0.5f, NULL, 0, ""), &s);
        assert_int_equal(s.materials[0].double_sided, 0);
        float *img = render(&s, &cam, 1.0f, 16);
        mean_rgb(img, 0, W, m[front]);
        free(img);
        gj_scene_free(&s);
    }
    printf("one-sided Lambert 0.5: front %.4f %.4f %.4f, back %.4f %.4f %.4f\n", m[1][0], m[1][1], m[1][2], m[0][0],
           m[0][1], m[0][2]);
    /* grey uplifts to a flat spectrum: the expectation is 0.5 at every wavelength. The film's colour
     * noise (one wavelength per path: R, G and B each swing by up to 8% at 16 spp over these 256
     * pixels, measured on two sample streams: G 0.5019 and 0.5137, B 0.4615 and 0.4870) cancels in
     * the luminance Y (Rec.709 weights): 0.4970 and 0.5064 measured, 2% allowed. The back face draws
     * the same random numbers as the front: the same image up to float rounding. */
    gj_test_assert_close(0.2126 * m[1][0] + 0.7152 * m[1][1] + 0.0722 * m[1][2], 0.5, 0.01);
    assert_true(max_abs_diff(m[0], m[1]) < 1e-4);

    /* a one-sided emitter (radiance 2, black base): its front face emits, its back face is black */
    const char *emit = ",\"emissiveFactor\":[1,1,1],\"extensions\":{\"KHR_materials_emissive_strength\":"
                       "{\"emissiveStrength\":2},\"KHR_materials_specular\":{\"specularFactor\":0}}";
    double e[2][3];
    for (int front = 1; front >= 0; front--) {
        char mats[1024];
        snprintf(mats, sizeof mats,
                 "[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0,0,0,1],\"metallicFactor\":0,\"roughnessFactor\":1}%s}]",
                 emit);
        float p[4][3];
        quad_corners(front, p);
        gj_scene s;
        load(gj_test_write_quad_attrs(dir, front ? "emit_front" : "emit_back", p, NULL, 0, mats,
                                      "\"extensionsUsed\":[\"KHR_materials_specular\",\"KHR_materials_emissive_strength\"]"),
             &s);
        float *img = render(&s, &cam, 1.0f, 16);
        mean_rgb(img, 0, W, e[front]);
        free(img);
        gj_scene_free(&s);
    }
    printf("one-sided emitter 2: front %.4f, back %.4f\n", e[1][1], e[0][1]);
    gj_test_assert_close(e[1][1], 2.0, 0.04);   /* G, as above: 2% */
    for (int k = 0; k < 3; k++) assert_true(e[0][k] == 0.0);
    gj_test_remove_dir(dir);
}

/* The colour c (linear RGB) as COLOR_0 of the quad in three encodings, against baseColorFactor c. */
static void test_vertex_colors(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("gltf_color");
    gj_camera cam = test_camera();
    const double c[3] = {0.8, 0.3, 0.1};
    gj_scene ref;
    load(write_lambert(dir, "ref", 1, (float)c[0], (float)c[1], (float)c[2], NULL, 0, ""), &ref);
    assert_null(ref.colors);
    float *ri = render(&ref, &cam, 1.0f, 64);
    double rm[3];
    mean_rgb(ri, 0, W, rm);
    free(ri);
    gj_scene_free(&ref);

    gj_test_attr a[3];
    memset(a, 0, sizeof a);
    a[0].name = a[1].name = a[2].name = "COLOR_0";
    a[0].type = "VEC3"; a[0].component_type = 5126;
    a[1].type = "VEC4"; a[1].component_type = 5121; a[1].normalized = 1;
    a[2].type = "VEC4"; a[2].component_type = 5123; a[2].normalized = 1;
    const double scale[3] = {1.0, 255.0, 65535.0};
    for (int e = 0; e < 3; e++)
        for (int v = 0; v < 4; v++) {
            for (int k = 0; k < 3; k++) a[e].v[v][k] = e == 0 ? c[k] : floor(c[k] * scale[e] + 0.5);
            a[e].v[v][3] = scale[e];
        }
    for (int e = 0; e < 3; e++) {
        char name[32];
        snprintf(name, sizeof name, "color%d", e);
        gj_scene s;
        load(write_lambert(dir, name, 1, 1.0f, 1.0f, 1.0f, &a[e], 1, ""), &s);
        assert_non_null(s.colors);
        assert_non_null(strstr(s.material_notes[0], "COLOR_0 (vertex colours, on some of its primitives): honoured"));
        for (size_t v = 0; v < s.num_vertices; v++) {
            for (int k = 0; k < 3; k++) gj_test_assert_close(s.colors[4 * v + k], a[e].v[0][k] / scale[e], 1e-6);
            gj_test_assert_close(s.colors[4 * v + 3], 1.0, 0.0);
        }
        float *img = render(&s, &cam, 1.0f, 64);
        double m[3];
        mean_rgb(img, 0, W, m);
        free(img);
        printf("COLOR_0 %s/%d: %.4f %.4f %.4f vs baseColorFactor %.4f %.4f %.4f\n", a[e].type, a[e].component_type,
               m[0], m[1], m[2], rm[0], rm[1], rm[2]);
        /* the same spectrum up to the byte's rounding (< 0.2%) and the per-hit uplift's interpolation */
        assert_true(max_abs_diff(m, rm) < 0.01);
        gj_scene_free(&s);
    }
    /* a vec3 colour that is not constant: interpolated per hit, so the left and right halves differ */
    gj_test_attr g;
    memset(&g, 0, sizeof g);
    g.name = "COLOR_0";
    g.type = "VEC3";
    g.component_type = 5126;
    const double left = 0.1, right = 0.9; /* corners 0, 3 at x = -1; 1, 2 at x = +1 */
    for (int k = 0; k < 3; k++) g.v[0][k] = g.v[3][k] = left, g.v[1][k] = g.v[2][k] = right;
    gj_scene s;
    load(write_lambert(dir, "gradient", 1, 1.0f, 1.0f, 1.0f, &g, 1, ""), &s);
    float *img = render(&s, &cam, 1.0f, 16);
    double ml[3], mr[3];
    mean_rgb(img, 0, 2, ml);
    mean_rgb(img, W - 2, W, mr);
    free(img);
    printf("COLOR_0 gradient: left %.4f, right %.4f\n", ml[1], mr[1]);
    /* the quad spans x in [-1, 1] at distance 2 with a half field of view tan(0.25) * 2 = 0.51: the two
     * edge columns' colour is mix(0.1, 0.9, 0.5 +- 0.22) on average, 0.32 and 0.68 (measured 0.326, 0.634);
     * a colour not interpolated (one vertex's) would be 0.1 or 0.9 everywhere, none 1 */
    assert_true(ml[1] > 0.25 && ml[1] < 0.4 && mr[1] > 0.6 && mr[1] < 0.75);
    gj_scene_free(&s);
    gj_test_remove_dir(dir);
}

/* A 2 x 1 texture (black | white) read through TEXCOORD_2, nearest. */
static void test_texcoord_sets(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("gltf_uvset");
    gj_camera cam = test_camera();
    const int lit[2] = {1, 0};
    gj_test_write_png(dir, "bw.png", 2, 1, lit, 1, 255);
    gj_test_attr t[3];
    memset(t, 0, sizeof t);
    const char *names[3] = {"TEXCOORD_0", "TEXCOORD_1", "TEXCOORD_2"};
    const double uv[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    for (int s = 0; s < 3; s++) {
        t[s].name = names[s];
        t[s].type = "VEC2";
        t[s].component_type = 5126;
        for (int v = 0; v < 4; v++)
            for (int k = 0; k < 2; k++) t[s].v[v][k] = s == 2 ? uv[v][k] : 0.25; /* sets 0, 1: the black texel */
    }
    const char *tex = "\"images\":[{\"uri\":\"bw.png\"}],\"samplers\":[{\"magFilter\":9728,\"minFilter\":9728}],"
                      "\"textures\":[{\"source\":0,\"sampler\":0}],\"extensionsUsed\":[\"KHR_materials_specular\"]";
    char mats[1024];
    snprintf(mats, sizeof mats,
             "[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,\"texCoord\":2},\"metallicFactor\":0,"
             "\"roughnessFactor\":1},\"extensions\":{\"KHR_materials_specular\":{\"specularFactor\":0}}}]");
    float p[4][3];
    quad_corners(1, p);
    gj_scene s;
    load(gj_test_write_quad_attrs(dir, "uvset", p, t, 3, mats, tex), &s);
    assert_int_equal((int)s.num_texcoord_sets, 3);
    assert_non_null(s.texcoords_n);
    assert_int_equal(s.materials[0].base_color_tex.texcoord, 2);
    assert_null(s.warnings);
    int sets[2];
    assert_int_equal(gj_material_uv_sets(&s.materials[0], sets), 1);
    assert_int_equal(sets[0], 2);
    float *img = render(&s, &cam, 1.0f, 16);
    double ml[3], mr[3];
    mean_rgb(img, 0, W / 2, ml);
    mean_rgb(img, W / 2, W, mr);
    free(img);
    printf("TEXCOORD_2: left half %.4f, right half %.4f\n", ml[1], mr[1]);
    assert_true(ml[1] < 0.01);
    for (int k = 0; k < 3; k++) gj_test_assert_close(mr[k], 1.0, 0.02);
    gj_scene_free(&s);
    gj_test_remove_dir(dir);
}

static void test_khronos_vertex_colors_and_uv_sets(void **state)
{
    (void)state;
    DIR *d = opendir(GJPT_SOURCE_DIR "/../shared/scenes-external/BoxVertexColors");
    if (!d) skip();   /* no shared/ beside the tree */
    closedir(d);
    gj_scene s;
    load(GJPT_SOURCE_DIR "/../shared/scenes-external/BoxVertexColors/glTF/BoxVertexColors.gltf", &s);
    assert_non_null(s.colors);
    assert_int_equal((int)s.num_vertices, 24);
    /* README: "the color of each vertex is given by ... the vertex coordinates" (a unit cube, no transform) */
    for (size_t v = 0; v < s.num_vertices; v++)
        for (int k = 0; k < 3; k++) gj_test_assert_close(s.colors[4 * v + k], s.positions[3 * v + k], 1e-6);
    assert_null(s.warnings);
    gj_scene_free(&s);

    load(GJPT_SOURCE_DIR "/../shared/scenes-external/MultiUVTest/glTF/MultiUVTest.gltf", &s);
    assert_null(s.warnings);
    const gj_material *m = &s.materials[0];
    assert_int_equal(m->base_color_tex.texcoord, 0);
    assert_int_equal(m->emissive_tex.texcoord, 1);
    /* the two sets differ in the file: set 1 is no copy of set 0 */
    int differ = 0;
    for (size_t i = 0; i < 2 * s.num_vertices; i++) differ |= s.texcoords0[i] != s.texcoords1[i];
    assert_true(differ);
    gj_scene_free(&s);
}

/* KHR_materials_unlit: the quad shows its base colour whatever the light: equal to the Lambertian of that
 * colour under a white environment (what it reflects), and the same image with or without the environment. */
static void test_unlit(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("gltf_unlit");
    gj_camera cam = test_camera();
    gj_scene ref, s;
    load(write_lambert(dir, "lambert", 1, 0.8f, 0.3f, 0.1f, NULL, 0, ""), &ref);
    float p[4][3];
    quad_corners(0, p); /* seen from behind: unlit shows from both sides */
    load(gj_test_write_quad_attrs(dir, "unlit", p, NULL, 0,
                                  "[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.8,0.3,0.1,1]},"
                                  "\"extensions\":{\"KHR_materials_unlit\":{}}}]",
                                  "\"extensionsUsed\":[\"KHR_materials_unlit\"]"),
         &s);
    assert_null(s.warnings);
    assert_int_equal(s.materials[0].unlit, 1);
    assert_non_null(strstr(s.material_notes[0], "KHR_materials_unlit: honoured"));
    float *ri = render(&ref, &cam, 1.0f, 64), *u1 = render(&s, &cam, 1.0f, 64), *u0 = render(&s, &cam, 0.0f, 64);
    double rm[3], m1[3], m0[3];
    mean_rgb(ri, 0, W, rm);
    mean_rgb(u1, 0, W, m1);
    mean_rgb(u0, 0, W, m0);
    printf("unlit 0.8 0.3 0.1: %.4f %.4f %.4f (environment 0: %.4f %.4f %.4f), Lambert under white %.4f %.4f %.4f\n",
           m1[0], m1[1], m1[2], m0[0], m0[1], m0[2], rm[0], rm[1], rm[2]);
    assert_true(max_abs_diff(m1, m0) == 0.0);
    /* the emitter's spectrum is the uplift of rgb / (2 max) scaled, the reflectance the uplift of rgb: the
     * same colour up to the uplift's round trip (and the same wavelengths per sample) */
    assert_true(max_abs_diff(m1, rm) < 0.01);
    free(ri); free(u1); free(u0);
    gj_scene_free(&ref);
    gj_scene_free(&s);
    gj_test_remove_dir(dir);
}

/* alphaMode BLEND: a black quad of alpha 0.25 over the left half of a white Lambertian, lit by a directional
 * light along the view (E = 1 lux: the white quad's radiance is 1/pi) and nothing else. Camera rays see the
 * white quad behind with probability 0.75 and its shadow rays pass the blend quad with 0.75 of the light:
 * left / right = 0.5625 (opaque: 0; a shadow ray blocked: 0; passed whole: 0.75). */
static void test_alpha_blend(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("gltf_blend");
    gj_camera cam = test_camera();
    gj_test_quad q[2] = {
        {{{-1, -1, -2}, {1, -1, -2}, {1, 1, -2}, {-1, 1, -2}}, 0},
        {{{-1, -1, -1.5f}, {0, -1, -1.5f}, {0, 1, -1.5f}, {-1, 1, -1.5f}}, 1},
    };
    const char *mats = "[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[1,1,1,1],\"metallicFactor\":0,"
                       "\"roughnessFactor\":1},\"extensions\":{\"KHR_materials_specular\":{\"specularFactor\":0}}},"
                       "{\"alphaMode\":\"BLEND\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0,0,0,0.25],"
                       "\"metallicFactor\":0,\"roughnessFactor\":1},"
                       "\"extensions\":{\"KHR_materials_specular\":{\"specularFactor\":0}}}]";
    gj_scene s;
    load(gj_test_write_quads(dir, "blend", q, 2, mats, kSpecularExt, NULL), &s);
    assert_int_equal(s.materials[1].alpha_mode, GJ_ALPHA_BLEND);
    assert_non_null(strstr(s.material_notes[1], "alphaMode BLEND: honoured"));
    gj_light sun;
    memset(&sun, 0, sizeof sun);
    sun.type = GJ_LIGHT_DIRECTIONAL;
    sun.color[0] = sun.color[1] = sun.color[2] = 1.0f;
    sun.intensity = 1.0f;
    sun.direction[2] = -1.0f;
    s.lights = &sun;
    s.num_lights = 1;
    float *img = render(&s, &cam, 0.0f, 256);
    double ml[3], mr[3];
    mean_rgb(img, 0, W / 2 - 2, ml);
    mean_rgb(img, W / 2 + 2, W, mr);
    free(img);
    s.lights = NULL;
    s.num_lights = 0;
    printf("BLEND alpha 0.25: left %.4f, right %.4f (1/pi = %.4f): left / right %.4f (want 0.5625)\n", ml[1], mr[1],
           1.0 / M_PI, ml[1] / mr[1]);
    gj_test_assert_close(mr[1], 1.0 / M_PI, 0.01 / M_PI * 2);
    /* the camera's pass or stop is a Bernoulli(0.75) per sample: 256 spp x 96 pixels, sigma 0.3% of 0.75;
     * with the film's colour noise, 2% of the ratio is > 4 sigma */
    gj_test_assert_close(ml[1] / mr[1], 0.5625, 0.5625 * 0.02);
    gj_scene_free(&s);
    gj_test_remove_dir(dir);
}

/* Thin-walled transmission (KHR_materials_transmission 1, no volume, ior 1.5, smooth) with base colour
 * (1, 0.5, 0.25) in front of the camera, white environment: the sheet shows R' = 2R / (1 + R) of the
 * environment (R = 0.04 at normal incidence: 0.0769) plus T' = 1 - R' of it tinted by the base colour:
 * G = 0.0769 + 0.9231 x 0.5 = 0.538 (a refracting solid interface, untinted, would show 1). Then
 * transmissionTexture: a texel of R = 0 renders exactly as transmissionFactor 0, R = 255 exactly as
 * the untextured factor 1 (the same component choice from the same random numbers). */
static void test_thin_walled_transmission(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("gltf_thin");
    gj_camera cam = test_camera();
    float p[4][3];
    quad_corners(1, p);
    const char *ext = "\"extensionsUsed\":[\"KHR_materials_transmission\"]";
    const char *fmt = "[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[1,0.5,0.25,1],\"metallicFactor\":0,"
                      "\"roughnessFactor\":0},\"extensions\":{\"KHR_materials_transmission\":{\"transmissionFactor\":%s%s}}}]";
    char mats[1024];
    snprintf(mats, sizeof mats, fmt, "1", "");
    gj_scene s;
    load(gj_test_write_quad_attrs(dir, "thin", p, NULL, 0, mats, ext), &s);
    assert_null(s.warnings);
    assert_non_null(strstr(s.material_notes[0], "KHR_materials_transmission: honoured (thin-walled"));
    float *img = render(&s, &cam, 1.0f, 64);
    double m1[3];
    mean_rgb(img, 0, W, m1);
    free(img);
    gj_scene_free(&s);
    printf("thin-walled ior 1.5, tint (1, 0.5, 0.25): %.4f %.4f %.4f (G want 0.538)\n", m1[0], m1[1], m1[2]);
    gj_test_assert_close(m1[1], 0.0769 + 0.9231 * 0.5, 0.011);   /* 2%: the film's colour noise in G */

    /* transmissionTexture: the sheet in front of an emitter of radiance 1 (z = -3), no environment, so
     * that the opaque base (factor 0) is black and the sheet (factor 1) shows T' x tint */
    gj_test_quad q[2] = {
        {{{-1, -1, -2}, {1, -1, -2}, {1, 1, -2}, {-1, 1, -2}}, 0},
        {{{-2, -2, -3}, {2, -2, -3}, {2, 2, -3}, {-2, 2, -3}}, 1},
    };
    const char *emitter = ",{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0,0,0,1]},\"emissiveFactor\":[1,1,1]}]";
    double mt[2][3], mf[2][3];
    for (int lit = 0; lit < 2; lit++) {
        char name[32];
        snprintf(name, sizeof name, "t%d.png", lit);
        const int xy[2] = {0, 0};
        gj_test_write_png(dir, name, 1, 1, xy, lit, 255);
        char tex[512];
        snprintf(tex, sizeof tex, "\"images\":[{\"uri\":\"%s\"}],\"textures\":[{\"source\":0}],%s", name, ext);
        for (int textured = 1; textured >= 0; textured--) {
            snprintf(mats, sizeof mats, fmt, textured || lit ? "1" : "0",
                     textured ? ",\"transmissionTexture\":{\"index\":0}" : "");
            mats[strlen(mats) - 1] = '\0';   /* drop the closing ']' */
            strncat(mats, emitter, sizeof mats - strlen(mats) - 1);
            snprintf(name, sizeof name, "%s%d", textured ? "tex" : "fac", lit);
            load(gj_test_write_quads(dir, name, q, 2, mats, tex, NULL), &s);
            if (textured) {
                assert_int_equal(s.materials[0].transmission_tex.texture, 0);
                assert_non_null(strstr(s.material_notes[0], "transmissionTexture (texture 0"));
                assert_non_null(strstr(s.material_notes[0], "honoured (R scales transmissionFactor per hit)"));
            }
            img = render(&s, &cam, 0.0f, 16);
            mean_rgb(img, 0, W, textured ? mt[lit] : mf[lit]);
            free(img);
            gj_scene_free(&s);
        }
        printf("transmissionTexture R %d: %.4f %.4f %.4f, factor %d: %.4f %.4f %.4f\n", lit ? 255 : 0, mt[lit][0],
               mt[lit][1], mt[lit][2], lit, mf[lit][0], mf[lit][1], mf[lit][2]);
        assert_true(max_abs_diff(mt[lit], mf[lit]) == 0.0);
    }
    assert_true(mf[0][1] < 0.01 && mf[1][1] > 0.4);   /* opaque: black; the sheet: 0.923 x 0.5 of the emitter */
    gj_test_remove_dir(dir);
}

/* Every scene of ../shared/scenes-external (its glTF/ variant, else its .glb) loads with no warning about an
 * unsupported extension and renders (32 x 32, 4 spp, its first camera or the default one, the default
 * lighting rule) an image that is not all black. */
static int warning_is_pending(const char *line)
{
    (void)line;   /* every extension of those scenes is implemented: no warning is expected */
    return 0;
}

static int find_scene_file(const char *scene_dir, char *out, size_t n)
{
    const char *variants[2] = {"glTF", "glTF-Binary"};
    const char *exts[2] = {".gltf", ".glb"};
    for (int v = 0; v < 2; v++) {
        char d[1100];
        snprintf(d, sizeof d, "%.1024s/%s", scene_dir, variants[v]);
        DIR *dir = opendir(d);
        if (!dir) continue;
        struct dirent *e;
        int found = 0;
        while (!found && (e = readdir(dir))) {
            size_t l = strlen(e->d_name), el = strlen(exts[v]);
            if (l > el && strcmp(e->d_name + l - el, exts[v]) == 0) {
                snprintf(out, n, "%.1100s/%.255s", d, e->d_name);
                found = 1;
            }
        }
        closedir(dir);
        if (found) return 1;
    }
    return 0;
}

static void test_every_external_scene(void **state)
{
    (void)state;
    const char *root = GJPT_SOURCE_DIR "/../shared/scenes-external";
    DIR *dir = opendir(root);
    if (!dir) {
        printf("no %s: skipped\n", root);
        skip();
    }
    struct dirent *e;
    int scenes = 0, failures = 0;
    while ((e = readdir(dir))) {
        if (e->d_name[0] == '.' || strcmp(e->d_name, "LICENSES") == 0) continue;
        char sd[1024], path[2048];
        snprintf(sd, sizeof sd, "%.700s/%.255s", root, e->d_name);
        if (!find_scene_file(sd, path, sizeof path)) continue;
        gj_scene s;
        char err[512] = "";
        if (gj_scene_load_gltf(path, &s, err, sizeof err)) {
            printf("%s: does not load: %s\n", e->d_name, err);
            failures++;
            continue;
        }
        scenes++;
        for (const char *p = s.warnings; p && *p;) {
            const char *nl = strchr(p, '\n');
            size_t len = nl ? (size_t)(nl - p) : strlen(p);
            char line[1024];
            snprintf(line, sizeof line, "%.*s", (int)(len < 1000 ? len : 1000), p);
            if (strstr(line, "extension") && !warning_is_pending(line)) {
                printf("%s: %s\n", e->d_name, line);
                failures++;
            }
            p += len + (nl ? 1 : 0);
        }
        gj_camera cam = s.num_cameras ? s.cameras[0] : gj_scene_default_camera(&s, 1.0f);
        gj_render_options o = gj_test_render_options(32, 32, 4, 8, &cam);
        gj_film *film = gj_film_create(32, 32, err, sizeof err);
        assert_non_null(film);
        gj_render_stats st;
        int rc = gj_render(&g_cl, &s, &o, film, &st, NULL, err, sizeof err);
        double sum = 0.0, peak = 0.0;
        if (!rc) {
            float rgb[32 * 32 * 3];
            gj_film_resolve_rgb(film, rgb);
            for (int i = 0; i < 32 * 32 * 3; i++) {
                sum += rgb[i];
                peak = fmax(peak, rgb[i]);
            }
        }
        gj_film_destroy(film);
        printf("%-30s mean %.4f peak %.3f%s\n", e->d_name, sum / (32 * 32 * 3), peak, rc ? " (render failed)" : "");
        if (rc || st.nonfinite || !(peak > 0.01)) {
            printf("%s: %s\n", e->d_name, rc ? err : "all black or not finite");
            failures++;
        }
        gj_scene_free(&s);
    }
    closedir(dir);
    printf("%d external scenes\n", scenes);
    assert_true(scenes >= 15);
    assert_int_equal(failures, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_double_sided_false_back_face),
        cmocka_unit_test(test_vertex_colors),
        cmocka_unit_test(test_texcoord_sets),
        cmocka_unit_test(test_khronos_vertex_colors_and_uv_sets),
        cmocka_unit_test(test_unlit),
        cmocka_unit_test(test_alpha_blend),
        cmocka_unit_test(test_thin_walled_transmission),
        cmocka_unit_test(test_every_external_scene),
    };
    return cmocka_run_group_tests(tests, gj_test_cl_setup, gj_test_cl_teardown);
}
