/* KHR_materials_clearcoat: a second dielectric interface (index 1.5, as the extension fixes it;
 * GGX of alpha cc_alpha = clearcoatRoughness^2; weight cc = clearcoatFactor) over the whole base
 * material (PHYSICS.md s. 2, layered materials).
 *   coat lobe:  J = sqrt(cc) (r_s s s^T + r_p p_r p_i^T) in the microfacet frame, scalar
 *               D G2 / (4 cos_o) (f cos_i), GGX visible-normal sampled (smooth: delta);
 *   under it:   the coat's transmission diattenuator, transverse to each outside direction w,
 *               D(w) = sqrt(T_s) s s^T + sqrt(T_p) p p^T,  T_{s,p} = 1 - cc R'_{s,p}(mu_w),
 *               R' the smooth interface's s/p reflectances scaled to the rough lobe's directional
 *               albedo E_cc(mu) (coat_albedo.h at s = 0.2), so that the unpolarized transmittance
 *               is 1 - cc E_cc(mu): KHR_materials_clearcoat's (1 - clearcoat F) with F the
 *               lobe's albedo (Kulla & Conty 2017 albedo scaling, energy-consistent).
 * The layering itself (which base lobe gets which scaling) is clearcoat_layer.h. */
#ifndef GJ_MATERIALS_CLEARCOAT_H
#define GJ_MATERIALS_CLEARCOAT_H

#include "materials/coat_albedo.h"
#include "materials/dielectric.h"

#define GJ_CLEARCOAT_IOR 1.5f
#define GJ_CLEARCOAT_S 0.2f    /* (n - 1)/(n + 1) of GJ_CLEARCOAT_IOR: coat_albedo.h's s */

/* The clearcoat's amplitudes at cos c (air -> coat; never a thin film). */
GJ_INLINE gj_fresnel gj_clearcoat_fresnel(real c)
{
    return gj_fresnel_interface(cx_one(), cx_real(GJ_CLEARCOAT_IOR), fmin(fabs(c), R(1.0)));
}

/* E_cc(mu): the coat lobe's directional albedo at clearcoat 1 (smooth: the Fresnel reflectance). */
GJ_INLINE real gj_clearcoat_albedo(const gj_bsdf *b, real mu)
{
    mu = fmin(fabs(mu), R(1.0));
    if (b->cc_alpha < GJ_BSDF_SMOOTH_ALPHA) return gj_fresnel_unpolarized(gj_clearcoat_fresnel(mu));
    return gj_coat_albedo(mu, sqrt(b->cc_alpha), GJ_CLEARCOAT_S);
}

/* Its cosine-weighted hemispherical average (the table's smooth row is the exact Fresnel average). */
GJ_INLINE real gj_clearcoat_albedo_avg(const gj_bsdf *b)
{
    return gj_coat_albedo_avg(b->cc_alpha >= GJ_BSDF_SMOOTH_ALPHA ? sqrt(b->cc_alpha) : R(0.0), GJ_CLEARCOAT_S);
}

/* (T_s, T_p) = 1 - cc R'_{s,p}(mu) of the coat's transmission (see the header). */
GJ_INLINE float2 gj_clearcoat_t(const gj_bsdf *b, real mu)
{
    mu = fmin(fabs(mu), R(1.0));
    gj_fresnel f = gj_clearcoat_fresnel(mu);
    real rs = cx_abs2(f.rs), rp = cx_abs2(f.rp);
    if (b->cc_alpha >= GJ_BSDF_SMOOTH_ALPHA) {
        real r = R(0.5) * (rs + rp);
        real k = r > R(1e-6) ? gj_coat_albedo(mu, sqrt(b->cc_alpha), GJ_CLEARCOAT_S) / r : R(1.0);
        rs *= k;
        rp *= k;
    }
    return (float2)(fmax(R(0.0), R(1.0) - b->cc * rs), fmax(R(0.0), R(1.0) - b->cc * rp));
}

/* D(w) of the header for w (either sign) about n. */
GJ_INLINE gj_jones_iface gj_clearcoat_diattenuator(const gj_bsdf *b, float3 w, float3 n)
{
    float2 t = gj_clearcoat_t(b, dot(w, n));
    return gj_iface_make(w, w, n, cx_real(sqrt(t.x)), cx_real(sqrt(t.y)));
}

/* The coat lobe alone, chosen with probability p (clearcoat_layer.h): sampled. */
GJ_INLINE gj_bsdf_sampled gj_clearcoat_sample(const gj_bsdf *b, float3 t, float3 bb, float3 nf, float3 ngf,
                                              float3 wo, float3 wo_l, real p, real u1, real u2)
{
    gj_bsdf_sampled r = gj_bsdf_sampled_absorbed();
    int smooth = b->cc_alpha < GJ_BSDF_SMOOTH_ALPHA;
    float3 m_l = smooth ? (float3)(0.0f, 0.0f, 1.0f) : gj_ggx_sample_vn(wo_l, b->cc_alpha, (float2)(u1, u2));
    float3 m = gj_to_world(m_l, t, bb, nf);
    float3 wi = gj_mf_reflect(wo, m);
    float wom = dot(wo, m);
    if (!(dot(wi, nf) > 0.0f) || !(dot(wi, ngf) > 0.0f) || !(wom > 0.0f) || !(p > R(0.0))) return r;
    gj_fresnel f = gj_clearcoat_fresnel(wom);
    real k = sqrt(b->cc);
    r.wi = wi;
    r.J = gj_iface_make(-wi, wo, m, cx_scale(f.rs, k), cx_scale(f.rp, k));
    if (smooth) {
        r.flags = GJ_BSDF_DELTA;
        r.weight = R(1.0) / p;
        r.pdf = R(1.0);
    } else {
        float3 wi_l = (float3)(dot(wi, t), dot(wi, bb), dot(wi, nf));
        r.flags = 0;
        r.weight = gj_ggx_g2(wo_l, wi_l, b->cc_alpha) / (gj_ggx_g1(wo_l, b->cc_alpha) * p);
        r.pdf = gj_ggx_reflect_pdf(wo_l, m_l, b->cc_alpha);
    }
    return r;
}

/* The coat lobe alone (probability p): evaluated (rough coats; a smooth coat's lobe is delta). */
GJ_INLINE void gj_clearcoat_eval(const gj_bsdf *b, float3 t, float3 bb, float3 nf, float3 wo, float3 wo_l,
                                 float3 wi, real p, gj_bsdf_value *v)
{
    if (b->cc_alpha < GJ_BSDF_SMOOTH_ALPHA || !(p > R(0.0))) return;
    float wiz = dot(wi, nf);
    if (!(wiz > 0.0f)) return;
    float3 m = normalize(wo + wi);
    float wom = dot(wo, m);
    if (!(wom > 0.0f)) return;
    float3 m_l = (float3)(dot(m, t), dot(m, bb), dot(m, nf));
    float3 wi_l = (float3)(dot(wi, t), dot(wi, bb), wiz);
    gj_fresnel f = gj_clearcoat_fresnel(wom);
    real k = sqrt(b->cc);
    v->J = gj_iface_make(-wi, wo, m, cx_scale(f.rs, k), cx_scale(f.rp, k));
    v->value_jones = gj_ggx_d(m_l, b->cc_alpha) * gj_ggx_g2(wo_l, wi_l, b->cc_alpha) / (4.0f * wo_l.z * p);
    v->pdf_jones = gj_ggx_reflect_pdf(wo_l, m_l, b->cc_alpha);
    if (v->value_jones > 0.0f) v->flags |= GJ_BSDF_LOBE_JONES;
}

#endif
