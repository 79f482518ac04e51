/* Host tests of the BVH builder (host/geometry/bvh.c): tree invariants on random,
 * thin, degenerate and coincident inputs, huge and tiny coordinates, the
 * leaf-order permutation, the packed triangle data and the traversal buffer
 * with its SIMD leaf groups. */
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
#include "common/test_util.h"

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double rnd(void) { return gj_test_rnd(&rng_state); }

/* Checks every invariant of the 4-wide layout in bvh_node.h; returns the number of leaves. */
static size_t check_tree(const gj_bvh *bvh, const float *verts, size_t n)
{
    assert_int_equal(bvh->num_prims, n);
    assert_true(bvh->num_nodes >= 1);
    assert_true(bvh->max_depth <= GJ_BVH_MAX_DEPTH);
    assert_true(3 * GJ_BVH_MAX_DEPTH + 1 <= GJ_BVH_STACK_SIZE);
    assert_int_equal((uintptr_t)bvh->nodes % 64, 0);
    unsigned char *seen = calloc(n ? n : 1, 1);
    unsigned char *ref = calloc(bvh->num_nodes, 1);
    assert_non_null(seen);
    assert_non_null(ref);
    /* prim_order is a permutation */
    for (size_t i = 0; i < n; i++) {
        assert_true(bvh->prim_order[i] < n);
        assert_int_equal(seen[bvh->prim_order[i]], 0);
        seen[bvh->prim_order[i]] = 1;
    }
    memset(seen, 0, n ? n : 1);
    /* walk from the root with an explicit stack; the parent box of the root is everything */
    size_t stack[4 * GJ_BVH_STACK_SIZE];
    int depth[4 * GJ_BVH_STACK_SIZE];
    float pbox[4 * GJ_BVH_STACK_SIZE][6];
    int sp = 0;
    stack[sp] = 0; depth[sp] = 0;
    for (int k = 0; k < 3; k++) { pbox[sp][k] = -INFINITY; pbox[sp][3 + k] = INFINITY; }
    sp++;
    ref[0] = 1;
    size_t leaves = 0, covered = 0;
    int max_depth = 0;
    while (sp > 0) {
        sp--;
        size_t ni = stack[sp];
        int d = depth[sp];
        float parent[6];
        memcpy(parent, pbox[sp], sizeof parent);
        if (d > max_depth) max_depth = d;
        const gj_bvh_node *nd = &bvh->nodes[ni];
        int used = 0;
        for (int c = 0; c < GJ_BVH_WIDTH; c++) {
            if (nd->count[c] < 0) { /* empty slot: an empty box, only after the used ones */
                assert_int_equal(nd->count[c], -1);
                for (int k = 0; k < 3; k++) {
                    assert_true(isinf(nd->bmin[k][c]) && nd->bmin[k][c] > 0);
                    assert_true(isinf(nd->bmax[k][c]) && nd->bmax[k][c] < 0);
                }
                continue;
            }
            assert_int_equal(used, c);
            used++;
            for (int k = 0; k < 3; k++) { /* child bounds inside parent bounds */
                assert_true(nd->bmin[k][c] <= nd->bmax[k][c]);
                assert_true(nd->bmin[k][c] >= parent[k]);
                assert_true(nd->bmax[k][c] <= parent[3 + k]);
            }
            if (nd->count[c] > 0) {
                leaves++;
                assert_true(nd->offset[c] >= 0);
                assert_true((size_t)nd->offset[c] + (size_t)nd->count[c] <= n);
                for (int i = nd->offset[c]; i < nd->offset[c] + nd->count[c]; i++) {
                    assert_int_equal(seen[i], 0); /* every triangle in exactly one leaf */
                    seen[i] = 1;
                    covered++;
                    const float *v = verts + 9 * (size_t)bvh->prim_order[i];
                    for (int j = 0; j < 3; j++)
                        for (int k = 0; k < 3; k++) {
                            assert_true(v[3 * j + k] >= nd->bmin[k][c]);
                            assert_true(v[3 * j + k] <= nd->bmax[k][c]);
                        }
                }
            } else {
                size_t ch = (size_t)nd->offset[c];
                assert_true(ch > ni && ch < bvh->num_nodes); /* depth-first: children after parent */
                assert_int_equal(ref[ch], 0);                 /* every node has exactly one parent */
                ref[ch] = 1;
                assert_true(sp < 4 * GJ_BVH_STACK_SIZE);
                stack[sp] = ch; depth[sp] = d + 1;
                for (int k = 0; k < 3; k++) { pbox[sp][k] = nd->bmin[k][c]; pbox[sp][3 + k] = nd->bmax[k][c]; }
                sp++;
            }
        }
        /* only the root may have fewer than two children (a scene of 0 or one leaf) */
        if (ni != 0) assert_true(used >= 2);
    }
    assert_int_equal(covered, n);
    for (size_t i = 0; i < bvh->num_nodes; i++) assert_int_equal(ref[i], 1); /* no orphan nodes */
    assert_int_equal(max_depth, bvh->max_depth);
    assert_int_equal(leaves, gj_bvh_num_leaves(bvh));
    free(seen);
    free(ref);
    return leaves;
}

static void build_ok(const float *verts, size_t n, const gj_bvh_options *o, gj_bvh *bvh)
{
    char err[256] = "";
    int rc = gj_bvh_build(verts, n, o, bvh, err, sizeof err);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
}

static float *random_soup(size_t n, double size, double scale, double cx)
{
    float *v = malloc(9 * n * sizeof *v);
    for (size_t i = 0; i < n; i++) {
        double c[3] = {cx + scale * rnd(), cx + scale * rnd(), cx + scale * rnd()};
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++) v[9 * i + 3 * j + k] = (float)(c[k] + size * (rnd() - 0.5));
    }
    return v;
}

static void test_empty(void **state)
{
    (void)state;
    gj_bvh bvh;
    build_ok(NULL, 0, NULL, &bvh);
    check_tree(&bvh, NULL, 0);
    assert_int_equal(bvh.num_nodes, 1);
    for (int c = 0; c < GJ_BVH_WIDTH; c++) assert_int_equal(bvh.nodes[0].count[c], -1);
    assert_true(gj_bvh_bytes_per_triangle(&bvh) == 0.0);
    gj_bvh_free(&bvh);
}

static void test_one_triangle(void **state)
{
    (void)state;
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    gj_bvh bvh;
    build_ok(v, 1, NULL, &bvh);
    assert_int_equal(check_tree(&bvh, v, 1), 1);
    assert_int_equal(bvh.nodes[0].count[0], 1);
    float packed[12];
    gj_bvh_pack_triangles(&bvh, v, packed);
    const float want[12] = {0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
    assert_memory_equal(packed, want, sizeof want);
    gj_bvh_free(&bvh);
}

static void test_identical_triangles(void **state)
{
    (void)state;
    size_t n = 1000;
    float *v = malloc(9 * n * sizeof *v);
    for (size_t i = 0; i < n; i++) {
        const float t[9] = {0.5f, 0.25f, 1, 2, 0.25f, 1, 0.5f, 3, 1};
        memcpy(v + 9 * i, t, sizeof t);
    }
    gj_bvh bvh;
    build_ok(v, n, NULL, &bvh);
    size_t leaves = check_tree(&bvh, v, n);
    assert_true(leaves >= n / 4); /* leaves of at most max_leaf triangles */
    gj_bvh_free(&bvh);
    free(v);
}

static void test_degenerate_and_thin(void **state)
{
    (void)state;
    /* points, segments, needles and a coincident-centroid fan, mixed with ordinary triangles */
    size_t n = 4000;
    float *v = random_soup(n, 0.05, 1.0, 0.0);
    for (size_t i = 0; i < n; i += 4) {
        float *t = v + 9 * i;
        if (i % 16 == 0) for (int j = 3; j < 9; j++) t[j] = t[j % 3];        /* a point */
        else if (i % 16 == 4) for (int k = 0; k < 3; k++) t[6 + k] = t[3 + k]; /* a segment */
        else if (i % 16 == 8) { t[3] = t[0] + 1e-7f; t[6] = t[0] + 10.0f; }   /* a needle */
        else { for (int j = 0; j < 9; j++) t[j] = (j % 3 == 0) ? 0.5f : (float)((j % 3) - 1) * (float)(i % 7); }
    }
    gj_bvh bvh;
    build_ok(v, n, NULL, &bvh);
    check_tree(&bvh, v, n);
    gj_bvh_free(&bvh);
    free(v);
}

static void test_huge_and_tiny(void **state)
{
    (void)state;
    const double scales[3] = {1e30, 1e-30, 1e-38};
    for (int s = 0; s < 3; s++) {
        size_t n = 3000;
        float *v = random_soup(n, scales[s] * 0.01, scales[s], s == 0 ? -0.5e30 : 0.0);
        gj_bvh bvh;
        build_ok(v, n, NULL, &bvh);
        check_tree(&bvh, v, n);
        gj_bvh_free(&bvh);
        free(v);
    }
    /* far from the origin: large coordinates with a tiny spread (centroid extent of a few ulps) */
    size_t n = 2000;
    float *v = random_soup(n, 1e-3, 1e-3, 1e7);
    gj_bvh bvh;
    build_ok(v, n, NULL, &bvh);
    check_tree(&bvh, v, n);
    gj_bvh_free(&bvh);
    free(v);
}

/* A long sequence of nested triangles makes a maximally unbalanced SAH tree;
 * the depth must stay under the kernels' stack. */
static void test_depth_bound(void **state)
{
    (void)state;
    size_t n = 20000;
    float *v = malloc(9 * n * sizeof *v);
    for (size_t i = 0; i < n; i++) {
        float x = ldexpf(1.0f, -(int)(i % 120)); /* geometric sizes */
        const float t[9] = {x, 0, 0, 0, x, 0, 0, 0, x};
        memcpy(v + 9 * i, t, sizeof t);
    }
    gj_bvh bvh;
    build_ok(v, n, NULL, &bvh);
    check_tree(&bvh, v, n);
    gj_bvh_free(&bvh);
    free(v);
}

static void test_random_quality(void **state)
{
    (void)state;
    size_t n = 50000;
    float *v = random_soup(n, 0.01, 1.0, 0.0);
    const int leaf_sizes[2] = {4, 1};
    for (int m = 0; m < 2; m++) {
        gj_bvh_options o = {32, leaf_sizes[m], 1.0f, 0.0f};
        gj_bvh bvh;
        build_ok(v, n, &o, &bvh);
        size_t leaves = check_tree(&bvh, v, n);
        for (size_t i = 0; i < bvh.num_nodes; i++)
            for (int c = 0; c < GJ_BVH_WIDTH; c++) assert_true(bvh.nodes[i].count[c] <= leaf_sizes[m]);
        /* a reasonable SAH tree over a uniform soup is nearly balanced: binary depth
         * about log2(n) = 16, two binary levels per wide level */
        assert_true(bvh.max_depth <= 12);
        assert_true(leaves >= n / (size_t)leaf_sizes[m]);
        /* wide nodes hold at least two children on average */
        assert_true(bvh.num_nodes * 2 <= leaves + 1);
        double bpt = gj_bvh_bytes_per_triangle(&bvh);
        assert_true(bpt > 48.0 && bpt < 48.0 + 128.0 * 0.7);
        printf("# random soup %zu tris, max_leaf %d: %zu nodes, %zu leaves, depth %d, %.1f bytes/tri, %.1f ms\n",
               n, leaf_sizes[m], bvh.num_nodes, leaves, bvh.max_depth, bpt, bvh.build_ms);
        /* packed data follows prim_order */
        float *packed = malloc(12 * n * sizeof *packed);
        gj_bvh_pack_triangles(&bvh, v, packed);
        for (size_t i = 0; i < n; i += 97)
            for (int j = 0; j < 3; j++) {
                assert_memory_equal(packed + 12 * i + 4 * j, v + 9 * (size_t)bvh.prim_order[i] + 3 * j, 3 * sizeof(float));
                assert_true(packed[12 * i + 4 * j + 3] == 0.0f);
            }
        free(packed);
        gj_bvh_free(&bvh);
        /* the greedy collapse gives a valid tree over the same leaves */
        char err[256] = "";
        assert_int_equal(gj_bvh_build_greedy(v, n, &o, &bvh, err, sizeof err), 0);
        assert_int_equal(check_tree(&bvh, v, n), leaves);
        gj_bvh_free(&bvh);
    }
    free(v);
}

/* The traversal buffer (gj_bvh_pack_traversal): the nodes as built except that
 * a leaf child points to its SIMD groups, whose lanes hold the leaf's
 * triangles in leaf order bit for bit, then padding (index -1, zero vertices);
 * the groups of all leaves tile the buffer after the nodes. */
static void check_traversal(const gj_bvh *bvh, const float *verts)
{
    size_t nf4 = gj_bvh_traversal_float4s(bvh), node_f4 = bvh->num_nodes * sizeof(gj_bvh_node) / 16;
    assert_true(nf4 >= node_f4);
    assert_int_equal((nf4 - node_f4) % GJ_BVH_TRI4_FLOAT4S, 0);
    float *buf = malloc(nf4 * 16);
    assert_non_null(buf);
    memset(buf, 0xa5, nf4 * 16); /* every float must be written */
    gj_bvh_pack_traversal(bvh, verts, buf);
    size_t ngroups = (nf4 - node_f4) / GJ_BVH_TRI4_FLOAT4S;
    unsigned char *used = calloc(ngroups ? ngroups : 1, 1);
    const gj_bvh_node *tn = (const gj_bvh_node *)buf;
    for (size_t i = 0; i < bvh->num_nodes; i++) {
        const gj_bvh_node *a = &bvh->nodes[i], *b = &tn[i];
        assert_memory_equal(a->bmin, b->bmin, sizeof a->bmin);
        assert_memory_equal(a->bmax, b->bmax, sizeof a->bmax);
        for (int c = 0; c < GJ_BVH_WIDTH; c++) {
            if (a->count[c] <= 0) {
                assert_int_equal(b->offset[c], a->offset[c]);
                assert_int_equal(b->count[c], a->count[c]);
                continue;
            }
            int n = a->count[c], groups = (n + 3) / 4;
            assert_int_equal(b->count[c], groups);
            assert_true((size_t)b->offset[c] >= node_f4);
            assert_int_equal(((size_t)b->offset[c] - node_f4) % GJ_BVH_TRI4_FLOAT4S, 0);
            size_t g0 = ((size_t)b->offset[c] - node_f4) / GJ_BVH_TRI4_FLOAT4S;
            assert_true(g0 + (size_t)groups <= ngroups);
            for (int g = 0; g < groups; g++) {
                assert_int_equal(used[g0 + g], 0); /* each group belongs to one leaf */
                used[g0 + g] = 1;
                const float *grp = buf + 4 * ((size_t)b->offset[c] + (size_t)GJ_BVH_TRI4_FLOAT4S * g);
                const int32_t *prim = (const int32_t *)(grp + 36);
                for (int lane = 0; lane < 4; lane++) {
                    int k = 4 * g + lane;
                    if (k < n) {
                        assert_int_equal(prim[lane], a->offset[c] + k);
                        const float *v = verts + 9 * (size_t)bvh->prim_order[a->offset[c] + k];
                        for (int j = 0; j < 9; j++) assert_memory_equal(&grp[4 * j + lane], &v[j], sizeof(float));
                    } else {
                        assert_int_equal(prim[lane], -1);
                        for (int j = 0; j < 9; j++) assert_true(grp[4 * j + lane] == 0.0f);
                    }
                }
            }
        }
    }
    for (size_t g = 0; g < ngroups; g++) assert_int_equal(used[g], 1);
    free(used);
    free(buf);
}

static void test_traversal_buffer(void **state)
{
    (void)state;
    size_t n = 3000;
    float *v = random_soup(n, 0.05, 1.0, 0.0);
    for (size_t i = 0; i < n; i += 7) for (int j = 3; j < 9; j++) v[9 * i + j] = v[9 * i + j % 3]; /* points */
    const int leaf_sizes[4] = {1, 4, 7, 13};
    const float group_costs[3] = {0.0f, 1.0f, 2.0f};
    for (int m = 0; m < 4; m++)
        for (int gc = 0; gc < 3; gc++) {
            gj_bvh_options o = {16, leaf_sizes[m], 2.0f, group_costs[gc]};
            gj_bvh bvh;
            build_ok(v, n, &o, &bvh);
            check_tree(&bvh, v, n);
            for (size_t i = 0; i < bvh.num_nodes; i++)
                for (int c = 0; c < GJ_BVH_WIDTH; c++) assert_true(bvh.nodes[i].count[c] <= leaf_sizes[m]);
            check_traversal(&bvh, v);
            gj_bvh_free(&bvh);
        }
    /* a single triangle: one group, three padding lanes; an empty scene: nodes only */
    gj_bvh bvh;
    build_ok(v, 1, NULL, &bvh);
    assert_int_equal(gj_bvh_traversal_float4s(&bvh), 8 + GJ_BVH_TRI4_FLOAT4S);
    check_traversal(&bvh, v);
    gj_bvh_free(&bvh);
    build_ok(NULL, 0, NULL, &bvh);
    assert_int_equal(gj_bvh_traversal_float4s(&bvh), 8);
    check_traversal(&bvh, NULL);
    gj_bvh_free(&bvh);
    free(v);
}

static void test_rejects_non_finite(void **state)
{
    (void)state;
    float v[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1};
    v[13] = INFINITY;
    gj_bvh bvh;
    char err[256] = "";
    assert_int_not_equal(gj_bvh_build(v, 2, NULL, &bvh, err, sizeof err), 0);
    assert_non_null(strstr(err, "triangle 1"));
    v[13] = NAN;
    assert_int_not_equal(gj_bvh_build(v, 2, NULL, &bvh, err, sizeof err), 0);
    assert_non_null(strstr(err, "non-finite"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty),
        cmocka_unit_test(test_one_triangle),
        cmocka_unit_test(test_identical_triangles),
        cmocka_unit_test(test_degenerate_and_thin),
        cmocka_unit_test(test_huge_and_tiny),
        cmocka_unit_test(test_depth_bound),
        cmocka_unit_test(test_random_quality),
        cmocka_unit_test(test_traversal_buffer),
        cmocka_unit_test(test_rejects_non_finite),
    };
    return cmocka_run_group_tests_name("host_bvh", tests, NULL, NULL);
}
