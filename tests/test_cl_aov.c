/* The AOV stage on PoCL (--aov, docs/aov.md), through the library (gj_render with an AOV film),
 * on scenes built in memory whose AOVs are known exactly:
 *  - a flat floor z = 0 in two materials (x < 0 and x > 0) seen from above: the albedo is each
 *    half's base colour, the normal (0, 0, 1), P.z = 0 and P.x, P.y inside the pixel's footprint
 *    on the floor (pixel-filtered), the depth between the nearest and the farthest distance of
 *    that footprint, the material index that of the half under the pixel's centre;
 *  - a mirror floor (smooth glTF metal) under a diffuse ceiling behind the camera: the albedo is
 *    the mirror's F0 (its base colour) times the ceiling's colour, the normal the ceiling's
 *    (turned toward the ray), while depth, position and material stay the mirror's (first hit);
 *  - a smooth glass sheet over a diffuse floor: the albedo is the floor's times the mean
 *    Fresnel transmittance (the reflection sees the environment: albedo 0);
 *  - a base-colour texture (sRGB, nearest) scales the base colour per hit, as in the shade stage;
 *  - the list parser refuses unknown names, naming them. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "common/cl_fixture.h"
#include "common/test_util.h"
#include "film/aov_film.h"
#include "film/film.h"
#include "render/render.h"
#include "scene/scene.h"

#define W 16
#define H 16
#define CAM_Z 3.0f
#define YFOV 0.8f

/* A horizontal quad z = z0 over [x0, x1] x [y0, y1], facing up (+z) or down, material m. */
typedef struct quad { float x0, x1, y0, y1, z0; int up, m; } quad;

static void make_scene(gj_scene *s, const quad *q, int nq, const gj_material *mats, int nm)
{
    memset(s, 0, sizeof *s);
    snprintf(s->path, sizeof s->path, "<aov test scene>");
    s->num_vertices = (size_t)nq * 4;
    s->positions = malloc(s->num_vertices * 3 * sizeof(float));
    s->normals = malloc(s->num_vertices * 3 * sizeof(float));
    s->texcoords0 = calloc(s->num_vertices * 2, sizeof(float));
    s->texcoords1 = calloc(s->num_vertices * 2, sizeof(float));
    s->num_triangles = (size_t)nq * 2;
    s->indices = malloc(s->num_triangles * 3 * sizeof(uint32_t));
    s->tri_material = malloc(s->num_triangles * sizeof(int32_t));
    for (int i = 0; i < nq; i++) {
        float xs[4] = { q[i].x0, q[i].x1, q[i].x1, q[i].x0 }, ys[4] = { q[i].y0, q[i].y0, q[i].y1, q[i].y1 };
        for (int k = 0; k < 4; k++) {
            float *p = s->positions + 3 * (4 * i + k), *n = s->normals + 3 * (4 * i + k);
            p[0] = xs[k]; p[1] = ys[k]; p[2] = q[i].z0;
            n[0] = 0.0f; n[1] = 0.0f; n[2] = q[i].up ? 1.0f : -1.0f;
        }
        uint32_t b = 4 * i;
        uint32_t up[6] = { b, b + 1, b + 2, b, b + 2, b + 3 }, down[6] = { b, b + 2, b + 1, b, b + 3, b + 2 };
        memcpy(s->indices + 6 * i, q[i].up ? up : down, sizeof up);
        s->tri_material[2 * i] = s->tri_material[2 * i + 1] = q[i].m;
    }
    s->num_materials = (size_t)nm;
    s->materials = malloc((size_t)nm * sizeof(gj_material));
    memcpy(s->materials, mats, (size_t)nm * sizeof(gj_material));
    gj_scene_compute_bounds(s);
}

static gj_material colour(float r, float g, float b)
{
    gj_material m = gj_test_lambert(1.0f);
    m.base_color[0] = r; m.base_color[1] = g; m.base_color[2] = b;
    return m;
}

/* The camera at (0, 0, CAM_Z) looking down -z (glTF: identity rotation), +y up. */
static gj_camera camera(void)
{
    gj_camera c;
    memset(&c, 0, sizeof c);
    c.to_world[0] = c.to_world[5] = c.to_world[10] = c.to_world[15] = 1.0f;
    c.to_world[14] = CAM_Z;
    c.yfov = YFOV;
    c.aspect = 1.0f;
    return c;
}

/* Renders the scene with every AOV; out: W*H*GJ_AOV_RESOLVED floats. */
static void render_aovs(gj_scene *s, int spp, float *out)
{
    gj_camera cam = camera();
    gj_render_options o = gj_test_render_options(W, H, spp, 4, &cam);
    char err[512] = "";
    gj_film *film = gj_film_create(W, H, err, sizeof err);
    gj_aov_film *aov = gj_aov_film_create(W, H, GJ_AOV_BIT_ALL, err, sizeof err);
    assert_non_null(film);
    assert_non_null(aov);
    o.aov = aov;
    gj_render_stats st;
    int rc = gj_render(&g_cl, s, &o, film, &st, NULL, err, sizeof err);
    if (rc) fprintf(stderr, "render failed: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal(st.spp_done, spp);
    gj_aov_film_resolve(aov, out);
    for (int i = 0; i < W * H * GJ_AOV_RESOLVED; i++) assert_true(isfinite(out[i]));
    gj_aov_film_destroy(aov);
    gj_film_destroy(film);
}

/* The film coordinates (gj_camera_ray) of pixel corner (px, py): s = (2 px / W - 1) tan(fov/2). */
static double film_x(double px) { return (2.0 * px / W - 1.0) * tan(0.5 * YFOV); }
static double film_y(double py) { return (1.0 - 2.0 * py / H) * tan(0.5 * YFOV); }

static void test_flat_floor(void **state)
{
    (void)state;
    gj_material mats[2] = { colour(0.8f, 0.2f, 0.1f), colour(0.1f, 0.5f, 0.9f) };
    quad q[2] = { { -4, 0, -4, 4, 0, 1, 0 }, { 0, 4, -4, 4, 0, 1, 1 } };
    gj_scene s;
    make_scene(&s, q, 2, mats, 2);
    float *a = malloc(sizeof(float) * W * H * GJ_AOV_RESOLVED);
    render_aovs(&s, 4, a);
    int worst_depth = 0;
    for (int py = 0; py < H; py++)
        for (int px = 0; px < W; px++) {
            const float *p = a + (py * W + px) * GJ_AOV_RESOLVED;
            int m = px < W / 2 ? 0 : 1;   /* the halves meet at x = 0, a pixel edge */
            for (int k = 0; k < 3; k++) gj_test_assert_close(p[k], mats[m].base_color[k], 1e-5);
            gj_test_assert_vec3(p + 3, 0.0, 0.0, 1.0, 1e-5);
            assert_int_equal((int)p[10], m);
            /* the footprint of the pixel on the floor: x = CAM_Z sx, y = CAM_Z sy */
            double xa = CAM_Z * film_x(px), xb = CAM_Z * film_x(px + 1);
            double ya = CAM_Z * film_y(py + 1), yb = CAM_Z * film_y(py);
            assert_true(p[7] > xa - 1e-5 && p[7] < xb + 1e-5);
            assert_true(p[8] > ya - 1e-5 && p[8] < yb + 1e-5);
            gj_test_assert_close(p[9], 0.0, 1e-5);
            /* depth: between the footprint's nearest and farthest points from the camera */
            double nx = fmin(fabs(xa), fabs(xb)) * (xa * xb > 0), ny = fmin(fabs(ya), fabs(yb)) * (ya * yb > 0);
            double fx = fmax(fabs(xa), fabs(xb)), fy = fmax(fabs(ya), fabs(yb));
            double dmin = sqrt(CAM_Z * CAM_Z + nx * nx + ny * ny), dmax = sqrt(CAM_Z * CAM_Z + fx * fx + fy * fy);
            if (!(p[6] >= dmin - 1e-4 && p[6] <= dmax + 1e-4)) {
                fprintf(stderr, "pixel %d,%d: depth %g not in [%g, %g]\n", px, py, p[6], dmin, dmax);
                worst_depth++;
            }
        }
    assert_int_equal(worst_depth, 0);
    printf("flat floor: albedo, normal, position, depth and material index as expected at %dx%d\n", W, H);
    free(a);
    gj_scene_free(&s);
}

static double srgb_to_linear(int byte)
{
    double c = byte / 255.0;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static void test_textured_albedo(void **state)
{
    (void)state;
    /* One quad over x in [-4, 4] with u = (x + 4) / 8: a 2x1 texture (nearest) whose texels meet
     * at x = 0, a pixel edge; the base colour factor scales the texel. */
    gj_material m = colour(0.5f, 1.0f, 0.8f);
    m.base_color_tex = gj_texref_none();
    m.base_color_tex.texture = 0;
    quad q[1] = { { -4, 4, -4, 4, 0, 1, 0 } };
    gj_scene s;
    make_scene(&s, q, 1, &m, 1);
    float uv[4][2] = { { 0, 1 }, { 1, 1 }, { 1, 0 }, { 0, 0 } };
    memcpy(s.texcoords0, uv, sizeof uv);
    memcpy(s.texcoords1, uv, sizeof uv);
    static const uint8_t texels[8] = { 200, 40, 90, 255, 15, 128, 250, 255 };
    s.num_textures = 1;
    s.textures = calloc(1, sizeof(gj_texture));
    snprintf(s.textures[0].name, sizeof s.textures[0].name, "two texels");
    s.textures[0].width = 2;
    s.textures[0].height = 1;
    s.textures[0].rgba = malloc(sizeof texels);
    memcpy(s.textures[0].rgba, texels, sizeof texels);
    s.textures[0].wrap_s = s.textures[0].wrap_t = 33071;   /* clamp */
    s.textures[0].nearest = 1;
    float *a = malloc(sizeof(float) * W * H * GJ_AOV_RESOLVED);
    render_aovs(&s, 2, a);
    for (int py = 0; py < H; py++)
        for (int px = 0; px < W; px++) {
            const float *p = a + (py * W + px) * GJ_AOV_RESOLVED;
            const uint8_t *t = texels + (px < W / 2 ? 0 : 4);
            for (int k = 0; k < 3; k++) gj_test_assert_close(p[k], m.base_color[k] * srgb_to_linear(t[k]), 1e-5);
        }
    printf("texture: albedo = base colour factor x sRGB-decoded texel\n");
    free(a);
    gj_scene_free(&s);
}

/* COLOR_0 multiplies the base colour in the albedo (as in the shade stage); an unlit material's albedo
 * is its base colour (factor x COLOR_0); alphaMode BLEND is the coverage-weighted mix the camera sees:
 * a quad of alpha 0.25 in colour A over a floor in colour B has albedo 0.25 A + 0.75 B over the pixels'
 * samples (the path tracer's stochastic transparency: per sample one surface or the other). */
static void test_vertex_color_unlit_blend(void **state)
{
    (void)state;
    /* left half: a Lambert floor with COLOR_0 (0.5, 0.25, 1); right half: the same colour unlit */
    gj_material lit = colour(0.8f, 0.6f, 0.4f), unlit = colour(0.8f, 0.6f, 0.4f);
    unlit.unlit = 1;
    gj_material mats[2] = { lit, unlit };
    quad q[2] = { { -4, 0, -4, 4, 0, 1, 0 }, { 0, 4, -4, 4, 0, 1, 1 } };
    gj_scene s;
    make_scene(&s, q, 2, mats, 2);
    const float vc[4] = { 0.5f, 0.25f, 1.0f, 1.0f };
    s.colors = malloc(s.num_vertices * 4 * sizeof(float));
    for (size_t v = 0; v < s.num_vertices; v++) memcpy(s.colors + 4 * v, vc, sizeof vc);
    float *a = malloc(sizeof(float) * W * H * GJ_AOV_RESOLVED);
    render_aovs(&s, 2, a);
    for (int py = 0; py < H; py++)
        for (int px = 0; px < W; px++) {
            const float *p = a + (py * W + px) * GJ_AOV_RESOLVED;
            for (int k = 0; k < 3; k++) gj_test_assert_close(p[k], lit.base_color[k] * vc[k], 1e-5);
        }
    printf("COLOR_0 (lit and unlit): albedo = base colour x vertex colour; unlit: (%.3f %.3f %.3f)\n",
           a[(W - 1) * GJ_AOV_RESOLVED], a[(W - 1) * GJ_AOV_RESOLVED + 1], a[(W - 1) * GJ_AOV_RESOLVED + 2]);
    gj_scene_free(&s);
    /* BLEND: the quad at z = 1 (alpha 0.25) over the floor at z = 0 */
    gj_material top = colour(0.9f, 0.1f, 0.1f), floor = colour(0.1f, 0.2f, 0.9f);
    top.base_color[3] = 0.25f;
    top.alpha_mode = GJ_ALPHA_BLEND;
    gj_material bm[2] = { top, floor };
    quad qb[2] = { { -4, 4, -4, 4, 1, 1, 0 }, { -4, 4, -4, 4, 0, 1, 1 } };
    make_scene(&s, qb, 2, bm, 2);
    const int spp = 64;
    render_aovs(&s, spp, a);
    double mean[3] = { 0, 0, 0 };
    for (int i = 0; i < W * H; i++)
        for (int k = 0; k < 3; k++) mean[k] += a[i * GJ_AOV_RESOLVED + k] / (W * H);
    /* per sample a Bernoulli choice of two colours: sigma of the image mean sqrt(a (1 - a) / n) |A - B| */
    const double al = 0.25, n = (double)W * H * spp;
    for (int k = 0; k < 3; k++) {
        double want = al * top.base_color[k] + (1 - al) * floor.base_color[k];
        double sig = sqrt(al * (1 - al) / n) * fabs(top.base_color[k] - floor.base_color[k]);
        printf("BLEND alpha 0.25 over the floor, channel %d: albedo %.5f, want %.5f (+-%.5f)\n", k, mean[k], want, sig);
        assert_true(fabs(mean[k] - want) < 5 * sig + 1e-6);
    }
    free(a);
    gj_scene_free(&s);
}

static void test_mirror_chain(void **state)
{
    (void)state;
    gj_material mirror = colour(0.9f, 0.9f, 0.5f);
    mirror.metallic = 1.0f;
    mirror.roughness = 0.0f;
    gj_material ceiling = colour(0.2f, 0.6f, 0.4f);
    gj_material mats[2] = { mirror, ceiling };
    /* the ceiling at z = 5, behind the camera, facing down; wide enough for every reflected ray */
    quad q[2] = { { -4, 4, -4, 4, 0, 1, 0 }, { -20, 20, -20, 20, 5, 0, 1 } };
    gj_scene s;
    make_scene(&s, q, 2, mats, 2);
    float *a = malloc(sizeof(float) * W * H * GJ_AOV_RESOLVED);
    render_aovs(&s, 2, a);
    for (int i = 0; i < W * H; i++) {
        const float *p = a + i * GJ_AOV_RESOLVED;
        gj_test_assert_vec3(p, 0.9 * 0.2, 0.9 * 0.6, 0.5 * 0.4, 1e-5);   /* F0 x the ceiling */
        gj_test_assert_vec3(p + 3, 0.0, 0.0, -1.0, 1e-5);                /* the ceiling's, toward the ray */
        gj_test_assert_close(p[9], 0.0, 1e-5);                           /* first hit: the mirror */
        assert_true(p[6] >= CAM_Z - 1e-4 && p[6] < CAM_Z * 1.2);
        assert_int_equal((int)p[10], 0);
    }
    printf("mirror: albedo F0 x ceiling, the ceiling's normal, the mirror's depth and index\n");
    free(a);
    gj_scene_free(&s);
}

/* Unpolarized Fresnel reflectance of an interface 1 -> n at cos_i. */
static double fresnel(double n, double ci)
{
    double st2 = (1.0 - ci * ci) / (n * n), ct = sqrt(1.0 - st2);
    double rs = (ci - n * ct) / (ci + n * ct), rp = (n * ci - ct) / (n * ci + ct);
    return 0.5 * (rs * rs + rp * rp);
}

static void test_glass_fresnel_blend(void **state)
{
    (void)state;
    gj_material glass = colour(1.0f, 1.0f, 1.0f);
    glass.transmission = 1.0f;
    glass.roughness = 0.0f;
    glass.ior = 1.5f;
    glass.double_sided = 1;
    gj_material floor = colour(0.3f, 0.6f, 0.9f);
    gj_material mats[2] = { glass, floor };
    quad q[2] = { { -4, 4, -4, 4, 1, 1, 0 }, { -8, 8, -8, 8, 0, 1, 1 } };
    gj_scene s;
    make_scene(&s, q, 2, mats, 2);
    float *a = malloc(sizeof(float) * W * H * GJ_AOV_RESOLVED);
    const int spp = 64;
    render_aovs(&s, spp, a);
    /* Every sample: reflected (the environment, 0) with probability F, else refracted into the
     * sheet and on to the floor (the sheet is not closed: no second interface). The image mean of
     * albedo / floor colour is the mean of 1 - F over the pixels' rays, F at each pixel's centre
     * (F varies by < 1e-3 across a pixel); binomial noise of the image mean: sqrt(F (1-F) /
     * (spp W H)) = 1.5e-3, so 0.01 is over 6 sigma. */
    double mean = 0.0, expect = 0.0;
    for (int py = 0; py < H; py++)
        for (int px = 0; px < W; px++) {
            const float *p = a + (py * W + px) * GJ_AOV_RESOLVED;
            double sx = film_x(px + 0.5), sy = film_y(py + 0.5);
            expect += (1.0 - fresnel(1.5, 1.0 / sqrt(1.0 + sx * sx + sy * sy))) / (W * H);
            for (int k = 0; k < 3; k++) mean += p[k] / floor.base_color[k] / (3.0 * W * H);
            gj_test_assert_close(p[9], 1.0, 1e-5);   /* first hit: the glass sheet */
            assert_int_equal((int)p[10], 0);
        }
    printf("glass: mean albedo / floor %.4f, expected 1 - F = %.4f\n", mean, expect);
    gj_test_assert_close(mean, expect, 0.01);
    assert_true(mean < 0.99);   /* not the floor's colour alone: the Fresnel reflection is there */
    free(a);
    gj_scene_free(&s);
}

static void test_parse(void **state)
{
    (void)state;
    unsigned m;
    char err[256];
    assert_int_equal(gj_aov_parse("albedo,normal", &m, err, sizeof err), 0);
    assert_int_equal(m, GJ_AOV_BIT_ALBEDO | GJ_AOV_BIT_NORMAL);
    assert_int_equal(gj_aov_parse("depth,position,material-id", &m, err, sizeof err), 0);
    assert_int_equal(m, GJ_AOV_BIT_DEPTH | GJ_AOV_BIT_POSITION | GJ_AOV_BIT_MATERIAL_ID);
    assert_int_equal(gj_aov_parse("all", &m, err, sizeof err), 0);
    assert_int_equal(m, GJ_AOV_BIT_ALL);
    assert_int_equal(gj_aov_parse("albedo,speed", &m, err, sizeof err), 1);
    assert_non_null(strstr(err, "'speed'"));
    assert_int_equal(gj_aov_parse("albedo,", &m, err, sizeof err), 1);
    assert_non_null(strstr(err, "''"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_flat_floor),
        cmocka_unit_test(test_textured_albedo),
        cmocka_unit_test(test_vertex_color_unlit_blend),
        cmocka_unit_test(test_mirror_chain),
        cmocka_unit_test(test_glass_fresnel_blend),
    };
    return cmocka_run_group_tests_name("cl_aov", tests, gj_test_cl_setup, gj_test_cl_teardown);
}
