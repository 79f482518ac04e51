/* The default-lighting rule (lighting.h): the emitted flux of the emissive triangles, texture
 * weighted, against what a unit white environment delivers onto the scene's bounding box. */
#include "scene/lighting.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Rec.709 / sRGB luminance of linear RGB. */
static double luminance(const double rgb[3]) { return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]; }

/* sRGB transfer function, decoded (IEC 61966-2-1): glTF's emissiveTexture is sRGB-encoded. */
static double srgb_decode(uint8_t v)
{
    double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* A box-filtered pyramid of a texture's linear RGB. Level 0 is the texture's own 8-bit texels,
 * decoded when read (a 4096 x 4096 texture's coarser levels take 64 MiB, level 0 in float would
 * take 192). */
typedef struct pyramid {
    int levels;
    int w[24], h[24];
    const uint8_t *rgba0; /* level 0: the texture's RGBA8 */
    float *rgb[24];       /* levels 1..: linear RGB */
    float lut[256];       /* sRGB byte -> linear */
} pyramid;

static void pyramid_free(pyramid *p)
{
    for (int l = 1; l < p->levels; l++) free(p->rgb[l]);
    memset(p, 0, sizeof *p);
}

/* Linear RGB of texel (x, y) of level l. */
static void texel(const pyramid *p, int l, int x, int y, double out[3])
{
    const size_t i = (size_t)y * p->w[l] + x;
    for (int k = 0; k < 3; k++) out[k] = l == 0 ? p->lut[p->rgba0[i * 4 + k]] : p->rgb[l][i * 3 + k];
}

static int pyramid_build(const gj_texture *t, pyramid *p)
{
    memset(p, 0, sizeof *p);
    if (!t->rgba || t->width < 1 || t->height < 1) return -1;
    int w = t->width, h = t->height;
    for (int i = 0; i < 256; i++) p->lut[i] = (float)srgb_decode((uint8_t)i);
    p->w[0] = w; p->h[0] = h; p->rgba0 = t->rgba; p->levels = 1;
    while ((w > 1 || h > 1) && p->levels < 24) {
        int nw = (w + 1) / 2, nh = (h + 1) / 2, src = p->levels - 1;
        float *dst = malloc((size_t)nw * nh * 3 * sizeof(float));
        if (!dst) { pyramid_free(p); return -1; }
        for (int y = 0; y < nh; y++)
            for (int x = 0; x < nw; x++) {
                double s[3] = {0, 0, 0}, c[3];
                int n = 0;
                for (int dy = 0; dy < 2; dy++)
                    for (int dx = 0; dx < 2; dx++) {
                        int sx = 2 * x + dx, sy = 2 * y + dy;
                        if (sx >= w || sy >= h) continue;
                        texel(p, src, sx, sy, c);
                        for (int k = 0; k < 3; k++) s[k] += c[k];
                        n++;
                    }
                for (int k = 0; k < 3; k++) dst[((size_t)y * nw + x) * 3 + k] = (float)(s[k] / n);
            }
        p->w[p->levels] = nw; p->h[p->levels] = nh; p->rgb[p->levels] = dst; p->levels++;
        w = nw; h = nh;
    }
    return 0;
}

/* A texel index along one axis for coordinate c (texels), by the glTF sampler's wrap mode. In
 * doubles, with fmod, so that no UV however large overflows an integer conversion. */
static int wrap_index(double c, int n, int mode)
{
    if (!isfinite(c)) c = 0.0;
    if (mode == 33071) return c < 0.0 ? 0 : (c >= n ? n - 1 : (int)c); /* CLAMP_TO_EDGE */
    const double period = mode == 33648 ? 2.0 * n : (double)n;        /* MIRRORED_REPEAT : REPEAT */
    double m = fmod(c, period);
    if (m < 0.0) m += period;
    int i = (int)m;
    if (i >= (int)period) i = 0;
    if (mode == 33648 && i >= n) i = 2 * n - 1 - i;
    return i < 0 ? 0 : (i >= n ? n - 1 : i);
}

/* The points of a triangle split into 4 x 4 = 16 similar triangles, at their centroids:
 * barycentric (b1, b2) of the 16 points, uniform over the area. */
#define GJ_LIGHTING_SPLIT 4
#define GJ_LIGHTING_SAMPLES (GJ_LIGHTING_SPLIT * GJ_LIGHTING_SPLIT)

static void sample_points(double b1[GJ_LIGHTING_SAMPLES], double b2[GJ_LIGHTING_SAMPLES])
{
    const int n = GJ_LIGHTING_SPLIT;
    int k = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n - i; j++) {
            /* upward cell (i, j): corners (i, j), (i+1, j), (i, j+1) in units of 1/n */
            b1[k] = (3.0 * i + 1.0) / (3.0 * n);
            b2[k] = (3.0 * j + 1.0) / (3.0 * n);
            k++;
            if (j < n - i - 1) { /* downward cell: (i+1, j), (i, j+1), (i+1, j+1) */
                b1[k] = (3.0 * i + 2.0) / (3.0 * n);
                b2[k] = (3.0 * j + 2.0) / (3.0 * n);
                k++;
            }
        }
}

/* Mean linear RGB of the texture over the UV triangle uv[0..2] (after KHR_texture_transform):
 * 16 points at the pyramid level where 16 texels cover the footprint. */
static void footprint_mean(const pyramid *p, const gj_texture *t, const double uv[3][2], double out[3])
{
    double du1 = uv[1][0] - uv[0][0], dv1 = uv[1][1] - uv[0][1];
    double du2 = uv[2][0] - uv[0][0], dv2 = uv[2][1] - uv[0][1];
    double texels = 0.5 * fabs(du1 * dv2 - du2 * dv1) * p->w[0] * p->h[0];
    int level = 0;
    while (level + 1 < p->levels && texels / ldexp(1.0, 2 * level) > GJ_LIGHTING_SAMPLES) level++;
    double b1[GJ_LIGHTING_SAMPLES], b2[GJ_LIGHTING_SAMPLES];
    sample_points(b1, b2);
    const int w = p->w[level], h = p->h[level];
    out[0] = out[1] = out[2] = 0.0;
    for (int s = 0; s < GJ_LIGHTING_SAMPLES; s++) {
        double u = uv[0][0] + b1[s] * du1 + b2[s] * du2, v = uv[0][1] + b1[s] * dv1 + b2[s] * dv2;
        int x = wrap_index(u * w, w, t->wrap_s), y = wrap_index(v * h, h, t->wrap_t);
        double c[3];
        texel(p, level, x, y, c);
        for (int k = 0; k < 3; k++) out[k] += c[k] / GJ_LIGHTING_SAMPLES;
    }
}

static double triangle_area(const gj_scene *s, size_t t)
{
    const float *p0 = &s->positions[3 * s->indices[3 * t]], *p1 = &s->positions[3 * s->indices[3 * t + 1]],
                *p2 = &s->positions[3 * s->indices[3 * t + 2]];
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) { e1[k] = (double)p1[k] - p0[k]; e2[k] = (double)p2[k] - p0[k]; }
    double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2], cz = e1[0] * e2[1] - e1[1] * e2[0];
    return 0.5 * sqrt(cx * cx + cy * cy + cz * cz);
}

static const gj_material *triangle_material(const gj_scene *s, size_t t)
{
    int32_t m = s->tri_material ? s->tri_material[t] : -1;
    return (m >= 0 && (size_t)m < s->num_materials) ? &s->materials[m] : NULL;
}

/* The emissive texture of triangle t's material, -1 when none. */
static int emissive_texture(const gj_scene *s, size_t t)
{
    const gj_material *m = triangle_material(s, t);
    const int x = m ? m->emissive_tex.texture : -1;
    return (x >= 0 && (size_t)x < s->num_textures) ? x : -1;
}

/* Mean emitted luminance of triangle t, with the texture's pyramid *p (built on demand). */
static double emitted_luminance(const gj_scene *s, size_t t, pyramid *pyr, int *pyr_tex)
{
    const gj_material *m = triangle_material(s, t);
    if (!m || !(m->emissive[0] > 0.0f || m->emissive[1] > 0.0f || m->emissive[2] > 0.0f)) return 0.0;
    double rgb[3] = {m->emissive[0], m->emissive[1], m->emissive[2]};
    const gj_texref *r = &m->emissive_tex;
    if (r->texture >= 0 && (size_t)r->texture < s->num_textures) {
        if (*pyr_tex != r->texture) {
            pyramid_free(pyr);
            *pyr_tex = -1;
            if (pyramid_build(&s->textures[r->texture], pyr) != 0) return luminance(rgb); /* out of memory: the factor */
            *pyr_tex = r->texture;
        }
        const float *uvs = gj_scene_texcoords(s, r->texcoord);
        double uv[3][2];
        for (int k = 0; k < 3; k++) {
            const float *c = uvs ? &uvs[2 * s->indices[3 * t + k]] : (const float[2]){0, 0};
            const float *M = r->transform; /* uv' = M (u, v, 1), KHR_texture_transform */
            uv[k][0] = M[0] * c[0] + M[1] * c[1] + M[2];
            uv[k][1] = M[3] * c[0] + M[4] * c[1] + M[5];
        }
        double tex[3];
        footprint_mean(pyr, &s->textures[r->texture], uv, tex);
        for (int k = 0; k < 3; k++) rgb[k] *= tex[k];
    }
    return luminance(rgb);
}

double gj_triangle_emitted_luminance(const gj_scene *scene, size_t t)
{
    pyramid p;
    memset(&p, 0, sizeof p);
    int tex = -1;
    double l = t < scene->num_triangles ? emitted_luminance(scene, t, &p, &tex) : 0.0;
    pyramid_free(&p);
    return l;
}

void gj_scene_lighting_rule(const gj_scene *s, gj_scene_lighting *out)
{
    memset(out, 0, sizeof *out);
    for (size_t k = 0; k < s->num_lights; k++) {
        const gj_light *l = &s->lights[k];
        double rgb[3] = {l->color[0] * (double)l->intensity, l->color[1] * (double)l->intensity,
                         l->color[2] * (double)l->intensity};
        if (luminance(rgb) > 0.0) out->punctual++;
    }
    /* The triangles in the order of their emissive texture (a counting sort), so that one
     * pyramid at a time is built, once per texture. Per material: emitting area and flux, for
     * its mean emitted radiance. */
    pyramid p;
    memset(&p, 0, sizeof p);
    int tex = -1;
    double *mat_area = calloc(s->num_materials ? s->num_materials : 1, sizeof(double));
    double *mat_flux = calloc(s->num_materials ? s->num_materials : 1, sizeof(double));
    size_t *order = malloc((s->num_triangles ? s->num_triangles : 1) * sizeof(size_t));
    size_t *start = calloc(s->num_textures + 2, sizeof(size_t));
    if (order && start) {
        for (size_t t = 0; t < s->num_triangles; t++) start[emissive_texture(s, t) + 2]++;
        for (size_t b = 1; b < s->num_textures + 2; b++) start[b] += start[b - 1];
        for (size_t t = 0; t < s->num_triangles; t++) order[start[emissive_texture(s, t) + 1]++] = t;
    }
    for (size_t i = 0; i < s->num_triangles; i++) {
        const size_t t = order && start ? order[i] : i;
        const gj_material *m = triangle_material(s, t);
        if (!m || !(m->emissive[0] > 0.0f || m->emissive[1] > 0.0f || m->emissive[2] > 0.0f)) continue;
        double area = triangle_area(s, t);
        if (!(area > 0.0)) continue;
        out->emissive_triangles++;
        double lum = emitted_luminance(s, t, &p, &tex);
        out->emitted += area * lum;
        if (mat_area && mat_flux) {
            mat_area[s->tri_material[t]] += area;
            mat_flux[s->tri_material[t]] += area * lum;
        }
    }
    pyramid_free(&p);
    for (size_t m = 0; mat_area && mat_flux && m < s->num_materials; m++)
        if (mat_area[m] > 0.0 && mat_flux[m] / mat_area[m] > out->max_luminance)
            out->max_luminance = mat_flux[m] / mat_area[m];
    free(mat_area);
    free(mat_flux);
    free(order);
    free(start);
    double d[3];
    for (int k = 0; k < 3; k++) d[k] = (double)s->bounds_max[k] - s->bounds_min[k];
    out->reference = 2.0 * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0]);
    if (out->punctual) out->rule = GJ_LIT_BY_PUNCTUAL;
    else if (out->max_luminance >= GJ_EMITTER_LIGHT_RADIANCE * (1.0 - 1e-6) ||
             (out->emitted > 0.0 && out->emitted >= GJ_EMITTER_LIGHT_FRACTION * out->reference))
        out->rule = GJ_LIT_BY_EMITTERS;
    else out->rule = GJ_LIT_BY_DEFAULT_ENV;
}

void gj_scene_lighting_describe(const gj_scene_lighting *l, const char *name, int default_env, char *buf, size_t n)
{
    const double frac = l->reference > 0.0 ? l->emitted / l->reference : 0.0;
    if (!default_env && l->rule == GJ_LIT_BY_PUNCTUAL) {
        snprintf(buf, n, "%s is lit by its %zu punctual light(s)%s", name, l->punctual,
                 l->emissive_triangles ? " and its emitters" : "");
    } else if (!default_env) {
        snprintf(buf, n, "%s is lit by its emitters (%zu triangles, brightest material's mean radiance %.3g%s %g, "
                 "flux %.3g of a unit white environment's onto the bounds%s %g)", name, l->emissive_triangles,
                 l->max_luminance,
                 l->max_luminance >= GJ_EMITTER_LIGHT_RADIANCE * (1.0 - 1e-6) ? ", at least" : ", below",
                 GJ_EMITTER_LIGHT_RADIANCE, frac, frac >= GJ_EMITTER_LIGHT_FRACTION ? ", at least" : ", below",
                 GJ_EMITTER_LIGHT_FRACTION);
    } else if (l->emissive_triangles) {
        snprintf(buf, n, "%s has no light bright enough (emitters: %zu triangles, brightest material's mean "
                 "radiance %.3g, below %g; flux %.3g of a unit white environment's onto the bounds, below %g): lit by a uniform "
                 "white environment", name, l->emissive_triangles, l->max_luminance, GJ_EMITTER_LIGHT_RADIANCE,
                 frac, GJ_EMITTER_LIGHT_FRACTION);
    } else {
        snprintf(buf, n, "%s has no light: lit by a uniform white environment", name);
    }
}
