/* glTF material textures per hit (kernels/materials/material_textures.h, kernels/shade/bsdf_bounce.h),
 * small renders of in-memory scenes under a uniform white environment, each texture against the
 * factor-only material it must equal: a constant texture of value v renders as the factor v (the
 * same seed, so the same random numbers: the match is far tighter than the difference between the
 * factor v and the factor 1, which the test checks too):
 *  - KHR_materials_diffuse_transmission: diffuseTransmissionTexture (A, linear) and
 *    diffuseTransmissionColorTexture (RGB, sRGB);
 *  - the material report lines of those textures (loaded from a written glTF);
 *  - the KHR_materials_specular sweep (specularFactor, specularColorFactor): monotonic. */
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
#include "image/png.h"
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

/* ---- the specular sweep ------------------------------------------------------------------ */
/* Two rows of five smooth-shaded spheres (test_cl_layers' sweep layout) in a uniform white environment
 * over a grey 0.1 Lambert base, roughness 0.3: specularFactor 0 .. 1 (white colour), then
 * specularColorFactor grey 0 .. 1 (factor 1; F0 = 0.04 x colour, so 0 reflects nothing). Both brighten
 * monotonically: each step's change of a sphere's mean above 3 sigma of the Monte Carlo error (two
 * seeds). GJPT_WRITE_DOC_IMAGES=1 writes docs/materials/specular_factor.png and specular_color.png. */
enum { SW_COLS = 5, SW_ROWS = 2, SW_LAT = 12, SW_LON = 24 };
#define SW_STEP 2.5f
#define SW_R 0.42f

static void sphere_quads(const float c[3], float r, int m, gj_test_quad *q)
{
    for (int i = 0; i < SW_LAT; i++)
        for (int j = 0; j < SW_LON; j++) {
            double t0 = M_PI * i / SW_LAT, t1 = M_PI * (i + 1) / SW_LAT;
            double p0 = 2 * M_PI * j / SW_LON, p1 = 2 * M_PI * (j + 1) / SW_LON;
            double tt[4] = {t0, t0, t1, t1}, pp[4] = {p0, p1, p1, p0};   /* counter-clockwise from outside */
            gj_test_quad *o = &q[i * SW_LON + j];
            for (int k = 0; k < 4; k++) {
                o->p[k][0] = c[0] + r * (float)(sin(tt[k]) * cos(pp[k]));
                o->p[k][1] = c[1] + r * (float)cos(tt[k]);
                o->p[k][2] = c[2] + r * (float)(sin(tt[k]) * sin(pp[k]));
            }
            o->material = m;
        }
}

static float *sweep_render(const gj_scene *s, const gj_camera *cam, int w, int h, int spp, unsigned seed)
{
    gj_render_options o = gj_test_render_options(w, h, spp, 8, cam);
    o.seed = seed;
    o.env.type = GJ_ENV_UNIFORM;
    o.env.color[0] = o.env.color[1] = o.env.color[2] = 1.0f;
    char err[512] = "";
    gj_film *film = gj_film_create(w, h, err, sizeof err);
    assert_non_null(film);
    gj_render_stats st;
    int rc = gj_render(&g_cl, s, &o, film, &st, NULL, err, sizeof err);
    if (rc) fprintf(stderr, "render failed: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal((int)st.nonfinite, 0);
    float *rgb = malloc(sizeof(float) * 3 * (size_t)w * h);
    assert_non_null(rgb);
    gj_film_resolve_rgb(film, rgb);
    gj_film_destroy(film);
    return rgb;
}

static void test_specular_sweep(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("specsweep");
    const int nq = SW_LAT * SW_LON;
    gj_test_quad *q = malloc(sizeof *q * (size_t)nq * SW_COLS * SW_ROWS);
    assert_non_null(q);
    char mats[8192];
    size_t len = (size_t)snprintf(mats, sizeof mats, "[");
    for (int row = 0; row < SW_ROWS; row++)
        for (int col = 0; col < SW_COLS; col++) {
            int m = row * SW_COLS + col;
            float c[3] = {SW_STEP * ((float)col - 0.5f * (SW_COLS - 1)), SW_STEP * (0.5f * (SW_ROWS - 1) - (float)row), 0};
            sphere_quads(c, SW_R, m, q + (size_t)m * nq);
            double t = (double)col / (SW_COLS - 1);
            char ext[256];
            if (row == 0)
                snprintf(ext, sizeof ext, "\"KHR_materials_specular\":{\"specularFactor\":%.3f}", t);
            else
                snprintf(ext, sizeof ext, "\"KHR_materials_specular\":{\"specularColorFactor\":[%.3f,%.3f,%.3f]}", t, t, t);
            len += (size_t)snprintf(mats + len, sizeof mats - len,
                                    "%s{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.1,0.1,0.1,1],\"metallicFactor\":0,"
                                    "\"roughnessFactor\":0.3},\"extensions\":{%s}}", m ? "," : "", ext);
        }
    snprintf(mats + len, sizeof mats - len, "]");
    const char *path = gj_test_write_quads(dir, "sweep", q, (size_t)nq * SW_COLS * SW_ROWS, mats,
                                           "\"extensionsUsed\":[\"KHR_materials_specular\"]", NULL);
    free(q);
    gj_scene s;
    gj_test_load_scene(path, &s);
    assert_true(s.warnings == NULL || strstr(s.warnings, "ignored") == NULL);
    for (size_t v = 0; v < s.num_vertices; v++) {   /* smooth shading: normals from each sphere's centre */
        float *p = s.positions + 3 * v, *n = s.normals + 3 * v;
        float cx = SW_STEP * (roundf(p[0] / SW_STEP + 0.5f * (SW_COLS - 1)) - 0.5f * (SW_COLS - 1));
        float cy = SW_STEP * (0.5f * (SW_ROWS - 1) - roundf(0.5f * (SW_ROWS - 1) - p[1] / SW_STEP));
        float d[3] = {p[0] - cx, p[1] - cy, p[2]}, l = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int k = 0; k < 3; k++) n[k] = d[k] / l;
    }
    const int doc = getenv("GJPT_WRITE_DOC_IMAGES") != NULL;
    const int w = doc ? 600 : 200, h = doc ? 240 : 80, spp = doc ? 512 : 96;
    const double dist = 20.0, half_h = 0.5 * SW_ROWS * SW_STEP;
    gj_camera cam;
    memset(&cam, 0, sizeof cam);
    cam.to_world[0] = cam.to_world[5] = cam.to_world[10] = cam.to_world[15] = 1.0f;
    cam.to_world[14] = (float)dist;
    cam.yfov = (float)(2 * atan(half_h / dist));
    cam.aspect = (float)w / h;
    cam.znear = 0.1f;
    float *img[2];
    for (int r = 0; r < 2; r++) img[r] = sweep_render(&s, &cam, w, h, spp, 200 + r);
    double mean[2][SW_ROWS][SW_COLS], ppu = h / (2 * half_h);
    for (int r = 0; r < 2; r++)
        for (int row = 0; row < SW_ROWS; row++)
            for (int col = 0; col < SW_COLS; col++) {
                double cx = 0.5 * w + SW_STEP * ((double)col - 0.5 * (SW_COLS - 1)) * ppu;
                double cy = 0.5 * h + SW_STEP * ((double)row - 0.5 * (SW_ROWS - 1)) * ppu;
                double r1 = 0.95 * SW_R * ppu, acc = 0;
                int cnt = 0;
                for (int y = 0; y < h; y++)
                    for (int x = 0; x < w; x++) {
                        double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
                        if (dx * dx + dy * dy > r1 * r1) continue;
                        const float *p = img[r] + 3 * ((size_t)y * w + x);
                        acc += (p[0] + p[1] + p[2]) / 3.0;
                        cnt++;
                    }
                mean[r][row][col] = acc / cnt;
            }
    double var = 0;
    for (int row = 0; row < SW_ROWS; row++)
        for (int col = 0; col < SW_COLS; col++) {
            double d = mean[0][row][col] - mean[1][row][col];
            var += 0.5 * d * d;
        }
    double sig = sqrt(var / (SW_ROWS * SW_COLS));
    const char *what[SW_ROWS] = {"specularFactor 0..1 (increasing)", "specularColorFactor 0..1 (increasing)"};
    int bad = 0;
    for (int row = 0; row < SW_ROWS; row++) {
        printf("  %-38s:", what[row]);
        for (int col = 0; col < SW_COLS; col++) printf(" %.4f", 0.5 * (mean[0][row][col] + mean[1][row][col]));
        printf("  (sigma of a mean %.5f)\n", sig);
        for (int col = 0; col + 1 < SW_COLS; col++) {
            double d = 0.5 * (mean[0][row][col + 1] + mean[1][row][col + 1] - mean[0][row][col] - mean[1][row][col]);
            bad += !(d > 3 * sig);
        }
    }
    if (doc) {
        const char *names[SW_ROWS] = {"specular_factor.png", "specular_color.png"};
        int rh = h / SW_ROWS;
        for (int row = 0; row < SW_ROWS; row++) {
            char out[1024], err[256];
            snprintf(out, sizeof out, "%s/docs/materials/%s", GJPT_SOURCE_DIR, names[row]);
            assert_int_equal(gj_png_write_preview(out, w, rh, img[0] + 3 * (size_t)(row * rh) * w, 0.0f, err,
                                                  sizeof err), 0);
            printf("  wrote %s\n", out);
        }
    }
    assert_int_equal(bad, 0);
    free(img[0]);
    free(img[1]);
    gj_scene_free(&s);
    gj_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_diffuse_transmission_textures),
        cmocka_unit_test(test_report),
        cmocka_unit_test(test_specular_sweep),
    };
    return cmocka_run_group_tests_name("cl_gltf_textures", tests, gj_test_cl_setup, gj_test_cl_teardown);
}
