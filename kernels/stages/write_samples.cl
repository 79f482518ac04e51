/* Stage 5, write samples: every finished path writes its spectral sample
 * (pixel, lambda, Stokes S0..S3 in the sensor frame; no 1/p(lambda), the film
 * applies it) at its place in the pass's output and frees its slot. */
#include "state.h"
#include "spectral/sample.h"

__kernel void gj_write_samples(__global float *S, uint N, __global gj_spectral_sample *out,
                               __global uint *counters)
{
    /* counters[1] += slots still alive (a work-group reduction in local memory,
     * one global atomic per group): the host stops a pass when it is 0 and the
     * pass has no samples left. */
    __local uint n_alive;
    uint i = get_global_id(0);
    if (get_local_id(0) == 0) n_alive = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    uint flags = i < N ? GJ_SU(S, N, GJ_S_FLAGS, i) : 0u;
    if ((flags & GJ_PATH_ALIVE) && !(flags & GJ_PATH_DONE)) atomic_inc(&n_alive);
    barrier(CLK_LOCAL_MEM_FENCE);
    if (get_local_id(0) == 0 && n_alive) atomic_add(&counters[1], n_alive);
    if (!(flags & GJ_PATH_DONE)) return;
    uint o = GJ_SU(S, N, GJ_S_OUT, i);
    float4 L = gj_state_load4(S, N, GJ_S_L, i);
    /* A NaN or Inf sample (a numerical failure) must not poison the pixel: it
     * is written as 0 and counted (counters[2]; the host reports it). */
    if (!(isfinite(L.x) && isfinite(L.y) && isfinite(L.z) && isfinite(L.w))) {
        L = (float4)(0.0f);
        atomic_inc(&counters[2]);
    }
    out[o].pixel = GJ_SU(S, N, GJ_S_PIXEL, i);
    out[o].lambda = GJ_SF(S, N, GJ_S_LAMBDA, i);
    out[o].stokes[0] = L.x;
    out[o].stokes[1] = L.y;
    out[o].stokes[2] = L.z;
    out[o].stokes[3] = L.w;
    GJ_SF(S, N, GJ_S_FLAGS, i) = as_float(0u);
}
