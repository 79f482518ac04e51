/* Case files of generalized Jones matrices in the reference format
 * (gjm-reference/1, /work/shared/reference/README.md section 2): reading, the error
 * metric and tolerances, and writing the file back with evaluated matrices added. */
#ifndef GJ_GJM_CASES_H
#define GJ_GJM_CASES_H

#include <stddef.h>

/* Coefficient names in the kernel's order (kernels/optics/gjm.h). */
extern const char *const gjm_coef_names[9];

typedef struct gjm_case {
    char id[64];
    char family[64];
    double l;
    double coefs[9][2];   /* [re, im] in gjm_coef_names order */
    int has_ref;          /* the case has a reference X */
    double x_ref[9][2];   /* row-major 3x3 */
    int has_a;            /* the case has the reference traceless part "A" */
    double a_ref[9][2];
    double cond_scale;    /* from derived.cond_scale, else l*(|g| + ||A||_2) */
} gjm_case;

typedef struct gjm_case_file {
    char path[512];
    void *root;           /* the parsed cJSON document (kept to write it back) */
    int n;
    gjm_case *cases;
} gjm_case_file;

/* Reads and validates a case file. On failure returns non-zero with a message naming
 * the file and the case ("f.json: case 3 (pub-0003): coefs.gq_xy must be [re, im]"). */
int gjm_cases_load(const char *path, gjm_case_file *out, char *err, size_t errlen);
void gjm_cases_free(gjm_case_file *f);

/* ||X - X_ref||_F / max(1, ||X_ref||_F) */
double gjm_case_err(const double x[9][2], const double x_ref[9][2]);
/* float: 1e-5 + 16 * 2^-24 * cond_scale; double: 1e-10 + 1024 * 2^-53 * cond_scale. */
double gjm_case_tolerance(int is_double, double cond_scale);
/* The traceless A of eq. 8 and Gamma = g I + A, in double, from the coefficients. */
void gjm_case_gamma(const double coefs[9][2], double gamma[9][2]);
/* Spectral norm of a complex 3x3 (power iteration on M^H M). */
double gjm_norm2(const double m[9][2]);

/* Adds X_eval (and err, err_ratio where a reference exists) to every case and writes
 * the document to `path`. x_eval has f->n matrices. */
int gjm_cases_write(gjm_case_file *f, const double (*x_eval)[9][2], int is_double,
                    const char *path, char *err, size_t errlen);

#endif
