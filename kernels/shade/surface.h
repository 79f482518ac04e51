/* The hit of a path's segment (shade stage): its geometry and material, the base colour
 * (texture and COLOR_0 per hit), and the two kinds of surface a path passes without scattering:
 * an alpha-MASK cut-out and a sheet (a thin optical element, render/sheet.h). */
#ifndef GJ_SHADE_SURFACE_H
#define GJ_SHADE_SURFACE_H

#include "materials/material_textures.h"
#include "materials/texture.h"
#include "materials/vertex_color.h"
#include "render/kernel_features.h"
#include "render/sheet.h"
#include "shade/shade_path.h"

/* Position, geometric normal, side and material of the hit, and its base colour. */
GJ_FORCE_INLINE void gj_shade_hit_setup(const gj_scene_data *sd, const gj_shade_path *pt, int prim, gj_shade_hit *h)
{
    float u = gj_get_hit_u(pt->ps), v = gj_get_hit_v(pt->ps);
    h->prim = prim;
    h->u = u;
    h->v = v;
    __global const float4 *tris = sd->tris;
    float3 v0 = tris[3 * prim].xyz, v1 = tris[3 * prim + 1].xyz, v2 = tris[3 * prim + 2].xyz;
    h->p = (1.0f - u - v) * v0 + u * v1 + v * v2;
    h->ng = normalize(cross(v1 - v0, v2 - v0));
    h->front = dot(h->ng, pt->dir) < 0.0f;
    h->mat = sd->tri_mat[prim];
    h->m = &sd->mats[h->mat];
    h->opt = &sd->optics[h->mat];
    __global const gj_gpu_material *mat = h->m;
    h->base = vload4(0, mat->base);
    h->textured = GJ_HAS_FEATURE(GJ_FEATURE_TEXTURES) && mat->base_tex >= 0;
    h->texc = (float4)(1.0f);
    if (h->textured) {
        __global const float2 *tri_uvs = sd->tri_uvs;
        float2 t0 = tri_uvs[6 * prim + mat->base_texcoord * 3 + 0];
        float2 t1 = tri_uvs[6 * prim + mat->base_texcoord * 3 + 1];
        float2 t2 = tri_uvs[6 * prim + mat->base_texcoord * 3 + 2];
        float2 uv = (1.0f - u - v) * t0 + u * t1 + v * t2;
        float2 uvx = (float2)(mat->tex_xf[0] * uv.x + mat->tex_xf[1] * uv.y + mat->tex_xf[2],
                              mat->tex_xf[3] * uv.x + mat->tex_xf[4] * uv.y + mat->tex_xf[5]);
        h->texc = gj_tex_sample_srgb(sd->texels, sd->textures[mat->base_tex], uvx);
    }
    if (GJ_HAS_FEATURE(GJ_FEATURE_TEXTURES) && (mat->flags & GJ_MAT_VERTEX_COLOR)) {   /* COLOR_0 x baseColor (materials/vertex_color.h) */
        h->texc *= gj_vertex_color(sd->tri_colors, prim, u, v);
        h->textured = 1;
    }
}

/* The interpolated vertex normal (unit) on the side of g, g itself where it vanishes. */
GJ_FORCE_INLINE float3 gj_shade_normal(const gj_scene_data *sd, const gj_shade_hit *h, float3 g)
{
    __global const float4 *tn = sd->tri_normals;
    float3 n0 = tn[3 * h->prim].xyz, n1 = tn[3 * h->prim + 1].xyz, n2 = tn[3 * h->prim + 2].xyz;
    float3 n = (1.0f - h->u - h->v) * n0 + h->u * n1 + h->v * n2;
    float nl = length(n);
    n = nl > 0.0f ? n / nl : g;
    if (dot(n, g) < 0.0f) n = -n;
    return n;
}

/* Alpha MASK: a hit cut out by the material's alpha is no path vertex; the ray goes on
 * unchanged from the hit. alphaMode BLEND: stochastic transparency (Enderton et al. 2010):
 * the surface is there with probability alpha, else the ray goes on (an unbiased estimate of
 * alpha x surface + (1 - alpha) x what lies behind, glTF 2.0 s. 3.9.4's blend; shadow rays
 * take its expectation, stages/shadow.cl). Returns 1 (and continues the path) when passed. */
GJ_FORCE_INLINE int gj_shade_cut_out(gj_shade_path *pt, const gj_shade_hit *h)
{
    float alpha = h->base.w * (h->textured ? h->texc.w : 1.0f);
    int pass = (h->m->flags & GJ_MAT_ALPHA_MASK) && alpha < h->m->alpha_cutoff;
    if (h->m->flags & GJ_MAT_ALPHA_BLEND)
        pass = gj_rng_1d(pt->rng, gj_blend_dim(pt->depth, h->prim)) >= alpha;
    if (!pass) return 0;
    gj_set_org(pt->ps, h->p);
    gj_set_depth(pt->ps, pt->depth - 1);
    gj_set_flags(pt->ps, pt->flags | GJ_PATH_EXTEND);
    return 1;
}

/* A sheet: T <- T J(-dir), the ray goes on straight from the hit; a path vertex without
 * scattering (the last scattering vertex and the BSDF pdf are kept for MIS). */
GJ_FORCE_INLINE void gj_shade_sheet(const gj_scene_data *sd, gj_shade_path *pt, const gj_shade_hit *h)
{
    if (sd->fr->max_depth >= 0 && pt->depth >= sd->fr->max_depth) {
        gj_shade_finish(pt->ps, pt->flags);
        return;
    }
#ifndef GJ_NO_POLARIZATION
    gj_T_mul(pt->ps, pt->flags, gj_sheet_jones(h->opt, -pt->dir, h->ng, pt->lambda));
    pt->flags &= ~GJ_PATH_T_IDENTITY;
#else
    gj_set_w(pt->ps, gj_get_w(pt->ps) * gj_sheet_unpolarized(h->opt));
#endif
    gj_set_org(pt->ps, h->p);
    gj_set_flags(pt->ps, pt->flags | GJ_PATH_EXTEND);
}

/* Whether the path scatters at the hit: not past max_depth, and not at the back face of a
 * one-sided emitter. glTF's `doubleSided: false` is back-face culling, a rasterizer's
 * visibility rule; a path tracer does not cull (the face blocks light either way), so the
 * back face of an opaque material is the same material seen from that side (the BSDF
 * takes its side from wo, materials/bsdf.h). An emissive one-sided material is a one-sided
 * area light: it emits from its front face only (shade/emission.h) and its back face is
 * black (the benchmark's area emitters, ../shared/bench/SCENES.md). docs/scenes.md. */
GJ_INLINE int gj_shade_scatters(const gj_scene_data *sd, const gj_shade_path *pt, const gj_shade_hit *h)
{
    if (!h->front && (h->m->flags & (GJ_MAT_EMISSIVE | GJ_MAT_DOUBLE_SIDED)) == GJ_MAT_EMISSIVE &&
        !(h->opt->flags & GJ_OPT_MEDIUM) && !(sd->bsdfs[h->mat].transmission > 0.0f))
        return 0;   /* (glass and medium boundaries: their back face is their inside) */
    return !(sd->fr->max_depth >= 0 && pt->depth >= sd->fr->max_depth);
}

#endif
