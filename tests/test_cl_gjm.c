/* Generalized Jones matrices on the OpenCL device (kernels/optics/gjm.h through
 * tests/kernels/gjm_eval.cl): the reference cases (shared/reference/gjm, copied to
 * tests/data/gjm) in float and double, the construction of Gamma, algebraic properties on
 * random media, the general-trace exponential, the lane instantiation against the one-case
 * one, and the `gjm` tool. The float and the double program are each built once at width
 * 1 (the one-case kernels) and once at GJM_EVAL_LANES (the lane kernels) (group setup). */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "cl/runtime.h"
#include "common/cl_fixture.h"
#include "tools/gjm/cases.h"
#include "tools/gjm/eval.h"

typedef double complex dc;

static gj_cl cl;
static cl_program prog[2];  /* width 1: [0] float, [1] double (NULL without fp64) */
static cl_program lprog[2]; /* the same at GJM_EVAL_LANES lanes */
static gjm_case_file ref;  /* tests/data/gjm/cases.json: the reference set */
static gjm_case_file axis; /* tests/data/gjm/axis_cases.json: uniaxial, tilted axes */

#define U32 (5.9604644775390625e-08) /* 2^-24 */
#define U64 (1.1102230246251565e-16) /* 2^-53 */

/* ---- small double-complex 3x3 helpers (host side) ---- */
static void to_dc(const double m[18], dc out[9])
{
    for (int k = 0; k < 9; ++k)
        out[k] = m[2 * k] + I * m[2 * k + 1];
}
static void mul3(const dc a[9], const dc b[9], dc out[9])
{
    dc r[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    memcpy(out, r, sizeof r);
}
static double fro3(const dc a[9])
{
    double s = 0;
    for (int k = 0; k < 9; ++k)
        s += creal(a[k] * conj(a[k]));
    return sqrt(s);
}
static double fro_diff(const dc a[9], const dc b[9])
{
    dc d[9];
    for (int k = 0; k < 9; ++k)
        d[k] = a[k] - b[k];
    return fro3(d);
}
static dc det3(const dc a[9])
{
    return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
           a[2] * (a[3] * a[7] - a[4] * a[6]);
}

/* deterministic generator (splitmix64), values rounded to float so that the float and
 * the double program see the same inputs */
static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double urand(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1.0p-53;
}
static double frand(double lo, double hi) { return (double)(float)(lo + (hi - lo) * urand()); }

/* Random medium: anisotropic coefficients of scale ~1, g = n + i kappa; lossless (all
 * imaginary parts 0) or passive (kappa >= ||Im part of A||_F, so Gamma's anti-Hermitian
 * part is positive semi-definite and ||X||_2 <= 1). */
static void random_medium(double coefs[18], int lossless, double im_scale)
{
    for (int k = 1; k < 9; ++k) {
        coefs[2 * k] = frand(-1, 1);
        coefs[2 * k + 1] = lossless ? 0 : frand(-im_scale, im_scale);
    }
    coefs[0] = frand(1.0, 2.5);
    coefs[1] = 0;
    if (!lossless) {
        double c2[9][2], gm[9][2], s = 0;
        memcpy(c2, coefs, sizeof c2);
        for (int k = 1; k < 9; ++k)
            c2[k][0] = 0; /* imaginary parts only: i * Gamma_a */
        c2[0][0] = c2[0][1] = 0;
        gjm_case_gamma(c2, gm);
        for (int k = 0; k < 9; ++k)
            s += gm[k][0] * gm[k][0] + gm[k][1] * gm[k][1];
        coefs[1] = (double)(float)(sqrt(s) * (1.0 + urand()));
    }
}
static double gamma_norm(const double coefs[18])
{
    double gm[9][2], s = 0;
    gjm_case_gamma((const double(*)[2])coefs, gm);
    for (int k = 0; k < 9; ++k)
        s += gm[k][0] * gm[k][0] + gm[k][1] * gm[k][1];
    return sqrt(s);
}
/* Medium i of a random set (lossless for odd i, else passive) and a length *l with
 * l ||Gamma||_F log-uniform in [0.1, 100]; returns ||Gamma||_F. */
static double random_medium_path(double coefs[18], int i, double *l)
{
    random_medium(coefs, i % 2, 0.3);
    double nr = gamma_norm(coefs);
    *l = pow(10.0, frand(-1, 2)) / nr;
    return nr;
}
/* a value with a 12-bit significand, so sums of two stay exact in float */
static double round12(double x)
{
    int e;
    double m = frexp(x, &e);
    return ldexp(nearbyint(ldexp(m, 12)), e - 12);
}

static int setup(void **state)
{
    (void)state;
    char err[1024];
    if (gj_cl_open(&cl, gj_test_settings(), err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    for (int dbl = 0; dbl < 1 + cl.has_fp64; ++dbl)
        if (gjm_eval_build_scalar(&cl, dbl, &prog[dbl], err, sizeof err) ||
            gjm_eval_build(&cl, dbl, &lprog[dbl], err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return -1;
        }
    if (gjm_cases_load(GJPT_SOURCE_DIR "/tests/data/gjm/cases.json", &ref, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    if (gjm_cases_load(GJPT_SOURCE_DIR "/tests/data/gjm/axis_cases.json", &axis, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    for (int p = 0; p < 2; ++p) {
        if (prog[p])
            clReleaseProgram(prog[p]);
        if (lprog[p])
            clReleaseProgram(lprog[p]);
    }
    gjm_cases_free(&ref);
    gjm_cases_free(&axis);
    gj_cl_close(&cl);
    return 0;
}

/* *_lanes kernels: the lane program, GJM_EVAL_LANES cases per work-item */
static void run(int dbl, const char *kernel, const double *in, const double *l, double *out, size_t n)
{
    char err[1024];
    size_t len = strlen(kernel);
    int lanes = len > 6 && !strcmp(kernel + len - 6, "_lanes") ? GJM_EVAL_LANES : 1;
    int rc = gjm_eval_run_lanes(&cl, lanes > 1 ? lprog[dbl] : prog[dbl], dbl, kernel, lanes, in, l, out, n, NULL,
                                NULL, err, sizeof err);
    if (rc)
        fail_msg("%s", err);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Every case of `set` within err <= tol(cond_scale); prints a per-family table. */
static void check_cases(const gjm_case_file *set, int dbl, const char *kernel)
{
    if (!prog[dbl])
        skip();
    size_t n = (size_t)set->n;
    double *in = calloc(18 * n, sizeof *in), *l = calloc(n, sizeof *l), *x = calloc(18 * n, sizeof *x);
    double *errs = calloc(n, sizeof *errs), *ratios = calloc(n, sizeof *ratios);
    assert_non_null(in && l && x && errs && ratios);
    for (size_t i = 0; i < n; ++i) {
        memcpy(in + 18 * i, set->cases[i].coefs, 18 * sizeof(double));
        l[i] = set->cases[i].l;
    }
    run(dbl, kernel, in, l, x, n);
    int bad = 0;
    double strict = 0; /* float: against 1e-5 + 16 u32 l ||A||_2 (phase l Re g kept in ff) */
    for (size_t i = 0; i < n; ++i) {
        errs[i] = gjm_case_err((const double(*)[2])(x + 18 * i), set->cases[i].x_ref);
        double am[9][2];
        gjm_case_gamma(set->cases[i].coefs, am);
        for (int k = 0; k < 9; k += 4)
            am[k][0] -= set->cases[i].coefs[0][0], am[k][1] -= set->cases[i].coefs[0][1];
        strict = fmax(strict, errs[i] / (1e-5 + 16 * U32 * fabs(set->cases[i].l) * gjm_norm2(am)));
        ratios[i] = errs[i] / gjm_case_tolerance(dbl, set->cases[i].cond_scale);
        if (!(ratios[i] <= 1.0)) {
            ++bad;
            printf("  FAIL %s (%s): err %.3e, ratio %.3g\n", set->cases[i].id, set->cases[i].family,
                   errs[i], ratios[i]);
        }
    }
    /* per-family table, families in order of first appearance */
    printf("%s, %s: tolerance %s\n", kernel, dbl ? "double" : "float",
           dbl ? "1e-10 + 1024*2^-53*cond_scale" : "1e-5 + 16*2^-24*cond_scale");
    printf("  %-24s %5s %12s %12s %12s\n", "family", "count", "median err", "max err", "worst ratio");
    int *done = calloc(n, sizeof *done);
    double *tmp = calloc(n, sizeof *tmp);
    for (size_t i = 0; i < n; ++i) {
        if (done[i])
            continue;
        int cnt = 0;
        double mx = 0, wr = 0;
        for (size_t j = i; j < n; ++j)
            if (!strcmp(set->cases[j].family, set->cases[i].family)) {
                done[j] = 1;
                tmp[cnt++] = errs[j];
                mx = fmax(mx, errs[j]);
                wr = fmax(wr, ratios[j]);
            }
        qsort(tmp, (size_t)cnt, sizeof *tmp, cmp_double);
        double med = cnt % 2 ? tmp[cnt / 2] : 0.5 * (tmp[cnt / 2 - 1] + tmp[cnt / 2]);
        printf("  %-24s %5d %12.3e %12.3e %12.3g\n", set->cases[i].family, cnt, med, mx, wr);
    }
    if (!dbl)
        printf("  worst ratio against the stricter float tolerance 1e-5 + 16*2^-24*l*||A||_2: %.3g\n", strict);
    free(done);
    free(tmp);
    free(in);
    free(l);
    free(x);
    free(errs);
    free(ratios);
    assert_int_equal(bad, 0);
}

static void check_reference(int dbl, const char *kernel) { check_cases(&ref, dbl, kernel); }

static void test_reference_float(void **state)
{
    (void)state;
    check_reference(0, "gjm_eval_closed");
}

static void test_reference_double(void **state)
{
    (void)state;
    check_reference(1, "gjm_eval_closed");
}

/* The oracle used below must itself be right: Pade scaling and squaring in double. */
static void test_reference_pade_double(void **state)
{
    (void)state;
    check_reference(1, "gjm_eval_pade");
}

/* Uniaxial media with tilted optic axes (tests/data/gjm/axis_cases.json, l |A| from 30 to
 * 2.5e4): their A, rounded to float, is traceless only to ~u |A|, which the closed form must
 * take into account (a pair split by sqrt(u) |A| missed the float tolerance by 1.6x). The
 * scalar and the lane closed form, float and double. */
static void test_axis_cases_float(void **state)
{
    (void)state;
    check_cases(&axis, 0, "gjm_eval_closed");
    check_cases(&axis, 0, "gjm_eval_closed_lanes");
}

static void test_axis_cases_double(void **state)
{
    (void)state;
    check_cases(&axis, 1, "gjm_eval_closed");
    check_cases(&axis, 1, "gjm_eval_closed_lanes");
}

/* The closed form on lanes (kernels/optics/gjm.h at GJ_LANES = GJM_EVAL_LANES): every
 * reference case within the tolerance (tail group included: 296 is not a multiple of the
 * lanes), and each lane within 1/16 of the tolerance of the width-1 instantiation's result
 * (the same source; where a vector compiler may schedule, contract-free, the same
 * operations differently, or the width-1 build skips a side by a branch, the results may
 * differ by roundings; printed: how many agree bit for bit). */
static void check_lanes_reference(int dbl)
{
    if (!prog[dbl])
        skip();
    check_reference(dbl, "gjm_eval_closed_lanes");
    size_t n = (size_t)ref.n;
    double *in = calloc(18 * n, sizeof *in), *l = calloc(n, sizeof *l);
    double *xs = calloc(18 * n, sizeof *xs), *xl = calloc(18 * n, sizeof *xl);
    assert_non_null(in && l && xs && xl);
    for (size_t i = 0; i < n; ++i) {
        memcpy(in + 18 * i, ref.cases[i].coefs, 18 * sizeof(double));
        l[i] = ref.cases[i].l;
    }
    run(dbl, "gjm_eval_closed", in, l, xs, n);
    run(dbl, "gjm_eval_closed_lanes", in, l, xl, n);
    int same = 0;
    double worst = 0;
    for (size_t i = 0; i < n; ++i) {
        same += !memcmp(xs + 18 * i, xl + 18 * i, 18 * sizeof(double));
        double d = gjm_case_err((const double(*)[2])(xl + 18 * i), (const double(*)[2])(xs + 18 * i)) /
                   gjm_case_tolerance(dbl, ref.cases[i].cond_scale);
        if (!(d <= 1.0 / 16))
            fail_msg("%s: lanes differ from the scalar kernel by %.3g of the tolerance", ref.cases[i].id, d);
        worst = fmax(worst, d);
    }
    printf("closed form on %d lanes vs scalar (%s): %d of %zu cases bit-identical, worst difference %.3g of "
           "the tolerance\n", GJM_EVAL_LANES, dbl ? "double" : "float", same, n, worst);
    free(in);
    free(l);
    free(xs);
    free(xl);
}

static void test_reference_lanes_float(void **state)
{
    (void)state;
    check_lanes_reference(0);
}

static void test_reference_lanes_double(void **state)
{
    (void)state;
    check_lanes_reference(1);
}

/* GJ_LANES=32 (two 16-lane halves): every lane bit for bit the 16-lane result (the same
 * operations per lane), reference and mixed-group inputs. */
static void test_lanes32_float(void **state)
{
    (void)state;
    char err[1024];
    cl_program p32;
    if (gjm_eval_build_lanes(&cl, 0, 32, &p32, err, sizeof err))
        fail_msg("%s", err);
    size_t n = (size_t)ref.n;
    double *in = calloc(18 * n, sizeof *in), *l = calloc(n, sizeof *l);
    double *x16 = calloc(18 * n, sizeof *x16), *x32 = calloc(18 * n, sizeof *x32);
    assert_non_null(in && l && x16 && x32);
    for (size_t i = 0; i < n; ++i) { /* reversed order: other neighbours than in the 16-lane groups */
        memcpy(in + 18 * i, ref.cases[n - 1 - i].coefs, 18 * sizeof(double));
        l[i] = ref.cases[n - 1 - i].l;
    }
    run(0, "gjm_eval_closed_lanes", in, l, x16, n);
    int rc = gjm_eval_run_lanes(&cl, p32, 0, "gjm_eval_closed_lanes", 32, in, l, x32, n, NULL, NULL, err,
                                sizeof err);
    if (rc)
        fail_msg("%s", err);
    for (size_t i = 0; i < n; ++i)
        if (memcmp(x16 + 18 * i, x32 + 18 * i, 18 * sizeof(double)))
            fail_msg("%s: 32 lanes differ from 16 lanes", ref.cases[n - 1 - i].id);
    printf("closed form on 32 lanes: all %zu reference cases bit-identical to 16 lanes (float)\n", n);
    clReleaseProgram(p32);
    free(in);
    free(l);
    free(x16);
    free(x32);
}

/* Neighbouring lanes on different paths (cluster / Taylor, defective, Cardano branch,
 * near-degenerate, zero A, large l): each lane gives exactly what it gives in a group of
 * copies of itself (lane independence), and its reference within tolerance. */
static void test_lanes_mixed_group(void **state)
{
    (void)state;
    enum { L = GJM_EVAL_LANES };
    const char *fam[] = {"tiny_l", "defective", "cardano_branch", "near_degenerate", "zero_A", "large_l"};
    int pick[L], used[6] = {0};
    for (int j = 0; j < L; ++j) { /* family j % 6, its (used+1)-th case */
        int f = j % 6, seen = 0;
        pick[j] = -1;
        for (int i = 0; i < ref.n && pick[j] < 0; ++i)
            if (!strcmp(ref.cases[i].family, fam[f]) && seen++ == used[f])
                pick[j] = i;
        assert_true(pick[j] >= 0);
        used[f] += 3; /* spread over the family */
    }
    static double in[(L + L * L) * 18], l[L + L * L], x[(L + L * L) * 18];
    for (int j = 0; j < L; ++j) {
        const gjm_case *c = &ref.cases[pick[j]];
        memcpy(in + 18 * j, c->coefs, sizeof c->coefs);
        l[j] = c->l;
        for (int k = 0; k < L; ++k) { /* group j + 1: L copies of case j */
            memcpy(in + 18 * (L + L * j + k), c->coefs, sizeof c->coefs);
            l[L + L * j + k] = c->l;
        }
    }
    for (int dbl = 0; dbl < 2; ++dbl) {
        if (!prog[dbl])
            continue;
        run(dbl, "gjm_eval_closed_lanes", in, l, x, L + L * L);
        double worst = 0;
        for (int j = 0; j < L; ++j) {
            const gjm_case *c = &ref.cases[pick[j]];
            for (int k = 0; k < L; ++k)
                if (memcmp(x + 18 * j, x + 18 * (L + L * j + k), 18 * sizeof(double)))
                    fail_msg("%s (%s) in lane %d of a mixed group differs from its copy in lane %d of a uniform "
                             "group (%s)", c->id, c->family, j, k, dbl ? "double" : "float");
            double r = gjm_case_err((const double(*)[2])(x + 18 * j), c->x_ref) / gjm_case_tolerance(dbl, c->cond_scale);
            if (!(r <= 1))
                fail_msg("%s (%s) in lane %d of a mixed group: ratio %.3g (%s)", c->id, c->family, j, r,
                         dbl ? "double" : "float");
            worst = fmax(worst, r);
        }
        printf("mixed lane group (%s, %d lanes, families tiny_l / defective / cardano_branch / near_degenerate "
               "/ zero_A / large_l): lane independent, worst ratio %.3g\n", dbl ? "double" : "float", L, worst);
    }
}

/* Gamma - g I from the kernel against the reference A of every case. */
static void test_gamma_construction(void **state)
{
    (void)state;
    size_t n = (size_t)ref.n;
    double *in = calloc(18 * n, sizeof *in), *l = calloc(n, sizeof *l), *x = calloc(18 * n, sizeof *x);
    assert_non_null(in && l && x);
    for (size_t i = 0; i < n; ++i)
        memcpy(in + 18 * i, ref.cases[i].coefs, 18 * sizeof(double));
    for (int dbl = 0; dbl < 2; ++dbl) {
        if (!prog[dbl])
            continue;
        run(dbl, "gjm_gamma_of", in, l, x, n);
        double worst = 0;
        for (size_t i = 0; i < n; ++i) {
            const gjm_case *c = &ref.cases[i];
            assert_true(c->has_a);
            double d = 0, s = 0;
            for (int k = 0; k < 9; ++k) {
                double re = x[18 * i + 2 * k], im = x[18 * i + 2 * k + 1];
                if (k % 4 == 0)
                    re -= c->coefs[0][0], im -= c->coefs[0][1];
                d += pow(re - c->a_ref[k][0], 2) + pow(im - c->a_ref[k][1], 2);
                s += pow(c->a_ref[k][0], 2) + pow(c->a_ref[k][1], 2);
            }
            /* float: a few roundings of the entries (2/3 q_z) plus subtracting g back
             * (|g| up to ~2.5e2 relative to |A|) */
            double rel = sqrt(d) / fmax(sqrt(s), 1e-30);
            double gscale = hypot(c->coefs[0][0], c->coefs[0][1]) / fmax(sqrt(s), 1e-30);
            double tol = (dbl ? 8 * U64 : 8 * U32) * (1 + gscale);
            if (rel > tol)
                fail_msg("%s: Gamma - gI differs from A by %.3e (tol %.3e)", c->id, rel, tol);
            worst = fmax(worst, rel / tol);
        }
        printf("Gamma construction (%s): worst ratio %.3g\n", dbl ? "double" : "float", worst);
    }
    free(in);
    free(l);
    free(x);
}

/* Properties on random media with l ||Gamma||_F <= 100. Tolerances (documented):
 * float rounding of the 3x3 work gives errors ~ u32 * l||Gamma|| (the entries of l*A are
 * rounded once, every product adds ~u32 * |terms|), i.e. <= ~6e-6 at l||Gamma|| = 100:
 * unitarity and det are checked at 1e-5 (the figure), the semigroup law (three
 * evaluations and a product) at 1e-5 + 8 u32 * l||Gamma||, relative to max(1, ||X||);
 * double at 1e-12 + 64 u64 * l||Gamma||. */
#define NPROP 256
static void test_properties(void **state)
{
    (void)state;
    static double coefs[4 * NPROP * 18], l[4 * NPROP], x[4 * NPROP * 18], nrm[NPROP];
    for (int dbl = 0; dbl < 2; ++dbl) {
        if (!prog[dbl])
            continue;
        rng_state = 12345;
        /* items: [0,N) lossless X(l); [N,2N) lossless with g = 0 (det);
         * [2N,3N) passive X(a); [3N,4N) passive X(b); X(a+b) in a second run */
        for (int i = 0; i < NPROP; ++i) {
            double *c = coefs + 18 * i;
            random_medium(c, 1, 0);
            nrm[i] = gamma_norm(c);
            l[i] = (double)(float)(pow(10.0, frand(-2, 2)) / nrm[i]);
            memcpy(coefs + 18 * (NPROP + i), c, 18 * sizeof(double));
            coefs[18 * (NPROP + i)] = 0;
            l[NPROP + i] = l[i];
            double *p = coefs + 18 * (2 * NPROP + i);
            random_medium(p, 0, 0.3);
            memcpy(coefs + 18 * (3 * NPROP + i), p, 18 * sizeof(double));
            double lab = pow(10.0, frand(-2, 2)) / gamma_norm(p);
            l[2 * NPROP + i] = round12(lab * frand(0.1, 0.9));
            l[3 * NPROP + i] = round12(lab - l[2 * NPROP + i]);
        }
        run(dbl, "gjm_eval_closed", coefs, l, x, 4 * NPROP);
        static double lsum[NPROP], xsum[NPROP * 18];
        for (int i = 0; i < NPROP; ++i) {
            lsum[i] = l[2 * NPROP + i] + l[3 * NPROP + i];
            assert_true((double)(float)lsum[i] == lsum[i]);
        }
        run(dbl, "gjm_eval_closed", coefs + 18 * 2 * NPROP, lsum, xsum, NPROP);
        double wu = 0, wd = 0, ws = 0;
        for (int i = 0; i < NPROP; ++i) {
            double lg = l[i] * nrm[i];
            double tol1 = dbl ? 1e-12 + 64 * U64 * lg : 1e-5;
            dc xm[9], xh[9], xx[9];
            to_dc(x + 18 * i, xm);
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    xh[3 * a + b] = conj(xm[3 * b + a]);
            mul3(xh, xm, xx);
            for (int k = 0; k < 9; k += 4)
                xx[k] -= 1;
            double eu = fro3(xx);
            if (eu > tol1)
                fail_msg("lossless medium %d (l||Gamma|| = %.3g): ||X^H X - I||_F = %.3e > %.3e", i, lg, eu, tol1);
            wu = fmax(wu, eu / tol1);
            to_dc(x + 18 * (NPROP + i), xm);
            double ed = cabs(det3(xm) - 1);
            if (ed > tol1)
                fail_msg("medium %d (l||A|| ~ %.3g): |det exp(i l A) - 1| = %.3e > %.3e", i, lg, ed, tol1);
            wd = fmax(wd, ed / tol1);
            /* semigroup X(a+b) = X(a) X(b) */
            dc xa[9], xb[9], xab[9], xs[9];
            to_dc(x + 18 * (2 * NPROP + i), xa);
            to_dc(x + 18 * (3 * NPROP + i), xb);
            to_dc(xsum + 18 * i, xs);
            mul3(xa, xb, xab);
            double ls = lsum[i] * gamma_norm(coefs + 18 * (2 * NPROP + i));
            double tol3 = (dbl ? 1e-12 + 64 * U64 * ls : 1e-5 + 8 * U32 * ls) * fmax(1, fro3(xs));
            double es = fro_diff(xab, xs);
            if (es > tol3)
                fail_msg("passive medium %d (l||Gamma|| = %.3g): ||X(a)X(b) - X(a+b)|| = %.3e > %.3e", i, ls, es, tol3);
            ws = fmax(ws, es / tol3);
        }
        printf("properties (%s, %d media each): worst ratio unitarity %.3g, det %.3g, semigroup %.3g\n",
               dbl ? "double" : "float", NPROP, wu, wd, ws);
    }
}

/* Magnitude range: Gamma -> 2^k Gamma, l -> 2^-k l is an exact change of the inputs that
 * leaves X unchanged; with k = +-100 the characteristic polynomial (|A|^3 ~ 2^+-300) would
 * overflow / underflow a float unless the kernel rescales (it does, by 2^-e exactly). */
static void test_scale_invariance(void **state)
{
    (void)state;
    enum { N = 64 };
    static double coefs[3 * N * 18], l[3 * N], x[3 * N * 18];
    rng_state = 999;
    for (int i = 0; i < N; ++i) {
        double *c = coefs + 18 * i, l0;
        random_medium_path(c, i, &l0);
        l[i] = (double)(float)l0;
        for (int s = 1; s <= 2; ++s) {
            double k = s == 1 ? 0x1p100 : 0x1p-100;
            for (int j = 0; j < 18; ++j)
                coefs[18 * (s * N + i) + j] = c[j] * k;
            l[s * N + i] = l[i] / k;
        }
    }
    for (int dbl = 0; dbl < 2; ++dbl) {
        if (!prog[dbl])
            continue;
        run(dbl, "gjm_eval_closed", coefs, l, x, 3 * N);
        double worst = 0;
        for (int i = 0; i < N; ++i)
            for (int s = 1; s <= 2; ++s) {
                dc a[9], b[9];
                to_dc(x + 18 * i, a);
                to_dc(x + 18 * (s * N + i), b);
                double e = fro_diff(a, b) / fmax(1, fro3(a));
                double tol = dbl ? 1e-13 : 1e-6;
                if (!(e <= tol))
                    fail_msg("medium %d scaled by 2^%d: X differs by %.3e (%s)", i, s == 1 ? 100 : -100, e,
                             dbl ? "double" : "float");
                worst = fmax(worst, e);
            }
        printf("scale invariance (%s, Gamma * 2^+-100): worst difference %.3g\n", dbl ? "double" : "float", worst);
    }
}

/* d/dl exp(i l Gamma) = i Gamma exp(i l Gamma), by central differences in double:
 * truncation (h||Gamma||)^2/6 and rounding u64/(h||Gamma||) with h||Gamma|| = 1e-5 give
 * ~1e-11 relative; tolerance 1e-8 * max(1, ||X||) * ||Gamma||. */
static void test_derivative_double(void **state)
{
    (void)state;
    if (!prog[1])
        skip();
    enum { N = 64 };
    static double coefs[3 * N * 18], l[3 * N], x[3 * N * 18];
    rng_state = 777;
    for (int i = 0; i < N; ++i) {
        double *c = coefs + 18 * i, l0;
        double h = 1e-5 / random_medium_path(c, i, &l0);
        memcpy(coefs + 18 * (N + i), c, 18 * sizeof(double));
        memcpy(coefs + 18 * (2 * N + i), c, 18 * sizeof(double));
        l[i] = l0;
        l[N + i] = l0 + h;
        l[2 * N + i] = l0 - h;
    }
    run(1, "gjm_eval_closed", coefs, l, x, 3 * N);
    double worst = 0;
    for (int i = 0; i < N; ++i) {
        double gm[9][2];
        gjm_case_gamma((const double(*)[2])(coefs + 18 * i), gm);
        dc g[9], x0[9], xp[9], xm[9], gx[9], fd[9];
        to_dc((const double *)gm, g);
        to_dc(x + 18 * i, x0);
        to_dc(x + 18 * (N + i), xp);
        to_dc(x + 18 * (2 * N + i), xm);
        mul3(g, x0, gx);
        double h = l[N + i] - l[i], h2 = l[i] - l[2 * N + i];
        for (int k = 0; k < 9; ++k) {
            gx[k] *= I;
            fd[k] = (xp[k] - xm[k]) / (h + h2);
        }
        double tol = 1e-8 * fmax(1, fro3(x0)) * gamma_norm(coefs + 18 * i);
        double e = fro_diff(fd, gx);
        if (e > tol)
            fail_msg("medium %d: ||dX/dl - i Gamma X|| = %.3e > %.3e", i, e, tol);
        worst = fmax(worst, e / tol);
    }
    printf("derivative (double, %d media): worst ratio %.3g\n", N, worst);
}

/* exp(i l M) for general M (any trace), incl. the renderer's P Gamma P, against Pade in
 * double (the oracle passes the reference cases above). */
static void test_general_trace(void **state)
{
    (void)state;
    enum { N = 128 };
    static double m[N * 18], l[N], x[N * 18], xref[N * 18], nrm[N];
    rng_state = 4242;
    for (int i = 0; i < N; ++i) {
        double c[18], gm[9][2];
        random_medium(c, i % 3 == 0, 0.2);
        gjm_case_gamma((const double(*)[2])c, gm);
        dc g[9];
        to_dc((const double *)gm, g);
        if (i % 2) { /* P Gamma P for a random direction w */
            double w[3] = {frand(-1, 1), frand(-1, 1), frand(-1, 1)};
            double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            dc p[9];
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    p[3 * a + b] = (a == b) - w[a] * w[b] / (wn * wn);
            mul3(p, g, g);
            mul3(g, p, g);
        }
        double s = 0;
        for (int k = 0; k < 9; ++k) {
            m[18 * i + 2 * k] = (double)(float)creal(g[k]);
            m[18 * i + 2 * k + 1] = (double)(float)cimag(g[k]);
            s += pow(m[18 * i + 2 * k], 2) + pow(m[18 * i + 2 * k + 1], 2);
        }
        nrm[i] = sqrt(s);
        l[i] = (double)(float)(pow(10.0, frand(-2, 2)) / nrm[i]);
    }
    if (!prog[1])
        skip();
    run(1, "gjm_expi_pade", m, l, xref, N);
    for (int dbl = 0; dbl < 2; ++dbl) {
        run(dbl, "gjm_expi_closed", m, l, x, N);
        double worst = 0;
        for (int i = 0; i < N; ++i) {
            dc a[9], b[9];
            to_dc(x + 18 * i, a);
            to_dc(xref + 18 * i, b);
            double lg = l[i] * nrm[i];
            double tol = (dbl ? 1e-10 + 1024 * U64 * lg : 1e-5 + 16 * U32 * lg) * fmax(1, fro3(b));
            double e = fro_diff(a, b);
            if (e > tol)
                fail_msg("M %d (l||M|| = %.3g): %s closed form differs from Pade (double) by %.3e > %.3e", i, lg,
                         dbl ? "double" : "float", e, tol);
            worst = fmax(worst, e / tol);
        }
        printf("general trace exp(i l M) (%s closed form vs double Pade): worst ratio %.3g\n", dbl ? "double" : "float", worst);
    }
}

/* The gjm tool (build/gjm, next to this binary's directory): summary line on the
 * reference file, and clear failures on bad input. */
/* Runs build/gjm with args; *out gets all it printed (stdout and stderr, however long: a
 * vendor's build log can be many kilobytes), replacing what *out held. Returns the exit code. */
static int run_tool(const char *args, char **out)
{
    char exe[1024], cmd[4096];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    assert_true(k > 0);
    exe[k] = 0;
    for (int cut = 0; cut < 2; ++cut) /* .../build/tests/test_cl_gjm -> .../build */
        *strrchr(exe, '/') = 0;
    char log[] = "/tmp/gjpt-test-gjm-XXXXXX";
    int fd = mkstemp(log);
    assert_true(fd >= 0);
    close(fd);
    snprintf(cmd, sizeof cmd, "'%s/gjm' %s >'%s' 2>&1", exe, args, log);
    int st = system(cmd);
    size_t size = 0;
    free(*out);
    *out = gj_read_file(log, &size);
    if (!*out)
        *out = calloc(1, 1);
    assert_non_null(*out);
    unlink(log);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_tool(void **state)
{
    (void)state;
    char *out = NULL, args[2048];
    char dir[] = "/tmp/gjpt-test-gjm-dir-XXXXXX";
    assert_non_null(mkdtemp(dir));
    snprintf(args, sizeof args, "eval '%s/tests/data/gjm/cases.json' -o '%s/out.json'", GJPT_SOURCE_DIR, dir);
    assert_int_equal(run_tool(args, &out), 0);
    char *last = strstr(out, "296 cases, 296 within tolerance, worst ratio ");
    if (!last)
        fail_msg("unexpected gjm output:\n%s", out);
    printf("gjm eval: %s", last);
    /* the output is the input plus X_eval / err / err_ratio per case */
    char path[512], err[512];
    snprintf(path, sizeof path, "%s/out.json", dir);
    gjm_case_file f;
    assert_int_equal(gjm_cases_load(path, &f, err, sizeof err), 0);
    assert_int_equal(f.n, 296);
    gjm_cases_free(&f);
    size_t size = 0;
    char *text = gj_read_file(path, &size);
    assert_non_null(text);
    assert_non_null(strstr(text, "\"X_eval\""));
    assert_non_null(strstr(text, "\"err_ratio\""));
    free(text);

    /* bad inputs: exit 2 (as render's, core/exit_codes.h) and a message naming the file (and the case) */
    snprintf(args, sizeof args, "eval '%s/missing.json' -o '%s/o.json'", dir, dir);
    assert_int_equal(run_tool(args, &out), 2);
    assert_non_null(strstr(out, "missing.json"));
    const char *bad[][2] = {
        {"not json {", "not valid JSON"},
        {"{\"cases\": 3}", "cases"},
        {"{\"cases\": [{\"id\": \"c0\", \"l\": 1, \"coefs\": {\"g\": [1, 0]}}]}", "c0"},
        {"{\"cases\": [{\"id\": \"c1\", \"l\": 1, \"coefs\": {\"g\": [1, 0], \"gq_xy\": [0], \"gu_xy\": [0, 0],"
         "\"gv_xy\": [0, 0], \"gq_z\": [0, 0], \"gu_xz\": [0, 0], \"gv_xz\": [0, 0], \"gu_yz\": [0, 0],"
         "\"gv_yz\": [0, 0]}}]}", "gq_xy"},
        {"{\"cases\": [{\"id\": \"c2\", \"coefs\": {}}]}", "\"l\""},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        snprintf(path, sizeof path, "%s/bad%zu.json", dir, i);
        FILE *fp = fopen(path, "w");
        assert_non_null(fp);
        fputs(bad[i][0], fp);
        fclose(fp);
        snprintf(args, sizeof args, "eval '%s' -o '%s/o.json'", path, dir);
        int rc = run_tool(args, &out);
        if (rc != 2 || !strstr(out, path) || !strstr(out, bad[i][1]))
            fail_msg("bad input %zu: exit %d, message: %s", i, rc, out);
    }
    /* --double on a device without fp64: a clear refusal (simulated on this device) */
    gj_cl nofp64 = cl;
    nofp64.has_fp64 = 0;
    cl_program none = NULL;
    assert_int_not_equal(gjm_eval_build(&nofp64, 1, &none, err, sizeof err), 0);
    assert_null(none);
    assert_non_null(strstr(err, "no double precision"));
    /* a device whose compiler refuses the lane code (simulated: an invalid lane count in the
     * extra options): the tool says so and evaluates with the one-case kernels */
    snprintf(args, sizeof args, "eval '%s/tests/data/gjm/cases.json' -o '%s/scalar.json'", GJPT_SOURCE_DIR, dir);
    setenv("GJM_EXTRA_OPTS", "-DGJ_LANES=5", 1);
    int rc = run_tool(args, &out);
    unsetenv("GJM_EXTRA_OPTS");
    if (rc != 0 || !strstr(out, "lane kernels do not build") || !strstr(out, "296 cases, 296 within tolerance"))
        fail_msg("fallback to the one-case kernels: exit %d, output:\n%s", rc, out);
    assert_int_equal(run_tool("--help", &out), 0);
    assert_non_null(strstr(out, "usage: gjm eval"));
    /* usage: exit 1 */
    assert_int_equal(run_tool("eval", &out), 1);
    assert_int_equal(run_tool("frobnicate", &out), 1);
    snprintf(args, sizeof args, "eval '%s/tests/data/gjm/cases.json' -o '%s/o.json' --bogus", GJPT_SOURCE_DIR, dir);
    assert_int_equal(run_tool(args, &out), 1);
    /* a case out of tolerance (reference X = 5 I, exp(0) = I): exit 6, the output written */
    snprintf(path, sizeof path, "%s/wrong.json", dir);
    FILE *fw = fopen(path, "w");
    assert_non_null(fw);
    fputs("{\"cases\": [{\"id\": \"wrong\", \"l\": 1, \"coefs\": {\"g\": [0, 0], \"gq_xy\": [0, 0], "
          "\"gu_xy\": [0, 0], \"gv_xy\": [0, 0], \"gq_z\": [0, 0], \"gu_xz\": [0, 0], \"gv_xz\": [0, 0], "
          "\"gu_yz\": [0, 0], \"gv_yz\": [0, 0]}, \"X\": [[[5, 0], [0, 0], [0, 0]], [[0, 0], [5, 0], [0, 0]], "
          "[[0, 0], [0, 0], [5, 0]]]}]}", fw);
    fclose(fw);
    snprintf(args, sizeof args, "eval '%s' -o '%s/wrong_out.json'", path, dir);
    int trc = run_tool(args, &out);
    if (trc != 6 || !strstr(out, "1 cases, 0 within tolerance") || !strstr(out, "out of tolerance"))
        fail_msg("a case out of tolerance: exit %d, output:\n%s", trc, out);
    snprintf(path, sizeof path, "%s/wrong_out.json", dir);
    assert_int_equal(access(path, R_OK), 0);
    free(out);
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    assert_int_equal(system(args), 0);
}


/* math/elementary.h on the device against the host's libm in double: (cos, sin) with
 * |theta| up to 1e5 and beyond the inline range (2^20 float, 2^30 double: the builtins),
 * atan2 in all quadrants (zeros included), cbrt over the normal range, exp over the
 * range with normal results. Bounds: the functions' stated accuracy (a few ulp) with
 * margin: |cos/sin error| <= 4u, relative error <= 8u for atan2 and cbrt, <= 4u for exp,
 * u the unit roundoff of the precision. */
static void test_elementary(void **state)
{
    (void)state;
    enum { NE = 4096 };
    static double in[NE * 18], l[NE], out[NE * 18];
    for (int dbl = 0; dbl < 2; ++dbl) {
        if (!prog[dbl])
            continue;
        double u = dbl ? U64 : U32;
        rng_state = 777;
        for (int i = 0; i < NE; ++i) {
            double *p = in + 18 * i;
            memset(p, 0, 18 * sizeof(double));
            double th = (2 * urand() - 1) * pow(10.0, 5 * urand());
            if (i % 64 == 0)
                th *= 1e3; /* beyond the inline range */
            double ay = (2 * urand() - 1) * pow(10.0, 6 * urand() - 3), ax = (2 * urand() - 1) * pow(10.0, 6 * urand() - 3);
            if (i % 17 == 0)
                ay = 0;
            if (i % 19 == 0)
                ax = 0;
            double c = pow(10.0, (dbl ? 600 : 74) * urand() - (dbl ? 300 : 37));
            double e = dbl ? 1400 * urand() - 700 : 175 * urand() - 87;
            double v[5] = {th, ay, ax, c, e};
            for (int k = 0; k < 5; ++k)
                p[k] = dbl ? v[k] : (double)(float)v[k];
            l[i] = 0;
        }
        run(dbl, "gjm_elementary", in, l, out, NE);
        double w[4] = {0, 0, 0, 0};
        for (int i = 0; i < NE; ++i) {
            const double *p = in + 18 * i, *q = out + 18 * i;
            w[0] = fmax(w[0], fmax(fabs(q[0] - cos(p[0])), fabs(q[1] - sin(p[0]))) / u);
            double at = atan2(p[1], p[2]);
            w[1] = fmax(w[1], at == 0 ? (q[2] != 0) * 1e300 : fabs(q[2] - at) / fabs(at) / u);
            w[2] = fmax(w[2], fabs(q[3] - cbrt(p[3])) / cbrt(p[3]) / u);
            w[3] = fmax(w[3], fabs(q[4] - exp(p[4])) / exp(p[4]) / u);
        }
        printf("elementary (%s): worst error / u: cos,sin %.3g, atan2 %.3g, cbrt %.3g, exp %.3g\n",
               dbl ? "double" : "float", w[0], w[1], w[2], w[3]);
        assert_true(w[0] <= 4);
        assert_true(w[1] <= 8);
        assert_true(w[2] <= 8);
        assert_true(w[3] <= 4);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_elementary),
        cmocka_unit_test(test_gamma_construction),
        cmocka_unit_test(test_reference_float),
        cmocka_unit_test(test_reference_double),
        cmocka_unit_test(test_reference_pade_double),
        cmocka_unit_test(test_axis_cases_float),
        cmocka_unit_test(test_axis_cases_double),
        cmocka_unit_test(test_reference_lanes_float),
        cmocka_unit_test(test_reference_lanes_double),
        cmocka_unit_test(test_lanes_mixed_group),
        cmocka_unit_test(test_lanes32_float),
        cmocka_unit_test(test_properties),
        cmocka_unit_test(test_scale_invariance),
        cmocka_unit_test(test_derivative_double),
        cmocka_unit_test(test_general_trace),
        cmocka_unit_test(test_tool),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
