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
 * stays unbiased while its variance falls faster than 1/spp. Dimensions 3 and 4
 * of the same index (gj_rng_joint) serve the BSDF sample of the path's first
 * vertex that is not smooth only, dimension 5 (gj_rng_joint_rr) its first Russian
 * roulette (below). The other dimensions (gj_rng_1d,
 * gj_rng_2d: light, BSDF, roulette) are independent uniform numbers unless
 * GJ_DIM_SOBOL_END says otherwise (below).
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

/* Bit-reversed Sobol dimensions 3 and 4 (Joe-Kuo new-joe-kuo-6.21201 d = 4: s = 3, a = 1,
 * m = 1, 3, 1; d = 5: s = 3, a = 2, m = 1, 1, 1), by nibbles as gj_sobol2_nibbles (made by
 * the Bratley-Fox recurrence, tests/test_cl_sampling.c checks them against it). */
__constant uint gj_sobol3_nibbles[8][16] = {
    0x00000000u, 0x00000001u, 0x00000003u, 0x00000002u, 0x00000004u, 0x00000005u, 0x00000007u, 0x00000006u,
    0x0000000au, 0x0000000bu, 0x00000009u, 0x00000008u, 0x0000000eu, 0x0000000fu, 0x0000000du, 0x0000000cu,
    0x00000000u, 0x0000001fu, 0x0000002eu, 0x00000031u, 0x00000045u, 0x0000005au, 0x0000006bu, 0x00000074u,
    0x000000c9u, 0x000000d6u, 0x000000e7u, 0x000000f8u, 0x0000008cu, 0x00000093u, 0x000000a2u, 0x000000bdu,
    0x00000000u, 0x0000011bu, 0x000002a4u, 0x000003bfu, 0x0000079au, 0x00000681u, 0x0000053eu, 0x00000425u,
    0x00000b67u, 0x00000a7cu, 0x000009c3u, 0x000008d8u, 0x00000cfdu, 0x00000de6u, 0x00000e59u, 0x00000f42u,
    0x00000000u, 0x0000101eu, 0x0000302du, 0x00002033u, 0x00004041u, 0x0000505fu, 0x0000706cu, 0x00006072u,
    0x0000a0c3u, 0x0000b0ddu, 0x000090eeu, 0x000080f0u, 0x0000e082u, 0x0000f09cu, 0x0000d0afu, 0x0000c0b1u,
    0x00000000u, 0x0001f104u, 0x0002e28au, 0x0003138eu, 0x000457dfu, 0x0005a6dbu, 0x0006b555u, 0x00074451u,
    0x000c9baeu, 0x000d6aaau, 0x000e7924u, 0x000f8820u, 0x0008cc71u, 0x00093d75u, 0x000a2efbu, 0x000bdfffu,
    0x00000000u, 0x0011a105u, 0x002a7289u, 0x003bd38cu, 0x0079e7dbu, 0x006846deu, 0x00539552u, 0x00423457u,
    0x00b6dba4u, 0x00a77aa1u, 0x009ca92du, 0x008d0828u, 0x00cf3c7fu, 0x00de9d7au, 0x00e54ef6u, 0x00f4eff3u,
    0x00000000u, 0x0100011au, 0x030002a7u, 0x020003bdu, 0x0400079eu, 0x05000684u, 0x07000539u, 0x06000423u,
    0x0a000b6du, 0x0b000a77u, 0x090009cau, 0x080008d0u, 0x0e000cf3u, 0x0f000de9u, 0x0d000e54u, 0x0c000f4eu,
    0x00000000u, 0x1f001001u, 0x2e003003u, 0x31002002u, 0x45004004u, 0x5a005005u, 0x6b007007u, 0x74006006u,
    0xc900a00au, 0xd600b00bu, 0xe7009009u, 0xf8008008u, 0x8c00e00eu, 0x9300f00fu, 0xa200d00du, 0xbd00c00cu
};
__constant uint gj_sobol4_nibbles[8][16] = {
    0x00000000u, 0x00000001u, 0x00000002u, 0x00000003u, 0x00000004u, 0x00000005u, 0x00000006u, 0x00000007u,
    0x0000000du, 0x0000000cu, 0x0000000fu, 0x0000000eu, 0x00000009u, 0x00000008u, 0x0000000bu, 0x0000000au,
    0x00000000u, 0x0000001fu, 0x0000003bu, 0x00000024u, 0x0000005eu, 0x00000041u, 0x00000065u, 0x0000007au,
    0x000000b9u, 0x000000a6u, 0x00000082u, 0x0000009du, 0x000000e7u, 0x000000f8u, 0x000000dcu, 0x000000c3u,
    0x00000000u, 0x0000015au, 0x000003f4u, 0x000002aeu, 0x00000685u, 0x000007dfu, 0x00000571u, 0x0000042bu,
    0x00000d0fu, 0x00000c55u, 0x00000efbu, 0x00000fa1u, 0x00000b8au, 0x00000ad0u, 0x0000087eu, 0x00000924u,
    0x00000000u, 0x0000115bu, 0x000023f6u, 0x000032adu, 0x00004681u, 0x000057dau, 0x00006577u, 0x0000742cu,
    0x0000dd02u, 0x0000cc59u, 0x0000fef4u, 0x0000efafu, 0x00009b83u, 0x00008ad8u, 0x0000b875u, 0x0000a92eu,
    0x00000000u, 0x0001e144u, 0x000393cdu, 0x00027289u, 0x0005a6dfu, 0x0004479bu, 0x00063512u, 0x0007d456u,
    0x000b4dbbu, 0x000aacffu, 0x0008de76u, 0x00093f32u, 0x000eeb64u, 0x000f0a20u, 0x000d78a9u, 0x000c99edu,
    0x00000000u, 0x0014401eu, 0x003cd039u, 0x00289027u, 0x006df05au, 0x0079b044u, 0x00512063u, 0x0045607du,
    0x00dbb0b4u, 0x00cff0aau, 0x00e7608du, 0x00f32093u, 0x00b640eeu, 0x00a200f0u, 0x008a90d7u, 0x009ed0c9u,
    0x00000000u, 0x0101e145u, 0x020393cfu, 0x0302728au, 0x0405a6dbu, 0x0504479eu, 0x06063514u, 0x0707d451u,
    0x0d0b4db6u, 0x0c0aacf3u, 0x0f08de79u, 0x0e093f3cu, 0x090eeb6du, 0x080f0a28u, 0x0b0d78a2u, 0x0a0c99e7u,
    0x00000000u, 0x1f144001u, 0x3b3cd002u, 0x24289003u, 0x5e6df004u, 0x4179b005u, 0x65512006u, 0x7a456007u,
    0xb9dbb00du, 0xa6cff00cu, 0x82e7600fu, 0x9df3200eu, 0xe7b64009u, 0xf8a20008u, 0xdc8a900bu, 0xc39ed00au
};

GJ_INLINE uint gj_sobol3_reversed(uint n)
{
    uint r = 0u;
    for (int c = 0; c < 8; c++) r ^= gj_sobol3_nibbles[c][(n >> (4 * c)) & 15u];
    return r;
}

GJ_INLINE uint gj_sobol4_reversed(uint n)
{
    uint r = 0u;
    for (int c = 0; c < 8; c++) r ^= gj_sobol4_nibbles[c][(n >> (4 * c)) & 15u];
    return r;
}

/* Bit-reversed Sobol dimension 5 (Joe-Kuo d = 6: s = 4, a = 1, m = 1, 1, 3, 3), by nibbles. */
__constant uint gj_sobol5_nibbles[8][16] = {
    0x00000000u, 0x00000001u, 0x00000002u, 0x00000003u, 0x00000006u, 0x00000007u, 0x00000004u, 0x00000005u,
    0x0000000cu, 0x0000000du, 0x0000000eu, 0x0000000fu, 0x0000000au, 0x0000000bu, 0x00000008u, 0x00000009u,
    0x00000000u, 0x00000013u, 0x00000024u, 0x00000037u, 0x0000006au, 0x00000079u, 0x0000004eu, 0x0000005du,
    0x000000dfu, 0x000000ccu, 0x000000fbu, 0x000000e8u, 0x000000b5u, 0x000000a6u, 0x00000091u, 0x00000082u,
    0x00000000u, 0x00000107u, 0x0000020eu, 0x00000309u, 0x00000615u, 0x00000712u, 0x0000041bu, 0x0000051cu,
    0x00000c28u, 0x00000d2fu, 0x00000e26u, 0x00000f21u, 0x00000a3du, 0x00000b3au, 0x00000833u, 0x00000934u,
    0x00000000u, 0x00001379u, 0x000024fbu, 0x00003782u, 0x00006b6du, 0x00007814u, 0x00004f96u, 0x00005cefu,
    0x0000ddd1u, 0x0000cea8u, 0x0000f92au, 0x0000ea53u, 0x0000b6bcu, 0x0000a5c5u, 0x00009247u, 0x0000813eu,
    0x00000000u, 0x00010012u, 0x00020026u, 0x00030034u, 0x0006006cu, 0x0007007eu, 0x0004004au, 0x00050058u,
    0x000c00d3u, 0x000d00c1u, 0x000e00f5u, 0x000f00e7u, 0x000a00bfu, 0x000b00adu, 0x00080099u, 0x0009008bu,
    0x00000000u, 0x00130114u, 0x0024022au, 0x0037033eu, 0x006a067fu, 0x0079076bu, 0x004e0455u, 0x005d0541u,
    0x00df0cf7u, 0x00cc0de3u, 0x00fb0eddu, 0x00e80fc9u, 0x00b50a88u, 0x00a60b9cu, 0x009108a2u, 0x008209b6u,
    0x00000000u, 0x0107127eu, 0x020e26f5u, 0x0309348bu, 0x06156d78u, 0x07127f06u, 0x041b4b8du, 0x051c59f3u,
    0x0c28d1f9u, 0x0d2fc387u, 0x0e26f70cu, 0x0f21e572u, 0x0a3dbc81u, 0x0b3aaeffu, 0x08339a74u, 0x0934880au,
    0x00000000u, 0x1378136bu, 0x24f924ddu, 0x378137b6u, 0x6b6b6b01u, 0x7813786au, 0x4f924fdcu, 0x5cea5cb7u,
    0xdddddd02u, 0xcea5ce69u, 0xf924f9dfu, 0xea5ceab4u, 0xb6b6b603u, 0xa5cea568u, 0x924f92deu, 0x813781b5u
};

GJ_INLINE uint gj_sobol5_reversed(uint n)
{
    uint r = 0u;
    for (int c = 0; c < 8; c++) r ^= gj_sobol5_nibbles[c][(n >> (4 * c)) & 15u];
    return r;
}

GJ_INLINE float gj_u32_to_unit(uint v)
{
    return (float)(v >> 8) * (1.0f / 16777216.0f); /* 24 bits: [0, 1), never 1 */
}

/* Wavelength groups (an experiment, bench/chroma.md; default 1: off): -DGJ_LAMBDA_GROUP=K makes K
 * consecutive samples of a pixel share every random number of their path (the key's sample
 * index is sample / K) and put their wavelengths' u on a K-point lattice (u + j / K mod 1), so
 * K work-items, one wavelength each, follow one path as hero wavelengths do in one work-item.
 * Unbiased (each sample's numbers stay uniform); measured on glass_metal at K = 2: chroma -26%,
 * luminance +60% per sample; not adopted. */
#ifndef GJ_LAMBDA_GROUP
#define GJ_LAMBDA_GROUP 1u
#endif

/* The index of key r's sample in its pixel's camera net: the sample index, shuffled per pixel
 * and seed. gj_rng_camera, gj_rng_joint and gj_rng_joint_rr take the Sobol dimensions of this
 * one index; a path keeps it (path state field net) so that its joint numbers later on hash
 * and shuffle no more (a pcg3d and two bit reversals each: 114 of glass_metal's kernel
 * instructions per sample, bench/kernel_instructions.sh). */
GJ_INLINE uint gj_rng_net_index(gj_rng r)
{
    return gj_shuffle_index(r.sample, gj_pcg3d((uint3)(r.pixel, GJ_DIM_PIXEL, r.seed)).x);
}

/* The camera sample's three numbers, jointly stratified: (x, y) the position in
 * the pixel, z the wavelength's u. The first three Sobol dimensions of one
 * shuffled index, each Owen-scrambled: every aligned block of 2^k samples of a
 * pixel is a (0,k,2)-net in (x, y) and a (1,k,3)-net in (x, y, z), so the
 * samples of a pixel that hit an object (an edge through the pixel) still have
 * stratified wavelengths (one wavelength per path: a bright emitter's edge pixels
 * otherwise carry most of the image's error). n: the sample's net index,
 * gj_rng_net_index(r); gj_rng_camera below computes it. */
GJ_INLINE float4 gj_rng_camera_at(gj_rng r, uint n)
{
    uint3 s = gj_pcg3d((uint3)(r.pixel, GJ_DIM_PIXEL, r.seed));
    uint sz = gj_pcg3d((uint3)(r.pixel, GJ_DIM_LAMBDA, r.seed)).x;
    uint x = gj_reverse_bits(gj_lk_scramble(n, s.y));
    uint y = gj_reverse_bits(gj_lk_scramble(gj_sobol1_reversed(n), s.z));
    uint z = gj_reverse_bits(gj_lk_scramble(gj_sobol2_reversed(n), sz));
    return (float4)(gj_u32_to_unit(x), gj_u32_to_unit(y), gj_u32_to_unit(z), 0.0f);
}

GJ_INLINE float4 gj_rng_camera(gj_rng r)
{
    return gj_rng_camera_at(r, gj_rng_net_index(r));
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

/* The pair that joins the camera sample's net: dimensions 3 and 4 of the same shuffled Sobol
 * index as gj_rng_camera, each Owen-scrambled with its own seed, so that (x, y, lambda, u1, u2)
 * of a pixel's 2^k aligned samples are one 5D net (each point uniform in [0,1)^5, its u1, u2
 * independent of x, y, lambda and of the hashed dimensions). It serves the BSDF sample of the
 * path's first vertex that is not smooth only (kernels/shade/bsdf_bounce.h, flag
 * GJ_PATH_JOINT_USED: used once per path; the smooth vertices before it use no (u1, u2)).
 * One wavelength per path leaves chroma noise where a path's brightness swings with that
 * direction (a diffuse floor under glass: the caustic; glossy metal: the highlight), as the
 * product of the direction's and the wavelength's variation; in one net the pairs
 * (direction, wavelength) of a pixel are stratified jointly, not paired at random
 * (bench/chroma.md). GJ_DIM_JOINT is the scramble's dimension id (an id no other dimension
 * uses); -DGJ_DIM_JOINT=0: no joint pair, the sampling before (tests). n: the sample's net
 * index, gj_rng_net_index(r). */
#ifndef GJ_DIM_JOINT
#define GJ_DIM_JOINT 0x4a4f494eu
#endif

GJ_INLINE float2 gj_rng_joint(gj_rng r, uint n)
{
    uint2 s = gj_pcg3d((uint3)(r.pixel, GJ_DIM_JOINT, r.seed)).xy;
    uint x = gj_reverse_bits(gj_lk_scramble(gj_sobol3_reversed(n), s.x));
    uint y = gj_reverse_bits(gj_lk_scramble(gj_sobol4_reversed(n), s.y));
    return (float2)(gj_u32_to_unit(x), gj_u32_to_unit(y));
}

/* Sobol dimension 5 of the same index: the path's first Russian roulette decision
 * (kernels/shade/roulette.h, flag GJ_PATH_JOINT_RR_USED: once per path), so that of a
 * pixel's samples that reach it with survival probability q, a share q survives up to the
 * net's stratification instead of a binomial draw, jointly with the wavelength and the
 * first direction. n: gj_rng_net_index(r). */
GJ_INLINE float gj_rng_joint_rr(gj_rng r, uint n)
{
    uint s = gj_pcg3d((uint3)(r.pixel, GJ_DIM_JOINT + 1u, r.seed)).x;
    return gj_u32_to_unit(gj_reverse_bits(gj_lk_scramble(gj_sobol5_reversed(n), s)));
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
