/* Spectral complex refractive indices n + ik (k >= 0) of metals, selectable by name
 * ("Au", "gold", ...), tabulated at 1 nm over 360-830 nm. The kernels read the same
 * table (kernels/optics/metal.h) from a buffer the host uploads. */
#ifndef GJ_METALS_H
#define GJ_METALS_H

#define GJ_METAL_LAMBDA_MIN 360
#define GJ_METAL_SAMPLES 471 /* 360..830 nm */

typedef struct gj_metal_entry {
    const char *name;
    const char *aliases[4];  /* NULL-terminated */
    const char *source;      /* the measurement cited */
    const float *nk;         /* GJ_METAL_SAMPLES pairs (n, k) */
} gj_metal_entry;

extern const gj_metal_entry gj_metal_table[];
extern const int gj_metal_count;

/* Index of the metal named `name` (case-insensitive, canonical name or alias), or -1. */
int gj_metal_find(const char *name);

/* n + ik of metal `id` at lambda_nm (linear interpolation, clamped to the table). */
void gj_metal_ior(int id, float lambda_nm, float *n, float *k);

/* All tables back to back (gj_metal_count * GJ_METAL_SAMPLES * 2 floats), for upload;
 * malloc'd, the caller frees. */
float *gj_metal_pack(void);

#endif
