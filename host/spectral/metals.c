/* Metal optical constants by name. */
#include "spectral/metals.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

int gj_metal_find(const char *name)
{
    for (int i = 0; i < gj_metal_count; i++) {
        if (strcasecmp(name, gj_metal_table[i].name) == 0)
            return i;
        for (int a = 0; gj_metal_table[i].aliases[a]; a++)
            if (strcasecmp(name, gj_metal_table[i].aliases[a]) == 0)
                return i;
    }
    return -1;
}

void gj_metal_ior(int id, float lambda_nm, float *n, float *k)
{
    const float *t = gj_metal_table[id].nk;
    float x = lambda_nm - (float)GJ_METAL_LAMBDA_MIN;
    if (x < 0.0f)
        x = 0.0f;
    if (x > (float)(GJ_METAL_SAMPLES - 1))
        x = (float)(GJ_METAL_SAMPLES - 1);
    int i = (int)x;
    if (i > GJ_METAL_SAMPLES - 2)
        i = GJ_METAL_SAMPLES - 2;
    float f = x - (float)i;
    *n = t[2 * i] * (1.0f - f) + t[2 * i + 2] * f;
    *k = t[2 * i + 1] * (1.0f - f) + t[2 * i + 3] * f;
}

float *gj_metal_pack(void)
{
    size_t per = (size_t)GJ_METAL_SAMPLES * 2;
    float *out = malloc(sizeof(float) * per * (size_t)gj_metal_count);
    if (!out)
        return NULL;
    for (int i = 0; i < gj_metal_count; i++)
        memcpy(out + per * (size_t)i, gj_metal_table[i].nk, sizeof(float) * per);
    return out;
}
