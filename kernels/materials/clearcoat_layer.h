/* The clearcoat (clearcoat.h) and sheen (sheen.h) layers over the base material (metal, coated
 * diffuse, glass): KHR_materials_clearcoat over KHR_materials_sheen over the base, as the glTF
 * extensions stack them.
 *
 * Component choice (bsdf.h's u_select, what is left of it after the base's choices: b->u_layer),
 * made per wo, so NEE and BSDF sampling at the vertex share it and each is unbiased for the
 * chosen component (its lobes MIS-weighted among themselves, as for the base's components):
 *   the coat lobe  with P_cc = cc E_cc(mu_o)          (its albedo: the weight is ~1),
 *   else the sheen with P_sh = smax E_sh(mu_o)        (smax = max(sheenColor), sheen_albedo.h),
 *   else the base; every component's value is divided by its probability.
 * Energy (albedo scaling, Kulla & Conty 2017; the glTF extensions' (1 - clearcoat F) and
 * (1 - max(sheenColor) E)):
 *  - sheen over the base, S(mu) = max(0, 1 - smax E_sh(mu)): the glossy (Jones) lobes times
 *    min(S(mu_o), S(mu_i)) (KHR_materials_sheen's reciprocal form, exact at the mirror direction;
 *    a transmitted lobe: S at its outside direction), the depolarizing diffuse base times
 *    S(mu_o) S(mu_i) / N with N below (Kulla-Conty: exact for the Lambert base; the min form
 *    lost 12% of a white Lambert base at normal incidence).
 *  - clearcoat over the base: light crosses the coat's transmission diattenuator D(w)
 *    (clearcoat.h) at each outside direction. For the glossy (Jones) lobes of the base
 *    (conductor, the base coat's reflection, the glass's reflection) the amplitudes are scaled by
 *    sqrt(K) per s / p, K = T_o T_i / (1 - sqrt(R_o R_i)), R = 1 - T: the coat crossed on the way
 *    in and out, with the series of coat-base interreflections of a white base summed in closed
 *    form with the geometric mean of the two reflectances (reciprocal). At the mirror direction
 *    K = T: a lossless mirror under a smooth coat has albedo cc E_cc + (1 - cc E_cc) = 1; rough
 *    lobes within 1% (measured: min(T_o, T_i) lost up to 1.1%, sqrt(T_o T_i) gained up to 1%
 *    at 85 degrees). The glass's transmission crosses the coat once: sqrt(T) at its outside
 *    direction. The depolarizing diffuse base: J_exit, J_enter times D(wo), D(wi) (the same s, p
 *    axes, so the products stay diattenuators), and the lobe renormalized by 1 / N,
 *    N = int (T_b T_cc)_{s,p average} 2 mu dmu the cosine-weighted transmission of both coats in
 *    series times the sheen's S (8-point Gauss-Legendre, computed once per vertex in
 *    gj_bsdf_set_layers), so that its albedo is the exit transmission times rho
 *    (coated_diffuse.h's argument with two coats and the sheen).
 *    Polarization approximation: the glossy lobes' coat factors are applied to the microfacet
 *    frame's s / p (exact when m lies in the macro plane of incidence). The coat's lobe and its
 *    probability P_cc take the coat's own normal where clearcoatNormalTexture gives one
 *    (gj_bsdf_set_coat_normal; mu_o about it), the coat's transmission over the base the base's
 *    normal (the base's lobes are unchanged by the coat's map).
 *  - the sheen lobe under the clearcoat: D(wo), D(wi) as the diffuse, / (1 - cc E_cc,avg).
 * Absent layers (cc = 0, smax = 0) leave every value and sample bit-identical. */
#ifndef GJ_MATERIALS_CLEARCOAT_LAYER_H
#define GJ_MATERIALS_CLEARCOAT_LAYER_H

#include "materials/clearcoat.h"
#include "materials/coated_diffuse.h"
#include "materials/sheen.h"
#include "materials/sheen_albedo.h"
#include "render/kernel_features.h"

#define GJ_LAYER_BASE 0
#define GJ_LAYER_CLEARCOAT 1
#define GJ_LAYER_SHEEN 2

typedef struct gj_layer_pick {
    int layer;   /* GJ_LAYER_* */
    real p;      /* the probability of the chosen component */
    real sh_o;   /* smax E_sh(mu_o) */
} gj_layer_pick;

GJ_INLINE int gj_bsdf_layered(const gj_bsdf *b) { return b->cc > R(0.0) || b->sheen_max > R(0.0); }

/* The component at wo (mu_o = wo.nf > 0); inside: wo in a dielectric (no layer there). */
GJ_INLINE gj_layer_pick gj_layer_choose(const gj_bsdf *b, real mu_o, int inside)
{
    gj_layer_pick c;
    c.layer = GJ_LAYER_BASE;
    c.p = R(1.0);
    c.sh_o = R(0.0);
    if (inside || !gj_bsdf_layered(b)) return c;
    mu_o = fmin(mu_o, R(1.0));
    real u = b->u_layer;
    if (b->cc > R(0.0)) {
        real pc = fmin(b->cc * gj_clearcoat_albedo(b, mu_o), R(0.999));
        if (u < pc) {
            c.layer = GJ_LAYER_CLEARCOAT;
            c.p = pc;
            return c;
        }
        u = (u - pc) / (R(1.0) - pc);
        c.p = R(1.0) - pc;
    }
    if (b->sheen_max > R(0.0)) {
        c.sh_o = b->sheen_max * gj_sheen_albedo(mu_o, b->sheen_r);
        real ps = fmin(c.sh_o, R(0.999));
        if (u < ps) {
            c.layer = GJ_LAYER_SHEEN;
            c.p *= ps;
            return c;
        }
        c.p *= R(1.0) - ps;
    }
    return c;
}

/* (T_s, T_p) of the base's own coat (coated_diffuse.h gj_coat_diattenuator's |a|^2; no film: scaled). */
GJ_INLINE float2 gj_layer_base_coat_t(const gj_bsdf *b, real mu)
{
    gj_fresnel f = gj_coat_fresnel(b, mu);
    real rs = cx_abs2(f.rs), rp = cx_abs2(f.rp);
    if (b->alpha >= GJ_BSDF_SMOOTH_ALPHA) {
        real r = R(0.5) * (rs + rp);
        real k = r > R(1e-6) ? gj_coat_albedo(mu, sqrt(b->alpha), gj_coat_albedo_s(b->ior)) / r : R(1.0);
        rs *= k;
        rp *= k;
    }
    return (float2)(fmax(R(0.0), R(1.0) - b->spec_k * rs), fmax(R(0.0), R(1.0) - b->spec_k * rp));
}

/* Sets the per-hit layer parameters (the record's, or textured ones) and the diffuse base's
 * normalization under the clearcoat (the header's N). */
GJ_INLINE void gj_bsdf_set_layers(gj_bsdf *b, real cc, real cc_alpha, real sheen, real sheen_max, real sheen_r)
{
    if (!GJ_HAS_FEATURE(GJ_FEATURE_LAYERS)) cc = sheen_max = R(0.0);   /* the scene has neither */
    b->cc = clamp(cc, R(0.0), R(1.0));
    b->cc_alpha = cc_alpha;
    b->sheen = sheen;
    b->sheen_max = clamp(sheen_max, R(0.0), R(1.0));
    b->sheen_r = sheen_r;
    b->layer_norm = R(1.0);
    if (!gj_bsdf_layered(b) || b->kind != GJ_BSDF_COATED_DIFFUSE) return;
    /* N = int (T_b T_cc)_{avg s,p} S 2 mu dmu (Gauss-Legendre, 8 nodes on [0, 1]); T_b = 1 bare */
    int coat = b->spec_k > R(0.0) && gj_coat_scaled(b);
    real n = R(0.0);
    for (int q = 0; q < 8; q++) {
        real x = (q & 1) ? -R(1.0) : R(1.0);
        int k = q >> 1;
        real xk = k == 0 ? R(0.1834346425) : k == 1 ? R(0.5255324099) : k == 2 ? R(0.7966664774) : R(0.9602898565);
        real wk = k == 0 ? R(0.3626837834) : k == 1 ? R(0.3137066459) : k == 2 ? R(0.2223810345) : R(0.1012285363);
        real mu = R(0.5) * (R(1.0) + x * xk);
        float2 tb = coat ? gj_layer_base_coat_t(b, mu) : (float2)(1.0f, 1.0f);
        float2 tc = b->cc > R(0.0) ? gj_clearcoat_t(b, mu) : (float2)(1.0f, 1.0f);
        real sh = b->sheen_max > R(0.0) ? fmax(R(0.0), R(1.0) - b->sheen_max * gj_sheen_albedo(mu, b->sheen_r))
                                        : R(1.0);
        n += wk * mu * (tb.x * tc.x + tb.y * tc.y) * R(0.5) * sh;   /* (w/2) 2 mu avg(T T) S */
    }
    /* value_depol carries 1 / (1 - spec_k E_b,avg) (gj_coat_base_norm, 1 bare or with a film):
       replace it by 1 / N (a film keeps its single-scattering base, only the layers' N) */
    real nb = coat ? R(1.0) / gj_coat_base_norm(b) : R(1.0);
    b->layer_norm = n > R(0.0) ? nb / n : R(0.0);
}

/* The coat crossed twice with the interreflections between coat and (white) base summed:
 * T_o T_i / (1 - sqrt(R_o R_i)), R = 1 - T; at the mirror direction (T_o = T_i = T) exactly T. */
GJ_INLINE real gj_layer_coat_twice(real to, real ti)
{
    real d = R(1.0) - sqrt(fmax(R(0.0), (R(1.0) - to) * (R(1.0) - ti)));
    return d > R(0.0) ? fmin(R(1.0), to * ti / d) : R(0.0);
}

/* The amplitude factors of the glossy lobes under the coat: per s / p, sqrt(gj_layer_coat_twice)
 * for a reflection (both outside), sqrt(T(mu_out)) for a transmission (mu_i < 0: wi is inside,
 * mu_o < 0: wo is inside). */
GJ_INLINE float2 gj_layer_jones_factor(const gj_bsdf *b, real mu_o, real mu_i)
{
    if (mu_o > R(0.0) && mu_i > R(0.0)) {
        float2 to = gj_clearcoat_t(b, mu_o), ti = gj_clearcoat_t(b, mu_i);
        return (float2)(sqrt(gj_layer_coat_twice(to.x, ti.x)), sqrt(gj_layer_coat_twice(to.y, ti.y)));
    }
    if (!(mu_o > R(0.0)) && !(mu_i > R(0.0))) return (float2)(1.0f, 1.0f);   /* inside the glass */
    float2 t = gj_clearcoat_t(b, mu_o > R(0.0) ? mu_o : mu_i);
    return (float2)(sqrt(t.x), sqrt(t.y));
}

/* The sheen's scaling S of the layer below (header); mu < 0: that direction is inside. */
GJ_INLINE real gj_layer_sheen_scale(const gj_bsdf *b, real sh_o, real mu_o, real mu_i, int depol)
{
    if (!(b->sheen_max > R(0.0))) return R(1.0);
    real so = mu_o > R(0.0) ? fmax(R(0.0), R(1.0) - sh_o) : R(1.0);
    real si = mu_i > R(0.0) ? fmax(R(0.0), R(1.0) - b->sheen_max * gj_sheen_albedo(mu_i, b->sheen_r)) : R(1.0);
    return depol ? so * si : fmin(so, si);
}

/* The diffuse / sheen lobe's coat diattenuators: J_exit, J_enter times D(wo), D(wi) (bare: = them). */
GJ_INLINE void gj_layer_depol_coat(const gj_bsdf *b, float3 nf, float3 wo, float3 wi, int bare,
                                   gj_jones_iface *je, gj_jones_iface *jn)
{
    float2 to = gj_clearcoat_t(b, dot(wo, nf)), ti = gj_clearcoat_t(b, dot(wi, nf));
    if (bare) {
        *je = gj_iface_make(wo, wo, nf, cx_real(sqrt(to.x)), cx_real(sqrt(to.y)));
        *jn = gj_iface_make(-wi, -wi, nf, cx_real(sqrt(ti.x)), cx_real(sqrt(ti.y)));
        return;
    }
    je->a_s = cx_scale(je->a_s, sqrt(to.x));
    je->a_p = cx_scale(je->a_p, sqrt(to.y));
    jn->a_s = cx_scale(jn->a_s, sqrt(ti.x));
    jn->a_p = cx_scale(jn->a_p, sqrt(ti.y));
}

/* A base-lobe sample (r, not absorbed) under the layers: mu_o, mu_i signed cosines about nf (the
 * normal on wo's side; for a dielectric seen from inside, mu_o > 0 is inside: pass -1). */
GJ_INLINE void gj_layer_base_sampled(const gj_bsdf *b, gj_layer_pick c, float3 nf, float3 wo, real mu_o, real mu_i,
                                     gj_bsdf_sampled *r)
{
    int depol = (r->flags & GJ_BSDF_DEPOLARIZING) != 0;
    real s = gj_layer_sheen_scale(b, c.sh_o, mu_o, mu_i, depol) / c.p;
    if (depol) s *= b->layer_norm;
    if (b->cc > R(0.0)) {
        if (depol) {
            gj_layer_depol_coat(b, nf, wo, r->wi, r->flags & GJ_BSDF_BARE_BASE, &r->J, &r->J_enter);
            r->flags &= ~GJ_BSDF_BARE_BASE;
        } else {
            float2 k = gj_layer_jones_factor(b, mu_o, mu_i);
            r->J.a_s = cx_scale(r->J.a_s, k.x);
            r->J.a_p = cx_scale(r->J.a_p, k.y);
        }
    }
    r->weight *= s;
}

/* The same for an evaluated base (v, its lobes). */
GJ_INLINE void gj_layer_base_value(const gj_bsdf *b, gj_layer_pick c, float3 nf, float3 wo, float3 wi, real mu_o,
                                   real mu_i, gj_bsdf_value *v)
{
    v->value_jones *= gj_layer_sheen_scale(b, c.sh_o, mu_o, mu_i, 0) / c.p;
    v->value_depol *= gj_layer_sheen_scale(b, c.sh_o, mu_o, mu_i, 1) / c.p * b->layer_norm;
    if (!(b->cc > R(0.0))) return;
    if (v->flags & GJ_BSDF_LOBE_JONES) {
        float2 k = gj_layer_jones_factor(b, mu_o, mu_i);
        v->J.a_s = cx_scale(v->J.a_s, k.x);
        v->J.a_p = cx_scale(v->J.a_p, k.y);
    }
    if (v->flags & GJ_BSDF_LOBE_DEPOL) {
        gj_layer_depol_coat(b, nf, wo, wi, v->flags & GJ_BSDF_BARE_BASE, &v->J_exit, &v->J_enter);
        v->flags &= ~GJ_BSDF_BARE_BASE;
        v->t_enter = R(0.5) * (cx_abs2(v->J_enter.a_s) + cx_abs2(v->J_enter.a_p));
    }
}

/* The sheen lobe alone (probability c.p), under the clearcoat when there is one. */
GJ_INLINE real gj_layer_sheen_norm(const gj_bsdf *b)
{
    return b->cc > R(0.0) ? R(1.0) / (R(1.0) - b->cc * gj_clearcoat_albedo_avg(b)) : R(1.0);
}

/* The sheen lobe f cos_i / sheen colour, divided by max(1, E(mu_o), E(mu_i)): the Charlie lobe's
 * albedo exceeds 1 at grazing incidence for sheenRoughness below ~0.17 (the table: 1.9 at r = 0.03,
 * mu -> 0); the reciprocal cap keeps its albedo at most 1 and changes nothing where E <= 1. */
GJ_INLINE real gj_layer_sheen_lobe(const gj_bsdf *b, gj_layer_pick c, float3 wo_l, float3 wi_l)
{
    real eo = c.sh_o / b->sheen_max, ei = gj_sheen_albedo(wi_l.z, b->sheen_r);
    return gj_sheen_brdf(wo_l, wi_l, b->sheen_r) * wi_l.z / fmax(R(1.0), fmax(eo, ei));
}

GJ_INLINE gj_bsdf_sampled gj_sheen_sample(const gj_bsdf *b, gj_layer_pick c, float3 t, float3 bb, float3 nf,
                                          float3 ngf, float3 wo, float3 wo_l, real u1, real u2)
{
    gj_bsdf_sampled r = gj_bsdf_sampled_absorbed();
    float3 wi_l = gj_square_to_cosine_hemisphere((float2)(u1, u2));
    float pd = gj_cosine_hemisphere_pdf(wi_l.z);
    float3 wi = gj_to_world(wi_l, t, bb, nf);
    if (!(pd > 0.0f) || !(dot(wi, ngf) > 0.0f)) return r;
    r.wi = wi;
    r.pdf = pd;
    r.weight = b->sheen * gj_layer_sheen_lobe(b, c, wo_l, wi_l) / (pd * c.p) * gj_layer_sheen_norm(b);
    r.flags = GJ_BSDF_DEPOLARIZING | GJ_BSDF_BARE_BASE;
    if (b->cc > R(0.0)) {
        gj_layer_depol_coat(b, nf, wo, wi, 1, &r.J, &r.J_enter);
        r.flags = GJ_BSDF_DEPOLARIZING;
    }
    return r;
}

GJ_INLINE void gj_sheen_eval(const gj_bsdf *b, gj_layer_pick c, float3 t, float3 bb, float3 nf, float3 wo,
                             float3 wo_l, float3 wi, gj_bsdf_value *v)
{
    float3 wi_l = (float3)(dot(wi, t), dot(wi, bb), dot(wi, nf));
    if (!(wi_l.z > 0.0f)) return;
    v->value_depol = b->sheen * gj_layer_sheen_lobe(b, c, wo_l, wi_l) / c.p * gj_layer_sheen_norm(b);
    v->pdf_depol = gj_cosine_hemisphere_pdf(wi_l.z);
    if (!(v->value_depol > 0.0f)) return;
    v->flags |= GJ_BSDF_LOBE_DEPOL;
    if (b->cc > R(0.0)) {
        gj_layer_depol_coat(b, nf, wo, wi, 1, &v->J_exit, &v->J_enter);
        v->t_enter = R(0.5) * (cx_abs2(v->J_enter.a_s) + cx_abs2(v->J_enter.a_p));
    } else {
        v->flags |= GJ_BSDF_BARE_BASE;
        v->t_enter = R(1.0);
    }
}

#endif
