/* Stage 1, generate: every free path slot takes the next camera sample of the
 * pass (path regeneration, PHYSICS.md s. 6: slots never idle while samples are
 * left), samples a position in its pixel (box filter) and one wavelength
 * (jointly stratified per pixel: gj_rng_camera), and starts the path with T = I (by flag), w = 1. */
#include "stages/kernel_args.h"
#include "render/path_state.h"
#include "render/camera.h"
#include "sampling/rng.h"
#include "spectral/wavelength.h"
#include "spectral/wavelength_guide.h"

/* Path g of the pass starts in slot ps. */
GJ_FORCE_INLINE void gj_generate_path(GJ_KERNEL_ARGS, gj_slot ps, uint g)
{
    uint pixel = g % fr->num_pixels;
    uint sample = fr->spp_done + g / fr->num_pixels;
    gj_rng rng = gj_rng_key(pixel, sample / GJ_LAMBDA_GROUP, fr->seed);
    uint net = gj_rng_net_index(rng);
    float4 uc = gj_rng_camera_at(rng, net); /* pixel position and wavelength, jointly stratified */
#if GJ_LAMBDA_GROUP > 1
    uc.z += (float)(sample % GJ_LAMBDA_GROUP) * (1.0f / GJ_LAMBDA_GROUP);   /* sampling/rng.h */
    uc.z -= uc.z >= 1.0f ? 1.0f : 0.0f;
#endif
    float3 org, dir;
    gj_camera_ray(fr, pixel, uc.xy, &org, &dir);
    float pdf;
    int guide_bin = 0;
    int guided = wl_guide[0] != 0.0f;   /* --spectral-guide (spectral/wavelength_guide.h) */
    if (guided) uc.z = gj_guide_map_u(wl_guide, pixel, uc.z, &guide_bin);
    float lambda = gj_sample_wavelength(wl_table, uc.z, &pdf);
    if (guided) lambda = gj_guide_keep_in_bin(wl_guide, guide_bin, lambda);
    if (fr->fixed_lambda > 0.0f) lambda = fr->fixed_lambda;   /* tests only (frame.h) */
    gj_set_org(ps, org);
    gj_set_dir(ps, dir);
    gj_set_cam_dir(ps, dir);
    gj_set_lambda(ps, lambda);
#if GJ_GUIDE_WEIGHT_IN_W
    gj_set_w(ps, wl_guide[0] != 0.0f && !(fr->fixed_lambda > 0.0f) ? gj_guide_weight(wl_guide, pixel, lambda) : 1.0f);
#else
    gj_set_w(ps, 1.0f);
#endif
    gj_set_L(ps, (float4)(0.0f));
    /* T and stokes are not written: GJ_PATH_T_IDENTITY says T = I, and stokes is
     * read only once GJ_PATH_DEPOLARIZED is set. */
    gj_set_pixel(ps, pixel);
    gj_set_sample(ps, sample);
    gj_set_net(ps, net);
    gj_set_out(ps, g - fr->pass_begin);
    gj_set_depth(ps, 0);
    gj_set_pdf(ps, INFINITY);
    gj_set_med_depth(ps, 0);   /* the camera is outside every medium */
    gj_set_flags(ps, GJ_PATH_ALIVE | GJ_PATH_T_IDENTITY | GJ_PATH_EXTEND | GJ_PATH_CAMERA);
}

__kernel GJ_SCALAR_WORK_ITEMS void gj_generate(GJ_KERNEL_ARGS)
{
    /* Sample ids: one global atomic per work-group (the free slots of the group
     * count themselves in local memory, as stages/group_count.h), not one per slot:
     * the counter's cache line is shared by all cores. */
    __local uint n_free, base;
    uint i = get_global_id(0);
    if (get_local_id(0) == 0) n_free = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    gj_slot ps = gj_slot_at(S, i);
    int free_slot = i < N && !(gj_get_flags(ps) & GJ_PATH_ALIVE);
    uint mine = free_slot ? atomic_inc(&n_free) : 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (get_local_id(0) == 0) base = n_free ? atomic_add(&counters[0], n_free) : 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (!free_slot) return;
    uint g = base + mine;
    if (g >= fr->pass_end) return;
    gj_generate_path(GJ_KERNEL_ARG_NAMES, ps, g);
}
