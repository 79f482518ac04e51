/* Trowbridge-Reitz (GGX) microfacet distribution with the Smith masking function,
 * in a local frame whose +z is the shading normal. Visible-normal sampling after
 * Heitz, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4), 2018. */
#ifndef GJ_MATERIALS_GGX_H
#define GJ_MATERIALS_GGX_H

#include "compat.h"
#include "sampling/warp.h"

/* D(m) for an isotropic alpha. */
GJ_INLINE float gj_ggx_d(float3 m, float alpha)
{
    if (m.z <= 0.0f) return 0.0f;
    float a2 = alpha * alpha;
    float t = m.x * m.x + m.y * m.y + m.z * m.z * a2; /* = cos^2 (a2 + tan^2) */
    return a2 / (GJ_PI * t * t);
}

/* Smith Lambda(w) (Heitz 2014, eq. 72 for GGX). */
GJ_INLINE float gj_ggx_lambda(float3 w, float alpha)
{
    float c2 = w.z * w.z;
    float s2 = fmax(0.0f, 1.0f - c2);
    if (c2 <= 0.0f) return INFINITY;
    float t2 = alpha * alpha * s2 / c2;
    return 0.5f * (sqrt(1.0f + t2) - 1.0f);
}

GJ_INLINE float gj_ggx_g1(float3 w, float alpha) { return 1.0f / (1.0f + gj_ggx_lambda(w, alpha)); }

/* Height-correlated masking-shadowing G2(wo, wi). */
GJ_INLINE float gj_ggx_g2(float3 wo, float3 wi, float alpha)
{
    return 1.0f / (1.0f + gj_ggx_lambda(wo, alpha) + gj_ggx_lambda(wi, alpha));
}

/* Samples a visible normal for wo (wo.z > 0). pdf(m) = G1(wo) max(0, wo.m) D(m) / wo.z. */
GJ_INLINE float3 gj_ggx_sample_vn(float3 wo, float alpha, float2 u)
{
    float3 vh = normalize((float3)(alpha * wo.x, alpha * wo.y, wo.z));
    float lensq = vh.x * vh.x + vh.y * vh.y;
    float3 t1 = lensq > 0.0f ? (float3)(-vh.y, vh.x, 0.0f) * rsqrt(lensq) : (float3)(1.0f, 0.0f, 0.0f);
    float3 t2 = cross(vh, t1);
    float r = sqrt(u.x);
    float phi = 2.0f * GJ_PI * u.y;
    float p1 = r * cos(phi), p2 = r * sin(phi);
    float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * sqrt(fmax(0.0f, 1.0f - p1 * p1)) + s * p2;
    float3 nh = p1 * t1 + p2 * t2 + sqrt(fmax(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    return normalize((float3)(alpha * nh.x, alpha * nh.y, fmax(1e-6f, nh.z)));
}

/* Density of the reflected direction wi = reflect(wo, m) under visible-normal
 * sampling: G1(wo) D(m) / (4 wo.z) (the Jacobian 1/(4 wo.m) cancels wo.m). */
GJ_INLINE float gj_ggx_reflect_pdf(float3 wo, float3 m, float alpha)
{
    if (wo.z <= 0.0f) return 0.0f;
    return gj_ggx_g1(wo, alpha) * gj_ggx_d(m, alpha) / (4.0f * wo.z);
}

#endif
