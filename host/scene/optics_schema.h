/* The JSON Schemas of the project's glTF extensions (docs/extensions/GJPT_*.schema.json),
 * embedded in the library at build time (the Makefile writes build/gen/scene/optics_schemas.c
 * from them, so an installed renderer needs no docs/ folder), and the check of a material's
 * extension objects against them (host/scene/optics_schema.cpp, with the validator of
 * host/scene/json_schema.hpp). The loader (optics_gltf.cpp) runs it after its own checks of
 * the same objects, which give the more specific messages: the schema adds what those do not
 * look at (a member the object's type or kind does not use, but given with a wrong type or
 * range; "extensions" that is not an object; ...). */
#ifndef GJ_SCENE_OPTICS_SCHEMA_H
#define GJ_SCENE_OPTICS_SCHEMA_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gj_embedded_schema {
    const char *name; /* the extension, "GJPT_materials_medium" (file <name>.schema.json) */
    const char *json; /* the schema's text */
} gj_embedded_schema;

extern const gj_embedded_schema gj_optics_schemas[];
extern const size_t gj_optics_schema_count;

/* Builds every embedded schema (once per process; each keyword must be one the validator
 * implements). Returns 0, or -1 with a message naming the schema, the place and the keyword. */
int gj_optics_schemas_build(char *err, size_t errlen);

/* Checks each member of a material's "extensions" object (JSON text) that has an embedded
 * schema against it. Returns 0, or -1 with the first problem:
 * "GJPT_materials_medium.optic_axis: expected 3 items, got 2 (GJPT_materials_medium.schema.json)". */
int gj_optics_schema_check(const char *extensions_json, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
