/* The render program: all five wavefront stages in one OpenCL program (one
 * build, one binary-cache entry); each stage is its own kernel and file, and all
 * take the same arguments (stages/kernel_args.h). */
#include "stages/generate.cl"
#include "stages/intersect.cl"
#include "stages/shade.cl"
#include "stages/shadow.cl"
#include "stages/write_samples.cl"
