/* A surface's BSDF at a hit (materials/bsdf.h, per-hit inputs from the material's textures)
 * and the BSDF bounce: one lobe sampled, the path state updated with the depolarizing rule
 * (diffuse lobe) or the Jones rule (specular lobe), PHYSICS.md s. 2:
 *  - a Jones lobe is T <- T J;
 *  - the diffuse base under a coat is the depolarizing rule applied to T J_exit, then
 *    T <- J_enter (the first depolarizing vertex stores its sensor Stokes vector, a later
 *    one scales w by ||T J_exit P(wo)||^2 / 2).
 * GJ_NO_POLARIZATION carries the intensity only (Fresnel as the unpolarized average). */
#ifndef GJ_SHADE_BSDF_BOUNCE_H
#define GJ_SHADE_BSDF_BOUNCE_H

#include "materials/bsdf.h"
#include "materials/material_textures.h"
#include "render/kernel_features.h"
#include "shade/jones_update.h"
#include "shade/medium.h"
#include "spectral/uplift.h"

/* gj_bsdf_setup with the metallic-roughness and transmission textures of the hit. */
GJ_FORCE_INLINE gj_bsdf gj_shade_bsdf_setup_factors(const gj_scene_data *sd, const gj_shade_hit *h,
                                                    __global const gj_gpu_bsdf *rec, float lambda, float rho,
                                                    float film_t, float u_alpha)
{
    __global const gj_gpu_material *mat = h->m;
    if (!GJ_HAS_FEATURE(GJ_FEATURE_TEXTURES) ||
        (mat->mr_tex < 0 && mat->trans_tex < 0 && mat->dt_tex < 0 && mat->dtc_tex < 0))
        return gj_bsdf_setup(rec, sd->metal_nk, lambda, rho, film_t, u_alpha);
    /* metallicRoughnessTexture: B scales metallic, G roughness (the same b for NEE and sampling) */
    float metallic = rec->metallic, alpha = rec->alpha, trans = rec->transmission;
    if (mat->mr_tex >= 0) {
        float2 mr = gj_mat_mr_texel(mat, sd->textures, sd->texels, sd->tri_uvs, h->prim, h->u, h->v);
        metallic = rec->metallic * mr.x;
        alpha = gj_ggx_alpha(mat->roughness * mr.y);
    }
    if (mat->trans_tex >= 0)   /* transmissionTexture: R scales transmissionFactor */
        trans = gj_mat_transmission(mat, sd->textures, sd->texels, sd->tri_uvs, h->prim, h->u, h->v, trans);
    if (mat->dt_tex >= 0 || mat->dtc_tex >= 0) {   /* KHR_materials_diffuse_transmission textures */
        float dt_rho;
        float dt = gj_mat_diffuse_transmission(mat, rec, sd->textures, sd->texels, sd->tri_uvs, sd->uplift, h->prim,
                                               h->u, h->v, lambda, &dt_rho);
        return gj_bsdf_setup_mrtd(rec, sd->metal_nk, lambda, rho, film_t, metallic, alpha, trans, dt, dt_rho, u_alpha);
    }
    return gj_bsdf_setup_mrt(rec, sd->metal_nk, lambda, rho, film_t, metallic, alpha, trans, u_alpha);
}

/* The BSDF of the hit: base colour uplifted at lambda, metallic-roughness, transmission, specular and
 * iridescence textures; ngf is the front-side geometric normal. */
GJ_FORCE_INLINE gj_bsdf gj_shade_bsdf_setup(const gj_scene_data *sd, const gj_shade_path *pt, const gj_shade_hit *h)
{
    __global const gj_gpu_material *mat = h->m;
    float lambda = pt->lambda;
    float rho;
    if (h->textured) {
        float c[3];
        float4 texc = h->texc;
        gj_uplift_lookup(sd->uplift, texc.x * mat->base_rgb[0], texc.y * mat->base_rgb[1], texc.z * mat->base_rgb[2], c);
        rho = gj_sigmoid_eval(c[0], c[1], c[2], lambda);
    } else {
        rho = gj_sigmoid_eval(h->base.x, h->base.y, h->base.z, lambda);
    }
    float film_t = gj_mat_film_t(mat, sd->textures, sd->texels, sd->tri_uvs, h->prim, h->u, h->v);
    float u_alpha = gj_rng_1d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_ALPHA));
    __global const gj_gpu_bsdf *rec = &sd->bsdfs[h->mat];
    gj_bsdf b = gj_shade_bsdf_setup_factors(sd, h, rec, lambda, rho, film_t, u_alpha);
    if (GJ_HAS_FEATURE(GJ_FEATURE_TEXTURES) && (mat->spec_tex >= 0 || mat->spec_color_tex >= 0)) {   /* KHR_materials_specular textures */
        float weight;
        float color = gj_mat_specular(mat, rec, sd->textures, sd->texels, sd->tri_uvs, sd->uplift, h->prim, h->u,
                                      h->v, lambda, &weight);
        gj_bsdf_specular(&b, rec, weight, color);
    }
    if (GJ_HAS_FEATURE(GJ_FEATURE_TEXTURES) && (mat->flags & GJ_MAT_LAYER_TEX)) {
        /* clearcoat / sheen textures (KHR_materials_clearcoat, KHR_materials_sheen) */
        float cc, cca, sh, shm, shr;
        gj_mat_layers(mat, sd->textures, sd->texels, sd->tri_uvs, sd->uplift, h->prim, h->u, h->v, lambda,
                      rec->cc_factor, rec->sheen_r, &cc, &cca, &sh, &shm, &shr);
        gj_bsdf_set_layers(&b, cc, cca, sh, shm, shr);
    }
    /* A surface inside a medium sees that medium outside (nested media; no NEE there); after the
     * specular colour, which sets the coat's index from the record's */
    if (pt->med_depth > 0)
        gj_bsdf_outside_index(&b, gj_shade_medium_index(sd, gj_get_med_stack(pt->ps, pt->med_depth - 1), lambda).x);
    return b;
}

/* Samples one lobe of the BSDF at the hit (bf: its frame at wo, gj_bsdf_frame_at of the shading normal
 * and ngf; ngf: front-side geometric normal) and updates the path: T (or stokes and w at a depolarizing vertex), sc->w, sc->wi,
 * sc->alive, sc->diffuse_vertex and the stored pdf for MIS: infinite (the next emitter or
 * environment hit takes the full weight) after a delta lobe, or where light sampling was not
 * done at this vertex (nee = 0, gj_shade_next_event). */
GJ_FORCE_INLINE void gj_shade_bsdf_bounce(const gj_scene_data *sd, gj_shade_path *pt, const gj_bsdf *bsdf,
                                          const gj_bsdf_frame *bf, float3 ngf, int nee, gj_shade_scatter *sc)
{
    float3 wo = -pt->dir;
    /* the first vertex that is not smooth only takes the camera net's joint pair (rng.h) */
    int joint = GJ_DIM_JOINT != 0u && !(pt->flags & GJ_PATH_JOINT_USED) && !gj_bsdf_has_smooth_only(bsdf);
    float2 ub = joint ? gj_rng_joint(pt->rng, gj_get_net(pt->ps)) : gj_rng_2d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_BSDF));
    if (joint) pt->flags |= GJ_PATH_JOINT_USED;
    gj_bsdf_sampled r = gj_bsdf_sample_framed(bsdf, bf, ngf, wo,
                                              gj_rng_1d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_LOBE)), ub.x, ub.y);
    sc->wi = r.wi;
    sc->alive = !(r.flags & GJ_BSDF_ABSORBED) && r.weight > 0.0f;
    if (!sc->alive) return;
    gj_slot ps = pt->ps;
    float w = sc->w;
#ifndef GJ_NO_POLARIZATION
    float3 cam_right = vload3(0, sd->fr->cam_right);
    if (r.flags & GJ_BSDF_DEPOLARIZING) {
        /* Diffuse base under the coat: T J_exit, the depolarizing rule, T <- J_enter. */
        int bare = r.flags & GJ_BSDF_BARE_BASE;
        if (bare) {
            if (!(pt->flags & GJ_PATH_DEPOLARIZED)) {
                gj_set_stokes(ps, pt->anchor / w);
                pt->flags |= GJ_PATH_DEPOLARIZED;
            } else {
                w *= pt->k_anchor;   /* w <- w ||T P(w_o)||^2 / 2 */
            }
            pt->flags |= GJ_PATH_T_IDENTITY;
        } else {
            float k_exit;   /* ||T J_exit P(wo)||^2 / 2 */
            float4 a = gj_projector_anchor(ps, pt->flags & GJ_PATH_DEPOLARIZED, 1.0f,
                                           gj_T_times_iface(ps, pt->flags, r.J), wo, cam_right, &k_exit);
            if (!(pt->flags & GJ_PATH_DEPOLARIZED)) {
                gj_set_stokes(ps, a);
                pt->flags |= GJ_PATH_DEPOLARIZED;
            } else {
                w *= k_exit;
            }
            gj_set_T(ps, gj_jones_iface_matrix(r.J_enter));
            pt->flags &= ~GJ_PATH_T_IDENTITY;
        }
    } else {
        gj_set_T(ps, gj_T_times_iface(ps, pt->flags, r.J));
        pt->flags &= ~GJ_PATH_T_IDENTITY;
    }
#else
    if (r.flags & GJ_BSDF_DEPOLARIZING) {
        if (!(r.flags & GJ_BSDF_BARE_BASE))
            w *= 0.25f * (cx_abs2(r.J.a_s) + cx_abs2(r.J.a_p)) * (cx_abs2(r.J_enter.a_s) + cx_abs2(r.J_enter.a_p));
        if (!(pt->flags & GJ_PATH_DEPOLARIZED)) {
            gj_set_stokes(ps, (float4)(1.0f, 0.0f, 0.0f, 0.0f));
            pt->flags |= GJ_PATH_DEPOLARIZED;
        }
    } else {
        w *= 0.5f * (cx_abs2(r.J.a_s) + cx_abs2(r.J.a_p));
    }
#endif
    w *= r.weight;
    sc->w = w;
    gj_set_pdf(ps, (r.flags & GJ_BSDF_DELTA) || !nee ? INFINITY : r.pdf);
    sc->diffuse_vertex = (r.flags & GJ_BSDF_DEPOLARIZING) != 0;
}

#endif
