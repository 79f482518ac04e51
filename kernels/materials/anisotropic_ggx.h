/* Anisotropic Trowbridge-Reitz (GGX) distribution with Smith masking, in a local frame
 * whose +x is the anisotropy direction (tangent t), +y the bitangent and +z the shading
 * normal; ax is the roughness along t, ay along the bitangent (KHR_materials_anisotropy:
 * ax = alpha_t = mix(alpha, 1, strength^2), ay = alpha_b = alpha).
 *
 *   D(m)      = 1 / (pi ax ay (x^2/ax^2 + y^2/ay^2 + z^2)^2)        (Heitz 2014, eq. 85)
 *   Lambda(w) = (sqrt(1 + (ax^2 wx^2 + ay^2 wy^2) / wz^2) - 1) / 2  (Heitz 2014, eq. 86)
 *   VNDF sampling: the isotropic sampler of ggx.h after stretching wo by (ax, ay, 1) and
 *   unstretching the sampled normal by (ax, ay, 1) (Heitz 2018, JCGT 7(4), listing 1).
 *
 * Every function falls back to the isotropic one of ggx.h when ax == ay, so isotropic
 * materials compute bit for bit what they did before anisotropy existed; a render program
 * built with -DGJ_NO_TANGENT_SPACE (scenes without anisotropy) has the isotropic ones only. */
#ifndef GJ_MATERIALS_ANISOTROPIC_GGX_H
#define GJ_MATERIALS_ANISOTROPIC_GGX_H

#include "materials/ggx.h"

#ifdef GJ_NO_TANGENT_SPACE
#define GJ_AGGX_ISOTROPIC(ax, ay) 1
#else
#define GJ_AGGX_ISOTROPIC(ax, ay) ((ax) == (ay))
#endif

GJ_INLINE float gj_aggx_d(float3 m, float ax, float ay)
{
    if (GJ_AGGX_ISOTROPIC(ax, ay)) return gj_ggx_d(m, ay);
    if (m.z <= 0.0f) return 0.0f;
    float x = m.x / ax, y = m.y / ay;
    float t = x * x + y * y + m.z * m.z;
    return 1.0f / (GJ_PI * ax * ay * t * t);
}

GJ_INLINE float gj_aggx_lambda(float3 w, float ax, float ay)
{
    if (GJ_AGGX_ISOTROPIC(ax, ay)) return gj_ggx_lambda(w, ay);
    float c2 = w.z * w.z;
    if (c2 <= 0.0f) return INFINITY;
    float t2 = (ax * ax * w.x * w.x + ay * ay * w.y * w.y) / c2;
    return 0.5f * (sqrt(1.0f + t2) - 1.0f);
}

GJ_INLINE float gj_aggx_g1(float3 w, float ax, float ay)
{
    if (GJ_AGGX_ISOTROPIC(ax, ay)) return gj_ggx_g1(w, ay);
    return 1.0f / (1.0f + gj_aggx_lambda(w, ax, ay));
}

/* Height-correlated masking-shadowing G2(wo, wi). */
GJ_INLINE float gj_aggx_g2(float3 wo, float3 wi, float ax, float ay)
{
    if (GJ_AGGX_ISOTROPIC(ax, ay)) return gj_ggx_g2(wo, wi, ay);
    return 1.0f / (1.0f + gj_aggx_lambda(wo, ax, ay) + gj_aggx_lambda(wi, ax, ay));
}

/* Samples a visible normal for wo (wo.z > 0): pdf(m) = G1(wo) max(0, wo.m) D(m) / wo.z. */
GJ_INLINE float3 gj_aggx_sample_vn(float3 wo, float ax, float ay, float2 u)
{
    if (GJ_AGGX_ISOTROPIC(ax, ay)) return gj_ggx_sample_vn(wo, ay, u);
    float3 vh = normalize((float3)(ax * wo.x, ay * wo.y, wo.z));
    float lensq = vh.x * vh.x + vh.y * vh.y;
    float3 t1 = lensq > 0.0f ? (float3)(-vh.y, vh.x, 0.0f) * rsqrt(lensq) : (float3)(1.0f, 0.0f, 0.0f);
    float3 t2 = cross(vh, t1);
    float r = sqrt(u.x);
    float phi = 2.0f * GJ_PI * u.y;
    float p1 = r * cos(phi), p2 = r * sin(phi);
    float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * sqrt(fmax(0.0f, 1.0f - p1 * p1)) + s * p2;
    float3 nh = p1 * t1 + p2 * t2 + sqrt(fmax(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    return normalize((float3)(ax * nh.x, ay * nh.y, fmax(1e-6f, nh.z)));
}

/* Density of wi = reflect(wo, m) under visible-normal sampling: G1(wo) D(m) / (4 wo.z). */
GJ_INLINE float gj_aggx_reflect_pdf(float3 wo, float3 m, float ax, float ay)
{
    if (GJ_AGGX_ISOTROPIC(ax, ay)) return gj_ggx_reflect_pdf(wo, m, ay);
    if (wo.z <= 0.0f) return 0.0f;
    return gj_aggx_g1(wo, ax, ay) * gj_aggx_d(m, ax, ay) / (4.0f * wo.z);
}

/* Visible-normal pdf of m for wo (wo.z > 0): G1(wo) max(0, wo.m) D(m) / wo.z. */
GJ_INLINE float gj_aggx_vn_pdf(float3 wo, float3 m, float ax, float ay)
{
    return gj_aggx_g1(wo, ax, ay) * fmax(0.0f, dot(wo, m)) * gj_aggx_d(m, ax, ay) / wo.z;
}

/* The local frame of an anisotropic lobe: t = the anisotropy direction d (world) projected
 * onto the plane of the normal n, b = n x t; gj_onb's frame where d is (nearly) along n. */
GJ_INLINE void gj_aggx_frame(float3 n, float3 d, float3 *t, float3 *b)
{
    float3 p = d - dot(d, n) * n;
    float l = length(p);
    if (!(l > 1e-6f)) {
        gj_onb(n, t, b);
        return;
    }
    *t = p / l;
    *b = cross(n, *t);
}

#endif
