/* Stage 1, generate: every free path slot takes the next camera sample of the
 * pass (path regeneration, PHYSICS.md s. 6: slots never idle while samples are
 * left), samples a position in its pixel (box filter) and one wavelength
 * (jointly stratified per pixel: gj_rng_camera), and starts the path with T = I (by flag), w = 1. */
#include "state.h"
#include "render/frame.h"
#include "render/camera.h"
#include "sampling/rng.h"
#include "spectral/wavelength.h"

__kernel void gj_generate(__global float *S, uint N, __global const gj_frame *fr,
                          __global const float *wl_table, __global uint *counters)
{
    /* Sample ids: one global atomic per work-group (the free slots of the group
     * count themselves in local memory), not one per slot: the counter's cache
     * line is shared by all cores. */
    __local uint n_free, base;
    uint i = get_global_id(0);
    if (get_local_id(0) == 0) n_free = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    int free_slot = i < N && !(GJ_SU(S, N, GJ_S_FLAGS, i) & GJ_PATH_ALIVE);
    uint mine = free_slot ? atomic_inc(&n_free) : 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (get_local_id(0) == 0) base = n_free ? atomic_add(&counters[0], n_free) : 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (!free_slot) return;
    uint g = base + mine;
    if (g >= fr->pass_end) return;
    uint pixel = g % fr->num_pixels;
    uint sample = fr->spp_done + g / fr->num_pixels;
    gj_rng rng = gj_rng_key(pixel, sample, fr->seed);
    float4 uc = gj_rng_camera(rng); /* pixel position and wavelength, jointly stratified */
    float3 org, dir;
    gj_camera_ray(fr, pixel, uc.xy, &org, &dir);
    float pdf;
    float lambda = gj_sample_wavelength(wl_table, uc.z, &pdf);
    if (fr->fixed_lambda > 0.0f) lambda = fr->fixed_lambda;   /* tests only (frame.h) */
    gj_state_store3(S, N, GJ_S_ORG, i, org);
    gj_state_store3(S, N, GJ_S_DIR, i, dir);
    gj_state_store3(S, N, GJ_S_CAM_DIR, i, dir);
    GJ_SF(S, N, GJ_S_LAMBDA, i) = lambda;
    GJ_SF(S, N, GJ_S_W, i) = 1.0f;
    gj_state_store4(S, N, GJ_S_L, i, (float4)(0.0f));
    /* T and stokes are not written: GJ_PATH_T_IDENTITY says T = I, and stokes is
     * read only once GJ_PATH_DEPOLARIZED is set. */
    GJ_SF(S, N, GJ_S_PIXEL, i) = as_float(pixel);
    GJ_SF(S, N, GJ_S_SAMPLE, i) = as_float(sample);
    GJ_SF(S, N, GJ_S_OUT, i) = as_float(g - fr->pass_begin);
    GJ_SF(S, N, GJ_S_DEPTH, i) = as_float(0);
    GJ_SF(S, N, GJ_S_PDF, i) = INFINITY;
    GJ_SF(S, N, GJ_S_MED, i) = as_float(0);   /* the camera is outside every medium */
    GJ_SF(S, N, GJ_S_FLAGS, i) = as_float(GJ_PATH_ALIVE | GJ_PATH_T_IDENTITY | GJ_PATH_EXTEND | GJ_PATH_CAMERA);
}
