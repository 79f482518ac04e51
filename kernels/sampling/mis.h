/* Multiple importance sampling weights (Veach 1997, ch. 9): the power heuristic
 * with beta = 2, for two strategies with one sample each. */
#ifndef GJ_SAMPLING_MIS_H
#define GJ_SAMPLING_MIS_H

#include "compat.h"

/* Weight of the strategy with density `pa` against one with density `pb`. An
 * infinite pa (a delta strategy) gets weight 1. */
GJ_INLINE float gj_mis_power(float pa, float pb)
{
    if (isinf(pa)) return 1.0f;
    float a = pa * pa, b = pb * pb;
    return a + b > 0.0f ? a / (a + b) : 0.0f;
}

#endif
