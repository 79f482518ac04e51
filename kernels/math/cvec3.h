/* Complex 3-vectors (fields, generalized Jones vectors), of lanes (real.h) like cplx. */
#ifndef GJ_MATH_CVEC3_H
#define GJ_MATH_CVEC3_H

#include "math/complex.h"

typedef struct {
    cplx x, y, z;
} cvec3;

GJ_INLINE cvec3 cv3(cplx x, cplx y, cplx z) { cvec3 v; v.x = x; v.y = y; v.z = z; return v; }

GJ_INLINE cvec3 cv3_zero(void) { return cv3(cx_zero(), cx_zero(), cx_zero()); }
/* A real vector as a complex one. */
GJ_INLINE cvec3 cv3_from_real(real3 v) { return cv3(cx_real(v.x), cx_real(v.y), cx_real(v.z)); }

GJ_INLINE cvec3 cv3_add(cvec3 a, cvec3 b)
{
    return cv3(cx_add(a.x, b.x), cx_add(a.y, b.y), cx_add(a.z, b.z));
}

GJ_INLINE cvec3 cv3_sub(cvec3 a, cvec3 b)
{
    return cv3(cx_sub(a.x, b.x), cx_sub(a.y, b.y), cx_sub(a.z, b.z));
}

GJ_INLINE cvec3 cv3_scale(cvec3 a, lreal s)
{
    return cv3(cx_scale(a.x, s), cx_scale(a.y, s), cx_scale(a.z, s));
}

GJ_INLINE cvec3 cv3_cscale(cvec3 a, cplx s)
{
    return cv3(cx_mul(a.x, s), cx_mul(a.y, s), cx_mul(a.z, s));
}

GJ_INLINE cvec3 cv3_conj(cvec3 a) { return cv3(cx_conj(a.x), cx_conj(a.y), cx_conj(a.z)); }

/* Hermitian inner product <a, b> = sum conj(a_i) b_i. */
GJ_INLINE cplx cv3_dot(cvec3 a, cvec3 b)
{
    return cx_add(cx_add(cx_conj_mul(a.x, b.x), cx_conj_mul(a.y, b.y)), cx_conj_mul(a.z, b.z));
}

/* Projection onto a real direction: sum w_i a_i (no conjugation). */
GJ_INLINE cplx cv3_dot_real(real3 w, cvec3 a)
{
    return cx_add(cx_add(cx_scale(a.x, w.x), cx_scale(a.y, w.y)), cx_scale(a.z, w.z));
}

/* |a|^2 */
GJ_INLINE lreal cv3_norm2(cvec3 a) { return cx_abs2(a.x) + cx_abs2(a.y) + cx_abs2(a.z); }
GJ_INLINE lreal cv3_norm(cvec3 a) { return l_sqrt(cv3_norm2(a)); }

#endif
