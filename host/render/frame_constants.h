/* The per-render constants of every stage (kernels/render/frame.h gj_frame): camera, image,
 * integrator settings, lights, environment, scene extent; the pass fields are set per pass. */
#ifndef GJ_RENDER_FRAME_CONSTANTS_H
#define GJ_RENDER_FRAME_CONSTANTS_H

#include <stddef.h>

#include "device/scene_device.h"
#include "kernels/render/frame.h"
#include "render/render.h"

void gj_frame_setup(gj_frame *fr, const gj_render_options *o, const gj_scene_gpu *g, size_t num_pixels);

#endif
