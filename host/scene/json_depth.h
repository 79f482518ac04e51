/* A cheap byte scan of JSON's bracket nesting, made before a parser sees the bytes: the
 * recursive parsers (tinygltf's nlohmann::json) overflow the stack on deep nesting (a glTF
 * whose extras nest 50,000 deep crashes), so such input is refused first. */
#ifndef GJ_SCENE_JSON_DEPTH_H
#define GJ_SCENE_JSON_DEPTH_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The deepest glTF JSON nesting accepted (real files stay below 20). */
#define GJ_JSON_MAX_DEPTH 512

/* The deepest nesting of [ and { outside strings in n bytes; *at: the offset of the first
 * bracket deeper than limit (n if none). Linear, no recursion. */
int gj_json_depth(const char *bytes, size_t n, int limit, size_t *at);

#ifdef __cplusplus
}
#endif

#endif
