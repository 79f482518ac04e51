/* The polarization part of the path state (PHYSICS.md s. 2): the Jones transfer
 * matrix T (3x3 complex, the path state's field T: 9 (re, im) pairs, row-major),
 * the depolarizing-vertex rule and the Stokes vector of a coherency matrix in the
 * sensor frame.
 *
 * Stokes convention (sensor frame (e_x, e_y, k) right-handed, k = the direction
 * the light travels, toward the camera; e_x = camera right, e_y = camera up, both
 * made transverse to the pixel's ray): with field components E_x, E_y,
 *   S0 = |E_x|^2 + |E_y|^2,  S1 = |E_x|^2 - |E_y|^2,
 *   S2 = 2 Re(conj(E_x) E_y)  (+45 deg, between e_x and e_y, is S2 > 0),
 *   S3 = 2 Im(conj(E_x) E_y)  (the stokes_canonical of shared/reference/gjv).
 * For a coherency matrix C = <E E^H> these are sums over its field ensemble; the
 * matrices met here are C = T P(d) T^H / 2 = 1/2 sum_k (T s_k)(T s_k)^H with
 * (s_1, s_2) an orthonormal basis of the plane transverse to d, so the 3x3
 * products are never formed. */
#ifndef GJ_RENDER_JONES_PATH_H
#define GJ_RENDER_JONES_PATH_H

#include "render/path_state.h"
#include "sampling/warp.h"
#include "math/cmat3.h"
#include "optics/stokes.h"

typedef struct gj_cv3f { float2 x, y, z; } gj_cv3f;

GJ_INLINE float2 gj_cmulf(float2 a, float2 b) { return (float2)(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }

/* A v for a real v. */
GJ_INLINE gj_cv3f gj_cm3_apply_real(cmat3 A, float3 v)
{
    const float2 *t = A.m;
    gj_cv3f r;
    r.x = t[0] * v.x + t[1] * v.y + t[2] * v.z;
    r.y = t[3] * v.x + t[4] * v.y + t[5] * v.z;
    r.z = t[6] * v.x + t[7] * v.y + t[8] * v.z;
    return r;
}

/* T v for a real v. */
GJ_INLINE gj_cv3f gj_T_apply(gj_slot ps, float3 v) { return gj_cm3_apply_real(gj_get_T(ps), v); }

/* The sensor frame of a camera ray d (unit): e_x = right made transverse to d,
 * e_y = (-d) x e_x, so (e_x, e_y, -d) is right-handed for light travelling to
 * the camera along -d. */
GJ_INLINE void gj_sensor_frame(float3 d, float3 right, float3 *ex, float3 *ey)
{
    float3 x = right - dot(right, d) * d;
    float l = length(x);
    if (!(l > 1e-6f)) { float3 b; gj_onb(d, &x, &b); } else x /= l;
    *ex = x;
    *ey = cross(-d, x);
}

/* The sensor Stokes vector (frame ex, ey) of the coherency (a a^H + b b^H) / 2 of two fields. */
GJ_INLINE float4 gj_stokes_of_field_pair(gj_cv3f a, gj_cv3f b, float3 ex, float3 ey)
{
    float2 ax = a.x * ex.x + a.y * ex.y + a.z * ex.z, ay = a.x * ey.x + a.y * ey.y + a.z * ey.z;
    float2 bx = b.x * ex.x + b.y * ex.y + b.z * ex.z, by = b.x * ey.x + b.y * ey.y + b.z * ey.z;
    float xx = dot(ax, ax) + dot(bx, bx), yy = dot(ay, ay) + dot(by, by);
    /* conj(E_x) E_y summed over the two fields. */
    float2 xy = (float2)(ax.x * ay.x + ax.y * ay.y, ax.x * ay.y - ax.y * ay.x)
              + (float2)(bx.x * by.x + bx.y * by.y, bx.x * by.y - bx.y * by.x);
    return 0.5f * (float4)(xx + yy, xx - yy, 2.0f * xy.x, 2.0f * xy.y);
}

/* gj_coherency_anchor (below) for unpolarized light along d, C = P(d)/2 = (s1 s1^T + s2 s2^T)/2
 * (s1, s2 orthonormal, across d): A C A^H = ((A s1)(A s1)^H + (A s2)(A s2)^H)/2, from two
 * complex-by-real matrix-vector products instead of two 3x3 complex products. *k_out gets
 * ||A P(d)||_F^2 / 2 = trace(A C A^H) (the factor of the later-depolarizing rule). */
GJ_INLINE float4 gj_projector_anchor(gj_slot ps, int depolarized, float w, cmat3 A, float3 d, float3 cam_right,
                                     float *k_out)
{
    float3 s1, s2;
    gj_onb(d, &s1, &s2);
    gj_cv3f a = gj_cm3_apply_real(A, s1), b = gj_cm3_apply_real(A, s2);
    float k = 0.5f * (dot(a.x, a.x) + dot(a.y, a.y) + dot(a.z, a.z) + dot(b.x, b.x) + dot(b.y, b.y) + dot(b.z, b.z));
    *k_out = k;
    if (depolarized) return w * k * gj_get_stokes(ps);
    float3 ex, ey;
    gj_sensor_frame(gj_get_cam_dir(ps), cam_right, &ex, &ey);
    return w * gj_stokes_of_field_pair(a, b, ex, ey);
}

/* The anchor of the current vertex: the sensor Stokes vector that unpolarized
 * light of unit intensity leaving the vertex along d (toward the camera side,
 * either sign) produces, times the path weight:
 *   before any depolarizing vertex: w Stokes(T P(d) T^H / 2)  (sensor frame),
 *   after one: w ||T P(d)||_F^2 / 2 stokes_sensor.
 * *k_out gets ||T P(d)||_F^2 / 2 (the factor of the later-depolarizing rule). */
GJ_FORCE_INLINE float4 gj_vertex_anchor(gj_slot ps, uint flags, float3 d, float3 cam_right, float *k_out)
{
    float w = gj_get_w(ps);
#ifdef GJ_NO_POLARIZATION
    /* Scalar transport: intensity only, T is never formed. */
    (void)d; (void)cam_right;
    *k_out = 1.0f;
    return (flags & GJ_PATH_DEPOLARIZED) ? w * gj_get_stokes(ps) : (float4)(w, 0.0f, 0.0f, 0.0f);

#endif
    if ((flags & GJ_PATH_T_IDENTITY) && (flags & GJ_PATH_DEPOLARIZED)) {
        *k_out = 1.0f;
        return w * gj_get_stokes(ps);
    }
    if (flags & GJ_PATH_T_IDENTITY) {
        *k_out = 1.0f;
        /* C = P(d)/2, E components are real. */
        float3 s1, s2;
        gj_onb(d, &s1, &s2);
        float3 ex, ey;
        gj_sensor_frame(gj_get_cam_dir(ps), cam_right, &ex, &ey);
        float ax1 = dot(s1, ex), ay1 = dot(s1, ey), ax2 = dot(s2, ex), ay2 = dot(s2, ey);
        float xx = ax1 * ax1 + ax2 * ax2, yy = ay1 * ay1 + ay2 * ay2, xy = ax1 * ay1 + ax2 * ay2;
        return 0.5f * w * (float4)(xx + yy, xx - yy, 2.0f * xy, 0.0f);
    }
    return gj_projector_anchor(ps, flags & GJ_PATH_DEPOLARIZED, w, gj_get_T(ps), d, cam_right, k_out);
}


/* T as a matrix (the identity while GJ_PATH_T_IDENTITY is set). */
GJ_INLINE cmat3 gj_T_load(gj_slot ps, uint flags)
{
    if (flags & GJ_PATH_T_IDENTITY) return cm3_identity();
    return gj_get_T(ps);
}

/* T <- T J (a non-depolarizing event with Jones matrix J, PHYSICS.md s. 2); the
 * caller clears GJ_PATH_T_IDENTITY. */
GJ_INLINE void gj_T_mul(gj_slot ps, uint flags, cmat3 J)
{
    gj_set_T(ps, (flags & GJ_PATH_T_IDENTITY) ? J : cm3_mul(gj_T_load(ps, flags), J));
}

/* The sensor Stokes vector (times w) of light with coherency C (3x3) leaving the
 * current vertex toward the camera through the transfer matrix A (T, or T J of a
 * next-event term): Stokes(A C A^H) in the sensor frame before any depolarizing
 * vertex, trace(A C A^H) stokes_sensor after one (w: the path weight). */
GJ_INLINE float4 gj_coherency_anchor(gj_slot ps, int depolarized, float w, cmat3 A, cmat3 C, float3 cam_right)
{
    cmat3 D = cm3_mul(A, cm3_mul(C, cm3_adjoint(A)));
    if (depolarized) return (w * cm3_trace(D).x) * gj_get_stokes(ps);
    float3 ex, ey;
    gj_sensor_frame(gj_get_cam_dir(ps), cam_right, &ex, &ey);
    return w * stokes_of_coherency(D, ex, ey);
}

#endif
