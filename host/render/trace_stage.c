/* The polarization ray trace on the host (see trace_stage.h). */
#include "render/trace_stage.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/exit_codes.h"
#include "device/scene_device.h"
#include "kernels/render/optics_gpu.h"
#include "kernels/render/path_state.h"
#include "render/frame_constants.h"
#include "render/render.h"
#include "render/stages.h"

static const char *const kernel_name = "gj_trace";

const char *gj_trace_stop_name(int stop)
{
    switch (stop) {
    case GJ_TRACE_ESCAPED: return "escaped";
    case GJ_TRACE_MAX_REACHED: return "max-vertices";
    case GJ_TRACE_ROUGH: return "rough";
    case GJ_TRACE_DIFFUSE: return "diffuse";
    case GJ_TRACE_BACK_FACE: return "back-face";
    case GJ_TRACE_ABSORBED: return "absorbed";
    default: return "unknown";
    }
}

const char *gj_trace_kind_name(int kind)
{
    switch (kind) {
    case GJ_TRACE_REFLECTION: return "reflection";
    case GJ_TRACE_REFRACTION: return "refraction";
    case GJ_TRACE_CONDUCTOR: return "conductor";
    case GJ_TRACE_SHEET: return "sheet";
    case GJ_TRACE_SEGMENT: return "medium";
    default: return "unknown";
    }
}

void gj_trace_cmat_mul(const gj_trace_cmat a, const gj_trace_cmat b, gj_trace_cmat r)
{
    gj_trace_cmat t;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double re = 0.0, im = 0.0;
            for (int k = 0; k < 3; k++) {
                const double *x = a[3 * i + k], *y = b[3 * k + j];
                re += x[0] * y[0] - x[1] * y[1];
                im += x[0] * y[1] + x[1] * y[0];
            }
            t[3 * i + j][0] = re;
            t[3 * i + j][1] = im;
        }
    memcpy(r, t, sizeof t);
}

static void cmat_identity(gj_trace_cmat m)
{
    memset(m, 0, sizeof(gj_trace_cmat));
    m[0][0] = m[4][0] = m[8][0] = 1.0;
}

/* P_q = c J + k_out k_in^T (Yun et al. 2011, eq. 9: the k row makes P_q invertible). */
static void prt_vertex(const gj_trace_cmat J, double c, const double k_in[3], const double k_out[3],
                       gj_trace_cmat P)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            P[3 * i + j][0] = c * J[3 * i + j][0] + k_out[i] * k_in[j];
            P[3 * i + j][1] = c * J[3 * i + j][1];
        }
}

static int check_request(const gj_trace_request *rq, double dir[3], char *err, size_t errlen)
{
    for (int k = 0; k < 3; k++)
        if (!isfinite(rq->origin[k]) || !isfinite(rq->dir[k])) {
            snprintf(err, errlen, "--ray: the origin and the direction must be finite numbers");
            return GJ_EXIT_USAGE;
        }
    double len = sqrt(rq->dir[0] * rq->dir[0] + rq->dir[1] * rq->dir[1] + rq->dir[2] * rq->dir[2]);
    if (!(len > 1e-30)) {
        snprintf(err, errlen, "--ray: the direction (%g, %g, %g) is zero", rq->dir[0], rq->dir[1], rq->dir[2]);
        return GJ_EXIT_USAGE;
    }
    for (int k = 0; k < 3; k++) dir[k] = rq->dir[k] / len;
    if (!(rq->lambda >= GJ_TRACE_LAMBDA_MIN && rq->lambda <= GJ_TRACE_LAMBDA_MAX)) {
        snprintf(err, errlen, "--lambda %g: the wavelength must be in [%g, %g] nm (the renderer's range)", rq->lambda,
                 GJ_TRACE_LAMBDA_MIN, GJ_TRACE_LAMBDA_MAX);
        return GJ_EXIT_USAGE;
    }
    if (rq->max_vertices < 1 || rq->max_vertices > GJ_TRACE_MAX_VERTICES) {
        snprintf(err, errlen, "--max-vertices %d: give 1 to %d", rq->max_vertices, GJ_TRACE_MAX_VERTICES);
        return GJ_EXIT_USAGE;
    }
    if (rq->num_branches < 0 || rq->num_branches > GJ_TRACE_MAX_VERTICES) {
        snprintf(err, errlen, "--branch: at most %d letters", GJ_TRACE_MAX_VERTICES);
        return GJ_EXIT_USAGE;
    }
    return 0;
}

/* Reads the kernel's output into res, the PRT matrices multiplied in double. */
static void read_result(const float *o, const double dir0[3], gj_trace_result *res)
{
    res->stop = (int)o[GJ_TRACE_H_STOP];
    res->num_vertices = (int)o[GJ_TRACE_H_VERTICES];
    res->stop_material = (int)o[GJ_TRACE_H_MATERIAL];
    res->stop_alpha = o[GJ_TRACE_H_ALPHA];
    for (int k = 0; k < 3; k++) {
        res->stop_pos[k] = o[GJ_TRACE_H_POS + k];
        res->stop_dir[k] = o[GJ_TRACE_H_DIR + k];
        res->k_in[k] = dir0[k];
        res->k_out[k] = dir0[k];
    }
    cmat_identity(res->P);
    cmat_identity(res->P_fresnel);
    res->radiance_gain = 1.0;
    for (int i = 0; i < res->num_vertices; i++) {
        const float *f = o + GJ_TRACE_HEAD_FLOATS + (size_t)i * GJ_TRACE_VERTEX_FLOATS;
        gj_trace_vertex *v = &res->v[i];
        for (int k = 0; k < 3; k++) {
            v->pos[k] = f[GJ_TRACE_V_POS + k];
            v->in[k] = f[GJ_TRACE_V_IN + k];
            v->out[k] = f[GJ_TRACE_V_OUT + k];
            v->normal[k] = f[GJ_TRACE_V_NORMAL + k];
        }
        v->kind = (int)f[GJ_TRACE_V_KIND];
        v->material = (int)f[GJ_TRACE_V_MATERIAL];
        v->flags = (int)f[GJ_TRACE_V_FLAGS];
        v->n_in = f[GJ_TRACE_V_N_IN];
        v->n_out = f[GJ_TRACE_V_N_OUT];
        v->cos_in = f[GJ_TRACE_V_COS_IN];
        v->cos_out = f[GJ_TRACE_V_COS_OUT];
        v->metal_n = f[GJ_TRACE_V_METAL];
        v->metal_k = f[GJ_TRACE_V_METAL + 1];
        v->film_ior = f[GJ_TRACE_V_FILM];
        v->film_d = f[GJ_TRACE_V_FILM + 1];
        v->length = f[GJ_TRACE_V_LENGTH];
        v->mode = (int)f[GJ_TRACE_V_MODE];
        double wl = 0.0, wd = 0.0;
        for (int k = 0; k < 3; k++) {
            v->wave[k] = f[GJ_TRACE_V_WAVE + k];
            wl += v->wave[k] * v->wave[k];
        }
        if (v->mode > 0 && wl > 0.0) {
            double ol = 0.0;
            for (int k = 0; k < 3; k++) {
                double o = v->kind == GJ_TRACE_SEGMENT ? v->in[k] : v->out[k];
                wd += v->wave[k] * o;
                ol += o * o;
            }
            double c = wd / sqrt(wl * ol);
            v->walk_off_deg = acos(c > 1.0 ? 1.0 : c) * 180.0 / M_PI;
        }
        for (int k = 0; k < 9; k++) {
            v->J[k][0] = f[GJ_TRACE_V_J + 2 * k];
            v->J[k][1] = f[GJ_TRACE_V_J + 2 * k + 1];
        }
        /* k vectors in double: the kernel's unit directions renormalised */
        double ki[3], ko[3], li = 0.0, lo = 0.0;
        for (int k = 0; k < 3; k++) {
            li += v->in[k] * v->in[k];
            lo += v->out[k] * v->out[k];
        }
        for (int k = 0; k < 3; k++) {
            ki[k] = v->in[k] / sqrt(li);
            ko[k] = v->out[k] / sqrt(lo);
        }
        v->fresnel_factor = 1.0;
        if (v->kind != GJ_TRACE_SEGMENT && (v->flags & GJ_TRACE_F_CRYSTAL)) {
            /* the kernel's field / flux ratio and radiance invariants (render/birefringent_boundary.h) */
            v->fresnel_factor = f[GJ_TRACE_V_FIELD];
            res->radiance_gain *= f[GJ_TRACE_V_RADIANCE];
        } else if (v->kind == GJ_TRACE_REFRACTION) {
            double den = v->n_out * v->cos_out;   /* 0 only at grazing refraction, where t' = 0 */
            v->fresnel_factor = den > 0.0 ? sqrt(v->n_in * v->cos_in / den) : 0.0;
            res->radiance_gain *= (v->n_out / v->n_in) * (v->n_out / v->n_in);
        }
        prt_vertex(v->J, 1.0, ki, ko, v->P_q);
        gj_trace_cmat_mul(v->P_q, res->P, res->P);
        memcpy(v->P, res->P, sizeof(gj_trace_cmat));
        gj_trace_cmat Pf;
        prt_vertex(v->J, v->fresnel_factor, ki, ko, Pf);
        gj_trace_cmat_mul(Pf, res->P_fresnel, res->P_fresnel);
        memcpy(res->k_out, ko, sizeof ko);
    }
}

int gj_trace_run(gj_cl *cl, const gj_scene *scene, const gj_trace_request *rq, gj_trace_result *res, char *err,
                 size_t errlen)
{
    memset(res, 0, sizeof *res);
    double dir[3];
    int rc = check_request(rq, dir, err, errlen);
    if (rc) return rc;
    gj_env_options env = {.type = GJ_ENV_NONE, .color = {0.0f, 0.0f, 0.0f}, .path = NULL};
    gj_scene_gpu g;
    rc = gj_scene_gpu_upload(cl, scene, &env, &g, err, errlen);
    if (rc) return rc;

    /* The frame constants of a render (ray_eps, optics flags): the default options and camera. */
    gj_render_options o;
    gj_render_options_default(&o);
    gj_camera cam = gj_scene_default_camera(scene, 1.0f);
    o.camera = &cam;
    o.width = o.height = 1;
    gj_frame fr;
    gj_frame_setup(&fr, &o, &g, 1);

    size_t n_in = GJ_TRACE_IN_FLOATS + (size_t)rq->num_branches;
    size_t n_out = GJ_TRACE_HEAD_FLOATS + (size_t)rq->max_vertices * GJ_TRACE_VERTEX_FLOATS;
    float *in = calloc(n_in, sizeof *in);
    float *out = calloc(n_out, sizeof *out);
    res->v = calloc((size_t)rq->max_vertices, sizeof *res->v);
    cl_program prog = NULL;
    cl_kernel k = NULL;
    cl_mem frame = NULL, dummy = NULL, state = NULL, tin = NULL, tout = NULL;
    if (!in || !out || !res->v) {
        snprintf(err, errlen, "out of host memory for the trace");
        rc = GJ_EXIT_DEVICE_MEMORY;
        goto done;
    }
    for (int i = 0; i < 3; i++) {
        in[i] = (float)rq->origin[i];
        in[3 + i] = (float)dir[i];
    }
    in[6] = (float)rq->lambda;
    in[7] = (float)rq->max_vertices;
    in[8] = (float)rq->num_branches;
    for (int i = 0; i < rq->num_branches; i++) in[GJ_TRACE_IN_FLOATS + i] = (float)rq->branches[i];

    char opts[1100];
    /* double refraction as render.c's program options build it (a scene with such a crystal) */
    snprintf(opts, sizeof opts, "%s %s %s %s", (cl->type & CL_DEVICE_TYPE_GPU) ? "-DGJ_TARGET_GPU" : "",
             (g.optics_flags & GJ_SCENE_HAS_DOUBLE_REFRACTION) ? "-DGJ_DOUBLE_REFRACTION" : "",
             (g.optics_flags & GJ_SCENE_HAS_BIAXIAL_REFRACTION) ? "-DGJ_BIAXIAL_REFRACTION" : "", cl->settings.cl_options);
    if (gj_cl_build_program(cl, "stages/trace.cl", opts, &prog, err, errlen)) {
        rc = GJ_EXIT_OPENCL;
        goto done;
    }
    cl_int s;
    k = clCreateKernel(prog, kernel_name, &s);
    if (s == CL_SUCCESS)
        frame = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof fr, &fr, &s);
    /* The stages' counters and samples are not used (one small buffer for both); the path state
     * is one block, whose slot 0 holds the trace's medium stack (render/medium_stack.h). */
    if (s == CL_SUCCESS) dummy = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, 64, NULL, &s);
    if (s == CL_SUCCESS)
        state = clCreateBuffer(cl->context, CL_MEM_READ_WRITE, (size_t)GJ_STATE_BLOCK * GJ_STATE_FIELDS * sizeof(float),
                               NULL, &s);
    if (s == CL_SUCCESS)
        tin = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, n_in * sizeof *in, in, &s);
    if (s == CL_SUCCESS) tout = clCreateBuffer(cl->context, CL_MEM_WRITE_ONLY, n_out * sizeof *out, NULL, &s);
    if (s != CL_SUCCESS) {
        snprintf(err, errlen, "stages/trace.cl: cannot create the trace's kernel or buffers: %s", gj_cl_error_name(s));
        rc = GJ_EXIT_OPENCL;
        goto done;
    }
    cl_uint next = 0;
    rc = gj_stages_bind_kernel(k, kernel_name, state, 1, frame, dummy, dummy, &g.buf, &next, err, errlen);
    if (rc) goto done;
    s = clSetKernelArg(k, next, sizeof tin, &tin);
    if (s == CL_SUCCESS) s = clSetKernelArg(k, next + 1, sizeof tout, &tout);
    size_t global = 1;
    if (s == CL_SUCCESS) s = clEnqueueNDRangeKernel(cl->queue, k, 1, NULL, &global, NULL, 0, NULL, NULL);
    if (s == CL_SUCCESS)
        s = clEnqueueReadBuffer(cl->queue, tout, CL_TRUE, 0, n_out * sizeof *out, out, 0, NULL, NULL);
    if (s != CL_SUCCESS) {
        snprintf(err, errlen, "running %s: %s", kernel_name, gj_cl_error_name(s));
        rc = GJ_EXIT_OPENCL;
        goto done;
    }
    read_result(out, dir, res);
done:
    if (tout) clReleaseMemObject(tout);
    if (tin) clReleaseMemObject(tin);
    if (state) clReleaseMemObject(state);
    if (dummy) clReleaseMemObject(dummy);
    if (frame) clReleaseMemObject(frame);
    if (k) clReleaseKernel(k);
    if (prog) clReleaseProgram(prog);
    gj_scene_gpu_release(&g);
    free(in);
    free(out);
    if (rc) gj_trace_result_free(res);
    return rc;
}

void gj_trace_result_free(gj_trace_result *res)
{
    free(res->v);
    res->v = NULL;
    res->num_vertices = 0;
}
