/* The spectral tables the kernels read (host/spectral/spectrum.h): the RGB uplift table
 * (kernels/spectral/uplift.h), D65 (kernels/spectral/illuminant.h) and the wavelength
 * sampling table (kernels/spectral/wavelength.h) and the wavelength guide's off table, borrowed: they live as long as the process. */
#include <stdio.h>

#include "core/exit_codes.h"
#include "device/scene_arrays.h"
#include "spectral/spectrum.h"

int gj_device_spectral_tables(gj_scene_arrays *a, char *err, size_t errlen)
{
    size_t n_d65, n_wl, n_up;
    const float *d65 = gj_d65_table(&n_d65);
    const float *wl = gj_wavelength_table(&n_wl);
    const float *up = gj_uplift_table(&n_up);
    if (!up) {
        snprintf(err, errlen, "the RGB uplift table could not be loaded (see the message above)");
        return GJ_EXIT_INPUT;
    }
    gj_host_array_borrow(&a->uplift, up, n_up * sizeof(float));
    gj_host_array_borrow(&a->d65, d65, n_d65 * sizeof(float));
    gj_host_array_borrow(&a->wl_table, wl, n_wl * sizeof(float));
    /* The wavelength guide off (kernels/spectral/wavelength_guide.h); a render with
     * --spectral-guide replaces the buffer (host/render/render.c). */
    static const float guide_off[1] = { 0.0f };
    gj_host_array_borrow(&a->wl_guide, guide_off, sizeof guide_off);
    return 0;
}
