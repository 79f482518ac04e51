/* JSON nesting depth by a byte scan (see json_depth.h). */
#include "scene/json_depth.h"

int gj_json_depth(const char *bytes, size_t n, int limit, size_t *at)
{
    int depth = 0, deepest = 0, in_string = 0, escaped = 0;
    if (at) *at = n;
    for (size_t i = 0; i < n; i++) {
        char c = bytes[i];
        if (in_string) {
            if (escaped) escaped = 0;
            else if (c == '\\') escaped = 1;
            else if (c == '"') in_string = 0;
        } else if (c == '"') {
            in_string = 1;
        } else if (c == '[' || c == '{') {
            if (++depth > deepest) deepest = depth;
            if (depth == limit + 1 && at && *at == n) *at = i;
        } else if ((c == ']' || c == '}') && depth > 0) {
            depth--;
        }
    }
    return deepest;
}
