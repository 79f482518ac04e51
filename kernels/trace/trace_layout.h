/* The polarization ray trace's input and output (kernels/stages/trace.cl, `render trace`,
 * docs/trace.md), shared with the host (host/render/trace_stage.c). Plain floats.
 *
 * Input (GJ_TRACE_IN_FLOATS + branches): origin (3), direction (3, unit), lambda (nm),
 * max vertices, number of branch letters, then one code per smooth-dielectric vertex in
 * order (GJ_TRACE_BRANCH_R / _T / _O / _E; beyond the list: the more energetic branch). At a
 * crystal boundary with double refraction (-DGJ_DOUBLE_REFRACTION): entering, r reflects, o and e
 * refract into that mode, t into the more energetic mode; leaving, t refracts out, o and e
 * reflect into that mode, r into the more energetic one. Elsewhere o and e read as t.
 *
 * Media (GJPT_materials_medium, KHR_materials_volume): a boundary is a smooth-dielectric
 * vertex (GJ_TRACE_F_BOUNDARY), and each segment inside a medium a vertex of its own
 * (GJ_TRACE_SEGMENT), both counted by max vertices.
 *
 * Output: a header of GJ_TRACE_HEAD_FLOATS, then GJ_TRACE_VERTEX_FLOATS per vertex. Each
 * vertex's Jones matrix J is the forward one (the field arriving along `in` to the field
 * leaving along `out`, flux-normalised amplitudes, 3x3 complex, row-major re, im pairs). */
#ifndef GJ_TRACE_TRACE_LAYOUT_H
#define GJ_TRACE_TRACE_LAYOUT_H

#define GJ_TRACE_MAX_VERTICES 1024
#define GJ_TRACE_IN_FLOATS 9
#define GJ_TRACE_BRANCH_R 0
#define GJ_TRACE_BRANCH_T 1
#define GJ_TRACE_BRANCH_O 2
#define GJ_TRACE_BRANCH_E 3

/* Why the trace stopped (header GJ_TRACE_H_STOP). */
#define GJ_TRACE_ESCAPED 0       /* the ray left the scene */
#define GJ_TRACE_MAX_REACHED 1   /* --max-vertices vertices were traced; the next hit is the stop point */
#define GJ_TRACE_ROUGH 2         /* a rough (GGX) conductor or dielectric */
#define GJ_TRACE_DIFFUSE 3       /* a diffuse (coated or bare Lambertian) surface */
#define GJ_TRACE_BACK_FACE 4     /* the back face of a one-sided opaque material (black in renders) */
#define GJ_TRACE_ABSORBED 6      /* the interface gave no direction (e.g. below the geometric surface) */

/* Header. */
#define GJ_TRACE_H_STOP 0        /* GJ_TRACE_* */
#define GJ_TRACE_H_VERTICES 1    /* vertices traced */
#define GJ_TRACE_H_MATERIAL 2    /* material at the stop point, -1: none (escaped) */
#define GJ_TRACE_H_POS 3         /* 3: the stop point (escaped: the last origin) */
#define GJ_TRACE_H_DIR 6         /* 3: the ray's direction there */
#define GJ_TRACE_H_ALPHA 9       /* GGX alpha of a rough stop */
#define GJ_TRACE_HEAD_FLOATS 12

/* Vertex kinds. */
#define GJ_TRACE_REFLECTION 1    /* reflection at a smooth dielectric (branch r) */
#define GJ_TRACE_REFRACTION 2    /* refraction at a smooth dielectric (branch t) */
#define GJ_TRACE_CONDUCTOR 3     /* reflection at a smooth conductor */
#define GJ_TRACE_SHEET 4         /* a thin optical element (polarizer, retarder): straight through */
#define GJ_TRACE_SEGMENT 5       /* a straight segment through a medium (ends at `pos`): its GJM */

/* One vertex. */
#define GJ_TRACE_V_POS 0         /* 3 */
#define GJ_TRACE_V_IN 3          /* 3: the incident direction (unit) */
#define GJ_TRACE_V_OUT 6         /* 3: the exit direction */
#define GJ_TRACE_V_NORMAL 9      /* 3: the (shading) normal on the incident side */
#define GJ_TRACE_V_KIND 12       /* GJ_TRACE_REFLECTION ... */
#define GJ_TRACE_V_MATERIAL 13
#define GJ_TRACE_V_FLAGS 14      /* GJ_TRACE_F_* */
#define GJ_TRACE_V_N_IN 15       /* index on the incident side */
#define GJ_TRACE_V_N_OUT 16      /* index on the exit side (reflection: n_in) */
#define GJ_TRACE_V_COS_IN 17     /* |in . normal| */
#define GJ_TRACE_V_COS_OUT 18    /* |out . normal| */
#define GJ_TRACE_V_METAL 19      /* 2: the conductor's n, k */
#define GJ_TRACE_V_FILM 21       /* 2: thin film index, thickness (nm) where GJ_TRACE_F_FILM */
#define GJ_TRACE_V_J 23          /* 18: J, row-major, (re, im) */
#define GJ_TRACE_V_LENGTH 41     /* GJ_TRACE_SEGMENT: its length (scene units, metres) */
/* GJ_TRACE_F_CRYSTAL (double refraction): the mode the ray leaves in (a segment: travels in),
 * its wave normal (the exit direction `out` is the mode's ray, Poynting, direction), the field
 * amplitude over the flux-normalised one of J (1 for a reflection into the isotropic side), and
 * the radiance invariant ratio N_out / N_in (render/birefringent_boundary.h). */
#define GJ_TRACE_V_MODE 42       /* 0 none, 1 o, 2 e */
#define GJ_TRACE_V_WAVE 43       /* 3: the wave normal (unit) */
#define GJ_TRACE_V_FIELD 46
#define GJ_TRACE_V_RADIANCE 47
#define GJ_TRACE_VERTEX_FLOATS 48

#define GJ_TRACE_F_TIR 1         /* total internal reflection (the t branch does not exist) */
#define GJ_TRACE_F_FILM 2        /* the interface is a thin-film stack (KHR_materials_iridescence) */
#define GJ_TRACE_F_ASKED 4       /* the branch came from --branch (else the more energetic one) */
#define GJ_TRACE_F_BOUNDARY 8    /* a medium's boundary (render/medium_boundary.h), not a surface BSDF */
#define GJ_TRACE_F_CRYSTAL 16    /* a crystal boundary with double refraction, or a segment in one mode */

#endif
