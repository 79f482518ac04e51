/* glTF 2.0 metallic-roughness BRDF (glTF spec, appendix B, with
 * KHR_materials_specular): a depolarizing Lambertian base under a GGX specular
 * layer, mixed with a GGX metal by `metallic`:
 *   f = (1-m) [ (1 - F_d) rho/pi + F_d spec ] + m F_m spec,
 *   F_d = f0 + (f90 - f0)(1 - v.h)^5   (dielectric, f0/f90 from the material),
 *   F_m = rho + (1 - rho)(1 - v.h)^5   (Schlick metal),
 *   spec = D G2 / (4 |n.wo| |n.wi|).
 * specularFactor 0 gives f0 = f90 = 0 and exactly f = rho/pi (the benchmark relies on it).
 *
 * Two lobes are sampled one at a time (lobe chosen with probability q): the
 * diffuse lobe is a depolarizing event, the specular lobe a Jones event whose
 * Fresnel factor is, in this version, scalar (the same r for s and p): see
 * gj_specular_jones in stages/shade.cl, the place where a Fresnel Jones matrix goes.
 * Vectors are in the local shading frame (+z = shading normal, front side). */
#ifndef GJ_MATERIALS_GLTF_PBR_H
#define GJ_MATERIALS_GLTF_PBR_H

#include "materials/ggx.h"
#include "materials/material_gpu.h"

typedef struct gj_pbr {
    float rho;       /* base colour reflectance at the path's wavelength */
    float metallic;
    float alpha;
    float f0, f90;
} gj_pbr;

static inline float gj_schlick_weight(float c)
{
    float m = clamp(1.0f - c, 0.0f, 1.0f);
    float m2 = m * m;
    return m2 * m2 * m;
}

static inline float gj_pbr_fresnel_dielectric(const gj_pbr *p, float vh)
{
    return p->f0 + (p->f90 - p->f0) * gj_schlick_weight(vh);
}

static inline float gj_pbr_fresnel_metal(const gj_pbr *p, float vh)
{
    return p->rho + (1.0f - p->rho) * gj_schlick_weight(vh);
}

/* Probability of choosing the specular lobe for outgoing wo (an estimate of the
 * lobes' albedos, from the Fresnel terms at n.wo). */
static inline float gj_pbr_spec_prob(const gj_pbr *p, float cos_o)
{
    float fd = gj_pbr_fresnel_dielectric(p, cos_o);
    float es = (1.0f - p->metallic) * fd + p->metallic * gj_pbr_fresnel_metal(p, cos_o);
    float ed = (1.0f - p->metallic) * (1.0f - fd) * p->rho;
    float s = es + ed;
    return s > 0.0f ? es / s : 0.0f;
}

/* Both lobes' values for the pair (wo, wi), wo.z > 0 and wi.z > 0. */
static inline void gj_pbr_eval(const gj_pbr *p, float3 wo, float3 wi, float *f_diff, float *f_spec)
{
    if (p->f90 == 0.0f && p->f0 == 0.0f && p->metallic == 0.0f) {   /* pure Lambert */
        *f_diff = p->rho * GJ_INV_PI;
        *f_spec = 0.0f;
        return;
    }
    float3 h = wo + wi;
    float hl = length(h);
    h = hl > 0.0f ? h / hl : (float3)(0.0f, 0.0f, 1.0f);
    float vh = fmax(0.0f, dot(wo, h));
    float fd = gj_pbr_fresnel_dielectric(p, vh);
    *f_diff = (1.0f - p->metallic) * (1.0f - fd) * p->rho * GJ_INV_PI;
    float fspec = (1.0f - p->metallic) * fd + p->metallic * gj_pbr_fresnel_metal(p, vh);
    if (fspec > 0.0f) {
        float d = gj_ggx_d(h, p->alpha);
        float g = gj_ggx_g2(wo, wi, p->alpha);
        *f_spec = fspec * d * g / (4.0f * wo.z * wi.z);
    } else {
        *f_spec = 0.0f;
    }
}

/* Lobe pdfs of wi (solid angle), each without the lobe probability. */
static inline void gj_pbr_pdf(const gj_pbr *p, float3 wo, float3 wi, float *pdf_diff, float *pdf_spec)
{
    *pdf_diff = gj_cosine_hemisphere_pdf(wi.z);
    float3 h = normalize(wo + wi);
    *pdf_spec = gj_ggx_reflect_pdf(wo, h, p->alpha);
}

/* Fresnel of the specular layer for the microfacet m at v.m (scalar, s = p). */
static inline float gj_pbr_spec_fresnel(const gj_pbr *p, float vm)
{
    return (1.0f - p->metallic) * gj_pbr_fresnel_dielectric(p, vm) + p->metallic * gj_pbr_fresnel_metal(p, vm);
}

#endif
