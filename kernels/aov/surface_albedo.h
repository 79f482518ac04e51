/* A surface's albedo for denoisers (OpenImageDenoise's conventions, its API documentation,
 * "RT" filter, "Albedos"): the approximate colour of the surface, independent of the
 * illumination and the view, in [0, 1] linear Rec.709, with its perfect specular (delta)
 * part split off so that the AOV stage can follow it to the next surface.
 *
 * The glTF mix of materials/bsdf.h (conductor with probability metallic, glass with
 * (1 - metallic) transmission, else the coated diffuse) is blended, not sampled:
 *   - coated diffuse: the base colour (factor x texture); the clear coat is ignored (OIDN:
 *     "non-absorbing clear coat layers can be simply ignored");
 *   - conductor: its reflectance at normal incidence F0 (OIDN: "the reflectivity at normal
 *     incidence"): the base colour for glTF metals (the edge-tinted Gulbrandsen 2014 model
 *     reflects the base colour at normal incidence), the colour under D65 of
 *     ((n-1)^2 + k^2) / ((n+1)^2 + k^2) for GJPT_materials_conductor (host/device/aov_materials.c);
 *   - glass: 1 when rough (OIDN: "either 1 or ..."); when smooth it is delta.
 * A smooth (alpha < GJ_BSDF_SMOOTH_ALPHA) conductor or glass component is the delta part:
 * its probability p_delta, of which p_metal is the conductor's. Iridescence and emission are
 * ignored. The base colour is factor x texture x COLOR_0 (as the shade stage has it); an unlit
 * material (KHR_materials_unlit) has that colour as its albedo, all of it non-delta (OIDN: the
 * albedo of an emitter-like surface is its colour). alphaMode BLEND is aov_trace.h's. */
#ifndef GJ_AOV_SURFACE_ALBEDO_H
#define GJ_AOV_SURFACE_ALBEDO_H

#include "materials/bsdf.h"
#include "materials/material_textures.h"
#include "stages/kernel_args.h"

typedef struct gj_aov_albedo {
    float3 diffuse;   /* the non-delta components' albedo, weighted by their probabilities */
    float3 f0;        /* the conductor's F0 (the weight of a delta reflection off it) */
    float p_delta;    /* probability of the smooth (delta) components */
    float p_metal;    /* of which the smooth conductor's */
} gj_aov_albedo;

/* The albedo of material m at barycentrics (u, v) of prim; f0_table: the conductors' F0 per
 * material (.w = 1: use it, 0: the glTF metal, F0 = base colour). */
GJ_INLINE gj_aov_albedo gj_aov_surface_albedo(const gj_scene_data *sd, __global const float4 *f0_table, int m,
                                              int prim, float u, float v)
{
    __global const gj_gpu_material *mat = &sd->mats[m];
    __global const gj_gpu_bsdf *rec = &sd->bsdfs[m];
    float3 base = vload3(0, mat->base_rgb);
    if (mat->base_tex >= 0) {
        float2 uv = gj_tex_uv(sd->tri_uvs, prim, mat->base_texcoord, mat->tex_xf, u, v);
        base *= gj_tex_sample_srgb(sd->texels, sd->textures[mat->base_tex], uv).xyz;
    }
    if (mat->flags & GJ_MAT_VERTEX_COLOR) base *= gj_vertex_color(sd->tri_colors, prim, u, v).xyz;   /* COLOR_0 */
    base = clamp(base, 0.0f, 1.0f);
    gj_aov_albedo a;
    if (mat->flags & GJ_MAT_UNLIT) {   /* KHR_materials_unlit: its colour is what the camera sees (shade/unlit.h) */
        a.diffuse = base;
        a.f0 = (float3)(0.0f);
        a.p_delta = a.p_metal = 0.0f;
        return a;
    }
    float metallic = rec->metallic, alpha = rec->alpha;
    if (mat->mr_tex >= 0) {   /* as gj_shade_bsdf_setup: B scales metallic, G roughness */
        float2 mr = gj_mat_mr_texel(mat, sd->textures, sd->texels, sd->tri_uvs, prim, u, v);
        metallic *= mr.x;
        alpha = gj_ggx_alpha(mat->roughness * mr.y);
    }
    float4 f0t = f0_table[m];
    a.f0 = f0t.w > 0.0f ? f0t.xyz : base;
    float pm = clamp(metallic, 0.0f, 1.0f);
    float pt = (1.0f - pm) * rec->transmission;
    float pd = fmax(1.0f - pm - pt, 0.0f);
    int smooth = alpha < GJ_BSDF_SMOOTH_ALPHA;
    a.diffuse = pd * base;
    if (!smooth) a.diffuse += pm * a.f0 + (float3)(pt);
    a.p_delta = smooth ? pm + pt : 0.0f;
    a.p_metal = smooth ? pm : 0.0f;
    return a;
}

#endif
