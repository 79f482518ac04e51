/* Media in the shade stage (render/optics_gpu.h):
 *  - a segment inside a medium applies T <- T gj_medium_segment(medium, -dir, ...) (the
 *    light travels along -dir) before anything else at its end, with KHR_materials_volume
 *    attenuation as an amplitude factor;
 *  - a scattering medium samples a free flight on the segment (media/scatter.h);
 *  - a medium mesh's surface is a smooth dielectric (render/medium_boundary.h) between the
 *    medium the path is in and the one across; a refraction pushes (front face) or pops
 *    (back face) the path's medium stack, kept by priority (render/medium_stack.h: nested
 *    and overlapping media; a false interface is passed without a vertex). An index-matched
 *    true interface (media/scatter.h) is no interface either: the path crosses it straight,
 *    unchanged, and like a sheet keeps the last scattering vertex's pdf for MIS (shadow rays
 *    cross it too, stages/shadow.cl). */
#ifndef GJ_SHADE_MEDIUM_H
#define GJ_SHADE_MEDIUM_H

#include "media/scatter.h"
#include "media/transfer.h"
#include "optics/media.h"
#include "render/medium_boundary.h"
#include "render/medium_stack.h"
#if defined(GJ_DOUBLE_REFRACTION) && !defined(GJ_NO_POLARIZATION)
#include "shade/crystal_boundary.h"
#endif
#include "shade/jones_update.h"
#include "shade/surface.h"
#include "spectral/uplift.h"

/* What a scattering step leaves for Russian roulette and the next segment. */
typedef struct gj_shade_scatter {
    float w;             /* the path weight after the vertex */
    float3 wi;           /* the next ray's direction */
    int alive;           /* the path goes on */
    int diffuse_vertex;  /* the diffuse (depolarizing) lobe was sampled */
} gj_shade_scatter;

/* The medium on top of the path's stack (an optics index), -1 outside every medium. */
GJ_INLINE int gj_shade_medium_top(const gj_shade_path *pt)
{
    return pt->med_depth > 0 ? gj_get_med_stack(pt->ps, pt->med_depth - 1) : -1;
}

/* A medium whose segment matrix (optics/media.h gj_medium_segment) is the transverse projector
 * P(w) alone: of kind PRINCIPAL, one index on all three axes (the same dispersion model and
 * coefficients, so every n_k - n_0 is exactly 0), lossless (kappa_k = 0), without optical
 * activity and circular dichroism. Gamma's anisotropic part is then zero, the common phase is
 * dropped, and gj_medium_segment's closed form returns P exactly, so the segment is P(w) with
 * its KHR attenuation (gj_medium_amplitude) and no GJM: the glass of a KHR_materials_volume
 * mesh. On PoCL the general closed form is ~3000 instructions a segment (13% of gj_shade's on
 * bench/make_glass_metal_scenes.py's glass_metal, callgrind) and its 17 KB of code a seventh
 * of the stage's instruction-cache misses. */
GJ_INLINE int gj_shade_medium_plain(__global const gj_medium_desc *md)
{
    if (md->kind != GJ_MEDIUM_PRINCIPAL || md->rot_power != 0.0f || md->circ_dichroism != 0.0f) return 0;
    if (md->kappa[0] != 0.0f || md->kappa[1] != 0.0f || md->kappa[2] != 0.0f) return 0;
    for (int k = 1; k < 3; k++) {
        if (md->model[k] != md->model[0]) return 0;
        for (int j = 0; j < 6; j++)
            if (md->coef[k][j] != md->coef[0][j]) return 0;
    }
    return 1;
}

/* The segment just traced crossed the medium on top of the path's stack. A scattering
 * medium samples a free flight (pdf sigma_s exp(-sigma_s t), media/scatter.h): when it ends
 * before the hit, the segment stops there and the distance is returned (the caller makes
 * the scattering vertex, shade/scatter_vertex.h); otherwise -1. */
GJ_FORCE_INLINE float gj_shade_medium_segment(const gj_scene_data *sd, gj_shade_path *pt, int prim)
{
    if (!(pt->med_depth > 0 && prim >= 0)) return -1.0f;
    __global const gj_gpu_optics *mo = &sd->optics[gj_get_med_stack(pt->ps, pt->med_depth - 1)];
    float lambda = pt->lambda;
    float len = gj_get_hit_t(pt->ps);
    float t_s = -1.0f;
    float sigma_s = gj_medium_sigma_s(&sd->media[mo->medium], lambda);
    if (sigma_s > 0.0f) {
        float t = gj_flight_distance(sigma_s, gj_rng_1d(pt->rng, GJ_DIM_FLIGHT(pt->depth)));
        if (t < len) len = t_s = t;
    }
#if defined(GJ_DOUBLE_REFRACTION) && !defined(GJ_NO_POLARIZATION)
    if (pt->flags & GJ_PATH_MODE) {   /* one crystal mode: no phase matters, only the (mean) absorption */
        gj_set_w(pt->ps, gj_get_w(pt->ps) * gj_medium_transfer_scalar(mo, sd->media, lambda, len, 0));
        return t_s;
    }
#endif
#ifndef GJ_NO_POLARIZATION
    __global const gj_medium_desc *md = &sd->media[mo->medium];
    if (gj_shade_medium_plain(md))   /* a P(-dir): T's rank-1 update (shade/jones_update.h) */
        gj_T_times_projector(pt->ps, pt->flags, -pt->dir, gj_medium_amplitude(mo, md, lambda, len, 0));
    else
        gj_T_mul(pt->ps, pt->flags, gj_medium_transfer(mo, sd->media, -pt->dir, lambda, len, 0));
    pt->flags &= ~GJ_PATH_T_IDENTITY;
#else
    gj_set_w(pt->ps, gj_get_w(pt->ps) * gj_medium_transfer_scalar(mo, sd->media, lambda, len, 0));
#endif
    return t_s;
}

/* Mean index of the medium of material `m`, vacuum for -1. */
GJ_INLINE float2 gj_shade_medium_index(const gj_scene_data *sd, int m, float lambda)
{
    return m >= 0 ? gj_medium_mean_index(&sd->media[sd->optics[m].medium], lambda) : (float2)(1.0f, 0.0f);
}

/* A false interface of nested media (render/medium_stack.h: entering a medium below one of
 * higher priority, leaving one that is not the one the path is in, or between two entries of
 * one material): no path vertex, the ray goes on straight from the hit (as through a
 * cut-out) and only the stack changes. Returns 1 (and continues the path) there. */
GJ_FORCE_INLINE int gj_shade_medium_false_interface(const gj_scene_data *sd, gj_shade_path *pt, const gj_shade_hit *h)
{
    int inside, across;
    if (gj_medium_interface(pt->ps, sd->optics, pt->med_depth, h->mat, h->front, &inside, &across)) return 0;
    gj_set_med_depth(pt->ps, gj_medium_stack_cross(pt->ps, sd->optics, pt->med_depth, h->mat, h->front));
    gj_set_org(pt->ps, h->p);
    gj_set_depth(pt->ps, pt->depth - 1);
    gj_set_flags(pt->ps, pt->flags | GJ_PATH_EXTEND);
    return 1;
}

/* A medium's boundary (a true interface): smooth dielectric between the medium the path is in (n_a) and the one
 * across the surface (n_b); ng is the geometric normal on the ray's side. */
GJ_FORCE_INLINE void gj_shade_medium_boundary(const gj_scene_data *sd, gj_shade_path *pt, const gj_shade_hit *h, float3 ng,
                                        gj_shade_scatter *sc)
{
    int here = h->mat, med_depth = pt->med_depth;
    int inside, across;   /* a true interface (gj_shade_medium_false_interface passed the others) */
    gj_medium_interface(pt->ps, sd->optics, med_depth, here, h->front, &inside, &across);
    float2 n_a = gj_shade_medium_index(sd, inside, pt->lambda);
    float2 n_b = gj_shade_medium_index(sd, across, pt->lambda);
    int matched = gj_index_matched(n_a, n_b);
#if defined(GJ_DOUBLE_REFRACTION) && defined(GJ_CRYSTAL_PAIR) && !defined(GJ_NO_POLARIZATION)
    /* two crystals with double refraction in contact (a Wollaston prism: one mean index) still
     * split the modes (shade/crystal_boundary.h) */
    if (inside >= 0 && across >= 0 && (sd->optics[inside].flags & GJ_OPT_DOUBLE_REFRACTION) &&
        (sd->optics[across].flags & GJ_OPT_DOUBLE_REFRACTION))
        matched = 0;
#endif
    if (matched) {   /* no interface: straight on, pdf and vtx kept */
        sc->wi = pt->dir;
        med_depth = gj_medium_stack_cross(pt->ps, sd->optics, med_depth, here, h->front);
        gj_set_med_depth(pt->ps, med_depth);
        pt->med_depth = med_depth;
        return;
    }
    float3 nb = gj_shade_normal(sd, h, ng);
    if (dot(nb, pt->dir) >= -1e-4f) nb = ng;
    cmat3 Tcur;
    float wt;
#ifndef GJ_NO_POLARIZATION
    int t_id = pt->flags & GJ_PATH_T_IDENTITY;
    /* Tcur is always set (the identity where t_id; not read then) and passed by address
     * with a flag, never as `t_id ? 0 : &Tcur`: the select of the pointer kept it in memory,
     * and a Tcur left unset where t_id cost registers (sm_90, make occupancy: gj_shade 212
     * registers and 72 bytes of stack before; 221 and 16 with the flag alone; 168 and 16). */
    Tcur = gj_T_load(pt->ps, pt->flags);
#else
    int t_id = 1;
#endif
    int crossed = -2;
#if defined(GJ_DOUBLE_REFRACTION) && !defined(GJ_NO_POLARIZATION)
    cmat3 J;   /* a crystal's event: the full matrix */
    crossed = gj_shade_crystal_boundary(sd, pt, inside, across, nb, !t_id, &Tcur, &sc->wi, &J, &wt);
    if (crossed == -1) {
        sc->alive = 0;
        return;
    }
    int crystal = crossed != -2;
    if (crossed == -2) pt->flags &= ~(GJ_PATH_MODE | GJ_PATH_MODE_E);   /* the mean-index boundary and GJM */
#endif
    /* the smooth dielectric's J by its factors: the event's choice and T J without a 3x3 complex product */
    gj_jones_iface Ji;
    if (crossed == -2)
        crossed = gj_dielectric_boundary_iface(pt->dir, nb, n_a, n_b,
                                               gj_rng_1d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_LOBE)), !t_id, &Tcur,
                                               &sc->wi, &Ji, &wt);
    sc->alive = crossed ? dot(sc->wi, ng) < 0.0f : dot(sc->wi, ng) > 0.0f;
    if (!sc->alive) return;
#ifndef GJ_NO_POLARIZATION
#if defined(GJ_DOUBLE_REFRACTION)
    if (crystal)
        gj_set_T(pt->ps, t_id ? J : cm3_mul(Tcur, J));
    else
#endif
        gj_set_T(pt->ps, gj_T_times_iface(pt->ps, pt->flags, Ji));
    pt->flags &= ~GJ_PATH_T_IDENTITY;
#endif
    sc->w *= wt;
    if (crossed) {
        med_depth = gj_medium_stack_cross(pt->ps, sd->optics, med_depth, here, h->front);
        gj_set_med_depth(pt->ps, med_depth);
        pt->med_depth = med_depth;
    }
    gj_set_pdf(pt->ps, INFINITY);
}

#endif
