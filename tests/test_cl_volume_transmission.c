/* KHR_materials_transmission with KHR_materials_volume through the surface's BSDF (docs/materials.md,
 * kernels/shade/volume_boundary.h, materials/dielectric.h GJ_DIELECTRIC_VOLUME) on the OpenCL device:
 *  - the interface alone (tests/kernels/volume_eval.cl): the reflectance at normal incidence with
 *    specularFactor / specularColorFactor equal to specularFactor min(((n - 1)/(n + 1))^2 c, 1) and the
 *    transmission its complement, from both sides; the rough BTDF's reciprocity f(o, i) / n_o^2 =
 *    f(i, o) / n_i^2; the single-interface albedo under a furnace never above 1, and for
 *    transmissionFactor 0.5 the mix of the glass's and the opaque base's albedos;
 *  - renders: the white furnace of a non-absorbing glass sphere with a volume (roughness 0, 0.3, 0.7);
 *    transmissionFactor 0.5 between its glass and its opaque base and not above 1; a slab's
 *    transmission equal to baseColor per interface times Beer-Lambert (attenuationColor^(d /
 *    attenuationDistance)); the roughness sweep (a row of spheres, each before a small emitter) spreads
 *    the emitter's light over the disc monotonically (docs/materials/transmission_roughness.png with GJPT_WRITE_DOC_IMAGES).
 * Statistical tolerances are stated where they are used (Monte Carlo standard errors measured from the
 * samples or from two independent renders). */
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
#include "common/cl_fixture.h"
#include "common/gltf_writer.h"
#include "common/test_util.h"
#include "device/bsdfs.h"
#include "film/film.h"
#include "image/png.h"
#include "render/render.h"
#include "scene/scene.h"
#include "spectral/metals.h"
#include "spectral/spectrum.h"

#define VI 16
#define VO 8
/* gj_bsdf_sampled.flags (kernels/materials/bsdf.h, an OpenCL header) */
#define FLAG_TRANSMISSION 2
#define FLAG_NO_MIS 32

static cl_program prog;
static cl_mem metal_buf;

static int setup(void **state)
{
    if (gj_test_cl_setup(state)) return -1;
    char path[GJ_SETTINGS_PATH_MAX + 256], err[4352];
    snprintf(path, sizeof path, "%s/tests/kernels/volume_eval.cl", g_cl.settings.source_dir);
    if (gj_cl_build_program(&g_cl, path, "", &prog, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    float *nk = gj_metal_pack();
    cl_int st;
    metal_buf = clCreateBuffer(g_cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                               sizeof(float) * 2 * GJ_METAL_SAMPLES * (size_t)gj_metal_count, nk, &st);
    CHECK(st);
    free(nk);
    return 0;
}

static int teardown(void **state)
{
    clReleaseMemObject(metal_buf);
    clReleaseProgram(prog);
    return gj_test_cl_teardown(state);
}

/* Runs `kernel` of volume_eval.cl over n rows; returns n * VO floats (malloc'd). */
static float *run(const char *kernel, const gj_gpu_bsdf *recs, int nrec, const float *in, int n)
{
    cl_int st;
    cl_kernel k = clCreateKernel(prog, kernel, &st);
    CHECK(st);
    cl_mem brec = clCreateBuffer(g_cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof *recs * (size_t)nrec,
                                 (void *)recs, &st);
    CHECK(st);
    cl_mem bin = clCreateBuffer(g_cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(float) * VI * (size_t)n,
                                (void *)in, &st);
    CHECK(st);
    cl_mem bout = clCreateBuffer(g_cl.context, CL_MEM_WRITE_ONLY, sizeof(float) * VO * (size_t)n, NULL, &st);
    CHECK(st);
    CHECK(clSetKernelArg(k, 0, sizeof brec, &brec));
    CHECK(clSetKernelArg(k, 1, sizeof metal_buf, &metal_buf));
    CHECK(clSetKernelArg(k, 2, sizeof bin, &bin));
    CHECK(clSetKernelArg(k, 3, sizeof bout, &bout));
    CHECK(clSetKernelArg(k, 4, sizeof n, &n));
    size_t g = (size_t)n;
    CHECK(clEnqueueNDRangeKernel(g_cl.queue, k, 1, NULL, &g, NULL, 0, NULL, NULL));
    float *out = malloc(sizeof(float) * VO * (size_t)n);
    assert_non_null(out);
    CHECK(clEnqueueReadBuffer(g_cl.queue, bout, CL_TRUE, 0, sizeof(float) * VO * (size_t)n, out, 0, NULL, NULL));
    clReleaseMemObject(brec);
    clReleaseMemObject(bin);
    clReleaseMemObject(bout);
    clReleaseKernel(k);
    return out;
}

/* The record of a glass with a volume (as bsdfs.c makes it from glTF): index n, GGX alpha, transmission t,
 * specularFactor w, a grey specularColorFactor c (its sigmoid is flat: c at every wavelength). */
static gj_gpu_bsdf rec_volume(float n, float alpha, float t, float w, float c)
{
    gj_gpu_bsdf r;
    memset(&r, 0, sizeof r);
    r.transmission = t;
    r.alpha = alpha;
    r.spec_factor = w;
    r.ior_model = 0;   /* GJ_IOR_CONSTANT */
    r.ior_coef[0] = n;
    r.metal = -1;
    r.flags = GJ_BSDF_REC_VOLUME | (c != 1.0f ? GJ_BSDF_REC_SPEC_F0 : 0);
    const float col[3] = {c, c, c};
    assert_int_equal(gj_rgb_to_sigmoid(col, r.spec_color), 0);
    return r;
}

static void vrow(float *a, int rec, float rho, const double wo[3], const double wi[3], float n_front, float n_back)
{
    memset(a, 0, sizeof(float) * VI);
    a[0] = (float)rec;
    a[1] = 550.0f;
    a[2] = rho;
    for (int k = 0; k < 3; k++) {
        a[3 + k] = (float)wo[k];
        a[6 + k] = wi ? (float)wi[k] : 0.0f;
    }
    a[9] = n_front;
    a[10] = n_back;
}

/* ---- the interface ------------------------------------------------------------------------------------ */
/* Normal incidence, smooth, ior 1.5 (F0 0.04; specularColorFactor above 1 is clamped to 1 by the record's
 * uplift, host/device/bsdfs.c, as for the coated base): the reflected |a_s|^2 = |a_p|^2 = specularFactor min(F0 c, 1)
 * and the transmitted ones 1 minus it (float rounding: 1e-6), from outside and from inside; the
 * transmitted weight is the base colour times the radiance compression over its probability. */
static void test_specular_normal_incidence(void **state)
{
    (void)state;
    const float ws[4] = {1.0f, 0.5f, 1.0f, 0.3f}, cs[4] = {1.0f, 1.0f, 0.5f, 0.25f};
    gj_gpu_bsdf recs[4];
    for (int m = 0; m < 4; m++) recs[m] = rec_volume(1.5f, 1e-3f, 1.0f, ws[m], cs[m]);
    float in[16 * VI];
    int k = 0;
    for (int m = 0; m < 4; m++)
        for (int side = 0; side < 2; side++)
            for (int lobe = 0; lobe < 2; lobe++, k++) {
                const double wo[3] = {0, 0, side ? -1 : 1};
                vrow(in + VI * k, m, 0.7f, wo, NULL, 1.0f, 1.5f);
                in[VI * k + 11] = lobe ? 0.999f : 0.0f;   /* reflection, transmission */
            }
    float *o = run("vol_one", recs, 4, in, 16);
    double worst = 0;
    k = 0;
    for (int m = 0; m < 4; m++)
        for (int side = 0; side < 2; side++)
            for (int lobe = 0; lobe < 2; lobe++, k++) {
                const float *r = o + VO * k;
                double c = gj_sigmoid_spectrum(recs[m].spec_color, 550.0f);   /* the uplifted grey at 550 nm */
                double want_r = ws[m] * fmin(0.04 * c, 1.0);
                double want = lobe ? 1.0 - want_r : want_r;
                double d = fmax(fabs(r[0] - want), fabs(r[1] - want));
                worst = fmax(worst, d);
                printf("  specularFactor %.1f colour %.1f, %s, %s: |a_s|^2 %.6f |a_p|^2 %.6f (want %.6f)\n", ws[m],
                       cs[m], side ? "inside" : "outside", lobe ? "transmitted" : "reflected", r[0], r[1], want);
                assert_true(d < 1e-6);
                assert_int_equal(((int)r[4] & FLAG_TRANSMISSION) != 0, lobe);
                if (lobe) {   /* weight = rho (n_o / n_x)^2 / (1 - R') */
                    double comp = side ? 1.5 * 1.5 : 1.0 / (1.5 * 1.5);
                    gj_test_assert_close(r[2], 0.7 * comp / (1.0 - want_r), 1e-5 * r[2]);
                    assert_true((int)r[4] & FLAG_NO_MIS);
                }
            }
    printf("  worst |R' - specularFactor min(F0 c, 1)| %.2e\n", worst);
    free(o);
}

/* Reciprocity of the rough interface (its microfacet lobes, before the albedo scaling of
 * materials/glass_albedo.h), reflection and refraction, with specular and tint: for the radiance BSDF
 * f(o, i) / n_o^2 = f(i, o) / n_i^2 (Veach 1997, s. 5.2), n_o and n_i the indices of the two directions'
 * sides. 200 random pairs per record; tolerance 1e-4 (float rounding of D, G and the Jacobians) plus
 * 4 eps / c^2 for the facet cosine c on the front side (see below). */
static void test_reciprocity(void **state)
{
    (void)state;
    gj_gpu_bsdf recs[3] = {rec_volume(1.5f, 0.09f, 1.0f, 1.0f, 1.0f), rec_volume(1.5f, 0.49f, 1.0f, 0.6f, 0.5f),
                           rec_volume(1.33f, 0.25f, 1.0f, 1.0f, 1.0f)};
    const int np = 200, n = 3 * np;
    float *in = calloc((size_t)n * VI, sizeof(float));
    uint64_t rs = 7;
    for (int m = 0; m < 3; m++)
        for (int p = 0; p < np; p++) {
            double w[2][3];
            for (int d = 0; d < 2; d++) {
                double z = 0.05 + 0.95 * gj_test_rnd(&rs), ph = 2 * M_PI * gj_test_rnd(&rs), s = sqrt(1 - z * z);
                int below = d == 1 ? (p % 3 != 0) : (p % 5 == 0);   /* mostly refraction, some reflection, both sides */
                w[d][0] = s * cos(ph);
                w[d][1] = s * sin(ph);
                w[d][2] = below ? -z : z;
            }
            vrow(in + VI * (m * np + p), m, 0.8f, w[0], w[1], 1.0f, m == 2 ? 1.2f : 1.5f);
        }
    float *o = run("vol_recip", recs, 3, in, n);
    double worst = 0;
    int tested = 0, bad = 0;
    for (int i = 0; i < n; i++) {
        const float *r = o + VO * i;
        double a = r[0] / (r[2] * r[2]), b = r[1] / (r[3] * r[3]);
        if (!(a > 1e-4 || b > 1e-4)) continue;
        /* float32: the facet cosine c on the front side comes from sqrt(1 - eta^2 sin^2) on the other side,
         * whose relative rounding is eps / c^2 (eps 6e-8): near a facet's grazing angle that dominates */
        const float *q = in + VI * i;
        double wo[3] = {q[3], q[4], q[5]}, wi[3] = {q[6], q[7], q[8]}, h[3], hl = 0, c = 0;
        int refr = (wo[2] > 0) != (wi[2] > 0);
        for (int j = 0; j < 3; j++) {
            h[j] = refr ? r[2] * wo[j] + r[3] * wi[j] : wo[j] + wi[j];
            hl += h[j] * h[j];
        }
        for (int j = 0; j < 3; j++) c += h[j] / sqrt(hl) * (wo[2] > 0 ? wo[j] : wi[j]);
        double tol = 1e-4 + 4 * 6e-8 / (c * c);
        double rel = fabs(a - b) / fmax(a, b);
        if (rel > tol) printf("    over its tolerance %.2e (front facet cosine %.4f)\n", tol, fabs(c));
        bad += rel > tol;
        if (rel > worst)
            printf("    worst so far: rec %d wo (%.3f %.3f %.3f) wi (%.3f %.3f %.3f): %.6g %.6g\n", i / np, in[VI * i + 3],
                   in[VI * i + 4], in[VI * i + 5], in[VI * i + 6], in[VI * i + 7], in[VI * i + 8], a, b);
        worst = fmax(worst, rel);
        tested++;
    }
    printf("  %d pairs with f > 1e-4: worst |f(o,i)/n_o^2 - f(i,o)/n_i^2| / max %.2e\n", tested, worst);
    assert_true(tested > n / 2);
    assert_int_equal(bad, 0);
    free(in);
    free(o);
}

/* The interface's albedo at wo (BSDF sampling, environment n^2 on each side: 1 for a lossless
 * interface): albedo[m][a] for the records and angles given; err the standard error. */
static void furnace(const gj_gpu_bsdf *recs, int nrec, const double *cos_o, int na, int ns, double *albedo,
                    double *err, double *trans, double *trans_err)
{
    int n = nrec * na;
    float *in = calloc((size_t)n * VI, sizeof(float));
    for (int m = 0; m < nrec; m++)
        for (int a = 0; a < na; a++) {
            double c = cos_o[a], wo[3] = {sqrt(fmax(1 - c * c, 0)), 0, c};
            float *row = in + VI * (m * na + a);
            vrow(row, m, 1.0f, wo, NULL, 1.0f, (float)recs[m].ior_coef[0]);
            row[14] = (float)ns;
            row[15] = (float)(101 + m * na + a);
        }
    float *o = run("vol_furnace", recs, nrec, in, n);
    for (int i = 0; i < n; i++) {
        albedo[i] = o[VO * i];
        err[i] = sqrt(fmax(o[VO * i + 1] - o[VO * i] * o[VO * i], 0) / ns);
        trans[i] = o[VO * i + 2];
        trans_err[i] = sqrt(fmax(o[VO * i + 4] - trans[i] * trans[i], 0) / ns);
    }
    free(in);
    free(o);
}

/* Single interface under a white furnace: smooth lossless (1 within float rounding and 5 standard
 * errors); rough, its single-scattering loss made up by the albedo scaling (materials/glass_albedo.h), 1
 * within 5 standard errors and 0.2%: the table's interpolation (measured within 0.1%); with
 * specularFactor / specularColor 1%: each lobe's efficiency is tabulated for the plain interface's Fresnel
 * weighting of the facets, which the specular scaling changes (0.6% low measured, from inside at cos 0.95).
 * The
 * opaque base (transmission 0) is the coated white base, within 0.1% of 1 (test_cl_bsdf). Then
 * transmissionFactor 0.5 is the mix 0.5 glass + 0.5 opaque base of the same wo (5 combined standard
 * errors): the opaque rest does not leak into the volume (its transmitted part is half the glass's). */
static void test_furnace_interface(void **state)
{
    (void)state;
    enum { NR = 6, NA = 5 };
    gj_gpu_bsdf recs[NR] = {rec_volume(1.5f, 1e-3f, 1.0f, 0.5f, 1.0f), rec_volume(1.5f, 0.09f, 1.0f, 1.0f, 1.0f),
                            rec_volume(1.5f, 0.49f, 1.0f, 1.0f, 1.0f), rec_volume(1.5f, 0.09f, 0.5f, 1.0f, 1.0f),
                            rec_volume(1.5f, 0.09f, 0.0f, 1.0f, 1.0f), rec_volume(1.5f, 0.09f, 1.0f, 0.5f, 0.5f)};
    const char *name[NR] = {"smooth, specularFactor 0.5", "roughness 0.3", "roughness 0.7",
                            "roughness 0.3, transmission 0.5", "roughness 0.3, transmission 0 (base)",
                            "roughness 0.3, specular 0.5 colour 0.5"};
    const double cos_o[NA] = {1.0, 0.6, 0.2, -0.6, -0.95};
    const int ns = 100000;
    double alb[NR * NA], err[NR * NA], tr[NR * NA], te[NR * NA];
    furnace(recs, NR, cos_o, NA, ns, alb, err, tr, te);
    for (int m = 0; m < NR; m++)
        for (int a = 0; a < NA; a++) {
            int i = m * NA + a;
            printf("  %-40s cos_o %+.2f: albedo %.5f +- %.5f (transmitted %.4f)\n", name[m], cos_o[a], alb[i], err[i],
                   tr[i]);
            if (m == 0) assert_true(fabs(alb[i] - 1.0) <= 5 * err[i] + 1e-4);
            else assert_true(fabs(alb[i] - 1.0) <= 5 * err[i] + (m == 5 ? 1e-2 : 2e-3));
        }
    for (int a = 0; a < NA; a++) {
        int g = 1 * NA + a, h = 3 * NA + a, o = 4 * NA + a;
        if (cos_o[a] < 0) continue;   /* from inside the base is the same opaque patch seen from the back */
        double mix = 0.5 * (alb[g] + alb[o]), e = sqrt(err[h] * err[h] + 0.25 * (err[g] * err[g] + err[o] * err[o]));
        printf("  transmission 0.5 at cos_o %.2f: %.5f, mix of the two %.5f (+- %.5f); transmitted %.4f vs %.4f / 2\n",
               cos_o[a], alb[h], mix, e, tr[h], tr[g]);
        assert_true(fabs(alb[h] - mix) <= 5 * e);
        assert_true(tr[o] == 0.0);
        assert_true(fabs(tr[h] - 0.5 * tr[g]) <= 5 * sqrt(te[h] * te[h] + 0.25 * te[g] * te[g]));
    }
}

/* ---- renders ------------------------------------------------------------------------------------------- */
enum { SP_LAT = 24, SP_LON = 48 };

/* A lat-long sphere of SP_LAT x SP_LON quads (nlat x nlon given) at c, radius r, material m. */
static void sphere_quads(const float c[3], float r, int m, int nlat, int nlon, gj_test_quad *q)
{
    for (int i = 0; i < nlat; i++)
        for (int j = 0; j < nlon; j++) {
            double t0 = M_PI * i / nlat, t1 = M_PI * (i + 1) / nlat;
            double p0 = 2 * M_PI * j / nlon, p1 = 2 * M_PI * (j + 1) / nlon;
            double tt[4] = {t0, t0, t1, t1}, pp[4] = {p0, p1, p1, p0};   /* counter-clockwise from outside */
            gj_test_quad *o = &q[i * nlon + j];
            for (int k = 0; k < 4; k++) {
                o->p[k][0] = c[0] + r * (float)(sin(tt[k]) * cos(pp[k]));
                o->p[k][1] = c[1] + r * (float)cos(tt[k]);
                o->p[k][2] = c[2] + r * (float)(sin(tt[k]) * sin(pp[k]));
            }
            o->material = m;
        }
}

/* Smooth normals of spheres of the given centres (each vertex's from its nearest centre). */
static void sphere_normals(gj_scene *s, const float (*c)[3], int nc)
{
    for (size_t v = 0; v < s->num_vertices; v++) {
        float *p = s->positions + 3 * v, *n = s->normals + 3 * v;
        int best = 0;
        double bd = INFINITY;
        for (int k = 0; k < nc; k++) {
            double d = 0;
            for (int j = 0; j < 3; j++) d += (p[j] - c[k][j]) * (p[j] - c[k][j]);
            if (d < bd) bd = d, best = k;
        }
        float d[3] = {p[0] - c[best][0], p[1] - c[best][1], p[2] - c[best][2]};
        float l = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int k = 0; k < 3; k++) n[k] = d[k] / l;
    }
}

/* A camera at (0, 0, dist) looking down -z, the half-height half_h at z = 0 filling the image. */
static gj_camera camera(double dist, double half_h, int w, int h)
{
    gj_camera cam;
    memset(&cam, 0, sizeof cam);
    cam.to_world[0] = cam.to_world[5] = cam.to_world[10] = cam.to_world[15] = 1.0f;
    cam.to_world[14] = (float)dist;
    cam.yfov = (float)(2 * atan(half_h / dist));
    cam.aspect = (float)w / h;
    cam.znear = 0.01f;
    return cam;
}

/* Renders s under a uniform environment of radiance env (0: none); the w x h linear RGB image (malloc). */
static float *render(const gj_scene *s, const gj_camera *cam, int w, int h, int spp, float env, unsigned seed)
{
    gj_render_options o = gj_test_render_options(w, h, spp, 64, cam);
    o.seed = seed;
    if (env > 0.0f) {
        o.env.type = GJ_ENV_UNIFORM;
        o.env.color[0] = o.env.color[1] = o.env.color[2] = env;
    }
    char err[512] = "";
    gj_film *film = gj_film_create(w, h, err, sizeof err);
    assert_non_null(film);
    gj_render_stats st;
    int rc = gj_render(&g_cl, s, &o, film, &st, NULL, err, sizeof err);
    if (rc) fprintf(stderr, "render failed: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal((int)st.nonfinite, 0);
    float *rgb = malloc(sizeof(float) * 3 * (size_t)w * h);
    assert_non_null(rgb);
    gj_film_resolve_rgb(film, rgb);
    gj_film_destroy(film);
    return rgb;
}

static const char *kVolumeExt = "\"extensionsUsed\":[\"KHR_materials_transmission\",\"KHR_materials_volume\","
                                "\"KHR_materials_specular\",\"KHR_materials_ior\"]";

/* One glass material with a volume: base colour, roughness, transmissionFactor, more extension members. */
static int glass_json(char *out, size_t n, float base, float rough, float trans, const char *more)
{
    return snprintf(out, n,
                    "{\"pbrMetallicRoughness\":{\"baseColorFactor\":[%g,%g,%g,1],\"metallicFactor\":0,"
                    "\"roughnessFactor\":%g},\"extensions\":{\"KHR_materials_transmission\":{\"transmissionFactor\":%g},"
                    "\"KHR_materials_volume\":{\"thicknessFactor\":1%s}%s}}",
                    base, base, base, rough, trans, "", more ? more : "");
}

/* Mean luminance-like grey (RGB mean) over the disc of radius rpx about (cx, cy), and its standard error
 * from the pixels' spread (an upper bound: the spread includes the true variation over the disc). */
static double disc_mean(const float *rgb, int w, int h, double cx, double cy, double rpx, double *se)
{
    double s = 0, sq = 0;
    int cnt = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
            if (dx * dx + dy * dy > rpx * rpx) continue;
            const float *p = rgb + 3 * ((size_t)y * w + x);
            double v = (p[0] + p[1] + p[2]) / 3.0;
            s += v;
            sq += v * v;
            cnt++;
        }
    double m = s / cnt;
    if (se) *se = sqrt(fmax(sq / cnt - m * m, 0) / cnt);
    return m;
}

/* The white furnace of one sphere (radius 1, index 1.5, no absorption) of the given material: the mean
 * over 0.9 of its disc, and its standard error. */
static double sphere_furnace(const char *dir, const char *name, const char *mat, double *se)
{
    const int nq = SP_LAT * SP_LON;
    gj_test_quad *q = malloc(sizeof *q * (size_t)nq);
    assert_non_null(q);
    const float c[1][3] = {{0, 0, 0}};
    sphere_quads(c[0], 1.0f, 0, SP_LAT, SP_LON, q);
    char mats[2048];
    snprintf(mats, sizeof mats, "[%s]", mat);
    gj_scene s;
    gj_test_load_scene(gj_test_write_quads(dir, name, q, (size_t)nq, mats, kVolumeExt, NULL), &s);
    free(q);
    assert_true(s.warnings == NULL || strstr(s.warnings, "ignored") == NULL);
    sphere_normals(&s, c, 1);
    const int w = 32, h = 32;
    gj_camera cam = camera(6.0, 1.1, w, h);
    float *img = render(&s, &cam, w, h, 256, 1.0f, 5);
    double px = h / 2.2;
    double m = disc_mean(img, w, h, 0.5 * w, 0.5 * h, 0.9 * px, se);
    free(img);
    gj_scene_free(&s);
    return m;
}

/* The white furnace of a glass sphere with a volume (no absorption, white base colour) stays at 1: the
 * smooth one through the medium boundary and through the BSDF (specularFactor 0.5: the transmission takes
 * the rest), the rough ones (0.3, 0.7) through the BSDF; then transmissionFactor 0.5 lies between its glass
 * (1) and its opaque base (0) and not above 1. Tolerance: 1% (the issue's), and 3 standard errors of the
 * disc's mean where noted. */
static void test_sphere_furnace(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("vol_furnace");
    char mat[1024];
    struct {
        const char *name;
        float rough, trans;
        const char *more;
    } cases[] = {
        {"roughness 0 (medium boundary)", 0.0f, 1.0f, NULL},
        {"roughness 0, specularFactor 0.5", 0.0f, 1.0f, ",\"KHR_materials_specular\":{\"specularFactor\":0.5}"},
        {"roughness 0.3", 0.3f, 1.0f, NULL},
        {"roughness 0.7", 0.7f, 1.0f, NULL},
        {"roughness 0.3, transmission 0.5", 0.3f, 0.5f, NULL},
        {"roughness 0.3, transmission 0", 0.3f, 0.0f, NULL},
    };
    double m[6], se[6];
    for (int k = 0; k < 6; k++) {
        glass_json(mat, sizeof mat, 1.0f, cases[k].rough, cases[k].trans, cases[k].more);
        char name[16];
        snprintf(name, sizeof name, "s%d", k);
        m[k] = sphere_furnace(dir, name, mat, &se[k]);
        printf("  furnace, %-34s: %.4f +- %.4f\n", cases[k].name, m[k], se[k]);
    }
    for (int k = 0; k < 4; k++) assert_true(fabs(m[k] - 1.0) <= 0.01);
    assert_true(m[4] <= 1.0 + 3 * se[4]);
    assert_true(m[4] >= fmin(m[2], m[5]) - 3 * se[4] - 0.01 && m[4] <= fmax(m[2], m[5]) + 3 * se[4] + 0.01);
    gj_test_remove_dir(dir);
}

/* A slab of glass (ior 1.5, thickness d = 0.5, attenuationColor 0.5 grey, attenuationDistance 0.5, base
 * colour rho = 0.5, smooth) before an emitter of radiance 1, seen at near-normal incidence (the view's
 * half angle 1.4 deg: R within 1e-5 of 0.04): T = (1 - R)^2 rho^2 tau / (1 - R^2 tau^2), tau = 0.5^(d/D)
 * (Beer-Lambert; the internal reflections are untinted, each crossing tinted once). Grey inputs are flat
 * spectra: the estimate has no colour noise, and every path is a delta chain (no Monte Carlo noise either,
 * except the reflect/refract choice: 1e-3 at 64 spp). */
static void test_slab_tint(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("vol_slab");
    gj_test_quad q[7];
    const float lo[3] = {-3, -3, -1.0f}, hi[3] = {3, 3, -0.5f};
    gj_test_box_quads(lo, hi, 0, q);
    q[6] = (gj_test_quad){{{-4, -4, -3}, {4, -4, -3}, {4, 4, -3}, {-4, 4, -3}}, 1};
    char mat[1024], mats[2048];
    glass_json(mat, sizeof mat, 0.5f, 0.0f, 1.0f, NULL);
    /* the attenuation: into the volume's object */
    char *vol = strstr(mat, "\"thicknessFactor\":1");
    assert_non_null(vol);
    char tail[1024];
    snprintf(tail, sizeof tail, "%s", vol + strlen("\"thicknessFactor\":1"));
    snprintf(vol, sizeof mat - (size_t)(vol - mat),
             "\"thicknessFactor\":1,\"attenuationColor\":[0.5,0.5,0.5],\"attenuationDistance\":0.5%s", tail);
    snprintf(mats, sizeof mats, "[%s,{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0,0,0,1]},\"emissiveFactor\":[1,1,1]}]",
             mat);
    gj_scene s;
    gj_test_load_scene(gj_test_write_quads(dir, "slab", q, 7, mats, kVolumeExt, NULL), &s);
    assert_non_null(strstr(s.material_notes[0], "tinted by the base colour at each crossing"));
    const int w = 8, h = 8;
    gj_camera cam = camera(4.0, 0.1, w, h);
    float *img = render(&s, &cam, w, h, 64, 0.0f, 3);
    double se, t = disc_mean(img, w, h, 0.5 * w, 0.5 * h, 8.0, &se);
    double R = 0.04, tau = 0.5, want = (1 - R) * (1 - R) * 0.25 * tau / (1 - R * R * tau * tau);
    printf("  slab: T %.5f +- %.5f, want (1-R)^2 rho^2 tau / (1 - R^2 tau^2) = %.5f (sqrt(rho) per crossing "
           "would give %.5f, no tint %.5f)\n",
           t, se, want, want / 0.5, want / 0.25);
    assert_true(fabs(t - want) <= 0.01 * want);
    free(img);
    gj_scene_free(&s);
    gj_test_remove_dir(dir);
}

/* ---- the roughness sweep -------------------------------------------------------------------------------- */
enum { RS_N = 5, RS_LAT = 16, RS_LON = 32, RS_W = 48, RS_R = 4 };

/* A glass sphere with a volume (ior 1.5, radius 1, white) of each roughness 0, 0.25, .., 1, with a square
 * emitter (1 wide, radiance 100) 10 behind its centre, hidden by it, in the dark (one scene per roughness:
 * a neighbour's emitter would be imaged off-centre): a smooth sphere shows the emitter as a small image at
 * its centre (and a ring at the rim), a rough one spreads its light over the disc. The statistic: the
 * light's spread, the intensity-weighted mean of (d / R)^2 over the inner disc d < 0.6 R (d the distance
 * from the centre; the rim's ring left out), increasing with
 * roughness by more than 3 standard errors of the step (each sphere's from 4 independent renders). The row of
 * the five first renders is docs/materials/transmission_roughness.png (GJPT_WRITE_DOC_IMAGES). */
static void test_roughness_sweep(void **state)
{
    (void)state;
    const char *dir = gj_test_temp_dir("vol_sweep");
    const int nq = RS_LAT * RS_LON, w = RS_W, h = RS_W, spp = 96;
    const double half_h = 1.2;
    gj_camera cam = camera(20.0, half_h, w, h);
    double px = h / (2 * half_h), spread[RS_R][RS_N];
    float *row = calloc((size_t)3 * RS_N * w * h, sizeof(float));
    assert_non_null(row);
    const float c[1][3] = {{0, 0, 0}};
    for (int k = 0; k < RS_N; k++) {
        gj_test_quad *q = malloc(sizeof *q * ((size_t)nq + 1));
        assert_non_null(q);
        sphere_quads(c[0], 1.0f, 0, RS_LAT, RS_LON, q);
        q[nq] = (gj_test_quad){{{-0.5f, -0.5f, -10}, {0.5f, -0.5f, -10}, {0.5f, 0.5f, -10}, {-0.5f, 0.5f, -10}}, 1};
        char mats[4096];
        size_t len = (size_t)snprintf(mats, sizeof mats, "[");
        len += (size_t)glass_json(mats + len, sizeof mats - len, 1.0f, (float)k / (RS_N - 1), 1.0f, NULL);
        snprintf(mats + len, sizeof mats - len,
                 ",{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0,0,0,1]},\"emissiveFactor\":[1,1,1],"
                 "\"extensions\":{\"KHR_materials_emissive_strength\":{\"emissiveStrength\":100}}}]");
        const char *ext = "\"extensionsUsed\":[\"KHR_materials_transmission\",\"KHR_materials_volume\","
                          "\"KHR_materials_emissive_strength\"]";
        char name[16];
        snprintf(name, sizeof name, "r%d", k);
        gj_scene s;
        gj_test_load_scene(gj_test_write_quads(dir, name, q, (size_t)nq + 1, mats, ext, NULL), &s);
        free(q);
        sphere_normals(&s, c, 1);
        for (int r = 0; r < RS_R; r++) {
            float *img = render(&s, &cam, w, h, spp, 0.0f, 200 + r);
            double sw = 0, sd = 0;
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++) {
                    double dx = (x + 0.5 - 0.5 * w) / px, dy = (y + 0.5 - 0.5 * h) / px, d2 = dx * dx + dy * dy;
                    const float *p = img + 3 * ((size_t)y * w + x);
                    if (r == 0) memcpy(row + 3 * ((size_t)y * RS_N * w + (size_t)k * w + x), p, 3 * sizeof(float));
                    if (d2 > 0.6 * 0.6) continue;   /* inside the rim's ring (light at grazing exits) */
                    double v = (p[0] + p[1] + p[2]) / 3;
                    sw += v;
                    sd += v * d2;
                }
            spread[r][k] = sd / sw;
            free(img);
        }
        gj_scene_free(&s);
    }
    double mean[RS_N], se[RS_N];   /* each sphere's mean over the renders and its standard error */
    printf("  spread <(d/R)^2> of the light through roughness 0, 0.25, 0.5, 0.75, 1:");
    for (int k = 0; k < RS_N; k++) {
        double m = 0, v = 0;
        for (int r = 0; r < RS_R; r++) m += spread[r][k] / RS_R;
        for (int r = 0; r < RS_R; r++) v += (spread[r][k] - m) * (spread[r][k] - m) / (RS_R - 1);
        mean[k] = m;
        se[k] = sqrt(v / RS_R);
        printf(" %.4f (+- %.4f)", m, se[k]);
    }
    printf("\n");
    int bad = 0;
    for (int k = 0; k + 1 < RS_N; k++) bad += !(mean[k + 1] - mean[k] > 3 * sqrt(se[k] * se[k] + se[k + 1] * se[k + 1]));
    if (getenv("GJPT_WRITE_DOC_IMAGES")) {
        char out[1024], err[256];
        snprintf(out, sizeof out, "%s/docs/materials/transmission_roughness.png", GJPT_SOURCE_DIR);
        assert_int_equal(gj_png_write_preview(out, RS_N * w, h, row, 0.0f, err, sizeof err), 0);
        printf("  wrote %s\n", out);
    }
    free(row);
    assert_int_equal(bad, 0);
    gj_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_specular_normal_incidence),
        cmocka_unit_test(test_reciprocity),
        cmocka_unit_test(test_furnace_interface),
        cmocka_unit_test(test_sphere_furnace),
        cmocka_unit_test(test_slab_tint),
        cmocka_unit_test(test_roughness_sweep),
    };
    if (getenv("GJPT_TEST_FILTER")) cmocka_set_test_filter(getenv("GJPT_TEST_FILTER"));   /* e.g. "*furnace*" */
    return cmocka_run_group_tests(tests, setup, teardown);
}
