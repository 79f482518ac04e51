/* Test kernels for kernels/sampling/rng.h (test_cl_sampling.c). */
#include "sampling/rng.h"

/* out[i] = the camera sample of sample index i of `pixel` (x, y, z, 0). */
__kernel void camera_samples(__global float4 *out, uint pixel, uint seed, uint n)
{
    uint i = get_global_id(0);
    if (i < n) out[i] = gj_rng_camera(gj_rng_key(pixel, i, seed));
}

/* out[i] = the camera sample of sample index `sample` of pixel i. */
__kernel void camera_samples_pixels(__global float4 *out, uint sample, uint seed, uint n)
{
    uint i = get_global_id(0);
    if (i < n) out[i] = gj_rng_camera(gj_rng_key(i, sample, seed));
}

/* out[i] = (bit-reversed Sobol dimension 1, dimension 2) of idx[i]. */
__kernel void sobol_dims(__global uint2 *out, __global const uint *idx, uint n)
{
    uint i = get_global_id(0);
    if (i < n) out[i] = (uint2)(gj_sobol1_reversed(idx[i]), gj_sobol2_reversed(idx[i]));
}

/* out[i] = (bit-reversed Sobol dimensions 3, 4, 5, 0) of idx[i]. */
__kernel void sobol_dims345(__global uint4 *out, __global const uint *idx, uint n)
{
    uint i = get_global_id(0);
    if (i < n) out[i] = (uint4)(gj_sobol3_reversed(idx[i]), gj_sobol4_reversed(idx[i]), gj_sobol5_reversed(idx[i]), 0u);
}

/* out[i] = (wavelength u, joint pair u1, u2, roulette number) of sample index i of `pixel`. */
__kernel void joint_samples(__global float4 *out, uint pixel, uint seed, uint n)
{
    uint i = get_global_id(0);
    if (i >= n) return;
    gj_rng r = gj_rng_key(pixel, i, seed);
    float2 u = gj_rng_joint(r, gj_rng_net_index(r));
    out[i] = (float4)(gj_rng_camera(r).z, u.x, u.y, gj_rng_joint_rr(r, gj_rng_net_index(r)));
}

/* out[i] = the same for sample index `sample` of pixel i. */
__kernel void joint_samples_pixels(__global float4 *out, uint sample, uint seed, uint n)
{
    uint i = get_global_id(0);
    if (i >= n) return;
    gj_rng r = gj_rng_key(i, sample, seed);
    float2 u = gj_rng_joint(r, gj_rng_net_index(r));
    out[i] = (float4)(gj_rng_camera(r).z, u.x, u.y, gj_rng_joint_rr(r, gj_rng_net_index(r)));
}
