/* The plain-C side of the vendor optics extensions (host/scene/optics.h): defaults,
 * unit conversions, checks and the local -> world resolution of axes. The JSON itself is
 * read in optics_gltf.cpp. */
#include "scene/optics.h"

#include "spectral/metals.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

static int fail(char *err, size_t errlen, const char *msg)
{
    if (err && errlen > 0) snprintf(err, errlen, "%s", msg);
    return -1;
}

gj_material_optics gj_material_optics_none(void)
{
    gj_material_optics o;
    memset(&o, 0, sizeof o);
    o.element.type = GJ_ELEMENT_NONE;
    o.element.axis[0] = 1.0f;
    o.element.qwp_fast_axis[0] = 1.0f;
    o.element.t_pass = 1.0f;
    o.element.t_block = 0.0f;
    o.medium.kind = GJ_MEDIUM_PRINCIPAL;
    for (int k = 0; k < 3; ++k) {
        o.medium.model[k] = GJ_IOR_CONSTANT;
        o.medium.axes[4 * k] = 1.0f; /* rows = identity */
        o.medium.coef[k][0] = 1.5f;
    }
    o.medium.rot_lambda = 589.3f;
    o.medium_type = GJ_MEDIUM_TYPE_ISOTROPIC;
    o.conductor.kind = GJ_CONDUCTOR_NONE;
    o.conductor.metal = -1;
    o.emitter.type = GJ_EMITTER_UNPOLARIZED;
    o.emitter.stokes[0] = 1.0f;
    o.emitter.reference_axis[0] = 1.0f;
    return o;
}

/* The kernels' formulas (kernels/optics/dispersion.h) in double, without the clamps. */
static double ior_raw(int model, const float c[6], double lambda_nm, double *n2_out)
{
    double l2 = lambda_nm * lambda_nm * 1e-6; /* um^2 */
    double n = NAN, n2 = NAN;
    switch (model) {
    case GJ_IOR_CONSTANT:
        n = c[0];
        n2 = n * fabs(n);
        break;
    case GJ_IOR_CAUCHY:
        n = c[0] + c[1] / l2 + c[2] / (l2 * l2);
        n2 = n * fabs(n);
        break;
    case GJ_IOR_SELLMEIER:
        n2 = 1.0;
        for (int i = 0; i < 3; ++i) n2 += c[i] * l2 / (l2 - c[3 + i]);
        n = n2 > 0.0 ? sqrt(n2) : NAN;
        break;
    case GJ_IOR_ABBE:
        if (c[1] <= 0.0f) {
            n = c[0];
        } else {
            double inv_v = c[1] / 20.0;
            n = c[0] + (c[0] - 1.0) * inv_v * (523655.0 / (lambda_nm * lambda_nm) - 1.5168);
            if (n < 1.0) n = 1.0;
        }
        n2 = n * fabs(n);
        break;
    default:
        break;
    }
    if (n2_out) *n2_out = n2;
    return n;
}

double gj_ior_eval(int model, const float coef[6], double lambda_nm)
{
    double n2;
    double n = ior_raw(model, coef, lambda_nm, &n2);
    if (model == GJ_IOR_SELLMEIER) return sqrt(n2 > 1.0 ? n2 : 1.0); /* the kernel clamps n >= 1 */
    return n;
}

int gj_ior_check(int model, const float coef[6], char *err, size_t errlen)
{
    static const char *const names[] = {"constant", "cauchy", "sellmeier", "abbe"};
    if (model < GJ_IOR_CONSTANT || model > GJ_IOR_ABBE) return fail(err, errlen, "unknown dispersion model");
    for (int i = 0; i < 6; ++i)
        if (!isfinite(coef[i])) return fail(err, errlen, "a coefficient is not finite");
    if (model == GJ_IOR_ABBE && coef[1] < 0.0f) return fail(err, errlen, "abbe: vd must be > 0");
    for (int l = 360; l <= 830; ++l) {
        double n2;
        double n = ior_raw(model, coef, (double)l, &n2);
        if (!isfinite(n2) || !(n2 > 0.0) || !isfinite(n) || !(n > 0.0)) {
            char msg[160];
            if (model == GJ_IOR_CONSTANT)
                snprintf(msg, sizeof msg, "index %g is not > 0", (double)coef[0]);
            else
                snprintf(msg, sizeof msg, "%s: n(lambda) is not a positive finite number at %d nm%s", names[model], l,
                         model == GJ_IOR_SELLMEIER ? " (n^2 <= 0 or a pole of the formula in 360-830 nm)" : "");
            return fail(err, errlen, msg);
        }
    }
    return 0;
}

double gj_kappa_from_attenuation(double alpha_per_m, double lambda_nm)
{
    return alpha_per_m * lambda_nm * 1e-9 / (4.0 * PI);
}

int gj_optics_normalize(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(l > 0.0) || !isfinite(l)) return -1;
    for (int k = 0; k < 3; ++k) v[k] /= l;
    return 0;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double a[3], const double b[3], double out[3])
{
    double r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, r, sizeof r);
}

int gj_optics_orthonormalize(double axes[3][3])
{
    double a[3][3];
    memcpy(a, axes, sizeof a);
    for (int i = 0; i < 3; ++i)
        if (gj_optics_normalize(a[i]) != 0) return -1;
    double c[3];
    cross3(a[0], a[1], c);
    if (fabs(dot3(c, a[2])) < 1e-6) return -1; /* not independent */
    double d = dot3(a[1], a[0]);
    for (int k = 0; k < 3; ++k) a[1][k] -= d * a[0][k];
    if (gj_optics_normalize(a[1]) != 0) return -1;
    double sign = dot3(c, a[2]) > 0.0 ? 1.0 : -1.0;
    cross3(a[0], a[1], c);
    for (int k = 0; k < 3; ++k) a[2][k] = sign * c[k];
    memcpy(axes, a, sizeof a);
    return 0;
}

void gj_optics_complete_basis(const double a[3], double b0[3], double b1[3])
{
    /* the coordinate axis least aligned with a, made orthogonal to it */
    double h[3] = {0, 0, 0};
    int m = 0;
    for (int k = 1; k < 3; ++k)
        if (fabs(a[k]) < fabs(a[m])) m = k;
    h[m] = 1.0;
    double d = dot3(h, a);
    for (int k = 0; k < 3; ++k) b0[k] = h[k] - d * a[k];
    gj_optics_normalize(b0);
    cross3(a, b0, b1);
}

void gj_stokes_from_ellipse(double degree, double psi, double chi, float out[4])
{
    out[0] = 1.0f;
    out[1] = (float)(degree * cos(2.0 * chi) * cos(2.0 * psi));
    out[2] = (float)(degree * cos(2.0 * chi) * sin(2.0 * psi));
    out[3] = (float)(degree * sin(2.0 * chi));
}

/* A (thesis eq. 8, kernels/optics/gjm.h gjm_traceless_part) from the eight anisotropic
 * coefficients, and back. */
static void raw_to_matrix(const float raw[18], double complex a[3][3])
{
    double complex c[9];
    for (int i = 0; i < 9; ++i) c[i] = raw[2 * i] + I * raw[2 * i + 1];
    const double complex qxy = c[1], uxy = c[2], vxy = c[3], qz = c[4], uxz = c[5], vxz = c[6], uyz = c[7],
                         vyz = c[8];
    a[0][0] = 0.5 * (qxy + 2.0 / 3.0 * qz);
    a[1][1] = 0.5 * (2.0 / 3.0 * qz - qxy);
    a[2][2] = -2.0 / 3.0 * qz;
    a[0][1] = 0.5 * (uxy - I * vxy);
    a[1][0] = 0.5 * (uxy + I * vxy);
    a[0][2] = 0.5 * (uxz - I * vxz);
    a[2][0] = 0.5 * (uxz + I * vxz);
    a[1][2] = 0.5 * (uyz - I * vyz);
    a[2][1] = 0.5 * (uyz + I * vyz);
}

static void matrix_to_raw(double complex a[3][3], float raw[18])
{
    double complex c[9];
    c[0] = raw[0] + I * raw[1]; /* g unchanged */
    c[4] = -1.5 * a[2][2];                /* q_z */
    c[1] = 2.0 * a[0][0] + a[2][2];       /* q_xy = 2 a00 - 2/3 q_z */
    c[2] = a[0][1] + a[1][0];             /* u_xy */
    c[3] = -I * (a[1][0] - a[0][1]);      /* v_xy: a10 - a01 = i v_xy */
    c[5] = a[0][2] + a[2][0];
    c[6] = -I * (a[2][0] - a[0][2]);
    c[7] = a[1][2] + a[2][1];
    c[8] = -I * (a[2][1] - a[1][2]);
    for (int i = 0; i < 9; ++i) {
        raw[2 * i] = (float)creal(c[i]);
        raw[2 * i + 1] = (float)cimag(c[i]);
    }
}

void gj_raw_coefficients_rotate(float raw[18], const double rot[3][3])
{
    double complex a[3][3], t[3][3], b[3][3];
    raw_to_matrix(raw, a);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            t[i][j] = 0;
            for (int k = 0; k < 3; ++k) t[i][j] += rot[i][k] * a[k][j];
        }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            b[i][j] = 0;
            for (int k = 0; k < 3; ++k) b[i][j] += t[i][k] * rot[j][k];
        }
    matrix_to_raw(b, raw);
}

int gj_raw_coefficients_check(const float raw[18], char *err, size_t errlen)
{
    double complex a[3][3], k[3][3];
    raw_to_matrix(raw, a);
    const double complex g = raw[0] + I * raw[1];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double complex gij = a[i][j] + (i == j ? g : 0.0);
            double complex gji = a[j][i] + (i == j ? g : 0.0);
            k[i][j] = (gij - conj(gji)) / (2.0 * I);
        }
    /* K Hermitian: PSD iff every principal minor is >= 0 (to rounding, relative to K's size) */
    double scale = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) scale = fmax(scale, cabs(k[i][j]));
    if (scale == 0.0) return 0;
    const double eps = 1e-6;
    double minor = 0.0; /* the most negative principal minor, in units of scale^order */
    for (int i = 0; i < 3; ++i) minor = fmin(minor, creal(k[i][i]) / scale);
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            minor = fmin(minor, creal(k[i][i] * k[j][j] - k[i][j] * k[j][i]) / (scale * scale));
    double complex det = k[0][0] * (k[1][1] * k[2][2] - k[1][2] * k[2][1]) -
                         k[0][1] * (k[1][0] * k[2][2] - k[1][2] * k[2][0]) +
                         k[0][2] * (k[1][0] * k[2][1] - k[1][1] * k[2][0]);
    minor = fmin(minor, creal(det) / (scale * scale * scale));
    if (minor < -eps) {
        char msg[200];
        snprintf(msg, sizeof msg,
                 "the coefficients amplify light (the absorbing part (Gamma - Gamma^H)/2i is not positive "
                 "semi-definite); raise Im g");
        return fail(err, errlen, msg);
    }
    return 0;
}

static int finite_all(const float *v, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int unit(const float v[3])
{
    double l = sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2]);
    return fabs(l - 1.0) < 1e-4;
}

int gj_material_optics_check(const gj_material_optics *o, char *err, size_t errlen)
{
    if (o->flags & GJ_OPTICS_ELEMENT) {
        const gj_optical_element *e = &o->element;
        if (e->type < GJ_ELEMENT_LINEAR_POLARIZER || e->type > GJ_ELEMENT_CIRCULAR_POLARIZER)
            return fail(err, errlen, "optical element of unknown type");
        if (!finite_all(e->axis, 3) || !unit(e->axis)) return fail(err, errlen, "optical element axis is not a unit vector");
        if (e->type == GJ_ELEMENT_CIRCULAR_POLARIZER && (!finite_all(e->qwp_fast_axis, 3) || !unit(e->qwp_fast_axis)))
            return fail(err, errlen, "circular polarizer's plate axis is not a unit vector");
        if (!(e->t_pass > 0.0f && e->t_pass <= 1.0f) || !(e->t_block >= 0.0f && e->t_block <= e->t_pass))
            return fail(err, errlen, "optical element transmittances out of range");
        if (!isfinite(e->retardance) || !(e->design_lambda >= 0.0f) || !isfinite(e->design_lambda))
            return fail(err, errlen, "optical element retardance is not finite");
    }
    if (o->flags & GJ_OPTICS_MEDIUM) {
        const gj_medium_desc *m = &o->medium;
        if (m->kind != GJ_MEDIUM_PRINCIPAL && m->kind != GJ_MEDIUM_RAW) return fail(err, errlen, "medium of unknown kind");
        if (!finite_all(m->axes, 9) || !finite_all(&m->coef[0][0], 18) || !finite_all(m->kappa, 3) ||
            !finite_all(m->raw, 18) || !isfinite(m->rot_power) || !isfinite(m->rot_lambda) ||
            !isfinite(m->circ_dichroism) || !finite_all(m->scat, 4))
            return fail(err, errlen, "medium has a value that is not finite");
        if (!(m->scat[0] >= 0.0f) || (m->scat[2] != 0.0f && !(m->scat[1] > 0.0f)))
            return fail(err, errlen, "medium scattering coefficient is negative (or its wavelength is not > 0)");
        if (m->phase < GJ_PHASE_ISOTROPIC || m->phase > GJ_PHASE_HG || !(fabsf(m->scat[3]) < 1.0f))
            return fail(err, errlen, "medium phase function unknown (or Henyey-Greenstein |g| >= 1)");
        if (m->kind == GJ_MEDIUM_PRINCIPAL) {
            for (int k = 0; k < 3; ++k) {
                if (!unit(&m->axes[3 * k])) return fail(err, errlen, "medium axis is not a unit vector");
                if (m->model[k] < GJ_IOR_CONSTANT || m->model[k] > GJ_IOR_ABBE)
                    return fail(err, errlen, "medium axis has an unknown dispersion model");
                if (!(m->kappa[k] >= 0.0f)) return fail(err, errlen, "medium kappa is negative");
            }
            if (!(m->rot_lambda > 0.0f)) return fail(err, errlen, "medium rot_lambda is not > 0");
        } else if (gj_raw_coefficients_check(m->raw, err, errlen) != 0) {
            return -1;
        }
    }
    if (o->flags & GJ_OPTICS_CONDUCTOR) {
        const gj_conductor *c = &o->conductor;
        if (c->kind == GJ_CONDUCTOR_TABULATED && (c->metal < 0 || c->metal >= gj_metal_count))
            return fail(err, errlen, "conductor: metal index out of range");
        if (c->kind != GJ_CONDUCTOR_TABULATED && c->kind != GJ_CONDUCTOR_CONSTANT)
            return fail(err, errlen, "conductor of unknown kind");
        if (!(c->n > 0.0f) || !(c->k >= 0.0f) || !isfinite(c->n) || !isfinite(c->k))
            return fail(err, errlen, "conductor index out of range");
    }
    if (o->flags & GJ_OPTICS_EMITTER) {
        const gj_emitter_polarization *e = &o->emitter;
        if (!finite_all(e->stokes, 4) || e->stokes[0] != 1.0f ||
            e->stokes[1] * e->stokes[1] + e->stokes[2] * e->stokes[2] + e->stokes[3] * e->stokes[3] > 1.0f + 1e-5f)
            return fail(err, errlen, "emitter Stokes vector is not (1, S1, S2, S3) with degree <= 1");
        if (!finite_all(e->reference_axis, 3) || !unit(e->reference_axis))
            return fail(err, errlen, "emitter reference axis is not a unit vector");
    }
    return 0;
}

static void apply(const double lin[3][3], const float v[3], double out[3])
{
    for (int r = 0; r < 3; ++r) out[r] = lin[r][0] * v[0] + lin[r][1] * v[1] + lin[r][2] * v[2];
}

static void store(float dst[3], const double v[3])
{
    for (int k = 0; k < 3; ++k) dst[k] = (float)v[k];
}

/* A direction through the node's linear transform, normalized. */
static int transform_dir(const double lin[3][3], float v[3], int local, const char *what, char *err,
                         size_t errlen)
{
    double w[3];
    if (local) {
        apply(lin, v, w);
    } else {
        for (int k = 0; k < 3; ++k) w[k] = v[k];
    }
    if (gj_optics_normalize(w) != 0) {
        char msg[160];
        snprintf(msg, sizeof msg, "%s has zero length in world space (node transform)", what);
        return fail(err, errlen, msg);
    }
    store(v, w);
    return 0;
}

int gj_optics_resolve(const gj_material_optics *local, uint32_t local_mask, int default_qwp,
                      const double lin[3][3], const double normal[3], gj_material_optics *out, char *err,
                      size_t errlen)
{
    *out = *local;
    if (local->flags & GJ_OPTICS_ELEMENT) {
        gj_optical_element *e = &out->element;
        const int loc = (local_mask & GJ_OPTICS_ELEMENT) != 0;
        const char *what = e->type == GJ_ELEMENT_RETARDER ? "GJPT_materials_optical_element.fast_axis"
                                                          : "GJPT_materials_optical_element.transmission_axis";
        if (transform_dir(lin, e->axis, loc, what, err, errlen) != 0) return -1;
        if (e->type == GJ_ELEMENT_CIRCULAR_POLARIZER) {
            double n[3] = {normal ? normal[0] : 0.0, normal ? normal[1] : 0.0, normal ? normal[2] : 0.0};
            if (gj_optics_normalize(n) != 0) {
                if (default_qwp)
                    return fail(err, errlen,
                                "GJPT_materials_optical_element: circular polarizer on a primitive without a "
                                "definite normal (not planar): give fast_axis");
                n[0] = n[1] = n[2] = 0.0;
            }
            store(e->normal, n);
            if (default_qwp) {
                double a[3] = {e->axis[0], e->axis[1], e->axis[2]};
                double d = dot3(a, n);
                for (int k = 0; k < 3; ++k) a[k] -= d * n[k];
                if (gj_optics_normalize(a) != 0)
                    return fail(err, errlen,
                                "GJPT_materials_optical_element.transmission_axis is along the sheet's normal");
                double na[3], f[3];
                cross3(n, a, na);
                const double c45 = sqrt(0.5);
                for (int k = 0; k < 3; ++k) f[k] = c45 * (a[k] + na[k]); /* a turned +45 deg about n */
                store(e->axis, a);
                store(e->qwp_fast_axis, f);
            } else if (transform_dir(lin, e->qwp_fast_axis, loc, "GJPT_materials_optical_element.fast_axis", err,
                                     errlen) != 0) {
                return -1;
            }
        }
    }
    if (local->flags & GJ_OPTICS_MEDIUM) {
        gj_medium_desc *m = &out->medium;
        const int loc = (local_mask & GJ_OPTICS_MEDIUM) != 0;
        if (out->medium_type == GJ_MEDIUM_TYPE_UNIAXIAL) {
            if (transform_dir(lin, &m->axes[6], loc, "GJPT_materials_medium.optic_axis", err, errlen) != 0)
                return -1;
            double c[3] = {m->axes[6], m->axes[7], m->axes[8]}, b0[3], b1[3];
            gj_optics_complete_basis(c, b0, b1);
            store(&m->axes[0], b0);
            store(&m->axes[3], b1);
        } else if (out->medium_type == GJ_MEDIUM_TYPE_BIAXIAL) {
            double ax[3][3];
            for (int r = 0; r < 3; ++r) {
                if (loc) {
                    apply(lin, &m->axes[3 * r], ax[r]);
                } else {
                    for (int k = 0; k < 3; ++k) ax[r][k] = m->axes[3 * r + k];
                }
            }
            if (gj_optics_orthonormalize(ax) != 0)
                return fail(err, errlen, "GJPT_materials_medium.axes are degenerate in world space (node transform)");
            for (int r = 0; r < 3; ++r) store(&m->axes[3 * r], ax[r]);
        } else if (out->medium_type == GJ_MEDIUM_TYPE_RAW && loc) {
            /* the rotation part of lin (Gram-Schmidt on its columns) */
            double cols[3][3];
            for (int c = 0; c < 3; ++c)
                for (int r = 0; r < 3; ++r) cols[c][r] = lin[r][c];
            if (gj_optics_orthonormalize(cols) != 0)
                return fail(err, errlen, "GJPT_materials_medium: node transform is singular");
            double rot[3][3];
            for (int c = 0; c < 3; ++c)
                for (int r = 0; r < 3; ++r) rot[r][c] = cols[c][r];
            gj_raw_coefficients_rotate(m->raw, rot);
        }
    }
    if (local->flags & GJ_OPTICS_EMITTER) {
        const int loc = (local_mask & GJ_OPTICS_EMITTER) != 0;
        if (transform_dir(lin, out->emitter.reference_axis, loc, "GJPT_emitter_polarization.reference_axis", err,
                          errlen) != 0)
            return -1;
    }
    return 0;
}

const char *gj_element_type_name(int type)
{
    switch (type) {
    case GJ_ELEMENT_LINEAR_POLARIZER: return "linear_polarizer";
    case GJ_ELEMENT_RETARDER: return "retarder";
    case GJ_ELEMENT_CIRCULAR_POLARIZER: return "circular_polarizer";
    default: return "none";
    }
}

const char *gj_medium_type_name(int type)
{
    switch (type) {
    case GJ_MEDIUM_TYPE_ISOTROPIC: return "isotropic";
    case GJ_MEDIUM_TYPE_UNIAXIAL: return "uniaxial";
    case GJ_MEDIUM_TYPE_BIAXIAL: return "biaxial";
    case GJ_MEDIUM_TYPE_RAW: return "raw";
    default: return "unknown";
    }
}
