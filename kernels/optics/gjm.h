/* Generalized Jones matrices (thesis eqs. 7-8 and section 3.3):
 *   Gamma = g*I + A  (the differential GJM, A traceless), X(l) = exp(i*l*Gamma).
 *
 * Closed form: Cayley-Hamilton in Newton form over the eigenvalues lambda_k of A,
 *   exp(i l Gamma) = F[z1] I + F[z1,z2] (i l)(A - l1 I) + F[z1,z2,z3] (i l)^2 (A - l1 I)(A - l2 I),
 * with z_k = i l (g + lambda_k) and F[...] the divided differences of exp. This is the
 * Hermite interpolation polynomial of exp on the spectrum, so it is exact for repeated
 * and defective (Jordan) spectra as well when the divided differences are the confluent
 * ones: the numerical choices below are what keep it accurate there (docs/gjm.md):
 *  - the characteristic polynomial lambda^3 - 3q lambda - 2r (q = tr(A^2)/6,
 *    r = tr(A^3)/6 = det(A)/2) is computed in float-float (ff.h) from the stored entries
 *    of A, and its roots are made consistent with it to ~2^-48 (Cardano, one float-float
 *    Newton step, exact deflation), so the interpolation is that of A's own polynomial even
 *    where the roots are ill-conditioned (double roots, Jordan blocks);
 *  - Cardano's square root takes the sign that maximizes |r +- sqrt(r^2 - q^3)|;
 *  - degeneracy is judged on the phase differences |l (lambda_i - lambda_j)|, and the
 *    divided differences come from the three node exponentials only: F[a,b] =
 *    (e^b - e^a)/(b - a), or e^a times a series in b - a for a close pair (|b - a| < 1);
 *    F[z1,z2,z3] from the two most distant nodes, or e^{z1} times a series for a cluster
 *    (phase diameter < 1);
 *  - every exponential is taken of i l (g + lambda_k) (growth of exp(i l A) combined with
 *    e^{-l kappa} first) and its phase l*Re(g + lambda_k) is reduced mod 2 pi in ff.
 *
 * Written once over lanes (math/real.h): at GJ_LANES = 1 (the renderer, optics/media.h)
 * this is the scalar closed form, at GJ_LANES = N the same on N media per work-item
 * (tests/kernels/gjm_eval.cl, docs/gjm.md section 8). Every data-dependent choice is a
 * per-lane select (A = 0, u = 0, zero divisors of the Newton steps, Cardano's sign, the
 * most isolated root, the node order, Smith's division); the costly sides (a cluster's or
 * a close pair's series, the other nodes' exponentials) are evaluated only where some lane
 * needs them (l_any: at width 1 an ordinary branch), so a group costs its straight-line
 * part plus both sides only where its lanes disagree, and every lane's result is the one
 * it has alone (one evaluation order for all).
 *
 * GJM_LANES_COST_SPLIT (benchmark only, `bench_gjm --cost-split`; WRONG results) removes
 * parts to measure what they cost: 1 = characteristic polynomial and roots in plain real
 * (Cardano's roots, no float-float anywhere: the cheapest eigenvalue solve, which misses
 * the tolerance), 2 = no eigenvalue solve (the diagonal of A instead), 3 = no eigenvalue
 * solve and no divided differences (load, assembly, store). */
#ifndef GJ_OPTICS_GJM_H
#define GJ_OPTICS_GJM_H

#ifndef GJM_LANES_COST_SPLIT
#define GJM_LANES_COST_SPLIT 0
#endif

#include "math/cmat3.h"
#include "math/ff.h"

/* The nine complex coefficients of the thesis's Gell-Mann parametrisation, in the order
 * g, gq_xy, gu_xy, gv_xy, gq_z, gu_xz, gv_xz, gu_yz, gv_yz. */
typedef struct {
    cplx c[9];
} gjm_coefs;

enum { GJM_G = 0, GJM_QXY, GJM_UXY, GJM_VXY, GJM_QZ, GJM_UXZ, GJM_VXZ, GJM_UYZ, GJM_VYZ };

/* The traceless A of eq. 8:
 * A = 1/2 [[q_xy + 2/3 q_z, u_xy - i v_xy, u_xz - i v_xz],
 *          [u_xy + i v_xy, -q_xy + 2/3 q_z, u_yz - i v_yz],
 *          [u_xz + i v_xz, u_yz + i v_yz,  -4/3 q_z]]. */
GJ_INLINE cmat3 gjm_traceless_part(gjm_coefs k)
{
    cmat3 a;
    cplx qz3 = cx_scale(k.c[GJM_QZ], R(1.0) / R(3.0));
    a.m[0] = cx_scale(cx_add(k.c[GJM_QXY], cx_scale(qz3, R(2.0))), R(0.5));
    a.m[4] = cx_scale(cx_sub(cx_scale(qz3, R(2.0)), k.c[GJM_QXY]), R(0.5));
    a.m[8] = cx_scale(qz3, R(-2.0));
    a.m[1] = cx_scale(cx_sub(k.c[GJM_UXY], cx_mul_i(k.c[GJM_VXY])), R(0.5));
    a.m[3] = cx_scale(cx_add(k.c[GJM_UXY], cx_mul_i(k.c[GJM_VXY])), R(0.5));
    a.m[2] = cx_scale(cx_sub(k.c[GJM_UXZ], cx_mul_i(k.c[GJM_VXZ])), R(0.5));
    a.m[6] = cx_scale(cx_add(k.c[GJM_UXZ], cx_mul_i(k.c[GJM_VXZ])), R(0.5));
    a.m[5] = cx_scale(cx_sub(k.c[GJM_UYZ], cx_mul_i(k.c[GJM_VYZ])), R(0.5));
    a.m[7] = cx_scale(cx_add(k.c[GJM_UYZ], cx_mul_i(k.c[GJM_VYZ])), R(0.5));
    return a;
}

/* Gamma = g I + A (eq. 7). */
GJ_INLINE cmat3 gjm_gamma(gjm_coefs k) { return cm3_add_diag(gjm_traceless_part(k), k.c[GJM_G]); }

/* Square and cube roots for the scaled problem (|z| = O(1): no hypot needed), 0 where
 * a = 0. In the square root, q = a.y / (2t) is computed as a.y t / (|a.x| + m)
 * (2 t^2 = |a.x| + m): the division runs alongside the second square root instead of
 * after it. */
GJ_INLINE cplx gjm_sqrt_scaled(cplx a)
{
    lreal m = l_sqrt(a.x * a.x + a.y * a.y);
    lreal h = l_fabs(a.x) + m;
    lreal t = l_sqrt(h * R(0.5));
    lreal q = a.y * (R(1.0) / h) * t;
    cplx r = cx_sel(a.x >= R(0.0), cx(t, q), cx(l_fabs(q), l_copysign(t, a.y)));
    return cx_sel(m == R(0.0), cx_zero(), r);
}

/* Principal cube root; arg(a)/3 as a product. */
GJ_INLINE cplx gjm_cbrt_scaled(cplx a)
{
    lreal m2 = a.x * a.x + a.y * a.y;
    cplx e = cx_expi(gj_atan2(a.y, a.x) * (R(1.0) / R(3.0)));
    return cx_sel(m2 == R(0.0), cx_zero(), cx_scale(e, gj_cbrt(l_sqrt(m2))));
}

/* Eigenvalues of a traceless A in float-float, as roots of lambda^3 - 3q lambda - 2r with
 * q = tr(A^2)/6 and r = det(A)/2 computed in float-float from the entries (exact products).
 * What the GJM needs is roots whose symmetric functions reproduce (0, -3q, 2r) to ~2^-48
 * (float build): then the interpolation polynomial is that of A itself, even for double
 * roots, where the roots themselves are only determined to sqrt(2^-48) |A|. So:
 *  1. Cardano in `real` on the rounded q, r: u^3 = r + s, s = +-sqrt(r^2 - q^3) with the
 *     sign that makes |r + s| largest (no cancellation), lambda_k = u w^k + q/(u w^k);
 *  2. the most isolated of the three (a simple root, well-conditioned) gets one Newton
 *     step with the residual evaluated in float-float;
 *  3. the other two from the exact relations lambda_a + lambda_b = -lambda_3 and
 *     lambda_a lambda_b = lambda_3^2 - 3q: -lambda_3/2 +- sqrt(3q - 3 lambda_3^2/4), the
 *     square root with one float-float Newton step.
 * Q = 3q and R = 2r are accumulated from exact products with Dot2 (ff.h). */
GJ_INLINE void gjm_eigenvalues_traceless(cmat3 a_in, ffc lam[3], cplx *tau_out)
{
    *tau_out = cx_zero();
    lam[0] = lam[1] = lam[2] = ffc_zero();
#if GJM_LANES_COST_SPLIT >= 2
    lam[0] = ffc_from(a_in.m[0]), lam[1] = ffc_from(a_in.m[4]), lam[2] = ffc_from(a_in.m[8]);
    return;
#endif
    /* Work on A * 2^-e with its largest entry in [1, 2): exact, and keeps q^3, r^2 in
     * range for any |A| (|A| = 1e-7 would make r^2 underflow in float). */
    lreal amax = R(0.0);
    GJ_CM3_EACH(k) amax = l_fmax(amax, l_fmax(l_fabs(a_in.m[k].x), l_fabs(a_in.m[k].y)));
    lmask all_zero = amax == R(0.0);
    if (l_all(all_zero))
        return;
    lint e = gj_ilogb(l_sel(all_zero, R(1.0), amax));
    /* 2^-e in one exact product where it is a normal number; where the largest entry is
     * subnormal (2^149 is not a float) in two */
    lmask tiny = e < -GJ_EXP_BIAS + 1;
    cmat3 a = cm3_scale(a_in, gj_pow2(l_seli(tiny, -e / 2, -e)));
    if (l_any(tiny))
        a = cm3_sel(tiny, cm3_scale(a, gj_pow2(-e + e / 2)), a);
    lreal back = gj_pow2(e);

#if GJM_LANES_COST_SPLIT == 1
    /* Q and R in plain real (cost split only) */
    cplx qs = cx_zero();
    GJ_UNROLL
    for (int i = 0; i < 3; ++i)
        qs = cx_add(qs, cx_scale(cx_mul(a.m[4 * i], a.m[4 * i]), R(0.5)));
    qs = cx_add(qs, cx_add(cx_mul(a.m[1], a.m[3]), cx_add(cx_mul(a.m[2], a.m[6]), cx_mul(a.m[5], a.m[7]))));
    ffc Q = ffc_from(qs), Rd = ffc_from(cm3_det(a));
#else
    /* Q = tr(A^2)/2 = 3q and R = det(A) = 2r, sums of exact products accumulated in
     * twice the working precision (Dot2). Characteristic polynomial: x^3 - Q x - R. */
    ff_acc qre = ff_acc_first(R(0.5) * a.m[0].x, a.m[0].x), qim = ff_acc_first(a.m[0].x, a.m[0].y);
    qre = ff_acc_prod(qre, -R(0.5) * a.m[0].y, a.m[0].y);
    GJ_UNROLL
    for (int i = 1; i < 3; ++i) {
        cplx d = a.m[4 * i];
        qre = ff_acc_prod(qre, R(0.5) * d.x, d.x);
        qre = ff_acc_prod(qre, -R(0.5) * d.y, d.y);
        qim = ff_acc_prod(qim, d.x, d.y);
    }
    GJ_UNROLL
    for (int k = 0; k < 3; ++k) { /* pairs (0,1), (0,2), (1,2) */
        int ij = k == 0 ? 1 : (k == 1 ? 2 : 5), ji = k == 0 ? 3 : (k == 1 ? 6 : 7);
        cplx x = a.m[ij], y = a.m[ji];
        qre = ff_acc_prod(qre, x.x, y.x);
        qre = ff_acc_prod(qre, -x.y, y.y);
        qim = ff_acc_prod(qim, x.x, y.y);
        qim = ff_acc_prod(qim, x.y, y.x);
    }
    /* The stored A is traceless only up to the rounding of its entries: t = tr A ~ u |A|
     * (exact to ~u^2 |A| by TwoSum). The polynomial is that of the traceless A0 = A - tau I,
     * tau = t/3 (*tau_out, for the caller's A - lambda I). Taken as A's own, it made a
     * near-double root's pair split by sqrt(u) |A| instead of u |A| (a uniaxial medium with
     * its optic axis off the coordinate axes: a phase error l sqrt(u) |A|, err 0.8 at
     * l|A| = 2.5e4; tests/data/gjm/axis_cases.json). Q(A0) = Q(A) - t^2/6 and
     * R(A0) = det(A) + tau Q(A) + O(tau^3): corrections of ~u^2 |A|^2 and ~u |A|^3, needed
     * to relative accuracy u only, so plain products into the Dot2 compensations. */
    ffr tx0 = ff_two_sum(a.m[0].x, a.m[4].x), ty0 = ff_two_sum(a.m[0].y, a.m[4].y);
    ffr tx1 = ff_two_sum(tx0.hi, a.m[8].x), ty1 = ff_two_sum(ty0.hi, a.m[8].y);
    cplx tr = cx(tx1.hi + (tx0.lo + tx1.lo), ty1.hi + (ty0.lo + ty1.lo));
    cplx tau = cx_scale(tr, R(1.0) / R(3.0));
    *tau_out = cx_scale(tau, back);
    cplx qa = cx(qre.s, qim.s); /* Q(A) to relative u */
    qre.c -= (tr.x * tr.x - tr.y * tr.y) * (R(1.0) / R(6.0));
    qim.c -= (tr.x * tr.y) * (R(1.0) / R(3.0));
    ffc Q = ffc_make(ff_acc_value(qre), ff_acc_value(qim));
    /* det(A) = sum_k a_0k C_k, cofactors C_k from exact 2x2 products */
    ff_acc dre, dim;
    GJ_UNROLL
    for (int k = 0; k < 3; ++k) {
        int c1 = k == 0 ? 1 : 0, c2 = k == 2 ? 1 : 2; /* remaining columns */
        cplx p11 = a.m[3 + c1], p12 = a.m[3 + c2], p21 = a.m[6 + c1], p22 = a.m[6 + c2];
        /* minor = p11 p22 - p12 p21 */
        ff_acc mre = ff_acc_first(p11.x, p22.x), mim = ff_acc_first(p11.x, p22.y);
        mre = ff_acc_prod(mre, -p11.y, p22.y);
        mre = ff_acc_prod(mre, -p12.x, p21.x);
        mre = ff_acc_prod(mre, p12.y, p21.y);
        mim = ff_acc_prod(mim, p11.y, p22.x);
        mim = ff_acc_prod(mim, -p12.x, p21.y);
        mim = ff_acc_prod(mim, -p12.y, p21.x);
        ffr mr = ff_acc_value(mre), mi = ff_acc_value(mim);
        cplx s = a.m[k];
        if (k == 1)
            s = cx_neg(s);
        if (k == 0) {
            dre = ff_acc_first_ff(mr, s.x);
            dim = ff_acc_first_ff(mr, s.y);
        } else {
            dre = ff_acc_prod_ff(dre, mr, s.x);
            dim = ff_acc_prod_ff(dim, mr, s.y);
        }
        dre = ff_acc_prod_ff(dre, mi, -s.y);
        dim = ff_acc_prod_ff(dim, mi, s.x);
    }
    dre.c += tau.x * qa.x - tau.y * qa.y;
    dim.c += tau.x * qa.y + tau.y * qa.x;
    ffc Rd = ffc_make(ff_acc_value(dre), ff_acc_value(dim));
#endif

    /* 1. Cardano in real: q = Q/3, r = R/2, the sign of the square root per lane */
    cplx qc = cx_scale(ffc_to(Q), R(1.0) / R(3.0)), rc = cx_scale(ffc_to(Rd), R(0.5));
    cplx sc = gjm_sqrt_scaled(cx_sub(cx_mul(rc, rc), cx_mul(cx_mul(qc, qc), qc)));
    cplx w = cx_sel(rc.x * sc.x + rc.y * sc.y >= R(0.0), cx_add(rc, sc), cx_sub(rc, sc));
    cplx u = gjm_cbrt_scaled(w);
    /* w = 0 with the larger-modulus sign means r = 0 and q = 0: all roots of A0 are 0
     * (as for A = 0; selected at the end) */
    lmask zero = all_zero | ((u.x == R(0.0)) & (u.y == R(0.0)));
    if (l_all(zero))
        return;
    /* v = q/u by division: v = q conj(e)/|u| from u = |u| e loses the exact roots of
     * exactly representable double roots (|e| != 1 by an ulp): the uniaxial median error
     * rose from 1.3e-7 to 2.5e-6 (float), a repeated_diagonalizable case 32x (double), for
     * no measurable speed */
    cplx v = cx_div(qc, u);
    cplx om = cx(R(-0.5), GJ_FF_SQRT3_2_HI), omc = cx_conj(om);
    cplx l0 = cx_add(u, v);
    cplx l1 = cx_add(cx_mul(u, om), cx_mul(v, omc));
    cplx l2 = cx_add(cx_mul(u, omc), cx_mul(v, om));
#if GJM_LANES_COST_SPLIT == 1
    lam[0] = ffc_sel(zero, lam[0], ffc_ldexp(ffc_from(l0), back));
    lam[1] = ffc_sel(zero, lam[1], ffc_ldexp(ffc_from(l1), back));
    lam[2] = ffc_sel(zero, lam[2], ffc_ldexp(ffc_from(l2), back));
    return;
#endif

    /* 2. the most isolated root, one Newton step x - p(x)/p'(x), p(x) = x^3 - Q x - R in ff */
    lreal d01 = cx_abs2(cx_sub(l0, l1)), d02 = cx_abs2(cx_sub(l0, l2)), d12 = cx_abs2(cx_sub(l1, l2));
    lreal i0 = l_fmin(d01, d02), i1 = l_fmin(d01, d12), i2 = l_fmin(d02, d12);
    cplx x = cx_sel((i0 >= i1) & (i0 >= i2), l0, cx_sel(i1 >= i2, l1, l2));
    ffc x2 = ffc_mul_cc(x, x);
    ffc p = ffc_sub(ffc_mul_c(ffc_sub(x2, Q), x), Rd); /* Horner: (x^2 - Q) x - R */
    /* p'(x) = 3x^2 - Q in real (it only scales the step) and its reciprocal alongside the
     * float-float residual; |p'|^2 below the normal range keeps x */
    cplx dp = cx_sub(cx_scale(cx_mul(x, x), R(3.0)), ffc_to(Q));
    cplx step = cx_sel(cx_abs2(dp) >= GJ_REAL_MIN, cx_neg(cx_mul(ffc_to(p), cx_inv(dp))), cx_zero());
    ffc lj = ffc_add_c(ffc_from(x), step); /* x + step exactly (TwoSum) */

    /* 3. the pair: -lj/2 +- sqrt(Q - 3 lj^2 / 4); lj^2 = x^2 + step (2x + step) exactly:
     * x^2 is the float-float x2 above, the correction (|step| ~ u |x|) in real; the square
     * root's Newton step where it is not 0 */
    ffc lj2 = ffc_add_c(x2, cx_mul(step, cx_add(cx_scale(x, R(2.0)), step)));
    ffc disc = ffc_sub(Q, ffc_mul_r(lj2, R(0.75)));
    cplx s0 = gjm_sqrt_scaled(ffc_to(disc));
    cplx ds = cx_mul(ffc_to(ffc_sub(disc, ffc_mul_cc(s0, s0))), cx_inv(cx_scale(s0, R(2.0))));
    ffc sq = ffc_sel(cx_abs2(s0) >= GJ_REAL_MIN, ffc_add_c(ffc_from(s0), ds), ffc_from(s0));
    ffc mid = ffc_ldexp(lj, R(-0.5));
    lam[0] = ffc_sel(zero, lam[0], ffc_ldexp(lj, back));
    lam[1] = ffc_sel(zero, lam[1], ffc_ldexp(ffc_add(mid, sq), back));
    lam[2] = ffc_sel(zero, lam[2], ffc_ldexp(ffc_sub(mid, sq), back));
}

/* Phase differences below this diameter use the series of the divided differences. */
#define GJM_CLUSTER_DIAMETER R(1.0)

/* Series of the divided differences about a node (all of exp's divided differences are
 * e^{z0} times those of exp at the differences z_k - z0):
 *   F[z0, z1]     = e^{z0} phi1(a),      phi1(a) = (e^a - 1)/a = sum_n a^n / (n+1)!,
 *   F[z0, z1, z2] = e^{z0} phi2(a, b),   phi2(a, b) = sum_n h_n(a, b) / (n+2)!,
 * a = z1 - z0, b = z2 - z0, h_n the complete homogeneous symmetric polynomials
 * (h_n(a, b) = a^n + b h_{n-1}(a, b)). For |a|, |b| < 1 the first omitted term is below
 * (N+2)/(N+3)! (N + 1 terms): 1.9e-9 in float (N = 10), 3.9e-19 in double (N = 18). */
#if GJ_DOUBLE
#define GJM_SERIES_N 18
#else
#define GJM_SERIES_N 10
#endif

/* phi1(a) by Horner */
GJ_INLINE cplx gjm_phi1(cplx a)
{
    real f = R(1.0);
    GJ_UNROLL
    for (int n = 1; n <= GJM_SERIES_N + 1; ++n)
        f /= (real)n;
    cplx s = cx_real(f); /* 1/(N+1)! */
    GJ_UNROLL
    for (int n = GJM_SERIES_N - 1; n >= 0; --n) {
        f *= (real)(n + 2); /* 1/(n+1)! */
        s = cx_add(cx_real(f), cx_mul(a, s));
    }
    return s;
}

/* phi1(a) and phi2(a, b) together (the powers a^n shared) */
GJ_INLINE cplx gjm_phi12(cplx a, cplx b, cplx *phi2)
{
    cplx p = cx_one(), h = cx_one();
    cplx s1 = cx_one(), s2 = cx_real(R(0.5));
    real f1 = R(1.0), f2 = R(0.5);
    GJ_UNROLL
    for (int n = 1; n <= GJM_SERIES_N; ++n) {
        p = cx_mul(p, a);
        h = cx_madd(b, h, p);
        f1 /= (real)(n + 1);
        f2 /= (real)(n + 2);
        s1 = cx_add(s1, cx_scale(p, f1));
        s2 = cx_add(s2, cx_scale(h, f2));
    }
    *phi2 = s2;
    return s1;
}

/* e^z for the node z = c + i l lambda: its phase l (Re g + Re lambda) in float-float,
 * reduced mod 2 pi, its real part -l (Im g + Im lambda) in real (an error u l |Im g| in
 * the exponent: within the u cond_scale term of the tolerance) */
GJ_INLINE cplx gjm_node_exp(ffc c, ffc lam, lreal l)
{
    lreal re = ff_to(c.re) - l * ff_to(lam.im);
    ffr phase = ff_add(c.im, ff_mul_r(lam.re, l));
    return cx_scale(cx_expi(ff_reduce_2pi(phase)), gj_exp(re));
}

/* F[za, zb] from e^{za} and e^{zb}: (e^{zb} - e^{za}) / (zb - za), or e^{za} phi1(zb - za)
 * where the pair is close (`near`: |zb - za| < 1); each side only where a lane needs it
 * (at width 1: the one side) */
GJ_INLINE cplx gjm_dd2(cplx ea, cplx eb, cplx x, lmask near)
{
    cplx f = cx_zero();
    if (l_any(!near))
        f = cx_div(cx_sub(eb, ea), x);
    if (l_any(near))
        f = cx_sel(near, cx_mul(ea, gjm_phi1(cx_sel(near, x, cx_zero()))), f);
    return f;
}

/* exp(i l (g I + A)) for a traceless A. */
GJ_INLINE cmat3 gjm_exp_traceless(cplx g, cmat3 a, lreal l)
{
    ffc lam[3];
    cplx tau; /* tr(A)/3 left by rounding: the nodes are those of A - tau I */
    gjm_eigenvalues_traceless(a, lam, &tau);

    /* Phase differences dz_ij = i l (lambda_i - lambda_j); the node order (n0, n1, n2)
     * makes (n0, n2) the most distant pair: (0,2,1) where pair (0,1) is, (1,0,2) where
     * pair (1,2) is, else (0,1,2). */
    cplx d01 = cx_scale(cx_mul_i(ffc_to(ffc_sub(lam[0], lam[1]))), l);
    cplx d02 = cx_scale(cx_mul_i(ffc_to(ffc_sub(lam[0], lam[2]))), l);
    cplx d12 = cx_scale(cx_mul_i(ffc_to(ffc_sub(lam[1], lam[2]))), l);
    lreal a01 = cx_abs2(d01), a02 = cx_abs2(d02), a12 = cx_abs2(d12);
    lmask p01 = (a01 >= a02) & (a01 >= a12);
    lmask p12 = !p01 & (a12 >= a02) & (a12 >= a01);
    ffc ln0 = ffc_sel(p12, lam[1], lam[0]);
    ffc ln1 = ffc_sel(p01, lam[2], ffc_sel(p12, lam[0], lam[1]));
    ffc ln2 = ffc_sel(p01, lam[1], lam[2]);
    /* x_ab = z_{n_b} - z_{n_a} */
    cplx x01 = cx_sel(p01, cx_neg(d02), cx_sel(p12, d01, cx_neg(d01)));
    cplx x12 = cx_sel(p01, d12, cx_sel(p12, cx_neg(d02), cx_neg(d12)));
    cplx x02 = cx_sel(p01, cx_neg(d01), cx_sel(p12, cx_neg(d12), cx_neg(d02)));
    lreal diam2 = l_fmax(a01, l_fmax(a02, a12));

    /* The divided differences from the node exponentials e^{z0}, e^{z1}, e^{z2} only (each
     * phase reduced in ff), z_k = i l (g + lambda_{n_k}):
     *  - F[z0,z1] = (e^{z1} - e^{z0}) / (z1 - z0) where |z1 - z0| >= 1, else
     *    e^{z0} phi1(z1 - z0); F[z1,z2] likewise from e^{z1};
     *  - F[z0,z1,z2] = (F[z1,z2] - F[z0,z1]) / (z2 - z0) where the phase diameter
     *    |z2 - z0| >= 1, else (a cluster: one exponential) F[z0,z1] = e^{z0} phi1(z1 - z0)
     *    and F[z0,z1,z2] = e^{z0} phi2(z1 - z0, z2 - z0) from one series loop. */
#if GJM_LANES_COST_SPLIT == 3
    (void)g, (void)diam2, (void)ln2, (void)tau;
    cplx d0 = x01, d1 = x12, d2 = x02; /* no divided differences (cost split only) */
#else
    /* c = i l g: the isotropic phase and attenuation, exact product in ff; every node is
     * c + i l lambda_k (tau stays out: the exact A is traceless, tau is the rounding of its
     * entries; exponentiating it measured less accurate, 27 of 34 differing reference
     * cases) */
    ffc c = ffc_make(ff_neg(ff_two_prod(l, g.y)), ff_two_prod(l, g.x));
    lmask cluster = diam2 < GJM_CLUSTER_DIAMETER * GJM_CLUSTER_DIAMETER;
    cplx e0 = gjm_node_exp(c, ln0, l);
    cplx f01 = cx_zero(), f012 = cx_zero(), phi2 = cx_zero();
    if (l_any(!cluster)) {
        cplx e1 = gjm_node_exp(c, ln1, l), e2 = gjm_node_exp(c, ln2, l);
        f01 = gjm_dd2(e0, e1, x01, !cluster & (cx_abs2(x01) < R(1.0)));
        cplx f12 = gjm_dd2(e1, e2, x12, !cluster & (cx_abs2(x12) < R(1.0)));
        f012 = cx_div(cx_sub(f12, f01), x02);
    }
    if (l_any(cluster)) { /* lanes outside get zero arguments (their series is not used) */
        cplx phi1 = gjm_phi12(cx_sel(cluster, x01, cx_zero()), cx_sel(cluster, x02, cx_zero()), &phi2);
        f01 = cx_sel(cluster, cx_mul(e0, phi1), f01);
        f012 = cx_sel(cluster, cx_mul(e0, phi2), f012);
    }
    cplx d0 = e0, d1 = f01, d2 = f012;
#endif

    /* X = d0 I + d1 (i M1) - d2 M1 M2, M_k = l (A - tau I - lambda_{n_k} I). */
    cmat3 la = cm3_scale(a, l);
    cmat3 m1 = cm3_add_diag(la, cx_neg(cx_scale(cx_add(ffc_to(ln0), tau), l)));
    cmat3 m2 = cm3_add_diag(la, cx_neg(cx_scale(cx_add(ffc_to(ln1), tau), l)));
    /* separately rounded products (cm3_mul, not cm3_mul_fma): for (near-)repeated
     * eigenvalues M1 M2 cancels, and the fma form's uneven rounding of the two products
     * of a complex multiply raised the worst repeated_diagonalizable error by 50% */
    cmat3 m12 = cm3_mul(m1, m2);
    cplx id1 = cx_mul_i(d1);
    cmat3 x;
    GJ_CM3_EACH(k) x.m[k] = cx_sub(cx_mul(id1, m1.m[k]), cx_mul(d2, m12.m[k]));
    return cm3_add_diag(x, d0);
}

/* X = exp(i l Gamma) from the nine coefficients (eq. 7-8). */
GJ_INLINE cmat3 gjm_eval(gjm_coefs k, lreal l)
{
    return gjm_exp_traceless(k.c[GJM_G], gjm_traceless_part(k), l);
}

/* exp(i l M) for any 3x3 complex M (e.g. P Gamma P): M = (tr M / 3) I + traceless rest. */
GJ_INLINE cmat3 gjm_expi(cmat3 m, lreal l)
{
    cplx g = cx_scale(cm3_trace(m), R(1.0) / R(3.0));
    return gjm_exp_traceless(g, cm3_add_diag(m, cx_neg(g)), l);
}

#endif
