/* Per-hit material inputs from the glTF metallicRoughnessTexture and emissiveTexture
 * (gj_gpu_material, material_gpu.h); the base colour is sampled in shade.cl.
 *
 *  - metallic = metallicFactor * B, roughness = roughnessFactor * G of the linear
 *    metallic-roughness texel (glTF 2.0 s. 3.9.2), alpha = gj_ggx_alpha(roughness)
 *    as the untextured record (materials/bsdf_gpu.h, host/device/bsdfs.c);
 *  - emission: rgb = emissiveFactor * strength * (sRGB-decoded texel), the spectrum
 *    Mitsuba's d65 emitter of that rgb (gj_uplift_emission, the per-hit form of
 *    what the host computes once for an untextured emitter: gj_emission_params). */
#ifndef GJ_MATERIALS_MATERIAL_TEXTURES_H
#define GJ_MATERIALS_MATERIAL_TEXTURES_H

#include "compat.h"
#include "materials/bsdf_gpu.h"
#include "materials/material_gpu.h"
#include "materials/texture.h"
#include "spectral/uplift.h"

/* The (B, G) texel of the metallic-roughness texture at barycentrics (u, v) of prim
 * (the material must have mr_tex >= 0): .x scales metallic, .y roughness. */
GJ_INLINE float2 gj_mat_mr_texel(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                                     __global const uchar4 *texels, __global const float2 *tri_uvs, int prim,
                                     float u, float v)
{
    float2 uv = gj_tex_uv(tri_uvs, prim, mat->mr_texcoord, mat->mr_xf, u, v);
    float4 t = gj_tex_sample_linear(texels, textures[mat->mr_tex], uv);
    return (float2)(t.z, t.y);
}

/* Alpha MASK (glTF 2.0 s. 3.9.4): 1 when the hit at barycentrics (u, v) of prim is cut
 * out (baseColorFactor.a times the base-colour texture's alpha below alphaCutoff), so
 * rays (camera, extension and shadow alike) go on through it. */
GJ_INLINE int gj_mat_cut_out(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                                 __global const uchar4 *texels, __global const float2 *tri_uvs, int prim, float u,
                                 float v)
{
    if (!(mat->flags & GJ_MAT_ALPHA_MASK)) return 0;
    float a = mat->base[3];
    if (mat->base_tex >= 0) {
        float2 uv = gj_tex_uv(tri_uvs, prim, mat->base_texcoord, mat->tex_xf, u, v);
        a *= gj_tex_sample_srgb(texels, textures[mat->base_tex], uv).w;
    }
    return a < mat->alpha_cutoff;
}

/* The film thickness parameter t in [0, 1] of KHR_materials_iridescence at barycentrics
 * (u, v) of prim: the G channel of iridescenceThicknessTexture (linear), so that the
 * thickness is mix(thicknessMinimum, thicknessMaximum, t); 1 (the maximum) without one. */
GJ_INLINE float gj_mat_film_t(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                                  __global const uchar4 *texels, __global const float2 *tri_uvs, int prim, float u,
                                  float v)
{
    if (mat->irid_tex < 0) return 1.0f;
    float2 uv = gj_tex_uv(tri_uvs, prim, mat->irid_texcoord, mat->irid_xf, u, v);
    return gj_tex_sample_linear(texels, textures[mat->irid_tex], uv).y;
}

/* KHR_materials_clearcoat / KHR_materials_sheen per hit (material flag GJ_MAT_LAYER_TEX): the
 * factors of the BSDF record times the textures (clearcoatTexture R, clearcoatRoughnessTexture G,
 * sheenColorTexture sRGB RGB, sheenRoughnessTexture A; glTF's channels), the sheen colour uplifted
 * at lambda. Out: cc, cc_alpha, sheen(lambda), max(sheen RGB), sheenRoughness, for
 * gj_bsdf_set_layers. */
GJ_INLINE void gj_mat_layers(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                             __global const uchar4 *texels, __global const float2 *tri_uvs,
                             __global const float *uplift, int prim, float u, float v, float lambda, float cc_factor,
                             float sheen_r, float *cc, float *cc_alpha, float *sheen, float *sheen_max, float *sr)
{
    float c = cc_factor, cr = mat->cc_roughness, s = sheen_r;
    if (mat->cc_tex >= 0)
        c *= gj_tex_sample_linear(texels, textures[mat->cc_tex], gj_tex_uv(tri_uvs, prim, mat->cc_texcoord, mat->cc_xf, u, v)).x;
    if (mat->ccr_tex >= 0)
        cr *= gj_tex_sample_linear(texels, textures[mat->ccr_tex],
                                   gj_tex_uv(tri_uvs, prim, mat->ccr_texcoord, mat->ccr_xf, u, v)).y;
    if (mat->sheenr_tex >= 0)
        s *= gj_tex_sample_linear(texels, textures[mat->sheenr_tex],
                                  gj_tex_uv(tri_uvs, prim, mat->sheenr_texcoord, mat->sheenr_xf, u, v)).w;
    float3 rgb = (float3)(mat->sheen_rgb[0], mat->sheen_rgb[1], mat->sheen_rgb[2]);
    if (mat->sheen_tex >= 0)
        rgb *= gj_tex_sample_srgb(texels, textures[mat->sheen_tex],
                                  gj_tex_uv(tri_uvs, prim, mat->sheen_texcoord, mat->sheen_xf, u, v)).xyz;
    float m = fmax(rgb.x, fmax(rgb.y, rgb.z)), k[3];
    *sheen = 0.0f;
    if (m > 0.0f) {
        gj_uplift_lookup(uplift, rgb.x, rgb.y, rgb.z, k);
        *sheen = gj_sigmoid_eval(k[0], k[1], k[2], lambda);
    }
    *cc = c;
    *cc_alpha = gj_ggx_alpha(cr);
    *sheen_max = m;
    *sr = s;
}

/* Emitted radiance at lambda of a material with an emissive texture (emit_tex >= 0)
 * at barycentrics (u, v) of prim. */
GJ_INLINE float gj_mat_emission_textured(__global const gj_gpu_material *mat,
                                             __global const gj_gpu_texture *textures,
                                             __global const uchar4 *texels, __global const float2 *tri_uvs,
                                             __global const float *uplift, __global const float *d65, int prim,
                                             float u, float v, float lambda)
{
    float2 uv = gj_tex_uv(tri_uvs, prim, mat->emit_texcoord, mat->emit_xf, u, v);
    float4 t = gj_tex_sample_srgb(texels, textures[mat->emit_tex], uv);
    return gj_uplift_emission(uplift, d65, mat->emit_rgb[0] * t.x, mat->emit_rgb[1] * t.y, mat->emit_rgb[2] * t.z,
                              lambda);
}

#endif
