/* The fields of a path slot, one line each: GJ_PATH_STATE_FIELDS(X) calls X(name, kind) in
 * layout order. Everything else (offsets, the slot size, the typed accessors gj_get_<name> /
 * gj_set_<name>, the host's buffer size) is generated from this list (path_state.h), in the
 * manner of Cycles' kernel/integrator/state_template.h. Adding a field is one line here.
 *
 * Kinds (path_state.h): F1 float, F3 float3, F4 float4, U1 uint, I1 int, M3 a 3x3 complex
 * matrix (cmat3: 9 (re, im) pairs, row-major), MSTACK GJ_MEDIUM_STACK ints (indexed).
 *
 * Each slot holds one path and one wavelength (PHYSICS.md s. 2). The sensor frame is the
 * camera's right/up made transverse to the pixel's ray; cam_dir keeps that ray so that any
 * stage can rebuild it. Integers are stored bit for bit (as_float / as_uint). */
#ifndef GJ_RENDER_PATH_STATE_FIELDS_H
#define GJ_RENDER_PATH_STATE_FIELDS_H

/* Depth of a path's medium stack (the media it is inside: entering a medium mesh through
 * its front face pushes, leaving through its back face pops). */
#define GJ_MEDIUM_STACK 4

#define GJ_PATH_STATE_FIELDS(X)                                                                     \
    X(org, F3)          /* ray origin (the last vertex) */                                          \
    X(dir, F3)          /* ray direction (unit) */                                                  \
    X(lambda, F1)       /* wavelength, nm */                                                        \
    X(w, F1)            /* scalar weight (pdfs, Russian roulette; 1/p(lambda) is the host's) */     \
    X(stokes, F4)       /* sensor Stokes vector of the first depolarizing vertex (valid once        \
                           GJ_PATH_DEPOLARIZED is set) */                                           \
    X(L, F4)            /* the Stokes sample accumulated so far (sensor frame) */                   \
    X(T, M3)            /* Jones transfer matrix: from the field leaving the current vertex toward  \
                           the camera to the field at the last anchor (the sensor or the last       \
                           depolarizing vertex); the identity while GJ_PATH_T_IDENTITY is set */    \
    X(pixel, U1)                                                                                    \
    X(sample, U1)       /* sample index inside the pixel */                                         \
    X(net, U1)          /* its index in the pixel's camera net (sampling/rng.h gj_rng_net_index),   \
                           for the joint numbers (gj_rng_joint, gj_rng_joint_rr) */                 \
    X(depth, I1)        /* path segments traced (1 after the camera ray) */                         \
    X(flags, U1)        /* GJ_PATH_* */                                                             \
    X(pdf, F1)          /* solid-angle pdf of the last BSDF sample (MIS); inf: the next light hit   \
                           takes the full weight (after a delta, or no light sampling there) */     \
    X(hit_t, F1)        /* the closest hit of the extension ray (intersect stage) */                \
    X(hit_u, F1)                                                                                    \
    X(hit_v, F1)                                                                                    \
    X(hit_prim, I1)     /* -1: miss */                                                              \
    X(cam_dir, F3)      /* the camera ray (sensor frame) */                                         \
    X(sh_L, F4)         /* pending shadow ray: Stokes contribution, added when unoccluded (scaled   \
                           by the intensity that arrives through the sheets on the ray) */          \
    X(sh_dir, F3)       /* shadow ray direction (origin: org) */                                    \
    X(sh_tmax, F1)                                                                                  \
    X(out, U1)          /* index of the sample in this pass's output */                             \
    X(med_depth, I1)    /* medium stack depth (0: outside every medium) */                          \
    X(vtx, F3)          /* the last scattering vertex (sheets are passed without moving it: the     \
                           light pdf of MIS is measured from here) */                               \
    X(med_stack, MSTACK) /* optics indices of the media entered, innermost last */                  \
    X(sh_M, M3)         /* M = T J_bsdf of the shadow ray's Jones term (shadow stage) */            \
    X(sh_k, F1)         /* scalar factor of the Jones term (0: none; sh_L only) */                  \
    X(sh_emat, I1)      /* optics index of the sampled emitter's material, -1: unpolarized */       \
    X(sh_depth, I1)     /* path depth of the shadow ray's vertex */                                 \
    X(sh_stack_lo, U1)  /* the shadow ray's own medium stack (GJ_PATH_SH_STACK), packed: entries 0, 1   \
                           (media/shadow_crossing.h gj_shadow_stack_store) */                       \
    X(sh_stack_hi, U1)  /* entries 2, 3 */

/* Path flags (the flags field). */
#define GJ_PATH_ALIVE       1u  /* the slot holds a path */
#define GJ_PATH_DEPOLARIZED 2u  /* a depolarizing vertex was passed: stokes valid */
#define GJ_PATH_T_IDENTITY  4u  /* T is exactly the identity (skips the 3x3 work) */
#define GJ_PATH_DONE        8u  /* finished: write_samples writes and frees the slot */
#define GJ_PATH_SHADOW     16u  /* a shadow ray is pending */
#define GJ_PATH_EXTEND     32u  /* the ray in org/dir is to be intersected */
#define GJ_PATH_CAMERA     64u  /* the ray is the camera ray (from the lens: tmin = 0); also set on a ray
                                   leaving a medium scattering point (no surface there: tmin = 0) */
#define GJ_PATH_SH_DEPOL  128u  /* the pending shadow ray's vertex was past a depolarizing vertex */
#define GJ_PATH_MODE      256u  /* inside a crystal with double refraction, in one mode (render/birefringent_boundary.h) */
#define GJ_PATH_MODE_E    512u  /* that mode is the extraordinary one (else ordinary) */
#define GJ_PATH_JOINT_USED 1024u /* the camera net's joint pair was used (sampling/rng.h gj_rng_joint) */
#define GJ_PATH_JOINT_RR_USED 2048u /* its roulette number was used (gj_rng_joint_rr) */
#define GJ_PATH_SH_TMIN0  4096u /* the pending shadow ray leaves a medium scattering point: tmin = 0 */
#define GJ_PATH_MODE_ALT  8192u /* that mode's wave vector is its ray's second one (a biaxial crystal near an optic axis: render/crystal_modes.h) */
#define GJ_PATH_SH_STACK 16384u /* the pending shadow ray starts in sh_stack_lo/hi, not the path's stack (a volume's
                                   boundary through the BSDF: shade/volume_boundary.h) */

#endif
