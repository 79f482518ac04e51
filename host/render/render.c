/* Wavefront dispatch, progressive passes, progress, limits (see render.h). */
#include "render/render.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "device/memory.h"
#include "kernels/render/frame.h"
#include "kernels/spectral/sample.h"
#include "kernels/render/path_state.h"
#include "kernels/render/scene_buffers.h"

/* Wavefront iterations enqueued per host sync (counter read), without --profile. */
#ifndef GJ_ITERS_PER_SYNC
#define GJ_ITERS_PER_SYNC 4
#endif

enum { K_GENERATE, K_INTERSECT, K_SHADE, K_SHADOW, K_WRITE, K_COUNT };
static const char *const kernel_names[K_COUNT] = { "gj_generate", "gj_intersect", "gj_shade", "gj_shadow",
                                                   "gj_write_samples" };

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
    o->spp = 16;
    o->max_depth = 8;
    o->rr_depth = 1;   /* docs/rendering.md: measured on the Cornell benchmark */
    o->env.type = GJ_ENV_NONE;
}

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

static int g_progress_lines; /* stderr is not a terminal: whole lines, seldom */

/* [bar] percent, samples per pixel done/total, Msamples/s, ETA (or the time taken). */
static void progress_print(double done, double total, double pixels, double rate, double elapsed, int final)
{
    const int W = 30;
    double f = total > 0 ? done / total : 1.0;
    if (f > 1.0) f = 1.0;
    int n = (int)(f * W);
    char bar[W + 1];
    for (int i = 0; i < W; i++) bar[i] = i < n ? '=' : (i == n ? '>' : ' ');
    bar[W] = 0;
    double eta = rate > 0 ? (total - done) / rate : 0.0;
    fprintf(stderr, "%s[%s] %5.1f%%  %.0f/%.0f spp  %.2f Msamples/s  %s %.1f s   ", g_progress_lines ? "" : "\r", bar,
            100.0 * f, pixels > 0 ? floor(done / pixels) : 0.0, pixels > 0 ? total / pixels : 0.0, rate / 1e6,
            final ? "time" : "ETA", final ? elapsed : eta);
    if (final || g_progress_lines) fputc('\n', stderr);
    fflush(stderr);
}

typedef struct render_ctx {
    gj_cl *cl;
    cl_program prog;
    cl_kernel k[K_COUNT];
    int kidx[K_COUNT];
    cl_mem state, frame, counters, out;
    size_t local;
} render_ctx;

static int set_args(render_ctx *r, const gj_scene_gpu *g, cl_uint N, char *err, size_t errlen)
{
    cl_int st = CL_SUCCESS;
    cl_kernel k;
    int which = K_GENERATE, bad_kernel = -1, bad_arg = -1;
    /* The first failure is reported with its kernel, argument index and error name. */
#define ARG(i, v)                                                                             \
    do {                                                                                      \
        cl_int s_ = clSetKernelArg(k, i, sizeof(v), &(v));                                    \
        if (s_ != CL_SUCCESS && st == CL_SUCCESS) { st = s_; bad_kernel = which; bad_arg = i; } \
    } while (0)
    for (which = 0; which < K_COUNT; which++) {
        k = r->k[which];
        int a = 0;
        ARG(a, r->state); a++;
        ARG(a, N); a++;
        ARG(a, r->frame); a++;
        ARG(a, r->counters); a++;
        ARG(a, r->out); a++;
#define BIND_SCENE_BUFFER(name, type, what) ARG(a, g->buf.name); a++;
        GJ_SCENE_BUFFERS(BIND_SCENE_BUFFER)
#undef BIND_SCENE_BUFFER
    }
#undef ARG
    if (st != CL_SUCCESS) {
        snprintf(err, errlen, "clSetKernelArg(%s, argument %d): %s", kernel_names[bad_kernel], bad_arg,
                 gj_cl_error_name(st));
        return GJ_EXIT_OPENCL;
    }
    return 0;
}

static int enqueue(render_ctx *r, int which, size_t global, gj_profile *prof, char *err, size_t errlen)
{
    cl_event ev = NULL;
    size_t g = (global + r->local - 1) / r->local * r->local;
    cl_int st = clEnqueueNDRangeKernel(r->cl->queue, r->k[which], 1, NULL, &g, &r->local, 0, NULL,
                                       prof ? &ev : NULL);
    if (st != CL_SUCCESS) {
        snprintf(err, errlen, "launching %s (global %zu, local %zu): %s", kernel_names[which], g, r->local,
                 gj_cl_error_name(st));
        return st == CL_OUT_OF_RESOURCES || st == CL_MEM_OBJECT_ALLOCATION_FAILURE ? GJ_EXIT_DEVICE_MEMORY
                                                                                    : GJ_EXIT_OPENCL;
    }
    if (prof) {
        clWaitForEvents(1, &ev);
        gj_profile_launch(prof, r->kidx[which], g, r->local, ev);
        clReleaseEvent(ev);
    }
    return 0;
}

static void release_ctx(render_ctx *r)
{
    for (int i = 0; i < K_COUNT; i++)
        if (r->k[i]) clReleaseKernel(r->k[i]);
    if (r->prog) clReleaseProgram(r->prog);
    cl_mem m[] = { r->state, r->frame, r->counters, r->out };
    for (int i = 0; i < 4; i++)
        if (m[i]) clReleaseMemObject(m[i]);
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
    render_ctx r;
    memset(&r, 0, sizeof(r));
    r.cl = cl;
    gj_scene_gpu g;
    int rc = gj_scene_gpu_upload(cl, scene, &o->env, &g, err, errlen);
    if (rc) return rc;
    stats->default_env = g.default_env;

    /* The program. On NVIDIA a profile asks the compiler for register counts. */
    int nv = strstr(cl->extensions, "cl_nv_device_attribute_query") != NULL;
    char opts[512];
    const char *extra = getenv("GJPT_CL_OPTIONS"); /* experiments: extra build options */
    const char *nopol_env = getenv("GJPT_NO_POLARIZATION");
    int no_pol = o->no_polarization || (nopol_env && atoi(nopol_env) > 0);
    snprintf(opts, sizeof(opts), "%s %s %s", (prof && nv) ? "-cl-nv-verbose" : "",
             no_pol ? "-DGJ_NO_POLARIZATION" : "", extra ? extra : "");
    if (prof && nv) setenv("GJPT_NO_CACHE", "1", 1); /* a cached binary has no build log */
    if (gj_cl_build_program(cl, "stages/render.cl", opts, &r.prog, err, errlen)) {
        rc = GJ_EXIT_OPENCL;
        goto out;
    }
    char *log = NULL;
    if (prof) {
        size_t n = 0;
        clGetProgramBuildInfo(r.prog, cl->device, CL_PROGRAM_BUILD_LOG, 0, NULL, &n);
        log = calloc(n + 1, 1);
        if (log) clGetProgramBuildInfo(r.prog, cl->device, CL_PROGRAM_BUILD_LOG, n, log, NULL);
    }
    const char *lws_env = getenv("GJPT_LOCAL_SIZE");
    r.local = lws_env && atoi(lws_env) > 0 ? (size_t)atoi(lws_env) : 64;
    if (r.local > cl->max_work_group) r.local = cl->max_work_group;
    for (int i = 0; i < K_COUNT; i++) {
        cl_int st;
        r.k[i] = clCreateKernel(r.prog, kernel_names[i], &st);
        if (st != CL_SUCCESS) {
            snprintf(err, errlen, "stages/render.cl: no kernel %s: %s", kernel_names[i], gj_cl_error_name(st));
            free(log);
            rc = GJ_EXIT_OPENCL;
            goto out;
        }
        size_t wg = 0;
        clGetKernelWorkGroupInfo(r.k[i], cl->device, CL_KERNEL_WORK_GROUP_SIZE, sizeof(wg), &wg, NULL);
        if (wg > 0 && r.local > wg) r.local = wg;
        if (prof) r.kidx[i] = gj_profile_add_kernel(prof, cl, r.k[i], kernel_names[i], log);
    }
    if (prof)
        for (int i = 0; i < prof->num_kernels; i++)
            prof->k[i].occupancy = gj_profile_nv_occupancy(cl, prof->k[i].registers, r.local);
    free(log);

    /* Path slots and the pass output. */
    size_t num_pixels = (size_t)o->width * o->height;
    /* CPUs: few slots, so that the path state (GJ_STATE_FIELDS floats a slot) stays in the
     * caches between stages; GPUs: enough to fill the device. */
    size_t slots = o->slots > 0 ? (size_t)o->slots : (cl->type & CL_DEVICE_TYPE_GPU ? (size_t)1 << 20 : (size_t)8192);
    size_t total_samples = num_pixels * (size_t)o->spp;
    if (slots > total_samples) slots = total_samples;
    /* A multiple of the work-group size and of the state's block (state.h). */
    size_t quantum = r.local % GJ_STATE_BLOCK == 0 ? r.local
                   : (GJ_STATE_BLOCK % r.local == 0 ? GJ_STATE_BLOCK : r.local * GJ_STATE_BLOCK);
    slots = (slots + quantum - 1) / quantum * quantum;
    /* Passes of up to 4M samples (100 MB of output), at least one spp. */
    size_t max_pass_samples = (size_t)1 << 22 > num_pixels ? (size_t)1 << 22 : num_pixels;
    if (max_pass_samples > total_samples) max_pass_samples = total_samples;
    max_pass_samples = (max_pass_samples + num_pixels - 1) / num_pixels * num_pixels;
    if (max_pass_samples > ((size_t)1 << 31)) max_pass_samples = ((size_t)1 << 31) / num_pixels * num_pixels;
    int max_spp_pass = (int)(max_pass_samples / num_pixels);
    size_t state_bytes = slots * GJ_STATE_FIELDS * sizeof(float);
    size_t out_bytes = max_pass_samples * sizeof(gj_spectral_sample);
    rc = gj_device_memory_check(cl, "path state and sample buffers", g.device_bytes + state_bytes + out_bytes,
                                state_bytes > out_bytes ? state_bytes : out_bytes, err, errlen);
    if (rc) goto out;
    cl_int st;
    r.state = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, state_bytes, NULL, &st);
    if (st == CL_SUCCESS) r.frame = clCreateBuffer(cl->context, CL_MEM_READ_ONLY, sizeof(gj_frame), NULL, &st);
    if (st == CL_SUCCESS) r.counters = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, 4 * sizeof(cl_uint), NULL, &st);
    if (st == CL_SUCCESS) r.out = clCreateBuffer(cl->context, CL_MEM_WRITE_ONLY, out_bytes, NULL, &st);
    if (st != CL_SUCCESS) {
        snprintf(err, errlen, "cannot allocate the path state (%.1f MiB) and sample buffer (%.1f MiB): %s",
                 state_bytes / 1048576.0, out_bytes / 1048576.0, gj_cl_error_name(st));
        rc = GJ_EXIT_DEVICE_MEMORY;
        goto out;
    }
    gj_spectral_sample *host_out = malloc(out_bytes);
    if (!host_out) {
        snprintf(err, errlen, "out of host memory for %.1f MiB of samples", out_bytes / 1048576.0);
        rc = GJ_EXIT_DEVICE_MEMORY;
        goto out;
    }
    cl_uint N = (cl_uint)slots;
    rc = set_args(&r, &g, N, err, errlen);
    if (rc) { free(host_out); goto out; }
    {
        cl_uint zero = 0;
        st = clEnqueueFillBuffer(cl->queue, r.state, &zero, sizeof(zero), 0, state_bytes, 0, NULL, NULL);
        if (st != CL_SUCCESS) { rc = gj_cl_fail(st, "clearing the path state", err, errlen) ? GJ_EXIT_OPENCL : 0; free(host_out); goto out; }
    }

    gj_frame fr;
    memset(&fr, 0, sizeof(fr));
    frame_from_camera(&fr, o->camera, o->width, o->height);
    fr.max_depth = o->max_depth;
    fr.rr_depth = o->rr_depth;
    fr.seed = o->seed;
    fr.num_lights = (int)g.num_lights;
    fr.env_light = g.env_light;
    fr.env_type = g.env_type;
    fr.env_width = g.env_width;
    fr.env_height = g.env_height;
    memcpy(fr.env_coef, g.env_coef, sizeof(fr.env_coef));
    memcpy(fr.scene_center, g.center, sizeof(g.center));
    fr.scene_radius = g.radius;
    float cmax = fmaxf(fabsf(g.center[0]), fmaxf(fabsf(g.center[1]), fabsf(g.center[2])));
    fr.ray_eps = 2e-5f * (g.radius + cmax);
    fr.num_pixels = (cl_uint)num_pixels;
    fr.optics_flags = g.optics_flags;
    /* $GJPT_FIXED_LAMBDA (nm): every path at that wavelength (tests of dispersion;
     * the film still weights by the sampling pdf, so colours are not meaningful). */
    const char *fixed = getenv("GJPT_FIXED_LAMBDA");
    if (fixed && atof(fixed) >= 360.0 && atof(fixed) <= 830.0) fr.fixed_lambda = (float)atof(fixed);
    if (prof) prof->slots = slots;

    stats->setup_seconds = now_s() - t_setup;
    double t0 = now_s(), last_ckpt = t0, last_progress = t0;
    g_progress_lines = o->progress == 2;
    int spp_done = 0;
    int spp_pass = (int)((slots + num_pixels - 1) / num_pixels);
    if (spp_pass > o->spp) spp_pass = o->spp;
    double rate = 0.0;
    while (spp_done < o->spp) {
        if (spp_pass > max_spp_pass) spp_pass = max_spp_pass;
        if (spp_pass > o->spp - spp_done) spp_pass = o->spp - spp_done;
        if (spp_pass < 1) spp_pass = 1;
        size_t pass_samples = num_pixels * (size_t)spp_pass;
        fr.pass_begin = 0;
        fr.pass_end = (cl_uint)pass_samples;
        fr.spp_done = (cl_uint)spp_done;
        cl_uint zeros[4] = { 0, 0, 0, 0 };
        st = clEnqueueWriteBuffer(cl->queue, r.frame, CL_FALSE, 0, sizeof(fr), &fr, 0, NULL, NULL);
        if (st == CL_SUCCESS) st = clEnqueueWriteBuffer(cl->queue, r.counters, CL_TRUE, 0, sizeof(zeros), zeros, 0, NULL, NULL);
        if (st != CL_SUCCESS) { rc = GJ_EXIT_OPENCL; gj_cl_fail(st, "writing the frame constants", err, errlen); break; }
        double tp = now_s();
        const int iters_per_sync = prof ? 1 : GJ_ITERS_PER_SYNC;
        size_t cont = 0, next = 0;
        int abort_pass = 0;
        for (int iter = 0;; iter++) {
            size_t remaining = next < pass_samples ? pass_samples - next : 0;
            size_t gen = slots - cont < remaining ? slots - cont : remaining;
            size_t active = cont + gen;
            if (prof) {
                gj_profile_live(prof, iter, (double)active / (double)slots);
                prof->extension_rays += active;
            }
            /* Several wavefront iterations per host sync (an iteration on a
             * drained wavefront costs only the launches); one with a profile,
             * which counts the live slots of every iteration. */
            for (int rep = 0; rep < iters_per_sync && !rc; rep++) {
                /* counters[1] (paths continuing) is read only after the last
                 * iteration of the batch: reset it only before that one. */
                static const cl_uint zero1 = 0;
                if (rep == iters_per_sync - 1)
                    st = clEnqueueWriteBuffer(cl->queue, r.counters, CL_FALSE, sizeof(cl_uint), sizeof(cl_uint), &zero1,
                                              0, NULL, NULL);
                if (st != CL_SUCCESS) { rc = GJ_EXIT_OPENCL; gj_cl_fail(st, "resetting counters", err, errlen); break; }
                for (int k = 0; k < K_COUNT && !rc; k++) rc = enqueue(&r, k, slots, prof, err, errlen);
            }
            if (rc) break;
            cl_uint c[4];
            st = clEnqueueReadBuffer(cl->queue, r.counters, CL_TRUE, 0, sizeof(c), c, 0, NULL, NULL);
            if (st != CL_SUCCESS) { rc = GJ_EXIT_OPENCL; gj_cl_fail(st, "reading the counters (a kernel failed?)", err, errlen); break; }
            cont = c[1];
            next = c[0];
            if (next >= pass_samples && cont == 0) {
                stats->nonfinite += c[2];
                if (prof) prof->shadow_rays += c[3];
                break;
            }
            if (o->interrupt && *o->interrupt) { abort_pass = 1; stats->interrupted = 1; break; }
            double tn = now_s();
            if (o->time_limit_s > 0 && tn - t0 > o->time_limit_s && spp_done > 0) {
                abort_pass = 1;
                stats->time_limited = 1;
                break;
            }
            if (o->progress && tn - last_progress > (g_progress_lines ? 10.0 : 0.25)) {
                double in_pass = (double)(next < pass_samples ? next : pass_samples) - (double)cont;
                double done = (double)spp_done * num_pixels + (in_pass > 0 ? in_pass : 0);
                double rt = rate > 0 ? rate : done / (tn - t0 + 1e-9);
                progress_print(done, (double)total_samples, (double)num_pixels, rt, tn - t0, 0);
                last_progress = tn;
            }
        }
        if (rc || abort_pass) break;
        st = clEnqueueReadBuffer(cl->queue, r.out, CL_TRUE, 0, pass_samples * sizeof(gj_spectral_sample), host_out, 0,
                                 NULL, NULL);
        if (st != CL_SUCCESS) { rc = GJ_EXIT_OPENCL; gj_cl_fail(st, "reading the samples", err, errlen); break; }
        if (o->on_samples) o->on_samples(host_out, pass_samples, o->user);
        gj_film_add_samples(film, host_out, pass_samples);
        spp_done += spp_pass;
        stats->passes++;
        double tn = now_s();
        double pass_rate = pass_samples / fmax(tn - tp, 1e-9);
        rate = pass_rate;
        if (o->progress && (!g_progress_lines || tn - last_progress > 10.0)) {
            progress_print((double)spp_done * num_pixels, (double)total_samples, (double)num_pixels, rate, tn - t0, 0);
            last_progress = tn;
        }
        /* Next pass: about one second of work (or until the time limit). */
        double target = 1.0;
        if (o->time_limit_s > 0) {
            double left = o->time_limit_s - (tn - t0);
            if (left <= 0) { if (spp_done < o->spp) stats->time_limited = 1; break; }
            if (left < target) target = left;
        }
        int want = (int)(pass_rate * target / num_pixels);
        spp_pass = want < 1 ? 1 : want;
        if (o->checkpoint && o->checkpoint_s > 0 && tn - last_ckpt >= o->checkpoint_s && spp_done < o->spp) {
            o->checkpoint(film, o->user);
            last_ckpt = now_s();
        }
        if (o->interrupt && *o->interrupt) { stats->interrupted = 1; break; }
    }
    free(host_out);
    stats->seconds = now_s() - t0;
    stats->spp_done = spp_done;
    stats->samples = (uint64_t)spp_done * num_pixels;
    if (o->progress && !rc) progress_print((double)stats->samples, (double)total_samples, (double)num_pixels,
                                           stats->samples / fmax(stats->seconds, 1e-9), stats->seconds, 1);
    if (prof) {
        prof->frame_seconds = stats->seconds;
        prof->camera_rays = stats->samples;
    }
    if (!rc && stats->interrupted) rc = GJ_EXIT_INTERRUPTED;
out:
    stats->gpu = g;
    release_ctx(&r);
    gj_scene_gpu_release(&g);
    return rc;
}
