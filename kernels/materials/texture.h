/* Sampling of 8-bit RGBA textures (glTF samplers: repeat, clamp, mirror;
 * bilinear or nearest), with the sRGB transfer function of colour textures decoded
 * per texel before filtering (glTF: baseColorTexture and emissiveTexture are
 * sRGB-encoded; metallicRoughnessTexture is linear: gj_tex_sample_linear). */
#ifndef GJ_MATERIALS_TEXTURE_H
#define GJ_MATERIALS_TEXTURE_H

#include "compat.h"
#include "materials/material_gpu.h"

GJ_INLINE float gj_srgb_to_linear(float c)
{
    return c <= 0.04045f ? c * (1.0f / 12.92f) : pow((c + 0.055f) * (1.0f / 1.055f), 2.4f);
}

GJ_INLINE int gj_tex_wrap(int i, int n, int clampf, int mirror)
{
    if (clampf) return clamp(i, 0, n - 1);
    if (mirror) {
        int p = 2 * n;
        int m = ((i % p) + p) % p;
        return m < n ? m : p - 1 - m;
    }
    return ((i % n) + n) % n;
}

/* One texel in [0, 1]; srgb: RGB decoded to linear (alpha is always linear). */
GJ_INLINE float4 gj_tex_texel(__global const uchar4 *texels, gj_gpu_texture t, int x, int y, int srgb)
{
    x = gj_tex_wrap(x, t.width, t.flags & 1, t.flags & 4);
    y = gj_tex_wrap(y, t.height, t.flags & 2, t.flags & 8);
    uchar4 c = texels[t.offset + y * t.width + x];
    float4 f = convert_float4(c) * (1.0f / 255.0f);
    if (!srgb) return f;
    return (float4)(gj_srgb_to_linear(f.x), gj_srgb_to_linear(f.y), gj_srgb_to_linear(f.z), f.w);
}

/* Filtered RGBA at uv (glTF: v grows downward, row 0 at the top). */
GJ_INLINE float4 gj_tex_sample(__global const uchar4 *texels, gj_gpu_texture t, float2 uv, int srgb)
{
    float x = uv.x * (float)t.width - 0.5f, y = uv.y * (float)t.height - 0.5f;
    if (t.flags & 16) return gj_tex_texel(texels, t, (int)floor(x + 0.5f), (int)floor(y + 0.5f), srgb);
    float fx = floor(x), fy = floor(y);
    int x0 = (int)fx, y0 = (int)fy;
    float ax = x - fx, ay = y - fy;
    float4 c00 = gj_tex_texel(texels, t, x0, y0, srgb), c10 = gj_tex_texel(texels, t, x0 + 1, y0, srgb);
    float4 c01 = gj_tex_texel(texels, t, x0, y0 + 1, srgb), c11 = gj_tex_texel(texels, t, x0 + 1, y0 + 1, srgb);
    return mix(mix(c00, c10, ax), mix(c01, c11, ax), ay);
}

/* Linear RGBA of an sRGB-encoded colour texture. */
GJ_INLINE float4 gj_tex_sample_srgb(__global const uchar4 *texels, gj_gpu_texture t, float2 uv)
{
    return gj_tex_sample(texels, t, uv, 1);
}

/* RGBA of a texture that stores linear data (metallicRoughnessTexture). */
GJ_INLINE float4 gj_tex_sample_linear(__global const uchar4 *texels, gj_gpu_texture t, float2 uv)
{
    return gj_tex_sample(texels, t, uv, 0);
}

/* The texture coordinate of TEXCOORD set `set` (0, 1) at barycentrics (u, v) of
 * triangle prim (tri_uvs: 6 float2 per triangle, set 0 then set 1), through a
 * KHR_texture_transform 2x3 matrix xf. */
GJ_INLINE float2 gj_tex_uv(__global const float2 *tri_uvs, int prim, int set, __global const float *xf,
                               float u, float v)
{
    float2 t0 = tri_uvs[6 * prim + set * 3 + 0];
    float2 t1 = tri_uvs[6 * prim + set * 3 + 1];
    float2 t2 = tri_uvs[6 * prim + set * 3 + 2];
    float2 uv = (1.0f - u - v) * t0 + u * t1 + v * t2;
    return (float2)(xf[0] * uv.x + xf[1] * uv.y + xf[2], xf[3] * uv.x + xf[4] * uv.y + xf[5]);
}

#endif
