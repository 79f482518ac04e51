// A material's GJPT_* extension objects against the embedded JSON Schemas (optics_schema.h).
#include "scene/json_schema.hpp"

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

extern "C" {
#include "scene/optics_schema.h"
}

namespace {

using gj_json_schema::Json;
using gj_json_schema::Problem;
using gj_json_schema::Schema;

struct Built {
    std::vector<Schema> schemas;
    std::string error; // why they could not be built ("" when they were)
};

// The embedded schemas, built on first use (thread-safe: a function-local static).
const Built &built()
{
    static const Built b = [] {
        Built r;
        try {
            for (size_t i = 0; i < gj_optics_schema_count; ++i)
                r.schemas.emplace_back(gj_optics_schemas[i].name, gj_optics_schemas[i].json);
        } catch (const std::exception &e) {
            r.schemas.clear();
            r.error = e.what();
        }
        return r;
    }();
    return b;
}

int report(char *err, size_t errlen, const std::string &msg)
{
    if (err && errlen) snprintf(err, errlen, "%s", msg.c_str());
    return -1;
}

} // namespace

extern "C" int gj_optics_schemas_build(char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    const Built &b = built();
    return b.error.empty() ? 0 : report(err, errlen, b.error);
}

extern "C" int gj_optics_schema_check(const char *extensions_json, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    const Built &b = built();
    if (!b.error.empty()) return report(err, errlen, "internal error: embedded schema: " + b.error);
    try {
        const Json ext = Json::parse(extensions_json ? extensions_json : "");
        if (!ext.is_object()) return report(err, errlen, "extensions: expected an object");
        for (const auto &member : ext.items())
            for (const Schema &s : b.schemas) {
                if (s.name() != member.key()) continue;
                Problem p;
                if (!s.validate(member.value(), s.name(), &p))
                    return report(err, errlen, p.path + ": " + p.what + " (" + s.name() + ".schema.json)");
            }
        return 0;
    } catch (const std::exception &e) {
        return report(err, errlen, std::string("extensions: ") + e.what());
    }
}
