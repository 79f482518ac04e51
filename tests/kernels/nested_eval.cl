/* Test kernels: nested media (kernels/render/medium_stack.h) and the smooth dielectric
 * between the two media of a true interface (kernels/render/medium_boundary.h), one row per
 * work-item. The renderer's headers are float only: the double build has a stub. */
#if !GJ_DOUBLE
#include "render/medium_boundary.h"
#include "render/medium_stack.h"
#include "render/sheet.h"

/* u^T J v for real vectors u, v. */
GJ_INLINE float2 bilinear(float3 u, cmat3 J, float3 v)
{
    float uu[3] = { u.x, u.y, u.z }, vv[3] = { v.x, v.y, v.z };
    float2 a = (float2)(0.0f);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) a += uu[i] * vv[j] * J.m[3 * i + j];
    return a;
}

/* The index of optics record m (-1: vacuum): in the test's records, coef stands in for
 * the medium table (att[0] holds the index). */
GJ_INLINE float index_of(__global const gj_gpu_optics *opt, int m) { return m < 0 ? 1.0f : opt[m].att[0]; }

/* A vertical ray through a glass of water: the six surfaces it crosses, in order, with the
 * water's surface inside the glass wall (overlap): enter glass (0), enter water (1), leave
 * glass (0), enter glass (0) at the bottom, leave water (1), leave glass (0). Refracted
 * straight on (the stack as the renderer updates it).
 * extra: [4 gj_gpu_optics records: 0 glass, 1 water (priority, index in att[0])]
 *        [a path-state block of 64 slots]
 * in: cos_i at the glass-water interface, the priorities of glass and water (set by the host
 * in the records; unused here).
 * out[0..17]: per crossing: true interface (1/0), inside, across;
 * out[18..]: at the first true glass <-> water interface, the event of gj_dielectric_boundary
 * for the ray at cos_i: reflection (u = 0): r_s, r_p (re, im), p_r, weight; transmission
 * (u -> 1): a_s, a_p of J_t (re, im), weight, the directions' cosines cos_r, cos_t. */
__kernel void eval_glass_of_water(__global float *extra, __global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const gj_gpu_optics *opt = (__global const gj_gpu_optics *)extra;
    __global float *S = extra + 4 * sizeof(gj_gpu_optics) / sizeof(float);
    gj_slot ps = gj_slot_at(S, (uint)i);
    __global real *o = out + 31 * i;
    for (int k = 0; k < 31; k++) o[k] = 0.0f;
    const int mats[6] = { 0, 1, 0, 0, 1, 0 }, fronts[6] = { 1, 1, 0, 1, 0, 0 };
    int depth = 0, done = 0;
    for (int c = 0; c < 6; c++) {
        int inside, across;
        int t = gj_medium_interface(ps, opt, depth, mats[c], fronts[c], &inside, &across);
        o[3 * c] = (float)t;
        o[3 * c + 1] = (float)inside;
        o[3 * c + 2] = (float)across;
        if (t && !done && inside >= 0 && across >= 0) {
            done = 1;
            float ci = in[3 * i], si = sqrt(fmax(0.0f, 1.0f - ci * ci));
            float3 dir = (float3)(si, 0.0f, -ci), nrm = (float3)(0.0f, 0.0f, 1.0f);
            float2 n_a = (float2)(index_of(opt, inside), 0.0f), n_b = (float2)(index_of(opt, across), 0.0f);
            cmat3 T, J;
            float3 wi;
            float w;
            int crossed = gj_dielectric_boundary(dir, nrm, n_a, n_b, 0.0f, 0, &T, &wi, &J, &w);
            float3 s = gj_fresnel_s_axis(-wi, nrm);
            float2 as = bilinear(s, J, s), ap = bilinear(gj_fresnel_p_axis(-dir, s), J, gj_fresnel_p_axis(-wi, s));
            o[18] = crossed ? -1.0f : as.x; o[19] = as.y; o[20] = ap.x; o[21] = ap.y;
            o[22] = 1.0f / w;
            crossed = gj_dielectric_boundary(dir, nrm, n_a, n_b, 0.99999994f, 0, &T, &wi, &J, &w);
            o[29] = crossed ? -dot(wi, nrm) : 0.0f;
            if (crossed) {
                s = gj_fresnel_s_axis(-wi, nrm);
                as = bilinear(s, J, s);
                ap = bilinear(gj_fresnel_p_axis(-dir, s), J, gj_fresnel_p_axis(-wi, s));
                o[23] = as.x; o[24] = as.y; o[25] = ap.x; o[26] = ap.y;
                o[27] = w;
            }
            o[28] = dot(dir + 2.0f * ci * nrm, nrm);
            o[30] = (float)crossed;
        }
        depth = gj_medium_stack_cross(ps, opt, depth, mats[c], fronts[c]);
    }
}
/* A sheet's Jones matrix (render/sheet.h) for light along w through a sheet of geometric
 * normal ng: record i of `opt` (filled by the host). in: w (3), ng (3), lambda (nm).
 * out: J (9 complex, row-major). */
__kernel void eval_sheet(__global const gj_gpu_optics *opt, __global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 7 * i;
    cmat3 J = gj_sheet_jones(&opt[i], (float3)(a[0], a[1], a[2]), (float3)(a[3], a[4], a[5]), a[6]);
    for (int k = 0; k < 9; k++) {
        out[18 * i + 2 * k] = J.m[k].x;
        out[18 * i + 2 * k + 1] = J.m[k].y;
    }
}
#else
__kernel void eval_sheet(__global const double *opt, __global const double *in, __global double *out, int n)
{
    (void)opt; (void)in; (void)out; (void)n;
}
__kernel void eval_glass_of_water(__global double *extra, __global const double *in, __global double *out, int n)
{
    (void)extra; (void)in; (void)out; (void)n;
}
#endif
