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

/* The geometry of a row of eval_jones / eval_iface_frobenius: in w_i (3), normal (3), n_i, n_t;
 * out the reflected and refracted directions, k = cos_t^2 (<= 0: total internal reflection), the
 * Fresnel amplitudes and the radiance-normalised transmission, and the s axis. */
typedef struct iface_row {
    real3 w, wr, wt, s;
    real k;
    gj_fresnel f;
    cplx ts, tp;
} iface_row;

GJ_INLINE iface_row iface_geometry(__global const real *a)
{
    iface_row g;
    real3 w = make_real3(a[0], a[1], a[2]);
    real3 nrm = make_real3(a[3], a[4], a[5]);
    real eta_i = a[6], eta_t = a[7];
    real c = -(w.x * nrm.x + w.y * nrm.y + w.z * nrm.z); /* cos_i, normal faces the incident side */
    g.w = w;
    g.wr = make_real3(w.x + R(2.0) * c * nrm.x, w.y + R(2.0) * c * nrm.y, w.z + R(2.0) * c * nrm.z);
    real eta = eta_i / eta_t;
    g.k = R(1.0) - eta * eta * (R(1.0) - c * c);
    real ct = sqrt(fmax(g.k, R(0.0)));
    g.wt = make_real3(eta * w.x + (eta * c - ct) * nrm.x, eta * w.y + (eta * c - ct) * nrm.y,
                      eta * w.z + (eta * c - ct) * nrm.z);
    cplx ni = cx_real(eta_i), nt = cx_real(eta_t);
    g.f = gj_fresnel_interface(ni, nt, c);
    gj_fresnel_radiance_t(ni, nt, g.f, &g.ts, &g.tp);
    g.s = gj_fresnel_s_axis(w, nrm);
    return g;
}

/* Energy and transversality of the 3-D interface Jones matrices.
 * in: w_i (3), normal (3), n_i, n_t, field (6: complex 3-vector, made transverse here)
 * out: |E|^2, |J_r E|^2, |J_t E|^2 (radiance-normalised t), |w_r . J_r E|, |w_t . J_t E| */
__kernel void eval_jones(__global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 14 * i;
    iface_row g = iface_geometry(a);
    real3 w = g.w, wr = g.wr, wt = g.wt, s = g.s;
    real k = g.k;
    gj_fresnel f = g.f;
    cplx ts = g.ts, tp = g.tp;
    cvec3 e = cv3(cx(a[8], a[9]), cx(a[10], a[11]), cx(a[12], a[13]));
    e = cm3_mul_vec(cm3_projector(w), e);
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

/* ||T J||_F^2 of the reflected and refracted interface-form J of eval_jones's geometry, from J's
 * factors (gj_times_iface_frobenius2: |a_s|^2 ||T s||^2 + |a_p|^2 ||T p_out||^2) and from the full
 * product cm3_mul(T, J). in: eval_jones's 14 reals (the field unused), then T (9 complex, row-major:
 * re, im); out: factors r, full r, factors t, full t (t: 0 at total internal reflection). */
__kernel void eval_iface_frobenius(__global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 32 * i;
    iface_row g = iface_geometry(a);
    cmat3 T;
    for (int k = 0; k < 9; k++)
        T.m[k] = cx(a[14 + 2 * k], a[15 + 2 * k]);
    gj_jones_iface jr = gj_interface_iface(g.w, g.wr, g.s, g.f.rs, g.f.rp);
    gj_jones_iface jt = gj_interface_iface(g.w, g.wt, g.s, g.ts, g.tp);
    __global real *o = out + 4 * i;
    o[0] = gj_times_iface_frobenius2(&T, jr);
    o[1] = cm3_frobenius2(cm3_mul(T, gj_jones_iface_matrix(jr)));
    o[2] = g.k > R(0.0) ? gj_times_iface_frobenius2(&T, jt) : R(0.0);
    o[3] = g.k > R(0.0) ? cm3_frobenius2(cm3_mul(T, gj_jones_iface_matrix(jt))) : R(0.0);
}
