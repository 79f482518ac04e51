/* Tangent-space normal maps (glTF 2.0 s. 3.9.3 normalTexture) and the consistency of a
 * shading normal with the geometric one.
 *
 *  - gj_normal_map_apply: n' = normalize(x t + y b + z n), (x, y, z) = (2 rgb - 1) with x, y
 *    times `scale`, t the vertex tangent made orthogonal to n, b = cross(n, t) * w (glTF's
 *    bitangent from TANGENT.w);
 *  - gj_normal_map_sample: the same from a texture (index, TEXCOORD set, KHR_texture_transform,
 *    scale): the one call every layer uses (base normalTexture, clearcoatNormalTexture);
 *  - gj_normal_valid_reflection: the shading normal bent toward the geometric normal just
 *    enough that the mirror direction of wo about it lies above the geometric horizon, by at
 *    least min(0.9 wo.ng, 0.01): Cycles' ensure_valid_specular_reflection (Blender,
 *    kernel/closure/bsdf_util.h), the "clamp the reflected direction" method. A smooth
 *    reflector then never sends its sample into the surface (no black facets), and wo stays
 *    above the bent normal's horizon (the reflection lies above it, so does wo). It does not
 *    restore energy conservation in general (no shading normal does); the BSDFs' own
 *    dot(wi, ng) tests keep it <= 1 (tests/test_cl_anisotropy.c measures the furnaces). */
#ifndef GJ_MATERIALS_NORMAL_MAP_H
#define GJ_MATERIALS_NORMAL_MAP_H

#include "compat.h"
#include "materials/texture.h"
#include "sampling/warp.h"

/* The tangent of `tangent` (xyz, w = bitangent sign) made orthogonal to n (unit), and the
 * bitangent cross(n, t) w. Returns 0 (t, b from gj_onb) when the tangent is (nearly) along n. */
GJ_INLINE int gj_tangent_frame(float3 n, float4 tangent, float3 *t, float3 *b)
{
    float3 p = tangent.xyz - dot(tangent.xyz, n) * n;
    float l = length(p);
    if (!(l > 1e-6f)) {
        float3 t0, b0;
        gj_onb(n, &t0, &b0);
        *t = t0;
        *b = b0;
        return 0;
    }
    *t = p / l;
    *b = cross(n, *t) * (tangent.w < 0.0f ? -1.0f : 1.0f);
    return 1;
}

/* The normal of a tangent-space texel rgb (linear, [0, 1]) about n (unit) with tangent. */
GJ_INLINE float3 gj_normal_map_apply(float3 n, float4 tangent, float3 rgb, float scale)
{
    float3 t, b;
    gj_tangent_frame(n, tangent, &t, &b);
    float x = (2.0f * rgb.x - 1.0f) * scale, y = (2.0f * rgb.y - 1.0f) * scale, z = 2.0f * rgb.z - 1.0f;
    float3 m = x * t + y * b + z * n;
    float l = length(m);
    return l > 1e-6f ? m / l : n;
}

/* The mapped normal at barycentrics (u, v) of prim from texture `tex` (its TEXCOORD set and
 * 2x3 transform xf, normal scale), about the interpolated normal n with the interpolated
 * tangent (kernels/shade/tangent_frame.h gj_shade_tangent). */
GJ_FORCE_INLINE float3 gj_normal_map_sample(__global const gj_gpu_texture *textures, __global const uchar4 *texels,
                                      __global const float2 *tri_uvs, int prim, float u, float v, int tex,
                                      int texcoord, __global const float *xf, float scale, float3 n, float4 tangent)
{
    float2 uv = gj_tex_uv(tri_uvs, prim, texcoord, xf, u, v);
    float4 c = gj_tex_sample_linear(texels, textures[tex], uv);
    return gj_normal_map_apply(n, tangent, c.xyz, scale);
}

/* n bent toward ng (both on the front side, any side of wo) so that reflect(wo, n) is at least
 * min(0.9 |wo.ng|, 0.01) above the geometric horizon on wo's side (Cycles'
 * ensure_valid_specular_reflection). Returns n where it already is. */
GJ_INLINE float3 gj_normal_valid_reflection(float3 n, float3 ng, float3 wo)
{
    float side = dot(wo, ng) < 0.0f ? -1.0f : 1.0f;
    float3 g = side * ng, N = side * n;
    float iz = dot(wo, g);
    float3 r = 2.0f * dot(N, wo) * N - wo;
    float th = fmin(0.9f * iz, 0.01f);
    if (dot(g, r) >= th) return n;
    /* Frame: z = g, x = N's component orthogonal to g; N' = nx x + nz g solves
     * 2 (N'.wo) N'.z - wo.z = th (the root that rotates N toward g). */
    float3 xp = N - dot(N, g) * g;
    float xl = length(xp);
    float3 x = xl > 1e-7f ? xp / xl : N;
    float ix = dot(wo, x);
    float a = ix * ix + iz * iz;
    float bq = 2.0f * (a + iz * th);
    float c = (th + iz) * (th + iz);
    /* sqrt(b^2 - 4ac) = 2 |ix| sqrt(a - th^2) (expanded: no cancellation when the roots nearly
     * coincide, ix -> 0); the smaller root as c / (b + disc) (Cycles writes (b - disc) / 4a). */
    float disc = 2.0f * fabs(ix) * sqrt(fmax(0.0f, a - th * th));
    float nz2 = ix < 0.0f ? 0.25f * (bq + disc) / a : c / (bq + disc);
    float nx = sqrt(fmax(0.0f, 1.0f - nz2)), nz = sqrt(fmax(0.0f, nz2));
    return side * normalize(nx * x + nz * g);
}

#endif
