/* The environment: a uniform radiance or an equirectangular map (Mitsuba-style d65
 * spectra per texel, uplifted on the host), importance sampled by texel
 * luminance times sin(theta) through a marginal/conditional CDF (PBR 4th ed.
 * s. A.5.4 piecewise-constant 2D distributions).
 *
 * Direction <-> map: phi = atan2(d.x, -d.z), theta = acos(d.y);
 * u = phi / (2 pi) + 1/2 (the map's centre column looks down -z), v = theta / pi
 * (row 0 at the top = +y).
 * env_cdf layout: [0 .. H] marginal CDF over rows, then H rows of W+1 conditional
 * CDF values. */
#ifndef GJ_LIGHTS_ENVIRONMENT_H
#define GJ_LIGHTS_ENVIRONMENT_H

#include "compat.h"
#include "render/frame.h"
#include "sampling/warp.h"
#include "spectral/uplift.h"
#include "lights/sky.h"

GJ_INLINE float2 gj_env_dir_to_uv(float3 d)
{
    float phi = atan2(d.x, -d.z);
    float theta = acos(clamp(d.y, -1.0f, 1.0f));
    return (float2)(phi * (0.5f * GJ_INV_PI) + 0.5f, theta * GJ_INV_PI);
}

GJ_INLINE float3 gj_env_uv_to_dir(float2 uv)
{
    float phi = 2.0f * GJ_PI * (uv.x - 0.5f), theta = GJ_PI * uv.y;
    float st = sin(theta);
    return (float3)(st * sin(phi), cos(theta), -st * cos(phi));
}

/* Spectral radiance of coefficients (c0, c1, c2, scale) at lambda. */
GJ_INLINE float gj_emission_coef(float4 c, __global const float *d65, float lambda)
{
    if (!(c.w > 0.0f)) return 0.0f;
    return c.w * gj_sigmoid_eval(c.x, c.y, c.z, lambda) * gj_d65_normalized(d65, lambda);
}

GJ_INLINE int gj_env_texel_index(__global const gj_frame *fr, float2 uv, int *row, int *col)
{
    int W = fr->env_width, H = fr->env_height;
    int c = clamp((int)(uv.x * (float)W), 0, W - 1);
    int r = clamp((int)(uv.y * (float)H), 0, H - 1);
    *row = r; *col = c;
    return r * W + c;
}

GJ_INLINE float gj_env_radiance(__global const gj_frame *fr, __global const float4 *env_tex,
                             __global const float *d65, float3 d, float lambda)
{
    if (fr->env_type == GJ_ENV_UNIFORM)
        return gj_emission_coef(vload4(0, fr->env_coef), d65, lambda);
    if (fr->env_type == GJ_ENV_MAP) {
        int r, c;
        int t = gj_env_texel_index(fr, gj_env_dir_to_uv(d), &r, &c);
        return gj_emission_coef(env_tex[t], d65, lambda);
    }
    if (fr->env_type == GJ_ENV_SKY) return gj_sky_radiance(env_tex, d65, d, lambda);   /* env_tex: the sky's record */
    return 0.0f;
}

/* Solid-angle pdf of direction d under gj_env_sample. */
GJ_INLINE float gj_env_pdf(__global const gj_frame *fr, __global const float *env_cdf, float3 d)
{
    if (fr->env_type == GJ_ENV_UNIFORM) return 0.25f * GJ_INV_PI;
    int W = fr->env_width, H = fr->env_height;
    float2 uv = gj_env_dir_to_uv(d);
    int r, c;
    gj_env_texel_index(fr, uv, &r, &c);
    __global const float *cond = env_cdf + (H + 1) + r * (W + 1);
    float p = (env_cdf[r + 1] - env_cdf[r]) * (cond[c + 1] - cond[c]);
    float st = sin(GJ_PI * uv.y);
    if (!(st > 0.0f)) return 0.0f;
    return p * (float)(W * H) / (2.0f * GJ_PI * GJ_PI * st);
}

/* Largest i in [0, n-1] with cdf[i] <= u (cdf has n+1 entries, cdf[0] = 0). */
GJ_INLINE int gj_cdf_search(__global const float *cdf, int n, float u)
{
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) >> 1;
        if (cdf[mid] <= u) lo = mid; else hi = mid - 1;
    }
    return lo;
}

GJ_INLINE float3 gj_env_sample(__global const gj_frame *fr, __global const float *env_cdf, float2 u, float *pdf)
{
    if (fr->env_type == GJ_ENV_UNIFORM) {
        *pdf = 0.25f * GJ_INV_PI;
        return gj_square_to_sphere(u);
    }
    int W = fr->env_width, H = fr->env_height;
    int r = gj_cdf_search(env_cdf, H, u.y);
    float pr = env_cdf[r + 1] - env_cdf[r];
    float fy = pr > 0.0f ? (u.y - env_cdf[r]) / pr : 0.5f;
    __global const float *cond = env_cdf + (H + 1) + r * (W + 1);
    int c = gj_cdf_search(cond, W, u.x);
    float pc = cond[c + 1] - cond[c];
    float fx = pc > 0.0f ? (u.x - cond[c]) / pc : 0.5f;
    float2 uv = (float2)(((float)c + clamp(fx, 0.0f, 1.0f)) / (float)W, ((float)r + clamp(fy, 0.0f, 1.0f)) / (float)H);
    float st = sin(GJ_PI * uv.y);
    *pdf = st > 0.0f ? pr * pc * (float)(W * H) / (2.0f * GJ_PI * GJ_PI * st) : 0.0f;
    return gj_env_uv_to_dir(uv);
}

#endif
