/* The pass's samples read back beside the next pass (pass_readback.h). */
#include "render/pass_readback.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/exit_codes.h"

int gj_pass_readback_create(gj_pass_readback *rb, const gj_cl *cl, cl_mem first_out, size_t capacity)
{
    memset(rb, 0, sizeof *rb);
    const size_t bytes = capacity * sizeof(gj_spectral_sample);
    cl_int st;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
    rb->queue = clCreateCommandQueue(cl->context, cl->device, 0, &st);
#pragma GCC diagnostic pop
    if (st == CL_SUCCESS) rb->out[1] = clCreateBuffer(cl->context, CL_MEM_WRITE_ONLY, bytes, NULL, &st);
    for (int i = 0; i < 2 && st == CL_SUCCESS; i++) {
        cl_int ps;
        rb->pinned[i] = clCreateBuffer(cl->context, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, bytes, NULL, &ps);
        if (ps == CL_SUCCESS)
            rb->host[i] = clEnqueueMapBuffer(rb->queue, rb->pinned[i], CL_TRUE, CL_MAP_READ | CL_MAP_WRITE, 0, bytes,
                                             0, NULL, NULL, &ps);
        if (ps != CL_SUCCESS || !rb->host[i]) { /* not pinned: plain host memory */
            if (rb->pinned[i]) clReleaseMemObject(rb->pinned[i]);
            rb->pinned[i] = NULL;
            rb->host[i] = malloc(bytes);
            if (!rb->host[i]) st = CL_OUT_OF_HOST_MEMORY;
        }
    }
    if (st != CL_SUCCESS || !rb->queue) {
        gj_pass_readback_release(rb);
        return 1;
    }
    rb->out[0] = first_out;
    rb->capacity = capacity;
    rb->fault_read = cl->settings.fault_read;
    return 0;
}

cl_mem gj_pass_readback_other(const gj_pass_readback *rb)
{
    return rb->out[1 - rb->write];
}

int gj_pass_readback_start(gj_pass_readback *rb, size_t n, cl_event after, char *err, size_t errlen)
{
    int b = rb->write;
    if (rb->read || n > rb->capacity) {
        snprintf(err, errlen, "the pass read-back: %s", rb->read ? "a read is still in flight" : "too many samples");
        return GJ_EXIT_OPENCL;
    }
    cl_int st = clEnqueueReadBuffer(rb->queue, rb->out[b], CL_FALSE, 0, n * sizeof(gj_spectral_sample), rb->host[b],
                                    after ? 1 : 0, after ? &after : NULL, &rb->read);
    if (st == CL_SUCCESS) st = clFlush(rb->queue); /* start it now, not at the wait */
    if (st != CL_SUCCESS) {
        if (rb->read) clReleaseEvent(rb->read);
        rb->read = NULL;
        snprintf(err, errlen, "reading the samples: %s", gj_cl_error_name(st));
        return GJ_EXIT_OPENCL;
    }
    rb->read_buffer = b;
    rb->read_samples = n;
    rb->write = 1 - b;
    return 0;
}

int gj_pass_readback_finish(gj_pass_readback *rb, const gj_spectral_sample **samples, size_t *n, char *err,
                            size_t errlen)
{
    *samples = NULL;
    *n = 0;
    if (!rb->read) return 0;
    cl_int st = clWaitForEvents(1, &rb->read);
    cl_int status = CL_COMPLETE;
    if (st == CL_SUCCESS)
        st = clGetEventInfo(rb->read, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof status, &status, NULL);
    else
        clFinish(rb->queue); /* the wait itself failed: no copy may still write host memory */
    clReleaseEvent(rb->read);
    rb->read = NULL;
    if (st == CL_SUCCESS && status < 0) st = status;
    if (++rb->reads == rb->fault_read) st = CL_OUT_OF_RESOURCES; /* injected (GJPT_FAULT_INJECT) */
    if (st != CL_SUCCESS) {
        snprintf(err, errlen, "reading the samples: %s", gj_cl_error_name(st));
        return GJ_EXIT_OPENCL;
    }
    *samples = rb->host[rb->read_buffer];
    *n = rb->read_samples;
    return 0;
}

void gj_pass_readback_release(gj_pass_readback *rb)
{
    if (rb->read) {
        clWaitForEvents(1, &rb->read);
        clReleaseEvent(rb->read);
    }
    for (int i = 0; i < 2; i++) {
        if (rb->pinned[i]) {
            clEnqueueUnmapMemObject(rb->queue, rb->pinned[i], rb->host[i], 0, NULL, NULL);
            clFinish(rb->queue);
            clReleaseMemObject(rb->pinned[i]);
        } else {
            free(rb->host[i]);
        }
    }
    if (rb->out[1]) clReleaseMemObject(rb->out[1]);
    if (rb->queue) clReleaseCommandQueue(rb->queue);
    memset(rb, 0, sizeof *rb);
}
