/* The Jones matrix of a thin optical element (a sheet, kernels/render/optics_gpu.h)
 * for light travelling along w_light (unit): the path crosses it with T <- T J and
 * goes on straight (PHYSICS.md s. 2; elements.h for the matrices and their off-axis
 * model: axes projected onto the plane transverse to w_light, Korger et al. 2013).
 * A zero-order retarder's retardance scales as design_lambda / lambda; off_axis "mitsuba"
 * (GJ_OPT_RETARDANCE_COS) scales it by |cos theta_i| as Mitsuba 3's retarder does. */
#ifndef GJ_RENDER_SHEET_H
#define GJ_RENDER_SHEET_H

#include "compat.h"
#include "optics/elements.h"
#include "render/optics_gpu.h"

GJ_INLINE cmat3 gj_sheet_jones(__global const gj_gpu_optics *o, float3 w_light, float3 ng, float lambda)
{
    float3 axis = vload3(0, o->axis);
    if (o->element == 1)
        return gj_linear_polarizer(w_light, axis, o->t_pass, o->t_block);
    float delta = o->retardance * (o->design_lambda > 0.0f ? o->design_lambda / lambda : 1.0f);
    if (o->element == 2) {
        if (o->flags & GJ_OPT_RETARDANCE_COS) delta = gj_retardance_cos_falloff(delta, w_light, ng);
        return cm3_scale(gj_retarder(w_light, axis, delta), o->t_pass);
    }
    if (o->element == 3) {
        /* Polarizer on the front (the side ng, the hit's geometric normal, points
         * to), the quarter-wave plate behind it. */
        cmat3 pol = gj_linear_polarizer(w_light, axis, o->t_pass, o->t_block);
        cmat3 qwp = gj_retarder(w_light, vload3(0, o->qwp_fast), o->retardance > 0.0f ? delta : 1.5707963f);
        return dot(w_light, ng) < 0.0f ? cm3_mul(qwp, pol) : cm3_mul(pol, qwp);
    }
    return cm3_projector(w_light);
}

/* The sheet's intensity transmittance for unpolarized light (the scalar transport
 * of GJ_NO_POLARIZATION: a polarizer is a neutral filter, a retarder transparent). */
GJ_INLINE float gj_sheet_unpolarized(__global const gj_gpu_optics *o)
{
    if (o->element == 2) return o->t_pass * o->t_pass;
    return 0.5f * (o->t_pass * o->t_pass + o->t_block * o->t_block);
}

#endif
