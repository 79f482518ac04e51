/* What the shade stage knows of one path at the end of its segment, passed to each of its
 * steps (the headers of kernels/shade/, called in order by stages/shade.cl): the slot, the flags as they
 * will be stored, the depth, the ray, the sample so far, the random-number key and the
 * anchor of the hit; and the hit itself once it is set up (shade/surface.h). */
#ifndef GJ_SHADE_SHADE_PATH_H
#define GJ_SHADE_SHADE_PATH_H

#include "materials/material_gpu.h"
#include "render/jones_path.h"
#include "render/optics_gpu.h"
#include "sampling/rng.h"
#include "stages/kernel_args.h"

#define GJ_K0_PER_METRE(lambda_nm) (6.283185307f / ((lambda_nm) * 1e-9f))

typedef struct gj_shade_path {
    gj_slot ps;          /* the path's slot */
    uint flags;          /* GJ_PATH_*, EXTEND and CAMERA cleared, as they will be stored */
    int depth;           /* path segments traced, this one included */
    float3 dir, org;     /* the ray just traced (org: the vertex it left) */
    float lambda;
    float pdf_prev;      /* solid-angle pdf of the BSDF sample that made the ray (MIS); inf after a delta
                            or where the vertex did no light sampling (full weight) */
    float4 L;            /* the Stokes sample so far */
    gj_rng rng;
    int med_depth;       /* medium stack depth (0 where the scene has no media) */
    float4 anchor;       /* gj_vertex_anchor of light leaving the hit toward the previous vertex
                            (set where read: gj_shade_set_anchor) */
    float k_anchor;      /* its ||T P(d)||^2 / 2 */
} gj_shade_path;

typedef struct gj_shade_hit {
    int prim;            /* triangle (leaf order) */
    float u, v;          /* barycentrics of v1, v2 */
    float3 p;            /* the point */
    float3 ng;           /* unit geometric normal (front side) */
    int front;           /* the ray hit the front face */
    int mat;             /* material index */
    __global const gj_gpu_material *m;
    __global const gj_gpu_optics *opt;
    float4 base;         /* sigmoid coefficients of baseColorFactor, [3] its alpha */
    int textured;        /* a base-colour texture was sampled: texc */
    float4 texc;         /* the base-colour texel (sRGB decoded), 1 without a texture */
} gj_shade_hit;

/* pt->anchor and pt->k_anchor (gj_vertex_anchor: the ray direction d, P(d) = P(-d)), set only where a
 * step reads them (stages/shade.cl): a scattering point in a medium, the environment, an emitting
 * or unlit hit, a BSDF that can depolarize (gj_bsdf_may_depolarize) or the scalar transport; a
 * specular vertex (glass, metal) does not read them (~5% of gj_shade on PoCL). */
GJ_FORCE_INLINE void gj_shade_set_anchor(const gj_scene_data *sd, gj_shade_path *pt)
{
    pt->anchor = gj_vertex_anchor(pt->ps, pt->flags, pt->dir, vload3(0, sd->fr->cam_right), &pt->k_anchor);
}

/* Whether the hit's steps before the BSDF (unlit, emission: shade/unlit.h, shade/emission.h) read the anchor. */
GJ_FORCE_INLINE int gj_shade_hit_emits(const gj_shade_hit *h)
{
    return (h->m->flags & GJ_MAT_UNLIT) || (h->front && h->m->emit[3] > 0.0f);
}

/* The path ends here: write_samples takes its sample. */
GJ_INLINE void gj_shade_finish(gj_slot ps, uint flags)
{
    gj_set_flags(ps, (flags | GJ_PATH_DONE) & ~GJ_PATH_EXTEND);
}

/* The sample so far is stored and the path ends. */
GJ_INLINE void gj_shade_end(gj_shade_path *pt)
{
    gj_set_L(pt->ps, pt->L);
    gj_shade_finish(pt->ps, pt->flags);
}

#endif
