/* Groups of kernel code that a scene's render program may leave out (as Cycles' KERNEL_FEATURE_*
 * mask): the host builds the program with -DGJ_FEATURES_OFF set to the groups that no material,
 * light or environment of the scene uses (host/device/kernel_features.c, host/render/render.c),
 * and the code behind GJ_HAS_FEATURE compiles out. Each guard is put in front of a run-time test
 * that the scene cannot pass without the group, so the remaining code does the same arithmetic on
 * every path the scene takes: the image is the all-features program's bit for bit
 * (tests/test_cl_path_loop.c; GJPT_KERNEL_FEATURES=all builds that program). Less code per program:
 * on a CPU fewer instructions and spills in the shade step (glass_metal, PoCL: bench/chroma.md), on a
 * GPU fewer registers for the scenes that need none of it. Unset (the tests' own kernel programs,
 * tools/occupancy.sh), every group is in. */
#ifndef GJ_RENDER_KERNEL_FEATURES_H
#define GJ_RENDER_KERNEL_FEATURES_H

#define GJ_FEATURE_TEXTURES 1   /* a material texture sampled per hit (base colour, metallic-roughness,
                                   emission, transmission, specular, iridescence, clearcoat, sheen,
                                   diffuse transmission) or COLOR_0 */
#define GJ_FEATURE_LAYERS   2   /* thin film (KHR_materials_iridescence), clearcoat, sheen, diffuse
                                   transmission, thin-walled glass */
#define GJ_FEATURE_LIGHTS   4   /* an environment (map, uniform, sky), a punctual or sun light, a polarized
                                   emitter */
#define GJ_FEATURE_SHEETS   8   /* sheets (polarizers, retarders: render/sheet.h) */
#define GJ_FEATURES_ALL     15

#ifndef GJ_FEATURES_OFF
#define GJ_FEATURES_OFF 0
#endif

/* 1 unless the program was built without group f. */
#define GJ_HAS_FEATURE(f) ((GJ_FEATURES_OFF & (f)) == 0)

#endif
