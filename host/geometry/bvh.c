/* Binned SAH BVH builder (Wald 2007, "On fast construction of SAH-based bounding
 * volume hierarchies"): at every node the triangle centroids are binned along
 * all three axes, the split plane with the lowest surface-area-heuristic cost
 * (MacDonald & Booth 1990) is taken, and the node becomes a leaf when that is
 * cheaper. Degenerate cases (coincident centroids, tiny extents, very deep
 * trees) fall back to median splits. The binary tree is then collapsed into
 * the 4-wide layout of kernels/geometry/bvh_node.h with SAH-optimal cuts
 * (optimal_cuts below). */
#include "geometry/bvh.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define GJ_BVH_MAX_BINS 64
/* Below this binary depth the SAH decides; from it on median splits keep the
 * binary depth under 60 (each halves the count: <= 27 more levels for 2^32
 * triangles), so the 4-wide depth stays <= 30 <= GJ_BVH_MAX_DEPTH. */
#define GJ_BVH_SAH_DEPTH_LIMIT 32

/* The binary tree the SAH builder makes (then collapsed to the 4-wide layout):
 * interior: children at offset, offset + 1; leaf: count > 0 triangles at offset. */
typedef struct node2 {
    float bmin[3];
    int offset;
    float bmax[3];
    int count;
} node2;

/* Per-triangle build record; the records themselves are partitioned (not an
 * index array into them), so that every pass reads memory in order. */
typedef struct prim_box {
    float lo[3], hi[3];
    float c[3];  /* centroid of the box */
    uint32_t id; /* input triangle index */
} prim_box;

typedef struct aabb {
    float lo[3], hi[3];
} aabb;

typedef struct builder {
    prim_box *prims;
    node2 *nodes;
    size_t num_nodes;
    int bins, max_leaf;
    double ct; /* traversal cost relative to one triangle test */
    double gc; /* cost of a group of four triangles (leaf_cost) */
    int max_depth;
} builder;

/* SAH cost of intersecting n triangles: the kernels test a leaf's triangles in
 * SIMD groups of four (kernels/geometry/triangle4.h), so n costs ceil(n / 4)
 * group tests of gc each (as Embree's SAH counts triangle4 blocks); gc <= 0
 * counts one per triangle (the scalar model). */
static double leaf_cost(double gc, size_t n)
{
    return gc > 0.0 ? gc * (double)((n + 3) / 4) : (double)n;
}

static void aabb_empty(aabb *b)
{
    for (int k = 0; k < 3; k++) { b->lo[k] = FLT_MAX; b->hi[k] = -FLT_MAX; }
}

static void aabb_grow_box(aabb *b, const float *lo, const float *hi)
{
    for (int k = 0; k < 3; k++) {
        if (lo[k] < b->lo[k]) b->lo[k] = lo[k];
        if (hi[k] > b->hi[k]) b->hi[k] = hi[k];
    }
}

/* Half the surface area, in double so that huge scenes do not overflow. */
static double aabb_half_area(const aabb *b)
{
    if (b->lo[0] > b->hi[0]) return 0.0;
    double dx = (double)b->hi[0] - b->lo[0];
    double dy = (double)b->hi[1] - b->lo[1];
    double dz = (double)b->hi[2] - b->lo[2];
    return dx * dy + dy * dz + dz * dx;
}

static void make_leaf(builder *B, node2 *n, size_t begin, size_t end)
{
    n->offset = (int)begin;
    n->count = (int)(end - begin);
    (void)B;
}

static void swap_prims(prim_box *p, size_t i, size_t j)
{
    prim_box t = p[i];
    p[i] = p[j];
    p[j] = t;
}

/* Reorders prims[begin,end) so that prims[mid] has the median centroid along
 * `axis`, smaller ones before it and larger ones after (quickselect, Hoare). */
static void median_partition(builder *B, size_t begin, size_t end, int axis)
{
    prim_box *p = B->prims;
    long lo = (long)begin, hi = (long)end - 1, mid = (long)(begin + (end - begin) / 2);
    while (lo < hi) {
        float pivot = p[lo + (hi - lo) / 2].c[axis];
        long i = lo, j = hi;
        while (i <= j) {
            while (p[i].c[axis] < pivot) i++;
            while (p[j].c[axis] > pivot) j--;
            if (i <= j) {
                swap_prims(p, (size_t)i, (size_t)j);
                i++; j--;
            }
        }
        /* now [lo, j] <= pivot <= [i, hi], and everything in (j, i) equals pivot */
        if (mid <= j) hi = j;
        else if (mid >= i) lo = i;
        else break;
    }
}

typedef struct bin {
    aabb box;
    size_t count;
} bin;

static int bin_of(const prim_box *p, int k, const aabb *cb, const float *scale, int nb)
{
    int b = (int)((p->c[k] - cb->lo[k]) * scale[k]);
    if (b < 0) b = 0;
    if (b >= nb) b = nb - 1;
    return b;
}

/* Builds the subtree of node `ni` over prims[begin,end); `box` is their bounds
 * and `cb` the bounds of their centroids. */
static void build_node(builder *B, size_t ni, size_t begin, size_t end, const aabb *box, const aabb *cb, int depth)
{
    node2 *n = &B->nodes[ni];
    for (int k = 0; k < 3; k++) { n->bmin[k] = box->lo[k]; n->bmax[k] = box->hi[k]; }
    if (depth > B->max_depth) B->max_depth = depth;
    size_t count = end - begin;
    if (count == 0) { /* only for an empty scene: an empty leaf that nothing hits */
        n->offset = 0; n->count = 0;
        return;
    }
    if (count == 1) { make_leaf(B, n, begin, end); return; }

    int best_axis = -1, best_split = -1;
    double best_cost = INFINITY;
    float scale[3] = {0, 0, 0};
    int nb = B->bins;
    int axis_ok[3] = {0, 0, 0};
    bin bins[3][GJ_BVH_MAX_BINS];
    if (depth < GJ_BVH_SAH_DEPTH_LIMIT) {
        for (int k = 0; k < 3; k++) {
            float ext = cb->hi[k] - cb->lo[k];
            /* an extent that is 0 or so small that nb/ext overflows cannot be binned */
            float sc = ext > 0.0f ? (float)nb * (1.0f - 1e-6f) / ext : 0.0f;
            if (ext > 0.0f && isfinite(sc) && sc > 0.0f) { axis_ok[k] = 1; scale[k] = sc; }
        }
        if (axis_ok[0] || axis_ok[1] || axis_ok[2]) {
            for (int k = 0; k < 3; k++)
                for (int b = 0; b < nb; b++) { aabb_empty(&bins[k][b].box); bins[k][b].count = 0; }
            for (size_t i = begin; i < end; i++) {
                const prim_box *p = &B->prims[i];
                for (int k = 0; k < 3; k++) {
                    if (!axis_ok[k]) continue;
                    int b = bin_of(p, k, cb, scale, nb);
                    aabb_grow_box(&bins[k][b].box, p->lo, p->hi);
                    bins[k][b].count++;
                }
            }
            double parent_area = aabb_half_area(box);
            for (int k = 0; k < 3; k++) {
                if (!axis_ok[k]) continue;
                /* sweep from the right: area and count of bins [b, nb) */
                double right_area[GJ_BVH_MAX_BINS];
                size_t right_count[GJ_BVH_MAX_BINS];
                aabb acc;
                aabb_empty(&acc);
                size_t c = 0;
                for (int b = nb - 1; b > 0; b--) {
                    aabb_grow_box(&acc, bins[k][b].box.lo, bins[k][b].box.hi);
                    c += bins[k][b].count;
                    right_area[b] = aabb_half_area(&acc);
                    right_count[b] = c;
                }
                aabb_empty(&acc);
                c = 0;
                for (int b = 0; b < nb - 1; b++) {
                    aabb_grow_box(&acc, bins[k][b].box.lo, bins[k][b].box.hi);
                    c += bins[k][b].count;
                    if (c == 0 || right_count[b + 1] == 0) continue;
                    double cost = aabb_half_area(&acc) * leaf_cost(B->gc, c) +
                                  right_area[b + 1] * leaf_cost(B->gc, right_count[b + 1]);
                    if (cost < best_cost) { best_cost = cost; best_axis = k; best_split = b + 1; }
                }
            }
            /* SAH relative to the parent: Ct + (A_L N_L + A_R N_R) / A */
            if (best_axis >= 0)
                best_cost = parent_area > 0.0 ? B->ct + best_cost / parent_area : B->ct + leaf_cost(B->gc, count);
        }
    }

    if ((int)count <= B->max_leaf && (best_axis < 0 || best_cost >= leaf_cost(B->gc, count))) {
        make_leaf(B, n, begin, end);
        return;
    }

    size_t mid = begin;
    aabb lb, rb, lcb, rcb;
    aabb_empty(&lb); aabb_empty(&rb); aabb_empty(&lcb); aabb_empty(&rcb);
    if (best_axis >= 0) {
        /* partition by bin along best_axis; the children's bounds are the unions
         * of their bins, their centroid bounds are gathered on the way */
        size_t i = begin, j = end;
        int k = best_axis;
        while (i < j) {
            const prim_box *p = &B->prims[i];
            if (bin_of(p, k, cb, scale, nb) < best_split) { aabb_grow_box(&lcb, p->c, p->c); i++; }
            else { j--; aabb_grow_box(&rcb, p->c, p->c); swap_prims(B->prims, i, j); }
        }
        mid = i;
        for (int b = 0; b < nb; b++)
            aabb_grow_box(b < best_split ? &lb : &rb, bins[k][b].box.lo, bins[k][b].box.hi);
    }
    if (mid == begin || mid == end) {
        /* no usable SAH split (coincident centroids or too deep): median along the widest axis */
        int k = 0;
        float ext[3];
        for (int a = 0; a < 3; a++) ext[a] = cb->hi[a] - cb->lo[a];
        if (ext[1] > ext[k]) k = 1;
        if (ext[2] > ext[k]) k = 2;
        if (ext[k] > 0.0f) median_partition(B, begin, end, k);
        mid = begin + count / 2;
        aabb_empty(&lb); aabb_empty(&rb); aabb_empty(&lcb); aabb_empty(&rcb);
        for (size_t i = begin; i < end; i++) {
            const prim_box *p = &B->prims[i];
            aabb_grow_box(i < mid ? &lb : &rb, p->lo, p->hi);
            aabb_grow_box(i < mid ? &lcb : &rcb, p->c, p->c);
        }
    }

    size_t left = B->num_nodes;
    B->num_nodes += 2;
    n->offset = (int)left;
    n->count = 0;
    build_node(B, left, begin, mid, &lb, &lcb, depth + 1);
    build_node(B, left + 1, mid, end, &rb, &rcb, depth + 1);
}

/* ---------------------------------------------------------------- 4-wide collapse */

typedef struct collapser {
    const node2 *n2;
    gj_bvh_node *out;
    size_t num;
    int max_depth;
    const uint32_t (*cut)[GJ_BVH_WIDTH]; /* chosen children per binary interior node, or NULL */
} collapser;

static double node2_half_area(const node2 *n)
{
    double dx = (double)n->bmax[0] - n->bmin[0], dy = (double)n->bmax[1] - n->bmin[1];
    double dz = (double)n->bmax[2] - n->bmin[2];
    return dx * dy + dy * dz + dz * dx;
}

/* Optimal cuts by dynamic programming over the binary tree (in the spirit of the
 * SAH-optimal collapse of Aila, Karras & Laine 2013, "On quality metrics of
 * bounding volume hierarchies"): the wide node made from binary node X takes as
 * children a cut of X's subtree with at most four nodes; its expected cost is
 *   1 + sum_k A_k / A_X * (cost(k) if k is interior, else n_k),
 * one wide step costing about one triangle test. Children come before parents
 * in the binary array, so one backward sweep solves it. */
typedef struct cut_search {
    const node2 *n2;
    const float *cost;
    double gc; /* leaf_cost's group cost */
    double area_x;
    uint32_t frontier[GJ_BVH_WIDTH];
    int n;
    double best;
    uint32_t best_cut[GJ_BVH_WIDTH];
    int best_n;
} cut_search;

static double child_cost(const cut_search *S, uint32_t k)
{
    const node2 *c = &S->n2[k];
    double a = S->area_x > 0.0 ? node2_half_area(c) / S->area_x : 1.0;
    return a * (c->count > 0 ? leaf_cost(S->gc, (size_t)c->count) : (double)S->cost[k]);
}

static void search_cuts(cut_search *S)
{
    double c = 1.0;
    for (int j = 0; j < S->n; j++) c += child_cost(S, S->frontier[j]);
    if (c < S->best) {
        S->best = c;
        S->best_n = S->n;
        memcpy(S->best_cut, S->frontier, sizeof S->frontier);
    }
    if (S->n == GJ_BVH_WIDTH) return;
    for (int j = 0; j < S->n; j++) {
        uint32_t k = S->frontier[j];
        if (S->n2[k].count > 0) continue;
        /* open k: its children replace it (keeping the order), then recurse */
        uint32_t saved[GJ_BVH_WIDTH];
        memcpy(saved, S->frontier, sizeof saved);
        for (int m = S->n; m > j + 1; m--) S->frontier[m] = S->frontier[m - 1];
        S->frontier[j] = (uint32_t)S->n2[k].offset;
        S->frontier[j + 1] = (uint32_t)S->n2[k].offset + 1;
        S->n++;
        search_cuts(S);
        S->n--;
        memcpy(S->frontier, saved, sizeof saved);
    }
}

static uint32_t (*optimal_cuts(const node2 *n2, size_t num2, double gc))[GJ_BVH_WIDTH]
{
    float *cost = calloc(num2, sizeof *cost);
    uint32_t (*cut)[GJ_BVH_WIDTH] = calloc(num2, sizeof *cut);
    if (!cost || !cut) { free(cost); free(cut); return NULL; }
    for (size_t x = num2; x-- > 0;) {
        if (x == 1 || n2[x].count != 0) continue; /* padding, leaves */
        if (x == 0 && n2[0].offset == 0) continue; /* empty scene */
        cut_search S;
        memset(&S, 0, sizeof S);
        S.n2 = n2;
        S.cost = cost;
        S.gc = gc;
        S.area_x = node2_half_area(&n2[x]);
        S.frontier[0] = (uint32_t)n2[x].offset;
        S.frontier[1] = (uint32_t)n2[x].offset + 1;
        S.n = 2;
        S.best = INFINITY;
        search_cuts(&S);
        cost[x] = (float)S.best;
        for (int j = 0; j < GJ_BVH_WIDTH; j++) cut[x][j] = j < S.best_n ? S.best_cut[j] : UINT32_MAX;
    }
    free(cost);
    return cut;
}

/* Emits the wide node for binary node ni (an interior node, or the root when it
 * is a leaf; (size_t)-1 for an empty scene) and its subtree; returns its index.
 * Children: the DP's cut when given, else the grandchildren (each wide level
 * then spans two binary levels, which bounds the depth) topped up by opening
 * the largest interior child. */
static size_t collapse(collapser *C, size_t ni, int depth)
{
    size_t me = C->num++;
    if (depth > C->max_depth) C->max_depth = depth;
    size_t kids[GJ_BVH_WIDTH];
    int nk = 0;
    if (ni != (size_t)-1) {
        const node2 *n = &C->n2[ni];
        if (n->count > 0) {
            kids[nk++] = ni; /* the whole scene is one leaf */
        } else if (C->cut) {
            for (int j = 0; j < GJ_BVH_WIDTH; j++)
                if (C->cut[ni][j] != UINT32_MAX) kids[nk++] = C->cut[ni][j];
        } else {
            for (size_t c = (size_t)n->offset; c <= (size_t)n->offset + 1; c++) {
                if (C->n2[c].count > 0) kids[nk++] = c;
                else { kids[nk++] = (size_t)C->n2[c].offset; kids[nk++] = (size_t)C->n2[c].offset + 1; }
            }
            while (nk < GJ_BVH_WIDTH) {
                int best = -1;
                double best_area = -1.0;
                for (int j = 0; j < nk; j++)
                    if (C->n2[kids[j]].count == 0 && node2_half_area(&C->n2[kids[j]]) > best_area) {
                        best = j;
                        best_area = node2_half_area(&C->n2[kids[j]]);
                    }
                if (best < 0) break;
                size_t open = kids[best];
                kids[best] = (size_t)C->n2[open].offset;
                kids[nk++] = (size_t)C->n2[open].offset + 1;
            }
        }
    }
    for (int j = 0; j < GJ_BVH_WIDTH; j++) {
        gj_bvh_node *w = &C->out[me];
        if (j >= nk) {
            for (int k = 0; k < 3; k++) { w->bmin[k][j] = INFINITY; w->bmax[k][j] = -INFINITY; }
            w->offset[j] = 0;
            w->count[j] = -1;
            continue;
        }
        const node2 *c = &C->n2[kids[j]];
        for (int k = 0; k < 3; k++) { w->bmin[k][j] = c->bmin[k]; w->bmax[k][j] = c->bmax[k]; }
        if (c->count > 0) {
            w->offset[j] = c->offset;
            w->count[j] = c->count;
        } else {
            int sub = (int)collapse(C, kids[j], depth + 1); /* C->out does not move */
            C->out[me].offset[j] = sub;
            C->out[me].count[j] = 0;
        }
    }
    return me;
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int build(const float *tri_verts, size_t num_tris, const gj_bvh_options *opts, int greedy,
                 gj_bvh *bvh, char *err, size_t errlen)
{
    double t0 = now_ms();
    memset(bvh, 0, sizeof *bvh);
    gj_bvh_options o = {16, 4, 2.0f, 0.0f};
    if (opts) {
        if (opts->bins > 0) o.bins = opts->bins;
        if (opts->max_leaf > 0) o.max_leaf = opts->max_leaf;
        if (opts->traversal_cost > 0.0f) o.traversal_cost = opts->traversal_cost;
        o.group_cost = opts->group_cost;
    }
    if (o.bins < 2) o.bins = 2;
    if (o.bins > GJ_BVH_MAX_BINS) o.bins = GJ_BVH_MAX_BINS;
    if (num_tris > (size_t)0x3fffffff) {
        snprintf(err, errlen, "bvh: %zu triangles is more than the node format's int offsets hold", num_tris);
        return 1;
    }

    size_t max_nodes = 2 * (num_tris > 0 ? num_tris : 1) + 2;
    prim_box *prims = malloc((num_tris ? num_tris : 1) * sizeof *prims);
    uint32_t *idx = malloc((num_tris ? num_tris : 1) * sizeof *idx);
    node2 *nodes = calloc(max_nodes, sizeof *nodes);
    aabb root, croot;
    aabb_empty(&root);
    aabb_empty(&croot);
    if (!prims || !idx || !nodes) {
        free(prims); free(idx); free(nodes);
        snprintf(err, errlen, "bvh: out of memory for %zu triangles", num_tris);
        return 1;
    }

    for (size_t i = 0; i < num_tris; i++) {
        const float *v = tri_verts + 9 * i;
        for (int j = 0; j < 9; j++)
            if (!isfinite(v[j])) {
                free(prims); free(idx); free(nodes);
                snprintf(err, errlen, "bvh: triangle %zu has a non-finite vertex coordinate (%g)", i, (double)v[j]);
                return 1;
            }
        prim_box *p = &prims[i];
        for (int k = 0; k < 3; k++) {
            float lo = v[k], hi = v[k];
            if (v[3 + k] < lo) lo = v[3 + k];
            if (v[3 + k] > hi) hi = v[3 + k];
            if (v[6 + k] < lo) lo = v[6 + k];
            if (v[6 + k] > hi) hi = v[6 + k];
            p->lo[k] = lo; p->hi[k] = hi;
            p->c[k] = 0.5f * lo + 0.5f * hi; /* no overflow for huge coordinates */
        }
        p->id = (uint32_t)i;
        aabb_grow_box(&root, p->lo, p->hi);
        aabb_grow_box(&croot, p->c, p->c);
    }
    if (num_tris == 0)
        for (int k = 0; k < 3; k++) { root.lo[k] = 0.0f; root.hi[k] = 0.0f; }

    /* binary tree: root at 0, children pairs from 2 on (node 1 unused) */
    builder B = {prims, nodes, 2, o.bins, o.max_leaf, o.traversal_cost, o.group_cost, 0};
    build_node(&B, 0, 0, num_tris, &root, &croot, 0);
    for (size_t i = 0; i < num_tris; i++) idx[i] = prims[i].id;
    free(prims);

    /* 4-wide tree: at most one node per binary interior node, plus the root */
    size_t max4 = B.num_nodes / 2 + 1;
    gj_bvh_node *wide = NULL;
    if (posix_memalign((void **)&wide, 64, max4 * sizeof *wide) != 0) wide = NULL;
    if (!wide) {
        free(nodes); free(idx);
        snprintf(err, errlen, "bvh: out of memory for %zu nodes", max4);
        return 1;
    }
    uint32_t (*cut)[GJ_BVH_WIDTH] = greedy ? NULL : optimal_cuts(nodes, B.num_nodes, o.group_cost);
    collapser C = {nodes, wide, 0, 0, (const uint32_t (*)[GJ_BVH_WIDTH])cut};
    if (cut) collapse(&C, num_tris ? 0 : (size_t)-1, 0);
    if (!cut || C.max_depth > GJ_BVH_MAX_DEPTH) {
        /* no memory for the DP, or a degenerate tree too deep for the kernels'
         * stack: grandchildren-first halves the binary depth (< 60) */
        collapser G = {nodes, wide, 0, 0, NULL};
        collapse(&G, num_tris ? 0 : (size_t)-1, 0);
        C = G;
    }
    free(cut);
    free(nodes);
    if (C.max_depth > GJ_BVH_MAX_DEPTH) { /* cannot happen: the binary depth is < 60 */
        free(wide); free(idx);
        snprintf(err, errlen, "bvh: tree depth %d exceeds the kernels' limit %d", C.max_depth, GJ_BVH_MAX_DEPTH);
        return 1;
    }
    bvh->nodes = wide;
    bvh->num_nodes = C.num;
    bvh->prim_order = idx;
    bvh->num_prims = num_tris;
    bvh->max_depth = C.max_depth;
    if (gj_bvh_traversal_float4s(bvh) > (size_t)INT32_MAX) { /* the leaves' int offsets in float4 */
        snprintf(err, errlen, "bvh: %zu triangles make a traversal buffer too large for its int offsets", num_tris);
        gj_bvh_free(bvh);
        return 1;
    }
    bvh->build_ms = now_ms() - t0;
    return 0;
}

int gj_bvh_build(const float *tri_verts, size_t num_tris, const gj_bvh_options *opts,
                 gj_bvh *bvh, char *err, size_t errlen)
{
    return build(tri_verts, num_tris, opts, 0, bvh, err, errlen);
}

int gj_bvh_build_greedy(const float *tri_verts, size_t num_tris, const gj_bvh_options *opts,
                        gj_bvh *bvh, char *err, size_t errlen)
{
    return build(tri_verts, num_tris, opts, 1, bvh, err, errlen);
}

void gj_bvh_free(gj_bvh *bvh)
{
    if (!bvh) return;
    free(bvh->nodes);
    free(bvh->prim_order);
    memset(bvh, 0, sizeof *bvh);
}

double gj_bvh_bytes_per_triangle(const gj_bvh *bvh)
{
    if (bvh->num_prims == 0) return 0.0;
    double bytes = (double)bvh->num_nodes * sizeof(gj_bvh_node) +
                   (double)bvh->num_prims * GJ_BVH_TRI_FLOAT4S * 4 * sizeof(float);
    return bytes / (double)bvh->num_prims;
}

void gj_bvh_pack_triangles(const gj_bvh *bvh, const float *tri_verts, float *out)
{
    for (size_t i = 0; i < bvh->num_prims; i++) {
        const float *v = tri_verts + 9 * (size_t)bvh->prim_order[i];
        float *o = out + 4 * GJ_BVH_TRI_FLOAT4S * i;
        for (int j = 0; j < 3; j++) {
            o[4 * j + 0] = v[3 * j + 0];
            o[4 * j + 1] = v[3 * j + 1];
            o[4 * j + 2] = v[3 * j + 2];
            o[4 * j + 3] = 0.0f;
        }
    }
}

size_t gj_bvh_traversal_float4s(const gj_bvh *bvh)
{
    size_t groups = 0;
    for (size_t i = 0; i < bvh->num_nodes; i++)
        for (int c = 0; c < GJ_BVH_WIDTH; c++)
            if (bvh->nodes[i].count[c] > 0) groups += ((size_t)bvh->nodes[i].count[c] + 3) / 4;
    return bvh->num_nodes * (sizeof(gj_bvh_node) / 16) + groups * GJ_BVH_TRI4_FLOAT4S;
}

void gj_bvh_pack_traversal(const gj_bvh *bvh, const float *tri_verts, float *out)
{
    gj_bvh_node *nodes = (gj_bvh_node *)out;
    memcpy(nodes, bvh->nodes, bvh->num_nodes * sizeof(gj_bvh_node));
    size_t at = bvh->num_nodes * (sizeof(gj_bvh_node) / 16); /* next group, in float4 */
    for (size_t i = 0; i < bvh->num_nodes; i++)
        for (int c = 0; c < GJ_BVH_WIDTH; c++) {
            int first = bvh->nodes[i].count[c] > 0 ? bvh->nodes[i].offset[c] : 0;
            int count = bvh->nodes[i].count[c] > 0 ? bvh->nodes[i].count[c] : 0;
            if (count == 0) continue;
            nodes[i].offset[c] = (int)at;
            nodes[i].count[c] = (count + 3) / 4;
            for (int g0 = 0; g0 < count; g0 += 4) {
                float *g = out + 4 * at; /* g[4 (3 vertex + axis) + lane] */
                int32_t *prim = (int32_t *)(g + 4 * 9);
                for (int lane = 0; lane < 4; lane++) {
                    int tri = first + g0 + lane;
                    const float *v = g0 + lane < count ? tri_verts + 9 * (size_t)bvh->prim_order[tri] : NULL;
                    for (int j = 0; j < 9; j++) g[4 * j + lane] = v ? v[j] : 0.0f;
                    prim[lane] = v ? tri : -1;
                }
                at += GJ_BVH_TRI4_FLOAT4S;
            }
        }
}

float gj_bvh_root_extent(const gj_bvh *bvh)
{
    float m = 0.0f;
    if (bvh->num_nodes == 0) return m;
    const gj_bvh_node *root = &bvh->nodes[0];
    for (int c = 0; c < GJ_BVH_WIDTH; c++) {
        if (root->count[c] < 0) continue; /* empty slot: an inverted infinite box */
        for (int a = 0; a < 3; a++) m = fmaxf(m, fmaxf(fabsf(root->bmin[a][c]), fabsf(root->bmax[a][c])));
    }
    return m;
}

size_t gj_bvh_num_leaves(const gj_bvh *bvh)
{
    size_t n = 0;
    for (size_t i = 0; i < bvh->num_nodes; i++)
        for (int c = 0; c < GJ_BVH_WIDTH; c++) n += bvh->nodes[i].count[c] > 0;
    return n;
}
