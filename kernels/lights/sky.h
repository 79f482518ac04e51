/* The analytic polarized sky of `--sky` on the device (GJ_ENV_SKY; the model:
 * lights/sky_model.h, docs/sky.md). The sky's record is in env_tex (GJ_SKY_RECORD_FLOAT4S);
 * env_cdf holds a tabulated luminance CDF of the sky for gj_env_sample / gj_env_pdf (the map
 * sampler: a piecewise-constant pdf, the radiance itself analytic), and the sun is a disk of
 * angular radius GJ_SKY_SUN_RADIUS, a light of its own (GJ_LIGHT_SUN), sampled uniformly in
 * its cone.
 *
 * Directions: d points from the scene toward the sky (a ray that left the scene); the light
 * travels along -d. The sky's light is partially linearly polarized with its E-vector
 * perpendicular to the scattering plane (sun, observer, sky point): e = normalize(d x s).
 * Its normalized coherency (trace 1) is C = (1 - D) P(d)/2 + D e e^T, D = DoLP(gamma). */
#ifndef GJ_LIGHTS_SKY_H
#define GJ_LIGHTS_SKY_H

#include "compat.h"
#include "lights/sky_model.h"
#include "math/cmat3.h"
#include "spectral/illuminant.h"

GJ_INLINE float3 gj_sky_sun_dir(__global const float4 *rec) { return rec[0].xyz; }

/* Spectral radiance of the sky (the sun's disk excluded) toward d at lambda. */
GJ_INLINE float gj_sky_radiance(__global const float4 *rec, __global const float *d65, float3 d, float lambda)
{
    float4 r0 = rec[0], r1 = rec[1];
    if (!(d.y > 0.0f)) return 0.0f;
    float c = dot(d, r0.xyz);
    return r0.w * gj_d65_normalized(d65, lambda) * gj_sky_relative_radiance(r1.x, r1.y, d.y, c, lambda);
}

/* Spectral radiance of the sun's disk (uniform: no limb darkening) at lambda: E0 S T / Omega. */
GJ_INLINE float gj_sky_sun_radiance(__global const float4 *rec, __global const float *d65, float lambda)
{
    float4 r0 = rec[0], r1 = rec[1];
    return r0.w * gj_d65_normalized(d65, lambda) * gj_sky_sun_transmittance(r1.x, r1.y, lambda) / rec[2].x;
}

/* d inside the sun's disk (and above the horizon: the ground hides the rest). */
GJ_INLINE int gj_sky_in_sun(__global const float4 *rec, float3 d)
{
    return d.y > 0.0f && 1.0f - dot(d, rec[0].xyz) <= rec[1].z;
}

/* Solid-angle pdf of a direction inside the sun under uniform cone sampling. */
GJ_INLINE float gj_sky_sun_pdf(__global const float4 *rec) { return 1.0f / rec[2].x; }

/* The sky's normalized coherency matrix for the light arriving from d (travelling along -d). */
GJ_INLINE cmat3 gj_sky_coherency(__global const float4 *rec, float3 d, float lambda)
{
    float3 s = rec[0].xyz;
    float3 n = cross(d, s);
    float len = length(n);
    cmat3 C = cm3_scale(cm3_projector(d), 0.5f);
    if (!(len > 1e-6f)) return C;
    float D = gj_sky_dolp(gj_sky_dolp_max(rec[1].x, lambda), dot(d, s));
    float3 e = n / len;
    return cm3_add(cm3_scale(C, 1.0f - D), cm3_scale(cm3_outer_real(e, e), D));
}

#endif
