/* The fused path loop of CPUs (built with -DGJ_FUSED_PATHS, docs/rendering.md "Path loop"):
 * each work-item takes batches of GJ_PATHS_BATCH consecutive samples of the pass (one global
 * atomic per batch: neighbouring pixels, one after the other on the same core) and follows
 * each path from its camera ray to its sample in its own slot, with the stages' per-slot
 * functions in the wavefront's order (generate; intersect, shade and shadow per segment;
 * write). A sample depends only on its index in the pass, so the image is the wavefront's
 * bit for bit (tests/test_cl_path_loop.c). On a CPU the slot's state stays in the core's cache
 * between the stages, and the five launches per segment, their barriers and the drain of each
 * kernel go; GPUs keep the wavefront (each stage's own registers, coherent work). A launch
 * follows up to GJ_PATHS_PER_LAUNCH paths per work-item, then the host syncs (interrupts,
 * progress, the time limit). */
#include "stages/kernel_args.h"
#include "render/path_state.h"

#ifndef GJ_PATHS_BATCH
#define GJ_PATHS_BATCH 16   /* 4 and 64 measured within this VM's noise of 16 (bench/chroma.md) */
#endif
#ifndef GJ_PATHS_PER_LAUNCH
#define GJ_PATHS_PER_LAUNCH 16
#endif
#define GJ_PATHS_BATCHES ((GJ_PATHS_PER_LAUNCH + GJ_PATHS_BATCH - 1) / GJ_PATHS_BATCH)

/* Each stage out of line, called once per segment: the same code as the stages' kernels, built
 * as five functions instead of one body. PoCL's cold build of a sheet scene's program takes
 * 8.6 s, against 26.8 s with everything inlined into the loop (20.7 s for the wavefront's five
 * kernels); the throughput is the same (glass_metal: 1.01x, interleaved), the images bit-exact
 * (tests/test_cl_path_loop.c on PoCL and Intel's runtime). */
#define GJ_PATHS_CALL(stage, ...) __attribute__((noinline)) static void gj_paths_##stage(GJ_KERNEL_ARGS, __VA_ARGS__)
GJ_PATHS_CALL(generate, gj_slot ps, uint g) { gj_generate_path(GJ_KERNEL_ARG_NAMES, ps, g); }
GJ_PATHS_CALL(intersect, gj_slot ps, uint f) { gj_intersect_slot(GJ_KERNEL_ARG_NAMES, ps, f); }
GJ_PATHS_CALL(shade, gj_slot ps, uint f) { gj_shade_slot(GJ_KERNEL_ARG_NAMES, ps, f); }
GJ_PATHS_CALL(shadow, gj_slot ps, uint f) { gj_shadow_slot(GJ_KERNEL_ARG_NAMES, ps, f); }
GJ_PATHS_CALL(write, gj_slot ps) { gj_write_sample(GJ_KERNEL_ARG_NAMES, ps); }

__kernel GJ_SCALAR_WORK_ITEMS void gj_paths(GJ_KERNEL_ARGS)
{
    uint i = get_global_id(0);
    if (i >= N) return;
    gj_slot ps = gj_slot_at(S, i);
    uint shadow_rays = 0, segments = 0;
    for (int b = 0; b < GJ_PATHS_BATCHES; b++) {
        uint g0 = atomic_add(&counters[0], (uint)GJ_PATHS_BATCH);
        if (g0 >= fr->pass_end) break;
        uint g1 = min(g0 + (uint)GJ_PATHS_BATCH, fr->pass_end);
        for (uint g = g0; g < g1; g++) {
            gj_paths_generate(GJ_KERNEL_ARG_NAMES, ps, g);
            uint flags = gj_get_flags(ps);
            while (flags & GJ_PATH_EXTEND) {
                segments++;
                gj_paths_intersect(GJ_KERNEL_ARG_NAMES, ps, flags);
                gj_paths_shade(GJ_KERNEL_ARG_NAMES, ps, flags);
                flags = gj_get_flags(ps);
                if (flags & GJ_PATH_SHADOW) {
                    shadow_rays++;
                    gj_paths_shadow(GJ_KERNEL_ARG_NAMES, ps, flags);
                    flags = gj_get_flags(ps);
                }
            }
            if (flags & GJ_PATH_DONE) gj_paths_write(GJ_KERNEL_ARG_NAMES, ps);
            gj_set_flags(ps, 0u);
        }
    }
    /* counters[3] and [4]: shadow rays and segments (extension rays) traced, for --profile */
    if (shadow_rays) atomic_add(&counters[3], shadow_rays);
    if (segments) atomic_add(&counters[4], segments);
}
