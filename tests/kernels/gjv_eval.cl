/* Test kernel for generalized Jones vectors and Stokes parameters: one work-item per
 * case, in = (theta, phi, chi, psi), out = GJV_OUT reals:
 *   [0,9) C, [9,15) E0, [15,21) GJV, [21,24) k_dir, [24,28) Stokes of E0 in (x, y),
 *   [28,32) Stokes of GJV in (s, p) = first two columns of C, [32,36) Stokes of the
 *   coherency GJV GJV^H in (s, p), 36 |GJV|^2, 37 irradiance |GJV|^2/(2 zeta). */
#include "optics/gjv.h"
#include "optics/stokes.h"

#define GJV_OUT 38

GJ_INLINE void put_cvec3(global real *p, cvec3 v)
{
    p[0] = v.x.x; p[1] = v.x.y; p[2] = v.y.x; p[3] = v.y.y; p[4] = v.z.x; p[5] = v.z.y;
}

GJ_INLINE void put_real4(global real *p, real4 v)
{
    p[0] = v.x; p[1] = v.y; p[2] = v.z; p[3] = v.w;
}

kernel void gjv_eval(global const real *in, global real *out, uint n)
{
    uint i = get_global_id(0);
    if (i >= n)
        return;
    real theta = in[4 * i], phi = in[4 * i + 1], chi = in[4 * i + 2], psi = in[4 * i + 3];
    global real *o = out + GJV_OUT * i;
    cmat3 c = gjv_basis(theta, phi);
    for (int k = 0; k < 9; ++k)
        o[k] = c.m[k].x;
    cvec3 e0 = gjv_canonical(chi, psi);
    put_cvec3(o + 9, e0);
    cvec3 e = gjv_make(theta, phi, chi, psi);
    put_cvec3(o + 15, e);
    real3 k = gjv_direction(theta, phi);
    o[21] = k.x; o[22] = k.y; o[23] = k.z;
    put_real4(o + 24, stokes_of_field(e0, make_real3(R(1.0), R(0.0), R(0.0)), make_real3(R(0.0), R(1.0), R(0.0))));
    real3 s = make_real3(c.m[0].x, c.m[3].x, c.m[6].x), p = make_real3(c.m[1].x, c.m[4].x, c.m[7].x);
    put_real4(o + 28, stokes_of_field(e, s, p));
    put_real4(o + 32, stokes_of_coherency(cm3_outer(e, e), s, p));
    o[36] = cv3_norm2(e);
    o[37] = gjv_irradiance(e);
}
