/* RGB -> spectrum uplift of Jakob & Hanika 2019 ("A Low-Dimensional Function Space
 * for Efficient Spectral Upsampling", Computer Graphics Forum 38(2)).
 *
 * A reflectance is the sigmoid of a quadratic in lambda (nm):
 *   x = c0 l^2 + c1 l + c2,   s(l) = 1/2 + x / (2 sqrt(1 + x^2))      (eq. 3, 4)
 * The coefficients of an RGB come from the table made by tools/rgb2spec_opt.c
 * (host/spectral/spectrum.h: gj_uplift_table), laid out as floats:
 *   t[0]                 = res (grid size per axis, e.g. 64)
 *   t[1 .. res]          = scale[z]: the brightness grid, increasing, 0 .. 1
 *   t[1 + res + 3 * ((((m * res + z) * res + y) * res + x))) + k] = c_k
 * where m is the index of the largest RGB component, brightness = rgb[m] = scale[z],
 * rgb[(m+1)%3] = rgb[m] * x / (res-1), rgb[(m+2)%3] = rgb[m] * y / (res-1).
 * A lookup interpolates the coefficients trilinearly (as the paper does).
 *
 * Emission follows Mitsuba 3's `d65` plugin: f = 2 max(rgb),
 *   L(l) = f * s_{rgb/f}(l) * D65(l) * GJ_D65_NORMALIZATION.
 * This header also compiles as C. */
#ifndef GJ_SPECTRAL_UPLIFT_H
#define GJ_SPECTRAL_UPLIFT_H

#include "compat.h"
#include "spectral/illuminant.h"

/* s(x) = 1/2 + x / (2 sqrt(1 + x^2)), written without overflow or cancellation:
 * for |x| > 1 with w = 1/|x|, s(-|x|) = w^2 / (2 q (q + 1)), q = sqrt(1 + w^2). */
GJ_INLINE float gj_sigmoid(float x)
{
    GJ_NO_CONTRACT
    float a = x < 0.0f ? -x : x;
    if (a <= 1.0f) return 0.5f + 0.5f * x / GJ_SQRTF(1.0f + x * x);
    float w = 1.0f / a;
    float q = GJ_SQRTF(1.0f + w * w);
    float low = 0.5f * w * w / (q * (q + 1.0f));
    return x < 0.0f ? low : 1.0f - low;
}

/* The uplifted reflectance at lambda (nm) for coefficients (c0, c1, c2). */
GJ_INLINE float gj_sigmoid_eval(float c0, float c1, float c2, float lambda)
{
    GJ_NO_CONTRACT
    float x = (c0 * lambda + c1) * lambda + c2;
    return gj_sigmoid(x);
}

GJ_INLINE float gj_uplift_clamp01(float v)
{
    GJ_NO_CONTRACT
    return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; /* NaN -> 0 */
}

/* Coefficients of a reflectance RGB (linear Rec.709, clamped to [0, 1]). */
GJ_INLINE void gj_uplift_lookup(__global const float *table, float r, float g, float b, float *c)
{
    GJ_NO_CONTRACT
    int res = (int)table[0];
    __global const float *scale = table + 1;
    __global const float *coef = table + 1 + res;
    float rgb[3];
    rgb[0] = gj_uplift_clamp01(r);
    rgb[1] = gj_uplift_clamp01(g);
    rgb[2] = gj_uplift_clamp01(b);
    int m = 0;
    if (rgb[1] > rgb[m]) m = 1;
    if (rgb[2] > rgb[m]) m = 2;
    float z = rgb[m];
    float x = 0.0f, y = 0.0f;
    if (z > 0.0f) {
        x = rgb[(m + 1) % 3] / z * (float)(res - 1);
        y = rgb[(m + 2) % 3] / z * (float)(res - 1);
    }
    int xi = (int)x, yi = (int)y;
    if (xi > res - 2) xi = res - 2;
    if (yi > res - 2) yi = res - 2;
    float fx = x - (float)xi, fy = y - (float)yi;
    /* Largest zi in [0, res-2] with scale[zi] <= z. */
    int lo = 0, hi = res - 2;
    while (lo < hi) {
        int mid = (lo + hi + 1) >> 1;
        if (scale[mid] <= z) lo = mid; else hi = mid - 1;
    }
    int zi = lo;
    float fz = (z - scale[zi]) / (scale[zi + 1] - scale[zi]);
    int sx = 3, sy = 3 * res, sz = 3 * res * res;
    int base = 3 * (((m * res + zi) * res + yi) * res + xi);
    for (int k = 0; k < 3; k++) {
        __global const float *p = coef + base + k;
        float c00 = p[0] + (p[sx] - p[0]) * fx;
        float c10 = p[sy] + (p[sy + sx] - p[sy]) * fx;
        float c01 = p[sz] + (p[sz + sx] - p[sz]) * fx;
        float c11 = p[sz + sy] + (p[sz + sy + sx] - p[sz + sy]) * fx;
        float c0 = c00 + (c10 - c00) * fy;
        float c1 = c01 + (c11 - c01) * fy;
        c[k] = c0 + (c1 - c0) * fz;
    }
}

/* Reflectance of an RGB at lambda (textured colours: one lookup per evaluation). */
GJ_INLINE float gj_uplift_reflectance(__global const float *table, float r, float g, float b,
                                       float lambda)
{
    GJ_NO_CONTRACT
    float c[3];
    gj_uplift_lookup(table, r, g, b, c);
    return gj_sigmoid_eval(c[0], c[1], c[2], lambda);
}

/* Emitted radiance of an RGB emitter at lambda (Mitsuba 3 `d65` plugin). */
GJ_INLINE float gj_uplift_emission(__global const float *table, __global const float *d65,
                                    float r, float g, float b, float lambda)
{
    GJ_NO_CONTRACT
    float f = r > g ? r : g;
    f = 2.0f * (f > b ? f : b);
    if (!(f > 0.0f)) return 0.0f;
    float c[3];
    gj_uplift_lookup(table, r / f, g / f, b / f, c);
    return f * gj_sigmoid_eval(c[0], c[1], c[2], lambda) * gj_d65_normalized(d65, lambda);
}

#endif
