/* Path state of the wavefront integrator, structure of arrays: one float buffer
 * `S`; field f of path slot i is GJ_SF(S, N, f, i) (blocked SoA, below)
 * (integers are stored bit for bit with as_float/as_uint). Each slot holds one
 * path and one wavelength (PHYSICS.md s. 2):
 *   T       3x3 complex Jones transfer matrix, from the field leaving the current
 *           vertex toward the camera to the field at the last anchor (the sensor
 *           or the last depolarizing vertex), row-major, (re, im) pairs;
 *   w       scalar weight (pdfs, Russian roulette; 1/p(lambda) is the host's);
 *   stokes  the sensor Stokes vector of the first depolarizing vertex (valid once
 *           GJ_PATH_DEPOLARIZED is set);
 *   L       the Stokes sample accumulated so far (sensor frame);
 *   media   a small stack of the media the path is inside (entering a medium mesh
 *           through its front face pushes, leaving through its back face pops);
 *   shadow  the pending next-event ray: SH_L (a Stokes vector, scaled by the
 *           intensity that arrives through the sheets on the ray) and the Jones
 *           term SH_K, SH_M (contribution SH_K Stokes(M J_sh C_e J_sh^H M^H)).
 * The sensor frame is the camera's right/up made transverse to the pixel's ray;
 * the ray direction is kept in CAM_DIR so that any stage can rebuild it. */
#ifndef GJ_STATE_H
#define GJ_STATE_H

#define GJ_S_ORG       0   /* 3: ray origin (the last vertex) */
#define GJ_S_DIR       3   /* 3: ray direction (unit) */
#define GJ_S_LAMBDA    6   /* wavelength, nm */
#define GJ_S_W         7   /* scalar weight */
#define GJ_S_STOKES    8   /* 4: stokes_sensor */
#define GJ_S_L        12   /* 4: accumulated sample */
#define GJ_S_T        16   /* 18: Jones transfer matrix */
#define GJ_S_PIXEL    34   /* uint */
#define GJ_S_SAMPLE   35   /* uint: sample index inside the pixel */
#define GJ_S_DEPTH    36   /* int: path segments traced (1 after the camera ray) */
#define GJ_S_FLAGS    37   /* uint: GJ_PATH_* */
#define GJ_S_PDF      38   /* solid-angle pdf of the last BSDF sample (MIS); inf after a delta */
#define GJ_S_HIT_T    39
#define GJ_S_HIT_U    40
#define GJ_S_HIT_V    41
#define GJ_S_HIT_PRIM 42   /* int, -1: miss */
#define GJ_S_CAM_DIR  43   /* 3: the camera ray (sensor frame) */
#define GJ_S_SH_L     46   /* 4: shadow ray contribution, added when unoccluded */
#define GJ_S_SH_DIR   50   /* 3: shadow ray direction (origin: GJ_S_ORG) */
#define GJ_S_SH_TMAX  53
#define GJ_S_OUT      54   /* uint: index of the sample in this pass's output */
#define GJ_S_MED      55   /* int: medium stack depth (0: outside every medium) */
#define GJ_S_VTX      56   /* 3: the last scattering vertex (sheets are passed without moving it:
                              the light pdf of MIS is measured from here) */
#define GJ_S_MED_STACK 59  /* GJ_MEDIUM_STACK (4) ints: optics indices of the media entered, innermost last */
#define GJ_S_SH_M     63   /* 18: M = T J_bsdf of the shadow ray's Jones term (shadow.cl) */
#define GJ_S_SH_K     81   /* scalar factor of the Jones term (0: none; SH_L only) */
#define GJ_S_SH_EMAT  82   /* int: optics index of the sampled emitter's material, -1: unpolarized */
#define GJ_S_SH_DEPTH 83   /* int: path depth of the shadow ray's vertex */
#define GJ_STATE_FIELDS 84

#define GJ_PATH_ALIVE       1u  /* the slot holds a path */
#define GJ_PATH_DEPOLARIZED 2u  /* a depolarizing vertex was passed: stokes valid */
#define GJ_PATH_T_IDENTITY  4u  /* T is exactly the identity (skips the 3x3 work) */
#define GJ_PATH_DONE        8u  /* finished: write_samples writes and frees the slot */
#define GJ_PATH_SHADOW     16u  /* a shadow ray is pending */
#define GJ_PATH_EXTEND     32u  /* the ray in ORG/DIR is to be intersected */
#define GJ_PATH_CAMERA     64u  /* the ray is the camera ray (from the lens: tmin = 0) */
#define GJ_PATH_SH_DEPOL  128u  /* the pending shadow ray's vertex was past a depolarizing vertex */

/* Blocked structure of arrays: slots in blocks of GJ_STATE_BLOCK, each block
 * holding all fields, field-major inside (GJ_STATE_BLOCK consecutive floats per
 * field): coalesced like plain SoA on GPUs, and one work-group's state is one
 * contiguous 14 KB range on CPUs (measured on PoCL: fewer cache misses than rows
 * of N floats). N must be a multiple of GJ_STATE_BLOCK. */
#define GJ_STATE_BLOCK 64
#ifdef __OPENCL_VERSION__
#define GJ_SF(S, N, f, i)  (S)[((size_t)((i) / GJ_STATE_BLOCK) * GJ_STATE_FIELDS + (f)) * GJ_STATE_BLOCK + ((i) % GJ_STATE_BLOCK)]
#define GJ_SU(S, N, f, i)  as_uint(GJ_SF(S, N, f, i))
#define GJ_SI(S, N, f, i)  as_int(GJ_SF(S, N, f, i))

static inline float3 gj_state_load3(__global const float *S, uint N, int f, uint i)
{
    return (float3)(GJ_SF(S, N, f, i), GJ_SF(S, N, f + 1, i), GJ_SF(S, N, f + 2, i));
}

static inline void gj_state_store3(__global float *S, uint N, int f, uint i, float3 v)
{
    GJ_SF(S, N, f, i) = v.x; GJ_SF(S, N, f + 1, i) = v.y; GJ_SF(S, N, f + 2, i) = v.z;
}

static inline float4 gj_state_load4(__global const float *S, uint N, int f, uint i)
{
    return (float4)(GJ_SF(S, N, f, i), GJ_SF(S, N, f + 1, i), GJ_SF(S, N, f + 2, i), GJ_SF(S, N, f + 3, i));
}

static inline void gj_state_store4(__global float *S, uint N, int f, uint i, float4 v)
{
    GJ_SF(S, N, f, i) = v.x; GJ_SF(S, N, f + 1, i) = v.y;
    GJ_SF(S, N, f + 2, i) = v.z; GJ_SF(S, N, f + 3, i) = v.w;
}
#endif /* __OPENCL_VERSION__ */

#endif
