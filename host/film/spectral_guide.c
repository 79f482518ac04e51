/* The wavelength guide from a pilot's samples (spectral_guide.h). */
#include "film/spectral_guide.h"

#include <math.h>
#include <stdlib.h>

#include "kernels/spectral/wavelength.h"
#include "kernels/spectral/wavelength_guide.h"
#include "spectral/spectrum.h"

struct gj_spectral_guide {
    int width, height, tile, tiles_x, tiles_y;
    float alpha;
    int mode;                         /* spectral_guide.h */
    double *xyz;                      /* tiles x 3: the pilot's XYZ sums (mode 1) */
    float edges[GJ_GUIDE_BINS - 1];   /* e_1 .. e_{K-1} */
    double *q;                        /* tiles x K target masses */
};

gj_spectral_guide *gj_spectral_guide_create(int width, int height, int tile, float alpha)
{
    if (width <= 0 || height <= 0 || tile < 1 || !(alpha > 0.0f && alpha <= 1.0f)) return NULL;
    gj_spectral_guide *g = calloc(1, sizeof *g);
    if (!g) return NULL;
    g->width = width;
    g->height = height;
    g->tile = tile;
    g->alpha = alpha;
    g->tiles_x = (width + tile - 1) / tile;
    g->tiles_y = (height + tile - 1) / tile;
    g->q = calloc((size_t)g->tiles_x * g->tiles_y * GJ_GUIDE_BINS, sizeof *g->q);
    g->xyz = calloc((size_t)g->tiles_x * g->tiles_y * 3, sizeof *g->xyz);
    if (!g->q || !g->xyz) {
        free(g->q);
        free(g->xyz);
        free(g);
        return NULL;
    }
    /* The p0 quantiles j / K, by the kernel's own inversion (so the kernel's samples of bin
     * k lie in [e_k, e_{k+1}]). */
    const float *wl = gj_wavelength_table(NULL);
    for (int j = 1; j < GJ_GUIDE_BINS; j++) {
        float pdf;
        g->edges[j - 1] = gj_sample_wavelength(wl, (float)j / GJ_GUIDE_BINS, &pdf);
    }
    return g;
}

void gj_spectral_guide_destroy(gj_spectral_guide *g)
{
    if (!g) return;
    free(g->q);
    free(g->xyz);
    free(g);
}

void gj_spectral_guide_set_mode(gj_spectral_guide *g, int mode) { g->mode = mode; }

double gj_spectral_guide_cmf_norm(float lambda)
{
    double xyz[3] = { gj_wss_xbar(lambda), gj_wss_ybar(lambda), gj_wss_zbar(lambda) }, rgb[3];
    gj_xyz_to_rgb(xyz, rgb);
    return sqrt(rgb[0] * rgb[0] + rgb[1] * rgb[1] + rgb[2] * rgb[2]);
}

/* Mode 3's weight of ybar next to ||rgbbar|| (bench/chroma.md, "Mode 3"). */
#define GJ_GUIDE_LUMINANCE_SHARE 0.5

/* ||rgbbar - Y(rgbbar) (1, 1, 1)||: the matching functions' part that the chroma sees (mode 2). */
static double chroma_norm(float lambda)
{
    double xyz[3] = { gj_wss_xbar(lambda), gj_wss_ybar(lambda), gj_wss_zbar(lambda) }, rgb[3];
    gj_xyz_to_rgb(xyz, rgb);
    double y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2], d2 = 0.0;
    for (int k = 0; k < 3; k++) d2 += (rgb[k] - y) * (rgb[k] - y);
    return sqrt(d2);
}

static int bin_of(const float *edges, float lambda)
{
    int k = 0;
    while (k < GJ_GUIDE_BINS - 1 && edges[k] <= lambda) k++;
    return k;
}

int gj_spectral_guide_bin(const float *table, float lambda) { return bin_of(table + 4, lambda); }

void gj_spectral_guide_add_samples(gj_spectral_guide *g, const gj_spectral_sample *s, size_t n)
{
    const float *wl = gj_wavelength_table(NULL);
    size_t num_pixels = (size_t)g->width * g->height;
    for (size_t i = 0; i < n; i++) {
        if (s[i].pixel >= num_pixels) continue;
        float p0 = gj_wavelength_pdf_eval(wl, s[i].lambda);
        double v = fabs((double)s[i].stokes[0]);
        if (!(p0 > 0.0f) || !isfinite(v)) continue;
        int x = (int)(s[i].pixel % (unsigned)g->width), y = (int)(s[i].pixel / (unsigned)g->width);
        size_t t = (size_t)(y / g->tile) * g->tiles_x + x / g->tile;
        g->q[t * GJ_GUIDE_BINS + bin_of(g->edges, s[i].lambda)] += v * gj_spectral_guide_cmf_norm(s[i].lambda) / p0;
        double s0 = s[i].stokes[0] / p0;
        g->xyz[3 * t] += s0 * gj_wss_xbar(s[i].lambda);
        g->xyz[3 * t + 1] += s0 * gj_wss_ybar(s[i].lambda);
        g->xyz[3 * t + 2] += s0 * gj_wss_zbar(s[i].lambda);
    }
}

float *gj_spectral_guide_table(const gj_spectral_guide *g, size_t *count)
{
    size_t tiles = (size_t)g->tiles_x * g->tiles_y;
    size_t n = GJ_GUIDE_HEADER + tiles * GJ_GUIDE_BINS;
    float *t = calloc(n, sizeof *t);
    if (!t) return NULL;
    t[0] = 1.0f;
    t[1] = (float)g->tile;
    t[2] = (float)g->tiles_x;
    t[3] = (float)g->width;
    for (int j = 0; j < GJ_GUIDE_BINS - 1; j++) t[4 + j] = g->edges[j];
    double a = g->alpha;
    double *qs = NULL;
    if (g->mode >= 1) {
        /* Q_k of the tile's colour as an RGB emitter spectrum, in 0.25 nm steps; the matching
         * functions' norm and the bin of each step are the same for every tile: once */
        enum { STEPS = 4 * (GJ_CIE_COUNT - 1) };
        qs = calloc(tiles * GJ_GUIDE_BINS, sizeof *qs);
        double *cmf_at = malloc(STEPS * sizeof *cmf_at);
        int *bin_at = malloc(STEPS * sizeof *bin_at);
        if (!qs || !cmf_at || !bin_at) {
            free(qs);
            free(cmf_at);
            free(bin_at);
            free(t);
            return NULL;
        }
        for (int j = 0; j < STEPS; j++) {
            float l = GJ_LAMBDA_MIN + 0.25f * ((float)j + 0.5f);
            cmf_at[j] = g->mode == 2 ? chroma_norm(l) : gj_spectral_guide_cmf_norm(l);
            if (g->mode == 3) cmf_at[j] += GJ_GUIDE_LUMINANCE_SHARE * gj_wss_ybar(l);
            bin_at[j] = bin_of(g->edges, l);
        }
        for (size_t i = 0; i < tiles; i++) {
            double rgb[3];
            gj_xyz_to_rgb(g->xyz + 3 * i, rgb);
            float c3[3] = { (float)fmax(rgb[0], 0.0), (float)fmax(rgb[1], 0.0), (float)fmax(rgb[2], 0.0) }, f, c[3];
            if (!(c3[0] + c3[1] + c3[2] > 0.0f) || gj_emission_params(c3, &f, c)) continue;
            for (int j = 0; j < STEPS; j++) {
                float l = GJ_LAMBDA_MIN + 0.25f * ((float)j + 0.5f);
                qs[i * GJ_GUIDE_BINS + bin_at[j]] += gj_emission_eval(f, c, l) * cmf_at[j];
            }
        }
        free(cmf_at);
        free(bin_at);
    }
    for (size_t i = 0; i < tiles; i++) {
        const double *q = (qs ? qs : g->q) + i * GJ_GUIDE_BINS;
        double sum = 0.0;
        for (int k = 0; k < GJ_GUIDE_BINS; k++) sum += q[k];
        double c = 0.0;
        float *out = t + GJ_GUIDE_HEADER + i * GJ_GUIDE_BINS;
        for (int k = 0; k < GJ_GUIDE_BINS; k++) {
            double mass = sum > 0.0 ? a / GJ_GUIDE_BINS + (1.0 - a) * q[k] / sum : 1.0 / GJ_GUIDE_BINS;
            c += mass;
            out[k] = (float)c;
        }
        out[GJ_GUIDE_BINS - 1] = 1.0f;
    }
    free(qs);
    *count = n;
    return t;
}
