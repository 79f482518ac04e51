/* Next-event estimation at a surface vertex (not at a delta-only surface) and at a
 * scattering point inside a medium (gj_shade_next_event_medium): one light sample,
 * its contribution prepared for the shadow stage (stages/shadow.cl), MIS-weighted (power
 * heuristic) against BSDF sampling.
 *
 * The estimate is split: sh_L (the parts whose polarization no longer matters: the diffuse
 * lobe depolarizes, so only the intensity the shadow ray brings through its sheets counts)
 * and the Jones term sh_k, sh_M = T J_spec (Stokes(M J_sh C_e J_sh^H M^H) there). The
 * diffuse part is anchor(T J_exit) times the unpolarized entry transmittance; scenes without
 * sheets and polarized emitters fold the specular part into sh_L (Stokes(T J C_e J^H T^H)
 * computed here for unpolarized light).
 *
 * Shadow rays cross sheets and index-matched medium boundaries, and are attenuated by the
 * media they pass (stages/shadow.cl); a refracting boundary blocks them (the light beyond
 * it is reached by the BSDF sample, whose next light hit takes the full weight: the
 * boundary stores an infinite pdf). At a KHR_materials_volume boundary taken through the
 * BSDF (shade/volume_boundary.h) the rough interface is this vertex's BSDF: a light beyond it
 * is sampled through its transmission, the shadow ray starting in the medium on that side
 * (gj_shade_volume_shadow_stack). With media or sheets in the scene the Jones term goes
 * to the shadow stage (sh_M), whose J_sh may then polarize.
 *
 * Returns whether light sampling was a strategy at this vertex (it is not at a delta-only
 * surface): where it was not, the emitter or environment that the BSDF
 * sample reaches is the only estimate of that light and takes the full weight (Veach 1997,
 * s. 9.2: the weights of the strategies that can produce a path sum to 1), which
 * gj_shade_bsdf_bounce records as an infinite pdf. A light sample that fails or points
 * below the surface is a sample of the strategy with contribution 0: it returns 1. */
#ifndef GJ_SHADE_NEXT_EVENT_H
#define GJ_SHADE_NEXT_EVENT_H

#include "lights/sample_light.h"
#include "media/scatter.h"
#include "materials/bsdf.h"
#include "materials/material_textures.h"
#include "sampling/mis.h"
#include "shade/jones_update.h"
#include "shade/shade_path.h"

/* Stores the prepared shadow ray (stages/shadow.cl) of light sample ls. */
GJ_INLINE void gj_shade_shadow_ray(gj_shade_path *pt, const gj_light_sample *ls, float4 shl, float k_s, int emat)
{
    if (!(k_s > 0.0f || shl.x > 0.0f)) return;
    gj_slot ps = pt->ps;
    gj_set_sh_L(ps, shl);
    gj_set_sh_k(ps, k_s);
    gj_set_sh_emat(ps, emat);
    gj_set_sh_depth(ps, pt->depth);
    gj_set_sh_dir(ps, ls->wi);
    gj_set_sh_tmax(ps, isinf(ls->dist) ? INFINITY : ls->dist * (1.0f - 1e-4f));
    pt->flags = (pt->flags | GJ_PATH_SHADOW) & ~(GJ_PATH_SH_TMIN0 | GJ_PATH_SH_STACK);
    pt->flags = (pt->flags & GJ_PATH_DEPOLARIZED) ? (pt->flags | GJ_PATH_SH_DEPOL) : (pt->flags & ~GJ_PATH_SH_DEPOL);
}

/* p: the vertex; bf: the BSDF's frame at wo (gj_bsdf_frame_at of the shading normal ns and ngf, set up
 * once for this and gj_shade_bsdf_bounce); ngf: the front-side geometric normal; ng_side: the geometric
 * normal on wo's side. */
GJ_FORCE_INLINE int gj_shade_next_event(const gj_scene_data *sd, gj_shade_path *pt, const gj_bsdf *bsdf,
                                        const gj_bsdf_frame *bf, float3 p, float3 ngf, float3 ng_side)
{
    __global const gj_frame *fr = sd->fr;
    float lambda = pt->lambda;
    int depth = pt->depth;
    float3 wo = -pt->dir;
    gj_light_sample ls;
    float2 ul = gj_rng_2d(pt->rng, gj_vertex_dim(depth, GJ_DIM_LIGHT_POS));
    if (gj_bsdf_has_smooth_only(bsdf))
        return 0;
    if (!(gj_sample_light(fr, sd->lights, sd->light_cdf, sd->env_tex, sd->env_cdf, sd->d65, p, lambda,
                          gj_rng_1d(pt->rng, gj_vertex_dim(depth, GJ_DIM_LIGHT_PICK)), ul, &ls) &&
          (bsdf->kind == GJ_BSDF_DIELECTRIC || bsdf->dtrans || dot(ls.wi, ng_side) > 0.0f)))
        return 1;
    __global const int *tri_mat = sd->tri_mat;
    if (ls.prim >= 0 && sd->mats[tri_mat[ls.prim]].emit_tex >= 0)   /* textured emitter: Li at the sampled point */
        ls.Li = gj_mat_emission_textured(&sd->mats[tri_mat[ls.prim]], sd->textures, sd->texels, sd->tri_uvs,
                                         sd->uplift, sd->d65, ls.prim, ls.bary.x, ls.bary.y, lambda);
    gj_bsdf_value bv = gj_bsdf_eval_framed(bsdf, bf, ngf, wo, ls.wi);
#ifdef GJ_SKY_NEE_ONLY
    if (ls.prim == GJ_LIGHT_PRIM_SKY) bv.pdf_depol = bv.pdf_jones = 0.0f;   /* tests: lights/sky_emission.h */
#endif
    int delta_light = isinf(ls.pdf);
    float c_d = 0.0f, c_s = 0.0f;
    if (bv.flags & GJ_BSDF_LOBE_DEPOL)
        c_d = ls.Li * bv.value_depol * (delta_light ? 1.0f : gj_mis_power(ls.pdf, bv.pdf_depol) / ls.pdf);
    if (bv.flags & GJ_BSDF_LOBE_JONES)
        c_s = ls.Li * bv.value_jones * (delta_light ? 1.0f : gj_mis_power(ls.pdf, bv.pdf_jones) / ls.pdf);
    int emat = ls.prim >= 0 ? tri_mat[ls.prim] : -1;
    if (emat >= 0 && !(sd->optics[emat].flags & GJ_OPT_EMITTER_POL)) emat = -1;
    if (ls.prim == GJ_LIGHT_PRIM_SKY) emat = GJ_LIGHT_PRIM_SKY;   /* the --sky's polarized light (shadow.cl) */
    float4 shl = (float4)(0.0f);
    float k_s = 0.0f;
    gj_slot ps = pt->ps;
#ifndef GJ_NO_POLARIZATION
    float wcur = gj_get_w(ps);
    float3 cam_right = vload3(0, fr->cam_right);
    int polarized_light = emat != -1 || (fr->optics_flags & (GJ_SCENE_HAS_SHEETS | GJ_SCENE_HAS_MEDIA));
    if (c_d > 0.0f) {
        /* Diffuse base: the depolarizing rule through the coat's exit (J_exit),
         * times the unpolarized entry transmittance (exact for unpolarized light;
         * light polarized by sheets on the shadow ray sees the entry coat's average). */
        float k_exit;
        float4 anc = (bv.flags & GJ_BSDF_BARE_BASE) ? pt->anchor
            : gj_projector_anchor(ps, pt->flags & GJ_PATH_DEPOLARIZED, wcur,
                                  gj_T_times_iface(ps, pt->flags, bv.J_exit), wo, cam_right, &k_exit);
        shl += (c_d * bv.t_enter) * anc;
    }
    if (c_s > 0.0f) {
        cmat3 M = gj_T_times_iface(ps, pt->flags, bv.J);
        if (polarized_light) {
            gj_set_sh_M(ps, M);
            k_s = c_s * wcur;
        } else {
            float k_light;
            shl += c_s * gj_projector_anchor(ps, pt->flags & GJ_PATH_DEPOLARIZED, wcur, M, ls.wi, cam_right, &k_light);
        }
    }
#else
    /* bv.J_exit and bv.J are set only for the lobes present (c_d, c_s > 0) */
    float t_exit = (bv.flags & GJ_BSDF_BARE_BASE) || !(c_d > 0.0f) ? 1.0f : 0.5f * (cx_abs2(bv.J_exit.a_s) + cx_abs2(bv.J_exit.a_p));
    float t_jones = c_s > 0.0f ? 0.5f * (cx_abs2(bv.J.a_s) + cx_abs2(bv.J.a_p)) : 0.0f;
    shl = (c_d * bv.t_enter * t_exit + c_s * t_jones) * pt->anchor;
#endif
    gj_shade_shadow_ray(pt, &ls, shl, k_s, emat);
    return 1;
}

/* Next-event estimation at a scattering point p inside medium md (shade/scatter_vertex.h):
 * the phase function instead of the BSDF, MIS against phase sampling. Rayleigh is a Jones
 * event (M = T J, J = sqrt(3/(8 pi)) P(wo), the phase function in J's norm; ds, when not
 * null, the dipole pattern the vertex samples, whose pdf is the MIS weight's), the others
 * depolarize (the phase function times the vertex's anchor, as a Lambertian base). Always a
 * strategy: returns 1. */
GJ_FORCE_INLINE int gj_shade_next_event_medium(const gj_scene_data *sd, gj_shade_path *pt,
                                               __global const gj_medium_desc *md, float3 p, const gj_dipole_state *ds)
{
    __global const gj_frame *fr = sd->fr;
    float lambda = pt->lambda;
    int depth = pt->depth;
    gj_light_sample ls;
    float2 ul = gj_rng_2d(pt->rng, gj_vertex_dim(depth, GJ_DIM_LIGHT_POS));
    if (!gj_sample_light(fr, sd->lights, sd->light_cdf, sd->env_tex, sd->env_cdf, sd->d65, p, lambda,
                         gj_rng_1d(pt->rng, gj_vertex_dim(depth, GJ_DIM_LIGHT_PICK)), ul, &ls))
        return 1;
    __global const int *tri_mat = sd->tri_mat;
    if (ls.prim >= 0 && sd->mats[tri_mat[ls.prim]].emit_tex >= 0)
        ls.Li = gj_mat_emission_textured(&sd->mats[tri_mat[ls.prim]], sd->textures, sd->texels, sd->tri_uvs,
                                         sd->uplift, sd->d65, ls.prim, ls.bary.x, ls.bary.y, lambda);
    float ph = gj_phase_eval(md, dot(ls.wi, pt->dir));   /* cos theta = dot(-wi, wo) */
    float c = ls.Li * (isinf(ls.pdf) ? 1.0f : gj_mis_power(ls.pdf, ds ? gj_dipole_pdf(ds, ls.wi) : ph) / ls.pdf);
    int emat = ls.prim >= 0 ? tri_mat[ls.prim] : -1;
    if (emat >= 0 && !(sd->optics[emat].flags & GJ_OPT_EMITTER_POL)) emat = -1;
    if (ls.prim == GJ_LIGHT_PRIM_SKY) emat = GJ_LIGHT_PRIM_SKY;   /* the --sky's polarized light (shadow.cl) */
    float4 shl = (float4)(0.0f);
    float k_s = 0.0f;
#ifndef GJ_NO_POLARIZATION
    if (ds) {
        gj_slot ps = pt->ps;
        float wcur = gj_get_w(ps);
        cmat3 M = cm3_mul(gj_T_load(ps, pt->flags), cm3_scale(cm3_projector(-pt->dir), GJ_RAYLEIGH_AMPLITUDE));
        if (emat != -1 || (fr->optics_flags & (GJ_SCENE_HAS_SHEETS | GJ_SCENE_HAS_MEDIA))) {
            gj_set_sh_M(ps, M);
            k_s = c * wcur;
        } else {
            shl = c * gj_coherency_anchor(ps, pt->flags & GJ_PATH_DEPOLARIZED, wcur, M,
                                          cm3_scale(cm3_projector(ls.wi), 0.5f), vload3(0, fr->cam_right));
        }
    } else
#endif
        shl = (c * ph) * pt->anchor;
    gj_shade_shadow_ray(pt, &ls, shl, k_s, emat);
    return 1;
}

#endif
