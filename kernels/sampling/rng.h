/* Random numbers of a path: a sample's random number is a pure function of
 * (pixel, sample index, dimension, seed), so a render is reproducible bit for bit
 * and any range of samples can be rendered anywhere and merged (PHYSICS.md s. 6).
 *
 * The camera sample (position in the pixel, the wavelength's u: gj_rng_camera) is
 * the first three dimensions of the Sobol sequence of the pixel's sample index,
 * index-shuffled and Owen-scrambled per (pixel, seed) with hashes: B. Burley,
 * "Practical Hash-based Owen Scrambling", JCGT 9(4) 2020. Any 2^k consecutive
 * samples of a pixel starting at a multiple of 2^k are a (0,k,2)-net in the
 * position and a (1,k,3)-net with the wavelength, and every single point is
 * uniform over the scrambles (the scramble adds a uniform seed), so the estimator
 * stays unbiased while its variance falls faster than 1/spp. The other
 * dimensions (gj_rng_1d, gj_rng_2d: light, BSDF, roulette) are independent
 * uniform numbers unless GJ_DIM_SOBOL_END says otherwise (below).
 *
 * Hash: pcg3d of Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT
 * 2020. No loops with data-dependent trip counts (PoCL's vectorizer gives up on
 * those). tests/test_cl_sampling.c checks the nets and the uniformity. */
#ifndef GJ_SAMPLING_RNG_H
#define GJ_SAMPLING_RNG_H

#include "compat.h"

GJ_INLINE uint3 gj_pcg3d(uint3 v)
{
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
    v ^= v >> 16u;
    v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
    return v;
}

/* Dimension layout of one path: a fixed block per vertex, so that changing the
 * number of random numbers one vertex uses does not reshuffle later vertices. */
#define GJ_DIM_PIXEL      0u   /* 2: position inside the pixel */
#define GJ_DIM_LAMBDA     2u   /* 1: wavelength (gj_rng_camera) */
#define GJ_DIM_VERTEX0    4u
#define GJ_DIM_PER_VERTEX 8u
#define GJ_DIM_LIGHT_PICK 0u   /* offsets inside a vertex block */
#define GJ_DIM_LIGHT_POS  1u   /* 2 */
#define GJ_DIM_LOBE       3u
#define GJ_DIM_BSDF       4u   /* 2 */
#define GJ_DIM_RR         6u
#define GJ_DIM_ALPHA      7u

/* Key of one camera sample: its pixel, its sample index inside the pixel (the
 * sequence index) and the render seed. */
typedef struct gj_rng { uint pixel, sample, seed; } gj_rng;

GJ_INLINE gj_rng gj_rng_key(uint pixel, uint sample, uint seed)
{
    gj_rng r;
    r.pixel = pixel;
    r.sample = sample;
    r.seed = seed;
    return r;
}

#if defined(GJ_PORTABLE_BITREVERSE) && GJ_PORTABLE_BITREVERSE
/* The 32-bit reversal as four table lookups (bytes reversed, then swapped): the same
 * function, in a form that compilers do not turn into the llvm.bitreverse intrinsic, which
 * some OpenCL implementations cannot run (Oclgrind 21.10; host/cl/quirks.h). The mask-and-
 * shift form below stays the default: one instruction where the target has it. */
__constant uchar gj_reverse_byte[256] = {
#define GJ_R2(n) n, n + 2 * 64, n + 1 * 64, n + 3 * 64
#define GJ_R4(n) GJ_R2(n), GJ_R2(n + 2 * 16), GJ_R2(n + 1 * 16), GJ_R2(n + 3 * 16)
#define GJ_R6(n) GJ_R4(n), GJ_R4(n + 2 * 4), GJ_R4(n + 1 * 4), GJ_R4(n + 3 * 4)
    GJ_R6(0), GJ_R6(2), GJ_R6(1), GJ_R6(3)
#undef GJ_R6
#undef GJ_R4
#undef GJ_R2
};

GJ_INLINE uint gj_reverse_bits(uint x)
{
    return ((uint)gj_reverse_byte[x & 0xffu] << 24) | ((uint)gj_reverse_byte[(x >> 8) & 0xffu] << 16) |
           ((uint)gj_reverse_byte[(x >> 16) & 0xffu] << 8) | (uint)gj_reverse_byte[x >> 24];
}
#else
GJ_INLINE uint gj_reverse_bits(uint x)
{
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x >> 8) & 0x00ff00ffu);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x >> 4) & 0x0f0f0f0fu);
    x = ((x & 0x33333333u) << 2) | ((x >> 2) & 0x33333333u);
    x = ((x & 0x55555555u) << 1) | ((x >> 1) & 0x55555555u);
    return x;
}
#endif

/* A Laine-Karras style hash: a bijection of 32-bit words in which bit j of the
 * result is bit j of x flipped by a function of the lower bits and the seed
 * (adds, odd multiplies, x ^= x * even). On bit-reversed fixed-point values this
 * is a nested (Owen) scramble; the add makes the result uniform for a uniform
 * seed. Constants: N. Vegdahl's improved variant of Burley's (2020) hash. */
GJ_INLINE uint gj_lk_scramble(uint x, uint seed)
{
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

/* Owen-scrambled shuffle of the sample index: maps every aligned block of 2^k
 * indices onto an aligned block of 2^k indices, so prefixes stay nets. */
GJ_INLINE uint gj_shuffle_index(uint n, uint seed)
{
    return gj_reverse_bits(gj_lk_scramble(gj_reverse_bits(n), seed));
}

/* Bit-reversed Sobol dimension 1 (Pascal matrix): the XOR of the reversed
 * direction numbers rv_b = (1 + X)^b (bit k <-> X^k) over the set bits b of n.
 * Since (1 + X)^b = X^b prod_{j in b} (1 + X^-(2^j)) over GF(2), five butterfly
 * steps compute it (no 32-step loop). */
GJ_INLINE uint gj_sobol1_reversed(uint n)
{
    n ^= (n & 0xaaaaaaaau) >> 1;
    n ^= (n & 0xccccccccu) >> 2;
    n ^= (n & 0xf0f0f0f0u) >> 4;
    n ^= (n & 0xff00ff00u) >> 8;
    n ^= (n & 0xffff0000u) >> 16;
    return n;
}

/* Bit-reversed Sobol dimension 2 (Joe-Kuo: s = 2, a = 1, m = 1, 3; reversed
 * direction numbers rv_0 = 1, rv_1 = 3, rv_k = rv_{k-1} ^ rv_{k-2} ^ (rv_{k-2} << 2)),
 * by nibbles: gj_sobol2_nibbles[c][v] is the XOR of rv_{4c+b} over the set bits
 * b of v (made by the recurrence; tested against it on the host). */
__constant uint gj_sobol2_nibbles[8][16] = {
    0x00000000u, 0x00000001u, 0x00000003u, 0x00000002u, 0x00000006u, 0x00000007u, 0x00000005u, 0x00000004u,
    0x00000009u, 0x00000008u, 0x0000000au, 0x0000000bu, 0x0000000fu, 0x0000000eu, 0x0000000cu, 0x0000000du,
    0x00000000u, 0x00000017u, 0x0000003au, 0x0000002du, 0x00000071u, 0x00000066u, 0x0000004bu, 0x0000005cu,
    0x000000a3u, 0x000000b4u, 0x00000099u, 0x0000008eu, 0x000000d2u, 0x000000c5u, 0x000000e8u, 0x000000ffu,
    0x00000000u, 0x00000116u, 0x00000339u, 0x0000022fu, 0x00000677u, 0x00000761u, 0x0000054eu, 0x00000458u,
    0x000009aau, 0x000008bcu, 0x00000a93u, 0x00000b85u, 0x00000fddu, 0x00000ecbu, 0x00000ce4u, 0x00000df2u,
    0x00000000u, 0x00001601u, 0x00003903u, 0x00002f02u, 0x00007706u, 0x00006107u, 0x00004e05u, 0x00005804u,
    0x0000aa09u, 0x0000bc08u, 0x0000930au, 0x0000850bu, 0x0000dd0fu, 0x0000cb0eu, 0x0000e40cu, 0x0000f20du,
    0x00000000u, 0x00010117u, 0x0003033au, 0x0002022du, 0x00060671u, 0x00070766u, 0x0005054bu, 0x0004045cu,
    0x000909a3u, 0x000808b4u, 0x000a0a99u, 0x000b0b8eu, 0x000f0fd2u, 0x000e0ec5u, 0x000c0ce8u, 0x000d0dffu,
    0x00000000u, 0x00171616u, 0x003a3939u, 0x002d2f2fu, 0x00717777u, 0x00666161u, 0x004b4e4eu, 0x005c5858u,
    0x00a3aaaau, 0x00b4bcbcu, 0x00999393u, 0x008e8585u, 0x00d2ddddu, 0x00c5cbcbu, 0x00e8e4e4u, 0x00fff2f2u,
    0x00000000u, 0x01170001u, 0x033a0003u, 0x022d0002u, 0x06710006u, 0x07660007u, 0x054b0005u, 0x045c0004u,
    0x09a30009u, 0x08b40008u, 0x0a99000au, 0x0b8e000bu, 0x0fd2000fu, 0x0ec5000eu, 0x0ce8000cu, 0x0dff000du,
    0x00000000u, 0x16160017u, 0x3939003au, 0x2f2f002du, 0x77770071u, 0x61610066u, 0x4e4e004bu, 0x5858005cu,
    0xaaaa00a3u, 0xbcbc00b4u, 0x93930099u, 0x8585008eu, 0xdddd00d2u, 0xcbcb00c5u, 0xe4e400e8u, 0xf2f200ffu
};

GJ_INLINE uint gj_sobol2_reversed(uint n)
{
    uint r = 0u;
    for (int c = 0; c < 8; c++) r ^= gj_sobol2_nibbles[c][(n >> (4 * c)) & 15u];
    return r;
}

GJ_INLINE float gj_u32_to_unit(uint v)
{
    return (float)(v >> 8) * (1.0f / 16777216.0f); /* 24 bits: [0, 1), never 1 */
}

/* The camera sample's three numbers, jointly stratified: (x, y) the position in
 * the pixel, z the wavelength's u. The first three Sobol dimensions of one
 * shuffled index, each Owen-scrambled: every aligned block of 2^k samples of a
 * pixel is a (0,k,2)-net in (x, y) and a (1,k,3)-net in (x, y, z), so the
 * samples of a pixel that hit an object (an edge through the pixel) still have
 * stratified wavelengths (one wavelength per path: a bright emitter's edge pixels
 * otherwise carry most of the image's error). */
GJ_INLINE float4 gj_rng_camera(gj_rng r)
{
    uint3 s = gj_pcg3d((uint3)(r.pixel, GJ_DIM_PIXEL, r.seed));
    uint sz = gj_pcg3d((uint3)(r.pixel, GJ_DIM_LAMBDA, r.seed)).x;
    uint n = gj_shuffle_index(r.sample, s.x);
    uint x = gj_reverse_bits(gj_lk_scramble(n, s.y));
    uint y = gj_reverse_bits(gj_lk_scramble(gj_sobol1_reversed(n), s.z));
    uint z = gj_reverse_bits(gj_lk_scramble(gj_sobol2_reversed(n), sz));
    return (float4)(gj_u32_to_unit(x), gj_u32_to_unit(y), gj_u32_to_unit(z), 0.0f);
}

/* One Owen-scrambled, index-shuffled Sobol pair (dimensions 0 and 1 of the
 * sequence) of the pixel's sample index, for the dimension pair `dim`. */
GJ_INLINE float2 gj_rng_sobol_pair(gj_rng r, uint dim)
{
    uint3 s = gj_pcg3d((uint3)(r.pixel, dim, r.seed));
    uint n = gj_shuffle_index(r.sample, s.x);
    uint x = gj_reverse_bits(gj_lk_scramble(n, s.y));
    uint y = gj_reverse_bits(gj_lk_scramble(gj_sobol1_reversed(n), s.z));
    return (float2)(gj_u32_to_unit(x), gj_u32_to_unit(y));
}

/* Dimensions below GJ_DIM_SOBOL_END are stratified per pixel like the camera
 * sample (Sobol pairs); the others are independent uniform numbers (a hash of
 * the pixel, the sample index with the seed folded in, and the dimension).
 * Default 0: on the Cornell box, Sobol pairs for the first surface vertex's light
 * and BSDF samples (-DGJ_DIM_SOBOL_END=20) lowered RMSE by only ~1% (the noise
 * left is mostly the one wavelength per path), for more integer work per vertex. */
#ifndef GJ_DIM_SOBOL_END
#define GJ_DIM_SOBOL_END 0u
#endif

GJ_INLINE float gj_rng_1d(gj_rng r, uint dim)
{
    if (dim < GJ_DIM_SOBOL_END) {
        uint2 s = gj_pcg3d((uint3)(r.pixel, dim, r.seed)).xy;
        uint n = gj_shuffle_index(r.sample, s.x);
        return gj_u32_to_unit(gj_reverse_bits(gj_lk_scramble(n, s.y)));
    }
    uint3 h = gj_pcg3d((uint3)(r.pixel, r.sample ^ (r.seed * 0x9E3779B9u), dim));
    return gj_u32_to_unit(h.x);
}

/* Two uniform floats (dimensions dim and dim+1 are consumed). */
GJ_INLINE float2 gj_rng_2d(gj_rng r, uint dim)
{
    if (dim < GJ_DIM_SOBOL_END) return gj_rng_sobol_pair(r, dim);
    uint3 h = gj_pcg3d((uint3)(r.pixel, r.sample ^ (r.seed * 0x9E3779B9u), dim));
    return (float2)(gj_u32_to_unit(h.x), gj_u32_to_unit(h.y));
}

GJ_INLINE uint gj_vertex_dim(int vertex, uint offset)
{
    return GJ_DIM_VERTEX0 + (uint)vertex * GJ_DIM_PER_VERTEX + offset;
}

#endif
