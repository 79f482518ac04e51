/* glTF material textures per hit (kernels/materials/material_textures.h, kernels/shade/bsdf_bounce.h),
 * small renders of in-memory scenes under a uniform white environment, each texture against the
 * factor-only material it must equal: a constant texture of value v renders as the factor v (the
 * same seed, so the same random numbers: the match is far tighter than the difference between the
 * factor v and the factor 1, which the test checks too):
 *  - KHR_materials_diffuse_transmission: diffuseTransmissionTexture (A, linear) and
 *    diffuseTransmissionColorTexture (RGB, sRGB);
 *  - the material report lines of those textures (loaded from a written glTF). */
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
#include "common/gltf_writer.h"
#include "common/test_util.h"
#include "film/film.h"
#include "render/render.h"
#include "scene/scene.h"

/* The quad z = 0 over [-1, 1]^2 facing +z (material 0, constant UV 0.5), and `nt` 1x1 RGBA textures. */
static void make_scene(gj_scene *s, const gj_material *m, const uint8_t (*tex)[4], int nt)
{
    memset(s, 0, sizeof *s);
    snprintf(s->path, sizeof s->path, "<texture test quad>");
    s->num_vertices = 4;
    s->positions = calloc(12, sizeof(float));
    s->normals = calloc(12, sizeof(float));
    s->texcoords0 = calloc(8, sizeof(float));
    s->texcoords1 = calloc(8, sizeof(float));
    const float xs[4] = {-1, 1, 1, -1}, ys[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; k++) {
        s->positions[3 * k] = xs[k];
        s->positions[3 * k + 1] = ys[k];
        s->normals[3 * k + 2] = 1.0f;
        s->texcoords0[2 * k] = s->texcoords0[2 * k + 1] = 0.5f;
        s->texcoords1[2 * k] = s->texcoords1[2 * k + 1] = 0.5f;
    }
    s->num_triangles = 2;
    s->indices = malloc(6 * sizeof(uint32_t));
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    memcpy(s->indices, idx, sizeof idx);
    s->tri_material = calloc(2, sizeof(int32_t));
    s->num_materials = 1;
    s->materials = malloc(sizeof(gj_material));
    s->materials[0] = *m;
    if (nt > 0) {
        s->textures = calloc((size_t)nt, sizeof(gj_texture));
        s->num_textures = (size_t)nt;
        for (int t = 0; t < nt; t++) {
            gj_texture *x = &s->textures[t];
            snprintf(x->name, sizeof x->name, "const%d", t);
            x->width = x->height = 1;
            x->rgba = malloc(4);
            memcpy(x->rgba, tex[t], 4);
            x->wrap_s = x->wrap_t = 10497;
        }
    }
    gj_scene_compute_bounds(s);
}

/* The mean of the w x w image of the quad seen from (0, 0, 2) looking down -z (it fills the view),
 * under a uniform white environment (both sides lit), `spp` samples, seed 5. */
static double render_mean(gj_scene *s, int spp)
{
    const int w = 16;
    gj_camera cam;
    memset(&cam, 0, sizeof cam);
    cam.to_world[0] = cam.to_world[5] = cam.to_world[10] = cam.to_world[15] = 1.0f;
    cam.to_world[14] = 2.0f;
    cam.yfov = 0.6f;
    cam.aspect = 1.0f;
    gj_render_options o = gj_test_render_options(w, w, spp, 6, &cam);
    o.seed = 5;
    o.env.type = GJ_ENV_UNIFORM;
    o.env.color[0] = o.env.color[1] = o.env.color[2] = 1.0f;
    char err[512] = "";
    gj_film *film = gj_film_create(w, w, err, sizeof err);
    assert_non_null(film);
    gj_render_stats st;
    int rc = gj_render(&g_cl, s, &o, film, &st, NULL, err, sizeof err);
    if (rc) fprintf(stderr, "render failed: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal((int)st.nonfinite, 0);
    float *rgb = malloc(sizeof(float) * 3 * (size_t)w * w);
    gj_film_resolve_rgb(film, rgb);
    gj_film_destroy(film);
    double m = 0;
    for (int i = 0; i < 3 * w * w; i++) m += rgb[i] / (3.0 * w * w);
    free(rgb);
    return m;
}

static double srgb_to_linear(int byte)
{
    double c = byte / 255.0;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* A dark Lambert base that transmits diffusely (the environment behind it lit too, its colour
 * distinct from the reflection's). */
static gj_material dt_material(float factor, const float color[3])
{
    gj_material m = gj_test_lambert(0.1f);
    m.diffuse_transmission = factor;
    memcpy(m.diffuse_transmission_color, color, 3 * sizeof(float));
    return m;
}

static double dt_render(float factor, const float color[3], int tex_slot, const uint8_t texel[4], int spp)
{
    gj_material m = dt_material(factor, color);
    if (tex_slot == 1) {
        m.diffuse_transmission_tex = gj_texref_none();
        m.diffuse_transmission_tex.texture = 0;
    } else if (tex_slot == 2) {
        m.diffuse_transmission_color_tex = gj_texref_none();
        m.diffuse_transmission_color_tex.texture = 0;
    }
    gj_scene s;
    const uint8_t (*t)[4] = (const uint8_t (*)[4])texel;
    make_scene(&s, &m, t, tex_slot ? 1 : 0);
    double r = render_mean(&s, spp);
    gj_scene_free(&s);
    return r;
}

static void test_diffuse_transmission_textures(void **state)
{
    (void)state;
    const int spp = 16;
    const float white[3] = {1, 1, 1};
    /* diffuseTransmissionTexture: A = 153 (0.6) with the factor 1 vs the factor 0.6 */
    const uint8_t a153[4] = {255, 255, 255, 153};
    double tex = dt_render(1.0f, white, 1, a153, spp), fac = dt_render(0.6f, white, 0, NULL, spp);
    double one = dt_render(1.0f, white, 0, NULL, spp);
    printf("diffuseTransmissionTexture A 0.6: %.6f, factor 0.6: %.6f (factor 1: %.6f)\n", tex, fac, one);
    assert_true(fabs(one - fac) > 0.02 * fac);
    /* the texel is 153/255 = 0.6 to an ulp: a sample whose uniform lies within an ulp of 0.6 could
       take the other lobe (none in 4096 expected); 1e-5 is float summation over the image */
    assert_true(fabs(tex - fac) < 1e-5 * fac);
    /* diffuseTransmissionColorTexture: RGB (255, 188, 100) sRGB with a white factor vs the factor of
       their decoded values; and a factor below 1 times the texture */
    const uint8_t c[4] = {255, 188, 100, 255};
    const float dec[3] = {(float)srgb_to_linear(255), (float)srgb_to_linear(188), (float)srgb_to_linear(100)};
    double ctex = dt_render(1.0f, white, 2, c, spp), cfac = dt_render(1.0f, dec, 0, NULL, spp);
    const float half[3] = {0.5f, 0.5f, 0.5f}, dec_half[3] = {0.5f * dec[0], 0.5f * dec[1], 0.5f * dec[2]};
    double htex = dt_render(1.0f, half, 2, c, spp), hfac = dt_render(1.0f, dec_half, 0, NULL, spp);
    printf("diffuseTransmissionColorTexture (255, 188, 100): %.6f, factor (%.4f, %.4f, %.4f): %.6f; x factor 0.5: "
           "%.6f vs %.6f (white: %.6f)\n", ctex, dec[0], dec[1], dec[2], cfac, htex, hfac, one);
    assert_true(fabs(one - cfac) > 0.02 * cfac);
    /* the textured colour is uplifted on the device (gj_uplift_lookup) instead of the host's sigmoid fit:
       the same colour within the table's interpolation (test_cl_layers' sheen colour: 2e-3) */
    assert_true(fabs(ctex - cfac) < 2e-3 * cfac);
    assert_true(fabs(htex - hfac) < 2e-3 * hfac);
}

/* The material report names the textures as honoured (factor > 0) or ignored (factor 0). */
static void test_report(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("gltftex");
    gj_test_write_png(dir, "t.png", 2, 2, NULL, 0, 0);
    const char *mats =
        "[{\"name\":\"dt\",\"extensions\":{\"KHR_materials_diffuse_transmission\":{\"diffuseTransmissionFactor\":0.5,"
        "\"diffuseTransmissionTexture\":{\"index\":0},\"diffuseTransmissionColorTexture\":{\"index\":0}}}},"
        "{\"name\":\"dt0\",\"extensions\":{\"KHR_materials_diffuse_transmission\":{"
        "\"diffuseTransmissionTexture\":{\"index\":0}}}}]";
    const char *extra = "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"t.png\"}],"
                        "\"extensionsUsed\":[\"KHR_materials_diffuse_transmission\"]";
    gj_test_quad q[2] = {{{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, 0},
                         {{{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}, 1}};
    const char *path = gj_test_write_quads(dir, "report", q, 2, mats, extra, NULL);
    gj_scene s;
    gj_test_load_scene(path, &s);
    const char *a = s.material_notes[0], *b = s.material_notes[1];
    printf("%s\n%s\n", a, b);
    assert_non_null(strstr(a, "diffuseTransmissionTexture (texture 0 't.png', TEXCOORD_0): honoured"));
    assert_non_null(strstr(a, "diffuseTransmissionColorTexture (texture 0 't.png', TEXCOORD_0): honoured"));
    assert_non_null(strstr(b, "diffuseTransmissionTexture (texture 0 't.png', TEXCOORD_0): ignored"));
    gj_scene_free(&s);
    gj_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_diffuse_transmission_textures),
        cmocka_unit_test(test_report),
    };
    return cmocka_run_group_tests_name("cl_gltf_textures", tests, gj_test_cl_setup, gj_test_cl_teardown);
}
