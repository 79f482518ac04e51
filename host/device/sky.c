/* The --sky environment on the device (device/sky.h, docs/sky.md): the record the kernels
 * read (env_tex, kernels/lights/sky_model.h GJ_SKY_RECORD_FLOAT4S), the sampler's
 * equirectangular luminance CDF (env_cdf, the layout of the map's, so gj_env_sample and
 * gj_env_pdf serve it), and two light-table entries: the sky (GJ_LIGHT_ENV) and the sun's
 * disk (GJ_LIGHT_SUN), chosen by power as every other light. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/exit_codes.h"
#include "device/sky.h"
#include "kernels/lights/sky_model.h"
#include "kernels/render/optics_gpu.h"
#include "kernels/spectral/illuminant.h"
#include "spectral/spectrum.h"

int gj_sky_check(const float sky[4], char *err, size_t errlen)
{
    for (int k = 0; k < 4; k++)
        if (!isfinite(sky[k])) { snprintf(err, errlen, "value %d is not a finite number", k + 1); return 1; }
    if (!(sky[0] >= 0.0f && sky[0] <= 90.0f)) {
        snprintf(err, errlen, "the sun's elevation %g is not in [0, 90] degrees", (double)sky[0]);
        return 1;
    }
    if (!(fabsf(sky[1]) <= 360.0f)) {
        snprintf(err, errlen, "the sun's azimuth %g is not in [-360, 360] degrees", (double)sky[1]);
        return 1;
    }
    if (!(sky[2] >= 1.0f && sky[2] <= 20.0f)) {
        snprintf(err, errlen, "the turbidity %g is not in [1, 20] (1: pure air)", (double)sky[2]);
        return 1;
    }
    if (!(sky[3] > 0.0f && sky[3] <= 1e9f)) {
        snprintf(err, errlen, "the sun's illuminance %g is not in (0, 1e9]", (double)sky[3]);
        return 1;
    }
    return 0;
}

int gj_sky_parse(const char *text, float sky[4], char *err, size_t errlen)
{
    float v[4] = { 0.0f, 0.0f, GJ_SKY_DEFAULT_TURBIDITY, GJ_SKY_DEFAULT_E0 };
    const char *p = text;
    int n = 0;
    for (;;) {
        char *end;
        errno = 0;
        double x = strtod(p, &end);
        if (errno || end == p || n == 4) {
            snprintf(err, errlen, "'%s' is not ELEVATION,AZIMUTH[,TURBIDITY[,ILLUMINANCE]] (two to four numbers)", text);
            return 1;
        }
        v[n++] = (float)x;
        if (*end == 0) break;
        if (*end != ',') {
            snprintf(err, errlen, "'%s' is not ELEVATION,AZIMUTH[,TURBIDITY[,ILLUMINANCE]] (two to four numbers)", text);
            return 1;
        }
        p = end + 1;
    }
    if (n < 2) {
        snprintf(err, errlen, "'%s' is not ELEVATION,AZIMUTH[,TURBIDITY[,ILLUMINANCE]] (two to four numbers)", text);
        return 1;
    }
    if (gj_sky_check(v, err, errlen)) return 1;
    memcpy(sky, v, sizeof v);
    return 0;
}

void gj_sky_sun_direction(float elevation_deg, float azimuth_deg, float d[3])
{
    double e = elevation_deg * M_PI / 180.0, a = azimuth_deg * M_PI / 180.0;
    d[0] = (float)(cos(e) * sin(a));
    d[1] = (float)sin(e);
    d[2] = (float)(-cos(e) * cos(a));
}

float gj_sky_dolp_90(float lambda_nm, float turbidity)
{
    return gj_sky_dolp_max(gj_sky_angstrom_beta(turbidity), lambda_nm);
}

/* Film luminance (1 = a white 1-nit emitter, whose spectrum is D65n) of a spectrum f(lambda) D65n(lambda):
 * the sum over a 10 nm grid of f D65n ybar over that of D65n ybar. */
#define SKY_NL 41
static void luminance_weights(const float *d65, float lam[SKY_NL], double wt[SKY_NL])
{
    double tot = 0.0;
    for (int k = 0; k < SKY_NL; k++) {
        lam[k] = 380.0f + 10.0f * (float)k;
        float xyz[3];
        gj_cmf_eval(lam[k], xyz);
        wt[k] = (double)gj_d65_normalized(d65, lam[k]) * xyz[1];
        tot += wt[k];
    }
    for (int k = 0; k < SKY_NL; k++) wt[k] /= tot;
}

int gj_device_sky(const gj_scene *scene, const gj_env_options *env, gj_scene_arrays *a, gj_scene_gpu *g,
                  gj_light_table *lt, char *err, size_t errlen)
{
    if (gj_sky_check(env->sky, err, errlen)) {
        char m[256];
        snprintf(m, sizeof m, "%s", err);
        snprintf(err, errlen, "%s: --sky: %s", scene->path, m);
        return GJ_EXIT_INPUT;
    }
    const int W = GJ_SKY_TABLE_WIDTH, H = GJ_SKY_TABLE_HEIGHT;
    float sun[3];
    gj_sky_sun_direction(env->sky[0], env->sky[1], sun);
    float beta = gj_sky_angstrom_beta(env->sky[2]), E0 = env->sky[3];
    float m0 = gj_sky_air_mass(sun[1] > 0.0f ? sun[1] : 0.0f);
    double omc = 1.0 - cos((double)GJ_SKY_SUN_RADIUS);
    float *rec = calloc(GJ_SKY_RECORD_FLOAT4S * 4, sizeof(float));
    float *cdf = malloc(((size_t)H + 1 + (size_t)H * (W + 1)) * sizeof(float));
    double *rowsum = malloc((size_t)H * sizeof(double));
    gj_gpu_light *lights = realloc(lt->lights, (lt->count + 2) * sizeof(gj_gpu_light));
    if (lights) lt->lights = lights;
    double *power = lights ? realloc(lt->power, (lt->count + 2) * sizeof(double)) : NULL;
    if (power) lt->power = power;
    if (!rec || !cdf || !rowsum || !lights || !power) {
        free(rec); free(cdf); free(rowsum);
        return gj_scene_arrays_oom(scene, err, errlen);
    }
    size_t nd65;
    const float *d65 = gj_d65_table(&nd65);
    float lam[SKY_NL];
    double wt[SKY_NL], rel_sun[SKY_NL];
    luminance_weights(d65, lam, wt);
    /* the table: luminance times sin(theta) at texel centres (the map sampler's measure) */
    double total = 0.0, sky_int = 0.0;
    for (int r = 0; r < H; r++) {
        double theta = M_PI * (r + 0.5) / H, st = sin(theta);
        float *cond = cdf + (H + 1) + (size_t)r * (W + 1);
        double acc = 0.0;
        cond[0] = 0.0f;
        for (int c = 0; c < W; c++) {
            double phi = 2.0 * M_PI * ((c + 0.5) / W - 0.5);
            float d[3] = { (float)(st * sin(phi)), (float)cos(theta), (float)(-st * cos(phi)) };
            float cg = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
            double y = 0.0;
            if (d[1] > 0.0f)
                for (int k = 0; k < SKY_NL; k++) y += wt[k] * gj_sky_relative_radiance(beta, m0, d[1], cg, lam[k]);
            y *= E0;
            sky_int += y * st;
            acc += y * st + 1e-12;   /* never a zero row: p > 0 wherever L > 0 */
            cond[c + 1] = (float)acc;
        }
        for (int c = 1; c <= W; c++) cond[c] = (float)(cond[c] / acc);
        cond[W] = 1.0f;
        rowsum[r] = acc;
        total += acc;
    }
    double acc = 0.0;
    cdf[0] = 0.0f;
    for (int r = 0; r < H; r++) { acc += rowsum[r]; cdf[r + 1] = (float)(acc / total); }
    cdf[H] = 1.0f;
    free(rowsum);
    sky_int *= (2.0 * M_PI / W) * (M_PI / H);   /* the sky's luminance integrated over the sphere */
    double sun_y = 0.0;
    for (int k = 0; k < SKY_NL; k++) {
        rel_sun[k] = gj_sky_sun_transmittance(beta, m0, lam[k]);
        sun_y += wt[k] * rel_sun[k];
    }
    sun_y *= E0;   /* the sun's illuminance at the ground, facing it */
    /* the record */
    size_t sky_i = lt->count, sun_i = lt->count + 1;
    rec[0] = sun[0]; rec[1] = sun[1]; rec[2] = sun[2]; rec[3] = E0;
    rec[4] = beta; rec[5] = m0; rec[6] = (float)omc; rec[7] = (float)sun_i;
    rec[8] = (float)(2.0 * M_PI * omc);
    gj_host_array_own(&a->env_tex, rec, GJ_SKY_RECORD_FLOAT4S * 4 * sizeof(float));
    gj_host_array_own(&a->env_cdf, cdf, ((size_t)H + 1 + (size_t)H * (W + 1)) * sizeof(float));
    g->env_type = GJ_ENV_SKY;
    g->env_width = W;
    g->env_height = H;
    g->optics_flags |= GJ_SCENE_HAS_POL_EMITTERS;   /* the shadow stage applies the sky's coherency */
    /* the entries, by power as the environment map and a directional light (pi r^2 their area) */
    double area = M_PI * g->radius * g->radius;
    gj_gpu_light *l = &lt->lights[sky_i];
    memset(l, 0, 2 * sizeof(gj_gpu_light));
    l->type = GJ_LIGHT_ENV;
    l->prim = -1;
    lt->power[sky_i] = sky_int * area;
    g->env_light = (int)sky_i;
    l = &lt->lights[sun_i];
    l->type = GJ_LIGHT_SUN;
    l->prim = -1;
    memcpy(l->p1, sun, sizeof sun);
    lt->power[sun_i] = sun_y * area;
    lt->count += 2;
    return 0;
}
