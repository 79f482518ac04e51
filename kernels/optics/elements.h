/* Thin optical elements as 3-D Jones matrices acting on a field travelling along w
 * (unit): sheets on meshes, applied where a path or a shadow ray crosses them.
 *
 * Axes are given in world space (in the sheet's plane). Off-axis rays see the axes
 * projected onto the plane transverse to w (Korger et al. 2013, "The polarization
 * properties of a tilted polarizer", Opt. Express 21(22)): a_eff = normalize(P(w) a),
 * b_eff = w x a_eff. The matrices map transverse fields to transverse fields, and
 * kill the longitudinal part.
 *
 * Phase convention: a wave through thickness d of index n gains e^{i k0 n d}
 * (time dependence e^{-i w t}), so the slow axis of a retarder gains e^{+i delta/2}
 * relative to the mean and the fast axis e^{-i delta/2}. */
#ifndef GJ_OPTICS_ELEMENTS_H
#define GJ_OPTICS_ELEMENTS_H

#include "math/cmat3.h"

/* normalize(P(w) a); falls back to any transverse axis when a is along w. */
GJ_INLINE real3 gj_transverse_axis(real3 w, real3 a)
{
    real3 t = a - dot(a, w) * w;
    real len = length(t);
    if (len < R(1e-6)) {
        real3 h = fabs(w.x) < R(0.9) ? (real3)(R(1.0), R(0.0), R(0.0)) : (real3)(R(0.0), R(1.0), R(0.0));
        t = h - dot(h, w) * w;
        len = length(t);
    }
    return t / len;
}

/* J = t_pass a a^T + t_block b b^T: amplitude transmittances along the pass axis and the
 * blocking axis (an ideal polarizer has t_pass = 1, t_block = 0; a sheet with intensity
 * extinction ratio ER has t_block = t_pass / sqrt(ER)). */
GJ_INLINE cmat3 gj_linear_polarizer(real3 w, real3 axis, real t_pass, real t_block)
{
    real3 a = gj_transverse_axis(w, axis);
    real3 b = cross(w, a);
    return cm3_add(cm3_scale(cm3_outer_real(a, a), t_pass), cm3_scale(cm3_outer_real(b, b), t_block));
}

/* Linear retarder of retardance delta (radians) with fast axis `fast`:
 * J = e^{-i delta/2} f f^T + e^{+i delta/2} s s^T, s = w x f. */
GJ_INLINE cmat3 gj_retarder(real3 w, real3 fast, real delta)
{
    real3 f = gj_transverse_axis(w, fast);
    real3 s = cross(w, f);
    real c = cos(R(0.5) * delta), sn = sin(R(0.5) * delta);
    return cm3_add(cm3_cscale(cm3_outer_real(f, f), cx(c, -sn)), cm3_cscale(cm3_outer_real(s, s), cx(c, sn)));
}

/* Mitsuba 3's off-axis retarder (src/bsdfs/retarder.cpp: "delta *= abs(cos_theta(wi))",
 * a cosine falloff that approximates the angle-of-incidence behaviour): the retardance
 * for light along w (unit) through a sheet of normal n (any length) is delta |w . n| / |n|.
 * (A real plate's path length grows as 1/cos theta_t instead; this is the mode that agrees
 * with Mitsuba.) */
GJ_INLINE real gj_retardance_cos_falloff(real delta, real3 w, real3 n)
{
    real len = length(n);
    return len > R(0.0) ? delta * fabs(dot(w, n)) / len : delta;
}

/* A circular polarizer sheet: a linear polarizer (pass axis `axis`) on the front side
 * (the side `normal` points to) and a quarter-wave plate (fast axis `fast`, at 45 deg
 * to `axis`) behind it. Light arriving on the front (w . normal < 0) meets the
 * polarizer first, light from the back the plate first: a circular polarizer over a
 * mirror blocks its own reflection. */
GJ_INLINE cmat3 gj_circular_polarizer(real3 w, real3 normal, real3 axis, real3 fast)
{
    cmat3 pol = gj_linear_polarizer(w, axis, R(1.0), R(0.0));
    cmat3 qwp = gj_retarder(w, fast, R(1.5707963267948966));
    return dot(w, normal) < R(0.0) ? cm3_mul(qwp, pol) : cm3_mul(pol, qwp);
}

#endif
