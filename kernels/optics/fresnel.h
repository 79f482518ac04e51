/* Fresnel amplitude coefficients of a planar interface and the 3x3 Jones matrices of
 * reflection and transmission built from them (PHYSICS.md section 3; Born & Wolf,
 * Principles of Optics, 7th ed., section 1.5.2).
 *
 * Conventions (shared/reference/README.md section 5, the tmm package):
 *  - complex index n = eta + i*kappa, kappa >= 0 absorbing; time dependence exp(-i w t);
 *  - s is normal to the plane of incidence, the same for every wave; each wave w has its
 *    own p = w x s (PHYSICS.md). The reference uses p = s x w; both flips cancel in
 *    J = r_p p_r p_i^T, so the amplitude formulas below are the same in either frame
 *    (r_p = -r_s at normal incidence, a perfect mirror has r_s = -1, r_p = +1);
 *  - the normal components kz = n cos(theta) are taken on the branch that decays
 *    into the medium (Im kz > 0, or Re kz > 0 when kz is real), which covers
 *    absorbing media and total internal reflection alike.
 *
 * Everything is written with kz = n cos(theta) rather than angles, so that complex
 * angles (metals, evanescent waves, the inside of an absorbing film) need no special
 * case: for an incident medium n0 at angle theta0 the tangential invariant is
 * (n0 sin theta0)^2, and kz(n) = sqrt(n^2 - (n0 sin theta0)^2). */
#ifndef GJ_OPTICS_FRESNEL_H
#define GJ_OPTICS_FRESNEL_H

#include "math/cmat3.h"
#include "math/complex.h"
#include "math/cvec3.h"

/* Amplitude ratios (reflected / incident, transmitted / incident) of one interface. */
typedef struct gj_fresnel {
    cplx rs, rp, ts, tp;
    cplx kz_i, kz_t; /* n_i cos(theta_i), n_t cos(theta_t) */
} gj_fresnel;

/* kz = n cos(theta) = sqrt(n^2 - nsin2) on the decaying branch; nsin2 = (n0 sin theta0)^2.
 * Where Re(n^2 - nsin2) >= 0 the wave propagates: the principal root (Re kz >= 0). For a real
 * nsin2 that is the decaying branch too (Im(n^2) = 2 n kappa >= 0), so nothing changes there;
 * nsin2 is complex only when the light comes from an absorbing medium (an inhomogeneous wave:
 * Im nsin2 = 2 n0 kappa0 sin^2), whose root in a lossless medium has a tiny negative
 * imaginary part that is no growth into it: choosing Im > 0 there turned the transmitted wave
 * backward (Re kz < 0, T < 0: no light left an absorbing medium through an oblique boundary).
 * Evanescent (Re < 0, total internal reflection, metals): Im kz > 0. */
GJ_INLINE cplx gj_kz(cplx n, cplx nsin2)
{
    cplx z = cx_sub(cx_mul(n, n), nsin2);
    cplx w = cx_sqrt(z);   /* principal: Re w >= 0 */
    if (z.x >= R(0.0)) return w;
    if (w.y < R(0.0) || (w.y == R(0.0) && w.x < R(0.0)))
        w = cx_neg(w);
    return w;
}

/* Interface coefficients from the indices and normal components of both sides:
 *   r_s = (kz_i - kz_t)/(kz_i + kz_t),            t_s = 2 kz_i/(kz_i + kz_t),
 *   r_p = (n_t^2 kz_i - n_i^2 kz_t)/(n_t^2 kz_i + n_i^2 kz_t),
 *   t_p = 2 n_i n_t kz_i/(n_t^2 kz_i + n_i^2 kz_t),
 * which are Born & Wolf's (n_i cos_i - n_t cos_t)/(...) etc. with cos = kz/n. */
GJ_INLINE gj_fresnel gj_fresnel_kz(cplx n_i, cplx n_t, cplx kz_i, cplx kz_t)
{
    gj_fresnel f;
    cplx ds = cx_add(kz_i, kz_t);
    f.rs = cx_div(cx_sub(kz_i, kz_t), ds);
    f.ts = cx_div(cx_scale(kz_i, R(2.0)), ds);
    cplx a = cx_mul(cx_mul(n_t, n_t), kz_i);
    cplx b = cx_mul(cx_mul(n_i, n_i), kz_t);
    cplx dp = cx_add(a, b);
    f.rp = cx_div(cx_sub(a, b), dp);
    f.tp = cx_div(cx_scale(cx_mul(cx_mul(n_i, n_t), kz_i), R(2.0)), dp);
    f.kz_i = kz_i;
    f.kz_t = kz_t;
    return f;
}

/* Interface from medium n_i (lossless or not) into n_t at incidence cos_i in [0, 1]. */
GJ_INLINE gj_fresnel gj_fresnel_interface(cplx n_i, cplx n_t, real cos_i)
{
    real sin2 = fmax(R(0.0), (R(1.0) - cos_i) * (R(1.0) + cos_i));
    cplx nsin2 = cx_scale(cx_mul(n_i, n_i), sin2);
    cplx kz_i = cx_scale(n_i, cos_i);
    return gj_fresnel_kz(n_i, n_t, kz_i, gj_kz(n_t, nsin2));
}

/* Power fractions (tmm's definitions): R = |r|^2,
 * T_s = |t_s|^2 Re(kz_t)/Re(kz_i), T_p = |t_p|^2 Re(n_t conj(cos_t)) / Re(n_i conj(cos_i)).
 * For a lossless interface R + T = 1. */
GJ_INLINE real gj_fresnel_Ts(cplx n_i, cplx n_t, gj_fresnel f)
{
    (void)n_i;
    (void)n_t;
    return cx_abs2(f.ts) * f.kz_t.x / f.kz_i.x;
}

GJ_INLINE real gj_fresnel_Tp(cplx n_i, cplx n_t, gj_fresnel f)
{
    /* n conj(cos) = n conj(kz / n) = |n|^2 conj(kz) / conj(n)... written as n * conj(kz/n). */
    cplx cos_t = cx_div(f.kz_t, n_t), cos_i = cx_div(f.kz_i, n_i);
    real num = cx_mul(n_t, cx_conj(cos_t)).x;
    real den = cx_mul(n_i, cx_conj(cos_i)).x;
    return cx_abs2(f.tp) * num / den;
}

/* Transmitted amplitudes normalised for radiance transport: |t'|^2 = T, so that
 * |r|^2 + |t'|^2 = 1 for each polarization of a lossless interface (the Jones matrix of
 * transmission then conserves energy flux; the (n_t/n_i)^2 compression of radiance is
 * applied by the caller, as in pbrt-v4). Zero beyond the critical angle. */
GJ_INLINE void gj_fresnel_radiance_t(cplx n_i, cplx n_t, gj_fresnel f, cplx *ts, cplx *tp)
{
    real Ts = gj_fresnel_Ts(n_i, n_t, f), Tp = gj_fresnel_Tp(n_i, n_t, f);
    real as = cx_abs2(f.ts), ap = cx_abs2(f.tp);
    *ts = (as > R(0.0) && Ts > R(0.0)) ? cx_scale(f.ts, sqrt(Ts / as)) : cx_zero();
    *tp = (ap > R(0.0) && Tp > R(0.0)) ? cx_scale(f.tp, sqrt(Tp / ap)) : cx_zero();
}

/* The s direction of the plane of incidence for travel direction w onto a surface
 * with normal n: normalize(w x n); at normal incidence any unit vector transverse to w. */
GJ_INLINE real3 gj_fresnel_s_axis(real3 w, real3 n)
{
    real3 s = make_real3(w.y * n.z - w.z * n.y, w.z * n.x - w.x * n.z, w.x * n.y - w.y * n.x);
    real len2 = s.x * s.x + s.y * s.y + s.z * s.z;
    if (len2 < R(1e-12)) {
        /* Frisvad-style orthonormal vector to w (Duff et al. 2017, "Building an orthonormal basis, revisited") */
        real sign = copysign(R(1.0), w.z);
        real a = R(-1.0) / (sign + w.z);
        real b = w.x * w.y * a;
        s = make_real3(b, sign + w.y * w.y * a, -w.y);
        len2 = s.x * s.x + s.y * s.y + s.z * s.z;
    }
    real inv = R(1.0) / sqrt(len2);
    return make_real3(s.x * inv, s.y * inv, s.z * inv);
}

/* p = w x s (PHYSICS.md section 1). */
GJ_INLINE real3 gj_fresnel_p_axis(real3 w, real3 s)
{
    return make_real3(w.y * s.z - w.z * s.y, w.z * s.x - w.x * s.z, w.x * s.y - w.y * s.x);
}

/* An interface-form Jones matrix by its factors, J = a_s s s^T + a_p p_out p_in^T (s, p_in
 * orthonormal, as are s, p_out): the products with it need no 3x3 complex product. */
typedef struct gj_jones_iface {
    real3 s, p_in, p_out;
    cplx a_s, a_p;
} gj_jones_iface;

/* The full 3x3 matrix of an interface-form J. */
GJ_INLINE cmat3 gj_jones_iface_matrix(gj_jones_iface j)
{
    return cm3_add(cm3_cscale(cm3_outer_real(j.s, j.s), j.a_s),
                   cm3_cscale(cm3_outer_real(j.p_out, j.p_in), j.a_p));
}

/* The Jones matrix mapping the field of a wave travelling along w_in to the field of the
 * outgoing wave along w_out, with amplitudes (a_s, a_p) in the frames (s, w x s), by its
 * factors: J = a_s s s^T + a_p p_out p_in^T. */
GJ_INLINE gj_jones_iface gj_interface_iface(real3 w_in, real3 w_out, real3 s, cplx a_s, cplx a_p)
{
    gj_jones_iface j;
    j.s = s;
    j.p_in = gj_fresnel_p_axis(w_in, s);
    j.p_out = gj_fresnel_p_axis(w_out, s);
    j.a_s = a_s;
    j.a_p = a_p;
    return j;
}

/* The same as the full matrix. */
GJ_INLINE cmat3 gj_interface_jones(real3 w_in, real3 w_out, real3 s, cplx a_s, cplx a_p)
{
    return gj_jones_iface_matrix(gj_interface_iface(w_in, w_out, s, a_s, a_p));
}

/* ||T J||_F^2 for an interface-form J: T J = a_s (T s) s^T + a_p (T p_out) p_in^T, and with s,
 * p_in orthonormal the cross term's trace vanishes: |a_s|^2 ||T s||^2 + |a_p|^2 ||T p_out||^2
 * (two complex-by-real matrix-vector products instead of a 3x3 complex product). */
GJ_INLINE lreal gj_times_iface_frobenius2(const cmat3 *T, gj_jones_iface j)
{
    lreal ns = R(0.0), np = R(0.0);
    GJ_UNROLL for (int r = 0; r < 3; r++) {
        cplx ts = cx_add(cx_add(cx_scale(T->m[3 * r], j.s.x), cx_scale(T->m[3 * r + 1], j.s.y)),
                         cx_scale(T->m[3 * r + 2], j.s.z));
        cplx tp = cx_add(cx_add(cx_scale(T->m[3 * r], j.p_out.x), cx_scale(T->m[3 * r + 1], j.p_out.y)),
                         cx_scale(T->m[3 * r + 2], j.p_out.z));
        ns += cx_abs2(ts);
        np += cx_abs2(tp);
    }
    return cx_abs2(j.a_s) * ns + cx_abs2(j.a_p) * np;
}

#endif
