/* The light table on the device (kernels/lights/light_gpu.h): every emissive triangle
 * (tri_light maps triangles to entries), the punctual lights (KHR_lights_punctual) and, from
 * environment.c, an environment map; each entry is chosen for next-event estimation with a
 * probability proportional to an estimate of its power (light_cdf). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "device/scene_arrays.h"
#include "kernels/materials/material_gpu.h"
#include "spectral/spectrum.h"

/* An emissive triangle (leaf-order index i, vertices v0 and edges e1, e2): 0 when it has no area. */
static int triangle_light(gj_gpu_light *l, int i, const float *v0, const float *v1, const float *v2, const float emit[4],
                          float *area_out)
{
    float e1[3] = { v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2] };
    float e2[3] = { v2[0] - v0[0], v2[1] - v0[1], v2[2] - v0[2] };
    float cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2], cz = e1[0] * e2[1] - e1[1] * e2[0];
    float area = 0.5f * sqrtf(cx * cx + cy * cy + cz * cz);
    if (!(area > 0.0f)) return 0;
    l->n[0] = cx / (2.0f * area);
    l->n[1] = cy / (2.0f * area);
    l->n[2] = cz / (2.0f * area);
    l->type = GJ_LIGHT_TRI;
    l->prim = i;
    l->area = area;
    memcpy(l->p0, v0, 3 * sizeof(float));
    memcpy(l->p1, e1, 3 * sizeof(float));
    memcpy(l->p2, e2, 3 * sizeof(float));
    memcpy(l->emit, emit, 4 * sizeof(float));
    *area_out = area;
    return 1;
}

/* A KHR_lights_punctual light: 0 when it emits nothing. */
static int punctual_light(gj_gpu_light *l, const gj_light *s, float scene_radius, double *power)
{
    float rgb[3] = { s->color[0] * s->intensity, s->color[1] * s->intensity, s->color[2] * s->intensity };
    if (!(gj_rgb_luminance(rgb) > 0.0f)) return 0;
    l->prim = -1;
    float f, c[3];
    gj_emission_params(rgb, &f, c);
    l->emit[0] = c[0]; l->emit[1] = c[1]; l->emit[2] = c[2]; l->emit[3] = f;
    memcpy(l->p0, s->position, 3 * sizeof(float));
    memcpy(l->p1, s->direction, 3 * sizeof(float));
    double lum = gj_rgb_luminance(rgb);
    if (s->type == GJ_LIGHT_DIRECTIONAL) {
        l->type = GJ_LIGHT_DIR;
        *power = lum * M_PI * scene_radius * scene_radius;
    } else if (s->type == GJ_LIGHT_SPOT) {
        l->type = GJ_LIGHT_SPOT;
        l->p2[0] = cosf(s->outer_cone);
        l->p2[1] = cosf(s->inner_cone);
        *power = lum * 2.0 * M_PI * (1.0 - 0.5 * (l->p2[0] + l->p2[1]));
    } else {
        l->type = GJ_LIGHT_POINT;
        *power = lum * 4.0 * M_PI;
    }
    return 1;
}

int gj_device_lights(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, gj_light_table *lt, char *err,
                     size_t errlen)
{
    size_t nt = scene->num_triangles, cap = nt + scene->num_lights + 1;
    lt->lights = calloc(cap, sizeof(gj_gpu_light));
    lt->power = calloc(cap, sizeof(double));
    int32_t *tlight = malloc(nt * sizeof(int32_t));
    gj_host_array_own(&a->tri_light, tlight, nt * sizeof(int32_t));
    if (!lt->lights || !lt->power || !tlight) return gj_scene_arrays_oom(scene, err, errlen);
    const int32_t *tmat = a->tri_mat.data;
    const gj_gpu_material *mats = a->mats.data;
    const float *packed = a->tris.data;
    size_t nl = 0;
    for (size_t i = 0; i < nt; i++) {
        int32_t mi = tmat[i];
        tlight[i] = -1;
        const gj_gpu_material *m = &mats[mi];
        if (!(m->emit[3] > 0.0f)) continue;
        const float *v0 = packed + i * 12;
        float area;
        if (!triangle_light(&lt->lights[nl], (int)i, v0, v0 + 4, v0 + 8, m->emit, &area)) continue;
        const gj_material *sm = scene->num_materials ? &scene->materials[mi] : NULL;
        /* By the factor even with an emissive texture (the texel only scales it down):
         * unbiased, as every emitting triangle keeps a non-zero probability. */
        lt->power[nl] = M_PI * area * (sm ? gj_rgb_luminance(sm->emissive) : 1.0);
        tlight[i] = (int)nl;
        nl++;
    }
    g->num_emissive_tris = nl;
    for (size_t k = 0; k < scene->num_lights; k++)
        if (punctual_light(&lt->lights[nl], &scene->lights[k], g->radius, &lt->power[nl])) nl++;
    g->num_punctual = nl - g->num_emissive_tris;
    lt->count = nl;
    return 0;
}

int gj_device_light_cdf(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, gj_light_table *lt, char *err,
                        size_t errlen)
{
    size_t nl = lt->count;
    g->num_lights = nl;
    float *light_cdf = malloc((nl + 1) * sizeof(float));
    gj_host_array_own(&a->light_cdf, light_cdf, (nl + 1) * sizeof(float));
    if (!light_cdf) return gj_scene_arrays_oom(scene, err, errlen);
    double tot = 0.0;
    for (size_t k = 0; k < nl; k++) tot += lt->power[k];
    double acc = 0.0;
    light_cdf[0] = 0.0f;
    for (size_t k = 0; k < nl; k++) {
        double p = tot > 0.0 ? lt->power[k] / tot : 1.0 / (double)nl;
        lt->lights[k].pmf = (float)p;
        acc += p;
        light_cdf[k + 1] = (float)acc;
    }
    if (nl) light_cdf[nl] = 1.0f;
    /* the table (a zero entry when there is none: a buffer is never empty) */
    if (nl) {
        gj_host_array_own(&a->lights, lt->lights, nl * sizeof(gj_gpu_light));
        lt->lights = NULL;
    } else {
        void *none = calloc(1, 4 * sizeof(float));
        if (!none) return gj_scene_arrays_oom(scene, err, errlen);
        gj_host_array_own(&a->lights, none, 4 * sizeof(float));
    }
    free(lt->power);
    lt->power = NULL;
    return 0;
}
