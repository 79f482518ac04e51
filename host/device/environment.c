/* The environment on the device: none, a uniform radiance (frame constants only) or an
 * equirectangular map (env_tex: sigmoid coefficients and scale per texel; env_cdf: the
 * marginal CDF of the rows, then each row's conditional CDF, both by luminance times
 * sin(theta)). A map with light in it is a light table entry (next-event estimation); a
 * scene without a light bright enough (host/scene/lighting.h: no punctual light, and emitters
 * that are glow rather than light sources) gets a uniform white environment. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/exit_codes.h"
#include "device/scene_arrays.h"
#include "device/sky.h"
#include "image/exr.h"
#include "scene/lighting.h"
#include "spectral/spectrum.h"

/* Builds the environment: uniform, or a map from an RGB float image. */
static int build_env_map(const char *path, float **tex_out, float **cdf_out, int *w_out, int *h_out,
                         double *mean_lum, char *err, size_t errlen)
{
    gj_exr_image img;
    if (gj_exr_read(path, &img, err, errlen)) return GJ_EXIT_INPUT;
    int W = img.width, H = img.height, nc = img.channels;
    size_t n = (size_t)W * H;
    float *tex = malloc(n * 4 * sizeof(float));
    float *cdf = malloc(((size_t)H + 1 + (size_t)H * (W + 1)) * sizeof(float));
    double *rowsum = malloc((size_t)H * sizeof(double));
    if (!tex || !cdf || !rowsum) {
        free(tex); free(cdf); free(rowsum); gj_exr_image_free(&img);
        snprintf(err, errlen, "%s: out of memory for a %dx%d environment", path, W, H);
        return GJ_EXIT_INPUT;
    }
    double total = 0.0, lum_sum = 0.0;
    for (int r = 0; r < H; r++) {
        double st = sin(M_PI * (r + 0.5) / H);
        float *cond = cdf + (H + 1) + (size_t)r * (W + 1);
        double acc = 0.0;
        cond[0] = 0.0f;
        for (int c = 0; c < W; c++) {
            const float *px = img.pixels + ((size_t)r * W + c) * nc;
            float rgb[3] = { fmaxf(px[0], 0.0f), fmaxf(px[1], 0.0f), fmaxf(px[2], 0.0f) };
            if (!isfinite(rgb[0]) || !isfinite(rgb[1]) || !isfinite(rgb[2])) rgb[0] = rgb[1] = rgb[2] = 0.0f;
            float f, co[3];
            gj_emission_params(rgb, &f, co);
            float *t = tex + ((size_t)r * W + c) * 4;
            t[0] = co[0]; t[1] = co[1]; t[2] = co[2]; t[3] = f;
            double l = gj_rgb_luminance(rgb);
            lum_sum += l * st;
            acc += l * st + 1e-12;     /* never a zero row: keeps p > 0 where L > 0 */
            cond[c + 1] = (float)acc;
        }
        for (int c = 1; c <= W; c++) cond[c] = (float)(cond[c] / acc);
        cond[W] = 1.0f;
        rowsum[r] = acc;
        total += acc;
    }
    double a = 0.0;
    cdf[0] = 0.0f;
    for (int r = 0; r < H; r++) { a += rowsum[r]; cdf[r + 1] = (float)(a / total); }
    cdf[H] = 1.0f;
    double wsum = 0.0;
    for (int r = 0; r < H; r++) wsum += sin(M_PI * (r + 0.5) / H) * W;
    *mean_lum = wsum > 0 ? lum_sum / wsum : 0.0;
    free(rowsum);
    gj_exr_image_free(&img);
    *tex_out = tex; *cdf_out = cdf; *w_out = W; *h_out = H;
    return 0;
}

/* A buffer is never empty: 4 zero floats stand for a missing table. */
static int zero_array(const gj_scene *scene, gj_host_array *a, char *err, size_t errlen)
{
    void *none = calloc(1, 4 * sizeof(float));
    if (!none) return gj_scene_arrays_oom(scene, err, errlen);
    gj_host_array_own(a, none, 4 * sizeof(float));
    return 0;
}

int gj_device_environment(const gj_scene *scene, const gj_env_options *env, gj_scene_arrays *a, gj_scene_gpu *g,
                          gj_light_table *lt, char *err, size_t errlen)
{
    double env_lum = 0.0;
    if (env && env->type == GJ_ENV_SKY) return gj_device_sky(scene, env, a, g, lt, err, errlen);   /* --sky */
    g->env_type = env ? env->type : GJ_ENV_NONE;
    gj_scene_lighting lighting;
    if (g->env_type == GJ_ENV_NONE) gj_scene_lighting_rule(scene, &lighting);
    if (g->env_type == GJ_ENV_NONE && (lt->count == 0 || lighting.rule == GJ_LIT_BY_DEFAULT_ENV)) {
        g->env_type = GJ_ENV_UNIFORM;
        g->default_env = 1;
    }
    if (g->env_type == GJ_ENV_UNIFORM) {
        float rgb[3] = { 1.0f, 1.0f, 1.0f };
        if (!g->default_env) memcpy(rgb, env->color, sizeof(rgb));
        float f = 0.0f, c[3] = { 0, 0, 0 };
        if (gj_rgb_luminance(rgb) > 0.0f || rgb[0] > 0 || rgb[1] > 0 || rgb[2] > 0) gj_emission_params(rgb, &f, c);
        g->env_coef[0] = c[0]; g->env_coef[1] = c[1]; g->env_coef[2] = c[2]; g->env_coef[3] = f;
        env_lum = gj_rgb_luminance(rgb);
        if (!(f > 0.0f)) g->env_type = GJ_ENV_NONE;
    } else if (g->env_type == GJ_ENV_MAP) {
        float *env_tex = NULL, *env_cdf = NULL;
        int rc = build_env_map(env->path, &env_tex, &env_cdf, &g->env_width, &g->env_height, &env_lum, err, errlen);
        if (rc) return rc;
        size_t W = (size_t)g->env_width, H = (size_t)g->env_height;
        gj_host_array_own(&a->env_tex, env_tex, W * H * 4 * sizeof(float));
        gj_host_array_own(&a->env_cdf, env_cdf, (H + 1 + H * (W + 1)) * sizeof(float));
    }
    if (!a->env_tex.data && zero_array(scene, &a->env_tex, err, errlen)) return GJ_EXIT_INPUT;
    if (!a->env_cdf.data && zero_array(scene, &a->env_cdf, err, errlen)) return GJ_EXIT_INPUT;
    /* Only a map is sampled by next-event estimation: for a uniform environment
     * BRDF sampling alone is better (a cosine lobe is its exact importance
     * sampling for Lambert), so it is reached by BRDF sampling only, MIS weight 1. */
    if (g->env_type == GJ_ENV_MAP && env_lum > 0.0) {
        gj_gpu_light *l = &lt->lights[lt->count];
        l->type = GJ_LIGHT_ENV;
        l->prim = -1;
        lt->power[lt->count] = env_lum * 4.0 * M_PI * M_PI * g->radius * g->radius;
        g->env_light = (int)lt->count;
        lt->count++;
    }
    return 0;
}
