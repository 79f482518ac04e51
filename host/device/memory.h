/* Whether buffers fit the device: its global memory and its largest allocation
 * (CL_DEVICE_GLOBAL_MEM_SIZE, CL_DEVICE_MAX_MEM_ALLOC_SIZE), or the smaller size the
 * settings pretend it has (gj_settings.device_mem_limit, GJPT_DEVICE_MEM_LIMIT: the tests
 * reach the out-of-memory path with it). */
#ifndef GJ_DEVICE_MEMORY_H
#define GJ_DEVICE_MEMORY_H

#include <stddef.h>

#include "cl/runtime.h"

/* Checks that buffers of `total` bytes, the largest `largest`, fit the device; returns 0, or
 * GJ_EXIT_DEVICE_MEMORY with a message naming `what`. */
int gj_device_memory_check(const gj_cl *cl, const char *what, size_t total, size_t largest,
                           char *err, size_t errlen);

#endif
