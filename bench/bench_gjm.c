/* GJM benchmark (not a test): exp(i l Gamma) per second on the device, closed form
 * (kernels/optics/gjm.h) vs scaling and squaring with Pade (kernels/optics/gjm_pade.h),
 * in float and double, one case per work-item (scalar: the headers at GJ_LANES = 1) and on
 * 8, 16 and 32 SIMD lanes per work-item (the same headers at GJ_LANES = 8, 16, 32), with
 * each variant's accuracy on the reference
 * cases (worst err/tolerance ratio), the equal-accuracy comparisons, the Pade peer's
 * lockstep cost and the cold / warm program build times.
 *
 *   build/bench/bench_gjm [--device N|NAME] [--items N] [--cases FILE] [--scalar-only] [--cost-split]
 *
 * --scalar-only: the one-case kernels alone (no lane programs: on a GPU a warp is the SIMD
 * group, and the lane programs' cold builds are long).
 *
 * --cost-split: instead of the full table, what each part of the float closed form on 16
 * lanes costs (variants with parts removed, GJM_LANES_COST_SPLIT in gjm.h: wrong
 * results, timing only) against the double Pade peer on 8 lanes, and the ratios each
 * variant would reach: the bound on what any faster eigenvalue solve could give.
 *
 * Workloads: "reference" tiles the 296 reference cases (l||A|| up to 1e4, l|g| up to
 * 8.5e5); "renderer-like" draws random passive media with l||Gamma||_F log-uniform in
 * [1e-2, 1e2] (typical path segments; the distribution of the property tests);
 * "renderer-sorted": the same media sorted by ||M||_1 (neighbouring lanes alike). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cl/runtime.h"
#include "tools/gjm/cases.h"
#include "tools/gjm/eval.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static uint64_t rng = 99;
static double urand(void)
{
    uint64_t z = (rng += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

/* One kernel variant: method, cases per work-item (1: the scalar kernels) */
typedef struct {
    const char *method, *kernel;
    int lanes;
} variant;
static const variant variants[] = {
    {"closed", "gjm_eval_closed", 1},        {"pade", "gjm_eval_pade", 1},
    {"closed", "gjm_eval_closed_lanes", 8},  {"pade", "gjm_eval_pade_lanes", 8},
    {"closed", "gjm_eval_closed_lanes", 16}, {"pade", "gjm_eval_pade_lanes", 16},
    {"closed", "gjm_eval_closed_lanes", 32}, {"pade", "gjm_eval_pade_lanes", 32},
};
enum { NWIDTH = 3 }; /* lane programs: 8, 16, 32 lanes */
static int width_index(int lanes) { return lanes == 8 ? 0 : lanes == 32 ? 2 : 1; }
enum { NVAR = sizeof variants / sizeof variants[0] };

/* worst err / tolerance over the reference cases: *own against the variant's precision's
 * tolerance, the return value against the float tolerance (for "equal accuracy") */
static double worst_ratio(gj_cl *cl, cl_program prog, int dbl, const variant *v, const gjm_case_file *f,
                          double *own, const char **worst_id)
{
    size_t n = (size_t)f->n;
    double *in = calloc(18 * n, sizeof *in), *l = calloc(n, sizeof *l), *x = calloc(18 * n, sizeof *x);
    char err[1024];
    for (size_t i = 0; i < n; ++i) {
        memcpy(in + 18 * i, f->cases[i].coefs, 18 * sizeof(double));
        l[i] = f->cases[i].l;
    }
    if (gjm_eval_run_lanes(cl, prog, dbl, v->kernel, v->lanes, in, l, x, n, NULL, NULL, err, sizeof err)) {
        fprintf(stderr, "bench_gjm: %s\n", err);
        exit(1);
    }
    double worst = -1, worst_f = -1;
    for (size_t i = 0; i < n; ++i) {
        double e = gjm_case_err((const double(*)[2])(x + 18 * i), f->cases[i].x_ref);
        double r = e / gjm_case_tolerance(dbl, f->cases[i].cond_scale);
        double rf = e / gjm_case_tolerance(0, f->cases[i].cond_scale);
        if (!(r <= worst)) {
            worst = r;
            *worst_id = f->cases[i].id;
        }
        if (!(rf <= worst_f))
            worst_f = rf;
    }
    free(in);
    free(l);
    free(x);
    *own = worst;
    return worst_f;
}

/* best of `reps` runs, in exponentials per second: wall from the kernel's device
 * (wall-clock) time, cpu per second of process CPU time (all PoCL threads), the
 * steadier figure on a machine shared with other work */
static void rate(gj_cl *cl, cl_program prog, int dbl, const variant *v, const double *in, const double *l,
                 double *x, size_t n, double *wall, double *cpu)
{
    char err[1024];
    double ms = 0, cpu_ms = 0;
    if (gjm_eval_run_lanes(cl, prog, dbl, v->kernel, v->lanes, in, l, x, n, &ms, &cpu_ms, err, sizeof err)) {
        fprintf(stderr, "bench_gjm: %s\n", err);
        exit(1);
    }
    *wall = fmax(*wall, n / (ms * 1e-3));
    *cpu = fmax(*cpu, n / (fmax(cpu_ms, 1e-3) * 1e-3));
}

/* ||M||_1 of M = i l A - l Im(g) I, the matrix the Pade peer exponentiates */
static double pade_norm(const double *coefs, double l)
{
    double gm[9][2];
    gjm_case_gamma((const double(*)[2])coefs, gm);
    double best = 0;
    for (int j = 0; j < 3; ++j) {
        double s = 0;
        for (int i = 0; i < 3; ++i) {
            double re = gm[3 * i + j][0], im = gm[3 * i + j][1];
            if (i == j)
                re -= coefs[0], im -= coefs[1];
            /* i l (re + i im) = -l im + i l re; diagonal: - l Im g */
            double mre = -l * im - (i == j ? l * coefs[1] : 0), mim = l * re;
            s += hypot(mre, mim);
        }
        best = fmax(best, s);
    }
    return best;
}

/* Higham's choice for one matrix (gjm_pade.h): squarings s, the degree in *deg */
static int pade_squarings(double nrm, int dbl, int *deg)
{
    static const double tf[] = {4.258730016922831e-1, 1.880152677804762, 3.925724783138660};
    static const double td[] = {1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1,
                                2.097847961257068, 5.371920351148152};
    static const int mf[] = {3, 5, 7}, md[] = {3, 5, 7, 9, 13};
    const double *t = dbl ? td : tf;
    const int *m = dbl ? md : mf;
    int nt = dbl ? 5 : 3;
    for (int k = 0; k < nt - 1; ++k)
        if (nrm <= t[k]) {
            *deg = m[k];
            return 0;
        }
    *deg = m[nt - 1];
    return nrm > t[nt - 1] ? (int)ceil(log2(nrm / t[nt - 1])) : 0;
}

static int cmp_key(const void *a, const void *b)
{
    double x = ((const double *)a)[0], y = ((const double *)b)[0];
    return (x > y) - (x < y);
}

/* --cost-split: the float closed form on 16 lanes with parts removed (GJM_LANES_COST_SPLIT,
 * gjm.h; wrong results, timing only) against the double Pade peer on 8 lanes (the
 * cheapest scaling and squaring within the float tolerance), best of 9 alternated runs. */
static int cost_split(gj_cl *cl, const gjm_case_file *f, double **in_w, double **l_w, const char **wname, int nw,
                      size_t n)
{
    enum { NSPLIT = 4 };
    static const char *what[NSPLIT + 1] = {
        "closed form (float-float eigenvalues: within the tolerance)",
        "eigenvalues in plain real, no float-float (misses the tolerance)",
        "no eigenvalue solve (the diagonal of A)",
        "no eigenvalue solve, no divided differences (load, assembly, store)",
        "Pade peer, double, 8 lanes",
    };
    static const variant closed16 = {"closed", "gjm_eval_closed_lanes", 16};
    static const variant pade8 = {"pade", "gjm_eval_pade_lanes", 8};
    if (!cl->has_fp64) {
        fprintf(stderr, "bench_gjm: --cost-split needs a device with fp64 (the double Pade peer)\n");
        return 1;
    }
    cl_program prog[NSPLIT + 1];
    char err[1024], opts[64];
    for (int k = 0; k <= NSPLIT; ++k) {
        snprintf(opts, sizeof opts, "-DGJM_LANES_COST_SPLIT=%d", k < NSPLIT ? k : 0);
        if (gjm_eval_build_options(cl, k == NSPLIT, k < NSPLIT ? 16 : 8, opts, &prog[k], err, sizeof err)) {
            fprintf(stderr, "bench_gjm: %s\n", err);
            return 1;
        }
    }
    double *x = malloc(18 * n * sizeof(double));
    if (!x) {
        fprintf(stderr, "bench_gjm: out of memory\n");
        return 1;
    }
    double worst_f[NSPLIT + 1], own;
    const char *id;
    for (int k = 0; k <= NSPLIT; ++k)
        worst_f[k] = worst_ratio(cl, prog[k], k == NSPLIT, k < NSPLIT ? &closed16 : &pade8, f, &own, &id);
    printf("\ncost split: float closed form on 16 lanes, parts removed, against the double Pade peer on 8 lanes\n");
    printf("(exp per CPU-second, best of 9 alternated runs; ns = 1e9 / rate; worst = err / float tolerance)\n");
    for (int w = 0; w < nw; ++w) {
        double wall[NSPLIT + 1] = {0}, cpu[NSPLIT + 1] = {0};
        for (int rep = 0; rep < 9; ++rep)
            for (int k = 0; k <= NSPLIT; ++k)
                rate(cl, prog[k], k == NSPLIT, k < NSPLIT ? &closed16 : &pade8, in_w[w], l_w[w], x, n, &wall[k],
                     &cpu[k]);
        printf("\n%s:\n", wname[w]);
        for (int k = 0; k <= NSPLIT; ++k)
            printf("  %-68s %10.4g exp/cpu-s %6.1f ns  vs pade %5.2fx  worst %.3g\n", what[k], cpu[k], 1e9 / cpu[k],
                   cpu[k] / cpu[NSPLIT], worst_f[k]);
        printf("  parts (ns per exp): float-float of the eigenvalue solve %.1f, plain eigenvalue solve %.1f, "
               "divided differences %.1f, load + assembly + store %.1f\n",
               1e9 / cpu[0] - 1e9 / cpu[1], 1e9 / cpu[1] - 1e9 / cpu[2], 1e9 / cpu[2] - 1e9 / cpu[3], 1e9 / cpu[3]);
        printf("  3x the peer needs %.1f ns per exp\n", 1e9 / (3 * cpu[NSPLIT]));
    }
    free(x);
    for (int k = 0; k <= NSPLIT; ++k)
        clReleaseProgram(prog[k]);
    return 0;
}

/* Builds the program with `lanes` lanes (0: the one-case kernels alone) twice, cold then
 * from the binary cache, and prints both times. A failed build (a compiler that refuses a
 * lane width, e.g. 32-wide vectors) is reported and leaves *prog NULL; returns 1 then. */
static int build_timed(gj_cl *cl, int dbl, int lanes, cl_program *prog)
{
    char err[1024], what[64];
    if (lanes)
        snprintf(what, sizeof what, "GJ_LANES=%d", lanes);
    else
        snprintf(what, sizeof what, "one-case kernels only");
    double t[3];
    gj_build_stats st[3];
    for (int k = 0; k < 2; ++k) {
        if (k)
            clReleaseProgram(*prog);
        t[k] = now_s();
        st[k] = gj_cl_build_stats();
        int bad = lanes ? gjm_eval_build_lanes(cl, dbl, lanes, prog, err, sizeof err)
                        : gjm_eval_build_scalar(cl, dbl, prog, err, sizeof err);
        if (bad) {
            char *nl = strchr(err, '\n');
            if (nl)
                *nl = 0;
            printf("program build (%s, %s): FAILED, its rows left out (%s)\n", dbl ? "double" : "float", what, err);
            *prog = NULL;
            return 1;
        }
    }
    t[2] = now_s();
    st[2] = gj_cl_build_stats();
    printf("program build (%s, %s): %s %.3f s, warm %.3f s (%s; target < 0.2 s)\n", dbl ? "double" : "float", what,
           st[1].cache_hits > st[0].cache_hits ? "cached" : "cold", t[1] - t[0], t[2] - t[1],
           st[2].cache_hits > st[1].cache_hits ? "cache hit" : "NO cache hit");
    return 0;
}

int main(int argc, char **argv)
{
    const char *device = NULL, *cases_path = GJPT_SOURCE_DIR "/tests/data/gjm/cases.json";
    size_t items = 1 << 18;
    int cost_split_only = 0, scalar_only = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--device") && i + 1 < argc)
            device = argv[++i];
        else if (!strcmp(argv[i], "--items") && i + 1 < argc)
            items = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--cases") && i + 1 < argc)
            cases_path = argv[++i];
        else if (!strcmp(argv[i], "--cost-split"))
            cost_split_only = 1;
        else if (!strcmp(argv[i], "--scalar-only"))
            scalar_only = 1;
        else {
            fprintf(stderr, "usage: bench_gjm [--device N|NAME] [--items N] [--cases FILE] [--scalar-only] [--cost-split]\n");
            return 2;
        }
    }
    /* cold builds: a fresh gjpt cache and no PoCL kernel cache (read at platform setup) */
    char cache[] = "/tmp/gjpt-bench-gjm-XXXXXX";
    if (!mkdtemp(cache)) {
        perror("mkdtemp");
        return 1;
    }
    setenv("GJPT_CACHE_DIR", cache, 1);
    setenv("POCL_KERNEL_CACHE", "0", 0);
    unsetenv("GJPT_NO_CACHE");

    char err[1024];
    gj_settings settings;
    gj_settings_from_env(&settings);
    gj_settings_set_device(&settings, device);
    gj_cl cl;
    if (gj_cl_open(&cl, &settings, err, sizeof err)) {
        fprintf(stderr, "bench_gjm: %s\n", err);
        return 1;
    }
    gjm_case_file f;
    if (gjm_cases_load(cases_path, &f, err, sizeof err)) {
        fprintf(stderr, "bench_gjm: %s\n", err);
        return 1;
    }
    printf("device: %s (%s, %s)\n", cl.device_name, cl.platform_name, cl.device_version);

    /* programs [precision][0: 8 lanes, 1: 16 lanes, 2: 32 lanes], and the one-case kernels
     * (width 1) */
    cl_program prog[2][NWIDTH] = {{NULL, NULL, NULL}, {NULL, NULL, NULL}};
    int nprec = cl.has_fp64 ? 2 : 1;
    cl_program prog_scalar[2] = {NULL, NULL};
    for (int dbl = 0; dbl < nprec && !cost_split_only; ++dbl) {
        for (int w = 0; w < NWIDTH && !scalar_only; ++w)
            build_timed(&cl, dbl, 8 << w, &prog[dbl][w]); /* NULL where it fails: rows left out */
        if (build_timed(&cl, dbl, 0, &prog_scalar[dbl]))
            return 1;
    }

    /* workloads: reference (tiled), renderer-like, renderer-like sorted by ||M||_1 (neighbouring
     * lanes alike: the lockstep-free reference point for the lane kernels) */
    enum { NW = 3 };
    size_t n = items;
    double *in_w[NW], *l_w[NW];
    for (int w = 0; w < NW; ++w) {
        in_w[w] = malloc(18 * n * sizeof(double));
        l_w[w] = malloc(n * sizeof(double));
    }
    double *x = malloc(18 * n * sizeof(double)), *key = malloc(2 * n * sizeof(double));
    if (!in_w[0] || !in_w[1] || !in_w[2] || !l_w[0] || !l_w[1] || !l_w[2] || !x || !key) {
        fprintf(stderr, "bench_gjm: out of memory\n");
        return 1;
    }
    for (size_t i = 0; i < n; ++i) {
        const gjm_case *c = &f.cases[i % (size_t)f.n];
        memcpy(in_w[0] + 18 * i, c->coefs, 18 * sizeof(double));
        l_w[0][i] = c->l;
        double *m = in_w[1] + 18 * i, s = 0;
        for (int k = 2; k < 18; ++k)
            m[k] = (double)(float)((k & 1 ? 0.1 : 1.0) * (2 * urand() - 1));
        m[0] = (double)(float)(1 + 1.5 * urand());
        m[1] = 1.0; /* kappa >= ||Im A||: passive */
        for (int k = 2; k < 18; ++k)
            s += m[k] * m[k];
        l_w[1][i] = (double)(float)(pow(10.0, -2 + 4 * urand()) / sqrt(s + m[0] * m[0]));
        key[2 * i] = pade_norm(m, l_w[1][i]);
        key[2 * i + 1] = (double)i;
    }
    qsort(key, n, 2 * sizeof(double), cmp_key);
    for (size_t i = 0; i < n; ++i) {
        size_t j = (size_t)key[2 * i + 1];
        memcpy(in_w[2] + 18 * i, in_w[1] + 18 * j, 18 * sizeof(double));
        l_w[2][i] = l_w[1][j];
    }
    const char *wname[NW] = {"reference", "renderer-like", "renderer-sorted"};
    int rc = 0;
    if (cost_split_only) {
        rc = cost_split(&cl, &f, in_w, l_w, wname, NW, n);
        goto done;
    }

    /* what lockstep costs the Pade peer: squarings per exponential, each lane's own vs the
     * largest of its group (the group's degree is the largest too) */
    printf("\nPade lockstep cost (Higham's s and degree per matrix, host-side from ||M||_1):\n");
    for (int dbl = 0; dbl < nprec; ++dbl)
        for (int w = 0; w < NW; ++w) {
            double own = 0, g[3] = {0, 0, 0}, up[3] = {0, 0, 0};
            for (int wl = 0; wl < 3; ++wl) {
                int L = 8 << wl;
                for (size_t b = 0; b < n; b += (size_t)L) {
                    int smax = 0, dmax = 0, dg[32], sg[32];
                    for (int j = 0; j < L && b + (size_t)j < n; ++j) {
                        sg[j] = pade_squarings(pade_norm(in_w[w] + 18 * (b + j), l_w[w][b + j]), dbl, &dg[j]);
                        smax = sg[j] > smax ? sg[j] : smax;
                        dmax = dg[j] > dmax ? dg[j] : dmax;
                    }
                    for (int j = 0; j < L && b + (size_t)j < n; ++j) {
                        if (wl == 0)
                            own += sg[j];
                        g[wl] += smax, up[wl] += dg[j] < dmax;
                    }
                }
            }
            printf("  %-6s %-15s squarings per exp: own %.2f, group of 8 %.2f, of 16 %.2f, of 32 %.2f; "
                   "raised degree: %.0f%% (8), %.0f%% (16), %.0f%% (32)\n",
                   dbl ? "double" : "float", wname[w], own / n, g[0] / n, g[1] / n, g[2] / n, 100 * up[0] / n,
                   100 * up[1] / n, 100 * up[2] / n);
        }

    printf("\n%-7s %-7s %5s %-16s %11s %11s %9s %11s %11s\n", "real", "method", "lanes", "workload", "exp/s",
           "exp/cpu-s", "vs pade", "worst", "worst (f32 tol)");
    /* [precision][workload][variant] */
    static double wall[2][NW][NVAR], cpu[2][NW][NVAR], worst[2][NVAR], worst_f[2][NVAR];
#define PROG_OF(dbl, v) (variants[v].lanes == 1 ? prog_scalar[dbl] : prog[dbl][width_index(variants[v].lanes)])
    const char *worst_id[2][NVAR];
    for (int dbl = 0; dbl < nprec; ++dbl)
        for (int v = 0; v < NVAR; ++v) {
            cl_program pv = PROG_OF(dbl, v);
            worst_f[dbl][v] = worst[dbl][v] = NAN;
            worst_id[dbl][v] = "not built";
            if (pv)
                worst_f[dbl][v] = worst_ratio(&cl, pv, dbl, &variants[v], &f, &worst[dbl][v], &worst_id[dbl][v]);
        }
    for (int dbl = 0; dbl < nprec; ++dbl)
        for (int w = 0; w < NW; ++w) {
            /* alternate the variants and keep each one's best: the machine is shared */
            for (int rep = 0; rep < 9; ++rep)
                for (int v = 0; v < NVAR; ++v)
                    if (PROG_OF(dbl, v))
                        rate(&cl, PROG_OF(dbl, v), dbl, &variants[v], in_w[w], l_w[w], x, n, &wall[dbl][w][v],
                             &cpu[dbl][w][v]);
            for (int v = 0; v < NVAR; ++v) {
                int peer = v | 1; /* the Pade variant of the same lanes */
                if (!PROG_OF(dbl, v))
                    continue;
                printf("%-7s %-7s %5d %-16s %11.4g %11.4g %9.2f %8.3g (%s) %8.3g\n", dbl ? "double" : "float",
                       variants[v].method, variants[v].lanes, wname[w], wall[dbl][w][v], cpu[dbl][w][v],
                       cpu[dbl][w][v] / cpu[dbl][w][peer], worst[dbl][v], worst_id[dbl][v], worst_f[dbl][v]);
            }
        }
    printf("\nvs pade: exp per CPU-s against the Pade peer of the same precision and lanes\n");
    printf("worst: max over the %d reference cases of err / tolerance of that precision (<= 1 is within);\n"
           "worst (f32 tol): against the float tolerance\n", f.n);

    /* equal accuracy: the fastest closed form and the fastest Pade within the float tolerance
     * on every reference case, among the lane variants, and among the scalar ones */
    int on_gpu = (cl.type & CL_DEVICE_TYPE_GPU) != 0;
    for (int lanes_rows = !scalar_only; lanes_rows >= 0; --lanes_rows)
        for (int w = 0; w < NW; ++w) {
            double best[2] = {0, 0};
            int bd[2] = {-1, -1}, bv[2] = {-1, -1};
            for (int dbl = 0; dbl < nprec; ++dbl)
                for (int v = 0; v < NVAR; ++v) {
                    int m = v & 1;
                    if ((variants[v].lanes > 1) != lanes_rows || !(worst_f[dbl][v] <= 1))
                        continue;
                    /* on a CPU device, exp per CPU-second (steady on a shared machine); on a
                     * GPU the host only waits, so the device's wall-clock rate */
                    double r = on_gpu ? wall[dbl][w][v] : cpu[dbl][w][v];
                    if (r > best[m])
                        best[m] = r, bd[m] = dbl, bv[m] = v;
                }
            if (bv[0] < 0 || bv[1] < 0) {
                printf("equal accuracy (%s, %s): no %s variant built and within the float tolerance\n",
                       lanes_rows ? "lanes" : "scalar", wname[w], bv[0] < 0 ? "closed" : "pade");
                continue;
            }
            printf("equal accuracy (%s), %s: closed %s x%d %.4g vs pade %s x%d %.4g %s: %.2fx "
                   "(wall %.2fx)\n",
                   lanes_rows ? "lanes" : "scalar", wname[w], bd[0] ? "double" : "float", variants[bv[0]].lanes,
                   best[0], bd[1] ? "double" : "float", variants[bv[1]].lanes, best[1],
                   on_gpu ? "exp/s" : "exp/cpu-s", best[0] / best[1], wall[bd[0]][w][bv[0]] / wall[bd[1]][w][bv[1]]);
        }
    printf("targets: closed form >= 3x the Pade rate at equal or better accuracy; warm build < 0.2 s\n");

done:
    for (int dbl = 0; dbl < nprec; ++dbl) {
        for (int w = 0; w < NWIDTH; ++w)
            if (prog[dbl][w])
                clReleaseProgram(prog[dbl][w]);
        if (prog_scalar[dbl])
            clReleaseProgram(prog_scalar[dbl]);
    }
    gjm_cases_free(&f);
    gj_cl_close(&cl);
    for (int w = 0; w < NW; ++w) {
        free(in_w[w]);
        free(l_w[w]);
    }
    free(x);
    free(key);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", cache);
    return system(cmd) == 0 ? rc : 1;
}
