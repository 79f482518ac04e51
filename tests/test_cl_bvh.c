/* BVH traversal kernels (kernels/geometry/bvh_traverse.h, triangle4.h,
 * triangle.h) on the OpenCL device, against brute force over all triangles
 * with the same watertight test (tests/kernels/bvh_test.cl):
 *  - closest hit equals brute force on random rays over an icosphere, a
 *    subdivided cube (axis-aligned faces, flat boxes) and a soup of thin and
 *    degenerate triangles, including axis-parallel directions;
 *  - any hit agrees with closest hit within random [tmin, tmax];
 *  - the same far from the origin (x1000 at 2e5) and tiny (x1e-4), and against
 *    a host double-precision reference where its answer is unambiguous;
 *  - rays aimed exactly at shared vertices and edges of closed meshes hit
 *    exactly one triangle, and the BVH reports that hit;
 *  - on all of these rays, closest and any hit are bit for bit those of the
 *    scalar traversal that the SIMD leaves replaced, and the SIMD leaf test
 *    (triangle4.h) agrees lane by lane with the scalar test (hit/miss, t, u, v
 *    bit for bit; padding lanes miss), at the ray's tmax and at a tmax that
 *    puts the nearest hit on the boundary of the t test. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "geometry/bvh.h"
#include "common/cl_fixture.h"
#include "cl/runtime.h"
#include "common/test_util.h"

static gj_cl cl;
static cl_program prog;
static cl_kernel k_closest, k_any, k_brute, k_scalar, k_lanes, k_extent;

static uint64_t rng_state = 12345;
static double rnd(void) { return gj_test_rnd(&rng_state); }

typedef struct mesh {
    float *v; /* 9 floats per triangle */
    size_t n, cap;
} mesh;

static void mesh_add(mesh *m, const float *a, const float *b, const float *c)
{
    if (m->n == m->cap) {
        m->cap = m->cap ? 2 * m->cap : 256;
        m->v = realloc(m->v, 9 * m->cap * sizeof(float));
        assert_non_null(m->v);
    }
    float *t = m->v + 9 * m->n++;
    memcpy(t, a, 3 * sizeof(float));
    memcpy(t + 3, b, 3 * sizeof(float));
    memcpy(t + 6, c, 3 * sizeof(float));
}

/* ---------------------------------------------------------------- meshes */

/* Icosphere: vertices shared bit for bit through an index table. */
typedef struct icos {
    float (*p)[3];
    int np;
    int (*f)[3];
    int nf;
} icos;

static int ico_midpoint(icos *s, int (*edges)[3], int *ne, int a, int b)
{
    int lo = a < b ? a : b, hi = a < b ? b : a;
    for (int i = 0; i < *ne; i++)
        if (edges[i][0] == lo && edges[i][1] == hi) return edges[i][2];
    double m[3], len = 0;
    for (int k = 0; k < 3; k++) { m[k] = 0.5 * ((double)s->p[a][k] + s->p[b][k]); len += m[k] * m[k]; }
    len = sqrt(len);
    for (int k = 0; k < 3; k++) s->p[s->np][k] = (float)(m[k] / len);
    edges[*ne][0] = lo; edges[*ne][1] = hi; edges[*ne][2] = s->np;
    (*ne)++;
    return s->np++;
}

static mesh icosphere(int level, icos *out)
{
    const double t = (1.0 + sqrt(5.0)) / 2.0;
    const double base[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const int faces[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                              {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                              {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    int maxf = 20 << (2 * level), maxp = 12 + 3 * maxf;
    icos s = {malloc((size_t)maxp * sizeof *s.p), 12, malloc((size_t)maxf * sizeof *s.f), 20};
    for (int i = 0; i < 12; i++) {
        double l = sqrt(base[i][0] * base[i][0] + base[i][1] * base[i][1] + base[i][2] * base[i][2]);
        for (int k = 0; k < 3; k++) s.p[i][k] = (float)(base[i][k] / l);
    }
    memcpy(s.f, faces, sizeof faces);
    int (*edges)[3] = malloc((size_t)3 * maxf * sizeof *edges);
    for (int l = 0; l < level; l++) {
        int (*nf)[3] = malloc((size_t)4 * s.nf * sizeof *nf);
        int ne = 0;
        for (int i = 0; i < s.nf; i++) {
            int a = s.f[i][0], b = s.f[i][1], c = s.f[i][2];
            int ab = ico_midpoint(&s, edges, &ne, a, b);
            int bc = ico_midpoint(&s, edges, &ne, b, c);
            int ca = ico_midpoint(&s, edges, &ne, c, a);
            int q[4][3] = {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}};
            memcpy(nf[4 * i], q, sizeof q);
        }
        memcpy(s.f, nf, (size_t)4 * s.nf * sizeof *nf);
        s.nf *= 4;
        free(nf);
    }
    free(edges);
    mesh m = {0};
    for (int i = 0; i < s.nf; i++) mesh_add(&m, s.p[s.f[i][0]], s.p[s.f[i][1]], s.p[s.f[i][2]]);
    *out = s;
    return m;
}

/* Cube [-1,1]^3, every face an n x n grid of quads split into two triangles; the
 * grid coordinates come from one table, so shared vertices are bit-identical. */
static mesh grid_cube(int n, float *g)
{
    for (int i = 0; i <= n; i++) g[i] = (float)(-1.0 + 2.0 * i / n);
    mesh m = {0};
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++)
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) {
                    float q[4][3];
                    int ii[4] = {i, i + 1, i + 1, i}, jj[4] = {j, j, j + 1, j + 1};
                    for (int c = 0; c < 4; c++) {
                        q[c][axis] = side ? 1.0f : -1.0f;
                        q[c][(axis + 1) % 3] = g[ii[c]];
                        q[c][(axis + 2) % 3] = g[jj[c]];
                    }
                    /* alternate the diagonal so vertices see 4- and 8-triangle fans */
                    if ((i + j) % 2) { mesh_add(&m, q[0], q[1], q[2]); mesh_add(&m, q[0], q[2], q[3]); }
                    else { mesh_add(&m, q[0], q[1], q[3]); mesh_add(&m, q[1], q[2], q[3]); }
                }
    return m;
}

/* Thin, tiny, huge and degenerate triangles around the unit cube. */
static mesh soup(size_t n)
{
    mesh m = {0};
    for (size_t i = 0; i < n; i++) {
        float a[3], b[3], c[3];
        double size = (i % 5 == 0) ? 1.0 : (i % 5 == 1 ? 1e-4 : 0.05);
        for (int k = 0; k < 3; k++) {
            a[k] = (float)(2 * rnd() - 1);
            b[k] = (float)(a[k] + size * (rnd() - 0.5));
            c[k] = (float)(a[k] + size * (rnd() - 0.5));
        }
        switch (i % 7) {
        case 0: for (int k = 0; k < 3; k++) c[k] = a[k] + 1e-6f * (b[k] - a[k]); break; /* sliver */
        case 1: for (int k = 0; k < 3; k++) c[k] = 0.5f * (a[k] + b[k]); break;          /* collinear */
        case 2: memcpy(b, a, sizeof a); memcpy(c, a, sizeof a); break;                  /* point */
        case 3: b[0] = a[0] + 3.0f; c[0] = a[0] + 3.0f; c[1] = a[1] + 1e-5f; break;      /* needle */
        case 4: c[2] = a[2]; b[2] = a[2]; break;                                        /* axis-aligned */
        default: break;
        }
        mesh_add(&m, a, b, c);
    }
    return m;
}

/* ---------------------------------------------------------------- device side */

typedef struct scene_dev {
    gj_bvh bvh;
    cl_mem trav;  /* traversal buffer: nodes and SIMD leaf groups (gj_bvh_pack_traversal) */
    cl_mem nodes; /* host-layout nodes, for the scalar reference traversal */
    cl_mem tris;
    size_t n;
    int first_group, num_groups; /* the groups in trav: float4 index, count */
} scene_dev;

static void scene_upload(const mesh *m, scene_dev *s)
{
    char err[256] = "";
    int rc = gj_bvh_build(m->v, m->n, NULL, &s->bvh, err, sizeof err);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    s->n = m->n;
    size_t tbytes = (m->n ? m->n : 1) * 4 * GJ_BVH_TRI_FLOAT4S * sizeof(float);
    float *packed = calloc(1, tbytes);
    gj_bvh_pack_triangles(&s->bvh, m->v, packed);
    cl_int st;
    s->nodes = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                              s->bvh.num_nodes * sizeof(gj_bvh_node), s->bvh.nodes, &st);
    assert_int_equal(st, CL_SUCCESS);
    s->tris = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, tbytes, packed, &st);
    assert_int_equal(st, CL_SUCCESS);
    free(packed);
    size_t nf4 = gj_bvh_traversal_float4s(&s->bvh);
    float *trav = malloc(nf4 * 16);
    assert_non_null(trav);
    gj_bvh_pack_traversal(&s->bvh, m->v, trav);
    s->trav = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, nf4 * 16, trav, &st);
    assert_int_equal(st, CL_SUCCESS);
    free(trav);
    s->first_group = (int)(s->bvh.num_nodes * sizeof(gj_bvh_node) / 16);
    s->num_groups = (int)((nf4 - (size_t)s->first_group) / GJ_BVH_TRI4_FLOAT4S);
    assert_int_equal((size_t)s->first_group + (size_t)s->num_groups * GJ_BVH_TRI4_FLOAT4S, nf4);
    assert_true((size_t)s->num_groups * 4 >= m->n);
}

static void scene_release(scene_dev *s)
{
    clReleaseMemObject(s->trav);
    clReleaseMemObject(s->nodes);
    clReleaseMemObject(s->tris);
    gj_bvh_free(&s->bvh);
}

typedef struct rays {
    float (*o)[4], (*d)[4]; /* (org, tmin), (dir, tmax) */
    size_t n, cap;
} rays;

static void ray_add(rays *r, const float *o, const float *d, float tmin, float tmax)
{
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 1024;
        r->o = realloc(r->o, r->cap * sizeof *r->o);
        r->d = realloc(r->d, r->cap * sizeof *r->d);
    }
    float *po = r->o[r->n], *pd = r->d[r->n];
    for (int k = 0; k < 3; k++) { po[k] = o[k]; pd[k] = d[k]; }
    po[3] = tmin;
    pd[3] = tmax;
    r->n++;
}

typedef struct results {
    float (*bvh)[4], (*brute)[4], (*scalar)[4];
    int *any, *count, *scalar_any;
    int lane_hits, lane_bad, lane_padding; /* tri4_lanes over all rays */
} results;

static cl_mem buf_in(const void *p, size_t bytes)
{
    cl_int st;
    cl_mem b = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes, (void *)p, &st);
    assert_int_equal(st, CL_SUCCESS);
    return b;
}

static cl_mem buf_out(size_t bytes)
{
    cl_int st;
    cl_mem b = clCreateBuffer(cl.context, CL_MEM_WRITE_ONLY, bytes, NULL, &st);
    assert_int_equal(st, CL_SUCCESS);
    return b;
}

static void run_kernel(cl_kernel k, size_t n)
{
    cl_int st = clEnqueueNDRangeKernel(cl.queue, k, 1, NULL, &n, NULL, 0, NULL, NULL);
    assert_int_equal(st, CL_SUCCESS);
}

static void trace_all(const scene_dev *s, const rays *r, results *res)
{
    size_t n = r->n;
    cl_mem o = buf_in(r->o, n * sizeof *r->o), d = buf_in(r->d, n * sizeof *r->d);
    cl_mem hb = buf_out(n * 16), hr = buf_out(n * 16), ha = buf_out(n * 4), hc = buf_out(n * 4);
    cl_mem hs = buf_out(n * 16), hsa = buf_out(n * 4), hl = buf_out(n * 16);
    int nt = (int)s->n;
    /* the tolerance's scene part as a render passes it (the host's), and as the kernels compute it */
    float extent = gj_bvh_root_extent(&s->bvh), extent_dev = -1.0f;
    cl_mem he = buf_out(sizeof(float));
    clSetKernelArg(k_extent, 0, sizeof(cl_mem), &s->trav);
    clSetKernelArg(k_extent, 1, sizeof(cl_mem), &he);
    run_kernel(k_extent, 1);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, he, CL_TRUE, 0, sizeof(float), &extent_dev, 0, NULL, NULL),
                     CL_SUCCESS);
    clReleaseMemObject(he);
    assert_true(extent == extent_dev);
    clSetKernelArg(k_closest, 0, sizeof(cl_mem), &s->trav);
    clSetKernelArg(k_closest, 1, sizeof(float), &extent);
    clSetKernelArg(k_closest, 2, sizeof(cl_mem), &o);
    clSetKernelArg(k_closest, 3, sizeof(cl_mem), &d);
    clSetKernelArg(k_closest, 4, sizeof(cl_mem), &hb);
    run_kernel(k_closest, n);
    clSetKernelArg(k_any, 0, sizeof(cl_mem), &s->trav);
    clSetKernelArg(k_any, 1, sizeof(float), &extent);
    clSetKernelArg(k_any, 2, sizeof(cl_mem), &o);
    clSetKernelArg(k_any, 3, sizeof(cl_mem), &d);
    clSetKernelArg(k_any, 4, sizeof(cl_mem), &ha);
    run_kernel(k_any, n);
    clSetKernelArg(k_scalar, 0, sizeof(cl_mem), &s->nodes);
    clSetKernelArg(k_scalar, 1, sizeof(cl_mem), &s->tris);
    clSetKernelArg(k_scalar, 2, sizeof(cl_mem), &o);
    clSetKernelArg(k_scalar, 3, sizeof(cl_mem), &d);
    clSetKernelArg(k_scalar, 4, sizeof(cl_mem), &hs);
    clSetKernelArg(k_scalar, 5, sizeof(cl_mem), &hsa);
    run_kernel(k_scalar, n);
    clSetKernelArg(k_lanes, 0, sizeof(cl_mem), &s->trav);
    clSetKernelArg(k_lanes, 1, sizeof(int), &s->first_group);
    clSetKernelArg(k_lanes, 2, sizeof(int), &s->num_groups);
    clSetKernelArg(k_lanes, 3, sizeof(cl_mem), &o);
    clSetKernelArg(k_lanes, 4, sizeof(cl_mem), &d);
    clSetKernelArg(k_lanes, 5, sizeof(cl_mem), &hl);
    run_kernel(k_lanes, n);
    clSetKernelArg(k_brute, 0, sizeof(cl_mem), &s->nodes);
    clSetKernelArg(k_brute, 1, sizeof(cl_mem), &s->tris);
    clSetKernelArg(k_brute, 2, sizeof(int), &nt);
    clSetKernelArg(k_brute, 3, sizeof(cl_mem), &o);
    clSetKernelArg(k_brute, 4, sizeof(cl_mem), &d);
    clSetKernelArg(k_brute, 5, sizeof(cl_mem), &hr);
    clSetKernelArg(k_brute, 6, sizeof(cl_mem), &hc);
    run_kernel(k_brute, n);
    res->bvh = malloc(n * 16);
    res->brute = malloc(n * 16);
    res->any = malloc(n * 4);
    res->count = malloc(n * 4);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, hb, CL_TRUE, 0, n * 16, res->bvh, 0, NULL, NULL), CL_SUCCESS);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, hr, CL_TRUE, 0, n * 16, res->brute, 0, NULL, NULL), CL_SUCCESS);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, ha, CL_TRUE, 0, n * 4, res->any, 0, NULL, NULL), CL_SUCCESS);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, hc, CL_TRUE, 0, n * 4, res->count, 0, NULL, NULL), CL_SUCCESS);
    res->scalar = malloc(n * 16);
    res->scalar_any = malloc(n * 4);
    int (*lanes)[4] = malloc(n * 16);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, hs, CL_TRUE, 0, n * 16, res->scalar, 0, NULL, NULL), CL_SUCCESS);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, hsa, CL_TRUE, 0, n * 4, res->scalar_any, 0, NULL, NULL), CL_SUCCESS);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, hl, CL_TRUE, 0, n * 16, lanes, 0, NULL, NULL), CL_SUCCESS);
    res->lane_hits = res->lane_bad = res->lane_padding = 0;
    for (size_t i = 0; i < n; i++) {
        res->lane_hits += lanes[i][0];
        res->lane_bad += lanes[i][1];
        res->lane_padding += lanes[i][2];
    }
    free(lanes);
    cl_mem all[9] = {o, d, hb, hr, ha, hc, hs, hsa, hl};
    for (int i = 0; i < 9; i++) clReleaseMemObject(all[i]);
}

static void results_free(results *r)
{
    free(r->bvh); free(r->brute); free(r->any); free(r->count); free(r->scalar); free(r->scalar_any);
}

static int prim_of(const float *h)
{
    int p;
    memcpy(&p, &h[3], sizeof p);
    return p;
}

/* The SIMD traversal == the scalar one it replaced, bit for bit (t, u, v and
 * prim: the same triangle also on exact ties), any hit alike; and the SIMD
 * leaf test == the scalar test on every lane of every group. */
static void compare_scalar(const char *what, const rays *r, const results *res)
{
    size_t bad = 0, bad_any = 0;
    for (size_t i = 0; i < r->n; i++) {
        if (memcmp(res->bvh[i], res->scalar[i], 16) != 0) {
            if (bad < 5)
                fprintf(stderr, "%s ray %zu: simd prim %d t %.9g, scalar prim %d t %.9g\n", what, i,
                        prim_of(res->bvh[i]), res->bvh[i][0], prim_of(res->scalar[i]), res->scalar[i][0]);
            bad++;
        }
        bad_any += res->any[i] != res->scalar_any[i];
    }
    printf("# %s: simd vs scalar traversal: %zu closest, %zu any mismatches; leaf lanes: %d scalar hits, "
           "%d padding lanes per ray, %d lane mismatches\n", what, bad, bad_any, res->lane_hits,
           r->n ? res->lane_padding / (int)r->n : 0, res->lane_bad);
    assert_int_equal(bad, 0);
    assert_int_equal(bad_any, 0);
    assert_int_equal(res->lane_bad, 0);
}

/* BVH closest == brute force (the same triangle and bit-identical t, barycentrics;
 * on exact ties in t a different triangle is allowed), any == (closest hit). */
static void compare(const char *what, const scene_dev *s, const rays *r, const results *res, size_t *hits_out)
{
    (void)s;
    size_t hits = 0, ties = 0, bad = 0, bad_any = 0;
    for (size_t i = 0; i < r->n; i++) {
        int pb = prim_of(res->bvh[i]), pr = prim_of(res->brute[i]);
        int ok; /* both index the leaf-ordered triangle buffer */
        if (pr < 0) ok = pb < 0;
        else if (pb < 0) ok = 0;
        else if (pb == pr) ok = memcmp(res->bvh[i], res->brute[i], 12) == 0;
        else { ok = res->bvh[i][0] == res->brute[i][0]; ties += ok; }
        if (!ok && bad < 5)
            fprintf(stderr, "%s ray %zu: bvh prim %d t %.9g, brute prim %d t %.9g\n", what, i, pb,
                    res->bvh[i][0], pr, res->brute[i][0]);
        bad += !ok;
        if (res->any[i] != (pr >= 0)) {
            if (bad_any < 5) fprintf(stderr, "%s ray %zu: any %d, closest prim %d\n", what, i, res->any[i], pr);
            bad_any++;
        }
        hits += pr >= 0;
    }
    printf("# %s: %zu rays, %zu hits, %zu exact ties, %zu mismatches, %zu any-hit mismatches\n", what, r->n,
           hits, ties, bad, bad_any);
    assert_int_equal(bad, 0);
    assert_int_equal(bad_any, 0);
    assert_true(ties * 100 <= r->n);
    if (hits_out) *hits_out = hits;
    compare_scalar(what, r, res);
}

/* Host double-precision reference (Moeller-Trumbore in double): closest hit over
 * all triangles. Returns the original triangle index or -1; *ambiguous is set
 * when the answer is not clear-cut in float: a hit near an edge, or grazing, or
 * on a sliver, another hit within a relative 1e-4 in t, or a hit at t = tmin or
 * tmax within 1e-5 (origins on the surface). */
static double ref_scale = 1.0; /* length scale of the scene for the absolute tolerances */

static int ref_closest(const mesh *m, const float *o, const float *d, float tmin, float tmax, double *t_out,
                       int *ambiguous)
{
    double best = INFINITY, second = INFINITY;
    int prim = -1, best_edge = 0, any_near_end = 0;
    for (size_t k = 0; k < m->n; k++) {
        const float *v = m->v + 9 * k;
        double e1[3], e2[3], s[3], p[3], q[3];
        for (int c = 0; c < 3; c++) { e1[c] = (double)v[3 + c] - v[c]; e2[c] = (double)v[6 + c] - v[c]; s[c] = (double)o[c] - v[c]; }
        p[0] = d[1] * e2[2] - d[2] * e2[1]; p[1] = d[2] * e2[0] - d[0] * e2[2]; p[2] = d[0] * e2[1] - d[1] * e2[0];
        double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        double nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        double dl = sqrt((double)d[0] * d[0] + (double)d[1] * d[1] + (double)d[2] * d[2]);
        if (nl == 0.0) continue;
        int grazing = fabs(det) < 1e-3 * nl * dl; /* ray nearly in the triangle's plane */
        double l1 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2], l2 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
        double l3 = (e2[0] - e1[0]) * (e2[0] - e1[0]) + (e2[1] - e1[1]) * (e2[1] - e1[1]) + (e2[2] - e1[2]) * (e2[2] - e1[2]);
        double lmax = fmax(l1, fmax(l2, l3));
        /* thin triangles (2 area < 0.05 longest edge^2; 0.87 for an equilateral one): in
         * float the barycentric weights across the thin direction, hence t, carry a
         * relative error of about ulp(|v - org|) / width, beyond this check's 1e-5;
         * the brute-force comparison covers them bit for bit */
        int sliver = nl < 5e-2 * lmax;
        if (det == 0.0) continue;
        double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
        q[0] = s[1] * e1[2] - s[2] * e1[1]; q[1] = s[2] * e1[0] - s[0] * e1[2]; q[2] = s[0] * e1[1] - s[1] * e1[0];
        double vv = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
        double t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
        const double tol = 1e-4;
        if (u < -tol || vv < -tol || u + vv > 1 + tol) continue;
        /* a hit within 1e-5 of tmin or tmax (an origin on the surface) can go either way */
        int near_end = fabs(t - tmin) <= 1e-5 * (ref_scale + fabs(t)) ||
                       (isfinite(tmax) && fabs(t - tmax) <= 1e-5 * (ref_scale + t));
        if (near_end) { any_near_end = 1; continue; }
        if (t <= tmin || t >= tmax) continue;
        int near_edge = u < tol || vv < tol || u + vv > 1 - tol || grazing || sliver;
        if (t < best) { second = best; best = t; prim = (int)k; best_edge = near_edge; }
        else if (t < second) second = t;
        if (near_edge && fabs(t - best) <= 1e-4 * best) best_edge = 1;
    }
    *t_out = best;
    *ambiguous = any_near_end || (prim >= 0 && (best_edge || second - best <= 1e-4 * best));
    return prim;
}

/* BVH closest against the double reference where the reference is unambiguous. */
static void compare_double(const char *what, const mesh *m, const scene_dev *s, const rays *r, const results *res)
{
    size_t checked = 0, bad = 0;
    for (size_t i = 0; i < r->n; i++) {
        double t;
        int amb;
        int pr = ref_closest(m, r->o[i], r->d[i], r->o[i][3], r->d[i][3], &t, &amb);
        if (amb) continue;
        int pb = prim_of(res->bvh[i]);
        int pbo = pb >= 0 ? (int)s->bvh.prim_order[pb] : -1;
        int ok = pbo == pr && (pr < 0 || fabs(res->bvh[i][0] - t) <= 1e-5 * t + 1e-6 * ref_scale);
        if (!ok && bad < 5)
            fprintf(stderr, "%s ray %zu: bvh triangle %d t %.9g, double reference %d t %.9g\n", what, i, pbo,
                    res->bvh[i][0], pr, t);
        bad += !ok;
        checked++;
    }
    printf("# %s: %zu of %zu rays unambiguous in double precision, %zu disagree\n", what, checked, r->n, bad);
    assert_int_equal(bad, 0);
    assert_true(checked * 10 >= r->n * 9);
}

static void random_rays(rays *r, size_t n, double box, int finite_tmax)
{
    for (size_t i = 0; i < n; i++) {
        float o[3], d[3];
        for (int k = 0; k < 3; k++) o[k] = (float)(box * (2 * rnd() - 1));
        double g[3], len = 0;
        for (int k = 0; k < 3; k++) {
            /* sum of uniforms: rough Gaussian, enough for direction spread */
            g[k] = rnd() + rnd() + rnd() - 1.5;
            len += g[k] * g[k];
        }
        for (int k = 0; k < 3; k++) d[k] = (float)(g[k] / sqrt(len));
        if (i % 10 == 1) d[i % 3] = 0.0f;                                             /* one zero component */
        if (i % 10 == 2) { d[0] = d[1] = d[2] = 0.0f; d[i % 3] = (i & 8) ? 1.0f : -1.0f; } /* axis-parallel */
        if (i % 10 == 3) o[(i / 10) % 3] = (float)(rnd() < 0.5 ? -1.0 : 1.0);          /* origin on a face plane */
        float tmax = finite_tmax ? (float)(3.0 * rnd()) : INFINITY;
        /* a third of the bounded rays start at tmin > 0 (shadow rays, offset origins) */
        float tmin = finite_tmax && i % 3 == 0 ? (float)(0.5 * tmax * rnd()) : 0.0f;
        ray_add(r, o, d, tmin, tmax);
    }
}

/* Maps the mesh and the rays by x -> scale x + shift (in float), for scenes far
 * from the origin or at other scales. */
static void place(mesh *m, rays *r, float scale, const float shift[3])
{
    for (size_t i = 0; i < 3 * m->n; i++) /* every vertex; shared ones stay bit-identical */
        for (int k = 0; k < 3; k++) m->v[3 * i + k] = m->v[3 * i + k] * scale + shift[k];
    for (size_t i = 0; i < r->n; i++) {
        for (int k = 0; k < 3; k++) r->o[i][k] = r->o[i][k] * scale + shift[k];
        r->o[i][3] *= scale;
        r->d[i][3] *= scale;
    }
}

static void check_random_placed(const char *what, mesh *m, size_t n, double box, float scale, const float shift[3])
{
    rays r = {0};
    random_rays(&r, n / 2, box, 0);
    random_rays(&r, n - n / 2, box, 1);
    if (shift) place(m, &r, scale, shift);
    ref_scale = scale;
    scene_dev s;
    scene_upload(m, &s);
    results res;
    trace_all(&s, &r, &res);
    size_t hits;
    compare(what, &s, &r, &res, &hits);
    assert_true(hits > r.n / 10); /* the rays do meet the mesh */
    compare_double(what, m, &s, &r, &res);
    ref_scale = 1.0;
    results_free(&res);
    free(r.o); free(r.d);
    scene_release(&s);
}

static void check_random(const char *what, mesh *m, size_t n, double box)
{
    check_random_placed(what, m, n, box, 1.0f, NULL);
}

static void test_random_icosphere(void **state)
{
    (void)state;
    icos s;
    mesh m = icosphere(3, &s);
    check_random("icosphere", &m, 6000, 1.5);
    free(s.p); free(s.f); free(m.v);
}

/* far from the origin and large, then tiny: the traversal's widening and the
 * ghost-hit tolerance scale with the coordinates */
static void test_random_placed_icosphere(void **state)
{
    (void)state;
    const float far[3] = {1e5f, -2e5f, 3e4f}, near0[3] = {1e-3f, 0.0f, -2e-3f};
    icos s;
    mesh m = icosphere(3, &s);
    check_random_placed("icosphere x1000 at 2e5", &m, 4000, 1.5, 1000.0f, far);
    free(s.p); free(s.f); free(m.v);
    m = icosphere(3, &s);
    check_random_placed("icosphere x1e-4 near 0", &m, 4000, 1.5, 1e-4f, near0);
    free(s.p); free(s.f); free(m.v);
}

static void test_random_cube(void **state)
{
    (void)state;
    float g[9];
    mesh m = grid_cube(8, g);
    check_random("grid cube", &m, 6000, 1.5);
    free(m.v);
}

static void test_random_soup(void **state)
{
    (void)state;
    mesh m = soup(3000);
    check_random("thin/degenerate soup", &m, 6000, 1.2);
    free(m.v);
}

/* Rays through the given points of a closed convex mesh around the origin, from
 * inside (tmax = inf) and from outside (stopping before the centre): each must
 * cross the surface exactly once. */
static void check_exact_crossings_at(const char *what, const mesh *m, const float (*pts)[3], size_t np,
                                     const rays *extra, float scale, const float ctr[3])
{
    scene_dev s;
    scene_upload(m, &s);
    rays r = {0};
    float inner[2][3] = {{0.0f, 0.0f, 0.0f}, {0.0625f, -0.125f, 0.1875f}};
    for (int c = 0; c < 2; c++)
        for (int k = 0; k < 3; k++) inner[c][k] = ctr[k] + scale * inner[c][k];
    for (size_t i = 0; i < np; i++) {
        for (int c = 0; c < 2; c++) {
            float d[3];
            for (int k = 0; k < 3; k++) d[k] = pts[i][k] - inner[c][k];
            ray_add(&r, inner[c], d, 0.0f, INFINITY);
        }
        float o[3], d[3];
        for (int k = 0; k < 3; k++) { d[k] = pts[i][k] - ctr[k]; o[k] = ctr[k] + 3.0f * d[k]; d[k] = -d[k]; }
        ray_add(&r, o, d, 0.0f, 2.9f); /* the centre is at t = 3 */
    }
    if (extra)
        for (size_t i = 0; i < extra->n; i++) ray_add(&r, extra->o[i], extra->d[i], extra->o[i][3], extra->d[i][3]);
    results res;
    trace_all(&s, &r, &res);
    size_t bad = 0;
    for (size_t i = 0; i < r.n; i++)
        if (res.count[i] != 1 || prim_of(res.bvh[i]) < 0) {
            if (bad < 5)
                fprintf(stderr, "%s ray %zu: %d triangles hit, bvh prim %d\n", what, i, res.count[i],
                        prim_of(res.bvh[i]));
            bad++;
        }
    printf("# %s: %zu rays through vertices and edges, %zu not crossing exactly once\n", what, r.n, bad);
    assert_int_equal(bad, 0);
    compare(what, &s, &r, &res, NULL);
    results_free(&res);
    free(r.o); free(r.d);
    scene_release(&s);
}

static void check_exact_crossings(const char *what, const mesh *m, const float (*pts)[3], size_t np,
                                  const rays *extra)
{
    const float zero[3] = {0.0f, 0.0f, 0.0f};
    check_exact_crossings_at(what, m, pts, np, extra, 1.0f, zero);
}

static void test_exact_icosphere(void **state)
{
    (void)state;
    icos s;
    mesh m = icosphere(3, &s);
    /* every vertex, and points on every edge (midpoint and a quarter point) */
    size_t np = 0;
    float (*pts)[3] = malloc((size_t)(s.np + 6 * s.nf) * sizeof *pts);
    for (int i = 0; i < s.np; i++) memcpy(pts[np++], s.p[i], sizeof pts[0]);
    for (int f = 0; f < s.nf; f++)
        for (int e = 0; e < 3; e++) {
            const float *a = s.p[s.f[f][e]], *b = s.p[s.f[f][(e + 1) % 3]];
            for (int k = 0; k < 3; k++) {
                pts[np][k] = 0.5f * (a[k] + b[k]);
                pts[np + 1][k] = a[k] + 0.25f * (b[k] - a[k]);
            }
            np += 2;
        }
    check_exact_crossings("icosphere vertices/edges", &m, (const float (*)[3])pts, np, NULL);
    /* the same far from the origin: 1000 x at (1e5, -2e5, 3e4) */
    const float ctr[3] = {1e5f, -2e5f, 3e4f};
    for (size_t i = 0; i < 9 * m.n; i++) m.v[i] = m.v[i] * 1000.0f + ctr[i % 3];
    for (size_t i = 0; i < np; i++)
        for (int k = 0; k < 3; k++) pts[i][k] = pts[i][k] * 1000.0f + ctr[k];
    check_exact_crossings_at("icosphere x1000 at 2e5 vertices/edges", &m, (const float (*)[3])pts, np, NULL,
                             1000.0f, ctr);
    free(pts); free(s.p); free(s.f); free(m.v);
}

static void test_exact_cube(void **state)
{
    (void)state;
    const int n = 8;
    float g[9];
    mesh m = grid_cube(n, g);
    /* grid vertices and edge midpoints of all faces, cube edges and corners included */
    size_t np = 0;
    float (*pts)[3] = malloc((size_t)6 * (2 * n + 1) * (2 * n + 1) * sizeof *pts);
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++)
            for (int i = 0; i <= 2 * n; i++)
                for (int j = 0; j <= 2 * n; j++) {
                    float *p = pts[np++];
                    p[axis] = side ? 1.0f : -1.0f;
                    p[(axis + 1) % 3] = (i % 2) ? 0.5f * (g[i / 2] + g[i / 2 + 1]) : g[i / 2];
                    p[(axis + 2) % 3] = (j % 2) ? 0.5f * (g[j / 2] + g[j / 2 + 1]) : g[j / 2];
                }
    /* axis-parallel rays onto interior grid vertices and edges: the edge functions
     * are exactly 0 there, so only the tie rule decides */
    rays extra = {0};
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++)
            for (int i = 1; i < 2 * n; i++)
                for (int j = 1; j < 2 * n; j++) {
                    float o[3], d[3] = {0, 0, 0};
                    o[axis] = 0.0f;
                    o[(axis + 1) % 3] = (i % 2) ? 0.5f * (g[i / 2] + g[i / 2 + 1]) : g[i / 2];
                    o[(axis + 2) % 3] = (j % 2) ? 0.5f * (g[j / 2] + g[j / 2 + 1]) : g[j / 2];
                    d[axis] = side ? 1.0f : -1.0f;
                    ray_add(&extra, o, d, 0.0f, INFINITY);
                }
    check_exact_crossings("cube vertices/edges", &m, (const float (*)[3])pts, np, &extra);
    free(pts); free(extra.o); free(extra.d); free(m.v);
}

/* An octahedron whose zero coordinates are -0 on some vertices, rays from
 * origins with +0 and -0 coordinates (and -0 direction components) through its
 * vertices and edge midpoints: vertex minus origin gives -0 there, so the
 * sheared coordinates and the edge functions meet signed zeros, which decide
 * the sign of a zero barycentric in the hit record (the SIMD test must give the
 * scalar test's bits, tested through compare). */
static void test_signed_zeros(void **state)
{
    (void)state;
    const float z = -0.0f;
    const float v[6][3] = {{1, z, 0}, {-1, 0, z}, {z, 1, z}, {0, -1, 0}, {z, 0, 1}, {0, z, -1}};
    const int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    mesh m = {0};
    for (int i = 0; i < 8; i++) mesh_add(&m, v[f[i][0]], v[f[i][1]], v[f[i][2]]);
    float pts[6 + 12][3];
    int np = 0;
    for (int i = 0; i < 6; i++) memcpy(pts[np++], v[i], sizeof pts[0]);
    for (int i = 0; i < 8; i++)
        for (int e = 0; e < 3; e++) {
            const float *a = v[f[i][e]], *b = v[f[i][(e + 1) % 3]];
            if (f[i][e] > f[i][(e + 1) % 3]) continue; /* each edge once per face pair, roughly */
            if (np < 18)
                for (int k = 0; k < 3; k++) pts[np][k] = 0.5f * a[k] + 0.5f * b[k];
            np += np < 18;
        }
    const float origins[4][3] = {{0, 0, 0}, {z, z, z}, {z, 0, z}, {0, z, 0}};
    rays r = {0};
    for (int o = 0; o < 4; o++)
        for (int i = 0; i < np; i++) {
            float d[3];
            for (int k = 0; k < 3; k++) d[k] = pts[i][k] - origins[o][k];
            ray_add(&r, origins[o], d, 0.0f, INFINITY);
            for (int k = 0; k < 3; k++) d[k] = d[k] == 0.0f ? z : d[k]; /* -0 direction components */
            ray_add(&r, origins[o], d, 0.0f, INFINITY);
        }
    check_exact_crossings("octahedron with -0 coordinates", &m, NULL, 0, &r);
    free(r.o); free(r.d); free(m.v);
}

static void test_empty_and_single(void **state)
{
    (void)state;
    mesh empty = {0};
    const float tri[9] = {-1, -1, 1, 1, -1, 1, 0, 1, 1};
    mesh one = {0};
    mesh_add(&one, tri, tri + 3, tri + 6);
    rays r = {0};
    const float o[3] = {0, 0, 0}, up[3] = {0, 0, 1}, down[3] = {0, 0, -1};
    ray_add(&r, o, up, 0.0f, INFINITY);
    ray_add(&r, o, down, 0.0f, INFINITY);
    ray_add(&r, o, up, 0.0f, 0.5f); /* stops short */
    const mesh *ms[2] = {&empty, &one};
    for (int c = 0; c < 2; c++) {
        scene_dev s;
        scene_upload(ms[c], &s);
        results res;
        trace_all(&s, &r, &res);
        compare(c ? "single triangle" : "empty scene", &s, &r, &res, NULL);
        assert_int_equal(prim_of(res.bvh[0]), c ? 0 : -1);
        assert_int_equal(res.lane_padding, c ? 3 * (int)r.n : 0); /* one group: the triangle and 3 padding lanes */
        if (c) {
            assert_true(res.bvh[0][0] == 1.0f);
            assert_true(fabsf(res.bvh[0][1] - 0.25f) < 1e-6f && fabsf(res.bvh[0][2] - 0.5f) < 1e-6f);
        }
        assert_int_equal(prim_of(res.bvh[1]), -1);
        assert_int_equal(prim_of(res.bvh[2]), -1);
        results_free(&res);
        scene_release(&s);
    }
    free(r.o); free(r.d); free(one.v);
}

/* The traversal of the program's options: "" is the CPU's (SIMD leaves), -DGJ_TARGET_GPU
 * the GPU's (kernels/geometry/bvh_traverse_gpu.h), both run on the test device. */
static const char *program_options = "";

static int setup(void **state)
{
    (void)state;
    if (gj_test_cl_open_program(&cl, "bvh_test.cl", program_options, &prog)) return -1;
    cl_int st;
    k_closest = clCreateKernel(prog, "bvh_closest", &st);
    if (st != CL_SUCCESS) return -1;
    k_any = clCreateKernel(prog, "bvh_any", &st);
    if (st != CL_SUCCESS) return -1;
    k_brute = clCreateKernel(prog, "brute_closest", &st);
    if (st != CL_SUCCESS) return -1;
    k_scalar = clCreateKernel(prog, "scalar_closest", &st);
    if (st != CL_SUCCESS) return -1;
    k_lanes = clCreateKernel(prog, "tri4_lanes", &st);
    if (st != CL_SUCCESS) return -1;
    k_extent = clCreateKernel(prog, "scene_extent", &st);
    if (st != CL_SUCCESS) return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    clReleaseKernel(k_closest);
    clReleaseKernel(k_any);
    clReleaseKernel(k_brute);
    clReleaseKernel(k_scalar);
    clReleaseKernel(k_lanes);
    clReleaseKernel(k_extent);
    clReleaseProgram(prog);
    gj_cl_close(&cl);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty_and_single),
        cmocka_unit_test(test_random_icosphere),
        cmocka_unit_test(test_random_placed_icosphere),
        cmocka_unit_test(test_random_cube),
        cmocka_unit_test(test_random_soup),
        cmocka_unit_test(test_exact_icosphere),
        cmocka_unit_test(test_exact_cube),
        cmocka_unit_test(test_signed_zeros),
    };
    int failed = cmocka_run_group_tests_name("cl_bvh", tests, setup, teardown);
    program_options = "-DGJ_TARGET_GPU";
    return failed + cmocka_run_group_tests_name("cl_bvh_gpu_traversal", tests, setup, teardown);
}
