/* GGX microfacet terms for the polarization BSDFs: the distribution, Smith masking and
 * visible-normal sampling (Heitz 2018, JCGT 7(4)) come from ggx.h; here the Jacobians of
 * reflection and refraction about a microfacet normal m (Walter et al. 2007, "Microfacet
 * Models for Refraction through Rough Surfaces", eqs. 14 and 17) and the two directional
 * maps. All of it is scalar: the Fresnel part is a Jones matrix in m's frame (bsdf.h).
 * Local frame: +z = the normal on wo's side. */
#ifndef GJ_MATERIALS_MICROFACET_H
#define GJ_MATERIALS_MICROFACET_H

#include "materials/ggx.h"
#include "materials/anisotropic_ggx.h"

/* Mirror wo about m. */
GJ_INLINE float3 gj_mf_reflect(float3 wo, float3 m)
{
    return 2.0f * dot(wo, m) * m - wo;
}

/* The direction wi whose light, travelling along -wi from the medium n_x, refracts at
 * facet m (on wo's side, wo.m > 0) into wo in the medium n_o (reversibility: wo refracted
 * into n_x). Returns 0 on total internal reflection. */
GJ_INLINE int gj_mf_refract(float3 wo, float3 m, float n_o, float n_x, float3 *wi)
{
    float eta = n_o / n_x;
    float c = dot(wo, m);
    float sin2t = eta * eta * fmax(0.0f, 1.0f - c * c);
    if (sin2t >= 1.0f) return 0;
    float ct = sqrt(1.0f - sin2t);
    *wi = -eta * wo + (eta * c - ct) * m;
    return 1;
}

/* d(wi)/d(m) of reflection: 1 / (4 |wo.m|). */
GJ_INLINE float gj_mf_reflect_jacobian(float wom)
{
    return 1.0f / (4.0f * fabs(wom));
}

/* d(wi)/d(m) of refraction: n_x^2 |wi.m| / (n_o wo.m + n_x wi.m)^2 (Walter eq. 17). */
GJ_INLINE float gj_mf_refract_jacobian(float wom, float wim, float n_o, float n_x)
{
    float d = n_o * wom + n_x * wim;
    return n_x * n_x * fabs(wim) / (d * d);
}

/* Visible-normal pdf of m for wo (wo.z > 0): G1(wo) max(0, wo.m) D(m) / wo.z. */
GJ_INLINE float gj_mf_vn_pdf(float3 wo, float3 m, float alpha)
{
    return gj_ggx_g1(wo, alpha) * fmax(0.0f, dot(wo, m)) * gj_ggx_d(m, alpha) / wo.z;
}

#endif
