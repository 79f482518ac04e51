/* BVH node layout shared by the host builder (C) and the kernels (OpenCL C).
 *
 * 32 bytes per node, read by the kernels as two float4: (bmin, offset) and
 * (bmax, count).
 *  - leaf (count > 0): `count` triangles starting at `offset` in the
 *    leaf-ordered triangle array (gj_bvh_pack_triangles in host/bvh.h);
 *  - interior (count == 0): the two children are the sibling pair at
 *    `offset` (left) and `offset + 1` (right).
 * Node 0 is the root, node 1 is padding (never referenced), so every sibling
 * pair starts at an even index: with a 64-byte aligned array the two boxes a
 * traversal step tests share one cache line. Pairs are laid out depth-first
 * (a pair's subtrees follow it, left subtree first). */
#ifndef GJ_BVH_NODE_H
#define GJ_BVH_NODE_H

typedef struct gj_bvh_node {
    float bmin[3];
    int offset;   /* leaf: first triangle; interior: index of the left child (right = +1) */
    float bmax[3];
    int count;    /* leaf: number of triangles (>0); interior: 0 */
} gj_bvh_node;

/* Traversal stack depth of the kernels; the builder keeps the tree depth below it. */
#define GJ_BVH_STACK_SIZE 64

#endif
