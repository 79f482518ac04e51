/* The analytic polarized sky of `--sky` (docs/sky.md; the model: kernels/lights/sky_model.h):
 * its option values, the sun's direction, its light-table entries (the sky, sampled by a
 * tabulated luminance CDF, and the sun's disk) and the analytic quantities a transport
 * comparison needs. */
#ifndef GJ_DEVICE_SKY_H
#define GJ_DEVICE_SKY_H

#include <stddef.h>

#include "device/scene_arrays.h"

#define GJ_SKY_DEFAULT_TURBIDITY 2.0f
#define GJ_SKY_DEFAULT_E0 3.14159265f   /* pi: a white Lambert surface facing the sun outside the air: radiance 1 */
#define GJ_SKY_TABLE_WIDTH 256          /* the sampler's equirectangular table */
#define GJ_SKY_TABLE_HEIGHT 128

/* Parses "ELEVATION,AZIMUTH[,TURBIDITY[,ILLUMINANCE]]" into sky[4] (defaults filled in).
 * Returns 0, or 1 with a message naming what is wrong (the caller prefixes the option). */
int gj_sky_parse(const char *text, float sky[4], char *err, size_t errlen);

/* The checks of gj_sky_parse on values: elevation in [0, 90], |azimuth| <= 360, turbidity
 * in [1, 20], illuminance > 0 (all finite). */
int gj_sky_check(const float sky[4], char *err, size_t errlen);

/* Unit direction toward the sun: azimuth as the environment map's phi (0: -z, 90: +x),
 * elevation above the horizon (+y up). */
void gj_sky_sun_direction(float elevation_deg, float azimuth_deg, float d[3]);

/* d_max, the DoLP 90 degrees from the sun, at lambda for Preetham's turbidity T
 * (gj_sky_dolp_90_depths of the sea-level optical depths). */
float gj_sky_dolp_90(float lambda_nm, float turbidity);

/* The sky's record (env_tex), the sampler's CDF (env_cdf) and its two light-table entries. */
int gj_device_sky(const gj_scene *scene, const gj_env_options *env, gj_scene_arrays *a, gj_scene_gpu *g,
                  gj_light_table *lt, char *err, size_t errlen);

#endif
