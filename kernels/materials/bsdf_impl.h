/* Definitions of the BSDF API of bsdf.h (stubs: being written). */
#ifndef GJ_MATERIALS_BSDF_IMPL_H
#define GJ_MATERIALS_BSDF_IMPL_H
GJ_INLINE gj_bsdf gj_bsdf_setup(__global const gj_gpu_bsdf *rec, __global const float *metal_nk,
                                real lambda, real rho, real film_t, real u_select)
{
    (void)rec; (void)metal_nk; (void)film_t; (void)u_select;
    gj_bsdf b;
    b.kind = GJ_BSDF_COATED_DIFFUSE; b.film = 0; b.alpha = R(1.0); b.lambda = lambda; b.ior = R(1.5);
    b.n_metal = cx(R(1.0), R(0.0)); b.rho = rho; b.spec_k = R(0.0); b.film_ior = R(1.0); b.film_d = R(0.0);
    return b;
}
#endif
