/* Path state of the wavefront integrator: one float buffer of slots, each slot the fields
 * of path_state_fields.h (their offsets, sizes and accessors are generated from that list).
 *
 * Blocked structure of arrays: slots in blocks of GJ_STATE_BLOCK, each block holding all
 * fields, field-major inside (GJ_STATE_BLOCK consecutive floats per field): coalesced like
 * plain SoA on GPUs, and one work-group's state is one contiguous 14 KB range on CPUs
 * (measured on PoCL: fewer cache misses than rows of N floats). The buffer holds a multiple
 * of GJ_STATE_BLOCK slots. A stage takes its slot once, gj_slot_at(S, i), and reads and
 * writes fields through gj_get_<field>(slot) / gj_set_<field>(slot, value). */
#ifndef GJ_RENDER_PATH_STATE_H
#define GJ_RENDER_PATH_STATE_H

#include "render/path_state_fields.h"

/* Floats per field of each kind. */
#define GJ_PS_SIZE_F1 1
#define GJ_PS_SIZE_F3 3
#define GJ_PS_SIZE_F4 4
#define GJ_PS_SIZE_U1 1
#define GJ_PS_SIZE_I1 1
#define GJ_PS_SIZE_M3 18
#define GJ_PS_SIZE_MSTACK GJ_MEDIUM_STACK

/* GJ_PS_<name>: the first float of each field; GJ_STATE_FIELDS: floats per slot. */
enum gj_path_state_layout {
#define GJ_PS_OFFSET(name, kind) GJ_PS_##name, GJ_PS_##name##_last_ = GJ_PS_##name + GJ_PS_SIZE_##kind - 1,
    GJ_PATH_STATE_FIELDS(GJ_PS_OFFSET)
#undef GJ_PS_OFFSET
    GJ_STATE_FIELDS
};

#define GJ_STATE_BLOCK 64

#ifdef __OPENCL_VERSION__
#include "math/cmat3.h"

/* A slot: the address of its first float; field float k lies k * GJ_STATE_BLOCK beyond. */
typedef __global float *gj_slot;

GJ_INLINE gj_slot gj_slot_at(__global float *S, uint i)
{
    return S + ((size_t)(i / GJ_STATE_BLOCK) * GJ_STATE_FIELDS) * GJ_STATE_BLOCK + (i % GJ_STATE_BLOCK);
}

#define GJ_PS_AT(p, f) (p)[(size_t)(f) * GJ_STATE_BLOCK]

/* Accessors of each kind. */
#define GJ_PS_ACCESS_F1(name)                                                                       \
    GJ_INLINE float gj_get_##name(gj_slot p) { return GJ_PS_AT(p, GJ_PS_##name); }                  \
    GJ_INLINE void gj_set_##name(gj_slot p, float v) { GJ_PS_AT(p, GJ_PS_##name) = v; }
#define GJ_PS_ACCESS_U1(name)                                                                       \
    GJ_INLINE uint gj_get_##name(gj_slot p) { return as_uint(GJ_PS_AT(p, GJ_PS_##name)); }          \
    GJ_INLINE void gj_set_##name(gj_slot p, uint v) { GJ_PS_AT(p, GJ_PS_##name) = as_float(v); }
#define GJ_PS_ACCESS_I1(name)                                                                       \
    GJ_INLINE int gj_get_##name(gj_slot p) { return as_int(GJ_PS_AT(p, GJ_PS_##name)); }            \
    GJ_INLINE void gj_set_##name(gj_slot p, int v) { GJ_PS_AT(p, GJ_PS_##name) = as_float(v); }
#define GJ_PS_ACCESS_F3(name)                                                                       \
    GJ_INLINE float3 gj_get_##name(gj_slot p)                                                       \
    {                                                                                               \
        return (float3)(GJ_PS_AT(p, GJ_PS_##name), GJ_PS_AT(p, GJ_PS_##name + 1), GJ_PS_AT(p, GJ_PS_##name + 2)); \
    }                                                                                               \
    GJ_INLINE void gj_set_##name(gj_slot p, float3 v)                                               \
    {                                                                                               \
        GJ_PS_AT(p, GJ_PS_##name) = v.x; GJ_PS_AT(p, GJ_PS_##name + 1) = v.y; GJ_PS_AT(p, GJ_PS_##name + 2) = v.z; \
    }
#define GJ_PS_ACCESS_F4(name)                                                                       \
    GJ_INLINE float4 gj_get_##name(gj_slot p)                                                       \
    {                                                                                               \
        return (float4)(GJ_PS_AT(p, GJ_PS_##name), GJ_PS_AT(p, GJ_PS_##name + 1),                   \
                        GJ_PS_AT(p, GJ_PS_##name + 2), GJ_PS_AT(p, GJ_PS_##name + 3));              \
    }                                                                                               \
    GJ_INLINE void gj_set_##name(gj_slot p, float4 v)                                               \
    {                                                                                               \
        GJ_PS_AT(p, GJ_PS_##name) = v.x; GJ_PS_AT(p, GJ_PS_##name + 1) = v.y;                       \
        GJ_PS_AT(p, GJ_PS_##name + 2) = v.z; GJ_PS_AT(p, GJ_PS_##name + 3) = v.w;                   \
    }
#define GJ_PS_ACCESS_M3(name)                                                                       \
    GJ_INLINE cmat3 gj_get_##name(gj_slot p)                                                        \
    {                                                                                               \
        cmat3 m;                                                                                    \
        for (int k = 0; k < 9; k++)                                                                 \
            m.m[k] = (float2)(GJ_PS_AT(p, GJ_PS_##name + 2 * k), GJ_PS_AT(p, GJ_PS_##name + 2 * k + 1)); \
        return m;                                                                                   \
    }                                                                                               \
    GJ_INLINE void gj_set_##name(gj_slot p, cmat3 m)                                                \
    {                                                                                               \
        for (int k = 0; k < 9; k++) {                                                               \
            GJ_PS_AT(p, GJ_PS_##name + 2 * k) = m.m[k].x;                                           \
            GJ_PS_AT(p, GJ_PS_##name + 2 * k + 1) = m.m[k].y;                                       \
        }                                                                                           \
    }
#define GJ_PS_ACCESS_MSTACK(name)                                                                   \
    GJ_INLINE int gj_get_##name(gj_slot p, int k) { return as_int(GJ_PS_AT(p, GJ_PS_##name + k)); } \
    GJ_INLINE void gj_set_##name(gj_slot p, int k, int v) { GJ_PS_AT(p, GJ_PS_##name + k) = as_float(v); }

#define GJ_PS_ACCESS(name, kind) GJ_PS_ACCESS_##kind(name)
GJ_PATH_STATE_FIELDS(GJ_PS_ACCESS)
#undef GJ_PS_ACCESS
#endif /* __OPENCL_VERSION__ */

#endif
