/* Counter-based random numbers: a sample's random number is a pure function of
 * (pixel, sample index, dimension, seed), so a render is reproducible bit for bit
 * and any range of samples can be rendered anywhere and merged (PHYSICS.md s. 6).
 *
 * Hash: pcg3d of Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT 2020:
 * three rounds of LCG + cross multiplies over a uint3, no state, no branches (it
 * vectorizes on PoCL's CPU device). */
#ifndef GJ_SAMPLING_RNG_H
#define GJ_SAMPLING_RNG_H

static inline uint3 gj_pcg3d(uint3 v)
{
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
    v ^= v >> 16u;
    v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
    return v;
}

/* Key of one camera sample: the pixel and the sample index (the seed is folded
 * into the sample index's high bits by the caller through gj_rng_key). */
typedef struct gj_rng { uint pixel, sample; } gj_rng;

static inline gj_rng gj_rng_key(uint pixel, uint sample, uint seed)
{
    gj_rng r;
    r.pixel = pixel;
    r.sample = sample ^ (seed * 0x9E3779B9u);
    return r;
}

/* Uniform float in [0, 1) for dimension `dim` (24 random bits, never 1). */
static inline float gj_rng_1d(gj_rng r, uint dim)
{
    uint3 h = gj_pcg3d((uint3)(r.pixel, r.sample, dim));
    return (float)(h.x >> 8) * (1.0f / 16777216.0f);
}

/* Two uniform floats from one hash (dimensions dim and dim+1 are consumed). */
static inline float2 gj_rng_2d(gj_rng r, uint dim)
{
    uint3 h = gj_pcg3d((uint3)(r.pixel, r.sample, dim));
    return (float2)((float)(h.x >> 8), (float)(h.y >> 8)) * (1.0f / 16777216.0f);
}

/* Dimension layout of one path: a fixed block per vertex, so that changing the
 * number of random numbers one vertex uses does not reshuffle later vertices. */
#define GJ_DIM_PIXEL      0u   /* 2: position inside the pixel */
#define GJ_DIM_LAMBDA     2u   /* 1: wavelength rotation */
#define GJ_DIM_VERTEX0    4u
#define GJ_DIM_PER_VERTEX 8u
#define GJ_DIM_LIGHT_PICK 0u   /* offsets inside a vertex block */
#define GJ_DIM_LIGHT_POS  1u   /* 2 */
#define GJ_DIM_LOBE       3u
#define GJ_DIM_BSDF       4u   /* 2 */
#define GJ_DIM_RR         6u
#define GJ_DIM_ALPHA      7u

static inline uint gj_vertex_dim(int vertex, uint offset)
{
    return GJ_DIM_VERTEX0 + (uint)vertex * GJ_DIM_PER_VERTEX + offset;
}

#endif
