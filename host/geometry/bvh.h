/* Bounding volume hierarchy over triangles, built on the host with a binned
 * surface-area-heuristic builder, collapsed into a 4-wide tree and flattened
 * depth-first into the node array that kernels/geometry/bvh_traverse.h walks.
 *
 * Use from the renderer:
 *   gj_bvh_build(verts, n, NULL, &bvh, err, sizeof err);
 *   upload the output of gj_bvh_pack_traversal (gj_bvh_traversal_float4s(&bvh)
 *   float4: the nodes and the leaves' triangles in SIMD groups), which the
 *   traversal reads, and the output of gj_bvh_pack_triangles (n *
 *   GJ_BVH_TRI_FLOAT4S float4), which shading reads; permute every per-triangle
 *   attribute array with bvh.prim_order so that a hit's `prim` (leaf order)
 *   indexes it directly.
 * Kernels: gj_bvh_closest / gj_bvh_any, one ray per work-item (on PoCL's CPU
 * device local sizes 16 to 256 ran alike, see bench/traversal.md). Each
 * work-item keeps GJ_BVH_STACK_SIZE * 12 bytes of traversal stack. */
#ifndef GJ_BVH_H
#define GJ_BVH_H

#include <stddef.h>
#include <stdint.h>

#include "kernels/geometry/bvh_node.h"

typedef struct gj_bvh {
    gj_bvh_node *nodes;  /* 4-wide nodes (bvh_node.h), 64-byte aligned; upload as is */
    size_t num_nodes;
    /* prim_order[i] = original index of the i-th triangle in leaf order.
     * The renderer permutes every per-triangle array with it. */
    uint32_t *prim_order;
    size_t num_prims;
    double build_ms;
    int max_depth;       /* of the 4-wide tree, root = 0; always <= GJ_BVH_MAX_DEPTH */
} gj_bvh;

typedef struct gj_bvh_options {
    int bins;            /* SAH bins per axis (default 16) */
    int max_leaf;        /* triangles per leaf at most (default 4) */
    float traversal_cost;/* binary SAH: one node step relative to one triangle test
                          * (default 2, measured best for the 4-wide traversal) */
    float group_cost;    /* > 0: SAH cost of one SIMD test of a group of four triangles
                          * relative to one triangle test, a leaf of n triangles then
                          * costs ceil(n / 4) groups; <= 0 (default): n, one per
                          * triangle, which measured faster with the SIMD leaves too
                          * (bench/traversal.md) */
} gj_bvh_options;

/* Builds over triangles given as 9 floats each (v0, v1, v2) in `tri_verts`.
 * opts may be NULL. Degenerate triangles (points, segments, slivers) are fine.
 * Returns 0, or non-zero with a message on failure (out of memory, a NaN or
 * infinite coordinate). */
int gj_bvh_build(const float *tri_verts, size_t num_tris, const gj_bvh_options *opts,
                 gj_bvh *bvh, char *err, size_t errlen);
/* The same with the simple grandchildren-first 4-wide collapse instead of the
 * SAH-optimal cuts (for comparisons: bench_traversal --greedy-collapse 1). */
int gj_bvh_build_greedy(const float *tri_verts, size_t num_tris, const gj_bvh_options *opts,
                        gj_bvh *bvh, char *err, size_t errlen);
void gj_bvh_free(gj_bvh *bvh);

/* Bytes of node + leaf-ordered triangle data per triangle (bvh.nodes and the
 * output of gj_bvh_pack_triangles). */
double gj_bvh_bytes_per_triangle(const gj_bvh *bvh);

/* Leaf-ordered triangle data that the kernels read (the `tris` argument of
 * gj_bvh_closest / gj_bvh_any in kernels/geometry/bvh_traverse.h): per triangle
 * GJ_BVH_TRI_FLOAT4S float4, namely v0, v1, v2 with w = 0, for the triangle
 * prim_order[i] at position i. `out` holds 4 * GJ_BVH_TRI_FLOAT4S * num_prims
 * floats. The vertices are copied bit for bit, so that triangles sharing a
 * vertex see the same float values (watertight intersection). */
#define GJ_BVH_TRI_FLOAT4S 3
void gj_bvh_pack_triangles(const gj_bvh *bvh, const float *tri_verts, float *out);

/* The traversal buffer that gj_bvh_closest / gj_bvh_any read (their `nodes`
 * argument): bvh.nodes (num_nodes * 8 float4), then per leaf its triangles in
 * groups of four in the SIMD layout of kernels/geometry/triangle4.h
 * (GJ_BVH_TRI4_FLOAT4S float4 per group, bvh_node.h: the vertex coordinates of the four
 * lanes as float4s, then the leaf-order triangle index of each lane, -1 and
 * zero vertices in padding lanes). In the buffer's copy of the nodes, a leaf
 * child's offset is the float4 index of its first group and its count the
 * number of groups, ceil(triangles / 4); interior children are unchanged. The
 * vertices are copied bit for bit. gj_bvh_traversal_float4s gives the size in
 * float4 (16 bytes); `out` must be aligned for float (malloc's is). */
size_t gj_bvh_traversal_float4s(const gj_bvh *bvh);
void gj_bvh_pack_traversal(const gj_bvh *bvh, const float *tri_verts, float *out);

/* The scene part of the traversal's hit tolerance (gj_bvh_ray_eps in
 * kernels/geometry/bvh_traverse.h): the largest coordinate magnitude of the root's
 * child boxes, empty slots left out; 0 for a tree without nodes. The same float as
 * the kernels' gj_bvh_scene_extent (a maximum rounds nothing); a render passes it
 * in its frame (gj_frame.bvh_extent) so that no ray reads the root for it. */
float gj_bvh_root_extent(const gj_bvh *bvh);

/* Number of leaf children over all nodes (for --verbose and the tests). */
size_t gj_bvh_num_leaves(const gj_bvh *bvh);

#endif
