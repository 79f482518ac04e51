/* The arguments every stage kernel takes, in one macro (as LuxCore's KERNEL_ARGS): the
 * render's own buffers, then every scene buffer of render/scene_buffers.h. The host binds the
 * same list to every stage (host/render/stages.c), so a stage that needs one more buffer
 * only uses it. gj_scene_data gathers the scene buffers into one value for the functions a
 * stage calls (GJ_SCENE_DATA(sd) at the top of a kernel). */
#ifndef GJ_STAGES_KERNEL_ARGS_H
#define GJ_STAGES_KERNEL_ARGS_H

#include "geometry/bvh_node.h"
#include "lights/light_gpu.h"
#include "materials/bsdf_gpu.h"
#include "materials/material_gpu.h"
#include "optics/medium_desc.h"
#include "render/frame.h"
#include "render/optics_gpu.h"
#include "render/scene_buffers.h"
#include "spectral/sample.h"

/* The render's buffers and values, arguments 0..4; gj_stages_bind (host/render/stages.c) binds
 * them in this order, then the scene buffers. */
#define GJ_RENDER_ARGS                                                                              \
    __global float *S,                    /* path state (render/path_state.h) */                    \
    uint N,                               /* path slots */                                          \
    __global const gj_frame *fr,          /* per-render constants (render/frame.h) */               \
    __global uint *counters,              /* [0] samples taken, [1] paths alive, [2] non-finite     \
                                             samples, [3] shadow rays, [4] segments (fused kernel) */ \
    __global gj_spectral_sample *out      /* the pass's samples */

#define GJ_SCENE_BUFFER_PARAM(name, type, what) , __global const type *name
#define GJ_KERNEL_ARGS GJ_RENDER_ARGS GJ_SCENE_BUFFERS(GJ_SCENE_BUFFER_PARAM)

/* The same arguments passed on, from a kernel to a stage's per-slot function (stages/paths.cl
 * calls every stage's function for one slot). */
#define GJ_SCENE_BUFFER_ARG(name, type, what) , name
#define GJ_KERNEL_ARG_NAMES S, N, fr, counters, out GJ_SCENE_BUFFERS(GJ_SCENE_BUFFER_ARG)

#ifdef __OPENCL_VERSION__
typedef struct gj_scene_data {
#define GJ_SCENE_BUFFER_FIELD(name, type, what) __global const type *name;
    GJ_SCENE_BUFFERS(GJ_SCENE_BUFFER_FIELD)
#undef GJ_SCENE_BUFFER_FIELD
    __global const gj_frame *fr;
} gj_scene_data;

#define GJ_SCENE_BUFFER_INIT(name, type, what) name,
#define GJ_SCENE_DATA(sd) const gj_scene_data sd = { GJ_SCENE_BUFFERS(GJ_SCENE_BUFFER_INIT) fr }
#endif

#endif
