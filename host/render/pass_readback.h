/* A pass's samples read back from the device beside the next pass (host/render/render.c).
 *
 * Read on the render's queue, the samples of a pass (24 bytes each; 4M samples, 100 MB, unless
 * the image has more pixels)
 * hold the device until they are on the host, and a GPU renders a pass of 4M simple samples in
 * about the time that PCIe takes to carry them. So on GPUs and accelerators the kernels write
 * two device buffers in turn, and a command queue of its own reads the finished pass's buffer
 * into host memory while the next pass renders into the other. Host memory comes from
 * CL_MEM_ALLOC_HOST_PTR buffers, mapped once: pinned where the implementation pins them, which
 * NVIDIA's OpenCL guide gives as the fast path for device-to-host copies (malloc where that
 * fails). The reads are in pass order, so the film takes the same samples in the same order.
 * Each read waits for an event of the render's queue (a marker after the pass), as OpenCL
 * orders commands of two queues only through events (OpenCL 1.2, 5.13 and appendix A.1).
 *
 * Use: gj_pass_readback_create (the kernels write the caller's buffer first), then after each
 * finished pass gj_pass_readback_finish (wait for the read in flight and take its samples), the
 * kernels bound to gj_pass_readback_other, and gj_pass_readback_start (the read of the buffer
 * just written). */
#ifndef GJ_PASS_READBACK_H
#define GJ_PASS_READBACK_H

#include <stddef.h>

#include "cl/runtime.h"
#include "spectral/sample.h"

typedef struct gj_pass_readback {
    cl_command_queue queue;        /* the reads' own queue */
    cl_mem out[2];                 /* device sample buffers (out[0] the caller's); the kernels write
                                      out[write] */
    cl_mem pinned[2];              /* host buffers (CL_MEM_ALLOC_HOST_PTR), mapped at host[i] (NULL:
                                      host[i] is malloc'ed) */
    gj_spectral_sample *host[2];   /* out[i] is read into host[i] */
    size_t capacity;               /* samples per buffer */
    int write;                     /* the buffer the kernels write now */
    cl_event read;                 /* the read in flight, NULL when none */
    int read_buffer;               /* its buffer */
    size_t read_samples;           /* its sample count */
    unsigned long reads;           /* reads finished so far */
    unsigned long fault_read;      /* the read that fails (GJPT_FAULT_INJECT read:N; 0: none) */
} gj_pass_readback;

/* Makes the second device buffer (first_out, the render's, is the first; it stays the
 * caller's), the queue and the host buffers, for capacity samples each. Returns 0, or 1 when
 * the device or the host has no room or no second queue (nothing is kept: the render reads on
 * its own queue). */
int gj_pass_readback_create(gj_pass_readback *rb, const gj_cl *cl, cl_mem first_out, size_t capacity);
/* The buffer that the kernels write once the next read starts (the one they do not write now):
 * bind it to them before gj_pass_readback_start. */
cl_mem gj_pass_readback_other(const gj_pass_readback *rb);
/* Starts reading the n samples the kernels wrote into the buffer they write now, after the
 * event `after` (of the render's queue, behind the pass's kernels; NULL: none); no read may be
 * in flight. They write the other buffer from then on. Returns 0, or GJ_EXIT_OPENCL with a
 * message (nothing started). */
int gj_pass_readback_start(gj_pass_readback *rb, size_t n, cl_event after, char *err, size_t errlen);
/* Waits for the read in flight: *samples and *n are its samples on the host (valid until the
 * second gj_pass_readback_start after it), or NULL and 0 when none was in flight. Returns 0,
 * or GJ_EXIT_OPENCL with a message. */
int gj_pass_readback_finish(gj_pass_readback *rb, const gj_spectral_sample **samples, size_t *n, char *err,
                            size_t errlen);
/* Waits for a read in flight and releases what create made (not first_out). */
void gj_pass_readback_release(gj_pass_readback *rb);

#endif
