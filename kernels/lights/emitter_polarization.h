/* The normalized coherency matrix (trace 1) of emitted light leaving along w
 * (GJPT_emitter_polarization, host/scene/optics.h): with s = normalize(P(w) ref),
 * p = w x s and the Stokes vector (1, S1, S2, S3) (degree of polarization d folded in,
 * so C = (1-d) P(w)/2 + d C_pure),
 *   C = 1/2 [(1+S1) s s^T + (1-S1) p p^T + (S2 - i S3) s p^T + (S2 + i S3) p s^T]
 * (C_ij = <E_i conj(E_j)>; S3 > 0 is E = (s + i p)/sqrt2, kernels/optics/stokes.h).
 * Unpolarized light: C = P(w)/2. The emitted radiance L multiplies it. */
#ifndef GJ_LIGHTS_EMITTER_POLARIZATION_H
#define GJ_LIGHTS_EMITTER_POLARIZATION_H

#include "compat.h"
#include "math/cmat3.h"
#include "optics/elements.h"
#include "render/optics_gpu.h"

GJ_INLINE cmat3 gj_emitter_coherency(__global const gj_gpu_optics *o, float3 w)
{
    if (!o || !(o->flags & GJ_OPT_EMITTER_POL)) return cm3_scale(cm3_projector(w), 0.5f);
    float3 s = gj_transverse_axis(w, vload3(0, o->emit_ref));
    float3 p = cross(w, s);
    float4 st = vload4(0, o->emit_stokes);
    cmat3 c = cm3_add(cm3_scale(cm3_outer_real(s, s), 0.5f * (1.0f + st.y)),
                      cm3_scale(cm3_outer_real(p, p), 0.5f * (1.0f - st.y)));
    c = cm3_add(c, cm3_cscale(cm3_outer_real(s, p), cx(0.5f * st.z, -0.5f * st.w)));
    c = cm3_add(c, cm3_cscale(cm3_outer_real(p, s), cx(0.5f * st.z, 0.5f * st.w)));
    return c;
}

#endif
