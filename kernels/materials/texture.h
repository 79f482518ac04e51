/* Sampling of 8-bit RGBA textures (glTF samplers: repeat, clamp, mirror;
 * bilinear or nearest), with the sRGB transfer function of base colours decoded
 * per texel before filtering (glTF: baseColorTexture is sRGB-encoded). */
#ifndef GJ_MATERIALS_TEXTURE_H
#define GJ_MATERIALS_TEXTURE_H

#include "material_gpu.h"

static inline float gj_srgb_to_linear(float c)
{
    return c <= 0.04045f ? c * (1.0f / 12.92f) : pow((c + 0.055f) * (1.0f / 1.055f), 2.4f);
}

static inline int gj_tex_wrap(int i, int n, int clampf, int mirror)
{
    if (clampf) return clamp(i, 0, n - 1);
    if (mirror) {
        int p = 2 * n;
        int m = ((i % p) + p) % p;
        return m < n ? m : p - 1 - m;
    }
    return ((i % n) + n) % n;
}

static inline float4 gj_tex_texel(__global const uchar4 *texels, gj_gpu_texture t, int x, int y)
{
    x = gj_tex_wrap(x, t.width, t.flags & 1, t.flags & 4);
    y = gj_tex_wrap(y, t.height, t.flags & 2, t.flags & 8);
    uchar4 c = texels[t.offset + y * t.width + x];
    float4 f = convert_float4(c) * (1.0f / 255.0f);
    return (float4)(gj_srgb_to_linear(f.x), gj_srgb_to_linear(f.y), gj_srgb_to_linear(f.z), f.w);
}

/* Linear RGBA at uv (glTF: v grows downward, row 0 at the top). */
static inline float4 gj_tex_sample_srgb(__global const uchar4 *texels, gj_gpu_texture t, float2 uv)
{
    float x = uv.x * (float)t.width - 0.5f, y = uv.y * (float)t.height - 0.5f;
    if (t.flags & 16) return gj_tex_texel(texels, t, (int)floor(x + 0.5f), (int)floor(y + 0.5f));
    float fx = floor(x), fy = floor(y);
    int x0 = (int)fx, y0 = (int)fy;
    float ax = x - fx, ay = y - fy;
    float4 c00 = gj_tex_texel(texels, t, x0, y0), c10 = gj_tex_texel(texels, t, x0 + 1, y0);
    float4 c01 = gj_tex_texel(texels, t, x0, y0 + 1), c11 = gj_tex_texel(texels, t, x0 + 1, y0 + 1);
    return mix(mix(c00, c10, ax), mix(c01, c11, ax), ay);
}

#endif
