/* Wavelength sampling, one wavelength per path (PHYSICS.md section 5).
 *
 * The pdf is piecewise linear in lambda with nodes every 1 nm over [360, 830];
 * its node values are a mixture of the Wyman-Sloan-Shirley 2013 multi-lobe fits
 * of xbar, ybar, zbar plus a small uniform part (host/spectral/spectrum.c builds it, the
 * weights are in host/spectral/cie_tables.c). The host uploads the table
 *
 *   table[0 .. 470]    pdf at lambda = 360 + i nm   (1/nm, > 0)
 *   table[471 .. 941]  CDF at lambda = 360 + i nm   (table[471] = 0, table[941] = 1)
 *
 * and the CDF is inverted exactly: within a 1 nm bin the CDF is a quadratic.
 * The pdf of a wavelength is always recomputed from lambda by gj_wavelength_pdf_eval,
 * the same function the host film uses, so host and kernel weights agree.
 *
 * Stratification: gj_wavelength_u(pixel, sample) is a per-pixel Cranley-Patterson
 * rotation of the golden-ratio (R1) sequence, so the wavelengths of one pixel's
 * successive samples fill [360, 830] evenly. This header also compiles as C. */
#ifndef GJ_SPECTRAL_WAVELENGTH_H
#define GJ_SPECTRAL_WAVELENGTH_H

#include "compat.h"

#define GJ_LAMBDA_MIN 360.0f
#define GJ_LAMBDA_MAX 830.0f
#define GJ_LAMBDA_NODES 471
#define GJ_WAVELENGTH_TABLE_SIZE (2 * GJ_LAMBDA_NODES)

/* Bin index and position in it for lambda (clamped to the table). */
GJ_INLINE int gj_lambda_bin(float lambda, float *t)
{
    GJ_NO_CONTRACT
    float f = lambda - GJ_LAMBDA_MIN;
    int i = (int)GJ_FLOORF(f);
    if (i < 0) i = 0;
    if (i > GJ_LAMBDA_NODES - 2) i = GJ_LAMBDA_NODES - 2;
    *t = f - (float)i;
    return i;
}

/* p(lambda) in 1/nm; 0 outside [360, 830]. */
GJ_INLINE float gj_wavelength_pdf_eval(__global const float *table, float lambda)
{
    GJ_NO_CONTRACT
    if (!(lambda >= GJ_LAMBDA_MIN && lambda <= GJ_LAMBDA_MAX)) return 0.0f;
    float t;
    int i = gj_lambda_bin(lambda, &t);
    float p0 = table[i], p1 = table[i + 1];
    return p0 + (p1 - p0) * t;
}

/* Inverts the CDF at u in [0, 1): returns lambda in [360, 830] and its pdf. */
GJ_INLINE float gj_sample_wavelength(__global const float *table, float u, float *pdf)
{
    GJ_NO_CONTRACT
    __global const float *cdf = table + GJ_LAMBDA_NODES;
    /* Largest i in [0, 469] with cdf[i] <= u (cdf[0] = 0): a binary search with
     * a fixed number of steps (256, 128, ..., 1), written out and with arithmetic
     * instead of a conditional: as a loop, the x86 backend turned the select on the
     * loop-carried index into a branch, mispredicted half the time (a quarter of
     * gj_generate's time). */
    int lo = 0;
#define GJ_CDF_STEP(step)                                                                     \
    {                                                                                         \
        int cand = lo + (step);                                                               \
        int c = cand < GJ_LAMBDA_NODES - 1 ? cand : GJ_LAMBDA_NODES - 2;                      \
        int take = (cand <= GJ_LAMBDA_NODES - 2) & (cdf[c] <= u);                             \
        lo += (step) & -take;                                                                 \
    }
    GJ_CDF_STEP(256) GJ_CDF_STEP(128) GJ_CDF_STEP(64) GJ_CDF_STEP(32) GJ_CDF_STEP(16)
    GJ_CDF_STEP(8) GJ_CDF_STEP(4) GJ_CDF_STEP(2) GJ_CDF_STEP(1)
#undef GJ_CDF_STEP
    float p0 = table[lo], p1 = table[lo + 1];
    float d = u - cdf[lo];
    if (!(d >= 0.0f)) d = 0.0f; /* also u = NaN -> lambda = 360 */
    /* p0 t + (p1 - p0) t^2 / 2 = d, the root in [0, 1] in the form without
     * cancellation: t = 2 d / (p0 + sqrt(p0^2 + 2 (p1 - p0) d)). */
    float disc = p0 * p0 + 2.0f * (p1 - p0) * d;
    if (disc < 0.0f) disc = 0.0f;
    float t = 2.0f * d / (p0 + GJ_SQRTF(disc));
    if (t > 1.0f) t = 1.0f;
    float lambda = GJ_LAMBDA_MIN + (float)lo + t;
    if (lambda > GJ_LAMBDA_MAX) lambda = GJ_LAMBDA_MAX;
    *pdf = gj_wavelength_pdf_eval(table, lambda);
    return lambda;
}

/* 32-bit integer hash (lowbias32, C. Wellons): decorrelates per-pixel rotations. */
GJ_INLINE unsigned int gj_hash_u32(unsigned int x)
{
    GJ_NO_CONTRACT
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/* u in [0, 1) for sample `sample_index` of pixel `pixel`: frac(r(pixel) + n / phi),
 * the R1 / golden-ratio sequence in 32-bit fixed point (0x9e3779b9 = 2^32 / phi)
 * with a per-pixel random rotation r. Any n consecutive samples of a pixel are
 * stratified (gaps of at most three sizes, all < 2.7/n). */
GJ_INLINE float gj_wavelength_u(unsigned int pixel, unsigned int sample_index)
{
    GJ_NO_CONTRACT
    unsigned int v = gj_hash_u32(pixel * 0x27d4eb2du + 0x165667b1u) + sample_index * 0x9e3779b9u;
    return (float)(v >> 8) * (1.0f / 16777216.0f);
}

/* Wyman, Sloan, Shirley 2013 ("Simple analytic approximations to the CIE XYZ
 * color matching functions", JCGT 2(2)), multi-lobe fits, constants of the
 * paper's code listing: g(mu; a, b) = exp(-((l - mu) (l < mu ? a : b))^2 / 2). */
GJ_INLINE float gj_wss_lobe(float l, float mu, float a, float b)
{
    GJ_NO_CONTRACT
    float t = (l - mu) * (l < mu ? a : b);
    return GJ_EXPF(-0.5f * t * t);
}
GJ_INLINE float gj_wss_xbar(float l)
{
    GJ_NO_CONTRACT
    return 0.362f * gj_wss_lobe(l, 442.0f, 0.0624f, 0.0374f)
         + 1.056f * gj_wss_lobe(l, 599.8f, 0.0264f, 0.0323f)
         - 0.065f * gj_wss_lobe(l, 501.1f, 0.0490f, 0.0382f);
}
GJ_INLINE float gj_wss_ybar(float l)
{
    GJ_NO_CONTRACT
    return 0.821f * gj_wss_lobe(l, 568.8f, 0.0213f, 0.0247f)
         + 0.286f * gj_wss_lobe(l, 530.9f, 0.0613f, 0.0322f);
}
GJ_INLINE float gj_wss_zbar(float l)
{
    GJ_NO_CONTRACT
    return 1.217f * gj_wss_lobe(l, 437.0f, 0.0845f, 0.0278f)
         + 0.681f * gj_wss_lobe(l, 459.0f, 0.0385f, 0.0725f);
}

#endif
