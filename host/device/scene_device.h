/* The scene on the device: gj_scene + BVH + spectral tables flattened into the OpenCL
 * buffers of kernels/render/scene_buffers.h (one handle each, in gj_device_buffers), every
 * per-triangle array in the BVH's leaf order, the light table for next-event estimation and
 * the environment. Each concept is filled by its own file of host/device/ (scene_arrays.h);
 * this file uploads them and releases them.
 *
 * Errors return a GJ_EXIT_* code (host/core/exit_codes.h) with a message: bad input (2),
 * OpenCL failure (3), scene too large for the device (4). */
#ifndef GJ_DEVICE_SCENE_DEVICE_H
#define GJ_DEVICE_SCENE_DEVICE_H

#include <stddef.h>

#include "cl/runtime.h"
#include "kernels/render/frame.h"
#include "kernels/render/scene_buffers.h"
#include "scene/scene.h"

typedef struct gj_env_options {
    int type;            /* GJ_ENV_NONE: none given (white if the scene has no light) */
    float color[3];      /* GJ_ENV_UNIFORM: linear RGB radiance */
    const char *path;    /* GJ_ENV_MAP: equirectangular EXR */
    float sky[4];        /* GJ_ENV_SKY: sun elevation, azimuth (degrees), turbidity, E0 (device/sky.h) */
} gj_env_options;

/* One handle per scene buffer, named as in kernels/render/scene_buffers.h. */
typedef struct gj_device_buffers {
#define GJ_DEVICE_BUFFER_HANDLE(name, type, what) cl_mem name;
    GJ_SCENE_BUFFERS(GJ_DEVICE_BUFFER_HANDLE)
#undef GJ_DEVICE_BUFFER_HANDLE
} gj_device_buffers;

typedef struct gj_scene_gpu {
    gj_device_buffers buf;
    size_t num_tris, num_nodes, num_lights, num_emissive_tris, num_punctual;
    size_t device_bytes;       /* all buffers above */
    double bvh_ms, bvh_bytes_per_tri;
    size_t bvh_float4s;        /* the traversal buffer (nodes), in float4 */
    int bvh_depth;
    int env_light;             /* index of the environment in the light table, -1: none */
    int env_type, env_width, env_height;
    float env_coef[4];
    int default_env;           /* the scene had no light: uniform white was added */
    float center[3], radius;
    float bvh_extent;          /* gj_bvh_root_extent: the scene part of the traversal's hit tolerance */
    int optics_flags;          /* GJ_SCENE_HAS_* (kernels/render/optics_gpu.h) */
    int kernel_features;       /* GJ_FEATURE_* groups the scene uses (kernels/render/kernel_features.h) */
    size_t num_media;
} gj_scene_gpu;

int gj_scene_gpu_upload(gj_cl *cl, const gj_scene *scene, const gj_env_options *env,
                        gj_scene_gpu *g, char *err, size_t errlen);
void gj_scene_gpu_release(gj_scene_gpu *g);

#endif
