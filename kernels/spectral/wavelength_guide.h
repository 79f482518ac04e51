/* Per-pixel guided wavelength pdf (--spectral-guide, bench/chroma.md "Guided wavelength pdf").
 *
 * The pdf is today's p0 (wavelength.h) times a piecewise-constant factor over GJ_GUIDE_BINS
 * bins of equal p0 mass (bin j = [e_j, e_{j+1}), e_j = the p0 quantile j / K, e_0 = 360,
 * e_K = 830), one set of factors per tile of pixels:
 *
 *   p(lambda) = p0(lambda) K (C_{k+1} - C_k),   k the bin of lambda,
 *
 * C_0 = 0 < C_1 < ... < C_K = 1 the tile's cumulated bin masses, each bin's mass
 * C_{k+1} - C_k >= alpha / K (the host mixes the guide with p0: host/film/spectral_guide.c),
 * so p >= alpha p0. Sampling maps the camera net's u monotonically: the bin k of u in the
 * C's, then u' = (k + (u - C_k) / (C_{k+1} - C_k)) / K, inverted by p0's CDF (inside bin k):
 * the per-pixel stratification of u is kept. The path's sample is multiplied by
 * p0 / p = 1 / (K (C_{k+1} - C_k)) (write_samples), so the film's 1/p0 stays right.
 *
 * Table (floats, the wl_guide scene buffer):
 *   [0]                    1: guided, 0: off (the whole table is this one float)
 *   [1]                    tile size in pixels (square tiles)
 *   [2]                    tiles per row
 *   [3]                    image width
 *   [4 .. 4 + K - 2]       interior edges e_1 .. e_{K-1} (nm)
 *   [GJ_GUIDE_HEADER + t K + j - 1]   C_j of tile t, j = 1 .. K
 * This header also compiles as C (the host's tests). */
#ifndef GJ_SPECTRAL_WAVELENGTH_GUIDE_H
#define GJ_SPECTRAL_WAVELENGTH_GUIDE_H

#include "compat.h"

#define GJ_GUIDE_BINS 16

/* Where p0 / p goes: 0 (default) the finished sample (write_samples), so that Russian roulette
 * sees the same throughput as without the guide; 1 the path's initial scalar weight w
 * (generate), so that roulette follows the weighted contribution (bench/chroma.md). */
#ifndef GJ_GUIDE_WEIGHT_IN_W
#define GJ_GUIDE_WEIGHT_IN_W 0
#endif
#define GJ_GUIDE_HEADER 20   /* 4 + 15 edges, padded to 4 floats */

#ifdef __OPENCL_VERSION__
#define GJ_GUIDE_BELOW(x) nextafter((x), 0.0f)
#else
#include <math.h>
#define GJ_GUIDE_BELOW(x) nextafterf((x), 0.0f)
#endif

/* The tile's C_1 .. C_K. */
GJ_INLINE __global const float *gj_guide_tile(__global const float *g, unsigned int pixel)
{
    unsigned int tile = (unsigned int)g[1], tiles_x = (unsigned int)g[2], width = (unsigned int)g[3];
    unsigned int x = pixel % width, y = pixel / width;
    return g + GJ_GUIDE_HEADER + (size_t)((y / tile) * tiles_x + x / tile) * GJ_GUIDE_BINS;
}

/* u (in [0, 1)) mapped so that p0's CDF inverted at the result samples the guided pdf; *bin:
 * the bin (for gj_guide_keep_in_bin). */
GJ_INLINE float gj_guide_map_u(__global const float *g, unsigned int pixel, float u, int *bin)
{
    GJ_NO_CONTRACT
    __global const float *c = gj_guide_tile(g, pixel);
    /* k = #{j in 1..K-1 : C_j <= u}, C_j = c[j - 1]: a fixed binary search (K = 16). */
    int k = 0;
    k += 8 & -(int)(c[k + 7] <= u);
    k += 4 & -(int)(c[k + 3] <= u);
    k += 2 & -(int)(c[k + 1] <= u);
    k += 1 & -(int)(c[k] <= u);
    float lo = k > 0 ? c[k - 1] : 0.0f;
    float f = (u - lo) / (c[k] - lo);
    if (!(f >= 0.0f)) f = 0.0f;
    if (f > 1.0f) f = 1.0f;
    *bin = k;
    return ((float)k + f) * (1.0f / GJ_GUIDE_BINS);
}

/* The wavelength sampled in bin k kept in [e_k, e_{k+1}), where gj_guide_weight finds bin k:
 * float rounding of the map's u' at a bin's end (f = 1, or the CDF inversion's last ulp) can
 * give the next bin's edge itself (~1e-6 of the samples, tests/test_host_wavelength_guide.c);
 * so the weight is always that of the bin whose mass sampled it. */
GJ_INLINE float gj_guide_keep_in_bin(__global const float *g, int k, float lambda)
{
    __global const float *e = g + 4;   /* e_j = e[j - 1] */
    if (k > 0 && lambda < e[k - 1]) lambda = e[k - 1];
    if (k < GJ_GUIDE_BINS - 1 && !(lambda < e[k])) lambda = GJ_GUIDE_BELOW(e[k]);
    return lambda;
}

/* p0(lambda) / p(lambda) of the pixel's guided pdf. */
GJ_INLINE float gj_guide_weight(__global const float *g, unsigned int pixel, float lambda)
{
    GJ_NO_CONTRACT
    __global const float *e = g + 4;   /* e_j = e[j - 1] */
    int k = 0;
    k += 8 & -(int)(e[k + 7] <= lambda);
    k += 4 & -(int)(e[k + 3] <= lambda);
    k += 2 & -(int)(e[k + 1] <= lambda);
    k += 1 & -(int)(e[k] <= lambda);
    __global const float *c = gj_guide_tile(g, pixel);
    float lo = k > 0 ? c[k - 1] : 0.0f;
    return 1.0f / ((float)GJ_GUIDE_BINS * (c[k] - lo));
}

#endif
