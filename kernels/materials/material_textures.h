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
#include "materials/vertex_color.h"
#include "render/kernel_features.h"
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

/* The material's alpha at barycentrics (u, v) of prim: baseColorFactor.a times the base-colour
 * texture's alpha and COLOR_0's alpha (glTF 2.0 s. 3.9.2). */
GJ_INLINE float gj_mat_alpha(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                             __global const uchar4 *texels, __global const float2 *tri_uvs,
                             __global const float4 *tri_colors, int prim, float u, float v)
{
    float a = mat->base[3];
    if (mat->base_tex >= 0) {
        float2 uv = gj_tex_uv(tri_uvs, prim, mat->base_texcoord, mat->tex_xf, u, v);
        a *= gj_tex_sample_srgb(texels, textures[mat->base_tex], uv).w;
    }
    if (mat->flags & GJ_MAT_VERTEX_COLOR) a *= gj_vertex_color(tri_colors, prim, u, v).w;   /* COLOR_0 alpha */
    return a;
}

/* Alpha MASK (glTF 2.0 s. 3.9.4): 1 when the hit at barycentrics (u, v) of prim is cut
 * out (its alpha below alphaCutoff), so rays (camera, extension and shadow alike) go on
 * through it. */
GJ_INLINE int gj_mat_cut_out(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                                 __global const uchar4 *texels, __global const float2 *tri_uvs,
                                 __global const float4 *tri_colors, int prim, float u, float v)
{
    if (!(mat->flags & GJ_MAT_ALPHA_MASK)) return 0;
    return gj_mat_alpha(mat, textures, texels, tri_uvs, tri_colors, prim, u, v) < mat->alpha_cutoff;
}

/* The fraction of a shadow ray's light that passes the hit: 1 where MASK cuts it out, 1 - alpha
 * for alphaMode BLEND (the expectation of the stochastic transparency of camera and extension
 * rays, shade/surface.h: the surface is there with probability alpha), else 0 (it blocks). */
GJ_INLINE float gj_mat_pass_fraction(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                                     __global const uchar4 *texels, __global const float2 *tri_uvs,
                                     __global const float4 *tri_colors, int prim, float u, float v)
{
    if (!(mat->flags & (GJ_MAT_ALPHA_MASK | GJ_MAT_ALPHA_BLEND))) return 0.0f;
    float a = gj_mat_alpha(mat, textures, texels, tri_uvs, tri_colors, prim, u, v);
    if (mat->flags & GJ_MAT_ALPHA_MASK) return a < mat->alpha_cutoff ? 1.0f : 0.0f;
    return 1.0f - clamp(a, 0.0f, 1.0f);
}

/* The random dimension of the BLEND decision at triangle prim on path segment `depth`: far above
 * the vertex dimensions (sampling/rng.h), and one per triangle, since a pass-through is no path
 * vertex (several layers crossed on one segment must not share one number). */
GJ_INLINE uint gj_blend_dim(int depth, int prim)
{
    return 0x80000000u | (((uint)prim * 64u + ((uint)depth & 63u)) & 0x7FFFFFFFu);
}

/* The film thickness parameter t in [0, 1] of KHR_materials_iridescence at barycentrics
 * (u, v) of prim: the G channel of iridescenceThicknessTexture (linear), so that the
 * thickness is mix(thicknessMinimum, thicknessMaximum, t); 1 (the maximum) without one. */
GJ_INLINE float gj_mat_film_t(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                                  __global const uchar4 *texels, __global const float2 *tri_uvs, int prim, float u,
                                  float v)
{
    if (!GJ_HAS_FEATURE(GJ_FEATURE_TEXTURES) || mat->irid_tex < 0) return 1.0f;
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

/* KHR_materials_transmission: transmissionFactor x the R channel (linear) of transmissionTexture at
 * barycentrics (u, v) of prim (the material must have trans_tex >= 0; factor: the record's). */
GJ_INLINE float gj_mat_transmission(__global const gj_gpu_material *mat, __global const gj_gpu_texture *textures,
                                    __global const uchar4 *texels, __global const float2 *tri_uvs, int prim, float u,
                                    float v, float factor)
{
    float2 uv = gj_tex_uv(tri_uvs, prim, mat->trans_texcoord, mat->trans_xf, u, v);
    return factor * gj_tex_sample_linear(texels, textures[mat->trans_tex], uv).x;
}

/* KHR_materials_specular per hit: *weight = specularFactor (x specularTexture A, linear) and the colour at
 * lambda (specularColorFactor x specularColorTexture RGB, sRGB, uplifted as a reflectance scaled by its
 * maximum; without the texture the record's sigmoid). The material has spec_tex or spec_color_tex >= 0. */
GJ_INLINE float gj_mat_specular(__global const gj_gpu_material *mat, __global const gj_gpu_bsdf *rec,
                                __global const gj_gpu_texture *textures, __global const uchar4 *texels,
                                __global const float2 *tri_uvs, __global const float *uplift, int prim, float u,
                                float v, float lambda, float *weight)
{
    *weight = rec->spec_factor;
    if (mat->spec_tex >= 0) {
        float2 uv = gj_tex_uv(tri_uvs, prim, mat->spec_texcoord, mat->spec_xf, u, v);
        *weight *= gj_tex_sample_linear(texels, textures[mat->spec_tex], uv).w;
    }
    if (mat->spec_color_tex < 0) return gj_sigmoid_eval(rec->spec_color[0], rec->spec_color[1], rec->spec_color[2], lambda);
    float2 uv = gj_tex_uv(tri_uvs, prim, mat->spec_color_texcoord, mat->spec_color_xf, u, v);
    float4 t = gj_tex_sample_srgb(texels, textures[mat->spec_color_tex], uv);
    float r = mat->spec_color_rgb[0] * t.x, g = mat->spec_color_rgb[1] * t.y, b = mat->spec_color_rgb[2] * t.z;
    float f = fmax(fmax(r, g), fmax(b, 1.0f));   /* a colour above 1: its shape at 1, times f */
    float c[3];
    gj_uplift_lookup(uplift, r / f, g / f, b / f, c);
    return f * gj_sigmoid_eval(c[0], c[1], c[2], lambda);
}

/* KHR_materials_diffuse_transmission per hit (the material has dt_tex or dtc_tex >= 0): returns the
 * probability that the coated base's diffuse lobe transmits, diffuseTransmissionFactor x the A channel
 * (linear) of diffuseTransmissionTexture, and *color the transmitted colour at lambda,
 * diffuseTransmissionColorFactor x diffuseTransmissionColorTexture RGB (sRGB) uplifted (without that
 * texture the record's sigmoid), each texture read only where the material has it. */
GJ_INLINE float gj_mat_diffuse_transmission(__global const gj_gpu_material *mat, __global const gj_gpu_bsdf *rec,
                                            __global const gj_gpu_texture *textures, __global const uchar4 *texels,
                                            __global const float2 *tri_uvs, __global const float *uplift, int prim,
                                            float u, float v, float lambda, float *color)
{
    float f = rec->dt_factor;
    if (mat->dt_tex >= 0)
        f *= gj_tex_sample_linear(texels, textures[mat->dt_tex], gj_tex_uv(tri_uvs, prim, mat->dt_texcoord, mat->dt_xf, u, v)).w;
    if (mat->dtc_tex < 0) {
        *color = gj_sigmoid_eval(rec->dt_color[0], rec->dt_color[1], rec->dt_color[2], lambda);
        return f;
    }
    float4 t = gj_tex_sample_srgb(texels, textures[mat->dtc_tex],
                                  gj_tex_uv(tri_uvs, prim, mat->dtc_texcoord, mat->dtc_xf, u, v));
    float c[3];
    gj_uplift_lookup(uplift, clamp(mat->dt_color_rgb[0] * t.x, 0.0f, 1.0f), clamp(mat->dt_color_rgb[1] * t.y, 0.0f, 1.0f),
                     clamp(mat->dt_color_rgb[2] * t.z, 0.0f, 1.0f), c);
    *color = gj_sigmoid_eval(c[0], c[1], c[2], lambda);
    return f;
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
