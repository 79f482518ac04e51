/* The closed-form GJM of gjm.h on GJ_LANES lanes (math/real_lanes.h): exp(i l (g I + A))
 * for GJ_LANES independent media per work-item, in floatN / doubleN.
 *
 * Same algorithm, same numerical safeguards and the same operations as gjm.h, step by
 * step (float-float characteristic polynomial by Dot2, Cardano with the larger-modulus
 * sign, one float-float Newton step on the most isolated root, exact deflation with a
 * float-float square root, the phase-diameter test, Taylor series for clusters, sinh
 * series for close pairs, float-float phase reduction of every node). Each data-dependent
 * choice of the scalar code becomes a per-lane select:
 *  - A = 0, u = 0 (all roots 0), zero divisors in the Newton steps: both sides computed,
 *    the special value selected (the other side may hold NaN, never selected);
 *  - Cardano's sign, the most isolated root, the node order: selects among the candidates;
 *  - cluster (Taylor) or not, close pair (sinh series) or not: each side evaluated only
 *    when some lane of the group needs it (lane-uniform any()), then selected.
 * So a group costs its straight-line part plus both sides of the cluster test only where
 * its lanes disagree. Results match the scalar kernel lane by lane (test_cl_gjm). */
#ifndef GJ_OPTICS_GJM_LANES_H
#define GJ_OPTICS_GJM_LANES_H

#include "math/cmat3_lanes.h"
#include "math/ff_lanes.h"
#include "optics/gjm.h"

/* gjm_coefs on lanes (gjm.h order) */
typedef struct {
    lcplx c[9];
} lgjm_coefs;

GJL_INLINE lcmat3 lgjm_traceless_part(lgjm_coefs k)
{
    lcmat3 a;
    lcplx qz3 = lc_scale(k.c[GJM_QZ], l_bc(R(1.0) / R(3.0)));
    lreal one_half = l_bc(R(0.5)), two = l_bc(R(2.0));
    a.m[0] = lc_scale(lc_add(k.c[GJM_QXY], lc_scale(qz3, two)), one_half);
    a.m[4] = lc_scale(lc_sub(lc_scale(qz3, two), k.c[GJM_QXY]), one_half);
    a.m[8] = lc_scale(qz3, l_bc(R(-2.0)));
    a.m[1] = lc_scale(lc_sub(k.c[GJM_UXY], lc_mul_i(k.c[GJM_VXY])), one_half);
    a.m[3] = lc_scale(lc_add(k.c[GJM_UXY], lc_mul_i(k.c[GJM_VXY])), one_half);
    a.m[2] = lc_scale(lc_sub(k.c[GJM_UXZ], lc_mul_i(k.c[GJM_VXZ])), one_half);
    a.m[6] = lc_scale(lc_add(k.c[GJM_UXZ], lc_mul_i(k.c[GJM_VXZ])), one_half);
    a.m[5] = lc_scale(lc_sub(k.c[GJM_UYZ], lc_mul_i(k.c[GJM_VYZ])), one_half);
    a.m[7] = lc_scale(lc_add(k.c[GJM_UYZ], lc_mul_i(k.c[GJM_VYZ])), one_half);
    return a;
}

/* gjm_sqrt_scaled: 0 where a = 0 */
GJL_INLINE lcplx lgjm_sqrt_scaled(lcplx a)
{
    lreal m = l_sqrt(a.x * a.x + a.y * a.y);
    lreal t = l_sqrt((l_fabs(a.x) + m) * R(0.5));
    lreal q = a.y / (R(2.0) * t); /* |q| = fabs(a.y) / (2 t) exactly: one division for both */
    lcplx pos = lc(t, q);
    lcplx neg = lc(l_fabs(q), l_copysign(t, a.y));
    return lc_sel(m == R(0.0), lc_zero(), lc_sel(a.x >= R(0.0), pos, neg));
}

/* gjm_cbrt_scaled: 0 where a = 0 */
GJL_INLINE lcplx lgjm_cbrt_scaled(lcplx a)
{
    lreal m2 = a.x * a.x + a.y * a.y;
    lcplx u = lc_scale(lc_expi(l_atan2(a.y, a.x) / R(3.0)), l_cbrt(l_sqrt(m2)));
    return lc_sel(m2 == R(0.0), lc_zero(), u);
}

/* gjm_eigenvalues_traceless on lanes */
GJL_INLINE void lgjm_eigenvalues_traceless(lcmat3 a_in, lffc lam[3])
{
    lreal amax = l_bc(R(0.0));
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        amax = l_fmax(amax, l_fmax(l_fabs(a_in.m[k].x), l_fabs(a_in.m[k].y)));
    lmask all_zero = amax == R(0.0);
    lint e = l_ilogb(l_sel(all_zero, l_bc(R(1.0)), amax));
    lcmat3 a = lcm3_scale(lcm3_scale(a_in, l_pow2(-e / 2)), l_pow2(-e + e / 2));
    lreal back = l_pow2(e);

    /* Q = tr(A^2)/2, R = det(A) by Dot2 (as gjm.h) */
    lff_acc qre = lff_acc_zero(), qim = lff_acc_zero();
    GJ_UNROLL
    for (int i = 0; i < 3; ++i) {
        lcplx d = a.m[4 * i];
        qre = lff_acc_prod(qre, R(0.5) * d.x, d.x);
        qre = lff_acc_prod(qre, -R(0.5) * d.y, d.y);
        qim = lff_acc_prod(qim, d.x, d.y);
    }
    GJ_UNROLL
    for (int k = 0; k < 3; ++k) {
        int ij = k == 0 ? 1 : (k == 1 ? 2 : 5), ji = k == 0 ? 3 : (k == 1 ? 6 : 7);
        lcplx x = a.m[ij], y = a.m[ji];
        qre = lff_acc_prod(qre, x.x, y.x);
        qre = lff_acc_prod(qre, -x.y, y.y);
        qim = lff_acc_prod(qim, x.x, y.y);
        qim = lff_acc_prod(qim, x.y, y.x);
    }
    lffc Q = lffc_make(lff_acc_value(qre), lff_acc_value(qim));
    lff_acc dre = lff_acc_zero(), dim = lff_acc_zero();
    GJ_UNROLL
    for (int k = 0; k < 3; ++k) {
        int c1 = k == 0 ? 1 : 0, c2 = k == 2 ? 1 : 2;
        lcplx p11 = a.m[3 + c1], p12 = a.m[3 + c2], p21 = a.m[6 + c1], p22 = a.m[6 + c2];
        lff_acc mre = lff_acc_zero(), mim = lff_acc_zero();
        mre = lff_acc_prod(mre, p11.x, p22.x);
        mre = lff_acc_prod(mre, -p11.y, p22.y);
        mre = lff_acc_prod(mre, -p12.x, p21.x);
        mre = lff_acc_prod(mre, p12.y, p21.y);
        mim = lff_acc_prod(mim, p11.x, p22.y);
        mim = lff_acc_prod(mim, p11.y, p22.x);
        mim = lff_acc_prod(mim, -p12.x, p21.y);
        mim = lff_acc_prod(mim, -p12.y, p21.x);
        lffr mr = lff_acc_value(mre), mi = lff_acc_value(mim);
        lcplx s = a.m[k];
        if (k == 1)
            s = lc_neg(s);
        dre = lff_acc_prod_ff(dre, mr, s.x);
        dre = lff_acc_prod_ff(dre, mi, -s.y);
        dim = lff_acc_prod_ff(dim, mr, s.y);
        dim = lff_acc_prod_ff(dim, mi, s.x);
    }
    lffc Rd = lffc_make(lff_acc_value(dre), lff_acc_value(dim));

    /* 1. Cardano, the sign of the square root per lane */
    lcplx qc = lc_scale(lffc_to(Q), l_bc(R(1.0) / R(3.0))), rc = lc_scale(lffc_to(Rd), l_bc(R(0.5)));
    lcplx sc = lgjm_sqrt_scaled(lc_sub(lc_mul(rc, rc), lc_mul(lc_mul(qc, qc), qc)));
    lcplx w = lc_sel(rc.x * sc.x + rc.y * sc.y >= R(0.0), lc_add(rc, sc), lc_sub(rc, sc));
    lcplx u = lgjm_cbrt_scaled(w);
    /* lanes with u = 0 (q = r = 0) or A = 0: all roots 0, selected at the end */
    lmask zero = all_zero | ((u.x == R(0.0)) & (u.y == R(0.0)));
    lcplx v = lc_div(qc, u);
    lcplx om = lc_bc(cx(R(-0.5), GJ_FF_SQRT3_2_HI)), omc = lc_conj(om);
    lcplx l0 = lc_add(u, v);
    lcplx l1 = lc_add(lc_mul(u, om), lc_mul(v, omc));
    lcplx l2 = lc_add(lc_mul(u, omc), lc_mul(v, om));

    /* 2. the most isolated root, one float-float Newton step */
    lreal d01 = lc_abs2(lc_sub(l0, l1)), d02 = lc_abs2(lc_sub(l0, l2)), d12 = lc_abs2(lc_sub(l1, l2));
    lreal i0 = l_fmin(d01, d02), i1 = l_fmin(d01, d12), i2 = l_fmin(d02, d12);
    lmask j0 = (i0 >= i1) & (i0 >= i2), j1 = i1 >= i2;
    lcplx x = lc_sel(j0, l0, lc_sel(j1, l1, l2));
    lffc x2 = lffc_mul_cc(x, x);
    lffc p = lffc_sub(lffc_mul_c(x2, x), lffc_add(lffc_mul_c(Q, x), Rd));
    lcplx dp = lc_sub(lc_scale(lffc_to(x2), l_bc(R(3.0))), lffc_to(Q));
    lffc lj = lffc_from(x);
    lmask dp_nonzero = (dp.x != R(0.0)) | (dp.y != R(0.0));
    lj = lffc_sel(dp_nonzero, lffc_add_c(lj, lc_neg(lc_div(lffc_to(p), dp))), lj);

    /* 3. the pair: -lj/2 +- sqrt(Q - 3 lj^2 / 4) */
    lffc disc = lffc_sub(Q, lffc_mul_r(lffc_mul(lj, lj), l_bc(R(0.75))));
    lcplx s0 = lgjm_sqrt_scaled(lffc_to(disc));
    lffc sq = lffc_from(s0);
    lmask s0_nonzero = (s0.x != R(0.0)) | (s0.y != R(0.0));
    sq = lffc_sel(s0_nonzero,
                  lffc_add_c(sq, lc_div(lffc_to(lffc_sub(disc, lffc_mul_cc(s0, s0))), lc_scale(s0, l_bc(R(2.0))))),
                  sq);
    lffc mid = lffc_ldexp(lj, l_bc(R(-0.5)));
    lffc z = lffc_zero();
    lam[0] = lffc_sel(zero, z, lffc_ldexp(lj, back));
    lam[1] = lffc_sel(zero, z, lffc_ldexp(lffc_add(mid, sq), back));
    lam[2] = lffc_sel(zero, z, lffc_ldexp(lffc_sub(mid, sq), back));
}

/* gjm_sinhc_series on lanes */
GJL_INLINE lcplx lgjm_sinhc_series(lcplx h)
{
    lcplx h2 = lc_mul(h, h);
    lcplx s = lc_one();
    GJ_UNROLL
    for (int k = GJM_SINHC_TERMS; k >= 1; --k)
        s = lc_add(lc_one(), lc_scale(lc_mul(h2, s), l_bc(R(1.0) / (real)((2 * k) * (2 * k + 1)))));
    return s;
}

/* gjm_divdiff2 on lanes: each formula only when some lane needs it */
GJL_INLINE lcplx lgjm_divdiff2(lffc a, lffc b, lcplx ea, lcplx eb, lcplx dab)
{
    lmask far = lc_abs2(dab) >= R(1.0);
    lcplx r = lc_zero();
    if (l_any(far))
        r = lc_div(lc_sub(ea, eb), dab);
    if (l_any(!far)) {
        lcplx em = lffc_exp(lffc_ldexp(lffc_add(a, b), l_bc(R(0.5))));
        r = lc_sel(far, r, lc_mul(em, lgjm_sinhc_series(lc_scale(dab, l_bc(R(0.5))))));
    }
    return r;
}

/* gjm_exp_traceless on lanes: exp(i l (g I + A)), A traceless */
GJL_INLINE lcmat3 lgjm_exp_traceless(lcplx g, lcmat3 a, lreal l)
{
    lffc lam[3];
    lgjm_eigenvalues_traceless(a, lam);

    lcplx d01 = lc_scale(lc_mul_i(lffc_to(lffc_sub(lam[0], lam[1]))), l);
    lcplx d02 = lc_scale(lc_mul_i(lffc_to(lffc_sub(lam[0], lam[2]))), l);
    lcplx d12 = lc_scale(lc_mul_i(lffc_to(lffc_sub(lam[1], lam[2]))), l);
    lreal a01 = lc_abs2(d01), a02 = lc_abs2(d02), a12 = lc_abs2(d12);
    /* node order (n0, n1, n2): (0,2,1) where pair (0,1) is the most distant, (1,0,2)
     * where pair (1,2) is, else (0,1,2) */
    lmask p01 = (a01 >= a02) & (a01 >= a12);
    lmask p12 = ~p01 & (a12 >= a02) & (a12 >= a01);
    lffc ln0 = lffc_sel(p12, lam[1], lam[0]);
    lffc ln1 = lffc_sel(p01, lam[2], lffc_sel(p12, lam[0], lam[1]));
    lffc ln2 = lffc_sel(p01, lam[1], lam[2]);
    lcplx dz01 = lc_sel(p01, d02, lc_sel(p12, lc_neg(d01), d01));
    lcplx dz12 = lc_sel(p01, lc_neg(d12), lc_sel(p12, d02, d12));
    lcplx dz02 = lc_sel(p01, d01, lc_sel(p12, d12, d02));
    lreal diam2 = l_fmax(a01, l_fmax(a02, a12));

    lffc c = lffc_make(lff_neg(lff_two_prod(l, g.y)), lff_two_prod(l, g.x));
    lmask cluster = diam2 < GJM_CLUSTER_DIAMETER * GJM_CLUSTER_DIAMETER;
    lcplx d0 = lc_zero(), d1 = lc_zero(), d2 = lc_zero();
    if (l_any(cluster)) {
        /* lanes outside the cluster get w = 0 (their Taylor result is not used) */
        lcplx w0 = lc_sel(cluster, lc_scale(lc_mul_i(lffc_to(ln0)), l), lc_zero());
        lcplx w1 = lc_sel(cluster, lc_scale(lc_mul_i(lffc_to(ln1)), l), lc_zero());
        lcplx w2 = lc_sel(cluster, lc_scale(lc_mul_i(lffc_to(ln2)), l), lc_zero());
        lcplx p = lc_one(), h2 = lc_one(), h3 = lc_one();
        lcplx s1 = lc_one(), s2 = lc_scale(lc_one(), l_bc(R(0.5)));
        real f1 = R(1.0), f2 = R(0.5);
        GJ_UNROLL
        for (int k = 1; k <= GJM_TAYLOR_TERMS; ++k) {
            p = lc_mul(p, w0);
            h2 = lc_madd(w1, h2, p);
            h3 = lc_madd(w2, h3, h2);
            f1 /= (real)(k + 1);
            f2 /= (real)(k + 2);
            s1 = lc_add(s1, lc_scale(h2, l_bc(f1)));
            s2 = lc_add(s2, lc_scale(h3, l_bc(f2)));
        }
        lcplx ec = lffc_exp(c);
        d0 = lc_mul(ec, lc_exp(w0));
        d1 = lc_mul(ec, s1);
        d2 = lc_mul(ec, s2);
    }
    if (l_any(~cluster)) {
        lffc z0 = lffc_add(c, lffc_mul_i(lffc_mul_r(ln0, l)));
        lffc z1 = lffc_add(c, lffc_mul_i(lffc_mul_r(ln1, l)));
        lffc z2 = lffc_add(c, lffc_mul_i(lffc_mul_r(ln2, l)));
        lcplx e0 = lffc_exp(z0), e1 = lffc_exp(z1), e2 = lffc_exp(z2);
        lcplx f01 = lgjm_divdiff2(z0, z1, e0, e1, dz01);
        lcplx f12 = lgjm_divdiff2(z1, z2, e1, e2, dz12);
        lcplx f012 = lc_div(lc_sub(f12, f01), lc_neg(dz02));
        d0 = lc_sel(cluster, d0, e0);
        d1 = lc_sel(cluster, d1, f01);
        d2 = lc_sel(cluster, d2, f012);
    }

    /* X = d0 I + d1 (i M1) - d2 M1 M2 */
    lcmat3 la = lcm3_scale(a, l);
    lcmat3 m1 = lcm3_add_diag(la, lc_neg(lc_scale(lffc_to(ln0), l)));
    lcmat3 m2 = lcm3_add_diag(la, lc_neg(lc_scale(lffc_to(ln1), l)));
    lcmat3 m12 = lcm3_mul(m1, m2);
    lcplx id1 = lc_mul_i(d1);
    lcmat3 x;
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        x.m[k] = lc_sub(lc_mul(id1, m1.m[k]), lc_mul(d2, m12.m[k]));
    return lcm3_add_diag(x, d0);
}

GJL_INLINE lcmat3 lgjm_eval(lgjm_coefs k, lreal l)
{
    return lgjm_exp_traceless(k.c[GJM_G], lgjm_traceless_part(k), l);
}

#endif
