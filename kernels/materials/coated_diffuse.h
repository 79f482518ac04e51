/* glTF's dielectric base (metallic 0): a dielectric coat (index ior, KHR_materials_ior;
 * reflectance scaled by spec_k = specularFactor x specularColor, KHR_materials_specular;
 * GGX roughness; optionally a thin film) over a depolarizing Lambertian base of albedo rho
 * (PHYSICS.md section 2, layered materials):
 *   specular lobe: J = sqrt(spec_k) (r_s s s^T + r_p p_r p_i^T) in the microfacet frame,
 *                  scalar D G2 / (4 cos_o) (f cos_i), GGX visible-normal sampled;
 *   diffuse lobe:  J_exit(wo) . depolarize . J_enter(wi), scalar rho / (pi (1 - spec_k E_avg)) cos_i,
 *                  with the coat's transmission diattenuators (smooth interface at the shading
 *                  normal, also for a rough coat)
 *                    J(w) = a_s s s^T + a_p p p^T,  a_{s,p} = sqrt(1 - spec_k R'_{s,p}(cos w)),
 *                  s = normalize(w x n), p = w x s. Smooth coat: R' = R, the interface's (for a
 *                  lossless coat 1 - R = T, the radiance-normalised |t'|^2). Rough coat: R' =
 *                  R E(mu)/R_unpol(mu), the s/p ratio of the smooth interface scaled to the rough
 *                  reflection's directional albedo E (coat_albedo.h), so that the unpolarized
 *                  transmission is 1 - spec_k E(mu), what the rough lobe does not reflect.
 *                  Light leaving the base is unpolarized; after J_exit it is partially polarized
 *                  along p (T_p > T_s): the degree is (T_p - T_s)/(T_p + T_s), zero at normal exit
 *                  (shape from polarization).
 * Energy (albedo scaling, Kulla & Conty 2017; for the smooth coat the same as summing the coat's
 * internal reflections in closed form at rho = 1): the diffuse lobe is
 *   f_d = (1 - spec_k E(mu_o)) (1 - spec_k E(mu_i)) rho / (pi (1 - spec_k E_avg)),
 * reciprocal, and its albedo is (1 - spec_k E(mu_o)) rho: the base's albedo times what the coat
 * lets in, so R(wo) + T(wo) rho = 1 at rho = 1, for every roughness and index (the light the
 * coat reflects back into the base is not lost). It keeps rho the albedo of the base seen
 * through the coat, as glTF's base colour means. spec_k = 0 is EXACTLY Lambert rho/pi: no coat,
 * J_exit = J_enter = identity (GJ_BSDF_BARE_BASE). A coat with a thin film keeps the
 * single-scattering layer (R' = R of the film stack, no 1/(1 - spec_k E_avg): the table has no
 * film; energy <= 1, the internal reflections lost).
 * Lobe choice: specular with q = Rc / (Rc + (1 - Rc) rho), Rc = spec_k R_unpol(n.wo) (smooth
 * coat), spec_k E(n.wo) (rough). */
#ifndef GJ_MATERIALS_COATED_DIFFUSE_H
#define GJ_MATERIALS_COATED_DIFFUSE_H

#include "materials/coat_albedo.h"
#include "materials/dielectric.h"

/* Coat reflection at cos c (air -> coat), unscaled amplitudes. */
GJ_INLINE gj_fresnel gj_coat_fresnel(const gj_bsdf *b, real c)
{
    return gj_bsdf_interface(b, cx_one(), cx_real(b->ior), fmin(fabs(c), R(1.0)));
}

/* Whether the coat's transmission is albedo-scaled (no film: coat_albedo.h tabulates the bare coat). */
GJ_INLINE int gj_coat_scaled(const gj_bsdf *b) { return !b->film; }

/* Transmission diattenuator of the coat transverse to w (w either sign); f: the coat's Fresnel
 * at mu = |w.n|. A rough coat's reflectances are scaled to its albedo E(mu). */
GJ_INLINE gj_jones_iface gj_coat_diattenuator(const gj_bsdf *b, gj_fresnel f, float3 w, float3 n, real mu)
{
    real rs = cx_abs2(f.rs), rp = cx_abs2(f.rp);
    if (b->alpha >= GJ_BSDF_SMOOTH_ALPHA && gj_coat_scaled(b)) {
        real r = R(0.5) * (rs + rp);
        real e = gj_coat_albedo(fmin(fabs(mu), R(1.0)), sqrt(b->alpha), gj_coat_albedo_s(b->ior));
        real k = r > R(1e-6) ? e / r : R(1.0);
        rs *= k;
        rp *= k;
    }
    real as = sqrt(fmax(R(0.0), R(1.0) - b->spec_k * rs));
    real ap = sqrt(fmax(R(0.0), R(1.0) - b->spec_k * rp));
    return gj_iface_make(w, w, n, cx_real(as), cx_real(ap));
}

/* 1 / (1 - spec_k E_avg): the diffuse lobe's normalization, so that its entry transmission
 * integrates to 1 over the cosine-weighted hemisphere (coat_albedo.h). */
GJ_INLINE real gj_coat_base_norm(const gj_bsdf *b)
{
    if (!gj_coat_scaled(b)) return R(1.0);
    real r = b->alpha >= GJ_BSDF_SMOOTH_ALPHA ? sqrt(b->alpha) : R(0.0);
    return R(1.0) / (R(1.0) - b->spec_k * gj_coat_albedo_avg(r, gj_coat_albedo_s(b->ior)));
}

/* The specular lobe's probability q = Rc / (Rc + (1 - Rc) rho), Rc the coat's reflectance at wo
 * (mu_o = cos): the smooth interface's, or the rough lobe's albedo E(mu_o). */
GJ_INLINE real gj_coat_spec_prob(const gj_bsdf *b, gj_fresnel fo, real mu_o)
{
    if (b->spec_k <= R(0.0)) return R(0.0);
    real rc = b->spec_k * (b->alpha >= GJ_BSDF_SMOOTH_ALPHA && gj_coat_scaled(b)
                               ? gj_coat_albedo(fmin(fabs(mu_o), R(1.0)), sqrt(b->alpha), gj_coat_albedo_s(b->ior))
                               : gj_fresnel_unpolarized(fo));
    real d = rc + (R(1.0) - rc) * b->rho;
    return d > R(0.0) ? rc / d : R(1.0);
}

/* The coat's reflection at wo (*fo, set unless bare) and the probability of the specular
 * lobe (0 for a bare base, spec_k = 0). */
GJ_INLINE real gj_coat_lobe_prob(const gj_bsdf *b, int bare, float3 wo_l, gj_fresnel *fo)
{
    if (bare) return R(0.0);
    *fo = gj_coat_fresnel(b, wo_l.z);
    return gj_coat_spec_prob(b, *fo, wo_l.z);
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
        float3 m_l = smooth ? (float3)(0.0f, 0.0f, 1.0f) : gj_aggx_sample_vn(wo_l, b->alpha_t, b->alpha, (float2)(u1, u2));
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
            r.weight = gj_aggx_g2(wo_l, wi_l, b->alpha_t, b->alpha) / (gj_aggx_g1(wo_l, b->alpha_t, b->alpha) * q);
            r.pdf = q * gj_aggx_reflect_pdf(wo_l, m_l, b->alpha_t, b->alpha);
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
        r.weight *= gj_coat_base_norm(b);
        r.J = gj_coat_diattenuator(b, fo, wo, nf, wo_l.z);
        r.J_enter = gj_coat_diattenuator(b, gj_coat_fresnel(b, wi_l.z), -wi, nf, wi_l.z);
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
    v->value_depol *= gj_coat_base_norm(b);
    gj_fresnel fi = gj_coat_fresnel(b, wiz);
    v->J_exit = gj_coat_diattenuator(b, fo, wo, nf, wo_l.z);
    v->J_enter = gj_coat_diattenuator(b, fi, -wi, nf, wiz);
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
    v->value_jones = gj_aggx_d(m_l, b->alpha_t, b->alpha) * gj_aggx_g2(wo_l, wi_l, b->alpha_t, b->alpha) / (4.0f * wo_l.z);
    v->pdf_jones = q * gj_aggx_reflect_pdf(wo_l, m_l, b->alpha_t, b->alpha);
    if (v->value_jones > 0.0f) v->flags |= GJ_BSDF_LOBE_JONES;
}

#endif
