/* glTF COLOR_0 (glTF 2.0 s. 3.7.2.1, s. 3.9.2): the vertex colour multiplies the base colour,
 * alpha included (linear RGBA, interpolated over the triangle). tri_colors holds 3 per
 * triangle in the BVH's leaf order, read only for materials with GJ_MAT_VERTEX_COLOR
 * (host/device/materials.c sets it when a triangle of the material has a colour other
 * than white; elsewhere the buffer may be one element). */
#ifndef GJ_MATERIALS_VERTEX_COLOR_H
#define GJ_MATERIALS_VERTEX_COLOR_H

#include "compat.h"

/* COLOR_0 at barycentrics (u, v) of triangle prim. */
GJ_INLINE float4 gj_vertex_color(__global const float4 *tri_colors, int prim, float u, float v)
{
    return (1.0f - u - v) * tri_colors[3 * prim] + u * tri_colors[3 * prim + 1] + v * tri_colors[3 * prim + 2];
}

#endif
