/* Test kernels: dispersion, metals, thin elements and media, in the program's precision. */
#include "optics/dispersion.h"
#include "optics/elements.h"
#include "optics/fresnel.h"
#include "optics/media.h"
#include "optics/metal.h"

/* out per lambda: Sellmeier N-BK7, Cauchy (A=1.5046, B=0.0042, C=0), Abbe(n_d=1.5168, V=64.17) */
__kernel void eval_dispersion(__global const real *lambda, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    real l = lambda[i];
    real3 b = make_real3(R(1.03961212), R(0.231792344), R(1.01046945));
    real3 c = make_real3(R(0.00600069867), R(0.0200179144), R(103.560653));
    out[3 * i + 0] = gj_sellmeier(b, c, l);
    out[3 * i + 1] = gj_cauchy(R(1.5046), R(0.0042), R(0.0), l);
    out[3 * i + 2] = gj_abbe_ior(R(1.5168), R(20.0) / R(64.17), l);
}

/* in: (metal, lambda) pairs; out: n, k, and for Gulbrandsen: R(0) of the index from (r, g) */
__kernel void eval_metal(__global const float *nk, __global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    cplx m = gj_metal_ior(nk, (int)in[4 * i], in[4 * i + 1]);
    out[3 * i + 0] = m.x;
    out[3 * i + 1] = m.y;
    cplx q = gj_gulbrandsen_ior(in[4 * i + 2], in[4 * i + 3]);
    gj_fresnel f = gj_fresnel_interface(cx_real(R(1.0)), q, R(1.0));
    out[3 * i + 2] = cx_abs2(f.rs);
}

/* Intensity tr(J C J^H) of unpolarized unit light (C = P(w)/2) through J. */
GJ_INLINE real unpolarized_through(cmat3 j, real3 w)
{
    cmat3 c = cm3_scale(cm3_projector(w), R(0.5));
    return cm3_trace(cm3_mul(j, cm3_mul(c, cm3_adjoint(j)))).x;
}

/* Rotated axis in the xy plane. */
GJ_INLINE real3 axis_xy(real deg)
{
    real a = deg * R(0.017453292519943295);
    return make_real3(cos(a), sin(a), R(0.0));
}

/* Element configurations along w = -z (light travelling towards -z, sheets facing +z):
 * in: case, angle (deg), tilt of w (deg); out: intensity of unpolarized unit light */
__kernel void eval_elements(__global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    int kind = (int)in[3 * i];
    real ang = in[3 * i + 1];
    real tilt = in[3 * i + 2] * R(0.017453292519943295);
    real3 w = make_real3(sin(tilt), R(0.0), -cos(tilt));
    real3 nrm = make_real3(R(0.0), R(0.0), R(1.0));
    cmat3 p0 = gj_linear_polarizer(w, axis_xy(R(0.0)), R(1.0), R(0.0));
    cmat3 j = cm3_identity();
    if (kind == 0) { /* Malus: polarizer 0, then polarizer at ang */
        j = cm3_mul(gj_linear_polarizer(w, axis_xy(ang), R(1.0), R(0.0)), p0);
    } else if (kind == 1) { /* crossed polarizers with a half-wave plate at ang between */
        cmat3 h = gj_retarder(w, axis_xy(ang), R(3.141592653589793));
        j = cm3_mul(gj_linear_polarizer(w, axis_xy(R(90.0)), R(1.0), R(0.0)), cm3_mul(h, p0));
    } else if (kind == 2) { /* crossed polarizers with a quarter-wave plate at ang between */
        cmat3 q = gj_retarder(w, axis_xy(ang), R(1.5707963267948966));
        j = cm3_mul(gj_linear_polarizer(w, axis_xy(R(90.0)), R(1.0), R(0.0)), cm3_mul(q, p0));
    } else if (kind == 3 || kind == 4) {
        /* circular polarizer over a mirror (kind 3), or the same sheet flipped (kind 4):
         * light down through the sheet, mirror at normal-ish incidence, back up through it */
        real3 nn = kind == 3 ? nrm : -nrm;
        real3 fast = axis_xy(R(45.0));
        cmat3 down = gj_circular_polarizer(w, nn, axis_xy(R(0.0)), fast);
        real3 wr = make_real3(w.x, w.y, -w.z);
        real3 s = gj_fresnel_s_axis(w, nrm);
        cmat3 mirror = gj_interface_jones(w, wr, s, cx_real(R(-1.0)), cx_real(R(1.0)));
        cmat3 up = gj_circular_polarizer(wr, nn, axis_xy(R(0.0)), fast);
        j = cm3_mul(up, cm3_mul(mirror, down));
        w = make_real3(w.x, w.y, w.z); /* intensity is measured on the incident field */
    } else if (kind == 5) { /* real polarizer with extinction ratio 1e3, crossed */
        real tb = R(1.0) / sqrt(R(1000.0));
        cmat3 a = gj_linear_polarizer(w, axis_xy(R(0.0)), R(1.0), tb);
        cmat3 b = gj_linear_polarizer(w, axis_xy(ang), R(1.0), tb);
        j = cm3_mul(b, a);
    }
    out[i] = unpolarized_through(j, w);
}

/* Media: in: w (3), lambda, l; medium from `m`. out: X (18 reals, row-major re/im) */
__kernel void eval_medium(__global const gj_medium_desc *m, __global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 5 * i;
    real3 w = make_real3(a[0], a[1], a[2]);
    real lambda = a[3];
    real k0 = R(6.283185307179586) / (lambda * R(1e-9)); /* scene unit: metres */
    cmat3 x = gj_medium_segment(m + i, w, lambda, k0, a[4]);
    for (int k = 0; k < 9; k++) {
        out[18 * i + 2 * k] = x.m[k].x;
        out[18 * i + 2 * k + 1] = x.m[k].y;
    }
}
