/* Device memory checks (see memory.h). */
#include "device/memory.h"

#include <stdio.h>

#include "core/exit_codes.h"

int gj_device_memory_check(const gj_cl *cl, const char *what, size_t total, size_t largest,
                           char *err, size_t errlen)
{
    /* settings.device_mem_limit (GJPT_DEVICE_MEM_LIMIT, bytes) pretends the device is that
     * small: the tests reach the out-of-memory path with it. */
    cl_ulong limit = cl->settings.device_mem_limit;
    if (limit && (cl_ulong)total > limit) {
        snprintf(err, errlen, "%s: needs %.1f MiB of device memory, more than the %.3f MiB allowed "
                 "(GJPT_DEVICE_MEM_LIMIT) on %s", what, total / 1048576.0, limit / 1048576.0, cl->device_name);
        return GJ_EXIT_DEVICE_MEMORY;
    }
    if ((cl_ulong)largest > cl->max_alloc) {
        snprintf(err, errlen, "%s: a buffer of %.1f MiB exceeds the device's largest allocation "
                 "(CL_DEVICE_MAX_MEM_ALLOC_SIZE %.1f MiB on %s)", what, largest / 1048576.0,
                 cl->max_alloc / 1048576.0, cl->device_name);
        return GJ_EXIT_DEVICE_MEMORY;
    }
    if ((cl_ulong)total > cl->global_mem) {
        snprintf(err, errlen, "%s: needs %.1f MiB of device memory, the device has %.1f MiB "
                 "(CL_DEVICE_GLOBAL_MEM_SIZE on %s)", what, total / 1048576.0,
                 cl->global_mem / 1048576.0, cl->device_name);
        return GJ_EXIT_DEVICE_MEMORY;
    }
    return 0;
}
