/* Stage 4, shadow: the pending next-event ray of every path. Without sheets in the
 * scene it is an any-hit test. With sheets it walks the successive hits along the
 * ray: a sheet multiplies the shadow ray's Jones matrix (J_sh <- J_sh J_sheet: the
 * first sheet met from the vertex is the last the light crosses, as on a path) and
 * counts as a path vertex (a contribution past Mitsuba's max_depth is dropped, so
 * that the means agree with BSDF sampling through the sheets); a surface cut out by
 * its alpha MASK is passed (not a vertex, as for extension rays); any other surface
 * blocks. The contribution the shade stage prepared (shade.cl) is then
 *   SH_L trace(J_sh C_e J_sh^H) + SH_K Stokes(M J_sh C_e J_sh^H M^H)
 * with C_e the emitter's normalized coherency (trace 1) for light travelling along
 * -dir (kernels/lights/emitter_polarization.h). */
#include "state.h"
#include "render/frame.h"
#include "render/jones_path.h"
#include "render/optics_gpu.h"
#include "render/sheet.h"
#include "lights/emitter_polarization.h"
#include "geometry/bvh_traverse.h"
#include "materials/material_textures.h"

#define GJ_SHADOW_MAX_SHEETS 16

__kernel void gj_shadow(__global float *S, uint N, __global const gj_frame *fr,
                        __global const gj_bvh_node *nodes, __global const float4 *tris,
                        __global uint *counters, __global const int *tri_mat,
                        __global const gj_gpu_optics *optics, __global const gj_gpu_material *mats,
                        __global const gj_gpu_texture *textures, __global const uchar4 *texels,
                        __global const float2 *tri_uvs)
{
    /* counters[3] += shadow rays traced (work-group reduction, for --profile). */
    __local uint n_rays;
    uint i = get_global_id(0);
    if (get_local_id(0) == 0) n_rays = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    uint flags = i < N ? GJ_SU(S, N, GJ_S_FLAGS, i) : 0u;
    if (flags & GJ_PATH_SHADOW) atomic_inc(&n_rays);
    barrier(CLK_LOCAL_MEM_FENCE);
    if (get_local_id(0) == 0 && n_rays) atomic_add(&counters[3], n_rays);
    if (!(flags & GJ_PATH_SHADOW)) return;
    GJ_SF(S, N, GJ_S_FLAGS, i) = as_float(flags & ~GJ_PATH_SHADOW);
    float3 org = gj_state_load3(S, N, GJ_S_ORG, i);
    float3 dir = gj_state_load3(S, N, GJ_S_SH_DIR, i);
    float tmax = GJ_SF(S, N, GJ_S_SH_TMAX, i);
    float4 L = gj_state_load4(S, N, GJ_S_L, i);
    float4 shl = gj_state_load4(S, N, GJ_S_SH_L, i);
    int opt_flags = fr->optics_flags;
    const int walk = opt_flags & (GJ_SCENE_HAS_SHEETS | GJ_SCENE_HAS_CUTOUTS);
    if (!(opt_flags & (GJ_SCENE_HAS_SHEETS | GJ_SCENE_HAS_POL_EMITTERS | GJ_SCENE_HAS_CUTOUTS))) {
        /* Unpolarized light, nothing between: the prepared contribution as it is. */
        if (gj_bvh_any(nodes, org, dir, fr->ray_eps, tmax)) return;
        gj_state_store4(S, N, GJ_S_L, i, L + shl);
        return;
    }
    int n_sheets = 0;
    float lambda = GJ_SF(S, N, GJ_S_LAMBDA, i);
#ifndef GJ_NO_POLARIZATION
    cmat3 Jsh = cm3_identity();
#else
    float tsh = 1.0f;
#endif
    if (!walk) {
        if (gj_bvh_any(nodes, org, dir, fr->ray_eps, tmax)) return;
    } else {
        int depth = GJ_SI(S, N, GJ_S_SH_DEPTH, i);
        float tmin = fr->ray_eps;
        for (;;) {
            gj_hit hit;
            if (!gj_bvh_closest(nodes, org, dir, tmin, tmax, &hit)) break;
            int m = tri_mat[hit.prim];
            if (gj_mat_cut_out(&mats[m], textures, texels, tri_uvs, hit.prim, hit.u, hit.v)) {
                tmin = hit.t + fr->ray_eps;
                continue;
            }
            __global const gj_gpu_optics *o = &optics[m];
            if (!(o->flags & GJ_OPT_SHEET)) return;   /* opaque: blocked */
            n_sheets++;
            if (n_sheets > GJ_SHADOW_MAX_SHEETS) return;
            if (fr->max_depth >= 0 && depth + n_sheets >= fr->max_depth) return;
#ifndef GJ_NO_POLARIZATION
            float3 v0 = tris[3 * hit.prim].xyz, v1 = tris[3 * hit.prim + 1].xyz, v2 = tris[3 * hit.prim + 2].xyz;
            float3 ng = cross(v1 - v0, v2 - v0);
            Jsh = cm3_mul(Jsh, gj_sheet_jones(o, -dir, ng, lambda));
#else
            tsh *= gj_sheet_unpolarized(o);
#endif
            tmin = hit.t + fr->ray_eps;
        }
    }
#ifndef GJ_NO_POLARIZATION
    int emat = GJ_SI(S, N, GJ_S_SH_EMAT, i);
    cmat3 C = gj_emitter_coherency(emat >= 0 ? &optics[emat] : 0, -dir);
    if (n_sheets) C = cm3_mul(Jsh, cm3_mul(C, cm3_adjoint(Jsh)));
    L += cm3_trace(C).x * shl;
    float ks = GJ_SF(S, N, GJ_S_SH_K, i);
    if (ks > 0.0f)
        L += gj_coherency_anchor(S, N, i, flags & GJ_PATH_SH_DEPOL, ks, gj_mat_load(S, N, i, GJ_S_SH_M), C,
                                 vload3(0, fr->cam_right));
#else
    L += tsh * shl;
#endif
    gj_state_store4(S, N, GJ_S_L, i, L);
}
