/* The polarization ray trace on the host (`render trace`, docs/trace.md): the scene uploaded as
 * for a render (host/device/), the trace kernel (kernels/stages/trace.cl, a program of its own)
 * bound to the stages' arguments plus its input and output (kernels/trace/trace_layout.h), one
 * work-item launched, and its vertices read back; the cumulative polarization ray-tracing
 * matrix (Yun, Crabtree & Chipman, Appl. Opt. 50(18) 2011) multiplied here in double from the
 * kernel's per-vertex Jones matrices. */
#ifndef GJ_RENDER_TRACE_STAGE_H
#define GJ_RENDER_TRACE_STAGE_H

#include <stddef.h>

#include "cl/runtime.h"
#include "kernels/trace/trace_layout.h"
#include "scene/scene.h"

typedef struct gj_trace_request {
    double origin[3];
    double dir[3];          /* non-zero; normalised by gj_trace_run */
    double lambda;          /* nm, in [GJ_TRACE_LAMBDA_MIN, GJ_TRACE_LAMBDA_MAX] */
    int max_vertices;       /* 1 .. GJ_TRACE_MAX_VERTICES */
    int num_branches;       /* letters of --branch */
    const int *branches;    /* GJ_TRACE_BRANCH_R / _T / _O / _E, one per smooth-dielectric vertex in order */
} gj_trace_request;

#define GJ_TRACE_LAMBDA_MIN 360.0
#define GJ_TRACE_LAMBDA_MAX 830.0

/* A 3x3 complex matrix, row-major, [k][0] real and [k][1] imaginary part of entry k. */
typedef double gj_trace_cmat[9][2];

typedef struct gj_trace_vertex {
    double pos[3], in[3], out[3], normal[3];
    int kind;               /* GJ_TRACE_REFLECTION, _REFRACTION, _CONDUCTOR, _SHEET, _SEGMENT */
    int material;
    int flags;              /* GJ_TRACE_F_* */
    double n_in, n_out, cos_in, cos_out;
    double metal_n, metal_k;        /* GJ_TRACE_CONDUCTOR */
    double film_ior, film_d;        /* GJ_TRACE_F_FILM */
    double length;                  /* GJ_TRACE_SEGMENT: the segment's length (m); pos is its end */
    int mode;                       /* GJ_TRACE_F_CRYSTAL: the mode the ray leaves in (travels in), 0 none, 1 o, 2 e */
    double wave[3];                 /* GJ_TRACE_F_CRYSTAL, mode > 0: its wave normal (`out` is the ray direction) */
    double walk_off_deg;            /* GJ_TRACE_F_CRYSTAL, mode > 0: the angle between the ray and the wave normal */
    gj_trace_cmat J;        /* the kernel's forward Jones matrix (flux-normalised amplitudes) */
    gj_trace_cmat P_q;      /* this vertex's PRT matrix J + k_out k_in^T */
    gj_trace_cmat P;        /* the cumulative PRT matrix after this vertex */
    double fresnel_factor;  /* field/flux amplitude ratio sqrt(n_in cos_in / (n_out cos_out)) (1 but on refraction) */
} gj_trace_vertex;

typedef struct gj_trace_result {
    int stop;               /* GJ_TRACE_ESCAPED ... */
    int num_vertices;
    int stop_material;      /* -1: none */
    double stop_pos[3], stop_dir[3], stop_alpha;
    double k_in[3], k_out[3];
    gj_trace_vertex *v;     /* num_vertices */
    gj_trace_cmat P;        /* the cumulative PRT matrix, flux-normalised (the renderer's amplitudes) */
    gj_trace_cmat P_fresnel;/* the same with Fresnel field-amplitude transmission coefficients (Yun et al.) */
    double radiance_gain;   /* product of (n_out / n_in)^2 over the refractions */
} gj_trace_result;

/* Checks the request (a message naming the problem, GJ_EXIT_USAGE), uploads the scene, builds
 * and runs the trace. Returns 0 or a GJ_EXIT_* code with a message in err. */
int gj_trace_run(gj_cl *cl, const gj_scene *scene, const gj_trace_request *rq, gj_trace_result *res, char *err,
                 size_t errlen);
void gj_trace_result_free(gj_trace_result *res);

/* r = a b. */
void gj_trace_cmat_mul(const gj_trace_cmat a, const gj_trace_cmat b, gj_trace_cmat r);

/* The name of a stop reason ("escaped", "max-vertices", "rough", "diffuse", "back-face", "absorbed")
 * and of a vertex kind ("reflection", "refraction", "conductor", "sheet", "medium"). */
const char *gj_trace_stop_name(int stop);
const char *gj_trace_kind_name(int kind);

#endif
