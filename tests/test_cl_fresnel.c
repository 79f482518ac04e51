/* Fresnel amplitudes, thin films (Airy) and interface Jones matrices on the device,
 * against the transfer-matrix reference (tests/data/optics, from shared/reference/optics)
 * and analytic optics (Brewster angle, R + T = 1, energy of the 3-D Jones matrices).
 *
 * Tolerances (shared/reference/README.md section 5): float32 closed-form Fresnel
 * reproduces r, t to 6e-6 (worst next to the critical angle) and R to 4e-7; a float32
 * Airy film r to 1.1e-6 and R to 8e-7. We test amplitudes at 1e-5 and R, T at 2e-6;
 * double at 1e-12. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cl/runtime.h"
#include "common/kernel_rows.h"

typedef struct csv {
    int ncols, nrows;
    char names[64][32];
    double *v;      /* nrows * ncols, NaN for non-numeric fields */
    char (*tag)[32]; /* first column as text, per row */
} csv;

static int csv_col(const csv *c, const char *name)
{
    for (int i = 0; i < c->ncols; i++)
        if (strcmp(c->names[i], name) == 0)
            return i;
    fail_msg("column %s missing", name);
    return -1;
}

static double at(const csv *c, int row, const char *name) { return c->v[row * c->ncols + csv_col(c, name)]; }

static void csv_load(csv *c, const char *rel)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/tests/data/optics/%s", GJPT_SOURCE_DIR, rel);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    c->ncols = 0;
    for (char *tok = strtok(line, ",\r\n"); tok && c->ncols < 64; tok = strtok(NULL, ",\r\n"))
        snprintf(c->names[c->ncols++], 32, "%s", tok);
    int cap = 4096;
    c->v = malloc(sizeof(double) * (size_t)cap * (size_t)c->ncols);
    c->tag = malloc(sizeof(*c->tag) * (size_t)cap);
    c->nrows = 0;
    while (fgets(line, sizeof line, f)) {
        if (c->nrows == cap) {
            cap *= 2;
            c->v = realloc(c->v, sizeof(double) * (size_t)cap * (size_t)c->ncols);
            c->tag = realloc(c->tag, sizeof(*c->tag) * (size_t)cap);
        }
        int col = 0;
        char *p = line;
        while (col < c->ncols) {
            char *end = strpbrk(p, ",\r\n");
            size_t len = end ? (size_t)(end - p) : strlen(p);
            char field[64];
            snprintf(field, sizeof field, "%.*s", (int)len, p);
            if (col == 0)
                snprintf(c->tag[c->nrows], 32, "%.31s", field);
            char *e;
            double x = strtod(field, &e);
            c->v[c->nrows * c->ncols + col] = (e != field) ? x : NAN;
            col++;
            if (!end || *end != ',')
                break;
            p = end + 1;
        }
        assert_int_equal(col, c->ncols);
        c->nrows++;
    }
    fclose(f);
}

static void csv_free(csv *c)
{
    free(c->v);
    free(c->tag);
}

static gj_rows g;

static int setup(void **state)
{
    (void)state;
    return gj_rows_open(&g, "tests/kernels/fresnel_eval.cl");
}

static int teardown(void **state)
{
    (void)state;
    gj_rows_close(&g);
    return 0;
}

static double *run(int dbl, const char *name, const double *in, int n, int nin, int nout)
{
    return gj_rows_run(&g, dbl, name, NULL, in, n, nin, nout);
}

static const char *cols[12] = {"rs_re", "rs_im", "rp_re", "rp_im", "ts_re", "ts_im",
                               "tp_re", "tp_im", "Rs",    "Rp",    "Ts",    "Tp"};

/* Compares kernel rows with the CSV; returns worst amplitude and power errors. */
static void compare(const csv *c, const double *out, double *worst_amp, double *worst_pow, int *worst_row)
{
    *worst_amp = 0;
    *worst_pow = 0;
    *worst_row = 0;
    for (int r = 0; r < c->nrows; r++)
        for (int j = 0; j < 12; j++) {
            double e = fabs(out[12 * r + j] - at(c, r, cols[j]));
            if (j < 8 && e > *worst_amp) {
                *worst_amp = e;
                *worst_row = r;
            }
            if (j >= 8 && e > *worst_pow)
                *worst_pow = e;
        }
}

static void check_interfaces(const char *file, const char *ni_col, int has_ni_col)
{
    csv c;
    csv_load(&c, file);
    double *in = malloc(sizeof(double) * 4 * (size_t)c.nrows);
    for (int r = 0; r < c.nrows; r++) {
        double ni = has_ni_col ? at(&c, r, ni_col) : 1.0;
        double nt_re = has_ni_col ? at(&c, r, "n_t_re") : at(&c, r, "n");
        double nt_im = has_ni_col ? at(&c, r, "n_t_im") : at(&c, r, "k");
        in[4 * r + 0] = ni;
        in[4 * r + 1] = nt_re;
        in[4 * r + 2] = nt_im;
        in[4 * r + 3] = cos(at(&c, r, "angle_deg") * M_PI / 180.0);
    }
    for (int dbl = 0; dbl < 2; dbl++) {
        if (!g.prog[dbl])
            continue;
        double *out = run(dbl, "eval_interface", in, c.nrows, 4, 12);
        double ea, ep;
        int wr;
        compare(&c, out, &ea, &ep, &wr);
        double tol_a = dbl ? 1e-12 : 1e-5, tol_p = dbl ? 1e-12 : 2e-6;
        printf("  %-16s %s: %d rows, worst |dr|,|dt| %.2e (row %d, %s %.0f deg), worst |dR|,|dT| %.2e\n", file,
               dbl ? "double" : "float ", c.nrows, ea, wr, c.tag[wr], at(&c, wr, "angle_deg"), ep);
        assert_true(ea <= tol_a);
        assert_true(ep <= tol_p);
        free(out);
    }
    free(in);
    csv_free(&c);
}

static void test_interfaces_dielectric(void **state)
{
    (void)state;
    check_interfaces("interfaces.csv", "n_i", 1);
}

static void test_interfaces_conductors(void **state)
{
    (void)state;
    check_interfaces("conductors.csv", NULL, 0);
}

/* R + T = 1 for every lossless row; beyond the critical angle R = 1, T = 0. */
static void test_lossless_energy(void **state)
{
    (void)state;
    csv c;
    csv_load(&c, "interfaces.csv");
    double *in = malloc(sizeof(double) * 4 * (size_t)c.nrows);
    for (int r = 0; r < c.nrows; r++) {
        in[4 * r + 0] = at(&c, r, "n_i");
        in[4 * r + 1] = at(&c, r, "n_t_re");
        in[4 * r + 2] = at(&c, r, "n_t_im");
        in[4 * r + 3] = cos(at(&c, r, "angle_deg") * M_PI / 180.0);
    }
    for (int dbl = 0; dbl < 2; dbl++) {
        if (!g.prog[dbl])
            continue;
        double *o = run(dbl, "eval_interface", in, c.nrows, 4, 12);
        double worst = 0;
        for (int r = 0; r < c.nrows; r++) {
            assert_true(at(&c, r, "n_t_im") == 0.0);
            worst = fmax(worst, fabs(o[12 * r + 8] + o[12 * r + 10] - 1.0));
            worst = fmax(worst, fabs(o[12 * r + 9] + o[12 * r + 11] - 1.0));
        }
        printf("  lossless %s: worst |R + T - 1| = %.2e over %d rows\n", dbl ? "double" : "float ", worst,
               c.nrows);
        assert_true(worst <= (dbl ? 1e-12 : 2e-6));
        free(o);
    }
    free(in);
    csv_free(&c);
}

/* R_p vanishes at Brewster's angle tan(theta_B) = n_t / n_i. */
static void test_brewster(void **state)
{
    (void)state;
    const double pairs[][2] = {{1.0, 1.5}, {1.0, 1.33}, {1.0, 2.4}, {1.5, 1.0}, {1.33, 1.7}};
    int n = 5;
    double in[5 * 4];
    for (int i = 0; i < n; i++) {
        in[4 * i + 0] = pairs[i][0];
        in[4 * i + 1] = pairs[i][1];
        in[4 * i + 2] = 0;
        in[4 * i + 3] = cos(atan(pairs[i][1] / pairs[i][0]));
    }
    for (int dbl = 0; dbl < 2; dbl++) {
        if (!g.prog[dbl])
            continue;
        double *o = run(dbl, "eval_interface", in, n, 4, 12);
        for (int i = 0; i < n; i++) {
            printf("  Brewster %s n %.2f -> %.2f: Rp = %.2e, Rs = %.4f\n", dbl ? "double" : "float ", pairs[i][0],
                   pairs[i][1], o[12 * i + 9], o[12 * i + 8]);
            assert_true(o[12 * i + 9] < 1e-6);
            assert_true(o[12 * i + 8] > 0.01); /* s is still reflected */
        }
        free(o);
    }
}

static void test_thin_films(void **state)
{
    (void)state;
    csv c;
    csv_load(&c, "thin_films.csv");
    double *in = malloc(sizeof(double) * 8 * (size_t)c.nrows);
    for (int r = 0; r < c.nrows; r++) {
        assert_true(at(&c, r, "d_L2_nm") == 0.0); /* single films only */
        in[8 * r + 0] = at(&c, r, "n_ambient");
        in[8 * r + 1] = at(&c, r, "n_L1_re");
        in[8 * r + 2] = at(&c, r, "n_L1_im");
        in[8 * r + 3] = at(&c, r, "d_L1_nm");
        in[8 * r + 4] = at(&c, r, "n_sub_re");
        in[8 * r + 5] = at(&c, r, "n_sub_im");
        in[8 * r + 6] = at(&c, r, "wavelength_nm");
        in[8 * r + 7] = cos(at(&c, r, "angle_deg") * M_PI / 180.0);
    }
    for (int dbl = 0; dbl < 2; dbl++) {
        if (!g.prog[dbl])
            continue;
        double *out = run(dbl, "eval_film", in, c.nrows, 8, 12);
        double ea, ep;
        int wr;
        compare(&c, out, &ea, &ep, &wr);
        printf("  thin films %s: %d rows, worst |dr|,|dt| %.2e (%s, %.0f nm, %.0f deg), worst |dR|,|dT| %.2e\n",
               dbl ? "double" : "float ", c.nrows, ea, c.tag[wr], at(&c, wr, "wavelength_nm"),
               at(&c, wr, "angle_deg"), ep);
        assert_true(ea <= (dbl ? 1e-12 : 1e-5));
        assert_true(ep <= (dbl ? 1e-12 : 2e-6));
        free(out);
    }
    free(in);
    csv_free(&c);
}

static double urand(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* Row i of eval_jones's input (tests/kernels/fresnel_eval.cl): a random normal, a direction
 * against it (row 0: normal incidence), n_i, n_t (odd rows from glass into air, with total
 * internal reflection beyond 41.8 degrees) and a random complex field. */
static void jones_geometry(uint64_t *s, int i, double *a)
{
    double nz = 2 * urand(s) - 1, ph = 2 * M_PI * urand(s), r = sqrt(1 - nz * nz);
    double nrm[3] = {r * cos(ph), r * sin(ph), nz};
    double w[3];
    double dot;
    do { /* a direction against the normal */
        double z = 2 * urand(s) - 1, p2 = 2 * M_PI * urand(s), q = sqrt(1 - z * z);
        w[0] = q * cos(p2);
        w[1] = q * sin(p2);
        w[2] = z;
        dot = w[0] * nrm[0] + w[1] * nrm[1] + w[2] * nrm[2];
    } while (dot > -1e-3);
    if (i == 0) { /* normal incidence */
        w[0] = -nrm[0];
        w[1] = -nrm[1];
        w[2] = -nrm[2];
    }
    for (int k = 0; k < 3; k++) {
        a[k] = w[k];
        a[3 + k] = nrm[k];
    }
    int flip = i & 1;
    a[6] = flip ? 1.5 : 1.0;
    a[7] = flip ? 1.0 : (1.2 + urand(s));
    for (int k = 0; k < 6; k++)
        a[8 + k] = 2 * urand(s) - 1;
}

/* |J_r E|^2 + |J_t' E|^2 = |E|^2 (radiance-normalised transmission) for any transverse
 * field and geometry of a lossless interface, and the outgoing fields are transverse. */
static void test_jones_energy(void **state)
{
    (void)state;
    enum { N = 4096 };
    double *in = malloc(sizeof(double) * 14 * N);
    uint64_t s = 12345;
    for (int i = 0; i < N; i++)
        jones_geometry(&s, i, in + 14 * i);
    for (int dbl = 0; dbl < 2; dbl++) {
        if (!g.prog[dbl])
            continue;
        double *o = run(dbl, "eval_jones", in, N, 14, 5);
        double worst = 0, worst_t = 0;
        for (int i = 0; i < N; i++) {
            double e2 = o[5 * i];
            worst = fmax(worst, fabs(o[5 * i + 1] + o[5 * i + 2] - e2) / e2);
            worst_t = fmax(worst_t, fmax(o[5 * i + 3], o[5 * i + 4]) / sqrt(e2));
        }
        printf("  Jones %s: worst relative energy error %.2e, worst longitudinal field %.2e (%d geometries)\n",
               dbl ? "double" : "float ", worst, worst_t, N);
        assert_true(worst <= (dbl ? 1e-12 : 1e-5));
        assert_true(worst_t <= (dbl ? 1e-12 : 1e-5));
        free(o);
    }
    free(in);
}

/* ||T J||_F^2 from the interface form's factors (gj_times_iface_frobenius2, which the smooth medium
 * boundary's event choice uses: |a_s|^2 ||T s||^2 + |a_p|^2 ||T p_out||^2, the cross term's trace
 * vanishing as s and p_in are orthonormal) equals the full product's, for random complex T and the
 * geometries of test_jones_energy (normal incidence, total internal reflection included).
 * Tolerance: relative 1e-5 in float, 1e-12 in double: both sides are sums of squares of O(1)
 * products (no cancellation), and they differ by the order of their roundings and by s . p_in,
 * which is zero to a few ulps. */
static void test_iface_frobenius(void **state)
{
    (void)state;
    enum { N = 4096, NIN = 32 };
    double *in = malloc(sizeof(double) * NIN * N);
    uint64_t s = 777;
    for (int i = 0; i < N; i++) {
        jones_geometry(&s, i, in + NIN * i);
        for (int k = 14; k < NIN; k++)
            in[NIN * i + k] = 2 * urand(&s) - 1;
    }
    for (int dbl = 0; dbl < 2; dbl++) {
        if (!g.prog[dbl])
            continue;
        double *o = run(dbl, "eval_iface_frobenius", in, N, NIN, 4);
        double worst = 0;
        int n_t = 0;
        for (int i = 0; i < N; i++) {
            worst = fmax(worst, fabs(o[4 * i] - o[4 * i + 1]) / o[4 * i + 1]);
            if (o[4 * i + 3] > 0) {
                worst = fmax(worst, fabs(o[4 * i + 2] - o[4 * i + 3]) / o[4 * i + 3]);
                n_t++;
            }
        }
        printf("  ||T J||^2 from the factors %s: worst relative difference to the full product %.2e (%d reflected, "
               "%d refracted)\n",
               dbl ? "double" : "float ", worst, N, n_t);
        assert_true(n_t > N / 4);
        assert_true(worst <= (dbl ? 1e-12 : 1e-5));
        free(o);
    }
    free(in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_interfaces_dielectric), cmocka_unit_test(test_interfaces_conductors),
        cmocka_unit_test(test_lossless_energy),       cmocka_unit_test(test_brewster),
        cmocka_unit_test(test_thin_films),            cmocka_unit_test(test_jones_energy),
        cmocka_unit_test(test_iface_frobenius),
    };
    return cmocka_run_group_tests_name("fresnel", tests, setup, teardown);
}
