/* GJM benchmark (not a test): exp(i l Gamma) per second on the device, closed form
 * (kernels/optics/gjm.h) vs scaling and squaring with Pade (kernels/optics/gjm_pade.h),
 * in float and double, with each method's accuracy on the reference cases (worst
 * err/tolerance ratio) and the cold / warm program build times.
 *
 *   build/bench/bench_gjm [--device N|NAME] [--items N] [--cases FILE]
 *
 * Workloads: "reference" tiles the 296 reference cases (l||A|| up to 1e4, l|g| up to
 * 8.5e5); "renderer-like" draws random passive media with l||Gamma||_F log-uniform in
 * [1e-2, 1e2] (typical path segments; the distribution of the property tests). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cl_runtime.h"
#include "gjm_cases.h"
#include "gjm_eval.h"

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

static double worst_ratio(gj_cl *cl, cl_program prog, int dbl, const char *kernel, const gjm_case_file *f,
                          const char **worst_id)
{
    size_t n = (size_t)f->n;
    double *in = calloc(18 * n, sizeof *in), *l = calloc(n, sizeof *l), *x = calloc(18 * n, sizeof *x);
    char err[1024];
    for (size_t i = 0; i < n; ++i) {
        memcpy(in + 18 * i, f->cases[i].coefs, 18 * sizeof(double));
        l[i] = f->cases[i].l;
    }
    double worst = -1;
    if (gjm_eval_run(cl, prog, dbl, kernel, in, l, x, n, NULL, err, sizeof err)) {
        fprintf(stderr, "bench_gjm: %s\n", err);
        exit(1);
    }
    for (size_t i = 0; i < n; ++i) {
        double r = gjm_case_err((const double(*)[2])(x + 18 * i), f->cases[i].x_ref) /
                   gjm_case_tolerance(dbl, f->cases[i].cond_scale);
        if (!(r <= worst)) {
            worst = r;
            *worst_id = f->cases[i].id;
        }
    }
    free(in);
    free(l);
    free(x);
    return worst;
}

/* best of `reps` runs, in exponentials per second: wall[0] from the kernel's device
 * (wall-clock) time, cpu[0] per second of process CPU time (all PoCL threads), the
 * steadier figure on a machine shared with other work */
static void rate(gj_cl *cl, cl_program prog, int dbl, const char *kernel, const double *in, const double *l,
                 double *x, size_t n, int reps, double *wall, double *cpu)
{
    char err[1024];
    for (int r = 0; r < reps; ++r) {
        double ms = 0, cpu_ms = 0;
        if (gjm_eval_run_cpu(cl, prog, dbl, kernel, in, l, x, n, &ms, &cpu_ms, err, sizeof err)) {
            fprintf(stderr, "bench_gjm: %s\n", err);
            exit(1);
        }
        *wall = fmax(*wall, n / (ms * 1e-3));
        *cpu = fmax(*cpu, n / (fmax(cpu_ms, 1e-3) * 1e-3));
    }
}

int main(int argc, char **argv)
{
    const char *device = NULL, *cases_path = GJPT_SOURCE_DIR "/tests/data/gjm/cases.json";
    size_t items = 1 << 18;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--device") && i + 1 < argc)
            device = argv[++i];
        else if (!strcmp(argv[i], "--items") && i + 1 < argc)
            items = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--cases") && i + 1 < argc)
            cases_path = argv[++i];
        else {
            fprintf(stderr, "usage: bench_gjm [--device N|NAME] [--items N] [--cases FILE]\n");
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
    gj_cl cl;
    if (gj_cl_open(&cl, device, err, sizeof err)) {
        fprintf(stderr, "bench_gjm: %s\n", err);
        return 1;
    }
    gjm_case_file f;
    if (gjm_cases_load(cases_path, &f, err, sizeof err)) {
        fprintf(stderr, "bench_gjm: %s\n", err);
        return 1;
    }
    printf("device: %s (%s, %s)\n", cl.device_name, cl.platform_name, cl.device_version);

    cl_program prog[2] = {NULL, NULL};
    int nprec = cl.has_fp64 ? 2 : 1;
    for (int dbl = 0; dbl < nprec; ++dbl) {
        double t0 = now_s();
        if (gjm_eval_build(&cl, dbl, &prog[dbl], err, sizeof err)) {
            fprintf(stderr, "bench_gjm: %s\n", err);
            return 1;
        }
        double cold = now_s() - t0;
        gj_build_stats s0 = gj_cl_build_stats();
        clReleaseProgram(prog[dbl]);
        t0 = now_s();
        if (gjm_eval_build(&cl, dbl, &prog[dbl], err, sizeof err)) {
            fprintf(stderr, "bench_gjm: %s\n", err);
            return 1;
        }
        double warm = now_s() - t0;
        gj_build_stats s1 = gj_cl_build_stats();
        printf("program build (%s): cold %.3f s, warm %.3f s (%s; target < 0.2 s)\n", dbl ? "double" : "float",
               cold, warm, s1.cache_hits > s0.cache_hits ? "cache hit" : "NO cache hit");
    }

    /* workloads */
    size_t n = items;
    double *in_ref = malloc(18 * n * sizeof(double)), *l_ref = malloc(n * sizeof(double));
    double *in_mod = malloc(18 * n * sizeof(double)), *l_mod = malloc(n * sizeof(double));
    double *x = malloc(18 * n * sizeof(double));
    if (!in_ref || !l_ref || !in_mod || !l_mod || !x) {
        fprintf(stderr, "bench_gjm: out of memory\n");
        return 1;
    }
    for (size_t i = 0; i < n; ++i) {
        const gjm_case *c = &f.cases[i % (size_t)f.n];
        memcpy(in_ref + 18 * i, c->coefs, 18 * sizeof(double));
        l_ref[i] = c->l;
        double *m = in_mod + 18 * i, s = 0;
        for (int k = 2; k < 18; ++k)
            m[k] = (double)(float)((k & 1 ? 0.1 : 1.0) * (2 * urand() - 1));
        m[0] = (double)(float)(1 + 1.5 * urand());
        m[1] = 1.0; /* kappa >= ||Im A||: passive */
        for (int k = 2; k < 18; ++k)
            s += m[k] * m[k];
        l_mod[i] = (double)(float)(pow(10.0, -2 + 4 * urand()) / sqrt(s + m[0] * m[0]));
    }

    printf("\n%-7s %-7s %-14s %11s %11s %9s %9s %s\n", "real", "method", "workload", "exp/s", "exp/cpu-s",
           "vs pade", "(cpu)", "worst ratio");
    const char *kern[2] = {"gjm_eval_closed", "gjm_eval_pade"}, *kname[2] = {"closed", "pade"};
    const char *wname[2] = {"reference", "renderer-like"};
    /* [precision][workload][method] */
    double wall[2][2][2] = {{{0}}}, cpu[2][2][2] = {{{0}}}, worst[2][2] = {{0}};
    for (int dbl = 0; dbl < nprec; ++dbl) {
        for (int w = 0; w < 2; ++w) {
            const double *in = w ? in_mod : in_ref, *l = w ? l_mod : l_ref;
            /* alternate the two methods and keep each one's best: the machine is shared */
            for (int rep = 0; rep < 5; ++rep)
                for (int m = 0; m < 2; ++m)
                    rate(&cl, prog[dbl], dbl, kern[m], in, l, x, n, 1, &wall[dbl][w][m], &cpu[dbl][w][m]);
            for (int m = 0; m < 2; ++m) {
                const char *id = "-";
                worst[dbl][m] = worst_ratio(&cl, prog[dbl], dbl, kern[m], &f, &id);
                printf("%-7s %-7s %-14s %11.4g %11.4g %9.2f %9.2f %8.3g (%s)\n", dbl ? "double" : "float",
                       kname[m], wname[w], wall[dbl][w][m], cpu[dbl][w][m], wall[dbl][w][m] / wall[dbl][w][1],
                       cpu[dbl][w][m] / cpu[dbl][w][1], worst[dbl][m], id);
            }
        }
    }
    printf("\nworst ratio: max over the %d reference cases of err / tolerance (<= 1 is within)\n", f.n);
    if (nprec == 2 && worst[0][0] <= 1 && worst[0][1] > 1 && worst[1][1] <= 1) {
        /* float Pade misses the float tolerance: the cheapest scaling and squaring that meets
         * it on every case is the double one */
        for (int w = 0; w < 2; ++w)
            printf("equal accuracy, %s: closed form (float) vs Pade (double, the cheapest Pade within the "
                   "float tolerance): %.2fx wall, %.2fx cpu\n",
                   wname[w], wall[0][w][0] / wall[1][w][1], cpu[0][w][0] / cpu[1][w][1]);
    }
    if (nprec == 2 && worst[1][0] <= 1)
        for (int w = 0; w < 2; ++w)
            printf("double closed form vs double Pade, %s: %.2fx wall, %.2fx cpu\n", wname[w],
                   wall[1][w][0] / wall[1][w][1], cpu[1][w][0] / cpu[1][w][1]);
    printf("targets: closed form >= 3x the Pade rate at equal or better accuracy; warm build < 0.2 s\n");

    for (int dbl = 0; dbl < nprec; ++dbl)
        clReleaseProgram(prog[dbl]);
    gjm_cases_free(&f);
    gj_cl_close(&cl);
    free(in_ref);
    free(l_ref);
    free(in_mod);
    free(l_mod);
    free(x);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", cache);
    return system(cmd) == 0 ? 0 : 1;
}
