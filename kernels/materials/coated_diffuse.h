/* glTF's dielectric base (metallic 0): a dielectric coat (index ior, KHR_materials_ior;
 * reflectance scaled by spec_k = specularFactor x specularColor, KHR_materials_specular;
 * GGX roughness; optionally a thin film) over a depolarizing Lambertian base of albedo rho
 * (PHYSICS.md section 2, layered materials):
 *   specular lobe: J = sqrt(spec_k) (r_s s s^T + r_p p_r p_i^T) in the microfacet frame,
 *                  scalar D G2 / (4 cos_o) (f cos_i), GGX visible-normal sampled;
 *   diffuse lobe:  J_exit(wo) . depolarize . J_enter(wi), scalar rho/pi cos_i, with the
 *                  coat's transmission diattenuators (smooth interface at the shading
 *                  normal, also for a rough coat: an approximation)
 *                    J(w) = a_s s s^T + a_p p p^T,  a_{s,p} = sqrt(1 - spec_k R_{s,p}(cos w)),
 *                  s = normalize(w x n), p = w x s; for a lossless coat 1 - R = T, the
 *                  radiance-normalised |t'|^2. Light leaving the base is unpolarized; after
 *                  J_exit it is partially polarized along p (T_p > T_s): the degree is
 *                  (T_p - T_s)/(T_p + T_s), zero at normal exit (shape from polarization).
 * Energy: R(wo) + T(wo) rho <T(wi)>_cos <= 1. The internal reflections of the coat and
 * the 1/n^2 of the refracted solid angle are left out (as glTF's (1 - F) rho/pi does),
 * so that spec_k = 0 is EXACTLY Lambert rho/pi: no coat, J_exit = J_enter = identity
 * (GJ_BSDF_BARE_BASE).
 * Lobe choice: specular with q = Rc / (Rc + (1 - Rc) rho), Rc = spec_k R_unpol(n.wo). */
#ifndef GJ_MATERIALS_COATED_DIFFUSE_H
#define GJ_MATERIALS_COATED_DIFFUSE_H

#include "materials/dielectric.h"

/* Coat reflection at cos c (air -> coat), unscaled amplitudes. */
GJ_INLINE gj_fresnel gj_coat_fresnel(const gj_bsdf *b, real c)
{
    return gj_bsdf_interface(b, cx_one(), cx_real(b->ior), fmin(fabs(c), R(1.0)));
}

/* Transmission diattenuator of the coat transverse to w (w either sign). */
GJ_INLINE gj_jones_iface gj_coat_diattenuator(const gj_bsdf *b, gj_fresnel f, float3 w, float3 n)
{
    real as = sqrt(fmax(R(0.0), R(1.0) - b->spec_k * cx_abs2(f.rs)));
    real ap = sqrt(fmax(R(0.0), R(1.0) - b->spec_k * cx_abs2(f.rp)));
    return gj_iface_make(w, w, n, cx_real(as), cx_real(ap));
}

GJ_INLINE real gj_coat_spec_prob(const gj_bsdf *b, gj_fresnel fo)
{
    if (b->spec_k <= R(0.0)) return R(0.0);
    real rc = b->spec_k * gj_fresnel_unpolarized(fo);
    real d = rc + (R(1.0) - rc) * b->rho;
    return d > R(0.0) ? rc / d : R(1.0);
}

/* The coat's reflection at wo (*fo, set unless bare) and the probability of the specular
 * lobe (0 for a bare base, spec_k = 0). */
GJ_INLINE real gj_coat_lobe_prob(const gj_bsdf *b, int bare, float3 wo_l, gj_fresnel *fo)
{
    if (bare) return R(0.0);
    *fo = gj_coat_fresnel(b, wo_l.z);
    return gj_coat_spec_prob(b, *fo);
}

GJ_INLINE gj_bsdf_sampled gj_coated_diffuse_sample(const gj_bsdf *b, float3 t, float3 bb, float3 nf, float3 ngf,
                                                   float3 wo, float3 wo_l, real u_lobe, real u1, real u2)
{
    gj_bsdf_sampled r = gj_bsdf_sampled_absorbed();
    int bare = b->spec_k <= R(0.0);
    gj_fresnel fo;
    real q = gj_coat_lobe_prob(b, bare, wo_l, &fo);
    if (u_lobe < q) {
        int smooth = b->alpha < GJ_BSDF_SMOOTH_ALPHA;
        float3 m_l = smooth ? (float3)(0.0f, 0.0f, 1.0f) : gj_ggx_sample_vn(wo_l, b->alpha, (float2)(u1, u2));
        float3 m = gj_to_world(m_l, t, bb, nf);
        float3 wi = gj_mf_reflect(wo, m);
        float wom = dot(wo, m);
        if (!(dot(wi, nf) > 0.0f) || !(dot(wi, ngf) > 0.0f) || !(wom > 0.0f)) return r;
        gj_fresnel f = smooth ? fo : gj_coat_fresnel(b, wom);
        real k = sqrt(b->spec_k);
        r.wi = wi;
        r.J = gj_iface_make(-wi, wo, m, cx_scale(f.rs, k), cx_scale(f.rp, k));
        if (smooth) {
            r.flags = GJ_BSDF_DELTA;
            r.weight = R(1.0) / q;
            r.pdf = q;
        } else {
            float3 wi_l = (float3)(dot(wi, t), dot(wi, bb), dot(wi, nf));
            r.flags = 0;
            r.weight = gj_ggx_g2(wo_l, wi_l, b->alpha) / (gj_ggx_g1(wo_l, b->alpha) * q);
            r.pdf = q * gj_ggx_reflect_pdf(wo_l, m_l, b->alpha);
        }
        return r;
    }
    /* Diffuse lobe: the arithmetic of shade.cl's Lambert lobe (bit-identical when bare). */
    float q_diff = 1.0f - q;
    float3 wi_l = gj_square_to_cosine_hemisphere((float2)(u1, u2));
    float pd = gj_cosine_hemisphere_pdf(wi_l.z);
    float3 wi = gj_to_world(wi_l, t, bb, nf);
    if (!(pd > 0.0f) || !(q_diff > 0.0f) || !(dot(wi, ngf) > 0.0f)) return r;
    float f_d = b->rho * GJ_INV_PI;
    r.wi = wi;
    r.weight = f_d * wi_l.z / (q_diff * pd);
    r.pdf = q_diff * pd;
    r.flags = GJ_BSDF_DEPOLARIZING;
    if (bare) {
        r.flags |= GJ_BSDF_BARE_BASE;
    } else {
        r.J = gj_coat_diattenuator(b, fo, wo, nf);
        r.J_enter = gj_coat_diattenuator(b, gj_coat_fresnel(b, wi_l.z), -wi, nf);
    }
    return r;
}

GJ_INLINE void gj_coated_diffuse_eval(const gj_bsdf *b, float3 t, float3 bb, float3 nf, float3 wo,
                                      float3 wo_l, float3 wi, gj_bsdf_value *v)
{
    float wiz = dot(wi, nf);
    if (!(wiz > 0.0f)) return;
    int bare = b->spec_k <= R(0.0);
    gj_fresnel fo;
    real q = gj_coat_lobe_prob(b, bare, wo_l, &fo);
    /* Diffuse lobe. */
    v->value_depol = (b->rho * GJ_INV_PI) * wiz;
    v->pdf_depol = (1.0f - q) * gj_cosine_hemisphere_pdf(wiz);
    if (bare) {
        v->flags |= GJ_BSDF_LOBE_DEPOL | GJ_BSDF_BARE_BASE;
        v->t_enter = R(1.0);
        return;
    }
    gj_fresnel fi = gj_coat_fresnel(b, wiz);
    v->J_exit = gj_coat_diattenuator(b, fo, wo, nf);
    v->J_enter = gj_coat_diattenuator(b, fi, -wi, nf);
    v->t_enter = R(0.5) * (cx_abs2(v->J_enter.a_s) + cx_abs2(v->J_enter.a_p));
    if (v->value_depol > 0.0f) v->flags |= GJ_BSDF_LOBE_DEPOL;
    /* Specular lobe (rough coats only; a smooth coat's is delta). */
    if (b->alpha < GJ_BSDF_SMOOTH_ALPHA) return;
    float3 m = normalize(wo + wi);
    float wom = dot(wo, m);
    if (!(wom > 0.0f)) return;
    float3 m_l = (float3)(dot(m, t), dot(m, bb), dot(m, nf));
    float3 wi_l = (float3)(dot(wi, t), dot(wi, bb), wiz);
    gj_fresnel f = gj_coat_fresnel(b, wom);
    real k = sqrt(b->spec_k);
    v->J = gj_iface_make(-wi, wo, m, cx_scale(f.rs, k), cx_scale(f.rp, k));
    v->value_jones = gj_ggx_d(m_l, b->alpha) * gj_ggx_g2(wo_l, wi_l, b->alpha) / (4.0f * wo_l.z);
    v->pdf_jones = q * gj_ggx_reflect_pdf(wo_l, m_l, b->alpha);
    if (v->value_jones > 0.0f) v->flags |= GJ_BSDF_LOBE_JONES;
}

#endif
