/* The render program: all five wavefront stages in one OpenCL program (one
 * build, one binary-cache entry); each stage is its own kernel and file. */
#include "generate.cl"
#include "intersect.cl"
#include "shade.cl"
#include "shadow.cl"
#include "write_samples.cl"
