/* The scene's device buffers, one line each: GJ_SCENE_BUFFERS(X) calls X(name, element type,
 * what it holds) in argument order. The host's buffer handles, their upload, memory check and
 * release (host/device/scene_device.c), the binding of the stages' arguments
 * (host/render/stages.c) and the stages' parameter lists (kernels/stages/kernel_args.h) all
 * come from this list, in the manner of Cycles' kernel/data_arrays.h: adding a buffer is one
 * line here, its filling on the host (host/device/) and its use in a kernel.
 *
 * Every per-triangle array is in the BVH's leaf order (host/device/geometry.c). The element
 * types are the kernels' (the host sees only names and sizes). */
#ifndef GJ_RENDER_SCENE_BUFFERS_H
#define GJ_RENDER_SCENE_BUFFERS_H

#define GJ_SCENE_BUFFERS(X)                                                                          \
    X(nodes, gj_bvh_node, "BVH")                     /* nodes and triangle groups (bvh_node.h) */   \
    X(tris, float4, "triangles")                     /* 3 vertices per triangle */                  \
    X(tri_normals, float4, "normals")                /* 3 vertex normals per triangle */            \
    X(tri_uvs, float2, "texture coordinates")        /* TEXCOORD_0 x3, TEXCOORD_1 x3 */             \
    X(tri_tangents, float4, "tangents")              /* 3 vertex tangents (xyz, w sign) per triangle; 1 when unused */ \
    X(tri_mat, int, "triangle materials")            /* material index per triangle */              \
    X(tri_colors, float4, "vertex colours")          /* COLOR_0 x3 per triangle (1 when unused) */  \
    X(tri_light, int, "triangle lights")             /* light table entry per triangle, -1 */       \
    X(mats, gj_gpu_material, "materials")            /* materials/material_gpu.h */                 \
    X(textures, gj_gpu_texture, "texture table")     /* materials/material_gpu.h */                 \
    X(texels, uchar4, "texels")                      /* every texture's RGBA8 texels */             \
    X(uplift, float, "uplift table")                 /* RGB -> sigmoid (spectral/uplift.h) */       \
    X(lights, gj_gpu_light, "lights")                /* lights/light_gpu.h */                       \
    X(light_cdf, float, "light CDF")                 /* the lights' pmf, cumulated */               \
    X(env_tex, float4, "environment map")            /* sigmoid coefficients and scale per texel */ \
    X(env_cdf, float, "environment CDF")             /* marginal, then conditional per row */       \
    X(d65, float, "D65 table")                       /* spectral/illuminant.h */                    \
    X(wl_table, float, "wavelength table")           /* spectral/wavelength.h */                    \
    X(wl_guide, float, "wavelength guide")           /* spectral/wavelength_guide.h (--spectral-guide) */ \
    X(optics, gj_gpu_optics, "material optics")      /* render/optics_gpu.h, per material */        \
    X(media, gj_medium_desc, "media")                /* optics/medium_desc.h */                     \
    X(bsdfs, gj_gpu_bsdf, "material BSDFs")          /* materials/bsdf_gpu.h, per material */       \
    X(metal_nk, float, "metal tables")               /* n, k of the named metals (optics/metal.h) */

#endif
