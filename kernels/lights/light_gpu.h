/* Device light table shared by host (host/device/scene_device.c) and kernels: emissive
 * triangles, punctual lights (KHR_lights_punctual) and the environment, one entry
 * each, chosen for next-event estimation with probability `pmf` (proportional to
 * an estimate of the emitted power) through the CDF buffer.
 *
 * Units: an emissive triangle's radiance is emissiveFactor * strength (nits);
 * a point/spot light's intensity is colour * intensity (candela); a directional
 * light's irradiance is colour * intensity (lux). All three become spectra the
 * same way (Mitsuba's d65 emitter: scale * sigmoid * D65n), so one cd, one nit and
 * one lux are the same unit of the film; a white 1 nit surface renders as RGB 1. */
#ifndef GJ_LIGHT_GPU_H
#define GJ_LIGHT_GPU_H

#define GJ_LIGHT_TRI   0
#define GJ_LIGHT_POINT 1
#define GJ_LIGHT_SPOT  2
#define GJ_LIGHT_DIR   3
#define GJ_LIGHT_ENV   4
#define GJ_LIGHT_SUN   5   /* the sun's disk of --sky (lights/sky.h): p1 the direction toward it */

/* gj_light_sample.prim of a sample of the --sky environment (its light is polarized) */
#define GJ_LIGHT_PRIM_SKY (-2)

typedef struct gj_gpu_light {
    int type;
    int prim;        /* triangle (leaf order) for GJ_LIGHT_TRI, else -1 */
    float pmf;       /* probability of choosing this entry */
    float area;      /* triangle area */
    float p0[4];     /* tri: v0; point/spot: position */
    float p1[4];     /* tri: v1 - v0; spot/directional: the direction the light points */
    float p2[4];     /* tri: v2 - v0; spot: cos(outer), cos(inner) */
    float n[4];      /* tri: unit geometric normal (front face) */
    float emit[4];   /* sigmoid c0, c1, c2 and scale of the emitted spectrum */
} gj_gpu_light;

#endif
