/* Warps from the unit square to directions and points, with their pdfs.
 * Standard constructions (Shirley & Chiu 1997 concentric disk; PBR 4th ed. ch. A.5). */
#ifndef GJ_SAMPLING_WARP_H
#define GJ_SAMPLING_WARP_H

#include "compat.h"

#define GJ_PI      3.14159265358979323846f
#define GJ_INV_PI  0.31830988618379067154f

/* cos and sin of a in [-pi/4, pi/4] by Taylor polynomials (degree 8 and 9: error
 * below 4e-9 there, under float rounding): the library's sin/cos with argument
 * reduction cost more than the whole BRDF sample on PoCL's CPU device. */
GJ_INLINE float2 gj_cos_sin_quarter(float a)
{
    float a2 = a * a;
    float c = 1.0f + a2 * (-0.5f + a2 * (1.0f / 24.0f + a2 * (-1.0f / 720.0f + a2 * (1.0f / 40320.0f))));
    float s = a * (1.0f + a2 * (-1.0f / 6.0f + a2 * (1.0f / 120.0f + a2 * (-1.0f / 5040.0f + a2 * (1.0f / 362880.0f)))));
    return (float2)(c, s);
}

/* Concentric map of the square to the unit disk (Shirley & Chiu 1997): the
 * angle is (pi/4) o.y/o.x or pi/2 - (pi/4) o.x/o.y, so only cos/sin on
 * [-pi/4, pi/4] are needed. */
GJ_INLINE float2 gj_square_to_disk(float2 u)
{
    float2 o = 2.0f * u - 1.0f;
    if (o.x == 0.0f && o.y == 0.0f) return (float2)(0.0f, 0.0f);
    if (fabs(o.x) > fabs(o.y)) {
        float2 cs = gj_cos_sin_quarter((GJ_PI * 0.25f) * (o.y / o.x));
        return o.x * cs;
    }
    float2 cs = gj_cos_sin_quarter((GJ_PI * 0.25f) * (o.x / o.y));
    return o.y * (float2)(cs.y, cs.x);   /* cos(pi/2 - a) = sin a, sin(pi/2 - a) = cos a */
}

/* Cosine-weighted hemisphere around +z (Malley's method); pdf = cos / pi. */
GJ_INLINE float3 gj_square_to_cosine_hemisphere(float2 u)
{
    float2 d = gj_square_to_disk(u);
    float z = sqrt(fmax(0.0f, 1.0f - d.x * d.x - d.y * d.y));
    return (float3)(d.x, d.y, z);
}

GJ_INLINE float gj_cosine_hemisphere_pdf(float cos_theta)
{
    return fmax(cos_theta, 0.0f) * GJ_INV_PI;
}

/* Uniform point on a triangle (barycentrics b1, b2) by the square-root warp. */
GJ_INLINE float2 gj_square_to_triangle(float2 u)
{
    float s = sqrt(u.x);
    return (float2)(1.0f - s, u.y * s);
}

/* Uniform direction on the unit sphere; pdf = 1 / (4 pi). */
GJ_INLINE float3 gj_square_to_sphere(float2 u)
{
    float z = 1.0f - 2.0f * u.x;
    float r = sqrt(fmax(0.0f, 1.0f - z * z));
    float phi = 2.0f * GJ_PI * u.y;
    return (float3)(r * cos(phi), r * sin(phi), z);
}

/* Uniform direction in the cone around +z with cos(half angle) = cos_max;
 * pdf = 1 / (2 pi (1 - cos_max)). */
GJ_INLINE float3 gj_square_to_cone(float2 u, float cos_max)
{
    float z = 1.0f - u.x * (1.0f - cos_max);
    float r = sqrt(fmax(0.0f, 1.0f - z * z));
    float phi = 2.0f * GJ_PI * u.y;
    return (float3)(r * cos(phi), r * sin(phi), z);
}

/* Orthonormal basis (t, b, n) around a unit n (Duff et al. 2017, JCGT 6(1)). */
GJ_INLINE void gj_onb(float3 n, float3 *t, float3 *b)
{
    float sign = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (sign + n.z);
    float c = n.x * n.y * a;
    *t = (float3)(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    *b = (float3)(c, sign + n.y * n.y * a, -n.y);
}

GJ_INLINE float3 gj_to_world(float3 v, float3 t, float3 b, float3 n)
{
    return v.x * t + v.y * b + v.z * n;
}

#endif
