/* Traversal benchmark: traces the ray files of the traversal kit
 * (shared/bench/traversal, GJRAYS01) through our BVH on the OpenCL device,
 * closest and any hit, one work-item per ray (tests/kernels/bvh_bench.cl), and
 * prints one JSON line per query in the spirit of the kit's embree_rays.py.
 * --hits writes the closest hits as GJHITS01 (global triangle order) for the
 * kit's check_hits.py. bench/run_traversal.sh runs the whole comparison.
 *
 *   bench_traversal --tris scene.tris --rays rays.bin [--query closest|any|both]
 *                   [--repeat 5] [--hits hits.bin] [--device SPEC] [--local N]
 *                   [--bins N] [--max-leaf N] [--ct X] [--group-cost X (0: per triangle)]
 *                   [--greedy-collapse 0|1]
 *                   [--label TEXT]
 * scene.tris: "GJTRIS01", uint32 count, uint32 0, count x 9 float32
 * (bench/traversal_triangles.py writes it from a glTF in the kit's order). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <sys/resource.h>

#include "geometry/bvh.h"
#include "cl/runtime.h"

static void die(const char *msg)
{
    fprintf(stderr, "bench_traversal: %s\n", msg);
    exit(1);
}

static void *read_all(const char *path, size_t *size)
{
    void *p = gj_read_file(path, size);
    if (!p) {
        fprintf(stderr, "bench_traversal: cannot read %s\n", path);
        exit(1);
    }
    return p;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void check(cl_int st, const char *what)
{
    if (st != CL_SUCCESS) {
        fprintf(stderr, "bench_traversal: %s: %s\n", what, gj_cl_error_name(st));
        exit(1);
    }
}

/* CPU seconds used by this process (all threads): robust to other load on the
 * machine, so it is the figure to tune with. */
static double cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

static double loadavg1(void)
{
    double l = -1.0;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1) l = -1.0;
        fclose(f);
    }
    return l;
}

/* One timed query: a warm-up pass, then `repeat` passes; kernel times from
 * events; *cpu = CPU seconds of the timed passes. */
static void run_query(gj_cl *cl, cl_kernel k, size_t n, size_t local, int repeat, double *ms_sorted, double *cpu)
{
    double c0 = 0.0;
    size_t gsz = n, lsz = local;
    if (local) gsz = (n + local - 1) / local * local;
    for (int p = -1; p < repeat; p++) {
        if (p == 0) c0 = cpu_s();
        cl_event ev;
        check(clEnqueueNDRangeKernel(cl->queue, k, 1, NULL, &gsz, local ? &lsz : NULL, 0, NULL, &ev),
              "clEnqueueNDRangeKernel");
        check(clWaitForEvents(1, &ev), "clWaitForEvents");
        if (p >= 0) ms_sorted[p] = gj_cl_event_ms(ev);
        clReleaseEvent(ev);
    }
    *cpu = cpu_s() - c0;
    qsort(ms_sorted, (size_t)repeat, sizeof *ms_sorted, cmp_double);
}

int main(int argc, char **argv)
{
    const char *tris_path = NULL, *rays_path = NULL, *hits_path = NULL, *device = NULL, *query = "both";
    const char *label = "";
    int repeat = 5;
    size_t local = 0;
    gj_bvh_options bo = {16, 4, 2.0f, 0.0f};
    int greedy = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v) die("every option takes a value (see the header of bench/bench_traversal.c)");
        if (!strcmp(a, "--tris")) tris_path = v;
        else if (!strcmp(a, "--rays")) rays_path = v;
        else if (!strcmp(a, "--hits")) hits_path = v;
        else if (!strcmp(a, "--device")) device = v;
        else if (!strcmp(a, "--query")) query = v;
        else if (!strcmp(a, "--label")) label = v;
        else if (!strcmp(a, "--repeat")) repeat = atoi(v);
        else if (!strcmp(a, "--local")) local = (size_t)atoi(v);
        else if (!strcmp(a, "--bins")) bo.bins = atoi(v);
        else if (!strcmp(a, "--max-leaf")) bo.max_leaf = atoi(v);
        else if (!strcmp(a, "--ct")) bo.traversal_cost = (float)atof(v);
        else if (!strcmp(a, "--group-cost")) bo.group_cost = (float)atof(v);
        else if (!strcmp(a, "--greedy-collapse")) greedy = atoi(v);
        else { fprintf(stderr, "bench_traversal: unknown option %s\n", a); return 1; }
        i++;
    }
    if (!tris_path || !rays_path) die("need --tris and --rays");
    if (repeat < 1 || repeat > 100) die("--repeat must be 1..100");
    int do_closest = !strcmp(query, "closest") || !strcmp(query, "both");
    int do_any = !strcmp(query, "any") || !strcmp(query, "both");
    if (!do_closest && !do_any) die("--query must be closest, any or both");

    /* triangles */
    size_t tsize;
    unsigned char *tfile = read_all(tris_path, &tsize);
    uint32_t ntris;
    if (tsize < 16 || memcmp(tfile, "GJTRIS01", 8)) die("triangle file: bad magic (want GJTRIS01)");
    memcpy(&ntris, tfile + 8, 4);
    if (tsize != 16 + (size_t)ntris * 36) die("triangle file: size does not match its count");
    const float *verts = (const float *)(tfile + 16);

    /* rays */
    size_t rsize;
    unsigned char *rfile = read_all(rays_path, &rsize);
    uint32_t nrays, kind;
    uint64_t seed;
    if (rsize < 32 || memcmp(rfile, "GJRAYS01", 8)) die("ray file: bad magic (want GJRAYS01)");
    memcpy(&nrays, rfile + 8, 4);
    memcpy(&kind, rfile + 12, 4);
    memcpy(&seed, rfile + 16, 8);
    if (rsize != 32 + (size_t)nrays * 32) die("ray file: size does not match its count");
    if (nrays == 0) die("ray file: no rays");

    gj_bvh bvh;
    char err[512];
    if ((greedy ? gj_bvh_build_greedy : gj_bvh_build)(verts, ntris, &bo, &bvh, err, sizeof err)) die(err);
    size_t trav_bytes = gj_bvh_traversal_float4s(&bvh) * 16;
    float *trav = malloc(trav_bytes);
    if (!trav) die("out of memory");
    gj_bvh_pack_traversal(&bvh, verts, trav);

    gj_settings settings;
    gj_settings_from_env(&settings);
    gj_settings_set_device(&settings, device);
    gj_cl cl;
    if (gj_cl_open(&cl, &settings, err, sizeof err)) die(err);
    cl_program prog;
    char path[GJ_SETTINGS_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/tests/kernels/bvh_bench.cl", cl.settings.source_dir);
    if (gj_cl_build_program(&cl, path, "", &prog, err, sizeof err)) die(err);
    cl_int st;
    cl_mem dtrav = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, trav_bytes, trav, &st);
    check(st, "traversal buffer");
    size_t gpad = local ? (nrays + local - 1) / local * local : nrays;
    /* padded rays (a padding ray has tmax = 0 and hits nothing) */
    float *rays = calloc(gpad, 32);
    if (!rays) die("out of memory");
    memcpy(rays, rfile + 32, (size_t)nrays * 32);
    cl_mem drays = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, gpad * 32, rays, &st);
    check(st, "ray buffer");
    cl_mem dhits = clCreateBuffer(cl.context, CL_MEM_WRITE_ONLY, gpad * 8, NULL, &st);
    check(st, "hit buffer");
    cl_mem docc = clCreateBuffer(cl.context, CL_MEM_WRITE_ONLY, gpad, NULL, &st);
    check(st, "occlusion buffer");

    const char *threads = getenv("POCL_MAX_PTHREAD_COUNT");
    double load_before = loadavg1();
    double *ms = malloc((size_t)repeat * sizeof *ms);
    for (int q = 0; q < 2; q++) {
        if ((q == 0 && !do_closest) || (q == 1 && !do_any)) continue;
        cl_kernel k = clCreateKernel(prog, q == 0 ? "trace_closest" : "trace_any", &st);
        check(st, "clCreateKernel");
        float extent = gj_bvh_root_extent(&bvh); /* as a render's frame passes it */
        clSetKernelArg(k, 0, sizeof(cl_mem), &dtrav);
        clSetKernelArg(k, 1, sizeof(float), &extent);
        clSetKernelArg(k, 2, sizeof(cl_mem), &drays);
        clSetKernelArg(k, 3, sizeof(cl_mem), q == 0 ? &dhits : &docc);
        double w0 = now_s();
        double cpu;
        run_query(&cl, k, nrays, local, repeat, ms, &cpu);
        double wall = now_s() - w0;
        size_t nhit = 0;
        if (q == 0) {
            float (*h)[2] = malloc(gpad * 8);
            check(clEnqueueReadBuffer(cl.queue, dhits, CL_TRUE, 0, gpad * 8, h, 0, NULL, NULL), "read hits");
            FILE *f = hits_path ? fopen(hits_path, "wb") : NULL;
            if (hits_path && !f) { fprintf(stderr, "bench_traversal: cannot write %s\n", hits_path); return 1; }
            if (f) {
                uint32_t hdr32[2] = {nrays, kind}, tail[2] = {ntris, 0};
                fwrite("GJHITS01", 1, 8, f);
                fwrite(hdr32, 4, 2, f);
                fwrite(&seed, 8, 1, f);
                fwrite(tail, 4, 2, f);
            }
            for (size_t i = 0; i < nrays; i++) {
                int32_t leaf;
                memcpy(&leaf, &h[i][1], 4);
                float t = leaf >= 0 ? h[i][0] : INFINITY;
                uint32_t tri = leaf >= 0 ? bvh.prim_order[leaf] : 0xFFFFFFFFu;
                nhit += leaf >= 0;
                if (f) { fwrite(&t, 4, 1, f); fwrite(&tri, 4, 1, f); }
            }
            if (f) fclose(f);
            free(h);
        } else {
            unsigned char *o = malloc(gpad);
            check(clEnqueueReadBuffer(cl.queue, docc, CL_TRUE, 0, gpad, o, 0, NULL, NULL), "read occlusion");
            for (size_t i = 0; i < nrays; i++) nhit += o[i] != 0;
            free(o);
        }
        double med = repeat % 2 ? ms[repeat / 2] : 0.5 * (ms[repeat / 2 - 1] + ms[repeat / 2]);
        printf("{\"bench\": \"gjpt\", \"label\": \"%s\", \"triangles\": %u, \"rays\": %u, \"ray_kind\": %u, "
               "\"query\": \"%s\", \"threads\": \"%s\", \"device\": \"%s\", \"local_size\": %zu, "
               "\"mrays_per_s_median\": %.3f, \"mrays_per_s_min\": %.3f, \"mrays_per_s_max\": %.3f, "
               "\"mrays_per_cpu_s\": %.3f, "
               "\"hit_fraction\": %.4f, \"build_s\": %.3f, \"bytes_per_triangle\": %.1f, "
               "\"bytes_per_triangle_nodes_tris\": %.1f, \"nodes\": %zu, "
               "\"leaves\": %zu, \"max_depth\": %d, \"bins\": %d, \"max_leaf\": %d, \"group_cost\": %.2f, \"repeat\": %d, "
               "\"wall_s_all_passes\": %.3f, \"loadavg_before\": %.2f}\n",
               label, ntris, nrays, kind, q == 0 ? "closest" : "any", threads ? threads : "all",
               cl.device_name, local, nrays / (med * 1e3), nrays / (ms[repeat - 1] * 1e3), nrays / (ms[0] * 1e3),
               (double)nrays * repeat / (cpu * 1e6),
               (double)nhit / nrays, bvh.build_ms * 1e-3, ntris ? (double)trav_bytes / ntris : 0.0,
               gj_bvh_bytes_per_triangle(&bvh), bvh.num_nodes,
               gj_bvh_num_leaves(&bvh), bvh.max_depth, bo.bins, bo.max_leaf,
               bo.group_cost > 0.0f ? bo.group_cost : 0.0f, repeat, wall, load_before);
        fflush(stdout);
        clReleaseKernel(k);
    }
    free(ms);
    clReleaseMemObject(dtrav);
    clReleaseMemObject(drays);
    clReleaseMemObject(dhits);
    clReleaseMemObject(docc);
    clReleaseProgram(prog);
    gj_cl_close(&cl);
    gj_bvh_free(&bvh);
    free(trav);
    free(rays);
    free(rfile);
    free(tfile);
    return 0;
}
