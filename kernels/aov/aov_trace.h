/* One camera sample of the AOV stage: the camera ray traced with the closest-hit
 * traversal, through alpha-MASK cut-outs as the path tracer does (no vertex there), and through
 * alphaMode BLEND surfaces with probability 1 - alpha (the path tracer's stochastic transparency):
 *   - first hit (the first surface that is not cut out, sheets and glass included): its
 *     world position, its distance to the camera, its material index;
 *   - albedo and normal for denoisers, OpenImageDenoise's convention for perfect specular
 *     surfaces (its API documentation, "RT" filter: "follow perfect specular (delta) paths
 *     and store features for the first diffuse or glossy surface hit instead"): a smooth
 *     conductor reflects with weight F0, a smooth dielectric (glass, a medium's boundary)
 *     reflects or refracts with the unpolarized Fresnel probability at its index at 550 nm
 *     (weight 1: the mean over the samples is OIDN's "Fresnel blend of the reflected and
 *     transmitted albedos"), a sheet (a thin optical element) lets the ray through with
 *     its unpolarized transmittance; at most GJ_AOV_MAX_DELTA delta vertices (what is left
 *     beyond adds 0). The normal is the shading normal turned toward the ray, blended by
 *     the probability of each vertex's non-delta part. The environment has albedo 0 and
 *     normal 0 (OIDN's "no surface"). A back face is the same material seen from its side
 *     (doubleSided is not a culling rule here: shade/surface.h gj_shade_scatters), but
 *     the back face of a one-sided emitter, which the path tracer renders black, has
 *     albedo 0 and its normal. */
#ifndef GJ_AOV_AOV_TRACE_H
#define GJ_AOV_AOV_TRACE_H

#include "aov/aov_layout.h"
#include "aov/surface_albedo.h"
#include "geometry/bvh_traverse.h"
#include "render/sheet.h"
#include "sampling/rng.h"

/* The AOV stage's random numbers: a dimension block of their own, far beyond the path's
 * (rng.h: GJ_DIM_VERTEX0 + 8 per vertex), two per delta vertex. */
#define GJ_DIM_AOV 0x40000000u
#define GJ_DIM_AOV_BLEND (GJ_DIM_AOV + 0x100000u)   /* the BLEND decisions: 64 per segment */

/* Wavelength (nm) at which a dielectric's index is taken. */
#define GJ_AOV_LAMBDA 550.0f

/* The sums over a pixel's samples (kernels/aov/aov_layout.h), added to by each sample directly
 * (no per-sample copy is live across the traversals: GPU registers). */
typedef struct gj_aov_sums {
    float3 albedo, normal, position;
    float depth, hits;
    int material;  /* of the pixel's centre ray, -1: none */
} gj_aov_sums;

/* The interpolated vertex normal of prim at (u, v), unit, on the side of the geometric normal
 * ng; ng where it vanishes. */
GJ_INLINE float3 gj_aov_shading_normal(const gj_scene_data *sd, int prim, float u, float v, float3 ng)
{
    __global const float4 *tn = sd->tri_normals;
    float3 n = (1.0f - u - v) * tn[3 * prim].xyz + u * tn[3 * prim + 1].xyz + v * tn[3 * prim + 2].xyz;
    float l = length(n);
    n = l > 0.0f ? n / l : ng;
    return dot(n, ng) < 0.0f ? -n : n;
}

/* The closest surface along (org, dir) from tmin that is not cut out by its alpha MASK. */
GJ_INLINE int gj_aov_closest_surface(const gj_scene_data *sd, float3 org, float3 dir, float tmin, gj_hit *h)
{
    for (int k = 0; k < GJ_AOV_MAX_SEGMENTS; k++) {
        if (!gj_bvh_closest(sd->nodes, sd->fr->bvh_extent, org, dir, tmin, INFINITY, h)) return 0;
        int m = sd->tri_mat[h->prim];
        if (!gj_mat_cut_out(&sd->mats[m], sd->textures, sd->texels, sd->tri_uvs, sd->tri_colors, h->prim, h->u, h->v)) return 1;
        tmin = h->t + sd->fr->ray_eps;
    }
    return 0;
}

/* gj_aov_closest_surface, and alphaMode BLEND as the path tracer has it (shade/surface.h: stochastic
 * transparency): a BLEND surface is there with probability alpha, else the ray goes on through it (no
 * vertex), so the mean over a pixel's samples is the coverage-weighted mix the camera sees. Segment seg
 * of the sample's chain; random numbers from its own block (GJ_DIM_AOV_BLEND). */
GJ_INLINE int gj_aov_visible_surface(const gj_scene_data *sd, gj_rng rng, int seg, float3 org, float3 dir, float tmin,
                                     gj_hit *h)
{
    for (int k = 0; k < GJ_AOV_MAX_SEGMENTS; k++) {
        if (!gj_aov_closest_surface(sd, org, dir, tmin, h)) return 0;
        __global const gj_gpu_material *mat = &sd->mats[sd->tri_mat[h->prim]];
        if (!(mat->flags & GJ_MAT_ALPHA_BLEND)) return 1;
        float a = gj_mat_alpha(mat, sd->textures, sd->texels, sd->tri_uvs, sd->tri_colors, h->prim, h->u, h->v);
        if (gj_rng_1d(rng, GJ_DIM_AOV_BLEND + 64u * (uint)seg + (uint)k) < a) return 1;
        tmin = h->t + sd->fr->ray_eps;
    }
    return 0;
}

/* The mirror direction of dir about n, or about ng when it would leave below the surface
 * (n and ng both on the side the ray came from). */
GJ_INLINE float3 gj_aov_reflect(float3 dir, float3 n, float3 ng)
{
    float3 r = dir - 2.0f * dot(dir, n) * n;
    return dot(r, ng) > 0.0f ? r : dir - 2.0f * dot(dir, ng) * ng;
}

/* Adds the sample along (org, dir) to the sums; centre: the pixel's centre ray, which only
 * sets the material index. */
GJ_INLINE void gj_aov_trace(const gj_scene_data *sd, __global const float4 *f0_table, gj_rng rng, float3 org,
                            float3 dir, int centre, gj_aov_sums *acc)
{
    float3 albedo = (float3)(0.0f);
    float3 cam = org;
    float3 thr = (float3)(1.0f);   /* the weight of the delta chain so far */
    float mass = 1.0f;             /* its probability */
    float tmin = 0.0f;             /* camera rays start at the lens (intersect.cl) */
    int n_delta = 0, seg_first = 1;
    for (int seg = 0; seg < GJ_AOV_MAX_SEGMENTS; seg++) {
        gj_hit h;
        /* the environment adds 0; the pixel's centre ray (its material index) takes BLEND surfaces as there */
        if (!(centre ? gj_aov_closest_surface(sd, org, dir, tmin, &h)
                     : gj_aov_visible_surface(sd, rng, seg, org, dir, tmin, &h)))
            break;
        int prim = h.prim, m = sd->tri_mat[prim];
        __global const float4 *tris = sd->tris;
        float3 v0 = tris[3 * prim].xyz, v1 = tris[3 * prim + 1].xyz, v2 = tris[3 * prim + 2].xyz;
        float3 p = (1.0f - h.u - h.v) * v0 + h.u * v1 + h.v * v2;
        float3 ng = normalize(cross(v1 - v0, v2 - v0));
        int front = dot(ng, dir) < 0.0f;
        if (seg_first) {   /* the first hit */
            if (centre) {
                acc->material = m;
                return;
            }
            seg_first = 0;
            acc->position += p;
            acc->depth += length(p - cam);
            acc->hits += 1.0f;
        }
        float3 ngf = front ? ng : -ng;   /* both toward the side the ray came from */
        float3 nf = gj_aov_shading_normal(sd, prim, h.u, h.v, ng);
        if (!front) nf = -nf;
        __global const gj_gpu_optics *opt = &sd->optics[m];
        org = p;
        tmin = sd->fr->ray_eps;
        if (opt->flags & GJ_OPT_SHEET) {   /* straight on, filtered */
            thr *= gj_sheet_unpolarized(opt);
            if (++n_delta > GJ_AOV_MAX_DELTA) break;
            continue;
        }
        int boundary = opt->flags & GJ_OPT_MEDIUM;
        __global const gj_gpu_bsdf *rec = &sd->bsdfs[m];
        if (!front && (sd->mats[m].flags & (GJ_MAT_EMISSIVE | GJ_MAT_DOUBLE_SIDED)) == GJ_MAT_EMISSIVE && !boundary &&
            !(rec->transmission > 0.0f)) {
            acc->normal += mass * nf;   /* a one-sided emitter's back face: black (shade/surface.h) */
            break;
        }
        gj_aov_albedo a;
        if (boundary) {   /* a smooth dielectric with the medium's index */
            a.diffuse = (float3)(0.0f);
            a.f0 = (float3)(1.0f);
            a.p_delta = 1.0f;
            a.p_metal = 0.0f;
        } else {
            a = gj_aov_surface_albedo(sd, f0_table, m, prim, h.u, h.v);
        }
        albedo += thr * a.diffuse;
        acc->normal += mass * (1.0f - a.p_delta) * nf;
        if (!(a.p_delta > 0.0f) || ++n_delta > GJ_AOV_MAX_DELTA) break;
        float2 uu = gj_rng_2d(rng, GJ_DIM_AOV + 2u * (uint)seg);
        mass *= a.p_delta;
        if (uu.x * a.p_delta < a.p_metal) {   /* the smooth conductor */
            thr *= a.p_delta * a.f0;
            dir = gj_aov_reflect(dir, nf, ngf);
            continue;
        }
        thr *= a.p_delta;
        /* The smooth dielectric: outside index 1, inside n (materials/bsdf.h: no nesting). */
        float n = gj_bsdf_ior(rec->ior_model, rec->ior_coef, GJ_AOV_LAMBDA);
        float eta = front ? 1.0f / n : n;   /* n_i / n_t */
        float cos_i = fmin(-dot(dir, nf), 1.0f);
        float sin2_t = eta * eta * fmax(1.0f - cos_i * cos_i, 0.0f);
        float pr = 1.0f;   /* total internal reflection */
        if (sin2_t < 1.0f)
            pr = gj_fresnel_unpolarized(gj_fresnel_interface(cx_real(front ? 1.0f : n), cx_real(front ? n : 1.0f),
                                                             cos_i));
        if (uu.y < pr) {
            dir = gj_aov_reflect(dir, nf, ngf);
        } else {
            float cos_t = sqrt(1.0f - sin2_t);
            float3 t = normalize(eta * dir + (eta * cos_i - cos_t) * nf);
            dir = dot(t, ngf) < 0.0f ? t : dir;   /* refracted to the other side, else straight on */
        }
    }
    acc->albedo += clamp(albedo, 0.0f, 1.0f);
}

#endif
