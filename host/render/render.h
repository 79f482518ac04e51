/* The wavefront path tracer's host side: builds the render program, dispatches
 * the five stages (kernels/stages/) over the path-state buffer in progressive
 * passes, reduces each finished pass into the film, and reports progress, time
 * limits, checkpoints, interrupts and (optionally) a kernel profile.
 *
 * One pass renders `spp_pass` samples of every pixel. Path slots are refilled
 * with new camera samples as their paths end (path regeneration), so the stages
 * run on mostly live slots until the pass runs dry. The film only ever holds
 * whole passes: an interrupt or a time limit discards the pass in flight. */
#ifndef GJ_RENDER_H
#define GJ_RENDER_H

#include <signal.h>
#include <stdint.h>

#include "cl/runtime.h"
#include "core/exit_codes.h"
#include "core/settings.h"
#include "film/aov_film.h"
#include "film/film.h"
#include "film/spectral_film.h"
#include "render/profile.h"
#include "scene/scene.h"
#include "device/scene_device.h"

typedef struct gj_render_options {
    int width, height;          /* image size (> 0; default 256 x 256, the CLI takes the height from
                                   the camera's aspect ratio) */
    int spp;                    /* samples per pixel (> 0; default 64) */
    unsigned int first_sample;  /* the index of the first of them (default 0): the render adds samples
                                   first_sample .. first_sample + spp - 1 of every pixel (--samples A:B,
                                   --resume); sample k of a pixel is the same wherever it is rendered */
    int max_depth;              /* path segments, Mitsuba's max_depth (default 8; -1 unlimited) */
    int rr_depth;               /* Russian roulette from this many segments after a diffuse vertex,
                                   from max(rr_depth, 5) after others (default 1, docs/rendering.md) */
    unsigned int seed;          /* default 0 */
    const gj_camera *camera;    /* the camera to render (required) */
    double time_limit_s;        /* 0: none */
    double checkpoint_s;        /* 0: no checkpoints (the CLI's default is 60) */
    int progress;               /* 1: progress bar on stderr (a terminal); 2: a line every 10 s */
    int verbose;
    int profile;                /* collect gj_profile (event timing) */
    int slots;                  /* path slots; 0: automatic (8192 on CPUs, 1048576 on GPUs) */
    int no_polarization;        /* 1: scalar transport (kernels built with -DGJ_NO_POLARIZATION: intensity
                                   only, Fresnel as unpolarized averages, sheets as neutral filters);
                                   for measuring the cost of polarization */
    float fixed_lambda;         /* > 0 (360..830 nm): every path at this wavelength (tests of dispersion) */
    /* --spectral-guide: 1: the wavelength pdf guided per tile of spectral_guide_tile pixels by a
     * pilot of spectral_guide_spp samples per pixel (its own seed), mixed with p0 at
     * spectral_guide_alpha, from the pilot's samples per bin (spectral_guide_mode 0) or the tile's
     * mean colour uplifted (1; 3, the default, also toward ybar) (host/film/spectral_guide.h);
     * 0 (default): p0 alone. */
    int spectral_guide, spectral_guide_spp, spectral_guide_tile, spectral_guide_mode;
    float spectral_guide_alpha;
    size_t local_size;          /* work-group size of the stages; 0: 64 */
    int path_loop;              /* GJ_PATH_LOOP_* (core/settings.h); 0: fused on CPUs, else the wavefront */
    int readback;               /* GJ_READBACK_* (core/settings.h); 0: a pass's samples read beside the
                                   next pass on GPUs and accelerators, after it on CPUs (single-device
                                   renders; gj_render_devices reads after each pass) */
    int all_kernel_features;    /* 1: the program with every kernel feature group (GJPT_KERNEL_FEATURES=all) */
    const char *cl_options;     /* extra build options of the render program (experiments), or NULL */
    gj_env_options env;
    /* NULL, or a spectral film (width x height) that gets every pass's samples with the film. */
    gj_spectral_film *spectral;
    /* NULL, or the AOV film (created at width x height): the AOV stage runs after every pass
     * (docs/aov.md) and adds the first-hit values of the same samples to it. */
    gj_aov_film *aov;
    /* Called after a pass when checkpoint_s has elapsed since the last one. */
    void (*checkpoint)(const gj_film *film, void *user);
    void *user;
    /* Called with every finished pass's raw samples before they enter the film
     * (tests check radiometry per sample with it). */
    void (*on_samples)(const gj_spectral_sample *samples, size_t n, void *user);
    /* Set (e.g. by a SIGINT handler) to stop after the current stage loop. */
    volatile sig_atomic_t *interrupt;
} gj_render_options;

typedef struct gj_render_stats {
    double seconds;             /* wall time of the passes */
    double setup_seconds;       /* program build + scene upload */
    uint64_t samples;           /* camera samples in the film */
    int spp_done;
    int passes;
    int interrupted, time_limited;
    uint64_t nonfinite;         /* samples written as 0 because they were NaN/Inf */
    int default_env;            /* the scene had no light: lit by a uniform white environment */
    int readback;               /* how the passes came back: GJ_READBACK_SERIAL, or GJ_READBACK_OVERLAP
                                   (pass_readback.h) with readback_pinned of its 2 host buffers
                                   CL_MEM_ALLOC_HOST_PTR (pinned where the implementation pins them) */
    int readback_pinned;
    gj_scene_gpu gpu;           /* counts and sizes for --verbose (its buffers are released) */
} gj_render_stats;

/* The defaults of every option (stated above; the CLI starts from them). */
void gj_render_options_default(gj_render_options *o);
/* The options that come from the environment (gj_settings: GJPT_NO_POLARIZATION,
 * GJPT_FIXED_LAMBDA, GJPT_LOCAL_SIZE, GJPT_CL_OPTIONS); settings must outlive o. */
void gj_render_options_from_settings(gj_render_options *o, const gj_settings *settings);

/* Renders into `film` (created by the caller at width x height). profile may be
 * NULL. Returns GJ_EXIT_OK, GJ_EXIT_INTERRUPTED (film holds the passes done), or
 * an error code with a message. */
int gj_render(gj_cl *cl, const gj_scene *scene, const gj_render_options *o, gj_film *film,
              gj_render_stats *stats, gj_profile *profile, char *err, size_t errlen);

/* What each device of gj_render_devices did. */
typedef struct gj_render_device_stats {
    int spp, passes;            /* samples per pixel it rendered, in passes */
    size_t slots;
    double samples_per_second;  /* its last measured throughput */
} gj_render_device_stats;

/* As gj_render on ndev devices at once (--devices): each with its own scene upload, program,
 * queue and path state, taking ranges of samples sized to its measured throughput; the passes
 * enter the film in sample order, so the image equals a one-device render of the same samples
 * when the devices compute alike. per_device (ndev entries) may be NULL. No profile. */
int gj_render_devices(gj_cl *const *cls, int ndev, const gj_scene *scene, const gj_render_options *o, gj_film *film,
                      gj_render_stats *stats, gj_render_device_stats *per_device, char *err, size_t errlen);

#endif
