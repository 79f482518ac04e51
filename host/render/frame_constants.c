/* Frame constants (see frame_constants.h). */
#include "render/frame_constants.h"

#include <math.h>
#include <string.h>

static void normalize3(float v[3])
{
    float l = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0.0f) { v[0] /= l; v[1] /= l; v[2] /= l; }
}
static void frame_from_camera(gj_frame *fr, const gj_camera *c, int width, int height)
{
    const float *m = c->to_world; /* column-major */
    for (int k = 0; k < 3; k++) {
        fr->cam_right[k] = m[0 + k];
        fr->cam_up[k] = m[4 + k];
        fr->cam_fwd[k] = -m[8 + k];
        fr->cam_origin[k] = m[12 + k];
    }
    normalize3(fr->cam_right);
    normalize3(fr->cam_up);
    normalize3(fr->cam_fwd);
    fr->tan_half_fov_y = tanf(0.5f * c->yfov);
    fr->aspect = (float)width / (float)height;
    fr->width = width;
    fr->height = height;
}

void gj_frame_setup(gj_frame *fr, const gj_render_options *o, const gj_scene_gpu *g, size_t num_pixels)
{
    memset(fr, 0, sizeof(*fr));
    frame_from_camera(fr, o->camera, o->width, o->height);
    fr->max_depth = o->max_depth;
    fr->rr_depth = o->rr_depth;
    fr->seed = o->seed;
    fr->num_lights = (int)g->num_lights;
    fr->env_light = g->env_light;
    fr->env_type = g->env_type;
    fr->env_width = g->env_width;
    fr->env_height = g->env_height;
    memcpy(fr->env_coef, g->env_coef, sizeof(fr->env_coef));
    memcpy(fr->scene_center, g->center, sizeof(g->center));
    fr->scene_radius = g->radius;
    float cmax = fmaxf(fabsf(g->center[0]), fmaxf(fabsf(g->center[1]), fabsf(g->center[2])));
    fr->ray_eps = 2e-5f * (g->radius + cmax);
    fr->bvh_extent = g->bvh_extent;
    fr->num_pixels = (cl_uint)num_pixels;
    fr->optics_flags = g->optics_flags;
    /* every path at one wavelength (tests of dispersion; the film still weights by the
     * sampling pdf, so colours are not meaningful) */
    if (o->fixed_lambda >= 360.0f && o->fixed_lambda <= 830.0f) fr->fixed_lambda = o->fixed_lambda;
}
