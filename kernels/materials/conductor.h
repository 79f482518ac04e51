/* Smooth and rough (GGX) conductors: reflection J_r = r_s s s^T + r_p p_r p_i^T with the
 * complex index n + ik of the metal (fresnel.h, branch decaying into the metal), or of a
 * thin film over it (KHR_materials_iridescence), in the microfacet frame for rough
 * metals. The outside is index 1; the metal is two-sided. */
#ifndef GJ_MATERIALS_CONDUCTOR_H
#define GJ_MATERIALS_CONDUCTOR_H

#include "materials/dielectric.h"

/* Reflection of the (micro)surface m: light along -wi -> wo. */
GJ_INLINE gj_jones_iface gj_conductor_jones(const gj_bsdf *b, float3 wo, float3 wi, float3 m)
{
    gj_fresnel f = gj_bsdf_interface(b, cx_one(), b->n_metal, fmin(fabs(dot(wo, m)), R(1.0)));
    return gj_iface_make(-wi, wo, m, f.rs, f.rp);
}

GJ_INLINE gj_bsdf_sampled gj_conductor_sample(const gj_bsdf *b, float3 t, float3 bb, float3 nf, float3 wo,
                                              float3 wo_l, real u1, real u2)
{
    gj_bsdf_sampled r = gj_bsdf_sampled_absorbed();
    int smooth = b->alpha < GJ_BSDF_SMOOTH_ALPHA;
    float3 m_l = gj_bsdf_sample_normal(b, wo_l, u1, u2);
    float3 m = gj_to_world(m_l, t, bb, nf);
    float3 wi = gj_mf_reflect(wo, m);
    if (!(dot(wi, nf) > 0.0f) || !(dot(wo, m) > 0.0f)) return r;
    r.wi = wi;
    r.J = gj_conductor_jones(b, wo, wi, m);
    if (smooth) {
        r.flags = GJ_BSDF_DELTA;
        r.weight = R(1.0);
        r.pdf = R(1.0);
    } else {
        float3 wi_l = (float3)(dot(wi, t), dot(wi, bb), dot(wi, nf));
        r.flags = 0;
        r.weight = gj_aggx_g2(wo_l, wi_l, b->alpha_t, b->alpha) / gj_aggx_g1(wo_l, b->alpha_t, b->alpha);
        r.pdf = gj_aggx_reflect_pdf(wo_l, m_l, b->alpha_t, b->alpha);
    }
    return r;
}

GJ_INLINE void gj_conductor_eval(const gj_bsdf *b, float3 t, float3 bb, float3 nf, float3 wo, float3 wo_l,
                                 float3 wi, gj_bsdf_value *v)
{
    if (b->alpha < GJ_BSDF_SMOOTH_ALPHA) return;
    float wiz = dot(wi, nf);
    if (!(wiz > 0.0f)) return;
    float3 m = normalize(wo + wi);
    float3 m_l = (float3)(dot(m, t), dot(m, bb), dot(m, nf));
    float3 wi_l = (float3)(dot(wi, t), dot(wi, bb), wiz);
    v->J = gj_conductor_jones(b, wo, wi, m);
    v->value_jones = gj_aggx_d(m_l, b->alpha_t, b->alpha) * gj_aggx_g2(wo_l, wi_l, b->alpha_t, b->alpha) / (4.0f * wo_l.z);
    v->pdf_jones = gj_aggx_reflect_pdf(wo_l, m_l, b->alpha_t, b->alpha);
    if (v->value_jones > 0.0f) v->flags |= GJ_BSDF_LOBE_JONES;
}

#endif
