/* Definitions of the BSDF API declared in bsdf.h: the per-vertex setup (component choice,
 * indices at lambda) and the dispatch to the lobes (dielectric.h, conductor.h,
 * coated_diffuse.h). */
#ifndef GJ_MATERIALS_BSDF_IMPL_H
#define GJ_MATERIALS_BSDF_IMPL_H

#include "optics/dispersion.h"
#include "optics/medium_desc.h"
#include "optics/metal.h"
#include "spectral/uplift.h"
#include "materials/clearcoat_layer.h"
#include "materials/coated_diffuse.h"
#include "materials/conductor.h"
#include "materials/dielectric.h"
#include "materials/glass_albedo.h"
#include "materials/thin_dielectric.h"

/* n(lambda) of a GJ_IOR_* model (medium_desc.h). */
GJ_INLINE real gj_bsdf_ior(int model, __global const float *c, real lambda)
{
    switch (model) {
    case GJ_IOR_CAUCHY: return gj_cauchy(c[0], c[1], c[2], lambda);
    case GJ_IOR_SELLMEIER:
        return gj_sellmeier(make_real3(c[0], c[1], c[2]), make_real3(c[3], c[4], c[5]), lambda);
    case GJ_IOR_ABBE: return gj_abbe_ior(c[0], c[1], lambda);
    default: return c[0];
    }
}

/* KHR_materials_specular on the coated diffuse and on a thin-walled sheet with GJ_BSDF_REC_SPEC_GLASS
 * (no-op for the other components; on the sheet spec_k scales its reflectance, thin_dielectric.h): `weight` =
 * specularFactor (x specularTexture A) scales the coat's reflectance; `color` = specularColor at lambda
 * (factor x specularColorTexture, uplifted). Without GJ_BSDF_REC_SPEC_F0 (a white colour) the coat is
 * scaled by weight x color as before; with it the colour scales F0 only, as the extension says
 * (F0 = min(((n-1)/(n+1))^2 x color, 1), the Fresnel rising to 1 at grazing, untinted): the coat takes
 * the index whose normal reflectance is that F0, n' = (1 + sqrt F0)/(1 - sqrt F0) (a real interface, so
 * its s/p polarization and albedo table stay consistent), sqrt F0 at most 0.75 (n' 7, the table's end). */
GJ_INLINE void gj_bsdf_specular(gj_bsdf *b, __global const gj_gpu_bsdf *rec, real weight, real color)
{
    if (b->kind == GJ_BSDF_DIELECTRIC) {
        if (!b->thin) {   /* a volume's interface (dielectric.h gj_volume_spec_k) */
            b->spec_k = clamp(weight, R(0.0), R(1.0));
            b->spec_c = fmax(color, R(0.0));
            return;
        }
        /* a thin-walled sheet with GJ_BSDF_REC_SPEC_GLASS: the same on its reflection (thin_dielectric.h) */
        if (!(rec->flags & GJ_BSDF_REC_SPEC_GLASS)) return;
    } else if (b->kind != GJ_BSDF_COATED_DIFFUSE) {
        return;
    }
    if (!(rec->flags & GJ_BSDF_REC_SPEC_F0)) {
        b->spec_k = clamp(weight * color, R(0.0), R(1.0));
        return;
    }
    b->spec_k = clamp(weight, R(0.0), R(1.0));
    real n = gj_bsdf_ior(rec->ior_model, rec->ior_coef, b->lambda);   /* the record's: idempotent */
    real s0 = fmax(n - R(1.0), R(0.0)) / (n + R(1.0));
    real s = fmin(s0 * sqrt(fmax(color, R(0.0))), R(0.75));
    b->ior = (R(1.0) + s) / (R(1.0) - s);
}

/* gj_bsdf_setup with the per-hit metallic (conductor probability, in [0, 1]) and GGX
 * alpha given instead of rec->metallic and rec->alpha (glTF metallicRoughnessTexture:
 * metallic = rec->metallic * B, alpha = max((roughnessFactor * G)^2, 1e-3)). */
GJ_INLINE gj_bsdf gj_bsdf_setup_mrt(__global const gj_gpu_bsdf *rec, __global const float *metal_nk, real lambda,
                                    real rho, real film_t, real metallic, real alpha, real transmission, real u);

GJ_INLINE gj_bsdf gj_bsdf_setup_mr(__global const gj_gpu_bsdf *rec, __global const float *metal_nk,
                                   real lambda, real rho, real film_t, real metallic, real alpha, real u)
{
    return gj_bsdf_setup_mrt(rec, metal_nk, lambda, rho, film_t, metallic, alpha, rec->transmission, u);
}

GJ_INLINE gj_bsdf gj_bsdf_setup_mrtd(__global const gj_gpu_bsdf *rec, __global const float *metal_nk, real lambda,
                                     real rho, real film_t, real metallic, real alpha, real transmission,
                                     real dt_factor, real dt_rho, real u);

/* gj_bsdf_setup_mr with the per-hit glass probability `transmission` (KHR_materials_transmission's
 * transmissionFactor x transmissionTexture R) in place of rec->transmission. */
GJ_INLINE gj_bsdf gj_bsdf_setup_mrt(__global const gj_gpu_bsdf *rec, __global const float *metal_nk, real lambda,
                                    real rho, real film_t, real metallic, real alpha, real transmission, real u)
{
    return gj_bsdf_setup_mrtd(rec, metal_nk, lambda, rho, film_t, metallic, alpha, transmission, rec->dt_factor,
                              -R(1.0), u);
}

/* gj_bsdf_setup_mrt with the per-hit KHR_materials_diffuse_transmission: dt_factor (diffuseTransmissionFactor
 * x its texture's A) in place of rec->dt_factor and dt_rho the transmitted colour at lambda (< 0: the
 * record's diffuseTransmissionColorFactor; material_textures.h gj_mat_diffuse_transmission). */
GJ_INLINE gj_bsdf gj_bsdf_setup_mrtd(__global const gj_gpu_bsdf *rec, __global const float *metal_nk, real lambda,
                                     real rho, real film_t, real metallic, real alpha, real transmission,
                                     real dt_factor, real dt_rho, real u)
{
    gj_bsdf b;
    b.lambda = lambda;
    b.rho = rho;
    b.alpha = alpha;
    b.alpha_t = alpha;
    b.aniso_t = (float3)(0.0f);
    b.ior = gj_bsdf_ior(rec->ior_model, rec->ior_coef, lambda);
    b.n_metal = cx_one();
    b.spec_k = R(0.0);
    b.spec_c = R(1.0);
    b.film = 0;
    b.thin = 0;
    b.dtrans = 0;
#ifndef GJ_NO_TANGENT_SPACE
    b.cc_nmap = 0;
#endif
    b.film_ior = rec->irid_ior;
    b.film_d = rec->irid_thickness[0] + (rec->irid_thickness[1] - rec->irid_thickness[0]) * film_t;
    /* One uniform number, rescaled after each choice (metal | glass | coated diffuse; film). */
    real pm = metallic, pt = transmission;
    if (u < pm) {
        b.kind = GJ_BSDF_CONDUCTOR;
        u = u / pm;
        if (rec->conductor == GJ_BSDF_METAL_TABLE)
            b.n_metal = gj_metal_ior(metal_nk, rec->metal, lambda);
        else if (rec->conductor == GJ_BSDF_METAL_CONSTANT)
            b.n_metal = cx(rec->metal_n, rec->metal_k);
        else
            b.n_metal = gj_gulbrandsen_ior(rho, rho);   /* edge tint = base colour */
    } else {
        u = pm < R(1.0) ? (u - pm) / (R(1.0) - pm) : R(0.0);
        if (u < pt) {
            b.kind = GJ_BSDF_DIELECTRIC;
            u = u / pt;
            b.thin = GJ_HAS_FEATURE(GJ_FEATURE_LAYERS) && (rec->flags & GJ_BSDF_REC_THIN_WALLED) != 0 ? GJ_DIELECTRIC_THIN : 0;
            if (rec->flags & GJ_BSDF_REC_VOLUME)   /* KHR_materials_specular of a volume's interface */
                gj_bsdf_specular(&b, rec, rec->spec_factor,
                                 gj_sigmoid_eval(rec->spec_color[0], rec->spec_color[1], rec->spec_color[2], lambda));
        } else {
            b.kind = GJ_BSDF_COATED_DIFFUSE;
            u = pt < R(1.0) ? (u - pt) / (R(1.0) - pt) : R(0.0);
            real sc = gj_sigmoid_eval(rec->spec_color[0], rec->spec_color[1], rec->spec_color[2], lambda);
            gj_bsdf_specular(&b, rec, rec->spec_factor, sc);
            real pd = clamp(dt_factor, R(0.0), R(1.0));
            if (GJ_HAS_FEATURE(GJ_FEATURE_LAYERS) && pd > R(0.0)) {   /* diffuse transmission: glTF's mix(diffuse_brdf, diffuse_btdf, factor) */
                b.dtrans = u < pd;
                u = b.dtrans ? u / pd : (pd < R(1.0) ? (u - pd) / (R(1.0) - pd) : R(0.0));
                if (b.dtrans)
                    b.rho = dt_rho >= R(0.0) ? dt_rho
                                             : gj_sigmoid_eval(rec->dt_color[0], rec->dt_color[1], rec->dt_color[2], lambda);
            }
        }
    }
    b.film = GJ_HAS_FEATURE(GJ_FEATURE_LAYERS) && rec->irid_factor > R(0.0) && u < rec->irid_factor && b.film_d > R(0.0);
    if (b.film) b.thin = 0;   /* a filmed sheet stays the one filmed interface (a soap film: ior 1 both sides) */
    if (b.thin) {   /* the sheet's reflectance scale: 1, or KHR_materials_specular's (thin_dielectric.h) */
        b.spec_k = R(1.0);
        if (rec->flags & GJ_BSDF_REC_SPEC_GLASS)
            gj_bsdf_specular(&b, rec, rec->spec_factor,
                             gj_sigmoid_eval(rec->spec_color[0], rec->spec_color[1], rec->spec_color[2], lambda));
    }
    /* what is left of u picks the clearcoat / sheen / base component per wo (clearcoat_layer.h) */
    real pf = GJ_HAS_FEATURE(GJ_FEATURE_LAYERS) ? rec->irid_factor : R(0.0);
    b.u_layer = pf > R(0.0) ? (u < pf ? u / pf : (pf < R(1.0) ? (u - pf) / (R(1.0) - pf) : R(0.0))) : u;
    real sheen = rec->sheen_max > R(0.0)
                     ? gj_sigmoid_eval(rec->sheen_color[0], rec->sheen_color[1], rec->sheen_color[2], lambda)
                     : R(0.0);
    gj_bsdf_set_layers(&b, rec->cc_factor, rec->cc_alpha, sheen, rec->sheen_max, rec->sheen_r);
    return b;
}

GJ_INLINE gj_bsdf gj_bsdf_setup(__global const gj_gpu_bsdf *rec, __global const float *metal_nk,
                                real lambda, real rho, real film_t, real u)
{
    return gj_bsdf_setup_mr(rec, metal_nk, lambda, rho, film_t, rec->metallic, rec->alpha, u);
}

/* KHR_materials_anisotropy: alpha_t = mix(alpha, 1, strength^2) along dir (world, any length
 * > 0), alpha_b = alpha. A smooth alpha is raised to GJ_BSDF_SMOOTH_ALPHA first, so that an
 * anisotropic lobe is always a rough (non-delta) one. strength <= 0 (or NaN): unchanged. */
GJ_INLINE void gj_bsdf_set_anisotropy(gj_bsdf *b, real strength, float3 dir)
{
    if (!(strength > R(0.0))) return;
    real s = fmin(strength, R(1.0));
    b->alpha = fmax(b->alpha, GJ_BSDF_SMOOTH_ALPHA);
    b->alpha_t = b->alpha + (R(1.0) - b->alpha) * s * s;
    b->aniso_t = dir;
}

/* KHR_materials_clearcoat clearcoatNormalTexture: the coat's own shading normal n (unit, front side of
 * the mesh like the base's; kernels/shade/tangent_frame.h maps it). No-op without a clearcoat. */
GJ_INLINE void gj_bsdf_set_coat_normal(gj_bsdf *b, float3 n)
{
#ifndef GJ_NO_TANGENT_SPACE
    if (!(b->cc > R(0.0))) return;
    b->cc_nmap = 1;
    b->cc_n = n;
#else
    (void)b;
    (void)n;
#endif
}

/* The surface inside a medium of real index n_out (the medium the path is in, instead of
 * vacuum): every index relative to it and the wavelength in the medium, lambda / n_out.
 * Fresnel amplitudes depend only on the index ratios and a film's phase on n_f d / lambda,
 * so this is exact for a lossless outside (its absorption is the medium's segment). */
GJ_INLINE void gj_bsdf_outside_index(gj_bsdf *b, real n_out)
{
    real inv = R(1.0) / n_out;
    b->ior *= inv;
    b->n_metal = cx_scale(b->n_metal, inv);
    b->film_ior *= inv;
    b->lambda *= inv;
}

/* The surface is the boundary of a KHR_materials_volume medium (GJ_BSDF_REC_VOLUME, shade/volume_boundary.h):
 * the glass component becomes the interface between the media of the path's stack on its two sides, of real
 * mean indices n_front (the side its normal points to: outside) and n_back (inside), every index relative to
 * n_front (Fresnel depends on the ratio, a film's phase on n_f d / lambda), and it is tinted and takes the
 * specular inputs (GJ_DIELECTRIC_VOLUME, dielectric.h). n_applied: the index gj_bsdf_outside_index was called
 * with (1 if not), undone here. Other components (the opaque rest of transmissionFactor < 1) keep what
 * gj_bsdf_outside_index gave them: the medium the path is in. */
GJ_INLINE void gj_bsdf_volume_boundary(gj_bsdf *b, real n_front, real n_back, real n_applied)
{
    if (b->kind != GJ_BSDF_DIELECTRIC) return;
    real s = n_applied / n_front;
    b->thin = GJ_DIELECTRIC_VOLUME;
    b->ior = n_back / n_front;
    b->film_ior *= s;
    b->lambda *= s;
}

/* KHR_materials_diffuse_transmission: w mirrored through the surface (normal nf), and an interface-form
 * Jones matrix mirrored with it (each axis mirrored: M J M, M the mirror). */
GJ_INLINE float3 gj_dtrans_mirror(float3 w, float3 nf)
{
    return w - 2.0f * dot(w, nf) * nf;
}

GJ_INLINE gj_jones_iface gj_dtrans_mirror_iface(gj_jones_iface j, float3 nf)
{
    j.s = gj_dtrans_mirror(j.s, nf);
    j.p_in = gj_dtrans_mirror(j.p_in, nf);
    j.p_out = gj_dtrans_mirror(j.p_out, nf);
    return j;
}

/* 1 / the efficiency of a rough volume interface's reflection (refract 0) or refraction lobe at mu_o
 * (materials/glass_albedo.h: energy conserving), at most 8 (where a lobe nearly never survives, at grazing
 * mu_o from inside, its rare samples are not blown up into fireflies: 20 made them at roughness 1, 4 lost
 * 1.7% of a roughness-0.7 sphere in a white furnace); 1 for other interfaces. */
GJ_INLINE real gj_bsdf_volume_albedo_scale(const gj_bsdf *b, int refract, real mu_o, real n_o, real n_x)
{
    if (b->thin != GJ_DIELECTRIC_VOLUME || b->alpha < GJ_BSDF_SMOOTH_ALPHA) return R(1.0);
    real e = gj_glass_albedo(refract, mu_o, sqrt(sqrt(b->alpha * b->alpha_t)), n_x / n_o);
    return e > R(0.125) ? R(1.0) / e : R(8.0);
}

GJ_INLINE int gj_bsdf_has_smooth_only(const gj_bsdf *b)
{
    return b->kind != GJ_BSDF_COATED_DIFFUSE && b->alpha < GJ_BSDF_SMOOTH_ALPHA &&
           !(b->cc > R(0.0) && b->cc_alpha >= GJ_BSDF_SMOOTH_ALPHA) && !(b->sheen_max > R(0.0));
}

/* Whether a lobe of b can depolarize (the diffuse base of a coated diffuse, the sheen of the layers):
 * where not, the vertex's depolarizing rule (its anchor) is never applied (shade/). */
GJ_INLINE int gj_bsdf_may_depolarize(const gj_bsdf *b)
{
    return b->kind == GJ_BSDF_COATED_DIFFUSE || gj_bsdf_layered(b);
}

/* The shading frame on wo's side: nf, ngf, and whether wo is inside (back side of ng). */
GJ_INLINE int gj_bsdf_side(real3 n, real3 ng, real3 wo, float3 *nf, float3 *ngf)
{
    int inside = dot(wo, ng) < 0.0f;
    float3 g = inside ? -ng : ng;
    float3 s = inside ? -n : n;
    if (dot(s, g) < 0.0f) s = -s;
    if (dot(s, wo) <= 1e-4f) s = g;
    *nf = s;
    *ngf = g;
    return inside;
}

/* The local frame of a BSDF query on wo's side: shading normal nf and tangents t, bb, the
 * geometric normal ngf, wo in local coordinates, and the indices on wo's side (n_o) and
 * beyond (n_x) of a dielectric. */
typedef struct gj_bsdf_frame {
    float3 nf, ngf, t, bb, wo_l;
    real n_o, n_x;
    int inside;          /* wo on the back side (a dielectric's inside) */
    gj_layer_pick pick;  /* clearcoat / sheen / base (clearcoat_layer.h) */
} gj_bsdf_frame;

GJ_INLINE gj_bsdf_frame gj_bsdf_frame_at(const gj_bsdf *b, real3 n, real3 ng, real3 wo)
{
    gj_bsdf_frame f;
    int inside = gj_bsdf_side(n, ng, wo, &f.nf, &f.ngf);
#ifndef GJ_NO_TANGENT_SPACE
    if (b->alpha_t != b->alpha) gj_aggx_frame(f.nf, b->aniso_t, &f.t, &f.bb);   /* t: the anisotropy direction */
    else
#endif
        gj_onb(f.nf, &f.t, &f.bb);
    f.wo_l = (float3)(dot(wo, f.t), dot(wo, f.bb), dot(wo, f.nf));
    f.n_o = inside ? b->ior : R(1.0);
    f.n_x = inside ? R(1.0) : b->ior;
    f.inside = inside && b->kind == GJ_BSDF_DIELECTRIC;
    real mu_c = f.wo_l.z;
#ifndef GJ_NO_TANGENT_SPACE
    if (b->cc_nmap) {   /* the coat's share of wo's light from its own normal (clearcoat_layer.h) */
        float3 cn, cg;
        gj_bsdf_side(b->cc_n, ng, wo, &cn, &cg);
        mu_c = dot(wo, cn);
    }
#endif
    f.pick = gj_layer_choose(b, mu_c, f.inside);
    return f;
}

/* The clearcoat lobe's frame: f's (nf, ngf, t, bb, wo_l as given), or about the coat's own normal
 * (clearcoatNormalTexture; the same side rules as the base's normal, gj_bsdf_side). */
GJ_INLINE void gj_bsdf_coat_frame(const gj_bsdf *b, real3 ng, real3 wo, float3 *nf, float3 *ngf, float3 *t, float3 *bb,
                                  float3 *wo_l)
{
#ifndef GJ_NO_TANGENT_SPACE
    if (!b->cc_nmap) return;
    gj_bsdf_side(b->cc_n, ng, wo, nf, ngf);
    gj_onb(*nf, t, bb);
    *wo_l = (float3)(dot(wo, *t), dot(wo, *bb), dot(wo, *nf));
#else
    (void)b;
    (void)ng;
    (void)wo;
    (void)nf;
    (void)ngf;
    (void)t;
    (void)bb;
    (void)wo_l;
#endif
}

/* gj_bsdf_sample in the query's frame f = gj_bsdf_frame_at(b, n, ng, wo): a vertex that evaluates (next-event
 * estimation) and samples its BSDF at the same wo sets the frame up once (shade/). */
GJ_INLINE gj_bsdf_sampled gj_bsdf_sample_framed(const gj_bsdf *b, const gj_bsdf_frame *f, real3 ng, real3 wo,
                                                real u_lobe, real u1, real u2)
{
    if (f->pick.layer == GJ_LAYER_CLEARCOAT) {
        float3 nf = f->nf, ngf = f->ngf, t = f->t, bb = f->bb, wo_l = f->wo_l;
        gj_bsdf_coat_frame(b, ng, wo, &nf, &ngf, &t, &bb, &wo_l);
        return gj_clearcoat_sample(b, t, bb, nf, ngf, wo, wo_l, f->pick.p, u1, u2);
    }
    if (f->pick.layer == GJ_LAYER_SHEEN) return gj_sheen_sample(b, f->pick, f->t, f->bb, f->nf, f->ngf, wo, f->wo_l, u1, u2);
    gj_bsdf_sampled r;
    if (b->kind == GJ_BSDF_DIELECTRIC) {
        /* if/else, not a ?: of the two calls (whose struct value went through one more copy on PoCL) */
        if (b->thin == GJ_DIELECTRIC_THIN) r = gj_thin_dielectric_sample(b, f->t, f->bb, f->nf, wo, f->wo_l, u_lobe, u1, u2);
        else r = gj_dielectric_sample(b, f->t, f->bb, f->nf, wo, f->wo_l, f->n_o, f->n_x, u_lobe, u1, u2);
        r.weight *= gj_bsdf_volume_albedo_scale(b, (r.flags & GJ_BSDF_TRANSMISSION) != 0, f->wo_l.z, f->n_o, f->n_x);
        if (gj_bsdf_layered(b) && !(r.flags & GJ_BSDF_ABSORBED)) {
            /* signed cosines: > 0 outside (the layers' side) */
            real wiz = dot(r.wi, f->nf);
            real mo = f->inside ? -R(1.0) : f->wo_l.z;
            real mi = f->inside ? (wiz < R(0.0) ? -wiz : -R(1.0)) : (wiz > R(0.0) ? wiz : -R(1.0));
            gj_layer_base_sampled(b, f->pick, f->nf, wo, mo, mi, &r);
        }
        return r;
    }
    if (b->kind == GJ_BSDF_CONDUCTOR) r = gj_conductor_sample(b, f->t, f->bb, f->nf, wo, f->wo_l, u1, u2);
    else r = gj_coated_diffuse_sample(b, f->t, f->bb, f->nf, f->ngf, wo, f->wo_l, u_lobe, u1, u2);
    if (gj_bsdf_layered(b) && !(r.flags & GJ_BSDF_ABSORBED))
        gj_layer_base_sampled(b, f->pick, f->nf, wo, f->wo_l.z, dot(r.wi, f->nf), &r);
    /* Opaque: the light must come from wo's side of the geometry too. */
    if (!(r.flags & GJ_BSDF_ABSORBED) && !(dot(r.wi, f->ngf) > 0.0f)) {
        r.flags = GJ_BSDF_ABSORBED;
        r.weight = R(0.0);
    }
    if (b->dtrans && (r.flags & GJ_BSDF_DEPOLARIZING) && !(r.flags & GJ_BSDF_ABSORBED)) {
        /* diffuse transmission: the base's lobe mirrored through the surface, the coat on the far side
         * the mirror image of this one (J_enter's axes mirrored: M J M is the entry diattenuator there) */
        r.wi = gj_dtrans_mirror(r.wi, f->nf);
        if (!(dot(r.wi, f->ngf) < 0.0f)) return gj_bsdf_sampled_absorbed();
        r.J_enter = gj_dtrans_mirror_iface(r.J_enter, f->nf);
        r.flags |= GJ_BSDF_TRANSMISSION;
    }
    return r;
}

GJ_INLINE gj_bsdf_sampled gj_bsdf_sample(const gj_bsdf *b, real3 n, real3 ng, real3 wo, real u_lobe, real u1,
                                         real u2)
{
    gj_bsdf_frame f = gj_bsdf_frame_at(b, n, ng, wo);
    return gj_bsdf_sample_framed(b, &f, ng, wo, u_lobe, u1, u2);
}

/* gj_bsdf_eval in the query's frame f = gj_bsdf_frame_at(b, n, ng, wo) (as gj_bsdf_sample_framed). */
GJ_INLINE gj_bsdf_value gj_bsdf_eval_framed(const gj_bsdf *b, const gj_bsdf_frame *f, real3 ng, real3 wo, real3 wi)
{
    gj_bsdf_value v;
    v.flags = 0;
    v.value_jones = R(0.0);
    v.value_depol = R(0.0);
    v.pdf_jones = R(0.0);
    v.pdf_depol = R(0.0);
    v.t_enter = R(0.0);
    if (b->kind == GJ_BSDF_DIELECTRIC) {
        /* The light must be on the side of the geometry the lobe's wi is on. */
        if ((dot(wi, f->ngf) > 0.0f) != (dot(wi, f->nf) > 0.0f)) return v;
    } else if (!(dot(wi, f->ngf) > 0.0f) && !(b->dtrans && f->pick.layer == GJ_LAYER_BASE)) return v;
    if (f->pick.layer == GJ_LAYER_CLEARCOAT) {
        float3 nf = f->nf, ngf = f->ngf, t = f->t, bb = f->bb, wo_l = f->wo_l;
        gj_bsdf_coat_frame(b, ng, wo, &nf, &ngf, &t, &bb, &wo_l);
        gj_clearcoat_eval(b, t, bb, nf, wo, wo_l, wi, f->pick.p, &v);
        return v;
    }
    if (f->pick.layer == GJ_LAYER_SHEEN) {
        gj_sheen_eval(b, f->pick, f->t, f->bb, f->nf, wo, f->wo_l, wi, &v);
        return v;
    }
    real wiz = dot(wi, f->nf);
    if (b->kind == GJ_BSDF_DIELECTRIC) {
        if (b->thin == GJ_DIELECTRIC_THIN) gj_thin_dielectric_eval(b, f->t, f->bb, f->nf, wo, f->wo_l, wi, &v);
        else gj_dielectric_eval(b, f->t, f->bb, f->nf, wo, f->wo_l, wi, f->n_o, f->n_x, &v);
        v.value_jones *= gj_bsdf_volume_albedo_scale(b, wiz < R(0.0), f->wo_l.z, f->n_o, f->n_x);
        if (gj_bsdf_layered(b) && v.flags) {
            real mo = f->inside ? -R(1.0) : f->wo_l.z;
            real mi = f->inside ? (wiz < R(0.0) ? -wiz : -R(1.0)) : (wiz > R(0.0) ? wiz : -R(1.0));
            gj_layer_base_value(b, f->pick, f->nf, wo, wi, mo, mi, &v);
        }
        return v;
    }
    if (b->dtrans) {
        /* the specular lobe on wo's side, the diffuse lobe on the far side only (mirrored); the layers
         * above act on the mirrored direction, as gj_bsdf_sample applies them before mirroring */
        int behind = dot(wi, f->ngf) < 0.0f;
        if (behind && !(dot(wi, f->nf) < 0.0f)) return v;
        real3 wm = behind ? gj_dtrans_mirror(wi, f->nf) : wi;
        gj_coated_diffuse_eval(b, f->t, f->bb, f->nf, wo, f->wo_l, wm, &v);
        if (behind) {
            v.flags &= ~GJ_BSDF_LOBE_JONES;
            v.value_jones = R(0.0);
            v.pdf_jones = R(0.0);
            v.J_enter = gj_dtrans_mirror_iface(v.J_enter, f->nf);
        } else {
            v.flags &= ~(GJ_BSDF_LOBE_DEPOL | GJ_BSDF_BARE_BASE);
            v.value_depol = R(0.0);
            v.pdf_depol = R(0.0);
        }
        if (gj_bsdf_layered(b) && v.flags) gj_layer_base_value(b, f->pick, f->nf, wo, wm, f->wo_l.z, dot(wm, f->nf), &v);
        return v;
    }
    if (b->kind == GJ_BSDF_CONDUCTOR) gj_conductor_eval(b, f->t, f->bb, f->nf, wo, f->wo_l, wi, &v);
    else gj_coated_diffuse_eval(b, f->t, f->bb, f->nf, wo, f->wo_l, wi, &v);
    if (gj_bsdf_layered(b) && v.flags) gj_layer_base_value(b, f->pick, f->nf, wo, wi, f->wo_l.z, wiz, &v);
    return v;
}

GJ_INLINE gj_bsdf_value gj_bsdf_eval(const gj_bsdf *b, real3 n, real3 ng, real3 wo, real3 wi)
{
    gj_bsdf_frame f = gj_bsdf_frame_at(b, n, ng, wo);
    return gj_bsdf_eval_framed(b, &f, ng, wo, wi);
}

#endif
