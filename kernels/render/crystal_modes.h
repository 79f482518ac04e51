/* The crystal of a boundary with double refraction and its two modes, for the renderer
 * (render/birefringent_boundary.h) and the light tracer (stages/trace.cl): one interface over
 * optics/uniaxial.h (the default build, -DGJ_DOUBLE_REFRACTION) and optics/biaxial.h (programs
 * built also with -DGJ_BIAXIAL_REFRACTION, for scenes with a biaxial crystal with double
 * refraction; there every crystal, uniaxial ones included, goes through the biaxial solver, its
 * special case: the two agree to 3e-7 in float, tests/test_cl_biaxial.c). The biaxial results
 * are given in the uniaxial structs: "o" is mode 0 (the lower index), "e" mode 1 (the higher);
 * a path's GJ_PATH_MODE_E flag is mode 1. An evanescent mode (entering from a denser medium
 * past its critical angle, or a reflected mode inside past its own) is solved with its complex
 * field and carries no flux (its events have weight 0). */
#ifndef GJ_RENDER_CRYSTAL_MODES_H
#define GJ_RENDER_CRYSTAL_MODES_H

#include "optics/media.h"
#include "optics/uniaxial.h"
#ifdef GJ_BIAXIAL_REFRACTION
#include "optics/biaxial.h"
#endif

#ifndef GJ_BIAXIAL_REFRACTION

/* The crystal at one wavelength: optic axis c (unit), n_o, n_e. */
typedef struct gj_crystal {
    float3 c;
    float n_o, n_e;
} gj_crystal;

GJ_INLINE gj_crystal gj_crystal_at(__global const gj_medium_desc *m, float lambda)
{
    gj_crystal x;
    x.c = normalize((float3)(m->axes[6], m->axes[7], m->axes[8]));
    x.n_o = gj_medium_axis_index(m, 0, lambda);
    x.n_e = gj_medium_axis_index(m, 2, lambda);
    return x;
}

/* The wave vector of mode `mode` whose ray is along the unit S: o: n_o S; e: M^-1 S scaled onto
 * k^T M k = 1 (M^-1 = n_e^2 I + (n_o^2 - n_e^2) c c^T). */
GJ_INLINE float3 gj_crystal_k_of_ray(gj_crystal x, int mode, float3 S)
{
    if (!mode) return x.n_o * S;
    float3 v = x.n_e * x.n_e * S + (x.n_o * x.n_o - x.n_e * x.n_e) * dot(x.c, S) * x.c;
    return v / sqrt(dot(v, S));
}

/* alt: which of the ray's wave vectors (biaxial, near an optic axis, where one ray direction
 * has two on one sheet: the path flag GJ_PATH_MODE_ALT); none for a uniaxial crystal. */
GJ_INLINE float3 gj_crystal_k_of_ray_alt(gj_crystal x, int mode, float3 S, int alt)
{
    (void)alt;
    return gj_crystal_k_of_ray(x, mode, S);
}

/* The alt of the mode's wave vector k whose ray is S. */
GJ_INLINE int gj_crystal_ray_alt(gj_crystal x, int mode, float3 S, float3 k)
{
    (void)x; (void)mode; (void)S; (void)k;
    return 0;
}

GJ_INLINE gj_uniaxial_waves gj_crystal_refract(float n1, float3 d, float3 N, gj_crystal x)
{
    return gj_uniaxial_refract(n1, d, N, x.c, x.n_o, x.n_e);
}

GJ_INLINE gj_uniaxial_exit gj_crystal_leave(float3 kt, int mode, float3 N, gj_crystal x, float n1)
{
    return gj_uniaxial_leave(kt, mode, N, x.c, x.n_o, x.n_e, n1);
}

/* The mode's radiance invariant (the n^2 of an isotropic medium). */
GJ_INLINE float gj_crystal_n2(gj_crystal x, float3 k, int mode)
{
    return gj_uniaxial_radiance_n2(k, mode, x.c, x.n_o, x.n_e);
}

/* Two crystals in contact: mode `mode` of xa (tangential kt, energy along N, the normal into xb)
 * onto xb (optics/uniaxial.h gj_uniaxial_pair_solve). */
GJ_INLINE gj_uniaxial_pair gj_crystal_pair(float3 kt, int mode, float3 N, gj_crystal xa, gj_crystal xb)
{
    return gj_uniaxial_pair_solve(kt, mode, N, xa.c, xa.n_o, xa.n_e, xb.c, xb.n_o, xb.n_e);
}

#else

typedef struct gj_crystal {
    gj_biaxial b;
} gj_crystal;

/* The principal axes (rows of axes[]) and indices of any medium description (uniaxial: the
 * optic axis is row 2, rows 0 and 1 complete the basis, indices n_o, n_o, n_e). */
GJ_INLINE gj_crystal gj_crystal_at(__global const gj_medium_desc *m, float lambda)
{
    gj_crystal x;
    float3 a0 = normalize((float3)(m->axes[0], m->axes[1], m->axes[2]));
    float3 a1 = normalize((float3)(m->axes[3], m->axes[4], m->axes[5]));
    float3 a2 = normalize((float3)(m->axes[6], m->axes[7], m->axes[8]));
    x.b = gj_biaxial_make(a0, a1, a2, gj_medium_axis_index(m, 0, lambda), gj_medium_axis_index(m, 1, lambda),
                          gj_medium_axis_index(m, 2, lambda));
    return x;
}

GJ_INLINE float3 gj_crystal_k_of_ray(gj_crystal x, int mode, float3 S) { return gj_biaxial_k_of_ray(x.b, mode, S); }

/* alt: the second of the ray's two wave vectors on the mode's sheet (near an optic axis). */
GJ_INLINE float3 gj_crystal_k_of_ray_alt(gj_crystal x, int mode, float3 S, int alt)
{
    float3 o, k = gj_biaxial_k_of_ray2(x.b, mode, S, &o);
    return alt ? o : k;
}

GJ_INLINE int gj_crystal_ray_alt(gj_crystal x, int mode, float3 S, float3 k)
{
    float3 o, k0 = gj_biaxial_k_of_ray2(x.b, mode, S, &o);
    float3 d0 = k0 - k, d1 = o - k;
    return dot(d1, d1) < dot(d0, d0);
}

GJ_INLINE gj_uniaxial_waves gj_crystal_refract(float n1, float3 d, float3 N, gj_crystal x)
{
    gj_biaxial_waves b = gj_biaxial_refract(n1, d, N, x.b);
    gj_uniaxial_waves w;
    w.k_o = b.m0.k;
    w.k_e = b.m1.k;
    w.ray_o = b.m0.ray;
    w.ray_e = b.m1.ray;
    w.e_o = b.m0.e;
    w.e_e = b.m1.e;
    w.s = b.s;
    w.p_i = b.p_i;
    w.p_r = b.p_r;
    w.r_ss = b.r_ss;
    w.r_sp = b.r_sp;
    w.r_ps = b.r_ps;
    w.r_pp = b.r_pp;
    w.t_so = b.t_s0;
    w.t_se = b.t_s1;
    w.t_po = b.t_p0;
    w.t_pe = b.t_p1;
    w.flux_i = b.flux_i;
    w.flux_r = b.flux_i;
    w.flux_o = b.m0.flux;
    w.flux_e = b.m1.flux;
    w.valid = b.valid;
    w.prop = b.prop;
    w.tir = b.tir;
    return w;
}

GJ_INLINE gj_uniaxial_exit gj_crystal_leave(float3 kt, int mode, float3 N, gj_crystal x, float n1)
{
    gj_biaxial_exit b = gj_biaxial_leave(kt, mode, N, x.b, n1);
    gj_uniaxial_exit e;
    e.k_i = b.mi.k;
    e.e_i = b.mi.e;
    e.d_t = b.d_t;
    e.s = b.s;
    e.p_t = b.p_t;
    e.k_ro = b.r0.k;
    e.k_re = b.r1.k;
    e.e_ro = b.r0.e;
    e.e_re = b.r1.e;
    e.t_s = b.t_s;
    e.t_p = b.t_p;
    e.r_o = b.r_0;
    e.r_e = b.r_1;
    e.flux_i = b.mi.flux;
    e.flux_t = b.flux_t;
    e.flux_ro = b.r0.flux;
    e.flux_re = b.r1.flux;
    e.valid = b.valid;
    e.tir = b.tir;
    return e;
}

GJ_INLINE float gj_crystal_n2(gj_crystal x, float3 k, int mode) { return gj_biaxial_radiance_n2(x.b, k, mode); }

/* Two crystals in contact (optics/biaxial.h gj_biaxial_pair_solve), in the uniaxial struct. */
GJ_INLINE gj_uniaxial_pair gj_crystal_pair(float3 kt, int mode, float3 N, gj_crystal xa, gj_crystal xb)
{
    return gj_biaxial_pair_solve(kt, mode, N, xa.b, xb.b);
}

#endif

#endif
