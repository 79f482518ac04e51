/* Stage 5, write samples: every finished path writes its spectral sample
 * (pixel, lambda, Stokes S0..S3 in the sensor frame; no 1/p(lambda), the film
 * applies it; a guided wavelength's p0 / p is applied here, spectral/wavelength_guide.h) at its place in the pass's output and frees its slot. */
#include "stages/kernel_args.h"
#include "stages/group_count.h"
#include "render/path_state.h"
#include "spectral/wavelength_guide.h"

/* The finished path of slot ps writes its sample and frees the slot. */
GJ_FORCE_INLINE void gj_write_sample(GJ_KERNEL_ARGS, gj_slot ps)
{
    uint o = gj_get_out(ps);
    float4 L = gj_get_L(ps);
    /* A NaN or Inf sample (a numerical failure) must not poison the pixel: it
     * is written as 0 and counted (counters[2]; the host reports it). */
    if (!(isfinite(L.x) && isfinite(L.y) && isfinite(L.z) && isfinite(L.w))) {
        L = (float4)(0.0f);
        atomic_inc(&counters[2]);
    }
    uint pixel = gj_get_pixel(ps);
    float lambda = gj_get_lambda(ps);
#if !GJ_GUIDE_WEIGHT_IN_W
    if (wl_guide[0] != 0.0f && !(fr->fixed_lambda > 0.0f)) L *= gj_guide_weight(wl_guide, pixel, lambda);
#endif
    out[o].pixel = pixel;
    out[o].lambda = lambda;
    out[o].stokes[0] = L.x;
    out[o].stokes[1] = L.y;
    out[o].stokes[2] = L.z;
    out[o].stokes[3] = L.w;
    gj_set_flags(ps, 0u);
}

__kernel GJ_SCALAR_WORK_ITEMS void gj_write_samples(GJ_KERNEL_ARGS)
{
    /* counters[1] += slots still alive: the host stops a pass when it is 0 and the
     * pass has no samples left. */
    __local uint n_alive;
    uint i = get_global_id(0);
    gj_slot ps = gj_slot_at(S, i);
    uint flags = i < N ? gj_get_flags(ps) : 0u;
    gj_group_count(&n_alive, (flags & GJ_PATH_ALIVE) && !(flags & GJ_PATH_DONE), &counters[1]);
    if (flags & GJ_PATH_DONE) gj_write_sample(GJ_KERNEL_ARG_NAMES, ps);
}
