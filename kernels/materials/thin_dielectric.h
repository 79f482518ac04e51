/* Thin-walled transmission (glTF KHR_materials_transmission without KHR_materials_volume, or
 * thicknessFactor 0): the surface is a thin sheet of index ior with air on both sides, two
 * interfaces close together. The light crosses it without bending, and its internal reflections
 * sum incoherently per polarization (the sheet is thick against the coherence length; a
 * coherent film is KHR_materials_iridescence's, dielectric.h), for each of s and p
 * (pbrt-v4's ThinDielectricBxDF, per polarization):
 *
 *     R' = R + T^2 R / (1 - R^2) = 2 R / (1 + R),   T' = 1 - R' = (1 - R) / (1 + R),
 *
 * with R the single interface's |r|^2 at the facet. Jones matrices (interface form, bsdf.h):
 * reflection a = sign-carrying r |r|^-1 sqrt(R'), transmission a = sqrt(T') (real: the phases of
 * the incoherent sum are lost) in the frame of the plane of wo and wi, the transmitted light tinted by the base colour (the glTF
 * transmission tint; rho at lambda, a scalar). Reflect or transmit is chosen with the
 * unpolarized R'; the weight is 1/P as for the dielectric (unbiased for every polarization).
 *
 * Rough sheets: a GGX visible normal m is sampled, the reflection is wo mirrored about m, the
 * transmission that reflection mirrored through the sheet's plane (the straight-through lobe
 * with the reflection's blur, as thin-walled BSDFs of Blender and the Enterprise PBR model
 * have it); the mirror keeps solid angle, so both lobes share the reflection's pdf and G2/G1
 * weight. Lossless when smooth (R' + T' = 1); single-scattering loss when rough.
 *
 * KHR_materials_specular (GJ_BSDF_REC_SPEC_GLASS; bsdf_impl.h gj_bsdf_specular): R' -> spec_k R' per s / p,
 * spec_k = specularFactor (x specularTexture A), T' = 1 - spec_k R' (the energy the reflection loses goes
 * through); specularColor tints F0 only: the sheet takes the index whose normal reflectance is
 * ((n-1)/(n+1))^2 x color (the Fresnel still rising to 1 at grazing), as the coated base does. The
 * sheet bends no ray, so that index changes nothing but its reflectance. */
#ifndef GJ_MATERIALS_THIN_DIELECTRIC_H
#define GJ_MATERIALS_THIN_DIELECTRIC_H

#include "materials/dielectric.h"

/* The slab's amplitudes at cos_i (facet), reflection (rs, rp) and transmission (ts, tp). */
GJ_INLINE void gj_thin_slab(const gj_bsdf *b, real cos_i, cplx *rs, cplx *rp, cplx *ts, cplx *tp)
{
    gj_fresnel f = gj_fresnel_interface(cx_one(), cx_real(b->ior), cos_i);
    real Rs = cx_abs2(f.rs), Rp = cx_abs2(f.rp);
    /* spec_k: KHR_materials_specular's scale of the sheet's reflectance (1 without it, gj_bsdf_specular);
       what it does not reflect is transmitted, so a smooth sheet stays lossless */
    real Rs2 = b->spec_k * (R(2.0) * Rs / (R(1.0) + Rs)), Rp2 = b->spec_k * (R(2.0) * Rp / (R(1.0) + Rp));
    *rs = Rs > R(0.0) ? cx_scale(f.rs, sqrt(Rs2 / Rs)) : cx_real(R(0.0));
    *rp = Rp > R(0.0) ? cx_scale(f.rp, sqrt(Rp2 / Rp)) : cx_real(R(0.0));
    *ts = cx_real(sqrt(fmax(R(1.0) - Rs2, R(0.0))));
    *tp = cx_real(sqrt(fmax(R(1.0) - Rp2, R(0.0))));
}

/* The transmission's Jones matrix for light leaving along wo that arrived along -wi: s normal to
 * the plane of wo and wi (so transverse to both), that of wo and the sheet's normal where the
 * light goes straight through. */
GJ_INLINE gj_jones_iface gj_thin_transmission(float3 wo, float3 wi, float3 nf, cplx ts, cplx tp)
{
    gj_jones_iface j;
    float3 c = cross(wi, wo);
    float l = length(c);
    j.s = l > 1e-4f ? c / l : gj_fresnel_s_axis(wo, nf);
    j.p_in = gj_fresnel_p_axis(-wi, j.s);
    j.p_out = gj_fresnel_p_axis(wo, j.s);
    j.a_s = ts;
    j.a_p = tp;
    return j;
}

/* wi mirrored through the sheet's plane (normal nf). */
GJ_INLINE float3 gj_thin_mirror(float3 w, float3 nf)
{
    return w - 2.0f * dot(w, nf) * nf;
}

GJ_INLINE gj_bsdf_sampled gj_thin_dielectric_sample(const gj_bsdf *b, float3 t, float3 bb, float3 nf, float3 wo,
                                                    float3 wo_l, real u_lobe, real u1, real u2)
{
    gj_bsdf_sampled r = gj_bsdf_sampled_absorbed();
    int smooth = b->alpha < GJ_BSDF_SMOOTH_ALPHA;
    float3 m_l = gj_bsdf_sample_normal(b, wo_l, u1, u2);
    float3 m = gj_to_world(m_l, t, bb, nf);
    float wom = dot(wo, m);
    if (!(wom > 0.0f)) return r;
    cplx rs, rp, ts, tp;
    gj_thin_slab(b, fmin(wom, R(1.0)), &rs, &rp, &ts, &tp);
    real pr = fmin(R(0.5) * (cx_abs2(rs) + cx_abs2(rp)), R(1.0));
    float3 wr = gj_mf_reflect(wo, m);
    if (!(dot(wr, nf) > 0.0f)) return r;
    real prob, tint;
    if (u_lobe < pr) {
        r.wi = wr;
        r.J = gj_iface_make(-wr, wo, m, rs, rp);
        prob = pr;
        tint = R(1.0);
        r.flags = 0;
    } else {
        r.wi = gj_thin_mirror(wr, nf);
        r.J = gj_thin_transmission(wo, r.wi, nf, ts, tp);
        prob = R(1.0) - pr;
        tint = b->rho;
        r.flags = GJ_BSDF_TRANSMISSION;
    }
    if (!(prob > R(0.0))) return gj_bsdf_sampled_absorbed();
    r.eta = R(1.0);   /* air on both sides: the path's medium does not change */
    if (smooth) {
        r.flags |= GJ_BSDF_DELTA;
        r.weight = tint / prob;
        r.pdf = prob;
    } else {
        float3 wr_l = (float3)(dot(wr, t), dot(wr, bb), dot(wr, nf));
        r.weight = tint * gj_ggx_g2(wo_l, wr_l, b->alpha) / (gj_ggx_g1(wo_l, b->alpha) * prob);
        r.pdf = prob * gj_mf_vn_pdf(wo_l, m_l, b->alpha) * gj_mf_reflect_jacobian(wom);
    }
    return r;
}

GJ_INLINE void gj_thin_dielectric_eval(const gj_bsdf *b, float3 t, float3 bb, float3 nf, float3 wo, float3 wo_l,
                                       float3 wi, gj_bsdf_value *v)
{
    if (b->alpha < GJ_BSDF_SMOOTH_ALPHA) return;
    float wiz = dot(wi, nf);
    if (wiz == 0.0f) return;
    int trans = wiz < 0.0f;
    float3 wr = trans ? gj_thin_mirror(wi, nf) : wi;   /* the reflection the lobe mirrors */
    float3 m = normalize(wo + wr);
    float wom = dot(wo, m);
    if (!(wom > 0.0f)) return;
    float3 m_l = (float3)(dot(m, t), dot(m, bb), dot(m, nf));
    float3 wr_l = (float3)(dot(wr, t), dot(wr, bb), dot(wr, nf));
    cplx rs, rp, ts, tp;
    gj_thin_slab(b, fmin(wom, R(1.0)), &rs, &rp, &ts, &tp);
    real pr = fmin(R(0.5) * (cx_abs2(rs) + cx_abs2(rp)), R(1.0));
    float f = gj_ggx_d(m_l, b->alpha) * gj_ggx_g2(wo_l, wr_l, b->alpha) / (4.0f * wo_l.z);
    float pdf = gj_mf_vn_pdf(wo_l, m_l, b->alpha) * gj_mf_reflect_jacobian(wom);
    if (trans) {
        v->J = gj_thin_transmission(wo, wi, nf, ts, tp);
        v->value_jones = b->rho * f;
        v->pdf_jones = (R(1.0) - pr) * pdf;
    } else {
        v->J = gj_iface_make(-wi, wo, m, rs, rp);
        v->value_jones = f;
        v->pdf_jones = pr * pdf;
    }
    if (v->value_jones > 0.0f) v->flags |= GJ_BSDF_LOBE_JONES;
}

#endif
