/* Exit codes of `render` and `gjm` (docs/cli.md), and the error returns of the library
 * functions that can fail for more than one reason (same values). The one place they are
 * stated. */
#ifndef GJ_CORE_EXIT_CODES_H
#define GJ_CORE_EXIT_CODES_H

enum {
    GJ_EXIT_OK = 0,
    GJ_EXIT_USAGE = 1,          /* bad command line */
    GJ_EXIT_INPUT = 2,          /* missing or malformed scene, environment map or other input */
    GJ_EXIT_OPENCL = 3,         /* no OpenCL platform/device, kernel build or launch failure */
    GJ_EXIT_DEVICE_MEMORY = 4,  /* the scene or the path state does not fit the device */
    GJ_EXIT_OUTPUT = 5,         /* cannot write an output file */
    GJ_EXIT_TOLERANCE = 6,      /* gjm eval: cases out of tolerance (the output was written) */
    GJ_EXIT_HANGUP = 129,       /* SIGHUP (128 + 1): the passes completed were written */
    GJ_EXIT_INTERRUPTED = 130,  /* SIGINT (128 + 2): the passes completed were written */
    GJ_EXIT_TERMINATED = 143    /* SIGTERM (128 + 15): the passes completed were written */
};

#endif
