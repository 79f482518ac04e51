/* Reading and writing gjm-reference/1 case files (cJSON). */
#include "tools/gjm/cases.h"

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cl/runtime.h"

const char *const gjm_coef_names[9] = {"g",     "gq_xy", "gu_xy", "gv_xy", "gq_z",
                                       "gu_xz", "gv_xz", "gu_yz", "gv_yz"};

static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return 1;
}

/* [re, im] of two finite numbers */
static int read_complex(const cJSON *v, double out[2])
{
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2)
        return 1;
    for (int k = 0; k < 2; ++k) {
        const cJSON *e = cJSON_GetArrayItem(v, k);
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
            return 1;
        out[k] = e->valuedouble;
    }
    return 0;
}

/* 3x3 of [re, im] */
static int read_matrix(const cJSON *v, double out[9][2])
{
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 3)
        return 1;
    for (int i = 0; i < 3; ++i) {
        const cJSON *row = cJSON_GetArrayItem(v, i);
        if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != 3)
            return 1;
        for (int j = 0; j < 3; ++j)
            if (read_complex(cJSON_GetArrayItem(row, j), out[3 * i + j]))
                return 1;
    }
    return 0;
}

void gjm_case_gamma(const double c[9][2], double gm[9][2])
{
    /* complex helpers on [2] arrays: A = 1/2 [[q+2/3 z, u-iv, ...]] (README section 2) */
#define SET(k, re, im) (gm[k][0] = (re), gm[k][1] = (im))
    const double *g = c[0], *qxy = c[1], *uxy = c[2], *vxy = c[3], *qz = c[4], *uxz = c[5],
                 *vxz = c[6], *uyz = c[7], *vyz = c[8];
    SET(0, 0.5 * (qxy[0] + 2.0 / 3.0 * qz[0]) + g[0], 0.5 * (qxy[1] + 2.0 / 3.0 * qz[1]) + g[1]);
    SET(4, 0.5 * (-qxy[0] + 2.0 / 3.0 * qz[0]) + g[0], 0.5 * (-qxy[1] + 2.0 / 3.0 * qz[1]) + g[1]);
    SET(8, -2.0 / 3.0 * qz[0] + g[0], -2.0 / 3.0 * qz[1] + g[1]);
    /* u - i v = (u.re + v.im) + i (u.im - v.re) */
    SET(1, 0.5 * (uxy[0] + vxy[1]), 0.5 * (uxy[1] - vxy[0]));
    SET(3, 0.5 * (uxy[0] - vxy[1]), 0.5 * (uxy[1] + vxy[0]));
    SET(2, 0.5 * (uxz[0] + vxz[1]), 0.5 * (uxz[1] - vxz[0]));
    SET(6, 0.5 * (uxz[0] - vxz[1]), 0.5 * (uxz[1] + vxz[0]));
    SET(5, 0.5 * (uyz[0] + vyz[1]), 0.5 * (uyz[1] - vyz[0]));
    SET(7, 0.5 * (uyz[0] - vyz[1]), 0.5 * (uyz[1] + vyz[0]));
#undef SET
}

double gjm_norm2(const double m[9][2])
{
    /* largest eigenvalue of the Hermitian H = M^H M by the trigonometric solution of its
     * characteristic cubic (Smith, CACM 4 (1961)); H = q I + p B with tr B = 0, the
     * eigenvalues of B are 2 cos(phi + 2 pi k/3), cos(3 phi) = det(B)/2. */
    double h[9][2];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double re = 0, im = 0;
            for (int k = 0; k < 3; ++k) { /* conj(m_ki) m_kj */
                const double *a = m[3 * k + i], *b = m[3 * k + j];
                re += a[0] * b[0] + a[1] * b[1];
                im += a[0] * b[1] - a[1] * b[0];
            }
            h[3 * i + j][0] = re;
            h[3 * i + j][1] = im;
        }
    double q = (h[0][0] + h[4][0] + h[8][0]) / 3;
    double off = h[1][0] * h[1][0] + h[1][1] * h[1][1] + h[2][0] * h[2][0] + h[2][1] * h[2][1] +
                 h[5][0] * h[5][0] + h[5][1] * h[5][1];
    double p2 = pow(h[0][0] - q, 2) + pow(h[4][0] - q, 2) + pow(h[8][0] - q, 2) + 2 * off;
    double lmax = q;
    if (p2 > 0) {
        double p = sqrt(p2 / 6);
        double complex b[9];
        for (int k = 0; k < 9; ++k)
            b[k] = (h[k][0] + I * h[k][1] - (k % 4 == 0 ? q : 0)) / p;
        double complex det = b[0] * (b[4] * b[8] - b[5] * b[7]) - b[1] * (b[3] * b[8] - b[5] * b[6]) +
                             b[2] * (b[3] * b[7] - b[4] * b[6]);
        double r = creal(det) / 2;
        r = r < -1 ? -1 : (r > 1 ? 1 : r);
        lmax = q + 2 * p * cos(acos(r) / 3);
    }
    return lmax > 0 ? sqrt(lmax) : 0;
}

double gjm_case_err(const double x[9][2], const double ref[9][2])
{
    double d = 0, r = 0;
    for (int k = 0; k < 9; ++k) {
        double a = x[k][0] - ref[k][0], b = x[k][1] - ref[k][1];
        d += a * a + b * b;
        r += ref[k][0] * ref[k][0] + ref[k][1] * ref[k][1];
    }
    double den = sqrt(r) > 1 ? sqrt(r) : 1;
    double e = sqrt(d) / den;
    return isnan(e) ? INFINITY : e;
}

double gjm_case_tolerance(int is_double, double cond_scale)
{
    if (is_double)
        return 1e-10 + 1024.0 * ldexp(1.0, -53) * cond_scale;
    return 1e-5 + 16.0 * ldexp(1.0, -24) * cond_scale;
}

static int load_case(const cJSON *c, int idx, gjm_case *out, const char *path, char *err,
                     size_t errlen)
{
    memset(out, 0, sizeof *out);
    snprintf(out->id, sizeof out->id, "#%d", idx);
    if (!cJSON_IsObject(c))
        return fail(err, errlen, "%s: case %d: not a JSON object", path, idx);
    const cJSON *id = cJSON_GetObjectItemCaseSensitive(c, "id");
    if (cJSON_IsString(id))
        snprintf(out->id, sizeof out->id, "%s", id->valuestring);
    const cJSON *fam = cJSON_GetObjectItemCaseSensitive(c, "family");
    snprintf(out->family, sizeof out->family, "%s", cJSON_IsString(fam) ? fam->valuestring : "-");
    const cJSON *l = cJSON_GetObjectItemCaseSensitive(c, "l");
    if (!cJSON_IsNumber(l) || !isfinite(l->valuedouble))
        return fail(err, errlen, "%s: case %d (%s): missing or non-numeric \"l\"", path, idx, out->id);
    out->l = l->valuedouble;
    const cJSON *coefs = cJSON_GetObjectItemCaseSensitive(c, "coefs");
    if (!cJSON_IsObject(coefs))
        return fail(err, errlen, "%s: case %d (%s): missing \"coefs\" object", path, idx, out->id);
    for (int k = 0; k < 9; ++k) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(coefs, gjm_coef_names[k]);
        if (!v)
            return fail(err, errlen, "%s: case %d (%s): missing coefs.%s", path, idx, out->id,
                        gjm_coef_names[k]);
        if (read_complex(v, out->coefs[k]))
            return fail(err, errlen, "%s: case %d (%s): coefs.%s must be [re, im] (two finite numbers)",
                        path, idx, out->id, gjm_coef_names[k]);
    }
    /* the optional reference matrices X and A */
    static const char *const mat_names[2] = {"X", "A"};
    double(*mats[2])[2] = {out->x_ref, out->a_ref};
    int *has[2] = {&out->has_ref, &out->has_a};
    for (int k = 0; k < 2; ++k) {
        const cJSON *m = cJSON_GetObjectItemCaseSensitive(c, mat_names[k]);
        if (!m)
            continue;
        if (read_matrix(m, mats[k]))
            return fail(err, errlen, "%s: case %d (%s): \"%s\" must be a 3x3 matrix of [re, im]", path, idx,
                        out->id, mat_names[k]);
        *has[k] = 1;
    }
    const cJSON *derived = cJSON_GetObjectItemCaseSensitive(c, "derived");
    const cJSON *cs = derived ? cJSON_GetObjectItemCaseSensitive(derived, "cond_scale") : NULL;
    if (cJSON_IsNumber(cs) && isfinite(cs->valuedouble)) {
        out->cond_scale = cs->valuedouble;
    } else {
        double gm[9][2];
        gjm_case_gamma(out->coefs, gm);
        const double *g = out->coefs[0];
        for (int k = 0; k < 9; k += 4)
            gm[k][0] -= g[0], gm[k][1] -= g[1];
        out->cond_scale = fabs(out->l) * (hypot(g[0], g[1]) + gjm_norm2(gm));
    }
    return 0;
}

int gjm_cases_load(const char *path, gjm_case_file *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    snprintf(out->path, sizeof out->path, "%s", path);
    size_t size = 0;
    char *text = gj_read_file(path, &size);
    if (!text)
        return fail(err, errlen, "%s: cannot read file", path);
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(text, size, &end, 0);
    if (!root) {
        long at = end ? (long)(end - text) : -1;
        free(text);
        return fail(err, errlen, "%s: not valid JSON (parse error near byte %ld)", path, at);
    }
    free(text);
    out->root = root;
    const cJSON *cases = cJSON_IsObject(root) ? cJSON_GetObjectItemCaseSensitive(root, "cases") : NULL;
    if (!cJSON_IsArray(cases)) {
        gjm_cases_free(out);
        return fail(err, errlen, "%s: no \"cases\" array at the top level", path);
    }
    int n = cJSON_GetArraySize(cases);
    out->cases = calloc(n > 0 ? (size_t)n : 1, sizeof *out->cases);
    if (!out->cases) {
        gjm_cases_free(out);
        return fail(err, errlen, "%s: out of memory", path);
    }
    int idx = 0;
    const cJSON *c;
    cJSON_ArrayForEach(c, cases) {
        if (load_case(c, idx, &out->cases[idx], path, err, errlen)) {
            gjm_cases_free(out);
            return 1;
        }
        ++idx;
    }
    out->n = n;
    return 0;
}

void gjm_cases_free(gjm_case_file *f)
{
    cJSON_Delete(f->root);
    free(f->cases);
    f->root = NULL;
    f->cases = NULL;
    f->n = 0;
}

static cJSON *matrix_json(const double m[9][2])
{
    cJSON *rows = cJSON_CreateArray();
    for (int i = 0; i < 3; ++i) {
        cJSON *row = cJSON_CreateArray();
        for (int j = 0; j < 3; ++j)
            cJSON_AddItemToArray(row, cJSON_CreateDoubleArray(m[3 * i + j], 2));
        cJSON_AddItemToArray(rows, row);
    }
    return rows;
}

static void replace_item(cJSON *obj, const char *key, cJSON *item)
{
    if (cJSON_GetObjectItemCaseSensitive(obj, key))
        cJSON_ReplaceItemInObjectCaseSensitive(obj, key, item);
    else
        cJSON_AddItemToObject(obj, key, item);
}

int gjm_cases_write(gjm_case_file *f, const double (*x_eval)[9][2], int is_double,
                    const char *path, char *err, size_t errlen)
{
    cJSON *cases = cJSON_GetObjectItemCaseSensitive((cJSON *)f->root, "cases");
    int idx = 0;
    cJSON *c;
    cJSON_ArrayForEach(c, cases) {
        const gjm_case *k = &f->cases[idx];
        replace_item(c, "X_eval", matrix_json(x_eval[idx]));
        if (k->has_ref) {
            double e = gjm_case_err(x_eval[idx], k->x_ref);
            /* JSON has no infinity: a non-finite result is reported as null */
            replace_item(c, "err", isfinite(e) ? cJSON_CreateNumber(e) : cJSON_CreateNull());
            double ratio = e / gjm_case_tolerance(is_double, k->cond_scale);
            replace_item(c, "err_ratio", isfinite(ratio) ? cJSON_CreateNumber(ratio) : cJSON_CreateNull());
        }
        ++idx;
    }
    replace_item((cJSON *)f->root, "eval_precision", cJSON_CreateString(is_double ? "double" : "float"));
    char *text = cJSON_Print((cJSON *)f->root);
    if (!text)
        return fail(err, errlen, "%s: out of memory formatting JSON", path);
    FILE *out = fopen(path, "w");
    if (!out) {
        free(text);
        return fail(err, errlen, "%s: cannot open for writing", path);
    }
    int bad = fputs(text, out) < 0 || fputc('\n', out) == EOF;
    bad |= fclose(out) != 0;
    free(text);
    if (bad)
        return fail(err, errlen, "%s: write failed", path);
    return 0;
}
