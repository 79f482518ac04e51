/* The render program: all five wavefront stages in one OpenCL program (one
 * build, one binary-cache entry); each stage is its own kernel and file, and all
 * take the same arguments (stages/kernel_args.h). With -DGJ_AOV_STAGE (a render with
 * --aov) it also holds the AOV stage, which takes two more (stages/aov.cl); with
 * -DGJ_FUSED_PATHS (CPU devices) the fused path loop, which calls the five stages' per-slot
 * functions (stages/paths.cl). */
#include "stages/generate.cl"
#include "stages/intersect.cl"
#include "stages/shade.cl"
#include "stages/shadow.cl"
#include "stages/write_samples.cl"
#ifdef GJ_AOV_STAGE
#include "stages/aov.cl"
#endif
#ifdef GJ_FUSED_PATHS
#include "stages/paths.cl"
#endif
