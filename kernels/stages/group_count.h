/* Counting across a work-group: counters the host reads (paths alive, shadow rays, samples
 * taken) are summed in local memory and added to the global counter with one atomic per
 * group; per-slot global atomics on one cache line cost ~25% of the shade stage (measured on
 * PoCL, docs/rendering.md). */
#ifndef GJ_STAGES_GROUP_COUNT_H
#define GJ_STAGES_GROUP_COUNT_H

#include "compat.h"

/* *counter += the number of work-items of the group for which `yes` holds. Every work-item of
 * the group calls it (barriers); n is a __local uint of the kernel. */
GJ_INLINE void gj_group_count(__local uint *n, int yes, __global uint *counter)
{
    if (get_local_id(0) == 0) *n = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (yes) atomic_inc(n);
    barrier(CLK_LOCAL_MEM_FENCE);
    if (get_local_id(0) == 0 && *n) atomic_add(counter, *n);
}

#endif
