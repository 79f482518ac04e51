/* Polarimetric images from Stokes images (see polarimetry.h). */
#include "film/polarimetry.h"

#include <math.h>

#include "image/png.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void gj_polar_analyzer(const float *stokes, size_t npix, double angle, float *out)
{
    const float c2 = (float)cos(2.0 * angle), s2 = (float)sin(2.0 * angle);
    const float *s0 = stokes, *s1 = stokes + npix * 3, *s2p = stokes + 2 * npix * 3;
    for (size_t i = 0; i < npix * 3; i++)
        out[i] = 0.5f * (s0[i] + c2 * s1[i] + s2 * s2p[i]);
}

void gj_polar_camera4(const float *stokes, size_t npix, float *out[4])
{
    for (int k = 0; k < 4; k++)
        gj_polar_analyzer(stokes, npix, k * M_PI / 4.0, out[k]);
}

int gj_polar_mosaic_angle(int x, int y)
{
    static const int pattern[2][2] = {{90, 45}, {135, 0}};
    return pattern[y & 1][x & 1];
}

void gj_polar_mosaic(const float *stokes, int width, int height, float *out)
{
    size_t npix = (size_t)width * (size_t)height;
    const float *s0 = stokes, *s1 = stokes + npix * 3, *s2 = stokes + 2 * npix * 3;
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++) {
            double a = gj_polar_mosaic_angle(x, y) * M_PI / 180.0;
            float c2 = (float)cos(2 * a), sn2 = (float)sin(2 * a);
            size_t p = ((size_t)y * (size_t)width + (size_t)x) * 3;
            for (int c = 0; c < 3; c++)
                out[p + c] = 0.5f * (s0[p + c] + c2 * s1[p + c] + sn2 * s2[p + c]);
        }
}

void gj_polar_dolp_aolp(const float *stokes, size_t npix, int c, float *dolp, float *aolp, float *docp)
{
    for (size_t i = 0; i < npix; i++) {
        double s0 = stokes[i * 3 + (size_t)c];
        double s1 = stokes[(npix + i) * 3 + (size_t)c];
        double s2 = stokes[(2 * npix + i) * 3 + (size_t)c];
        double s3 = stokes[(3 * npix + i) * 3 + (size_t)c];
        double d = 0, a = 0, q = 0;
        if (s0 > 0 && isfinite(s0)) {
            d = fmin(1.0, sqrt(s1 * s1 + s2 * s2) / s0);
            a = 0.5 * atan2(s2, s1);
            if (a <= -M_PI / 2)
                a += M_PI;
            q = fmax(-1.0, fmin(1.0, s3 / s0));
        }
        if (dolp)
            dolp[i] = (float)d;
        if (aolp)
            aolp[i] = (float)a;
        if (docp)
            docp[i] = (float)q;
    }
}

void gj_polar_dolp_rgb8(const float *dolp, size_t npix, uint8_t *rgb8)
{
    for (size_t i = 0; i < npix; i++)
        gj_colormap_sequential(dolp[i], rgb8 + 3 * i);
}

void gj_polar_aolp_rgb8(const float *aolp, const float *dolp, size_t npix, int weight_by_dolp, uint8_t *rgb8)
{
    for (size_t i = 0; i < npix; i++) {
        uint8_t c[3];
        gj_colormap_cyclic((float)((aolp[i] + M_PI / 2) / M_PI), c);
        float w = (weight_by_dolp && dolp) ? fminf(1.0f, fmaxf(0.0f, dolp[i])) : 1.0f;
        for (int k = 0; k < 3; k++)
            rgb8[3 * i + k] = (uint8_t)lrintf(c[k] * w);
    }
}
