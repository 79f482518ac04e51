/* BVH node layout shared by the host builder (C) and the kernels (OpenCL C).
 * 32 bytes, depth-first order: an interior node's left child is the next node,
 * its right child is at `offset`; a leaf holds `count` triangles starting at
 * `offset` in the leaf-ordered triangle arrays. */
#ifndef GJ_BVH_NODE_H
#define GJ_BVH_NODE_H

typedef struct gj_bvh_node {
    float bmin[3];
    int offset;   /* leaf: first triangle; interior: index of the right child */
    float bmax[3];
    int count;    /* leaf: number of triangles (>0); interior: 0 */
} gj_bvh_node;

#endif
