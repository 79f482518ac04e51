/* The AOV stage (docs/aov.md): the first-hit values of every pixel for denoisers and
 * compositing, out of the wavefront. Launched by the host once per finished pass over the
 * pixels (host/render/aov_stage.c); each work-item takes the pass's samples of its pixel,
 * the very camera rays of gj_generate (the same sample indices, sub-pixel positions and
 * RNG keys: the AOVs are pixel-filtered as the beauty is), traces each (aov/aov_trace.h) and
 * writes the sums of kernels/aov/aov_layout.h. The first pass also writes the material
 * index at the pixel's centre. Built only into programs made with -DGJ_AOV_STAGE, so that
 * renders without AOVs keep their program (stages/render.cl). */
#include "stages/kernel_args.h"
#include "render/camera.h"
#include "aov/aov_trace.h"

__kernel GJ_SCALAR_WORK_ITEMS void gj_aov(GJ_KERNEL_ARGS, __global float *aov, __global const float4 *aov_f0)
{
    uint pixel = get_global_id(0);
    if (pixel >= fr->num_pixels) return;
    GJ_SCENE_DATA(sd);
    uint spp = (fr->pass_end - fr->pass_begin) / fr->num_pixels;
    gj_aov_sums acc;
    acc.albedo = acc.normal = acc.position = (float3)(0.0f);
    acc.depth = acc.hits = 0.0f;
    acc.material = -1;
    /* k = -1: the ray through the pixel's centre, for the material index only (first pass);
     * one loop, so that the kernel holds one traversal (GPU registers). */
    for (int k = fr->spp_done == 0 ? -1 : 0; k < (int)spp; k++) {
        gj_rng rng = gj_rng_key(pixel, fr->spp_done + (uint)max(k, 0), fr->seed);
        float3 org, dir;
        gj_camera_ray(fr, pixel, k < 0 ? (float2)(0.5f, 0.5f) : gj_rng_camera(rng).xy, &org, &dir);
        gj_aov_trace(&sd, aov_f0, rng, org, dir, k < 0, &acc);
    }
    __global float *o = aov + (size_t)pixel * GJ_AOV_FLOATS;
    vstore3(acc.albedo, 0, o + GJ_AOV_OFF_ALBEDO);
    vstore3(acc.normal, 0, o + GJ_AOV_OFF_NORMAL);
    vstore3(acc.position, 0, o + GJ_AOV_OFF_POSITION);
    o[GJ_AOV_OFF_DEPTH] = acc.depth;
    o[GJ_AOV_OFF_HITS] = acc.hits;
    o[GJ_AOV_OFF_MATERIAL] = (float)acc.material;
}
