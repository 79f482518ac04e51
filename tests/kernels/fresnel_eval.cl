/* Test kernels: Fresnel interfaces, thin films and interface Jones matrices, one row per
 * work-item, in the precision the program is built with (real). */
#include "optics/fresnel.h"
#include "optics/thinfilm.h"

/* out: rs, rp, ts, tp (re, im each), Rs, Rp, Ts, Tp */
GJ_INLINE void store_row(__global real *o, cplx n_i, cplx n_t, gj_fresnel f)
{
    o[0] = f.rs.x; o[1] = f.rs.y; o[2] = f.rp.x; o[3] = f.rp.y;
    o[4] = f.ts.x; o[5] = f.ts.y; o[6] = f.tp.x; o[7] = f.tp.y;
    o[8] = cx_abs2(f.rs);
    o[9] = cx_abs2(f.rp);
    o[10] = gj_fresnel_Ts(n_i, n_t, f);
    o[11] = gj_fresnel_Tp(n_i, n_t, f);
}

/* in: n_i, n_t (re, im), cos_i */
__kernel void eval_interface(__global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 4 * i;
    cplx n_i = cx_real(a[0]), n_t = cx(a[1], a[2]);
    gj_fresnel f = gj_fresnel_interface(n_i, n_t, a[3]);
    store_row(out + 12 * i, n_i, n_t, f);
}

/* in: n0, n1 (re, im), d_nm, n2 (re, im), lambda_nm, cos0 */
__kernel void eval_film(__global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 8 * i;
    cplx n0 = cx_real(a[0]), n1 = cx(a[1], a[2]), n2 = cx(a[4], a[5]);
    gj_fresnel f = gj_thin_film(n0, n1, n2, a[3], a[6], a[7]);
    store_row(out + 12 * i, n0, n2, f);
}

/* Energy and transversality of the 3-D interface Jones matrices.
 * in: w_i (3), normal (3), n_i, n_t, field (6: complex 3-vector, made transverse here)
 * out: |E|^2, |J_r E|^2, |J_t E|^2 (radiance-normalised t), |w_r . J_r E|, |w_t . J_t E| */
__kernel void eval_jones(__global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 14 * i;
    real3 w = make_real3(a[0], a[1], a[2]);
    real3 nrm = make_real3(a[3], a[4], a[5]);
    real eta_i = a[6], eta_t = a[7];
    cvec3 e = cv3(cx(a[8], a[9]), cx(a[10], a[11]), cx(a[12], a[13]));
    e = cm3_mul_vec(cm3_projector(w), e);
    real c = -(w.x * nrm.x + w.y * nrm.y + w.z * nrm.z); /* cos_i, normal faces the incident side */
    real3 wr = make_real3(w.x + R(2.0) * c * nrm.x, w.y + R(2.0) * c * nrm.y, w.z + R(2.0) * c * nrm.z);
    real eta = eta_i / eta_t;
    real k = R(1.0) - eta * eta * (R(1.0) - c * c);
    real ct = sqrt(fmax(k, R(0.0)));
    real3 wt = make_real3(eta * w.x + (eta * c - ct) * nrm.x, eta * w.y + (eta * c - ct) * nrm.y,
                          eta * w.z + (eta * c - ct) * nrm.z);
    cplx ni = cx_real(eta_i), nt = cx_real(eta_t);
    gj_fresnel f = gj_fresnel_interface(ni, nt, c);
    cplx ts, tp;
    gj_fresnel_radiance_t(ni, nt, f, &ts, &tp);
    real3 s = gj_fresnel_s_axis(w, nrm);
    cmat3 jr = gj_interface_jones(w, wr, s, f.rs, f.rp);
    cmat3 jt = gj_interface_jones(w, wt, s, ts, tp);
    cvec3 er = cm3_mul_vec(jr, e), et = cm3_mul_vec(jt, e);
    __global real *o = out + 5 * i;
    o[0] = cv3_norm2(e);
    o[1] = cv3_norm2(er);
    o[2] = k > R(0.0) ? cv3_norm2(et) : R(0.0);
    o[3] = cx_abs(cv3_dot_real(wr, er));
    o[4] = k > R(0.0) ? cx_abs(cv3_dot_real(wt, et)) : R(0.0);
}
