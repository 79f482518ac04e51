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
 * its lanes disagree. Results match the scalar kernel lane by lane (test_cl_gjm).
 *
 * GJM_LANES_COST_SPLIT (benchmark only, `bench_gjm --cost-split`; WRONG results) removes
 * parts to measure what they cost: 1 = characteristic polynomial and roots in plain real
 * (Cardano's roots, no float-float anywhere: the cheapest eigenvalue solve, which misses
 * the tolerance), 2 = no eigenvalue solve (the diagonal of A instead), 3 = no eigenvalue
 * solve and no divided differences (load, assembly, store). */
#ifndef GJ_OPTICS_GJM_LANES_H
#define GJ_OPTICS_GJM_LANES_H

#ifndef GJM_LANES_COST_SPLIT
#define GJM_LANES_COST_SPLIT 0
#endif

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

/* gjm_sqrt_scaled: 0 where a = 0. q = a.y / (2t) is computed as a.y t / (|a.x| + m)
 * (2 t^2 = |a.x| + m): the division then runs alongside the second square root instead of
 * after it (a shorter dependency chain; within an ulp or two of the scalar quotient). */
GJL_INLINE lcplx lgjm_sqrt_scaled(lcplx a)
{
    lreal m = l_sqrt(a.x * a.x + a.y * a.y);
    lreal h = l_fabs(a.x) + m;
    lreal t = l_sqrt(h * R(0.5));
    lreal q = a.y * (R(1.0) / h) * t; /* |q| = fabs(a.y) t / h: one division for both */
    lcplx pos = lc(t, q);
    lcplx neg = lc(l_fabs(q), l_copysign(t, a.y));
    return lc_sel(m == R(0.0), lc_zero(), lc_sel(a.x >= R(0.0), pos, neg));
}

/* gjm_cbrt_scaled: u = cbrt(a), 0 where a = 0 */
GJL_INLINE lcplx lgjm_cbrt_scaled(lcplx a)
{
    lreal m2 = a.x * a.x + a.y * a.y;
    lcplx e = lc_expi(l_atan2(a.y, a.x) * (R(1.0) / R(3.0)));
    return lc_sel(m2 == R(0.0), lc_zero(), lc_scale(e, l_cbrt(l_sqrt(m2))));
}

/* gjm_eigenvalues_traceless on lanes */
GJL_INLINE void lgjm_eigenvalues_traceless(lcmat3 a_in, lffc lam[3], lcplx *tau_out)
{
    *tau_out = lc_zero();
#if GJM_LANES_COST_SPLIT >= 2
    lam[0] = lffc_from(a_in.m[0]), lam[1] = lffc_from(a_in.m[4]), lam[2] = lffc_from(a_in.m[8]);
    return;
#endif
    lreal amax = l_bc(R(0.0));
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        amax = l_fmax(amax, l_fmax(l_fabs(a_in.m[k].x), l_fabs(a_in.m[k].y)));
    lmask all_zero = amax == R(0.0);
    lint e = l_ilogb(l_sel(all_zero, l_bc(R(1.0)), amax));
    /* A 2^-e: one exact product where 2^-e is a normal number; lanes with a subnormal
     * largest entry (e below the normal range: 2^-e not representable) in two factors */
#if GJ_DOUBLE
    lmask tiny = e < -1022;
#else
    lmask tiny = e < -126;
#endif
    lcmat3 a = lcm3_scale(a_in, l_pow2(l_seli(tiny, -e / 2, -e)));
    if (l_any(tiny))
        a = lcm3_sel(tiny, lcm3_scale(a, l_pow2(-e + e / 2)), a);
    lreal back = l_pow2(e);

#if GJM_LANES_COST_SPLIT == 1
    /* Q and R in plain real (cost split only) */
    lcplx qs = lc_zero();
    GJ_UNROLL
    for (int i = 0; i < 3; ++i)
        qs = lc_add(qs, lc_scale(lc_mul(a.m[4 * i], a.m[4 * i]), l_bc(R(0.5))));
    qs = lc_add(qs, lc_add(lc_mul(a.m[1], a.m[3]), lc_add(lc_mul(a.m[2], a.m[6]), lc_mul(a.m[5], a.m[7]))));
    lcplx m0 = lc_sub(lc_mul(a.m[4], a.m[8]), lc_mul(a.m[5], a.m[7]));
    lcplx m1 = lc_sub(lc_mul(a.m[3], a.m[8]), lc_mul(a.m[5], a.m[6]));
    lcplx m2 = lc_sub(lc_mul(a.m[3], a.m[7]), lc_mul(a.m[4], a.m[6]));
    lcplx rs = lc_add(lc_sub(lc_mul(a.m[0], m0), lc_mul(a.m[1], m1)), lc_mul(a.m[2], m2));
    lffc Q = lffc_from(qs), Rd = lffc_from(rs);
#else
    /* Q = tr(A^2)/2, R = det(A) by Dot2 (as gjm.h) */
    lff_acc qre = lff_acc_first(R(0.5) * a.m[0].x, a.m[0].x), qim = lff_acc_first(a.m[0].x, a.m[0].y);
    qre = lff_acc_prod(qre, -R(0.5) * a.m[0].y, a.m[0].y);
    GJ_UNROLL
    for (int i = 1; i < 3; ++i) {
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
    /* The stored A is traceless only up to the rounding of its entries (a medium whose axes
     * are off the coordinate axes): t = tr A ~ u |A|, by TwoSum to ~u^2 |A|. The polynomial
     * is that of A0 = A - tau I, tau = t/3 (*tau_out, for the M_k):
     * Q(A0) = Q(A) - t^2/6, R(A0) = det A + tau Q(A) + O(tau^3), corrections needed to
     * relative u only (into the Dot2 compensations). Taken as traceless, a near-double
     * root's pair was split by sqrt(u) |A| instead of u |A| (tests/data/gjm/axis_cases.json:
     * up to 1.6x the float tolerance at l |A| = 1e4). As gjm.h. */
    lffr tx0 = lff_two_sum(a.m[0].x, a.m[4].x), ty0 = lff_two_sum(a.m[0].y, a.m[4].y);
    lffr tx1 = lff_two_sum(tx0.hi, a.m[8].x), ty1 = lff_two_sum(ty0.hi, a.m[8].y);
    lcplx tr = lc(tx1.hi + (tx0.lo + tx1.lo), ty1.hi + (ty0.lo + ty1.lo));
    lcplx tau = lc_scale(tr, l_bc(R(1.0) / R(3.0)));
    *tau_out = lc_scale(tau, back);
    lcplx qa = lc(qre.s, qim.s); /* Q(A) to relative u */
    qre.c -= (tr.x * tr.x - tr.y * tr.y) * (R(1.0) / R(6.0));
    qim.c -= (tr.x * tr.y) * (R(1.0) / R(3.0));
    lffc Q = lffc_make(lff_acc_value(qre), lff_acc_value(qim));
    lff_acc dre, dim;
    GJ_UNROLL
    for (int k = 0; k < 3; ++k) {
        int c1 = k == 0 ? 1 : 0, c2 = k == 2 ? 1 : 2;
        lcplx p11 = a.m[3 + c1], p12 = a.m[3 + c2], p21 = a.m[6 + c1], p22 = a.m[6 + c2];
        lff_acc mre = lff_acc_first(p11.x, p22.x), mim = lff_acc_first(p11.x, p22.y);
        mre = lff_acc_prod(mre, -p11.y, p22.y);
        mre = lff_acc_prod(mre, -p12.x, p21.x);
        mre = lff_acc_prod(mre, p12.y, p21.y);
        mim = lff_acc_prod(mim, p11.y, p22.x);
        mim = lff_acc_prod(mim, -p12.x, p21.y);
        mim = lff_acc_prod(mim, -p12.y, p21.x);
        lffr mr = lff_acc_value(mre), mi = lff_acc_value(mim);
        lcplx s = a.m[k];
        if (k == 1)
            s = lc_neg(s);
        if (k == 0) {
            dre = lff_acc_first_ff(mr, s.x);
            dim = lff_acc_first_ff(mr, s.y);
        } else {
            dre = lff_acc_prod_ff(dre, mr, s.x);
            dim = lff_acc_prod_ff(dim, mr, s.y);
        }
        dre = lff_acc_prod_ff(dre, mi, -s.y);
        dim = lff_acc_prod_ff(dim, mi, s.x);
    }
    dre.c += tau.x * qa.x - tau.y * qa.y;
    dim.c += tau.x * qa.y + tau.y * qa.x;
    lffc Rd = lffc_make(lff_acc_value(dre), lff_acc_value(dim));

#endif

    /* 1. Cardano, the sign of the square root per lane */
    lcplx qc = lc_scale(lffc_to(Q), l_bc(R(1.0) / R(3.0))), rc = lc_scale(lffc_to(Rd), l_bc(R(0.5)));
    lcplx sc = lgjm_sqrt_scaled(lc_sub(lc_mul(rc, rc), lc_mul(lc_mul(qc, qc), qc)));
    lcplx w = lc_sel(rc.x * sc.x + rc.y * sc.y >= R(0.0), lc_add(rc, sc), lc_sub(rc, sc));
    lcplx u = lgjm_cbrt_scaled(w);
    /* v = q/u by division, as gjm.h: q conj(e)/|u| from u = |u| e (|e| = 1 only to an ulp)
     * lost the exact roots of exactly representable double roots (uniaxial median error
     * 3.1e-6 instead of 1.4e-7), for no measurable speed */
    lcplx v = lc_div(qc, u);
    /* lanes with u = 0 (q = r = 0) or A = 0: all roots 0, selected at the end */
    lmask zero = all_zero | ((u.x == R(0.0)) & (u.y == R(0.0)));
    lcplx om = lc_bc(cx(R(-0.5), GJ_FF_SQRT3_2_HI)), omc = lc_conj(om);
    lcplx l0 = lc_add(u, v);
    lcplx l1 = lc_add(lc_mul(u, om), lc_mul(v, omc));
    lcplx l2 = lc_add(lc_mul(u, omc), lc_mul(v, om));

#if GJM_LANES_COST_SPLIT == 1
    lam[0] = lffc_sel(zero, lffc_zero(), lffc_ldexp(lffc_from(l0), back));
    lam[1] = lffc_sel(zero, lffc_zero(), lffc_ldexp(lffc_from(l1), back));
    lam[2] = lffc_sel(zero, lffc_zero(), lffc_ldexp(lffc_from(l2), back));
    return;
#endif
    /* 2. the most isolated root, one float-float Newton step */
    lreal d01 = lc_abs2(lc_sub(l0, l1)), d02 = lc_abs2(lc_sub(l0, l2)), d12 = lc_abs2(lc_sub(l1, l2));
    lreal i0 = l_fmin(d01, d02), i1 = l_fmin(d01, d12), i2 = l_fmin(d02, d12);
    lmask j0 = (i0 >= i1) & (i0 >= i2), j1 = i1 >= i2;
    lcplx x = lc_sel(j0, l0, lc_sel(j1, l1, l2));
    /* p'(x) = 3x^2 - Q in real (it only scales the step) and its reciprocal alongside the
     * float-float residual; lanes with |p'|^2 below the normal range keep x (the scalar
     * code: p' = 0) */
    lffc x2 = lffc_mul_cc(x, x);
    lffc p = lffc_sub(lffc_mul_c(lffc_sub(x2, Q), x), Rd); /* Horner: (x^2 - Q) x - R */
    lcplx dp = lc_sub(lc_scale(lc_mul(x, x), l_bc(R(3.0))), lffc_to(Q));
    lffc lj = lffc_from(x);
    lmask dp_nonzero = lc_abs2(dp) >= GJL_REAL_MIN;
    lcplx step = lc_sel(dp_nonzero, lc_neg(lc_mul(lffc_to(p), lc_inv(dp))), lc_zero());
    lj = lffc_add_c(lj, step); /* x + step exactly (TwoSum) */

    /* 3. the pair: -lj/2 +- sqrt(Q - 3 lj^2 / 4) */
    /* lj^2 = x^2 + step (2x + step) exactly: x^2 is the float-float x2 above, the
     * correction (|step| ~ u |x|) in real */
    lffc lj2 = lffc_add_c(x2, lc_mul(step, lc_add(lc_scale(x, l_bc(R(2.0))), step)));
    lffc disc = lffc_sub(Q, lffc_mul_r(lj2, l_bc(R(0.75))));
    lcplx s0 = lgjm_sqrt_scaled(lffc_to(disc));
    lffc sq = lffc_from(s0);
    lmask s0_nonzero = lc_abs2(s0) >= GJL_REAL_MIN;
    sq = lffc_sel(s0_nonzero,
                  lffc_add_c(sq, lc_mul(lffc_to(lffc_sub(disc, lffc_mul_cc(s0, s0))), lc_inv(lc_scale(s0, l_bc(R(2.0)))))),
                  sq);
    lffc mid = lffc_ldexp(lj, l_bc(R(-0.5)));
    lffc z = lffc_zero();
    lam[0] = lffc_sel(zero, z, lffc_ldexp(lj, back));
    lam[1] = lffc_sel(zero, z, lffc_ldexp(lffc_add(mid, sq), back));
    lam[2] = lffc_sel(zero, z, lffc_ldexp(lffc_sub(mid, sq), back));
}

/* Series of the divided differences about a node (all of exp's divided differences are
 * e^{z0} times those of exp at the differences z_k - z0):
 *   F[z0, z1]     = e^{z0} phi1(a),      phi1(a) = (e^a - 1)/a = sum_n a^n / (n+1)!,
 *   F[z0, z1, z2] = e^{z0} phi2(a, b),   phi2(a, b) = sum_n h_n(a, b) / (n+2)!,
 * a = z1 - z0, b = z2 - z0, h_n the complete homogeneous symmetric polynomials
 * (h_n(a, b) = a^n + b h_{n-1}(a, b)). For |a|, |b| < 1 the first omitted term is below
 * (N+2)/(N+3)! (N + 1 terms): 1.9e-9 in float (N = 10), 3.9e-19 in double (N = 18). */
#if GJ_DOUBLE
#define GJM_LANES_SERIES_N 18
#else
#define GJM_LANES_SERIES_N 10
#endif

GJL_INLINE lcplx lgjm_phi1(lcplx a)
{
    real f = R(1.0);
    GJ_UNROLL
    for (int n = 1; n <= GJM_LANES_SERIES_N + 1; ++n)
        f /= (real)n;
    lcplx s = lc_real(l_bc(f)); /* 1/(N+1)! */
    GJ_UNROLL
    for (int n = GJM_LANES_SERIES_N - 1; n >= 0; --n) {
        f *= (real)(n + 2); /* 1/(n+1)! */
        s = lc_add(lc_real(l_bc(f)), lc_mul(a, s));
    }
    return s;
}

/* phi1(a) and phi2(a, b) together (the powers a^n shared) */
GJL_INLINE lcplx lgjm_phi12(lcplx a, lcplx b, lcplx *phi2)
{
    lcplx p = lc_one(), h = lc_one();
    lcplx s1 = lc_one(), s2 = lc_real(l_bc(R(0.5)));
    real f1 = R(1.0), f2 = R(0.5);
    GJ_UNROLL
    for (int n = 1; n <= GJM_LANES_SERIES_N; ++n) {
        p = lc_mul(p, a);
        h = lc_madd(b, h, p);
        f1 /= (real)(n + 1);
        f2 /= (real)(n + 2);
        s1 = lc_add(s1, lc_scale(p, l_bc(f1)));
        s2 = lc_add(s2, lc_scale(h, l_bc(f2)));
    }
    *phi2 = s2;
    return s1;
}

/* The node z = c + i l lambda: its phase l (Re g + Re lambda) in float-float (reduced mod
 * 2 pi by lffc_exp), its real part -l (Im g + Im lambda) in real (an error u l |Im g| in
 * the exponent: within the u cond_scale term of the tolerance) */
GJL_INLINE lffc lgjm_node(lffc c, lffc lam, lreal l)
{
    lreal re = lff_to(c.re) - l * lff_to(lam.im);
    return lffc_make(lff_from(re), lff_add(c.im, lff_mul_r(lam.re, l)));
}

GJL_INLINE lcmat3 lgjm_exp_traceless(lcplx g, lcmat3 a, lreal l)
{
    lffc lam[3];
    lcplx tau; /* tr(A)/3 left by rounding: the eigenvalues are those of A - tau I */
    lgjm_eigenvalues_traceless(a, lam, &tau);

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

    /* The divided differences, all from e^{z0}, e^{z1}, e^{z2} (each phase reduced in ff):
     *  - F[z0,z1] = (e^{z1} - e^{z0}) / (z1 - z0) where |z1 - z0| >= 1, else e^{z0} phi1(z1 - z0);
     *    F[z1,z2] likewise from e^{z1};
     *  - F[z0,z1,z2] = (F[z1,z2] - F[z0,z1]) / (z2 - z0) where the phase diameter |z2 - z0| >= 1,
     *    else (a cluster) e^{z0} phi2(z1 - z0, z2 - z0).
     * gjm.h expands clusters about i l g and close pairs about their midpoint, each with its own
     * exponential(s): on lanes a group mixing the cases paid up to seven exponentials; here
     * three, and the series without range reduction (|arguments| < 1). The reciprocals of the
     * differences (|.| >= 1 where used) are taken before the exponentials are known. */
#if GJM_LANES_COST_SPLIT == 3
    (void)g, (void)diam2, (void)ln2, (void)tau;
    lcplx d0 = dz01, d1 = dz12, d2 = dz02; /* no divided differences (cost split only) */
#else
    /* i l g in float-float: every node is c + i l lambda_k (tau stays out: the exact A is
     * traceless, tau is the rounding of its entries; exponentiating it measured less
     * accurate on the scalar kernel, 27 of 34 differing reference cases) */
    lffc c = lffc_make(lff_neg(lff_two_prod(l, g.y)), lff_two_prod(l, g.x));
    lmask cluster = diam2 < GJM_CLUSTER_DIAMETER * GJM_CLUSTER_DIAMETER;
    lcplx x01 = lc_neg(dz01), x02 = lc_neg(dz02), x12 = lc_neg(dz12); /* z1 - z0, z2 - z0, z2 - z1 */
    lmask near01 = lc_abs2(x01) < R(1.0); /* every cluster lane too (|x01| <= diameter) */
    lffc z0 = lgjm_node(c, ln0, l);
    lcplx e0 = lffc_exp(z0);
    lcplx f01 = lc_zero(), f12 = lc_zero(), f012 = lc_zero();
    if (l_any(~cluster)) {
        lcplx r01 = lc_inv(x01), r12 = lc_inv(x12);
        lffc z1 = lgjm_node(c, ln1, l), z2 = lgjm_node(c, ln2, l);
        lcplx e1 = lffc_exp(z1), e2 = lffc_exp(z2);
        f01 = lc_mul(lc_sub(e1, e0), r01);
        f12 = lc_mul(lc_sub(e2, e1), r12);
        lmask near12 = ~cluster & (lc_abs2(x12) < R(1.0));
        if (l_any(near12))
            f12 = lc_sel(near12, lc_mul(e1, lgjm_phi1(lc_sel(near12, x12, lc_zero()))), f12);
    }
    /* lanes outside get zero arguments (their series result is not used) */
    lcplx phi2 = lc_zero();
    if (l_any(near01)) { /* one evaluation order for every lane (lane independence) */
        lcplx phi1 = lgjm_phi12(lc_sel(near01, x01, lc_zero()), lc_sel(cluster, x02, lc_zero()), &phi2);
        f01 = lc_sel(near01, lc_mul(e0, phi1), f01);
    }
    f012 = lc_sel(cluster, lc_mul(e0, phi2), lc_mul(lc_sub(f12, f01), lc_inv(x02)));
    lcplx d0 = e0, d1 = f01, d2 = f012;
#endif

    /* X = d0 I + d1 (i M1) - d2 M1 M2, M_k = l (A - tau I - lambda_{n_k} I) */
    lcmat3 la = lcm3_scale(a, l);
    lcmat3 m1 = lcm3_add_diag(la, lc_neg(lc_scale(lc_add(lffc_to(ln0), tau), l)));
    lcmat3 m2 = lcm3_add_diag(la, lc_neg(lc_scale(lc_add(lffc_to(ln1), tau), l)));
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
