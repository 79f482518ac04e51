/* BVH node layout shared by the host builder (C) and the kernels (OpenCL C).
 *
 * A 4-wide BVH: each node holds the boxes of its (up to) four children in
 * structure-of-arrays form, so that a traversal step slab-tests all four with
 * float4 arithmetic (as Embree's BVH4 does with SSE). 128 bytes per node, read
 * by the kernels as eight float4: bmin x/y/z, bmax x/y/z, offset, count.
 *  - child c is a leaf when count[c] > 0: count[c] triangles starting at
 *    offset[c] in the leaf-ordered triangle array (gj_bvh_pack_triangles);
 *  - an interior child when count[c] == 0: offset[c] is its node index;
 *  - an empty slot when count[c] == -1: its box is empty (bmin = +inf,
 *    bmax = -inf), which no slab test hits.
 * Node 0 is the root; nodes are in depth-first order (a node's subtrees follow
 * it, in child order). The array is 64-byte aligned.
 *
 * The kernels traverse a copy of the nodes followed by the leaves' triangles
 * in SIMD groups of four (gj_bvh_pack_traversal, host/geometry/bvh.h; triangle4.h): in
 * that copy a leaf child's offset is the float4 index of its first group in
 * the buffer and its count the number of groups. */
#ifndef GJ_BVH_NODE_H
#define GJ_BVH_NODE_H

#define GJ_BVH_WIDTH 4

typedef struct gj_bvh_node {
    float bmin[3][GJ_BVH_WIDTH]; /* bmin[axis][child] */
    float bmax[3][GJ_BVH_WIDTH];
    int offset[GJ_BVH_WIDTH];    /* leaf child: first triangle; interior child: node index */
    int count[GJ_BVH_WIDTH];     /* leaf child: triangles (>0); interior child: 0; empty: -1 */
} gj_bvh_node;

/* Traversal stack depth of the kernels. A step pops one entry and pushes at most
 * four, so the stack needs 3 * depth + 1 entries; the builder keeps the 4-wide
 * depth at or below GJ_BVH_MAX_DEPTH. */
#define GJ_BVH_STACK_SIZE 96
/* float4 per group of four triangles in the traversal buffer (triangle4.h) */
#define GJ_BVH_TRI4_FLOAT4S 10
#define GJ_BVH_MAX_DEPTH 31
/* The GPU traversal (bvh_traverse_gpu.h) packs a leaf child into one 32-bit stack
 * entry: its offset / 2 (group offsets are even: nodes are 8 float4, groups 10)
 * and its group count - 1 in 5 bits. So on GPUs the traversal buffer holds fewer
 * than GJ_BVH_GPU_MAX_FLOAT4S float4 (2 GiB) and a leaf at most
 * GJ_BVH_GPU_MAX_LEAF_GROUPS groups (128 triangles; the builder's default is 4). */
#define GJ_BVH_GPU_MAX_FLOAT4S (1 << 27)
#define GJ_BVH_GPU_MAX_LEAF_GROUPS 32

#endif
