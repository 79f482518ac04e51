/* Build options that an OpenCL implementation needs on top of the program's own: the
 * implementation's known limits, each named here with the evidence (docs/opencl.md). */
#ifndef GJ_CL_QUIRKS_H
#define GJ_CL_QUIRKS_H

#include <stddef.h>

#include "cl/runtime.h"

/* Writes the -D options for cl's implementation into out[n] ("" when none):
 *  - Oclgrind (21.10, LLVM 14), the device simulator used to check the kernels for
 *    undefined behaviour, cannot execute two intrinsics that clang emits for the kernels:
 *    llvm.bitreverse (from the Sobol/Owen bit reversal, sampling/rng.h) and
 *    llvm.experimental.noalias.scope.decl (from always_inline functions returning structs):
 *    -DGJ_PORTABLE_BITREVERSE=1 -DGJ_NO_FORCE_INLINE=1. */
void gj_cl_quirk_options(const gj_cl *cl, char *out, size_t n);

/* Sets bytes [0, size) of buffer m to zero: clEnqueueFillBuffer, except on Oclgrind, whose
 * uninitialised-value check does not count a fill as a write (21.10: every later read of
 * the filled bytes is reported), where zeros are written from a host copy in one write.
 * Blocking. */
cl_int gj_cl_zero_buffer(gj_cl *cl, cl_mem m, size_t size);

/* Non-zero where a buffer must be written whole, from offset 0: Oclgrind 21.10 marks the
 * bytes of a buffer uninitialised again after a clEnqueueWriteBuffer at a non-zero offset
 * (a 4-byte write at offset 4 and every later read of the buffer is reported). */
int gj_cl_quirk_whole_writes(const gj_cl *cl);

#endif
