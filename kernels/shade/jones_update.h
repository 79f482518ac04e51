/* Products of the path's transfer matrix T with the low-rank Jones matrices of the shade
 * stage, from their factors instead of a 3x3 complex product (cm3_mul: 27 complex
 * products, and on PoCL each call's by-value matrices copied into per-work-item arrays):
 *  - a segment in a plain medium: T a P(d), P(d) = I - d d^T (rank-1 update of T:
 *    a (T - (T d) d^T));
 *  - an interface-form Jones matrix J = r_s s s^T + r_p p_o p_i^T (materials/bsdf.h):
 *    T J = r_s (T s) s^T + r_p (T p_o) p_i^T.
 * Where T is the identity they give the matrices themselves, as before. The same products
 * in another order: they differ from cm3_mul's by float rounding only. */
#ifndef GJ_SHADE_JONES_UPDATE_H
#define GJ_SHADE_JONES_UPDATE_H

#include "materials/bsdf.h"
#include "render/jones_path.h"

/* Entry k (row-major) of the slot's T, read and written in place: a cmat3 copy of T (gj_get_T) stays
 * in memory on PoCL (one more per-work-item array of the work-group function). */
#define GJ_T_AT(ps, k) ((float2)(GJ_PS_AT(ps, GJ_PS_T + 2 * (k)), GJ_PS_AT(ps, GJ_PS_T + 2 * (k) + 1)))
#define GJ_T_SET(ps, k, v)                                                                             \
    {                                                                                                  \
        float2 v_ = (v);                                                                               \
        GJ_PS_AT(ps, GJ_PS_T + 2 * (k)) = v_.x;                                                        \
        GJ_PS_AT(ps, GJ_PS_T + 2 * (k) + 1) = v_.y;                                                    \
    }

/* T <- T a P(d) (a plain medium's segment along d: render/medium_transfer.h's projector times
 * its amplitude a); the caller clears GJ_PATH_T_IDENTITY. Row by row, without index arrays (on
 * PoCL a small array indexed in a loop stays in memory too). */
GJ_FORCE_INLINE void gj_T_times_projector(gj_slot ps, uint flags, float3 d, float a)
{
    if (flags & GJ_PATH_T_IDENTITY) {
        cmat3 X = cm3_projector(d);
        gj_set_T(ps, a != 1.0f ? cm3_scale(X, a) : X);
        return;
    }
#define GJ_TP_ROW(r)                                                                                   \
    {                                                                                                  \
        float2 t0 = GJ_T_AT(ps, 3 * r), t1 = GJ_T_AT(ps, 3 * r + 1), t2 = GJ_T_AT(ps, 3 * r + 2);      \
        float2 td = t0 * d.x + t1 * d.y + t2 * d.z;                                                    \
        GJ_T_SET(ps, 3 * r, (t0 - td * d.x) * a);                                                      \
        GJ_T_SET(ps, 3 * r + 1, (t1 - td * d.y) * a);                                                  \
        GJ_T_SET(ps, 3 * r + 2, (t2 - td * d.z) * a);                                                  \
    }
    GJ_TP_ROW(0)
    GJ_TP_ROW(1)
    GJ_TP_ROW(2)
#undef GJ_TP_ROW
}

/* T J for the interface-form J (T the identity where flags say so). */
GJ_FORCE_INLINE cmat3 gj_T_times_iface(gj_slot ps, uint flags, gj_jones_iface j)
{
    if (flags & GJ_PATH_T_IDENTITY) return gj_jones_iface_matrix(j);
    cmat3 M;
#define GJ_TJ_ROW(r)                                                                                   \
    {                                                                                                  \
        float2 t0 = GJ_T_AT(ps, 3 * r), t1 = GJ_T_AT(ps, 3 * r + 1), t2 = GJ_T_AT(ps, 3 * r + 2);      \
        float2 ra = gj_cmulf(j.a_s, t0 * j.s.x + t1 * j.s.y + t2 * j.s.z);                             \
        float2 rb = gj_cmulf(j.a_p, t0 * j.p_out.x + t1 * j.p_out.y + t2 * j.p_out.z);                 \
        M.m[3 * r] = ra * j.s.x + rb * j.p_in.x;                                                       \
        M.m[3 * r + 1] = ra * j.s.y + rb * j.p_in.y;                                                   \
        M.m[3 * r + 2] = ra * j.s.z + rb * j.p_in.z;                                                   \
    }
    GJ_TJ_ROW(0)
    GJ_TJ_ROW(1)
    GJ_TJ_ROW(2)
#undef GJ_TJ_ROW
    return M;
}

#undef GJ_T_AT
#undef GJ_T_SET

#endif
