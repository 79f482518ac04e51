/* `render`: the gjpt command line (docs/cli.md). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cl/runtime.h"
#include "core/settings.h"
#include "kernels/render/kernel_features.h"
#include "film/aov_film.h"
#include "film/film.h"
#include "image/exr.h"
#include "image/png.h"
#include "film/output.h"
#include "film/output_check.h"
#include "film/film_state.h"
#include "film/spectral_bins.h"
#include "film/spectral_film.h"
#include "cli/merge.h"
#include "cli/trace.h"
#include "cli/devices.h"
#include "device/sky.h"
#include "render/render_identity.h"
#include "render/sample_ranges.h"
#include "render/profile.h"
#include "render/render.h"
#include "render/render_metadata.h"
#include "spectral/spectrum.h"
#include "scene/lighting.h"
#include "scene/material_report.h"
#include "scene/scene.h"

static volatile sig_atomic_t g_interrupt = 0;
static volatile sig_atomic_t g_signal = 0; /* the first of SIGINT, SIGTERM, SIGHUP received */

/* SIGINT, SIGTERM (timeout, Slurm, Kubernetes) and SIGHUP alike: finish the iteration,
 * write the passes completed, exit 128 + the signal. A second one ends the process at once. */
static void on_stop_signal(int sig)
{
    if (!g_signal) g_signal = sig;
    g_interrupt = 1;
    signal(sig, SIG_DFL);
}

static int interrupted_exit_code(void)
{
    switch (g_signal) {
    case SIGTERM: return GJ_EXIT_TERMINATED;
    case SIGHUP: return GJ_EXIT_HANGUP;
    default: return GJ_EXIT_INTERRUPTED;
    }
}

/* CLI defaults that are not render options. */
#define CLI_DEFAULT_WIDTH 256
#define CLI_DEFAULT_CHECKPOINT_S 60.0

static void usage(FILE *f)
{
    gj_render_options d;
    gj_render_options_default(&d);
    fprintf(f,
        "usage: render SCENE.gltf|.glb -o OUT.exr|.png|.pfm [options]\n"
        "\n"
        "Spectral, polarization-aware path tracer (OpenCL). Writes linear Rec.709 images.\n"
        "\n"
        "  -o, --output FILE      output (required), its format by its extension: .exr (float RGB\n"
        "                         and the layers below), .png (8-bit sRGB with --exposure), .pfm\n"
        "                         (float RGB, no metadata); EXR and PNG headers record the render\n"
        "  --spp N                samples per pixel (default %d)\n"
        "  --width W, --height H  image size (default %d wide; the other side from the\n"
        "                         camera's aspect ratio, else square)\n"
        "  --max-depth D          path segments as Mitsuba counts them: 1 = emitters seen\n"
        "                         directly, 2 = direct lighting (default %d; -1 unlimited)\n"
        "  --rr-depth D           Russian roulette from D segments after a diffuse vertex,\n"
        "                         after others from max(D, 5) (default %d)\n"
        "  --seed S               random seed (default %u)\n"
        "  --spectral-guide on|off|A:S:T[:M]  wavelength pdf guided per T x T pixel tile by a\n"
        "                         pilot of S spp (own seed), mixed with the default pdf at A\n"
        "                         (on: 0.5:2:8:3; default off; docs/cli.md, bench/chroma.md)\n",
        d.spp, CLI_DEFAULT_WIDTH, d.max_depth, d.rr_depth, d.seed);
    fprintf(f,
        "  --camera N             camera index in the file (default 0; none: frame the scene)\n"
        "  --env FILE.exr         equirectangular environment (importance sampled)\n"
        "  --env-color R,G,B      uniform environment radiance (linear RGB)\n"
        "  --sky ELEV,AZIM[,TURBIDITY[,E0]]\n"
        "                         analytic polarized Rayleigh sky and the sun at ELEV, AZIM\n"
        "                         degrees (turbidity 1..20, default 2; E0 default pi; docs/sky.md)\n"
        "  --png FILE             sRGB preview PNG (besides -o)\n"
        "  --exposure EV          preview exposure in stops (default 0)\n"
        "  --exr-half             16-bit half EXR channels (default 32-bit float; --exr-float is\n"
        "                         accepted); a warning counts the values above 65504 that become inf\n"
        "  --xyz                  add XYZ.X/Y/Z layers (EXR only, as --exr-half and --stokes)\n"
        "  --stokes               add Stokes layers S0..S3 (R, G, B each; sensor frame, docs/rendering.md)\n"
        "  --spectral N|LO:HI:STEP  add spectral channels S0.<nm>, and S1..S3.<nm> unless\n"
        "                         --no-polarization, in the layout of Fichet et al. 2021: N bins over\n"
        "                         360-830 nm, or bins STEP nm wide from LO to HI (docs/outputs.md)\n"
        "  --aov LIST             add first-hit layers for denoisers and compositing, comma-separated:\n"
        "                         albedo, normal, depth, position, material-id, or all (docs/aov.md)\n"
        "  --analyzer DEG         view through an ideal linear analyzer at DEG (from camera right\n"
        "                         toward up): the RGB/XYZ/PNG images become (S0 + S1 cos2a + S2 sin2a)/2\n"
        "  --polarization-camera  also write the four analyzer images OUT_pol000/045/090/135 and the\n"
        "                         2x2 mosaic OUT_mosaic ([[90,45],[135,0]]), in -o's format; PNGs with --png\n"
        "  --no-polarization      scalar transport (intensity only; Fresnel as unpolarized averages,\n"
        "                         polarizers as 50%% filters): to measure the cost of polarization\n"
        "  --allow-outside-paths  let the scene's buffer and image uris point outside its folder\n"
        "                         (refused by default: ../ or absolute paths)\n"
        "  --variant NAME         apply the KHR_materials_variants variant NAME\n"
        "  --list-variants        list the file's variants on stdout and exit\n"
        "  --material-report      per material, what was honoured, ignored or approximated (stdout);\n"
        "                         without -o it exits after the report\n"
        "  --aolp FILE.png|.exr   angle of linear polarization: false-colour PNG (hue; dark =\n"
        "                         unpolarized), or FILE.exr: float radians in (-pi/2, pi/2], channel Y\n"
        "  --dolp FILE.png|.exr   degree of linear polarization: false colour, or FILE.exr: float in\n"
        "                         [0, 1], channel Y (both EXRs: the luminance Stokes, docs/outputs.md)\n"
        "  --time-limit S         stop after S seconds (whole passes are kept)\n"
        "  --samples A:B          render exactly samples A..B-1 of every pixel (for render merge);\n"
        "                         the EXR keeps the film's state\n"
        "  --resume FILE.exr      continue the render whose checkpoint (or partial EXR) FILE is: the same\n"
        "                         scene and options are required; samples up to --spp (or B of --samples)\n"
        "  --keep-state           keep the film's state in a finished EXR too (to add samples later)\n"
        "  --checkpoint S         rewrite the outputs every S seconds (default %g; 0 = never)\n"
        "  --device N|NAME        OpenCL device: index from --list-devices or a name substring\n"
        "  --devices all|LIST     render on several devices at once (LIST: N|NAME[/K],...; /K splits a\n"
        "                         device into K sub-devices); the same image as one device\n"
        "  --list-devices         list OpenCL platforms and devices and exit\n"
        "  --slots N              path slots of the wavefront (default: 8192 CPU, 1048576 GPU)\n"
        "  --profile              print a per-kernel profile after the render\n"
        "  --profile-json FILE    write the profile as JSON\n"
        "  --verbose              where the kernels came from, scene counts, BVH build, device, timings\n"
        "  --quiet                no progress bar\n"
        "  --help, --version\n"
        "\n"
        "\n"
        "  render merge A.exr B.exr ... -o OUT.exr [output options]: adds partial renders of the same\n"
        "  scene and options (--samples ranges that do not overlap) weighted by their sample counts.\n"
        "  render trace SCENE --ray OX,OY,OZ,DX,DY,DZ [--lambda NM] [--branch r|t,...] [--json]: one ray\n"
        "  through the specular interfaces, its vertices and polarization ray-tracing matrix (docs/trace.md).\n"
        "\n"
        "Environment variables and defaults: docs/cli.md.\n"
        "Exit codes (shared with gjm, docs/cli.md): %d ok, %d usage, %d bad scene or input file, %d OpenCL/device or kernel\n"
        "build problem, %d out of device memory, %d cannot write output; %d SIGINT (Ctrl-C),\n"
        "%d SIGTERM, %d SIGHUP: stopped after the iteration, the passes completed were written.\n",
        CLI_DEFAULT_CHECKPOINT_S, GJ_EXIT_OK, GJ_EXIT_USAGE, GJ_EXIT_INPUT, GJ_EXIT_OPENCL, GJ_EXIT_DEVICE_MEMORY,
        GJ_EXIT_OUTPUT, GJ_EXIT_INTERRUPTED, GJ_EXIT_TERMINATED, GJ_EXIT_HANGUP);
}

typedef struct cli {
    const char *scene, *out, *png, *profile_json, *device, *env_path, *aolp_path, *dolp_path;
    int have_spectral;
    gj_spectral_bins spectral_bins;     /* --spectral */
    gj_spectral_film *spectral_film;    /* made after the scene is read, with the film */
    int have_analyzer, polarization_camera, no_polarization, allow_outside_paths;
    double analyzer_deg;
    int spp, width, height, max_depth, rr_depth, camera, exr_half, xyz, stokes;
    int profile, verbose, quiet, list_devices, slots, have_env_color, have_sky;
    const char *variant;        /* --variant NAME */
    int list_variants, material_report;
    unsigned int seed;
    double time_limit, checkpoint, exposure;
    float env_color[3];
    float sky[4];          /* --sky (device/sky.h) */
    const gj_render_metadata *metadata; /* the render's record for the outputs' headers */
    int spp_given, have_samples, keep_state;
    int spectral_guide, guide_spp, guide_tile, guide_mode;   /* --spectral-guide */
    double guide_alpha;
    gj_sample_range samples;    /* --samples A:B */
    const char *resume;         /* --resume FILE */
    const char *devices;        /* --devices all|LIST */
    /* Set before the render: the state written with the EXR (state.samples is completed from
     * the film's count when written), NULL when none is kept. */
    gj_film_state_meta *state;
    uint32_t state_base_count;  /* samples per pixel in the film before this run (--resume) */
    unsigned int first_sample;
    int finished;               /* the render has every sample it was asked for */
    unsigned aov_mask;          /* --aov (film/aov_film.h GJ_AOV_BIT_*), 0: none */
    gj_aov_film *aov_film;      /* made with the film when aov_mask is set */
    char *aov_names;            /* the scene's material names for materialID's header (JSON) */
} cli;

typedef struct outputs {
    const cli *c;
    int width, height;
} outputs;

static int parse_int(const char *opt, const char *v, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (errno || *end || end == v || x < lo || x > hi) {
        fprintf(stderr, "render: %s: '%s' is not an integer in [%d, %d]\n", opt, v, lo, hi);
        return 1;
    }
    *out = (int)x;
    return 0;
}

static int parse_double(const char *opt, const char *v, double lo, double *out)
{
    char *end;
    errno = 0;
    double x = strtod(v, &end);
    if (errno || *end || end == v || !isfinite(x) || x < lo) {
        fprintf(stderr, "render: %s: '%s' is not a number >= %g\n", opt, v, lo);
        return 1;
    }
    *out = x;
    return 0;
}

static int parse_args(int argc, char **argv, cli *c)
{
    memset(c, 0, sizeof(*c));
    gj_render_options d;
    gj_render_options_default(&d);
    c->spp = d.spp;
    c->max_depth = d.max_depth;
    c->rr_depth = d.rr_depth;
    c->seed = d.seed;
    c->checkpoint = CLI_DEFAULT_CHECKPOINT_S;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define NEEDV() do { if (!v) { fprintf(stderr, "render: %s needs a value\n", a); return 1; } i++; } while (0)
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); exit(0); }
        else if (!strcmp(a, "--version")) { printf("render (gjpt) %s\n", GJPT_VERSION); exit(0); }
        else if (!strcmp(a, "-o") || !strcmp(a, "--output")) { NEEDV(); c->out = v; }
        else if (!strcmp(a, "--spp")) { NEEDV(); if (parse_int(a, v, 1, 1 << 24, &c->spp)) return 1; c->spp_given = 1; }
        else if (!strcmp(a, "--samples")) {
            char why[256];
            NEEDV();
            if (gj_sample_range_parse(v, &c->samples, why, sizeof why)) {
                fprintf(stderr, "render: --samples: %s\n", why);
                return 1;
            }
            c->have_samples = 1;
        }
        else if (!strcmp(a, "--resume")) { NEEDV(); c->resume = v; }
        else if (!strcmp(a, "--keep-state")) c->keep_state = 1;
        else if (!strcmp(a, "--width")) { NEEDV(); if (parse_int(a, v, 1, 32768, &c->width)) return 1; }
        else if (!strcmp(a, "--height")) { NEEDV(); if (parse_int(a, v, 1, 32768, &c->height)) return 1; }
        else if (!strcmp(a, "--max-depth")) { NEEDV(); if (parse_int(a, v, -1, 1000, &c->max_depth)) return 1;
                                              if (c->max_depth == 0) { fprintf(stderr, "render: --max-depth 0 renders nothing; use >= 1 or -1\n"); return 1; } }
        else if (!strcmp(a, "--spectral-guide")) {
            NEEDV();
            if (!strcmp(v, "off")) c->spectral_guide = 0;
            else if (!strcmp(v, "on")) c->spectral_guide = 1;
            else {
                char *end;
                c->guide_alpha = strtod(v, &end);
                long sp = *end == ':' ? strtol(end + 1, &end, 10) : -1;
                long ti = *end == ':' ? strtol(end + 1, &end, 10) : -1;
                long mo = *end == ':' ? strtol(end + 1, &end, 10) : 3;
                if (*end || !(c->guide_alpha > 0.0 && c->guide_alpha <= 1.0) || sp < 1 || sp > 4096 || ti < 1 ||
                    ti > 4096 || mo < 0 || mo > 3) {
                    fprintf(stderr, "render: --spectral-guide: '%s' is not on, off or ALPHA:SPP:TILE[:MODE] "
                                    "(0 < ALPHA <= 1, SPP and TILE in [1, 4096], MODE 0 to 3)\n", v);
                    return 1;
                }
                c->spectral_guide = 2;
                c->guide_spp = (int)sp;
                c->guide_tile = (int)ti;
                c->guide_mode = (int)mo;
            }
        }
        else if (!strcmp(a, "--rr-depth")) { NEEDV(); if (parse_int(a, v, 1, 1000, &c->rr_depth)) return 1; }
        else if (!strcmp(a, "--seed")) { int s; NEEDV(); if (parse_int(a, v, 0, 2147483647, &s)) return 1; c->seed = (unsigned)s; }
        else if (!strcmp(a, "--camera")) { NEEDV(); if (parse_int(a, v, 0, 1 << 20, &c->camera)) return 1; }
        else if (!strcmp(a, "--slots")) { NEEDV(); if (parse_int(a, v, 64, 1 << 26, &c->slots)) return 1; }
        else if (!strcmp(a, "--env")) { NEEDV(); c->env_path = v; }
        else if (!strcmp(a, "--env-color")) {
            NEEDV();
            char *end;
            const char *p = v;
            for (int k = 0; k < 3; k++) {
                errno = 0;
                c->env_color[k] = strtof(p, &end);
                if (errno || end == p || !isfinite(c->env_color[k]) || c->env_color[k] < 0.0f ||
                    (k < 2 && *end != ',') || (k == 2 && *end)) {
                    fprintf(stderr, "render: --env-color: '%s' is not R,G,B (three numbers >= 0)\n", v);
                    return 1;
                }
                p = end + 1;
            }
            c->have_env_color = 1;
        }
        else if (!strcmp(a, "--sky")) {
            NEEDV();
            char serr[256];
            if (gj_sky_parse(v, c->sky, serr, sizeof serr)) { fprintf(stderr, "render: --sky: %s\n", serr); return 1; }
            c->have_sky = 1;
        }
        else if (!strcmp(a, "--png")) { NEEDV(); c->png = v; }
        else if (!strcmp(a, "--exposure")) { NEEDV(); if (parse_double(a, v, -100.0, &c->exposure)) return 1; }
        else if (!strcmp(a, "--exr-float")) c->exr_half = 0;
        else if (!strcmp(a, "--exr-half")) c->exr_half = 1;
        else if (!strcmp(a, "--xyz")) c->xyz = 1;
        else if (!strcmp(a, "--stokes")) c->stokes = 1;
        else if (!strcmp(a, "--spectral")) {
            char msg[256];
            NEEDV();
            if (gj_spectral_bins_parse(v, &c->spectral_bins, msg, sizeof msg)) {
                fprintf(stderr, "render: %s\n", msg);
                return 1;
            }
            c->have_spectral = 1;
        }
        else if (!strcmp(a, "--aov")) {
            char why[256];
            unsigned mask;
            NEEDV();
            if (gj_aov_parse(v, &mask, why, sizeof why)) { fprintf(stderr, "render: %s\n", why); return 1; }
            c->aov_mask |= mask;
        }
        else if (!strcmp(a, "--analyzer")) { NEEDV(); if (parse_double(a, v, -1e6, &c->analyzer_deg)) return 1; c->have_analyzer = 1; }
        else if (!strcmp(a, "--polarization-camera")) c->polarization_camera = 1;
        else if (!strcmp(a, "--no-polarization")) c->no_polarization = 1;
        else if (!strcmp(a, "--allow-outside-paths")) c->allow_outside_paths = 1;
        else if (!strcmp(a, "--variant")) { NEEDV(); c->variant = v; }
        else if (!strcmp(a, "--list-variants")) c->list_variants = 1;
        else if (!strcmp(a, "--material-report")) c->material_report = 1;
        else if (!strcmp(a, "--aolp")) { NEEDV(); c->aolp_path = v; }
        else if (!strcmp(a, "--dolp")) { NEEDV(); c->dolp_path = v; }
        else if (!strcmp(a, "--time-limit")) { NEEDV(); if (parse_double(a, v, 0.0, &c->time_limit)) return 1; }
        else if (!strcmp(a, "--checkpoint")) { NEEDV(); if (parse_double(a, v, 0.0, &c->checkpoint)) return 1; }
        else if (!strcmp(a, "--device")) { NEEDV(); c->device = v; }
        else if (!strcmp(a, "--devices")) { NEEDV(); c->devices = v; }
        else if (!strcmp(a, "--list-devices")) c->list_devices = 1;
        else if (!strcmp(a, "--profile")) c->profile = 1;
        else if (!strcmp(a, "--profile-json")) { NEEDV(); c->profile_json = v; }
        else if (!strcmp(a, "--verbose") || !strcmp(a, "-v")) c->verbose = 1;
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) c->quiet = 1;
        else if (a[0] == '-' && a[1]) { fprintf(stderr, "render: unknown option '%s' (see --help)\n", a); return 1; }
        else if (!c->scene) c->scene = a;
        else { fprintf(stderr, "render: more than one scene given ('%s', '%s')\n", c->scene, a); return 1; }
#undef NEEDV
    }
    if (c->list_devices) return 0;
    if (!c->scene) { fprintf(stderr, "render: no scene given (see --help)\n"); return 1; }
    if (!c->out && !c->list_variants && !c->material_report) {
        fprintf(stderr, "render: no output given: -o OUT.exr (or .png, .pfm)\n");
        return 1;
    }
    if (c->env_path && c->have_env_color) { fprintf(stderr, "render: --env and --env-color exclude each other\n"); return 1; }
    if (c->have_sky && (c->env_path || c->have_env_color)) {
        fprintf(stderr, "render: --sky excludes --env and --env-color (it is the environment)\n");
        return 1;
    }
    if (c->device && c->devices) { fprintf(stderr, "render: --device and --devices exclude each other\n"); return 1; }
    if (c->resume && c->aov_mask) {
        fprintf(stderr, "render: --aov cannot be combined with --resume (the film's state has no AOVs; render "
                "them in one run)\n");
        return 1;
    }
    if (c->resume && c->have_spectral) {
        /* the film's state holds the XYZ sums only: the bins of the samples before would be lost */
        fprintf(stderr, "render: --spectral cannot be combined with --resume (the film's state has no spectral bins; "
                "render the spectral image in one run, or in --samples ranges)\n");
        return 1;
    }
    if (c->have_samples) {
        if (c->spp_given && (unsigned)c->spp != c->samples.end - c->samples.begin) {
            fprintf(stderr, "render: --spp %d and --samples %u:%u disagree (--samples alone says how many)\n", c->spp,
                    c->samples.begin, c->samples.end);
            return 1;
        }
        c->spp = (int)(c->samples.end - c->samples.begin);
    }
    return 0;
}

static void output_opts(const cli *c, gj_output_opts *op);

/* The main output's extension and the options only an EXR holds (usage errors, exit 1). */
static int check_output_format(const cli *c)
{
    gj_output_opts o;
    char err[4400];
    output_opts(c, &o);
    if (gj_output_check_format(&o, err, sizeof err)) {
        fprintf(stderr, "render: -o %s\n", err);
        return 1;
    }
    /* the film's state travels in an EXR only */
    const char *state = c->resume ? "--resume" : c->have_samples ? "--samples" : c->keep_state ? "--keep-state"
                      : c->have_spectral ? "--spectral" : NULL;
    if (state && gj_output_format_of(c->out) != GJ_FORMAT_EXR) {
        fprintf(stderr, "render: -o %s: %s %s, which only an EXR holds (use -o FILE.exr)\n", c->out, state,
                c->have_spectral && !c->resume && !c->have_samples && !c->keep_state ? "writes spectral channels"
                                                                                    : "keeps the film's state");
        return 1;
    }
    return 0;
}

static void output_opts(const cli *c, gj_output_opts *op)
{
    gj_output_opts o;
    memset(&o, 0, sizeof o);
    o.exr = c->out;
    o.png = c->png;
    o.exposure = c->exposure;
    o.exr_half = c->exr_half;
    o.xyz = c->xyz;
    o.stokes = c->stokes;
    o.analyzer = c->have_analyzer;
    o.analyzer_deg = c->analyzer_deg;
    o.polarization_camera = c->polarization_camera;
    o.aolp_path = c->aolp_path;
    o.dolp_path = c->dolp_path;
    o.spectral = c->spectral_film;
    o.metadata = c->metadata;
    o.aov = c->aov_film;
    o.aov_names = c->aov_names;
    *op = o;
}

/* Every output path, before the scene is read and the first kernel runs. */
static int check_outputs(const cli *c, char *err, size_t errlen)
{
    gj_output_opts o;
    output_opts(c, &o);
    const char *inputs[2] = {c->scene, c->env_path};
    if (gj_output_check(&o, inputs, 2, err, errlen))
        return GJ_EXIT_OUTPUT;
    if (c->profile_json && gj_output_check_path(c->profile_json, inputs, 2, err, errlen))
        return GJ_EXIT_OUTPUT;
    return 0;
}

static int write_outputs(cli *c, const gj_film *film, int final, char *err, size_t errlen)
{
    (void)final;
    static int warned_half;
    size_t overflows = 0;
    gj_output_opts o;
    output_opts(c, &o);
    o.half_overflows = &overflows;
    /* The film's state: in checkpoints and unfinished renders always, in a finished one with
     * --samples, --keep-state (or when it is needed to go on). */
    if (c->state && (!final || !c->finished || c->have_samples || c->keep_state)) {
        char why[256];
        gj_sample_range done = {c->first_sample, c->first_sample + (gj_film_min_spp(film) - c->state_base_count)};
        gj_film_state_meta *m = c->state;
        gj_sample_ranges base = m->samples;
        if (done.end > done.begin && gj_sample_ranges_add(&m->samples, done, why, sizeof why)) {
            snprintf(err, errlen, "%s: film state: %s", c->out, why);
            return GJ_EXIT_OUTPUT;
        }
        o.state = m;
        int bad = gj_output_write(&o, film, err, errlen);
        m->samples = base;
        if (bad) return GJ_EXIT_OUTPUT;
    } else if (gj_output_write(&o, film, err, errlen)) {
        return GJ_EXIT_OUTPUT;
    }
    if (overflows && !warned_half) {
        warned_half = 1;
        fprintf(stderr, "%srender: warning: %s: %zu values above %g (the largest half) were written as inf "
                "(--exr-half); the default float EXR keeps them\n", final ? "" : "\n", c->out, overflows,
                (double)GJ_HALF_MAX);
    }
    return 0;
}

static void checkpoint_cb(const gj_film *film, void *user)
{
    cli *c = user;
    char err[512];
    if (write_outputs(c, film, 0, err, sizeof(err))) fprintf(stderr, "\nrender: checkpoint: %s\n", err);
}

/* --resume: the film and meta of FILE, checked against this run's identity; sets the samples
 * to render (from the end of FILE's range up to --spp, or to B of --samples A:B). */
static int load_resume(cli *c, const char *identity, gj_film **film, gj_film_state_meta *meta, int width, int height,
                       const char *device, char *err, size_t errlen)
{
    gj_film *f = NULL;
    if (gj_film_state_read(c->resume, &f, meta, err, errlen)) return GJ_EXIT_INPUT;
    char why[1536];
    int rc = GJ_EXIT_INPUT;
    if (gj_film_width(f) != width || gj_film_height(f) != height) {
        snprintf(err, errlen, "--resume %s: its image is %d x %d, this render's %d x %d", c->resume, gj_film_width(f),
                 gj_film_height(f), width, height);
    } else if (gj_render_identity_compare(meta->identity, identity, c->resume, "this render", why, sizeof why)) {
        snprintf(err, errlen, "--resume %s: another scene or other options: %s", c->resume, why);
    } else if (meta->samples.n != 1) {
        snprintf(err, errlen, "--resume %s: it holds separate sample ranges; resume continues one range A:B "
                 "(merge them with render merge)", c->resume);
    } else {
        gj_sample_range held = meta->samples.r[0];
        gj_sample_range want = c->have_samples ? c->samples : (gj_sample_range){0, (uint32_t)c->spp};
        if (held.begin != want.begin || held.end > want.end) {
            snprintf(err, errlen, "--resume %s: it holds samples %u:%u, which do not start the %u:%u asked for",
                     c->resume, held.begin, held.end, want.begin, want.end);
        } else {
            if (strcmp(meta->device, device) != 0)
                fprintf(stderr, "render: warning: --resume %s was rendered on %s; going on with %s continues the "
                        "same estimator, but the image is not bit for bit the one %s would give\n", c->resume,
                        meta->device, device, meta->device);
            c->state_base_count = held.end - held.begin;
            c->first_sample = held.end;
            c->spp = (int)(want.end - held.end);
            gj_film_destroy(*film);
            *film = f;
            return 0;
        }
    }
    gj_film_destroy(f);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "merge") == 0) return gj_cli_merge(argc - 1, argv + 1);
    if (argc > 1 && strcmp(argv[1], "trace") == 0) return gj_cli_trace(argc - 1, argv + 1);
    cli c;
    if (parse_args(argc, argv, &c)) return GJ_EXIT_USAGE;
    if (c.list_devices) return gj_cl_list_devices(stdout) ? GJ_EXIT_OPENCL : GJ_EXIT_OK;
    char err[2048] = "";
    const int render_after = c.out && !c.list_variants; /* --list-variants and a bare --material-report exit */
    if (render_after && check_output_format(&c)) return GJ_EXIT_USAGE;
    if (render_after && check_outputs(&c, err, sizeof err)) {
        fprintf(stderr, "render: %s\n", err);
        return GJ_EXIT_OUTPUT;
    }
    gj_scene scene;
    gj_scene_load_options load = {c.allow_outside_paths, c.variant};
    int lrc = gj_scene_load_gltf_opts(c.scene, &scene, &load, err, sizeof(err));
    if (lrc) {
        fprintf(stderr, "render: %s\n", err);
        return lrc == GJ_SCENE_UNKNOWN_VARIANT ? GJ_EXIT_USAGE : GJ_EXIT_INPUT;
    }
    if (scene.warnings) fprintf(stderr, "render: %s: warning: %s\n", c.scene, scene.warnings);
    if (c.list_variants) gj_scene_list_variants(&scene, c.scene, stdout);
    if (c.material_report) gj_scene_material_report(&scene, c.scene, stdout);
    if (!render_after) {
        gj_scene_free(&scene);
        return fflush(stdout) == 0 ? GJ_EXIT_OK : GJ_EXIT_OUTPUT;
    }
    fflush(stdout);

    /* Camera and image size. */
    gj_camera cam;
    float file_aspect = 0.0f;
    if (scene.num_cameras > 0) {
        if ((size_t)c.camera >= scene.num_cameras) {
            fprintf(stderr, "render: %s: --camera %d: the file has %zu camera(s)\n", c.scene, c.camera, scene.num_cameras);
            gj_scene_free(&scene);
            return GJ_EXIT_USAGE;
        }
        cam = scene.cameras[c.camera];
        file_aspect = cam.aspect;
    } else if (c.camera > 0) {
        fprintf(stderr, "render: %s: --camera %d: the file has no camera\n", c.scene, c.camera);
        gj_scene_free(&scene);
        return GJ_EXIT_USAGE;
    }
    int width = c.width, height = c.height;
    float aspect = file_aspect > 0.0f ? file_aspect : 1.0f;
    if (!width && !height) width = CLI_DEFAULT_WIDTH;
    if (!width) width = (int)lroundf(height * aspect);
    if (!height) height = (int)lroundf(width / aspect);
    if (width < 1) width = 1;
    if (height < 1) height = 1;
    if (scene.num_cameras == 0) {
        cam = gj_scene_default_camera(&scene, (float)width / height);
        if (c.verbose) fprintf(stderr, "render: %s has no camera: framing the scene bounds\n", c.scene);
    }

    gj_settings settings;
    gj_settings_from_env(&settings);
    gj_settings_set_device(&settings, c.device);
    if (gj_settings_check_kernels(&settings, err, sizeof err)) {
        fprintf(stderr, "render: %s\n", err);
        gj_scene_free(&scene);
        return GJ_EXIT_OPENCL;
    }
    if (c.verbose) fprintf(stderr, "render: kernels from %s (%s)\n", settings.kernel_dir, settings.kernel_origin);
    /* Polarimetric outputs of scalar transport would be silently wrong (no S1..S3). */
    if (c.no_polarization || settings.no_polarization) {
        const char *what = c.stokes ? "--stokes" : c.have_analyzer ? "--analyzer" : c.polarization_camera
                           ? "--polarization-camera" : c.aolp_path ? "--aolp" : c.dolp_path ? "--dolp" : NULL;
        if (what) {
            fprintf(stderr, "render: %s needs polarized transport; it cannot be combined with %s\n", what,
                    c.no_polarization ? "--no-polarization" : "GJPT_NO_POLARIZATION=1");
            gj_scene_free(&scene);
            return GJ_EXIT_USAGE;
        }
    }
    if (c.have_spectral && c.have_analyzer)
        fprintf(stderr, "render: warning: --spectral with --analyzer: R, G, B are the view through the analyzer, "
                "the spectral channels (like --stokes) the light reaching it, so they do not integrate to R, G, B\n");
    if (gj_uplift_init(settings.rgb2spec, err, sizeof err)) {
        fprintf(stderr, "render: %s\n", err);
        gj_scene_free(&scene);
        return GJ_EXIT_INPUT;
    }
    /* The device, or the devices of --devices (each with its own context and queue). */
    static gj_cl devices[GJ_MAX_RENDER_DEVICES];
    int ndev = 1;
    if (c.devices ? gj_cli_open_devices(c.devices, &settings, devices, &ndev, err, sizeof err)
                  : gj_cl_open(&devices[0], &settings, err, sizeof(err))) {
        fprintf(stderr, "render: %s\n", err);
        gj_scene_free(&scene);
        return GJ_EXIT_OPENCL;
    }
    gj_cl *const cl = &devices[0];
    if (ndev > 1 && c.aov_mask) {
        fprintf(stderr, "render: --aov runs on one device; it cannot be combined with --devices %s (%d devices)\n",
                c.devices, ndev);
        gj_cli_close_devices(devices, ndev);
        gj_scene_free(&scene);
        return GJ_EXIT_USAGE;
    }
    if (ndev > 1 && (c.profile || c.profile_json)) {
        fprintf(stderr, "render: --profile profiles one device; it cannot be combined with --devices %s (%d devices)\n",
                c.devices, ndev);
        gj_cli_close_devices(devices, ndev);
        gj_scene_free(&scene);
        return GJ_EXIT_USAGE;
    }
    char label[320];
    for (int i = 0; i < ndev && c.verbose; i++)
        fprintf(stderr, "render: device %s (%s, %s), %u compute units, %.0f MiB, fp64 %s\n",
                gj_cl_label(&devices[i], label, sizeof label),
                devices[i].platform_name, devices[i].device_version, devices[i].compute_units,
                devices[i].global_mem / 1048576.0, devices[i].has_fp64 ? "yes" : "no");

    gj_film *film = gj_film_create(width, height, err, sizeof(err));
    if (!film) {
        fprintf(stderr, "render: %s\n", err);
        gj_cli_close_devices(devices, ndev);
        gj_scene_free(&scene);
        return GJ_EXIT_USAGE;
    }
    if (c.have_spectral) {
        int components = c.no_polarization || settings.no_polarization ? 1 : 4;
        /* The sums (doubles) and, at each write, the resolved floats: refused up front rather
         * than left to an overcommitted allocation that the kernel kills later. */
        double bytes = (double)width * height * components * c.spectral_bins.count * (sizeof(double) + sizeof(float));
        double phys = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
        if (phys > 0 && bytes > 0.5 * phys) {
            fprintf(stderr, "render: --spectral: %d x %d pixels x %d bins x %d Stokes components need %.1f GiB, more "
                    "than half of this machine's %.1f GiB; use fewer bins or a smaller image\n", width, height,
                    c.spectral_bins.count, components, bytes / 1073741824.0, phys / 1073741824.0);
            gj_film_destroy(film);
            gj_cli_close_devices(devices, ndev);
            gj_scene_free(&scene);
            return GJ_EXIT_USAGE;
        }
        c.spectral_film = gj_spectral_film_create(width, height, &c.spectral_bins, components, err, sizeof err);
        if (!c.spectral_film) {
            fprintf(stderr, "render: --spectral: %s\n", err);
            gj_film_destroy(film);
            gj_cli_close_devices(devices, ndev);
            gj_scene_free(&scene);
            return GJ_EXIT_USAGE;
        }
    }
    if (c.aov_mask && !(c.aov_film = gj_aov_film_create(width, height, c.aov_mask, err, sizeof(err)))) {
        fprintf(stderr, "render: %s\n", err);
        gj_film_destroy(film);
        gj_cli_close_devices(devices, ndev);
        gj_scene_free(&scene);
        return GJ_EXIT_USAGE;
    }
    if (c.aov_film) {
        size_t nm = scene.num_materials ? scene.num_materials : 1;
        const char **names = calloc(nm, sizeof *names);
        for (size_t i = 0; names && i < nm; i++) names[i] = scene.num_materials ? scene.materials[i].name : "default";
        c.aov_names = names ? gj_aov_names_json(names, nm) : NULL;
        free(names);
    }
    gj_render_options o;
    gj_render_options_default(&o);
    gj_render_options_from_settings(&o, &settings);
    o.spectral = c.spectral_film;
    o.aov = c.aov_film;
    o.width = width;
    o.height = height;
    c.first_sample = c.have_samples ? c.samples.begin : 0;
    o.max_depth = c.max_depth;
    o.rr_depth = c.rr_depth;
    o.seed = c.seed;
    o.spectral_guide = c.spectral_guide != 0;
    if (c.spectral_guide == 2) {
        o.spectral_guide_alpha = (float)c.guide_alpha;
        o.spectral_guide_spp = c.guide_spp;
        o.spectral_guide_tile = c.guide_tile;
        o.spectral_guide_mode = c.guide_mode;
    }
    o.camera = &cam;
    o.time_limit_s = c.time_limit;
    o.checkpoint_s = c.checkpoint;
    o.progress = c.quiet ? 0 : isatty(2) ? 1 : 2;
    o.verbose = c.verbose;
    o.slots = c.slots;
    o.profile = c.profile || c.profile_json;
    if (c.env_path) { o.env.type = GJ_ENV_MAP; o.env.path = c.env_path; }
    else if (c.have_env_color) { o.env.type = GJ_ENV_UNIFORM; memcpy(o.env.color, c.env_color, sizeof(o.env.color)); }
    else if (c.have_sky) { o.env.type = GJ_ENV_SKY; memcpy(o.env.sky, c.sky, sizeof(o.env.sky)); }
    o.checkpoint = checkpoint_cb;
    if (c.no_polarization) o.no_polarization = 1;
    /* The film's state (film_state.h): its device, identity and the samples it holds; the
     * record every output's header carries (render/render_metadata.h), which the identity is
     * made from. */
    gj_film_state_meta *meta = calloc(1, sizeof *meta);
    int rc = meta ? 0 : GJ_EXIT_DEVICE_MEMORY;
    gj_render_metadata metadata;
    gj_metadata_init(&metadata);
    o.spp = c.spp; /* the samples asked for (gjpt/sppRequested); a resume lowers it to those left */
    if (!rc) {
        size_t used = 0;
        for (int i = 0; i < ndev && used < sizeof meta->device; i++) {
            int k = snprintf(meta->device + used, sizeof meta->device - used, "%s%s / %s / %s", i ? " + " : "",
                             devices[i].platform_name, gj_cl_label(&devices[i], label, sizeof label),
                             devices[i].driver_version);
            if (k < 0) break;
            used += (size_t)k;
        }
        gj_output_opts oo;
        output_opts(&c, &oo);
        rc = gj_render_metadata_collect(&metadata, &scene, &o, c.camera, &oo, meta->device, err, sizeof err);
    }
    if (!rc && gj_render_identity(&metadata, &o, c.camera, meta->identity, sizeof meta->identity, err, sizeof err))
        rc = GJ_EXIT_USAGE;
    if (!rc && c.resume) {
        char device[sizeof meta->device];
        snprintf(device, sizeof device, "%s", meta->device);
        char identity[GJ_IDENTITY_MAX];
        snprintf(identity, sizeof identity, "%s", meta->identity);
        rc = load_resume(&c, identity, &film, meta, width, height, device, err, sizeof err);
        snprintf(meta->device, sizeof meta->device, "%s", device);
    }
    if (rc) {
        fprintf(stderr, "render: %s\n", err);
        gj_metadata_free(&metadata);
        free(meta);
        gj_film_destroy(film);
        gj_cli_close_devices(devices, ndev);
        gj_scene_free(&scene);
        return rc;
    }
    c.state = meta;
    c.metadata = &metadata;
    o.spp = c.spp;
    o.first_sample = c.first_sample;
    o.user = &c;
    o.interrupt = &g_interrupt;
    signal(SIGINT, on_stop_signal);
    signal(SIGTERM, on_stop_signal);
    signal(SIGHUP, on_stop_signal);

    gj_profile *prof = o.profile ? calloc(1, sizeof(gj_profile)) : NULL;
    gj_render_stats st;
    memset(&st, 0, sizeof st);
    if (c.spp > 0) {
        if (ndev == 1) {
            rc = gj_render(cl, &scene, &o, film, &st, prof, err, sizeof(err));
        } else {
            gj_cl *ptrs[GJ_MAX_RENDER_DEVICES];
            gj_render_device_stats per[GJ_MAX_RENDER_DEVICES];
            for (int i = 0; i < ndev; i++) ptrs[i] = &devices[i];
            rc = gj_render_devices(ptrs, ndev, &scene, &o, film, &st, per, err, sizeof(err));
            for (int i = 0; i < ndev && c.verbose; i++)
                fprintf(stderr, "render: device %d (%s): %d spp in %d passes, %zu slots, %.3f Msamples/s\n", i,
                        gj_cl_label(&devices[i], label, sizeof label), per[i].spp, per[i].passes, per[i].slots,
                        per[i].samples_per_second / 1e6);
        }
    } else {
        fprintf(stderr, "render: %s already holds every sample asked for: writing it\n", c.resume);
        st.spp_done = 0;
    }
    c.finished = !rc && !st.interrupted && !st.time_limited;
    if (rc && rc != GJ_EXIT_INTERRUPTED) {
        fprintf(stderr, "render: %s\n", err);
        /* A device fault after some passes: keep them (with the state, so the render goes on). */
        if (st.spp_done > 0 && (rc == GJ_EXIT_DEVICE_MEMORY || rc == GJ_EXIT_OPENCL)) {
            char werr[2048];
            if (write_outputs(&c, film, 1, werr, sizeof werr) == 0)
                fprintf(stderr, "render: the %d spp completed are in %s: go on with --resume %s\n", st.spp_done,
                        c.out, c.out);
            else
                fprintf(stderr, "render: %s\n", werr);
        }
    } else {
        /* Which light the scene had (scene/lighting.h): the default environment always (it changes
         * the image), the scene's own lights unless --quiet. */
        if (st.default_env || (!c.quiet && !c.env_path && !c.have_env_color && !c.have_sky)) {
            gj_scene_lighting lighting;
            char line[768];
            gj_scene_lighting_rule(&scene, &lighting);
            gj_scene_lighting_describe(&lighting, c.scene, st.default_env, line, sizeof line);
            fprintf(stderr, "render: %s\n", line);
        }
        if (c.verbose) {
            fprintf(stderr, "render: %zu triangles, %zu materials, %zu textures, %zu emissive triangles, %zu punctual lights, %zu camera(s)\n",
                    scene.num_triangles, scene.num_materials, scene.num_textures, st.gpu.num_emissive_tris,
                    st.gpu.num_punctual, scene.num_cameras);
            fprintf(stderr, "render: BVH %zu nodes, depth %d, built in %.1f ms, %.1f bytes/triangle; device buffers %.1f MiB\n",
                    st.gpu.num_nodes, st.gpu.bvh_depth, st.gpu.bvh_ms, st.gpu.bvh_bytes_per_tri, st.gpu.device_bytes / 1048576.0);
            int kf = st.gpu.kernel_features;
            fprintf(stderr, "render: kernel feature groups the scene uses: textures %s, layers %s, lights %s, sheets %s (%s)\n",
                    kf & GJ_FEATURE_TEXTURES ? "yes" : "no", kf & GJ_FEATURE_LAYERS ? "yes" : "no",
                    kf & GJ_FEATURE_LIGHTS ? "yes" : "no", kf & GJ_FEATURE_SHEETS ? "yes" : "no",
                    settings.all_kernel_features ? "all built in: GJPT_KERNEL_FEATURES=all" : "the others compiled out");
            fprintf(stderr, "render: setup %.2f s, %d spp in %d passes, %.2f s, %.3f Msamples/s\n", st.setup_seconds,
                    st.spp_done, st.passes, st.seconds, st.samples / 1e6 / (st.seconds > 0 ? st.seconds : 1e-9));
            if (st.readback == GJ_READBACK_OVERLAP)
                fprintf(stderr, "render: each pass's samples read beside the next pass (%d of 2 host buffers "
                        "CL_MEM_ALLOC_HOST_PTR)\n", st.readback_pinned);
            else if (st.readback == GJ_READBACK_SERIAL)
                fprintf(stderr, "render: each pass's samples read after it, on the render's queue\n");
        }
        if (st.nonfinite) fprintf(stderr, "render: warning: %llu samples were NaN/Inf and were counted as 0\n",
                                  (unsigned long long)st.nonfinite);
        if (st.time_limited) fprintf(stderr, "render: time limit reached after %d spp\n", st.spp_done);
        if (rc == GJ_EXIT_INTERRUPTED) {
            rc = interrupted_exit_code();
            fprintf(stderr, "render: interrupted (%s): writing the %d spp completed\n",
                    g_signal == SIGTERM ? "SIGTERM" : g_signal == SIGHUP ? "SIGHUP" : "SIGINT", st.spp_done);
        }
        if (st.spp_done > 0 || c.resume) {
            int wrc = write_outputs(&c, film, 1, err, sizeof(err));
            if (wrc) { fprintf(stderr, "render: %s\n", err); rc = wrc; }
        } else if (g_signal) {
            fprintf(stderr, "render: no pass completed: nothing written\n");
        }
        if (prof) {
            if (c.profile) gj_profile_print(prof, stdout);
            if (c.profile_json && gj_profile_write_json(prof, c.profile_json, err, sizeof(err))) {
                fprintf(stderr, "render: %s\n", err);
                if (!rc) rc = GJ_EXIT_OUTPUT;
            }
        }
    }
    free(prof);
    gj_metadata_free(&metadata);
    free(meta);
    gj_spectral_film_destroy(c.spectral_film);
    gj_aov_film_destroy(c.aov_film);
    free(c.aov_names);
    gj_film_destroy(film);
    gj_cli_close_devices(devices, ndev);
    gj_scene_free(&scene);
    return rc;
}
