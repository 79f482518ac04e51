/* `render trace` (see trace.h, docs/trace.md). */
#include "cli/trace.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cl/runtime.h"
#include "core/exit_codes.h"
#include "core/settings.h"
#include "render/trace_stage.h"
#include "scene/scene.h"

#define TRACE_DEFAULT_MAX_VERTICES 64
#define TRACE_DEFAULT_LAMBDA 550.0

static void trace_usage(FILE *f)
{
    fprintf(f,
            "usage: render trace SCENE --ray OX,OY,OZ,DX,DY,DZ [--lambda NM] [--branch r|t|o|e,...]\n"
            "                    [--max-vertices N] [--json] [--device N|NAME] [--variant NAME]\n"
            "                    [--allow-outside-paths]\n"
            "\n"
            "Follows one ray (origin O, direction D, the light's direction of travel) through the scene's\n"
            "specular interfaces (smooth dielectrics, smooth conductors, thin films, optical-element sheets)\n"
            "with the renderer's physics, and prints every vertex and the cumulative 3x3 complex polarization\n"
            "ray-tracing matrix P in world coordinates (Yun, Crabtree & Chipman 2011: P k_in = k_out).\n"
            "  --lambda NM        wavelength in nm, %g..%g (default %g)\n"
            "  --branch r,t,...   the branch at each smooth-dielectric vertex in order (r reflect, t refract;\n"
            "                     o, e: a crystal's mode; commas optional); beyond the list: the more\n"
            "                     energetic branch\n"
            "  --max-vertices N   stop after N vertices (default %d, at most %d)\n"
            "  --json             the trace as JSON (docs/trace.md) instead of text\n"
            "Stops at a rough or diffuse surface, when the ray escapes or after N vertices.\n"
            "Exit codes: %d ok, %d usage (malformed --ray, zero direction, bad --lambda/--branch/--max-vertices),\n"
            "%d missing or malformed scene, %d OpenCL/device problem, %d out of memory.\n",
            GJ_TRACE_LAMBDA_MIN, GJ_TRACE_LAMBDA_MAX, TRACE_DEFAULT_LAMBDA, TRACE_DEFAULT_MAX_VERTICES,
            GJ_TRACE_MAX_VERTICES, GJ_EXIT_OK, GJ_EXIT_USAGE, GJ_EXIT_INPUT, GJ_EXIT_OPENCL, GJ_EXIT_DEVICE_MEMORY);
}

/* "OX,OY,OZ,DX,DY,DZ": six finite numbers. */
static int parse_ray(const char *v, double o[3], double d[3])
{
    double x[6];
    const char *p = v;
    for (int i = 0; i < 6; i++) {
        char *end;
        errno = 0;
        x[i] = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(x[i])) {
            fprintf(stderr, "render trace: --ray '%s': number %d is missing or not a finite number (give "
                    "OX,OY,OZ,DX,DY,DZ)\n", v, i + 1);
            return 1;
        }
        p = end;
        if (i < 5) {
            if (*p != ',') {
                fprintf(stderr, "render trace: --ray '%s': expected 6 comma-separated numbers OX,OY,OZ,DX,DY,DZ\n", v);
                return 1;
            }
            p++;
        }
    }
    if (*p) {
        fprintf(stderr, "render trace: --ray '%s': unexpected '%s' after the 6th number\n", v, p);
        return 1;
    }
    for (int i = 0; i < 3; i++) {
        o[i] = x[i];
        d[i] = x[3 + i];
    }
    if (!(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 0.0)) {
        fprintf(stderr, "render trace: --ray '%s': the direction (%g, %g, %g) is zero\n", v, d[0], d[1], d[2]);
        return 1;
    }
    return 0;
}

/* "r,t,t" or "rtt" into codes; returns the count or -1. */
static int parse_branches(const char *v, int *codes, int cap)
{
    int n = 0;
    for (const char *p = v; *p; p++) {
        if (*p == ',' || *p == ' ') continue;
        const char *letters = "rtoeRTOE", *at = strchr(letters, *p);
        if (!at) {
            fprintf(stderr,
                    "render trace: --branch '%s': '%c' is not a branch (r reflects, t refracts; o, e: a crystal's "
                    "mode)\n",
                    v, *p);
            return -1;
        }
        if (n == cap) {
            fprintf(stderr, "render trace: --branch: more than %d letters\n", cap);
            return -1;
        }
        static const int code[4] = {GJ_TRACE_BRANCH_R, GJ_TRACE_BRANCH_T, GJ_TRACE_BRANCH_O, GJ_TRACE_BRANCH_E};
        codes[n++] = code[(at - letters) % 4];
    }
    return n;
}

static void print_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\') fprintf(f, "\\%c", *p);
        else if (*p < 0x20) fprintf(f, "\\u%04x", *p);
        else fputc(*p, f);
    }
    fputc('"', f);
}

static void print_vec_json(FILE *f, const double v[3])
{
    fprintf(f, "[%.9g, %.9g, %.9g]", v[0], v[1], v[2]);
}

static void print_cmat_json(FILE *f, const gj_trace_cmat m)
{
    fputc('[', f);
    for (int i = 0; i < 3; i++) {
        fprintf(f, "%s[", i ? ", " : "");
        for (int j = 0; j < 3; j++)
            fprintf(f, "%s[%.9g, %.9g]", j ? ", " : "", m[3 * i + j][0], m[3 * i + j][1]);
        fputc(']', f);
    }
    fputc(']', f);
}

static const char *material_name(const gj_scene *s, int m)
{
    return m >= 0 && (size_t)m < s->num_materials ? s->materials[m].name : "";
}

static const char *branch_letter(const gj_trace_vertex *v)
{
    if ((v->flags & GJ_TRACE_F_CRYSTAL) && v->mode > 0 && v->kind != GJ_TRACE_SEGMENT) return v->mode == 2 ? "e" : "o";
    return v->kind == GJ_TRACE_REFLECTION ? "r" : v->kind == GJ_TRACE_REFRACTION ? "t" : NULL;
}

static void print_json(FILE *f, const char *path, const gj_scene *s, const gj_trace_request *rq,
                       const gj_trace_result *r)
{
    fprintf(f, "{\n  \"format\": \"gjpt-trace-1\",\n  \"scene\": ");
    print_json_string(f, path);
    fprintf(f, ",\n  \"lambda_nm\": %.9g,\n  \"ray\": {\"origin\": ", rq->lambda);
    print_vec_json(f, rq->origin);
    fprintf(f, ", \"direction\": ");
    print_vec_json(f, r->k_in);
    fprintf(f, "},\n  \"vertices\": [");
    for (int i = 0; i < r->num_vertices; i++) {
        const gj_trace_vertex *v = &r->v[i];
        const char *b = branch_letter(v);
        fprintf(f, "%s\n    {\"index\": %d, \"event\": \"%s\", \"material\": ", i ? "," : "", i + 1,
                gj_trace_kind_name(v->kind));
        print_json_string(f, material_name(s, v->material));
        fprintf(f, ", \"material_index\": %d, \"branch\": ", v->material);
        if (b) fprintf(f, "\"%s\"", b);
        else fprintf(f, "null");
        fprintf(f, ", \"branch_asked\": %s, \"total_internal_reflection\": %s,\n     \"position\": ",
                (v->flags & GJ_TRACE_F_ASKED) ? "true" : "false", (v->flags & GJ_TRACE_F_TIR) ? "true" : "false");
        print_vec_json(f, v->pos);
        fprintf(f, ", \"normal\": ");
        print_vec_json(f, v->normal);
        fprintf(f, ",\n     \"incident\": ");
        print_vec_json(f, v->in);
        fprintf(f, ", \"exit\": ");
        print_vec_json(f, v->out);
        fprintf(f, ",\n     \"n_in\": %.9g, \"n_out\": %.9g, \"cos_in\": %.9g, \"cos_out\": %.9g", v->n_in, v->n_out,
                v->cos_in, v->cos_out);
        if (v->kind == GJ_TRACE_CONDUCTOR)
            fprintf(f, ", \"conductor\": {\"n\": %.9g, \"k\": %.9g}", v->metal_n, v->metal_k);
        if (v->flags & GJ_TRACE_F_FILM)
            fprintf(f, ", \"thin_film\": {\"ior\": %.9g, \"thickness_nm\": %.9g}", v->film_ior, v->film_d);
        if (v->kind == GJ_TRACE_SEGMENT) fprintf(f, ", \"length\": %.9g", v->length);
        if ((v->flags & GJ_TRACE_F_CRYSTAL) && v->mode > 0) {
            fprintf(f, ", \"mode\": \"%s\", \"wave_normal\": ", v->mode == 2 ? "e" : "o");
            print_vec_json(f, v->wave);
            fprintf(f, ", \"walk_off_deg\": %.9g", v->walk_off_deg);
        }
        fprintf(f, ", \"medium_boundary\": %s", (v->flags & GJ_TRACE_F_BOUNDARY) ? "true" : "false");
        fprintf(f, ", \"fresnel_factor\": %.9g,\n     \"jones\": ", v->fresnel_factor);
        print_cmat_json(f, v->J);
        fprintf(f, ",\n     \"prt_vertex\": ");
        print_cmat_json(f, v->P_q);
        fprintf(f, ",\n     \"prt\": ");
        print_cmat_json(f, v->P);
        fprintf(f, "}");
    }
    fprintf(f, "%s],\n  \"stop\": {\"reason\": \"%s\", \"material\": ", r->num_vertices ? "\n  " : "",
            gj_trace_stop_name(r->stop));
    if (r->stop_material >= 0) print_json_string(f, material_name(s, r->stop_material));
    else fprintf(f, "null");
    fprintf(f, ", \"material_index\": %d, \"position\": ", r->stop_material);
    print_vec_json(f, r->stop_pos);
    fprintf(f, ", \"direction\": ");
    print_vec_json(f, r->stop_dir);
    if (r->stop == GJ_TRACE_ROUGH) fprintf(f, ", \"alpha\": %.9g", r->stop_alpha);
    fprintf(f, "},\n  \"k_in\": ");
    print_vec_json(f, r->k_in);
    fprintf(f, ",\n  \"k_out\": ");
    print_vec_json(f, r->k_out);
    fprintf(f, ",\n  \"radiance_gain\": %.9g,\n  \"prt\": ", r->radiance_gain);
    print_cmat_json(f, r->P);
    fprintf(f, ",\n  \"prt_fresnel\": ");
    print_cmat_json(f, r->P_fresnel);
    fprintf(f, "\n}\n");
}

static void print_vec(FILE *f, const double v[3])
{
    fprintf(f, "(%.6f, %.6f, %.6f)", v[0], v[1], v[2]);
}

static void print_cmat(FILE *f, const gj_trace_cmat m)
{
    for (int i = 0; i < 3; i++) {
        fprintf(f, "  [");
        for (int j = 0; j < 3; j++) {
            double re = m[3 * i + j][0], im = m[3 * i + j][1];
            /* no "-0.000000" */
            if (fabs(re) < 5e-7) re = 0.0;
            if (fabs(im) < 5e-7) im = 0.0;
            fprintf(f, " %+.6f%+.6fi", re, im);
        }
        fprintf(f, " ]\n");
    }
}

static void print_text(FILE *f, const char *path, const gj_scene *s, const gj_trace_request *rq,
                       const gj_trace_result *r)
{
    fprintf(f, "trace of %s at %g nm\nray: origin ", path, rq->lambda);
    print_vec(f, rq->origin);
    fprintf(f, ", direction ");
    print_vec(f, r->k_in);
    fprintf(f, "\n");
    for (int i = 0; i < r->num_vertices; i++) {
        const gj_trace_vertex *v = &r->v[i];
        const char *b = branch_letter(v);
        fprintf(f, "vertex %d: %s at \"%s\"", i + 1, gj_trace_kind_name(v->kind), material_name(s, v->material));
        if (b)
            fprintf(f, ", branch %s (%s), n %.6g -> %.6g", b,
                    (v->flags & GJ_TRACE_F_ASKED) ? "asked" : "more energetic", v->n_in, v->n_out);
        if (v->flags & GJ_TRACE_F_TIR) fprintf(f, ", total internal reflection");
        if (v->kind == GJ_TRACE_CONDUCTOR) fprintf(f, ", n + ik = %.6g + %.6gi", v->metal_n, v->metal_k);
        if (v->flags & GJ_TRACE_F_FILM) fprintf(f, ", thin film n %.6g, %.6g nm", v->film_ior, v->film_d);
        if (v->flags & GJ_TRACE_F_BOUNDARY) fprintf(f, ", medium boundary");
        if ((v->flags & GJ_TRACE_F_CRYSTAL) && v->mode > 0)
            fprintf(f, ", %s-mode, walk-off %.6f deg (ray vs wave normal (%.6f, %.6f, %.6f))", v->mode == 2 ? "e" : "o",
                    v->walk_off_deg, v->wave[0], v->wave[1], v->wave[2]);
        if (v->kind == GJ_TRACE_SEGMENT) {
            fprintf(f, ", %.6g m at mean index %.6g\n  to       ", v->length, v->n_in);
            print_vec(f, v->pos);
            fprintf(f, "  along ");
            print_vec(f, v->in);
            fprintf(f, "\n");
            continue;
        }
        fprintf(f, "\n  position ");
        print_vec(f, v->pos);
        fprintf(f, "  normal ");
        print_vec(f, v->normal);
        fprintf(f, "\n  incident ");
        print_vec(f, v->in);
        fprintf(f, "  cos %.6f\n  exit     ", v->cos_in);
        print_vec(f, v->out);
        fprintf(f, "  cos %.6f\n", v->cos_out);
    }
    fprintf(f, "stop: %s", gj_trace_stop_name(r->stop));
    switch (r->stop) {
    case GJ_TRACE_ESCAPED: fprintf(f, " (the ray leaves the scene)"); break;
    case GJ_TRACE_MAX_REACHED: fprintf(f, " (--max-vertices %d reached; next hit", rq->max_vertices); break;
    case GJ_TRACE_ROUGH: fprintf(f, " surface (GGX alpha %.4g)", r->stop_alpha); break;
    case GJ_TRACE_DIFFUSE: fprintf(f, " surface"); break;
    case GJ_TRACE_BACK_FACE: fprintf(f, " (of a one-sided material: black in renders)"); break;
    case GJ_TRACE_ABSORBED: fprintf(f, " (the interface gives no direction on its side)"); break;
    default: break;
    }
    if (r->stop_material >= 0) {
        fprintf(f, "%s \"%s\" at ", r->stop == GJ_TRACE_MAX_REACHED ? "" : " at", material_name(s, r->stop_material));
        print_vec(f, r->stop_pos);
        if (r->stop == GJ_TRACE_MAX_REACHED) fprintf(f, ")");
    }
    fprintf(f, ", direction ");
    print_vec(f, r->stop_dir);
    fprintf(f, ", after %d vertices\n", r->num_vertices);
    fprintf(f, "k_in ");
    print_vec(f, r->k_in);
    fprintf(f, ", k_out ");
    print_vec(f, r->k_out);
    fprintf(f, ", radiance gain %.6g\n", r->radiance_gain);
    fprintf(f, "PRT matrix P (world x, y, z; flux-normalised amplitudes; P k_in = k_out):\n");
    print_cmat(f, r->P);
    fprintf(f, "PRT matrix with Fresnel field amplitudes (Yun, Crabtree & Chipman 2011):\n");
    print_cmat(f, r->P_fresnel);
}

int gj_cli_trace(int argc, char **argv)
{
    const char *scene_path = NULL, *ray = NULL, *device = NULL, *variant = NULL, *branch_arg = NULL;
    double lambda = TRACE_DEFAULT_LAMBDA;
    int max_vertices = TRACE_DEFAULT_MAX_VERTICES, json = 0, outside = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int needs = !strcmp(a, "--ray") || !strcmp(a, "--lambda") || !strcmp(a, "--branch") ||
                    !strcmp(a, "--max-vertices") || !strcmp(a, "--device") || !strcmp(a, "--variant");
        if (needs && !v) {
            fprintf(stderr, "render trace: %s needs a value (see render trace --help)\n", a);
            return GJ_EXIT_USAGE;
        }
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            trace_usage(stdout);
            return GJ_EXIT_OK;
        } else if (!strcmp(a, "--ray")) {
            ray = argv[++i];
        } else if (!strcmp(a, "--lambda")) {
            char *end;
            lambda = strtod(argv[++i], &end);
            if (end == argv[i] || *end || !(lambda >= GJ_TRACE_LAMBDA_MIN && lambda <= GJ_TRACE_LAMBDA_MAX)) {
                fprintf(stderr, "render trace: --lambda '%s': give a wavelength in nm from %g to %g\n", argv[i],
                        GJ_TRACE_LAMBDA_MIN, GJ_TRACE_LAMBDA_MAX);
                return GJ_EXIT_USAGE;
            }
        } else if (!strcmp(a, "--branch")) {
            branch_arg = argv[++i];
        } else if (!strcmp(a, "--max-vertices")) {
            char *end;
            long n = strtol(argv[++i], &end, 10);
            if (end == argv[i] || *end || n < 1 || n > GJ_TRACE_MAX_VERTICES) {
                fprintf(stderr, "render trace: --max-vertices '%s': give a whole number from 1 to %d\n", argv[i],
                        GJ_TRACE_MAX_VERTICES);
                return GJ_EXIT_USAGE;
            }
            max_vertices = (int)n;
        } else if (!strcmp(a, "--json")) {
            json = 1;
        } else if (!strcmp(a, "--device")) {
            device = argv[++i];
        } else if (!strcmp(a, "--variant")) {
            variant = argv[++i];
        } else if (!strcmp(a, "--allow-outside-paths")) {
            outside = 1;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "render trace: unknown option '%s' (see render trace --help)\n", a);
            return GJ_EXIT_USAGE;
        } else if (scene_path) {
            fprintf(stderr, "render trace: one scene only ('%s' and '%s')\n", scene_path, a);
            return GJ_EXIT_USAGE;
        } else {
            scene_path = a;
        }
    }
    if (!scene_path || !ray) {
        fprintf(stderr, "render trace: give the scene and --ray OX,OY,OZ,DX,DY,DZ (see render trace --help)\n");
        return GJ_EXIT_USAGE;
    }
    gj_trace_request rq;
    memset(&rq, 0, sizeof rq);
    if (parse_ray(ray, rq.origin, rq.dir)) return GJ_EXIT_USAGE;
    static int branches[GJ_TRACE_MAX_VERTICES];
    if (branch_arg) {
        int n = parse_branches(branch_arg, branches, GJ_TRACE_MAX_VERTICES);
        if (n < 0) return GJ_EXIT_USAGE;
        rq.num_branches = n;
        rq.branches = branches;
    }
    rq.lambda = lambda;
    rq.max_vertices = max_vertices;

    char err[2048] = "";
    gj_scene scene;
    gj_scene_load_options load = {outside, variant};
    int lrc = gj_scene_load_gltf_opts(scene_path, &scene, &load, err, sizeof err);
    if (lrc) {
        fprintf(stderr, "render trace: %s\n", err);
        return lrc == GJ_SCENE_UNKNOWN_VARIANT ? GJ_EXIT_USAGE : GJ_EXIT_INPUT;
    }
    if (scene.num_triangles == 0) {
        fprintf(stderr, "render trace: %s: the scene has no triangles to trace\n", scene_path);
        gj_scene_free(&scene);
        return GJ_EXIT_INPUT;
    }
    gj_settings settings;
    gj_settings_from_env(&settings);
    if (device) gj_settings_set_device(&settings, device);
    gj_cl cl;
    int rc = gj_settings_check_kernels(&settings, err, sizeof err) ? GJ_EXIT_OPENCL : 0;
    if (!rc && gj_cl_open(&cl, &settings, err, sizeof err)) rc = GJ_EXIT_OPENCL;
    if (rc) {
        fprintf(stderr, "render trace: %s\n", err);
        gj_scene_free(&scene);
        return rc;
    }
    gj_trace_result res;
    rc = gj_trace_run(&cl, &scene, &rq, &res, err, sizeof err);
    if (rc) {
        fprintf(stderr, "render trace: %s\n", err);
    } else {
        int dielectric = 0;
        for (int i = 0; i < res.num_vertices; i++)
            dielectric += res.v[i].kind == GJ_TRACE_REFLECTION || res.v[i].kind == GJ_TRACE_REFRACTION;
        if (rq.num_branches > dielectric)
            fprintf(stderr, "render trace: warning: --branch has %d letters, the trace met %d smooth-dielectric "
                    "vertices (the rest were not used)\n", rq.num_branches, dielectric);
        if (json) print_json(stdout, scene_path, &scene, &rq, &res);
        else print_text(stdout, scene_path, &scene, &rq, &res);
        if (fflush(stdout) != 0) rc = GJ_EXIT_OUTPUT;
        gj_trace_result_free(&res);
    }
    gj_cl_close(&cl);
    gj_scene_free(&scene);
    return rc;
}
