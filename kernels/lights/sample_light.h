/* Next-event estimation: choose one entry of the light table by its pmf (CDF
 * search), sample a point or direction on it and return the incident radiance,
 * the direction, the distance for the shadow ray and the solid-angle pdf
 * (including the pmf; +inf for delta lights, which MIS never weights down). */
#ifndef GJ_LIGHTS_SAMPLE_LIGHT_H
#define GJ_LIGHTS_SAMPLE_LIGHT_H

#include "compat.h"
#include "lights/light_gpu.h"
#include "lights/environment.h"
#include "render/kernel_features.h"

typedef struct gj_light_sample {
    float3 wi;      /* unit, from the shading point toward the light */
    float dist;     /* shadow ray length (INFINITY for directional/environment) */
    float Li;       /* radiance (area, environment) or irradiance-like term (punctual) */
    float pdf;      /* solid-angle pdf times pmf; INFINITY for delta lights */
    float pmf;
    int prim;       /* the emissive triangle (leaf order) of a GJ_LIGHT_TRI sample, else -1 */
    float2 bary;    /* GJ_LIGHT_TRI: barycentrics (u, v) of the point (weights of v1, v2), for
                       an emissive texture (shade.cl evaluates Li there; Li here is the factor's) */
} gj_light_sample;

/* KHR_lights_punctual spot attenuation: smooth between outer and inner cone. */
GJ_INLINE float gj_spot_falloff(float cos_angle, float cos_outer, float cos_inner)
{
    if (cos_angle <= cos_outer) return 0.0f;
    if (cos_angle >= cos_inner) return 1.0f;
    float t = (cos_angle - cos_outer) / fmax(cos_inner - cos_outer, 1e-4f);
    return t * t;
}

/* Solid-angle pdf (times pmf) of hitting emissive triangle light `l` from p at hit point q. */
GJ_INLINE float gj_tri_light_pdf(__global const gj_gpu_light *l, float3 p, float3 q, float cos_l)
{
    float3 d = q - p;
    float d2 = dot(d, d);
    return cos_l > 0.0f ? l->pmf * d2 / (cos_l * l->area) : 0.0f;
}

GJ_FORCE_INLINE int gj_sample_light(__global const gj_frame *fr, __global const gj_gpu_light *lights,
                           __global const float *light_cdf, __global const float4 *env_tex,
                           __global const float *env_cdf, __global const float *d65,
                           float3 p, float lambda, float u_pick, float2 u, gj_light_sample *ls)
{
    int n = fr->num_lights;
    if (n <= 0) return 0;
    int k = gj_cdf_search(light_cdf, n, u_pick);
    __global const gj_gpu_light *l = &lights[k];
    float pmf = l->pmf;
    ls->pmf = pmf;
    ls->prim = l->type == GJ_LIGHT_TRI ? l->prim : -1;
    if (!(pmf > 0.0f)) return 0;
    float4 emit = vload4(0, l->emit);
    if (!GJ_HAS_FEATURE(GJ_FEATURE_LIGHTS) || l->type == GJ_LIGHT_TRI) {   /* (only triangles without the group) */
        float2 b = gj_square_to_triangle(u);
        float3 v0 = vload3(0, l->p0), e1 = vload3(0, l->p1), e2 = vload3(0, l->p2);
        float3 q = v0 + b.x * e1 + b.y * e2;
        ls->bary = b;
        float3 nl = vload3(0, l->n);
        float3 d = q - p;
        float d2 = dot(d, d);
        float dist = sqrt(d2);
        if (!(dist > 0.0f)) return 0;
        ls->wi = d / dist;
        float cos_l = -dot(nl, ls->wi);   /* one-sided: front face only */
        if (cos_l <= 0.0f) return 0;
        ls->dist = dist;
        ls->pdf = pmf * d2 / (cos_l * l->area);
        ls->Li = gj_emission_coef(emit, d65, lambda);
        return ls->Li > 0.0f;
    }
    if (l->type == GJ_LIGHT_POINT || l->type == GJ_LIGHT_SPOT) {
        float3 d = vload3(0, l->p0) - p;
        float d2 = dot(d, d);
        float dist = sqrt(d2);
        if (!(dist > 0.0f)) return 0;
        ls->wi = d / dist;
        ls->dist = dist;
        ls->pdf = INFINITY;
        float I = gj_emission_coef(emit, d65, lambda);
        if (l->type == GJ_LIGHT_SPOT)
            I *= gj_spot_falloff(dot(-ls->wi, vload3(0, l->p1)), l->p2[0], l->p2[1]);
        ls->Li = I / (d2 * pmf);  /* intensity / r^2, divided by the pick probability */
        return ls->Li > 0.0f;
    }
    if (l->type == GJ_LIGHT_DIR) {
        ls->wi = -vload3(0, l->p1);
        ls->dist = INFINITY;
        ls->pdf = INFINITY;
        ls->Li = gj_emission_coef(emit, d65, lambda) / pmf;
        return ls->Li > 0.0f;
    }
    if (l->type == GJ_LIGHT_SUN) {
        /* uniform in the sun's cone (lights/sky.h); t = 1 - cos theta, kept apart from 1 */
        __global const float4 *rec = env_tex;
        float t = u.x * rec[1].z, r = sqrt(fmax(0.0f, t * (2.0f - t))), phi = 2.0f * GJ_PI * u.y;
        float3 s = gj_sky_sun_dir(rec), tx, ty;
        gj_onb(s, &tx, &ty);
        ls->wi = normalize(gj_to_world((float3)(r * cos(phi), r * sin(phi), 1.0f - t), tx, ty, s));
        if (!(ls->wi.y > 0.0f)) return 0;   /* below the horizon: the ground hides it */
        ls->dist = INFINITY;
        ls->pdf = pmf * gj_sky_sun_pdf(rec);
        ls->Li = gj_sky_sun_radiance(rec, d65, lambda);
        return ls->Li > 0.0f;
    }
    /* environment */
    float pdf;
    ls->wi = gj_env_sample(fr, env_cdf, u, &pdf);
    if (!(pdf > 0.0f)) return 0;
    if (fr->env_type == GJ_ENV_SKY) ls->prim = GJ_LIGHT_PRIM_SKY;
    ls->dist = INFINITY;
    ls->pdf = pdf * pmf;
    ls->Li = gj_env_radiance(fr, env_tex, d65, ls->wi, lambda);
    return ls->Li > 0.0f;
}

#endif
