/* PNG output (see image_png.h). stb_image_write is compiled here, with static
 * linkage so it cannot clash with another copy (tinygltf carries one). */
#include "image/png.h"

#include "core/atomic_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

uint8_t gj_srgb_encode8(float linear)
{
    float v = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f; /* NaN -> 0 */
    float e = v <= 0.0031308f ? 12.92f * v : 1.055f * powf(v, 1.0f / 2.4f) - 0.055f;
    int q = (int)(e * 255.0f + 0.5f);
    return (uint8_t)(q < 0 ? 0 : (q > 255 ? 255 : q));
}

static int check_size(const char *path, int w, int h, const void *data, char *err, size_t errlen)
{
    if (w <= 0 || h <= 0 || !data || (size_t)w * 3 > (size_t)1 << 30 || (size_t)w * h > (size_t)1 << 30) {
        snprintf(err, errlen, "%s: bad image for PNG output (%d x %d)", path, w, h);
        return 1;
    }
    return 0;
}

int gj_png_write_rgb8(const char *path, int w, int h, const uint8_t *rgb8, char *err, size_t errlen)
{
    if (check_size(path, w, h, rgb8, err, errlen)) return 1;
    int len = 0;
    unsigned char *png = stbi_write_png_to_mem(rgb8, w * 3, w, h, 3, &len);
    if (!png) {
        snprintf(err, errlen, "%s: out of memory encoding the PNG", path);
        return 1;
    }
    int rc = gj_atomic_write_bytes(path, png, (size_t)len, err, errlen);
    free(png);
    return rc;
}

int gj_png_write_preview(const char *path, int w, int h, const float *rgb, float exposure_stops,
                         char *err, size_t errlen)
{
    if (check_size(path, w, h, rgb, err, errlen)) return 1;
    size_t n = (size_t)w * h * 3;
    uint8_t *buf = malloc(n);
    if (!buf) {
        snprintf(err, errlen, "%s: out of memory for the PNG preview", path);
        return 1;
    }
    float scale = exp2f(exposure_stops);
    for (size_t i = 0; i < n; i++) buf[i] = gj_srgb_encode8(rgb[i] * scale);
    int rc = gj_png_write_rgb8(path, w, h, buf, err, errlen);
    free(buf);
    return rc;
}

static float clamp01(float t) { return t > 0.0f ? (t < 1.0f ? t : 1.0f) : 0.0f; }

void gj_colormap_sequential(float t, uint8_t rgb[3])
{
    /* viridis (matplotlib) at t = 0, 1/4, 1/2, 3/4, 1. */
    static const uint8_t anchor[5][3] = {
        {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    float x = clamp01(t) * 4.0f;
    int i = (int)x;
    if (i > 3) i = 3;
    float f = x - (float)i;
    for (int c = 0; c < 3; c++)
        rgb[c] = (uint8_t)(anchor[i][c] + (anchor[i + 1][c] - anchor[i][c]) * f + 0.5f);
}

void gj_colormap_cyclic(float t, uint8_t rgb[3])
{
    /* HSV hue wheel at full saturation and value: t = 0 and t = 1 are both red. */
    float h = clamp01(t) * 6.0f;
    int i = (int)h;
    float f = h - (float)i;
    uint8_t up = (uint8_t)(255.0f * f + 0.5f), down = (uint8_t)(255.0f * (1.0f - f) + 0.5f);
    switch (i % 6) {
    case 0: rgb[0] = 255; rgb[1] = up; rgb[2] = 0; break;
    case 1: rgb[0] = down; rgb[1] = 255; rgb[2] = 0; break;
    case 2: rgb[0] = 0; rgb[1] = 255; rgb[2] = up; break;
    case 3: rgb[0] = 0; rgb[1] = down; rgb[2] = 255; break;
    case 4: rgb[0] = up; rgb[1] = 0; rgb[2] = 255; break;
    default: rgb[0] = 255; rgb[1] = 0; rgb[2] = down; break;
    }
}
