/* Film reduction of spectral samples (see film.h). */
#include "film/film.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spectral/spectrum.h"
#include "kernels/spectral/wavelength.h"

#define SUMS_PER_PIXEL GJ_FILM_SUMS /* S0..S3 x (X, Y, Z) */

struct gj_film {
    int width, height;
    size_t npix;
    double *sum;     /* npix * 12 */
    uint32_t *count; /* npix */
    uint64_t rejected, nonfinite;
};

/* Per 1 nm node: xbar, ybar, zbar, pdf, in one cache line pair for the lookup. */
typedef struct film_node { float x, y, z, p; } film_node;
static film_node nodes[GJ_CIE_COUNT];
static double inv_y_integral;
static pthread_once_t nodes_once = PTHREAD_ONCE_INIT;

static void init_nodes(void)
{
    const float *wl = gj_wavelength_table(NULL);
    for (int i = 0; i < GJ_CIE_COUNT; i++) {
        nodes[i].x = gj_cie1931_xbar[i];
        nodes[i].y = gj_cie1931_ybar[i];
        nodes[i].z = gj_cie1931_zbar[i];
        nodes[i].p = wl[i];
    }
    inv_y_integral = 1.0 / gj_cie_y_integral();
}

gj_film *gj_film_create(int width, int height, char *err, size_t errlen)
{
    if (width <= 0 || height <= 0 || (size_t)width * (size_t)height > ((size_t)1 << 31)) {
        snprintf(err, errlen, "film: bad size %d x %d", width, height);
        return NULL;
    }
    pthread_once(&nodes_once, init_nodes);
    gj_film *f = calloc(1, sizeof *f);
    if (!f) goto oom;
    f->width = width;
    f->height = height;
    f->npix = (size_t)width * (size_t)height;
    f->sum = calloc(f->npix * SUMS_PER_PIXEL, sizeof *f->sum);
    f->count = calloc(f->npix, sizeof *f->count);
    if (!f->sum || !f->count) goto oom;
    return f;
oom:
    if (f) {
        free(f->sum);
        free(f->count);
        free(f);
    }
    snprintf(err, errlen, "film: out of memory for %d x %d pixels", width, height);
    return NULL;
}

void gj_film_destroy(gj_film *f)
{
    if (!f) return;
    free(f->sum);
    free(f->count);
    free(f);
}

void gj_film_clear(gj_film *f)
{
    memset(f->sum, 0, f->npix * SUMS_PER_PIXEL * sizeof *f->sum);
    memset(f->count, 0, f->npix * sizeof *f->count);
    f->rejected = f->nonfinite = 0;
}

int gj_film_width(const gj_film *f) { return f->width; }
int gj_film_height(const gj_film *f) { return f->height; }

/* Adds the samples of pixels [p0, p1) among the n, in their order; samples with pixel >=
 * npix too where with_rejected. The counters go to *rejected and *nonfinite. */
static void add_range(gj_film *f, const gj_spectral_sample *s, size_t n, size_t p0, size_t p1, int with_rejected,
                      uint64_t *rejected, uint64_t *nonfinite)
{
    const size_t npix = f->npix;
    uint64_t rej = 0, bad = 0;
    for (size_t k = 0; k < n; k++) {
        const gj_spectral_sample *q = &s[k];
        if (q->pixel < p0 || q->pixel >= p1) {
            if (q->pixel >= npix && with_rejected) rej++;
            continue;
        }
        f->count[q->pixel]++;
        float lambda = q->lambda;
        float s0 = q->stokes[0], s1 = q->stokes[1], s2 = q->stokes[2], s3 = q->stokes[3];
        if (!(lambda >= GJ_LAMBDA_MIN && lambda <= GJ_LAMBDA_MAX) ||
            !isfinite(s0) || !isfinite(s1) || !isfinite(s2) || !isfinite(s3)) {
            bad++;
            continue;
        }
        float t;
        int i = gj_lambda_bin(lambda, &t);
        const film_node a = nodes[i], b = nodes[i + 1];
        /* The pdf exactly as gj_wavelength_pdf_eval computes it (same float ops). */
        float p = a.p + (b.p - a.p) * t;
        double w = inv_y_integral / (double)p;
        double cx = (double)(a.x + (b.x - a.x) * t) * w;
        double cy = (double)(a.y + (b.y - a.y) * t) * w;
        double cz = (double)(a.z + (b.z - a.z) * t) * w;
        double *acc = f->sum + (size_t)q->pixel * SUMS_PER_PIXEL;
        acc[0] += s0 * cx;  acc[1] += s0 * cy;  acc[2] += s0 * cz;
        acc[3] += s1 * cx;  acc[4] += s1 * cy;  acc[5] += s1 * cz;
        acc[6] += s2 * cx;  acc[7] += s2 * cy;  acc[8] += s2 * cz;
        acc[9] += s3 * cx;  acc[10] += s3 * cy; acc[11] += s3 * cz;
    }
    *rejected = rej;
    *nonfinite = bad;
}

void gj_film_add_samples(gj_film *f, const gj_spectral_sample *s, size_t n)
{
    uint64_t rej, bad;
    add_range(f, s, n, 0, f->npix, 1, &rej, &bad);
    f->rejected += rej;
    f->nonfinite += bad;
}

typedef struct film_part {
    gj_film *f;
    const gj_spectral_sample *s;
    size_t n, p0, p1;
    int with_rejected;
    uint64_t rejected, nonfinite;
} film_part;

static void *add_part(void *arg)
{
    film_part *t = arg;
    add_range(t->f, t->s, t->n, t->p0, t->p1, t->with_rejected, &t->rejected, &t->nonfinite);
    return NULL;
}

/* Below this many samples per thread the threads' start costs more than they save. */
#define FILM_SAMPLES_PER_THREAD_MIN 65536

void gj_film_add_samples_threads(gj_film *f, const gj_spectral_sample *s, size_t n, int threads)
{
    if (threads > GJ_FILM_MAX_THREADS) threads = GJ_FILM_MAX_THREADS;
    if ((size_t)threads > n / FILM_SAMPLES_PER_THREAD_MIN) threads = (int)(n / FILM_SAMPLES_PER_THREAD_MIN);
    if ((size_t)threads > f->npix) threads = (int)f->npix;
    if (threads <= 1) {
        gj_film_add_samples(f, s, n);
        return;
    }
    film_part part[GJ_FILM_MAX_THREADS];
    pthread_t tid[GJ_FILM_MAX_THREADS];
    int started[GJ_FILM_MAX_THREADS];
    for (int t = 0; t < threads; t++) {
        part[t] = (film_part){ f, s, n, f->npix * (size_t)t / (size_t)threads,
                               f->npix * (size_t)(t + 1) / (size_t)threads, t == 0, 0, 0 };
        /* part 0 on this thread, after the others have started; a part whose thread
         * cannot start runs here too */
        started[t] = t > 0 && pthread_create(&tid[t], NULL, add_part, &part[t]) == 0;
    }
    for (int t = 0; t < threads; t++)
        if (!started[t]) add_part(&part[t]);
    for (int t = 0; t < threads; t++) {
        if (started[t]) pthread_join(tid[t], NULL);
        f->rejected += part[t].rejected;
        f->nonfinite += part[t].nonfinite;
    }
}

int gj_film_merge(gj_film *dst, const gj_film *src, char *err, size_t errlen)
{
    if (dst->width != src->width || dst->height != src->height) {
        snprintf(err, errlen, "film merge: size %d x %d into %d x %d", src->width, src->height,
                 dst->width, dst->height);
        return 1;
    }
    for (size_t i = 0; i < dst->npix * SUMS_PER_PIXEL; i++) dst->sum[i] += src->sum[i];
    for (size_t i = 0; i < dst->npix; i++) dst->count[i] += src->count[i];
    dst->rejected += src->rejected;
    dst->nonfinite += src->nonfinite;
    return 0;
}

void gj_film_export_words(const gj_film *f, uint32_t *words)
{
    for (size_t i = 0; i < f->npix; i++) {
        uint32_t *w = words + i * GJ_FILM_STATE_WORDS;
        w[0] = f->count[i];
        for (int k = 0; k < SUMS_PER_PIXEL; k++) {
            uint64_t bits;
            memcpy(&bits, &f->sum[i * SUMS_PER_PIXEL + k], sizeof bits);
            w[1 + 2 * k] = (uint32_t)bits;
            w[2 + 2 * k] = (uint32_t)(bits >> 32);
        }
    }
}

void gj_film_import_words(gj_film *f, const uint32_t *words)
{
    for (size_t i = 0; i < f->npix; i++) {
        const uint32_t *w = words + i * GJ_FILM_STATE_WORDS;
        f->count[i] = w[0];
        for (int k = 0; k < SUMS_PER_PIXEL; k++) {
            uint64_t bits = (uint64_t)w[1 + 2 * k] | (uint64_t)w[2 + 2 * k] << 32;
            memcpy(&f->sum[i * SUMS_PER_PIXEL + k], &bits, sizeof bits);
        }
    }
}

void gj_film_set_counters(gj_film *f, uint64_t rejected, uint64_t nonfinite)
{
    f->rejected = rejected;
    f->nonfinite = nonfinite;
}

/* Mean XYZ of Stokes component j at pixel i. */
static void pixel_xyz(const gj_film *f, size_t i, int j, double xyz[3])
{
    uint32_t c = f->count[i];
    double inv = c ? 1.0 / (double)c : 0.0;
    const double *acc = f->sum + i * SUMS_PER_PIXEL + 3 * j;
    xyz[0] = acc[0] * inv;
    xyz[1] = acc[1] * inv;
    xyz[2] = acc[2] * inv;
}

void gj_film_resolve_xyz(const gj_film *f, float *out)
{
    for (size_t i = 0; i < f->npix; i++) {
        double xyz[3];
        pixel_xyz(f, i, 0, xyz);
        for (int c = 0; c < 3; c++) out[3 * i + c] = (float)xyz[c];
    }
}

void gj_film_resolve_rgb(const gj_film *f, float *out)
{
    for (size_t i = 0; i < f->npix; i++) {
        double xyz[3], rgb[3];
        pixel_xyz(f, i, 0, xyz);
        gj_xyz_to_rgb(xyz, rgb);
        for (int c = 0; c < 3; c++) out[3 * i + c] = (float)rgb[c];
    }
}

void gj_film_resolve_stokes_xyz(const gj_film *f, float *out)
{
    for (int j = 0; j < 4; j++) {
        float *plane = out + (size_t)j * f->npix * 3;
        for (size_t i = 0; i < f->npix; i++) {
            double xyz[3];
            pixel_xyz(f, i, j, xyz);
            for (int c = 0; c < 3; c++) plane[3 * i + c] = (float)xyz[c];
        }
    }
}

void gj_film_resolve_stokes(const gj_film *f, float *out)
{
    for (int j = 0; j < 4; j++) {
        float *plane = out + (size_t)j * f->npix * 3;
        for (size_t i = 0; i < f->npix; i++) {
            double xyz[3], rgb[3];
            pixel_xyz(f, i, j, xyz);
            gj_xyz_to_rgb(xyz, rgb);
            for (int c = 0; c < 3; c++) plane[3 * i + c] = (float)rgb[c];
        }
    }
}

const uint32_t *gj_film_counts(const gj_film *f) { return f->count; }

uint32_t gj_film_min_spp(const gj_film *f)
{
    uint32_t m = UINT32_MAX;
    for (size_t i = 0; i < f->npix; i++) m = f->count[i] < m ? f->count[i] : m;
    return m;
}

uint32_t gj_film_max_spp(const gj_film *f)
{
    uint32_t m = 0;
    for (size_t i = 0; i < f->npix; i++) m = f->count[i] > m ? f->count[i] : m;
    return m;
}

uint64_t gj_film_total_samples(const gj_film *f)
{
    uint64_t n = 0;
    for (size_t i = 0; i < f->npix; i++) n += f->count[i];
    return n;
}

uint64_t gj_film_rejected(const gj_film *f) { return f->rejected; }
uint64_t gj_film_nonfinite(const gj_film *f) { return f->nonfinite; }
