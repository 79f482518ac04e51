/* Polarimetric images from Stokes images: an ideal analyzer in front of the camera, the
 * four-angle polarization camera (0/45/90/135 deg, as division-of-focal-plane sensors
 * such as Sony's IMX250MZR record them), and degree / angle of linear polarization.
 *
 * Frame and signs (kernels/optics/stokes.h, README "Stokes conventions"): the sensor
 * frame of a pixel is s = camera right, p = camera up (made transverse to the pixel's
 * ray); angles are measured from s toward p, i.e. counter-clockwise in the image as the
 * camera sees it. S1 > 0: horizontal; S2 > 0: +45 deg; S3 > 0: the field turns from s
 * toward p (counter-clockwise seen looking into the beam).
 *
 * Stokes images use the film's layout (host/film/film.h): 4 planes of npix*3 floats,
 * stokes[(j*npix + pixel)*3 + c], linear RGB or XYZ. */
#ifndef GJ_POLARIMETRY_H
#define GJ_POLARIMETRY_H

#include <stddef.h>
#include <stdint.h>

/* Malus through an ideal linear analyzer at `angle` (radians):
 * I = (S0 + S1 cos 2a + S2 sin 2a) / 2, per channel. out: npix*3. */
void gj_polar_analyzer(const float *stokes, size_t npix, double angle, float *out);

/* The four analyzer images at 0, 45, 90, 135 deg: out[k] gets npix*3 floats each. */
void gj_polar_camera4(const float *stokes, size_t npix, float *out[4]);

/* The analyzer angle (degrees) of mosaic pixel (x, y) of a 2x2 division-of-focal-plane
 * super-pixel [[90, 45], [135, 0]] (row 0 at the top, as IMX250MZR). */
int gj_polar_mosaic_angle(int x, int y);

/* Mosaic image: each pixel is the analyzer image of its angle (per channel). out: npix*3. */
void gj_polar_mosaic(const float *stokes, int width, int height, float *out);

/* DoLP = sqrt(S1^2 + S2^2)/S0 in [0, 1], AoLP = atan2(S2, S1)/2 in (-pi/2, pi/2],
 * DoCP = S3/S0 in [-1, 1], from the channel `c` of the Stokes image (pass the Y channel
 * of an XYZ Stokes image, c = 1, for luminance). 0 where S0 <= 0. Any output may be NULL. */
void gj_polar_dolp_aolp(const float *stokes, size_t npix, int c, float *dolp, float *aolp, float *docp);

/* False colours (RGB8, npix*3): DoLP on the sequential map; AoLP on the cyclic map
 * (hue = angle), its value scaled by DoLP when `weight_by_dolp` (so unpolarized
 * regions are dark, as polarization-camera software shows them). */
void gj_polar_dolp_rgb8(const float *dolp, size_t npix, uint8_t *rgb8);
void gj_polar_aolp_rgb8(const float *aolp, const float *dolp, size_t npix, int weight_by_dolp, uint8_t *rgb8);

#endif
