/* Progressive passes of the wavefront (see render.h): the scene uploaded (host/device/), the
 * stages built and bound (stages.c), path slots and the pass output sized to the device, then
 * pass after pass until the samples, a time limit or an interrupt end the render. */
#include "render/render.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cl/quirks.h"
#include "core/exit_codes.h"
#include "device/memory.h"
#include "film/spectral_guide.h"
#include "kernels/geometry/bvh_node.h"
#include "kernels/render/frame.h"
#include "kernels/render/kernel_features.h"
#include "kernels/render/optics_gpu.h"
#include "kernels/render/path_state.h"
#include "kernels/spectral/sample.h"
#include "kernels/spectral/wavelength.h"
#include "render/aov_stage.h"
#include "render/film_feed.h"
#include "render/pass_readback.h"
#include "render/frame_constants.h"
#include "render/progress.h"
#include "render/stages.h"

/* The render's counters (kernels/stages/kernel_args.h). */
#define GJ_RENDER_COUNTERS 5

/* Wavefront iterations enqueued per host sync (counter read), without --profile. */
#ifndef GJ_ITERS_PER_SYNC
#define GJ_ITERS_PER_SYNC 4
#endif

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void gj_render_options_default(gj_render_options *o)
{
    memset(o, 0, sizeof(*o));
    o->width = 256;
    o->height = 256;
    o->spp = 64;
    o->max_depth = 8;
    o->rr_depth = 1;   /* docs/rendering.md: measured on the Cornell benchmark */
    o->env.type = GJ_ENV_NONE;
    o->spectral_guide_spp = 2;    /* bench/chroma.md: 2 spp on 8 x 8 tiles as good as 8 on 4 x 4 */
    o->spectral_guide_tile = 8;
    o->spectral_guide_alpha = 0.5f;
    o->spectral_guide_mode = 3;   /* the tile's colour, uplifted, toward ||rgbbar|| + ybar / 2 (bench/chroma.md:
                                     mode 0 is noisier, mode 1 costs luminance) */
}

void gj_render_options_from_settings(gj_render_options *o, const gj_settings *s)
{
    if (s->no_polarization) o->no_polarization = 1;
    if (s->fixed_lambda > 0.0f) o->fixed_lambda = s->fixed_lambda;
    if (s->local_size > 0) o->local_size = (size_t)s->local_size;
    if (s->path_loop) o->path_loop = s->path_loop;
    if (s->readback) o->readback = s->readback;
    if (s->all_kernel_features) o->all_kernel_features = 1;
    if (*s->cl_options) o->cl_options = s->cl_options;
}

/* One render's device buffers and sizes. */
typedef struct render_run {
    gj_cl *cl;
    const gj_render_options *o;
    gj_stages stages;
    gj_aov_stage aov;           /* with o->aov only */
    cl_mem state, frame, counters, out;
    gj_spectral_sample *host_out;   /* the pass's samples read on the render's queue (NULL with readback) */
    int overlap_readback;       /* 1: the samples read beside the next pass (readback), if it can be made */
    gj_pass_readback readback;  /* its queue and buffers (readback.queue NULL: not used) */
    int read_spp;               /* spp of the pass whose read is in flight (counted in spp_done) */
    size_t num_pixels, total_samples, slots, slots_quantum, max_pass_samples;
    int max_spp_pass;
    gj_frame fr;
    unsigned long allocs;       /* path-state allocations so far (GJPT_FAULT_INJECT counts them) */
    unsigned int pass_first;    /* the sample index of the pass's first sample of every pixel */
    /* progress */
    gj_progress progress;
    double t0, rate;
    int spp_done;
} render_run;

/* Path slots: CPUs few, so that the path state (GJ_STATE_FIELDS floats a slot) stays in the
 * caches between stages, GPUs enough to fill the device; a multiple of the work-group size and
 * of the state's block (kernels/render/path_state.h). Passes of up to 4M samples (100 MB of
 * output), at least one spp. */
static void plan_slots(render_run *r)
{
    const gj_render_options *o = r->o;
    size_t local = r->stages.local;
    r->num_pixels = (size_t)o->width * o->height;
    size_t slots = o->slots > 0 ? (size_t)o->slots : (r->cl->type & CL_DEVICE_TYPE_GPU ? (size_t)1 << 20 : (size_t)8192);
    r->total_samples = r->num_pixels * (size_t)o->spp;
    if (slots > r->total_samples) slots = r->total_samples;
    size_t quantum = local % GJ_STATE_BLOCK == 0 ? local
                   : (GJ_STATE_BLOCK % local == 0 ? GJ_STATE_BLOCK : local * GJ_STATE_BLOCK);
    r->slots = (slots + quantum - 1) / quantum * quantum;
    r->slots_quantum = quantum;
    size_t num_pixels = r->num_pixels;
    size_t max_pass_samples = (size_t)1 << 22 > num_pixels ? (size_t)1 << 22 : num_pixels;
    if (max_pass_samples > r->total_samples) max_pass_samples = r->total_samples;
    max_pass_samples = (max_pass_samples + num_pixels - 1) / num_pixels * num_pixels;
    if (max_pass_samples > ((size_t)1 << 31)) max_pass_samples = ((size_t)1 << 31) / num_pixels * num_pixels;
    r->max_pass_samples = max_pass_samples;
    r->max_spp_pass = (int)(max_pass_samples / num_pixels);
}

/* The path state (cleared), frame constants, counters and the pass output, on the device and
 * (the output) on the host; the stages bound to them. */
static int create_buffers(render_run *r, const gj_scene *scene, const gj_scene_gpu *g, gj_profile *prof, char *err,
                          size_t errlen)
{
    gj_cl *cl = r->cl;
    size_t state_bytes = r->slots * GJ_STATE_FIELDS * sizeof(float);
    size_t out_bytes = r->max_pass_samples * sizeof(gj_spectral_sample);
    int rc = gj_device_memory_check(cl, "path state and sample buffers", g->device_bytes + state_bytes + out_bytes,
                                    state_bytes > out_bytes ? state_bytes : out_bytes, err, errlen);
    if (rc) return rc;
    /* The second sample buffer (pass_readback.h) where the device has room for it too; else
     * one, read on the render's queue. */
    char unused[8];
    int overlap = r->overlap_readback &&
                  !gj_device_memory_check(cl, "", g->device_bytes + state_bytes + 2 * out_bytes, out_bytes, unused,
                                          sizeof unused);
    cl_int st;
    if (++r->allocs <= cl->settings.fault_alloc_count)
        st = CL_MEM_OBJECT_ALLOCATION_FAILURE; /* injected (GJPT_FAULT_INJECT) */
    else
        r->state = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, state_bytes, NULL, &st);
    if (st == CL_SUCCESS) r->frame = clCreateBuffer(cl->context, CL_MEM_READ_ONLY, sizeof(gj_frame), NULL, &st);
    if (st == CL_SUCCESS)
        r->counters = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, GJ_RENDER_COUNTERS * sizeof(cl_uint), NULL, &st);
    if (st == CL_SUCCESS) r->out = clCreateBuffer(cl->context, CL_MEM_WRITE_ONLY, out_bytes, NULL, &st);
    if (st != CL_SUCCESS) {
        snprintf(err, errlen, "cannot allocate the path state (%.1f MiB) and sample buffer (%.1f MiB): %s",
                 state_bytes / 1048576.0, out_bytes / 1048576.0, gj_cl_error_name(st));
        return GJ_EXIT_DEVICE_MEMORY;
    }
    if (overlap) overlap = !gj_pass_readback_create(&r->readback, cl, r->out, r->max_pass_samples);
    if (!overlap) r->host_out = malloc(out_bytes);
    if (!overlap && !r->host_out) {
        snprintf(err, errlen, "out of host memory for %.1f MiB of samples", out_bytes / 1048576.0);
        return GJ_EXIT_DEVICE_MEMORY;
    }
    rc = gj_stages_bind(&r->stages, r->state, (cl_uint)r->slots, r->frame, r->counters, r->out, &g->buf, err, errlen);
    if (rc) return rc;
    if (r->o->aov) {
        rc = gj_aov_stage_create(&r->aov, &r->stages, scene, r->num_pixels, r->state, (cl_uint)r->slots, r->frame,
                                 r->counters, r->out, &g->buf, prof, err, errlen);
        if (rc) return rc;
    }
    st = gj_cl_zero_buffer(cl, r->state, state_bytes);
    if (st != CL_SUCCESS) return gj_cl_fail(st, "clearing the path state", err, errlen) ? GJ_EXIT_OPENCL : 0;
    return 0;
}

static void release_buffers(render_run *r)
{
    gj_aov_stage_release(&r->aov);
    gj_pass_readback_release(&r->readback);
    cl_mem *m[] = { &r->state, &r->frame, &r->counters, &r->out };
    for (int i = 0; i < 4; i++)
        if (*m[i]) {
            clReleaseMemObject(*m[i]);
            *m[i] = NULL;
        }
    free(r->host_out);
    r->host_out = NULL;
}

static void release_run(render_run *r)
{
    gj_aov_stage_release(&r->aov);
    gj_stages_release(&r->stages);
    release_buffers(r);
}

/* A device out of resources (CL_OUT_OF_RESOURCES, CL_MEM_OBJECT_ALLOCATION_FAILURE, at an
 * allocation or a launch): once per render, the buffers are made again with half the path
 * slots and the pass in flight is rendered again (the film holds only whole passes). Returns
 * 0 when the retry may go on, else rc with the message saying what to try. */
static int retry_with_half_slots(render_run *r, const gj_scene *scene, const gj_scene_gpu *g, gj_profile *prof,
                                 int rc, int *retried, char *err, size_t errlen)
{
    size_t quantum = r->slots_quantum;
    if (rc != GJ_EXIT_DEVICE_MEMORY) return rc;
    if (*retried || r->slots <= quantum) {
        size_t n = strlen(err);
        snprintf(err + n, errlen - n, "%s; the device is out of resources with %zu path slots%s: try --slots %zu, a "
                 "smaller image (--width/--height), or another device (--list-devices)", *retried ? " again" : "",
                 r->slots, *retried ? " after halving them" : "", r->slots / 2 > quantum ? r->slots / 2 : quantum);
        return rc;
    }
    *retried = 1;
    size_t half = (r->slots / 2 + quantum - 1) / quantum * quantum;
    fprintf(stderr, "%srender: %s; retrying once with half the path slots (%zu -> %zu)\n", r->o->progress ? "\n" : "",
            err, r->slots, half);
    release_buffers(r);
    r->slots = half;
    err[0] = 0;
    return create_buffers(r, scene, g, prof, err, errlen)
               ? retry_with_half_slots(r, scene, g, prof, GJ_EXIT_DEVICE_MEMORY, retried, err, errlen)
               : 0;
}

/* One pass of pass_samples samples: wavefront iterations until every sample of the pass is
 * done (*finished = 1, the samples in r->host_out, or with r->readback in the device buffer the
 * kernels wrote), or until an interrupt or the time limit
 * stops it (*finished = 0: the pass is discarded). */
static int run_pass(render_run *r, size_t pass_samples, gj_render_stats *stats, gj_profile *prof, int *finished,
                    char *err, size_t errlen)
{
    gj_cl *cl = r->cl;
    const gj_render_options *o = r->o;
    *finished = 0;
    r->fr.pass_begin = 0;
    r->fr.pass_end = (cl_uint)pass_samples;
    r->fr.spp_done = (cl_uint)r->pass_first;
    cl_uint zeros[GJ_RENDER_COUNTERS] = { 0 };
    cl_int st = clEnqueueWriteBuffer(cl->queue, r->frame, CL_FALSE, 0, sizeof(r->fr), &r->fr, 0, NULL, NULL);
    if (st == CL_SUCCESS) st = clEnqueueWriteBuffer(cl->queue, r->counters, CL_TRUE, 0, sizeof(zeros), zeros, 0, NULL, NULL);
    if (st != CL_SUCCESS) {
        gj_cl_fail(st, "writing the frame constants", err, errlen);
        return GJ_EXIT_OPENCL;
    }
    /* Where buffers must be written whole (gj_cl_quirk_whole_writes: Oclgrind), one iteration
     * per sync and counters[1] reset by writing all the counters as last read. The fused
     * kernel runs one launch per sync: each launch follows GJ_PATHS_PER_LAUNCH paths per slot. */
    const int whole_writes = gj_cl_quirk_whole_writes(cl);
    const int fused = r->stages.paths != NULL;
    const int iters_per_sync = prof || whole_writes || fused ? 1 : GJ_ITERS_PER_SYNC;
    cl_uint c[GJ_RENDER_COUNTERS] = { 0 };
    size_t slots = r->slots, cont = 0, next = 0;
    for (int iter = 0;; iter++) {
        size_t remaining = next < pass_samples ? pass_samples - next : 0;
        size_t gen = slots - cont < remaining ? slots - cont : remaining;
        size_t active = cont + gen;
        if (prof && !fused) {
            gj_profile_live(prof, iter, (double)active / (double)slots);
            prof->extension_rays += active;
        }
        /* Several wavefront iterations per host sync (an iteration on a drained wavefront
         * costs only the launches); one with a profile, which counts the live slots of
         * every iteration. */
        for (int rep = 0; rep < iters_per_sync; rep++) {
            /* counters[1] (paths continuing) is read only after the last iteration of the
             * batch: reset it only before that one. */
            static const cl_uint zero1 = 0;
            if (rep == iters_per_sync - 1) {
                if (whole_writes) {
                    c[1] = 0;
                    st = clEnqueueWriteBuffer(cl->queue, r->counters, CL_TRUE, 0, sizeof c, c, 0, NULL, NULL);
                } else {
                    st = clEnqueueWriteBuffer(cl->queue, r->counters, CL_FALSE, sizeof(cl_uint), sizeof(cl_uint),
                                              &zero1, 0, NULL, NULL);
                }
                if (st != CL_SUCCESS) {
                    gj_cl_fail(st, "resetting counters", err, errlen);
                    return GJ_EXIT_OPENCL;
                }
            }
            if (fused) {
                int rc = gj_stages_enqueue_kernel(&r->stages, r->stages.paths, "gj_paths",
                                                  r->stages.paths_profile_index, slots, r->stages.local, prof, err,
                                                  errlen);
                if (rc) return rc;
                continue;
            }
            for (int k = 0; k < GJ_STAGE_COUNT; k++) {
                int rc = gj_stages_enqueue(&r->stages, k, slots, prof, err, errlen);
                if (rc) return rc;
            }
        }
        st = clEnqueueReadBuffer(cl->queue, r->counters, CL_TRUE, 0, sizeof(c), c, 0, NULL, NULL);
        if (st != CL_SUCCESS) {
            gj_cl_fail(st, "reading the counters (a kernel failed?)", err, errlen);
            return GJ_EXIT_OPENCL;
        }
        cont = c[1];
        next = c[0];
        if (next >= pass_samples && cont == 0) {
            stats->nonfinite += c[2];
            if (prof) prof->shadow_rays += c[3];
            if (prof && fused) prof->extension_rays += c[4];
            break;
        }
        if (o->interrupt && *o->interrupt) {
            stats->interrupted = 1;
            return 0;
        }
        double tn = now_s();
        if (o->time_limit_s > 0 && tn - r->t0 > o->time_limit_s && r->spp_done > 0) {
            stats->time_limited = 1;
            return 0;
        }
        if (o->progress && tn - r->progress.last > (r->progress.lines ? 10.0 : 0.25)) {
            double in_pass = (double)(next < pass_samples ? next : pass_samples) - (double)cont;
            double done = (double)r->spp_done * r->num_pixels + (in_pass > 0 ? in_pass : 0);
            double rt = r->rate > 0 ? r->rate : done / (tn - r->t0 + 1e-9);
            gj_progress_print(&r->progress, done, (double)r->total_samples, (double)r->num_pixels, rt, tn - r->t0, 0);
            r->progress.last = tn;
        }
    }
    if (r->readback.queue) { /* read beside the next pass (gj_render: readback_pass) */
        *finished = 1;
        return 0;
    }
    st = clEnqueueReadBuffer(cl->queue, r->out, CL_TRUE, 0, pass_samples * sizeof(gj_spectral_sample), r->host_out, 0,
                             NULL, NULL);
    if (st != CL_SUCCESS) {
        gj_cl_fail(st, "reading the samples", err, errlen);
        return GJ_EXIT_OPENCL;
    }
    *finished = 1;
    return 0;
}

/* Register caps of two stages on NVIDIA GPUs (cl_nv_compiler_options), each applied to a build
 * of its own (gj_stages_build): the option holds for a whole program, and with it ptxas fills
 * the cap in every stage (sm_90: gj_intersect 63 -> 78 registers under 128). Uncapped, ptxas
 * gives gj_shade 168 registers (12% occupancy on sm_80/sm_90) where 128 (25%) fit without a
 * spill, and the shadow stage with the sheet walk 124 (25%) where 96 (31%) fit with 8 bytes
 * of spill (make occupancy, docs/gpu.md; tools/occupancy.sh gives ptxas the same). A cap in
 * the user's options (GJPT_CL_OPTIONS=-cl-nv-maxrregcount=N) replaces them. */
#define GJ_NV_SHADE_MAX_REGISTERS 128
#define GJ_NV_SHADOW_WALK_MAX_REGISTERS 96

/* Threads for the film's reduction (gj_film_add_samples_threads) beside a device of this type:
 * one beside a CPU device (its cores render), else the host's cores but one, at most
 * GJ_FILM_MAX_THREADS (a serial reduction, ~37 Msamples/s on one core, would hold a GPU up). */
static int film_threads(cl_device_type type)
{
    if (type & CL_DEVICE_TYPE_CPU) return 1;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    if (cores - 1 > GJ_FILM_MAX_THREADS) return GJ_FILM_MAX_THREADS;
    return cores > 2 ? (int)(cores - 1) : 1;
}

/* Whether a pass's samples are read beside the next pass (pass_readback.h): on GPUs and
 * accelerators, where the copy holds the device, unless GJPT_READBACK says otherwise. On a CPU
 * device the copy is a memcpy beside the kernels' threads, and the second buffer costs host
 * memory for nothing. */
static int overlap_readback(const gj_render_options *o, const gj_cl *cl)
{
    if (o->readback) return o->readback == GJ_READBACK_OVERLAP;
    return !(cl->type & CL_DEVICE_TYPE_CPU);
}

/* 1: the paths are followed by the fused kernel (kernels/stages/paths.cl): on CPUs, unless
 * GJPT_PATH_LOOP says otherwise. A CPU runs one work-item at a time per core, so the
 * wavefront's coherence buys nothing there, while each of its five launches per segment streams
 * every slot's state through the caches; the fused loop keeps a slot's state in the core's
 * cache from the camera ray to the sample (glass_metal on PoCL: bench/chroma.md). GPUs keep the
 * wavefront: each stage's registers, not the largest stage's for all. */
static int fused_path_loop(const gj_render_options *o, const gj_cl *cl)
{
    if (o->path_loop) return o->path_loop == GJ_PATH_LOOP_FUSED;
    return (cl->type & CL_DEVICE_TYPE_CPU) != 0;
}

/* The build options of the render program. GPUs get the kernels' GPU variants
 * (-DGJ_TARGET_GPU: kernels/geometry/bvh_traverse_gpu.h), whose traversal stack entries
 * address at most GJ_BVH_GPU_MAX_FLOAT4S of the BVH (bvh_node.h; the leaves the upload
 * builds hold one group of four triangles, far below GJ_BVH_GPU_MAX_LEAF_GROUPS). A scene
 * with neither sheets, cut-outs nor media gets a shadow stage without the walk through them
 * (-DGJ_SHADOW_ANY_HIT_ONLY, kernels/stages/shadow.cl), one with sheets or cut-outs but no
 * media a walk without the media's code (-DGJ_SHADOW_NO_MEDIA), on every device; one without
 * normal maps and anisotropy gets the shade stage without the tangent space
 * (-DGJ_NO_TANGENT_SPACE: the anisotropic lobes and their frame compiled out, no registers
 * spent on them). The kernel feature groups the scene does not use (textures, layers, lights
 * other than emissive triangles, sheets: kernels/render/kernel_features.h) are compiled out
 * (-DGJ_FEATURES_OFF), on every device, unless GJPT_KERNEL_FEATURES=all; the image is the same
 * bit for bit. */
static int program_options(const gj_render_options *o, const gj_cl *cl, const gj_scene_gpu *g, char *opts, size_t n,
                           char stage_opts[GJ_STAGE_COUNT][64], char *err, size_t errlen)
{
    int gpu = (cl->type & CL_DEVICE_TYPE_GPU) != 0;
    if (gpu && g->bvh_float4s >= (size_t)GJ_BVH_GPU_MAX_FLOAT4S) {
        snprintf(err, errlen, "render: the BVH (%zu MiB) exceeds the GPU traversal's 2 GiB", g->bvh_float4s >> 16);
        return GJ_EXIT_INPUT;
    }
    int walk = (g->optics_flags & (GJ_SCENE_HAS_SHEETS | GJ_SCENE_HAS_CUTOUTS | GJ_SCENE_HAS_MEDIA)) != 0;
    int media = (g->optics_flags & GJ_SCENE_HAS_MEDIA) != 0;
    int tangent = (g->optics_flags & GJ_SCENE_HAS_TANGENT_SPACE) != 0;
    const char *fused = fused_path_loop(o, cl) ? "-DGJ_FUSED_PATHS " : "";
    char features[48] = "";
    /* GJPT_KERNEL_FEATURES=all reaches every render through the device's settings (the CLI's and the
     * in-process tests' alike), or through the options */
    int all = o->all_kernel_features || cl->settings.all_kernel_features;
    int off = all ? 0 : GJ_FEATURES_ALL & ~g->kernel_features;
    if (off) snprintf(features, sizeof features, "-DGJ_FEATURES_OFF=%d ", off);
    snprintf(opts, n, "%s%s%s %s%s %s %s %s%s%s%s%s", fused, features, gpu ? "-DGJ_TARGET_GPU" : "",
             walk ? "" : "-DGJ_SHADOW_ANY_HIT_ONLY",
             walk && !media ? "-DGJ_SHADOW_NO_MEDIA" : "", tangent ? "" : "-DGJ_NO_TANGENT_SPACE",
             o->no_polarization ? "-DGJ_NO_POLARIZATION" : "", o->aov ? GJ_AOV_STAGE_OPTION " " : "",
             (g->optics_flags & GJ_SCENE_HAS_DOUBLE_REFRACTION) ? "-DGJ_DOUBLE_REFRACTION " : "",
             (g->optics_flags & GJ_SCENE_HAS_BIAXIAL_REFRACTION) ? "-DGJ_BIAXIAL_REFRACTION " : "",
             (g->optics_flags & GJ_SCENE_HAS_CRYSTAL_PAIR) ? "-DGJ_CRYSTAL_PAIR " : "",
             o->cl_options ? o->cl_options : "");
    for (int i = 0; i < GJ_STAGE_COUNT; i++) stage_opts[i][0] = 0;
    if (gpu && strstr(cl->extensions, "cl_nv_compiler_options") &&
        !(o->cl_options && strstr(o->cl_options, "-cl-nv-maxrregcount"))) {
        snprintf(stage_opts[GJ_STAGE_SHADE], 64, "-cl-nv-maxrregcount=%d", GJ_NV_SHADE_MAX_REGISTERS);
        if (walk) snprintf(stage_opts[GJ_STAGE_SHADOW], 64, "-cl-nv-maxrregcount=%d", GJ_NV_SHADOW_WALK_MAX_REGISTERS);
    }
    return 0;
}

/* Without r->readback: the pass's samples, read into r->host_out, go to the film's thread
 * (film_feed.h), and host_out takes the other host buffer (*spare, made at the first pass). */
static void feed_pass(render_run *r, gj_film_feed *feed, gj_spectral_sample **spare, size_t pass_samples)
{
    gj_film_feed_wait(feed); /* the previous pass is in the film: its buffer is free */
    if (!*spare) *spare = malloc(r->max_pass_samples * sizeof **spare);
    if (*spare) {
        gj_spectral_sample *filled = r->host_out;
        r->host_out = *spare;
        *spare = filled;
        gj_film_feed_start(feed, filled, pass_samples);
    } else { /* no second buffer: the film is filled here */
        gj_film_feed_start(feed, r->host_out, pass_samples);
        gj_film_feed_wait(feed);
    }
}

/* With r->readback: the read in flight (the pass before) waited for and its samples handed to
 * the film's thread (film_feed.h). A failed read takes its pass out of r->spp_done and
 * stats->passes: the film holds samples 0 .. spp_done - 1 of every pixel whatever happens (the
 * AOV film, --aov, keeps that pass's first hits and the next one's: an image of the exit-3 render
 * only, as a resume refuses --aov). */
static int readback_take(render_run *r, gj_film_feed *feed, gj_render_stats *stats, char *err, size_t errlen)
{
    const gj_spectral_sample *prev;
    size_t prev_n;
    int rc = gj_pass_readback_finish(&r->readback, &prev, &prev_n, err, errlen);
    gj_film_feed_wait(feed); /* the pass before that is in the film: its host buffer is free */
    if (rc && r->read_spp) {
        r->spp_done -= r->read_spp;
        stats->passes--;
    } else if (prev) {
        gj_film_feed_start(feed, prev, prev_n);
    }
    r->read_spp = 0;
    return rc;
}

/* With r->readback: the pass of spp_pass just finished on the device goes to the film in two
 * steps beside the passes after it. The pass before it, whose read ran beside this one, goes to
 * the film's thread, the kernels are bound to the other device buffer and this pass's read
 * starts: the film takes the passes in order, one behind the device. Returns 0, or an error code
 * with a message (no read then in flight). */
static int readback_pass(render_run *r, gj_film_feed *feed, gj_render_stats *stats, size_t pass_samples,
                         int spp_pass, char *err, size_t errlen)
{
    int rc = readback_take(r, feed, stats, err, errlen);
    if (!rc) rc = gj_stages_bind_output(&r->stages, gj_pass_readback_other(&r->readback), err, errlen);
    /* the read after a marker behind the pass's kernels: the order of two queues is an event's
     * (the marker is complete already, the counters having been read after those kernels) */
    cl_event pass_done = NULL;
    if (!rc && clEnqueueMarkerWithWaitList(r->cl->queue, 0, NULL, &pass_done) != CL_SUCCESS) {
        snprintf(err, errlen, "clEnqueueMarkerWithWaitList after the pass failed");
        rc = GJ_EXIT_OPENCL;
    }
    if (!rc) rc = gj_pass_readback_start(&r->readback, pass_samples, pass_done, err, errlen);
    if (pass_done) clReleaseEvent(pass_done);
    if (!rc) r->read_spp = spp_pass;
    return rc;
}

/* Every finished pass in the film: the read in flight (r->readback) added, and the film's
 * thread done. Returns 0, or an error code with a message (spp_done then without that pass). */
static int film_catch_up(render_run *r, gj_film_feed *feed, gj_render_stats *stats, char *err, size_t errlen)
{
    int rc = readback_take(r, feed, stats, err, errlen);
    gj_film_feed_wait(feed);
    return rc;
}

/* ---- the wavelength guide (--spectral-guide) ------------------------------------------------
 * A pilot render of o->spectral_guide_spp samples per pixel with its own seed (a hash of the
 * render's: the guide is a function of scene, options and seed only, so resumed, split and
 * multi-device renders see the same guide), its samples reduced to the guide's table
 * (host/film/spectral_guide.h), which replaces the scene's wl_guide buffer (off: one 0). */
static void guide_samples(const gj_spectral_sample *s, size_t n, void *user)
{
    gj_spectral_guide_add_samples(user, s, n);
}

static int spectral_guide_pilot(gj_cl *cl, const gj_scene *scene, const gj_render_options *o, float **table,
                                size_t *count, char *err, size_t errlen)
{
    *table = NULL;
    gj_spectral_guide *sg = gj_spectral_guide_create(o->width, o->height, o->spectral_guide_tile,
                                                     o->spectral_guide_alpha);
    gj_film *film = gj_film_create(o->width, o->height, err, errlen);
    if (!sg || !film) {
        gj_spectral_guide_destroy(sg);
        gj_film_destroy(film);
        snprintf(err, errlen, "render: --spectral-guide: bad parameters or no memory (tile %d, alpha %g)",
                 o->spectral_guide_tile, (double)o->spectral_guide_alpha);
        return GJ_EXIT_USAGE;
    }
    gj_spectral_guide_set_mode(sg, o->spectral_guide_mode);
    gj_render_options p = *o;
    p.spectral_guide = 0;
    p.spp = o->spectral_guide_spp;
    p.first_sample = 0;
    p.seed = gj_hash_u32(o->seed ^ 0x6a09e667u) ^ 0xbb67ae85u;
    p.time_limit_s = 0.0;
    p.checkpoint = NULL;
    p.checkpoint_s = 0.0;
    p.progress = 0;
    p.profile = 0;
    p.spectral = NULL;
    p.aov = NULL;
    p.on_samples = guide_samples;
    p.user = sg;
    gj_render_stats stats;
    int rc = gj_render(cl, scene, &p, film, &stats, NULL, err, errlen);
    if (!rc) {
        *table = gj_spectral_guide_table(sg, count);
        if (!*table) {
            snprintf(err, errlen, "render: out of host memory for the wavelength guide");
            rc = GJ_EXIT_DEVICE_MEMORY;
        }
    }
    gj_spectral_guide_destroy(sg);
    gj_film_destroy(film);
    return rc;
}

static int spectral_guide_install(gj_cl *cl, gj_scene_gpu *g, const float *table, size_t count, char *err,
                                  size_t errlen)
{
    cl_int st;
    cl_mem m = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, count * sizeof(float),
                              (void *)table, &st);
    if (st != CL_SUCCESS) {
        snprintf(err, errlen, "cannot create the wavelength guide buffer (%.1f MiB): %s",
                 count * sizeof(float) / 1048576.0, gj_cl_error_name(st));
        return GJ_EXIT_DEVICE_MEMORY;
    }
    if (g->buf.wl_guide) clReleaseMemObject(g->buf.wl_guide);
    g->buf.wl_guide = m;
    g->device_bytes += count * sizeof(float);
    return 0;
}

int gj_render(gj_cl *cl, const gj_scene *scene, const gj_render_options *o, gj_film *film,
              gj_render_stats *stats, gj_profile *prof, char *err, size_t errlen)
{
    memset(stats, 0, sizeof(*stats));
    if (prof) memset(prof, 0, sizeof(*prof));
    double t_setup = now_s();
    if (o->width <= 0 || o->height <= 0 || o->spp <= 0 || !o->camera) {
        snprintf(err, errlen, "render: bad options (size %dx%d, spp %d)", o->width, o->height, o->spp);
        return GJ_EXIT_USAGE;
    }
    if (o->spectral && (gj_spectral_film_width(o->spectral) != o->width ||
                        gj_spectral_film_height(o->spectral) != o->height)) {
        snprintf(err, errlen, "render: the spectral film is %d x %d, the image %d x %d",
                 gj_spectral_film_width(o->spectral), gj_spectral_film_height(o->spectral), o->width, o->height);
        return GJ_EXIT_USAGE;
    }
    if (o->aov && (gj_aov_film_width(o->aov) != o->width || gj_aov_film_height(o->aov) != o->height)) {
        snprintf(err, errlen, "render: the AOV film is %dx%d, the image %dx%d", gj_aov_film_width(o->aov),
                 gj_aov_film_height(o->aov), o->width, o->height);
        return GJ_EXIT_USAGE;
    }
    render_run r;
    memset(&r, 0, sizeof(r));
    r.cl = cl;
    r.o = o;
    /* The film is filled on a thread of its own while the next pass renders (film_feed.h):
     * the pass's samples go to `spare`, and host_out takes the other buffer. */
    gj_film_feed feed;
    gj_film_feed_init(&feed, film, o->spectral, o->on_samples, o->user, film_threads(cl->type));
    gj_spectral_sample *spare = NULL;
    gj_scene_gpu g;
    int rc = gj_scene_gpu_upload(cl, scene, &o->env, &g, err, errlen);
    if (rc) return rc;
    stats->default_env = g.default_env;
    if (o->spectral_guide) {
        float *table;
        size_t count = 0;
        rc = spectral_guide_pilot(cl, scene, o, &table, &count, err, errlen);
        if (!rc) rc = spectral_guide_install(cl, &g, table, count, err, errlen);
        free(table);
        if (rc) goto out;
    }

    char opts[1536], stage_opts[GJ_STAGE_COUNT][64];
    rc = program_options(o, cl, &g, opts, sizeof opts, stage_opts, err, errlen);
    const char *stage_list[GJ_STAGE_COUNT];
    for (int i = 0; i < GJ_STAGE_COUNT; i++) stage_list[i] = stage_opts[i];
    if (!rc)
        rc = gj_stages_build(&r.stages, cl, opts, stage_list, fused_path_loop(o, cl), o->local_size, prof, err, errlen);
    int retried = 0;
    r.overlap_readback = overlap_readback(o, cl);
    if (!rc) {
        plan_slots(&r);
        rc = create_buffers(&r, scene, &g, prof, err, errlen);
        if (rc) rc = retry_with_half_slots(&r, scene, &g, prof, rc, &retried, err, errlen);
    }
    if (rc) goto out;
    gj_frame_setup(&r.fr, o, &g, r.num_pixels);
    if (prof) prof->slots = r.slots;

    stats->setup_seconds = now_s() - t_setup;
    r.t0 = now_s();
    double last_ckpt = r.t0;
    r.progress.lines = o->progress == 2;
    r.progress.last = r.t0;
    size_t num_pixels = r.num_pixels;
    int spp_pass = (int)((r.slots + num_pixels - 1) / num_pixels);
    if (spp_pass > o->spp) spp_pass = o->spp;
    while (r.spp_done < o->spp) {
        if (spp_pass > r.max_spp_pass) spp_pass = r.max_spp_pass;
        if (spp_pass > o->spp - r.spp_done) spp_pass = o->spp - r.spp_done;
        if (spp_pass < 1) spp_pass = 1;
        size_t pass_samples = num_pixels * (size_t)spp_pass;
        double tp = now_s();
        int finished;
        r.pass_first = o->first_sample + (unsigned)r.spp_done;
        rc = run_pass(&r, pass_samples, stats, prof, &finished, err, errlen);
        if (rc) {
            /* the passes before it into the film, then new buffers */
            char read_err[256];
            if (film_catch_up(&r, &feed, stats, read_err, sizeof read_err))
                fprintf(stderr, "%srender: %s; that pass is rendered again\n", o->progress ? "\n" : "", read_err);
            rc = retry_with_half_slots(&r, scene, &g, prof, rc, &retried, err, errlen);
            if (!rc) continue; /* the same pass again, on the new buffers */
        }
        if (rc || !finished) break;
        /* The AOVs of the same samples, with the pass's frame constants (before the next pass's). */
        if (o->aov && (rc = gj_aov_stage_run(&r.aov, &r.stages, o->aov, spp_pass, prof, err, errlen))) break;
        if (r.readback.queue) {
            if ((rc = readback_pass(&r, &feed, stats, pass_samples, spp_pass, err, errlen))) break;
        } else {
            feed_pass(&r, &feed, &spare, pass_samples);
        }
        r.spp_done += spp_pass;
        stats->passes++;
        double tn = now_s();
        double pass_rate = pass_samples / fmax(tn - tp, 1e-9);
        r.rate = pass_rate;
        if (o->progress && (!r.progress.lines || tn - r.progress.last > 10.0)) {
            gj_progress_print(&r.progress, (double)r.spp_done * num_pixels, (double)r.total_samples, (double)num_pixels,
                              r.rate, tn - r.t0, 0);
            r.progress.last = tn;
        }
        /* Next pass: about one second of work (or until the time limit). */
        double target = 1.0;
        if (o->time_limit_s > 0) {
            double left = o->time_limit_s - (tn - r.t0);
            if (left <= 0) { if (r.spp_done < o->spp) stats->time_limited = 1; break; }
            if (left < target) target = left;
        }
        int want = (int)(pass_rate * target / num_pixels);
        spp_pass = want < 1 ? 1 : want;
        if (o->checkpoint && o->checkpoint_s > 0 && tn - last_ckpt >= o->checkpoint_s && r.spp_done < o->spp) {
            if ((rc = film_catch_up(&r, &feed, stats, err, errlen))) break;
            o->checkpoint(film, o->user);
            last_ckpt = now_s();
        }
        if (o->interrupt && *o->interrupt) { stats->interrupted = 1; break; }
    }
    {
        char unused[256];
        int crc = rc ? film_catch_up(&r, &feed, stats, unused, sizeof unused)
                     : film_catch_up(&r, &feed, stats, err, errlen);
        if (!rc) rc = crc;
    }
    stats->readback = r.readback.queue ? GJ_READBACK_OVERLAP : GJ_READBACK_SERIAL; /* after any retry */
    stats->readback_pinned = (r.readback.pinned[0] != NULL) + (r.readback.pinned[1] != NULL);
    stats->seconds = now_s() - r.t0;
    stats->spp_done = r.spp_done;
    stats->samples = (uint64_t)r.spp_done * num_pixels;
    if (o->progress && !rc)
        gj_progress_print(&r.progress, (double)stats->samples, (double)r.total_samples, (double)num_pixels,
                          stats->samples / fmax(stats->seconds, 1e-9), stats->seconds, 1);
    if (prof) {
        prof->frame_seconds = stats->seconds;
        prof->camera_rays = stats->samples;
    }
    if (!rc && stats->interrupted) rc = GJ_EXIT_INTERRUPTED;
out:
    {
        char unused[256];
        film_catch_up(&r, &feed, stats, unused, sizeof unused); /* after a failed set-up; else nothing left */
    }
    free(spare);
    stats->gpu = g;
    release_run(&r);
    gj_scene_gpu_release(&g);
    return rc;
}

/* ---- several devices ------------------------------------------------------------------------
 * One worker thread per device, each with its own scene upload, program, queue, path state and
 * pass output (render_run). A worker takes the next range of samples of every pixel, sized to
 * about one second of its own measured throughput (so faster devices take more: the balance is
 * by throughput), renders it, and hands the samples back. Passes enter the film in the order of
 * their samples, whichever device finished first, so the film's double sums are added in the
 * same order as on one device and the image equals a one-device render of the same samples bit
 * for bit when the devices compute alike (the same implementation; PoCL's CPU device opened
 * twice or split by fission). A pass that was stopped (interrupt, time limit, a device fault)
 * ends the render at its first sample: the passes after it are dropped. No device takes a pass
 * before every device has its program and buffers (as Cycles' multi-device loads every device's
 * kernels first): a device whose build ran late would otherwise find the samples all handed out
 * and render none, and a set-up that fails stops the render before any pass.
 *
 * The film is filled by a thread of its own (film_main), as film_feed.h does for one device: a
 * worker hands its pass over and starts the next one at once, where adding it to the film (and
 * the checkpoints that the film's thread writes) held the lock that every device needs for its
 * next range, so that all of them waited for each reduction. A worker with a pass to hand over
 * waits while FILM_QUEUE_PER_DEVICE passes per device wait for the film's thread, so a film
 * slower than the devices holds the devices back instead of filling the host's memory. (The
 * passes behind a gap, waiting for an earlier pass of a slower device, are not counted: each is
 * about a second of one device's work, and the gap closes when that pass ends.) */

typedef struct pass_done {
    unsigned int first, spp;
    gj_spectral_sample *samples;
    size_t n;
    struct pass_done *next;     /* pending: sorted by first; to_film: in the film's order */
} pass_done;

/* Passes per device that may wait for the film's thread. */
#define FILM_QUEUE_PER_DEVICE 2

typedef struct multi_render multi_render;

typedef struct device_worker {
    multi_render *m;
    render_run r;
    gj_scene_gpu g;
    gj_render_options o;        /* the caller's, without progress, checkpoints or sample callbacks */
    gj_render_stats stats;
    pthread_t thread;
    int uploaded, running, rc, spp_done, passes;
    double rate;                /* samples per second, measured */
    char err[1024];
} device_worker;

struct multi_render {
    pthread_mutex_t lock;
    const gj_render_options *o;
    const gj_scene *scene;
    gj_film *film;
    unsigned int next, end;     /* the next sample to hand out, the end of the render's samples */
    unsigned int handed;        /* samples o->first_sample .. handed - 1 are in the film or in to_film */
    unsigned int committed;     /* the film holds samples o->first_sample .. committed - 1 */
    pass_done *pending;         /* finished passes not yet handed to the film (a gap before them) */
    pass_done *to_film, **to_film_tail; /* handed to the film's thread, in order */
    int to_film_count;
    int film_done;              /* no more passes will be handed over: the film's thread ends */
    pthread_cond_t film_wake;   /* to_film has a pass, or film_done */
    pthread_cond_t film_took;   /* the film's thread took a pass (room in to_film) */
    int stop;                   /* no more passes: interrupt, time limit, a failed device */
    double t0, last_ckpt;
    gj_progress progress;
    int passes, ndev;
    int film_threads;           /* film_threads: 1 if any device is a CPU */
    int ready;                  /* workers whose set-up has ended, well or not */
    pthread_cond_t all_ready;   /* ready == ndev, or stop */
};

/* Hands the pending passes that continue the film to the film's thread, in sample order.
 * Called with the lock. */
static void hand_passes(multi_render *m)
{
    while (m->pending && m->pending->first == m->handed) {
        pass_done *p = m->pending;
        m->pending = p->next;
        p->next = NULL;
        *m->to_film_tail = p;
        m->to_film_tail = &p->next;
        m->to_film_count++;
        m->handed += p->spp;
    }
    if (m->to_film) pthread_cond_signal(&m->film_wake);
}

/* The film's thread: adds the passes handed over, one at a time and in order, outside the lock,
 * then counts them, prints the progress and writes the checkpoints (only this thread touches the
 * film while the workers run). */
static void *film_main(void *arg)
{
    multi_render *m = arg;
    const gj_render_options *o = m->o;
    size_t num_pixels = (size_t)o->width * o->height;
    pthread_mutex_lock(&m->lock);
    for (;;) {
        while (!m->to_film && !m->film_done) pthread_cond_wait(&m->film_wake, &m->lock);
        pass_done *p = m->to_film;
        if (!p) break;
        m->to_film = p->next;
        if (!m->to_film) m->to_film_tail = &m->to_film;
        m->to_film_count--;
        pthread_cond_broadcast(&m->film_took);
        pthread_mutex_unlock(&m->lock);
        if (o->on_samples) o->on_samples(p->samples, p->n, o->user);
        gj_film_add_samples_threads(m->film, p->samples, p->n, m->film_threads);
        if (o->spectral) gj_spectral_film_add_samples(o->spectral, p->samples, p->n);
        pthread_mutex_lock(&m->lock);
        m->committed += p->spp;
        m->passes++;
        int more = m->committed < m->end;
        pthread_mutex_unlock(&m->lock);
        free(p->samples);
        free(p);
        double tn = now_s();
        double done = (double)(m->committed - o->first_sample) * num_pixels;
        if (o->progress && (!m->progress.lines || tn - m->progress.last > 10.0)) {
            gj_progress_print(&m->progress, done, (double)o->spp * num_pixels, (double)num_pixels,
                              done / fmax(tn - m->t0, 1e-9), tn - m->t0, 0);
            m->progress.last = tn;
        }
        if (o->checkpoint && o->checkpoint_s > 0 && tn - m->last_ckpt >= o->checkpoint_s && more) {
            o->checkpoint(m->film, o->user);
            m->last_ckpt = now_s();
        }
        pthread_mutex_lock(&m->lock);
    }
    pthread_mutex_unlock(&m->lock);
    return NULL;
}

static void *device_worker_main(void *arg)
{
    device_worker *w = arg;
    multi_render *m = w->m;
    render_run *r = &w->r;
    int retried = 0;
    char opts[1536], stage_opts[GJ_STAGE_COUNT][64];
    size_t num_pixels = (size_t)w->o.width * w->o.height;
    w->rc = program_options(&w->o, r->cl, &w->g, opts, sizeof opts, stage_opts, w->err, sizeof w->err);
    const char *stage_list[GJ_STAGE_COUNT];
    for (int i = 0; i < GJ_STAGE_COUNT; i++) stage_list[i] = stage_opts[i];
    if (!w->rc)
        w->rc = gj_stages_build(&r->stages, r->cl, opts, stage_list, fused_path_loop(&w->o, r->cl), w->o.local_size,
                                NULL, w->err, sizeof w->err);
    if (!w->rc) {
        plan_slots(r);
        w->rc = create_buffers(r, m->scene, &w->g, NULL, w->err, sizeof w->err);
        if (w->rc) w->rc = retry_with_half_slots(r, m->scene, &w->g, NULL, w->rc, &retried, w->err, sizeof w->err);
    }
    if (!w->rc) gj_frame_setup(&r->fr, &w->o, &w->g, r->num_pixels);
    pthread_mutex_lock(&m->lock); /* the start line: every device set up, or the render stopped */
    m->ready++;
    if (w->rc) m->stop = 1;
    pthread_cond_broadcast(&m->all_ready);
    while (m->ready < m->ndev && !m->stop) pthread_cond_wait(&m->all_ready, &m->lock);
    pthread_mutex_unlock(&m->lock);
    r->t0 = m->t0;
    int spp_pass = (int)((r->slots + num_pixels - 1) / num_pixels);
    while (!w->rc) {
        pthread_mutex_lock(&m->lock);
        if (m->stop || m->next >= m->end) {
            pthread_mutex_unlock(&m->lock);
            break;
        }
        /* Guided: at most a fair share of what is left, so that the last passes are spread over
         * the devices instead of one long pass on one device while the others idle. */
        unsigned int share = (m->end - m->next + (unsigned)m->ndev - 1) / (unsigned)m->ndev;
        if (spp_pass > r->max_spp_pass) spp_pass = r->max_spp_pass;
        if ((unsigned)spp_pass > share) spp_pass = (int)share;
        if (spp_pass < 1) spp_pass = 1;
        unsigned int first = m->next;
        m->next += (unsigned)spp_pass;
        pthread_mutex_unlock(&m->lock);
        size_t pass_samples = num_pixels * (size_t)spp_pass;
        double tp = now_s();
        int finished = 0;
        r->pass_first = first;
        w->rc = run_pass(r, pass_samples, &w->stats, NULL, &finished, w->err, sizeof w->err);
        while (w->rc) { /* a device fault: once with half the slots, the same pass again */
            w->rc = retry_with_half_slots(r, m->scene, &w->g, NULL, w->rc, &retried, w->err, sizeof w->err);
            if (!w->rc) w->rc = run_pass(r, pass_samples, &w->stats, NULL, &finished, w->err, sizeof w->err);
            else break;
        }
        pass_done *p = NULL;
        if (!w->rc && finished) {
            p = calloc(1, sizeof *p);
            if (p) p->samples = malloc(pass_samples * sizeof *p->samples);
            if (!p || !p->samples) {
                free(p);
                p = NULL;
                snprintf(w->err, sizeof w->err, "out of host memory for a pass of %zu samples", pass_samples);
                w->rc = GJ_EXIT_DEVICE_MEMORY;
            } else {
                memcpy(p->samples, r->host_out, pass_samples * sizeof *p->samples);
                p->first = first;
                p->spp = (unsigned)spp_pass;
                p->n = pass_samples;
            }
        }
        pthread_mutex_lock(&m->lock);
        if (p) {
            /* room in the film's queue first (the film's thread always makes progress) */
            while (m->to_film_count >= FILM_QUEUE_PER_DEVICE * m->ndev) pthread_cond_wait(&m->film_took, &m->lock);
            pass_done **at = &m->pending;
            while (*at && (*at)->first < p->first) at = &(*at)->next;
            p->next = *at;
            *at = p;
            hand_passes(m);
            w->spp_done += spp_pass;
            w->passes++;
        } else {
            /* stopped or failed: no pass from this one on enters the film */
            m->stop = 1;
            if (first < m->end) m->end = first;
        }
        pthread_mutex_unlock(&m->lock);
        if (!p) break;
        r->spp_done = w->spp_done;
        double tn = now_s();
        w->rate = pass_samples / fmax(tn - tp, 1e-9);
        double target = 1.0;
        if (w->o.time_limit_s > 0) {
            double left = w->o.time_limit_s - (tn - m->t0);
            if (left <= 0) break;
            if (left < target) target = left;
        }
        int want = (int)(w->rate * target / num_pixels);
        spp_pass = want < 1 ? 1 : want;
    }
    if (w->rc) {
        pthread_mutex_lock(&m->lock);
        m->stop = 1;
        pthread_mutex_unlock(&m->lock);
    }
    return NULL;
}

int gj_render_devices(gj_cl *const *cls, int ndev, const gj_scene *scene, const gj_render_options *o, gj_film *film,
                      gj_render_stats *stats, gj_render_device_stats *per_device, char *err, size_t errlen)
{
    memset(stats, 0, sizeof(*stats));
    if (ndev < 1 || o->width <= 0 || o->height <= 0 || o->spp <= 0 || !o->camera) {
        snprintf(err, errlen, "render: bad options (%d devices, size %dx%d, spp %d)", ndev, o->width, o->height, o->spp);
        return GJ_EXIT_USAGE;
    }
    double t_setup = now_s();
    device_worker *w = calloc((size_t)ndev, sizeof *w);
    if (!w) {
        snprintf(err, errlen, "render: out of host memory");
        return GJ_EXIT_DEVICE_MEMORY;
    }
    multi_render m;
    memset(&m, 0, sizeof m);
    pthread_mutex_init(&m.lock, NULL);
    pthread_cond_init(&m.all_ready, NULL);
    pthread_cond_init(&m.film_wake, NULL);
    pthread_cond_init(&m.film_took, NULL);
    m.o = o;
    m.scene = scene;
    m.film = film;
    m.next = m.handed = m.committed = o->first_sample;
    m.to_film_tail = &m.to_film;
    m.end = o->first_sample + (unsigned)o->spp;
    m.ndev = ndev;
    m.film_threads = GJ_FILM_MAX_THREADS;
    for (int i = 0; i < ndev; i++) {
        int t = film_threads(cls[i]->type);
        if (t < m.film_threads) m.film_threads = t;
    }
    int rc = 0;
    float *guide = NULL;   /* --spectral-guide: one pilot (on the first device) for all */
    size_t guide_count = 0;
    if (o->spectral_guide) rc = spectral_guide_pilot(cls[0], scene, o, &guide, &guide_count, err, errlen);
    for (int i = 0; i < ndev && !rc; i++) { /* uploads one after the other: messages stay in order */
        w[i].m = &m;
        w[i].o = *o;
        w[i].o.progress = 0;
        w[i].o.checkpoint = NULL;
        w[i].o.on_samples = NULL;
        w[i].r.cl = cls[i];
        w[i].r.o = &w[i].o;
        rc = gj_scene_gpu_upload(cls[i], scene, &o->env, &w[i].g, err, errlen);
        if (rc) break;
        w[i].uploaded = 1;
        if (guide) rc = spectral_guide_install(cls[i], &w[i].g, guide, guide_count, err, errlen);
    }
    free(guide);
    stats->setup_seconds = now_s() - t_setup;
    m.t0 = m.last_ckpt = now_s();
    m.progress.lines = o->progress == 2;
    m.progress.last = m.t0;
    pthread_t film_thread;
    int film_running = 0;
    if (!rc) {
        if (pthread_create(&film_thread, NULL, film_main, &m)) {
            snprintf(err, errlen, "render: cannot start the film's thread");
            rc = GJ_EXIT_OPENCL;
        } else
            film_running = 1;
    }
    for (int i = 0; i < ndev && !rc; i++) {
        if (pthread_create(&w[i].thread, NULL, device_worker_main, &w[i])) {
            snprintf(err, errlen, "render: cannot start a thread for device %d", i);
            rc = GJ_EXIT_OPENCL;
            pthread_mutex_lock(&m.lock);
            m.stop = 1;
            pthread_cond_broadcast(&m.all_ready);
            pthread_mutex_unlock(&m.lock);
            break;
        }
        w[i].running = 1;
    }
    for (int i = 0; i < ndev; i++)
        if (w[i].running) pthread_join(w[i].thread, NULL);
    if (film_running) { /* the passes handed over go into the film */
        pthread_mutex_lock(&m.lock);
        m.film_done = 1;
        pthread_cond_signal(&m.film_wake);
        pthread_mutex_unlock(&m.lock);
        pthread_join(film_thread, NULL);
    }
    for (int i = 0; i < ndev; i++) {
        if (!rc && w[i].rc) {
            rc = w[i].rc;
            char label[320];
            snprintf(err, errlen, "%s: %s", gj_cl_label(cls[i], label, sizeof label), w[i].err);
        }
        stats->nonfinite += w[i].stats.nonfinite;
        if (w[i].stats.interrupted) stats->interrupted = 1;
        if (w[i].stats.time_limited) stats->time_limited = 1;
        if (per_device) {
            per_device[i].spp = w[i].spp_done;
            per_device[i].passes = w[i].passes;
            per_device[i].slots = w[i].r.slots;
            per_device[i].samples_per_second = w[i].rate;
        }
    }
    while (m.pending) { /* passes after a stopped one */
        pass_done *p = m.pending;
        m.pending = p->next;
        free(p->samples);
        free(p);
    }
    stats->seconds = now_s() - m.t0;
    stats->spp_done = (int)(m.committed - o->first_sample);
    stats->passes = m.passes;
    stats->samples = (uint64_t)stats->spp_done * (uint64_t)o->width * (uint64_t)o->height;
    if (!rc && o->interrupt && *o->interrupt) stats->interrupted = 1;
    if (!rc && stats->spp_done < o->spp && !stats->interrupted && o->time_limit_s > 0) stats->time_limited = 1;
    if (o->progress && !rc)
        gj_progress_print(&m.progress, (double)stats->samples, (double)o->spp * o->width * o->height,
                          (double)o->width * o->height, stats->samples / fmax(stats->seconds, 1e-9), stats->seconds, 1);
    if (!rc && stats->interrupted) rc = GJ_EXIT_INTERRUPTED;
    stats->default_env = w[0].g.default_env;
    stats->gpu = w[0].g;
    for (int i = 0; i < ndev; i++) {
        release_run(&w[i].r);
        if (w[i].uploaded) gj_scene_gpu_release(&w[i].g);
    }
    pthread_cond_destroy(&m.film_took);
    pthread_cond_destroy(&m.film_wake);
    pthread_cond_destroy(&m.all_ready);
    pthread_mutex_destroy(&m.lock);
    free(w);
    return rc;
}
