/* Per-render constants shared by the host (host/render/render.c) and every stage:
 * camera, image, integrator settings, light counts, environment. Plain 4-byte
 * fields only (same layout in C and OpenCL C). */
#ifndef GJ_RENDER_FRAME_H
#define GJ_RENDER_FRAME_H

#define GJ_ENV_NONE    0
#define GJ_ENV_UNIFORM 1
#define GJ_ENV_MAP     2
#define GJ_ENV_SKY     3     /* the analytic polarized sky of --sky (kernels/lights/sky.h) */

typedef struct gj_frame {
    float cam_origin[4];
    float cam_right[4];   /* world +X of the camera (image right) */
    float cam_up[4];      /* world +Y of the camera (image up) */
    float cam_fwd[4];     /* world -Z of the camera (viewing direction) */
    float tan_half_fov_y;
    float aspect;
    int width, height;
    int max_depth;        /* path segments (Mitsuba's max_depth); <0: unlimited */
    int rr_depth;         /* Russian roulette from this many segments */
    unsigned int seed;
    int num_lights;       /* entries of the light table */
    int env_light;        /* index of the environment in the light table, -1: none */
    int env_type;         /* GJ_ENV_* */
    int env_width, env_height;
    float env_coef[4];    /* uniform environment: sigmoid c0, c1, c2, scale */
    float scene_center[4];
    float scene_radius;
    float ray_eps;        /* relative ray offset (scene scale) */
    unsigned int num_pixels;
    unsigned int pass_begin; /* first global sample id of this pass */
    unsigned int pass_end;
    unsigned int spp_done;   /* samples per pixel finished before this pass */
    int optics_flags;     /* GJ_SCENE_HAS_* (kernels/render/optics_gpu.h) */
    float fixed_lambda;   /* > 0: every path at this wavelength (nm; gj_render_options.fixed_lambda, tests) */
    float bvh_extent;     /* largest |coordinate| of the BVH root's child boxes: the scene part of the
                             traversal's hit tolerance (gj_bvh_ray_eps, host gj_bvh_root_extent) */
} gj_frame;

#endif
