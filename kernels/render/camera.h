/* Pinhole camera (glTF perspective: looks down local -Z, +Y up, yfov vertical),
 * film position (0, 0) at the top-left corner, box pixel filter. */
#ifndef GJ_RENDER_CAMERA_H
#define GJ_RENDER_CAMERA_H

#include "compat.h"
#include "render/frame.h"

GJ_INLINE void gj_camera_ray(__global const gj_frame *fr, uint pixel, float2 u, float3 *org, float3 *dir)
{
    int px = (int)(pixel % (uint)fr->width), py = (int)(pixel / (uint)fr->width);
    float sx = (2.0f * ((float)px + u.x) / (float)fr->width - 1.0f) * fr->tan_half_fov_y * fr->aspect;
    float sy = (1.0f - 2.0f * ((float)py + u.y) / (float)fr->height) * fr->tan_half_fov_y;
    float3 d = sx * vload3(0, fr->cam_right) + sy * vload3(0, fr->cam_up) + vload3(0, fr->cam_fwd);
    *org = vload3(0, fr->cam_origin);
    *dir = normalize(d);
}

#endif
