/* CIE D65 from the table the host uploads (host/spectral/spectrum.h: gj_d65_table):
 * 95 values, 360..830 nm every 5 nm, linearly interpolated (as Mitsuba 3 does).
 * GJ_D65_NORMALIZATION = 1 / 98.99741751876255 is Mitsuba's MI_CIE_D65_NORMALIZATION:
 * it scales D65 to unit luminance, so an RGB (1,1,1) emitter renders as ~(1,1,1).
 * This header also compiles as C. */
#ifndef GJ_SPECTRAL_ILLUMINANT_H
#define GJ_SPECTRAL_ILLUMINANT_H

#include "compat.h"

#define GJ_D65_COUNT 95
#define GJ_D65_STEP_NM 5.0f
#define GJ_D65_NORMALIZATION 0.010101273599490354f

/* D65 relative SPD (100 at 560 nm); 0 outside [360, 830]. */
GJ_INLINE float gj_d65_eval(__global const float *table, float lambda)
{
    GJ_NO_CONTRACT
    if (!(lambda >= 360.0f && lambda <= 830.0f)) return 0.0f;
    float f = (lambda - 360.0f) / GJ_D65_STEP_NM;
    int i = (int)GJ_FLOORF(f);
    if (i > GJ_D65_COUNT - 2) i = GJ_D65_COUNT - 2;
    float t = f - (float)i;
    float a = table[i], b = table[i + 1];
    return a + (b - a) * t;
}

/* D65 scaled to unit luminance (Mitsuba's `d65` plugin before its RGB factor). */
GJ_INLINE float gj_d65_normalized(__global const float *table, float lambda)
{
    GJ_NO_CONTRACT
    return gj_d65_eval(table, lambda) * GJ_D65_NORMALIZATION;
}

#endif
