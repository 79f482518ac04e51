// A JSON Schema validator for the part of draft 2020-12 that the project's extension schemas
// (docs/extensions/*.schema.json) use. Its keywords:
//
//   $ref (to "#/..." in the same schema), type, enum, const, minimum, maximum,
//   exclusiveMinimum, exclusiveMaximum, minItems, maxItems, items (one schema), required,
//   dependentRequired, properties, additionalProperties, allOf, anyOf, oneOf, not,
//   if / then / else, and boolean schemas; the annotations $schema, $id, $comment, $defs,
//   title, description, default and examples.
//
// A schema that uses any other keyword is refused when it is built (a keyword ignored would
// be a check that silently does not happen), so a schema edited beyond this subset fails the
// tests (tests/test_host_scene_optics.c) rather than checking less than it says.
//
// Validation stops at the first problem: the instance path in the loader's style
// ("GJPT_materials_medium.indices[1].cauchy") and what is wrong there.
#ifndef GJ_SCENE_JSON_SCHEMA_HPP
#define GJ_SCENE_JSON_SCHEMA_HPP

#include <nlohmann/json.hpp>

#include <string>

namespace gj_json_schema {

using Json = nlohmann::ordered_json; // members in file order: the first problem is the first in the file

struct Problem {
    std::string path; // where in the instance
    std::string what; // what is wrong there
};

class Schema {
public:
    // Parses `text` and checks every keyword and every $ref of it; throws std::runtime_error
    // ("GJPT_x.schema.json: #/properties/kind: unsupported keyword 'pattern'") otherwise.
    Schema(const std::string &name, const char *text);

    const std::string &name() const { return name_; }

    // True when `instance` is valid; otherwise false with the first problem in *problem.
    // `path` names the instance itself (the extension's name).
    bool validate(const Json &instance, const std::string &path, Problem *problem) const;

    struct Failure; // (internal) a problem, and how far into the instance it was found

private:
    std::string name_;
    Json root_;

    void check_schema(const Json &s, const std::string &where) const;
    const Json &resolve(const std::string &ref) const;
    bool check(const Json &s, const Json &v, const std::string &path, int depth, Failure *f) const;
    bool check_object(const Json &s, const Json &v, const std::string &path, int depth, Failure *f) const;
    bool check_alternatives(const Json &s, const char *key, const Json &v, const std::string &path, int depth,
                            Failure *f) const;
};

} // namespace gj_json_schema

#endif
