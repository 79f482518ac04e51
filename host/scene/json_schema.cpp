// The JSON Schema subset of json_schema.hpp: building (every keyword checked) and validating.
#include "scene/json_schema.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace gj_json_schema {

struct Schema::Failure {
    Problem problem;
    int depth = 0;          // how many members / items below the validated instance
    bool type_only = false; // the JSON type of the value at problem.path is what failed
    std::string expected;   // then: the type(s) the schema wanted there ("a number")
};

namespace {

const char *const kAnnotations[] = {"$schema", "$id", "$comment", "$defs", "title", "description", "default",
                                    "examples"};
const char *const kSubschema[] = {"items", "additionalProperties", "not", "if", "then", "else"};
const char *const kSubschemaLists[] = {"allOf", "anyOf", "oneOf"};
const char *const kNumbers[] = {"minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"};
const char *const kCounts[] = {"minItems", "maxItems"};
const char *const kTypes[] = {"object", "array", "string", "number", "integer", "boolean", "null"};

template <size_t N>
bool one_of(const std::string &k, const char *const (&list)[N])
{
    for (const char *s : list)
        if (k == s) return true;
    return false;
}

std::string num(double d)
{
    char b[64];
    snprintf(b, sizeof b, "%g", d);
    return b;
}

// JSON types named as the loader's messages name them.
const char *value_type(const Json &v)
{
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_boolean()) return "a boolean";
    if (v.is_array()) return "an array";
    if (v.is_object()) return "an object";
    return "null";
}

const char *schema_type(const std::string &t)
{
    if (t == "object") return "an object";
    if (t == "array") return "an array";
    if (t == "string") return "a string";
    if (t == "number") return "a number";
    if (t == "integer") return "an integer";
    if (t == "boolean") return "a boolean";
    return "null";
}

bool has_type(const Json &v, const std::string &t)
{
    if (t == "object") return v.is_object();
    if (t == "array") return v.is_array();
    if (t == "string") return v.is_string();
    if (t == "number") return v.is_number();
    if (t == "integer") {
        if (v.is_number_integer()) return true;
        if (!v.is_number_float()) return false;
        const double d = v.get<double>();
        return std::isfinite(d) && std::floor(d) == d;
    }
    if (t == "boolean") return v.is_boolean();
    return v.is_null();
}

// "a", "b" or "c" (JSON values as JSON).
std::string listed(const Json &values, const char *last)
{
    std::string s;
    for (size_t i = 0; i < values.size(); ++i) {
        if (i) s += i + 1 == values.size() ? last : ", ";
        s += values[i].dump();
    }
    return s;
}

// names of a list of member names: a, b or c
std::string member_names(const Json &names, const char *last)
{
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) {
        if (i) s += i + 1 == names.size() ? last : ", ";
        s += names[i].get<std::string>();
    }
    return s;
}

// A schema that is only {"required": [...]}: its list, else nullptr.
const Json *required_only(const Json &s)
{
    if (!s.is_object() || s.size() != 1 || !s.contains("required")) return nullptr;
    return &s.at("required");
}

// What an instance that matches the schema under "not" has wrong.
std::string not_message(const Json &ns)
{
    if (const Json *r = required_only(ns)) {
        if (r->size() == 1) return "must not have " + member_names(*r, "");
        if (r->size() == 2) return "give " + member_names(*r, " or ") + ", not both";
        return "must not have all of " + member_names(*r, " and ");
    }
    if (ns.is_object() && ns.size() == 1 && ns.contains("anyOf")) {
        Json names = Json::array();
        for (const Json &alt : ns.at("anyOf")) {
            const Json *r = required_only(alt);
            if (!r || r->size() != 1) return "matches a form the schema rules out (not)";
            names.push_back((*r)[0]);
        }
        return "must not have " + member_names(names, " or ");
    }
    return "matches a form the schema rules out (not)";
}

// How many of the schema's required members the instance has (to pick the alternative of an
// anyOf / oneOf that the instance was meant to be).
size_t required_present(const Json &s, const Json &v)
{
    if (!s.is_object() || !s.contains("required") || !v.is_object()) return 0;
    size_t n = 0;
    for (const Json &name : s.at("required")) n += v.contains(name.get<std::string>());
    return n;
}

} // namespace

Schema::Schema(const std::string &name, const char *text) : name_(name)
{
    try {
        root_ = Json::parse(text);
    } catch (const std::exception &e) {
        throw std::runtime_error(name_ + ".schema.json: not JSON: " + e.what());
    }
    check_schema(root_, "#");
}

// Every keyword of s (at JSON pointer `where` of the schema) is one that check() implements,
// with a value of the kind it needs; every $ref resolves.
void Schema::check_schema(const Json &s, const std::string &where) const
{
    auto bad = [&](const std::string &what) {
        throw std::runtime_error(name_ + ".schema.json: " + where + ": " + what);
    };
    if (s.is_boolean()) return;
    if (!s.is_object()) bad("a schema must be an object or a boolean");
    for (const auto &kv : s.items()) {
        const std::string &k = kv.key();
        const Json &v = kv.value();
        const std::string at = where + "/" + k;
        if (k == "$defs" || k == "properties") {
            if (!v.is_object()) bad(k + " must be an object");
            for (const auto &d : v.items()) check_schema(d.value(), at + "/" + d.key());
        } else if (one_of(k, kAnnotations)) {
            // not checked: annotations only
        } else if (one_of(k, kSubschema)) {
            check_schema(v, at);
        } else if (one_of(k, kSubschemaLists)) {
            if (!v.is_array() || v.empty()) bad(k + " must be a non-empty array");
            for (size_t i = 0; i < v.size(); ++i) check_schema(v[i], at + "/" + std::to_string(i));
        } else if (k == "$ref") {
            if (!v.is_string()) bad("$ref must be a string");
            resolve(v.get<std::string>());
        } else if (k == "type") {
            if (!v.is_string() || !one_of(v.get<std::string>(), kTypes)) bad("type must be one type name");
        } else if (k == "enum") {
            if (!v.is_array() || v.empty()) bad("enum must be a non-empty array");
        } else if (k == "const") {
            // any value
        } else if (one_of(k, kNumbers)) {
            if (!v.is_number()) bad(k + " must be a number");
        } else if (one_of(k, kCounts)) {
            if (!v.is_number_unsigned()) bad(k + " must be a non-negative integer");
        } else if (k == "required") {
            if (!v.is_array()) bad("required must be an array of member names");
            for (const Json &n : v)
                if (!n.is_string()) bad("required must be an array of member names");
        } else if (k == "dependentRequired") {
            if (!v.is_object()) bad("dependentRequired must be an object");
            for (const auto &d : v.items()) {
                if (!d.value().is_array()) bad("dependentRequired/" + d.key() + " must be an array of member names");
                for (const Json &n : d.value())
                    if (!n.is_string()) bad("dependentRequired/" + d.key() + " must be an array of member names");
            }
        } else {
            bad("unsupported keyword '" + k + "'");
        }
    }
}

const Json &Schema::resolve(const std::string &ref) const
{
    if (ref.empty() || ref[0] != '#')
        throw std::runtime_error(name_ + ".schema.json: $ref '" + ref + "': only references into the same schema (#/...)");
    try {
        return root_.at(Json::json_pointer(ref.substr(1)));
    } catch (const std::exception &) {
        throw std::runtime_error(name_ + ".schema.json: $ref '" + ref + "' does not resolve");
    }
}

bool Schema::validate(const Json &instance, const std::string &path, Problem *problem) const
{
    Failure f;
    if (check(root_, instance, path, 0, &f)) return true;
    if (problem) *problem = f.problem;
    return false;
}

namespace {

bool failed(Schema::Failure *f, const std::string &path, int depth, const std::string &what)
{
    if (f) {
        f->problem.path = path;
        f->problem.what = what;
        f->depth = depth;
        f->type_only = false;
        f->expected.clear();
    }
    return false;
}

} // namespace

// v (at `path`, `depth` below the instance) against schema s. The keywords are checked in a
// fixed order (type before values, required before members), so the first problem reported
// is the most basic one.
bool Schema::check(const Json &s, const Json &v, const std::string &path, int depth, Failure *f) const
{
    if (s.is_boolean()) return s.get<bool>() || failed(f, path, depth, "not allowed here");
    if (s.contains("$ref") && !check(resolve(s.at("$ref").get<std::string>()), v, path, depth, f)) return false;
    if (s.contains("type")) {
        const std::string t = s.at("type").get<std::string>();
        if (!has_type(v, t)) {
            failed(f, path, depth, std::string("expected ") + schema_type(t) + ", got " + value_type(v));
            if (f) {
                f->type_only = true;
                f->expected = schema_type(t);
            }
            return false;
        }
    }
    if (s.contains("enum")) {
        bool found = false;
        for (const Json &e : s.at("enum")) found = found || e == v;
        if (!found)
            return failed(f, path, depth,
                          v.is_string() ? "unknown value '" + v.get<std::string>() + "' (expected " +
                                              listed(s.at("enum"), " or ") + ")"
                                        : "expected one of " + listed(s.at("enum"), " or ") + ", got " + value_type(v));
    }
    if (s.contains("const") && !(s.at("const") == v)) return failed(f, path, depth, "must be " + s.at("const").dump());
    if (v.is_number()) {
        const double d = v.get<double>();
        if (s.contains("minimum") && !(d >= s.at("minimum").get<double>()))
            return failed(f, path, depth, num(d) + " is not >= " + num(s.at("minimum").get<double>()));
        if (s.contains("exclusiveMinimum") && !(d > s.at("exclusiveMinimum").get<double>()))
            return failed(f, path, depth, num(d) + " is not > " + num(s.at("exclusiveMinimum").get<double>()));
        if (s.contains("maximum") && !(d <= s.at("maximum").get<double>()))
            return failed(f, path, depth, num(d) + " is not <= " + num(s.at("maximum").get<double>()));
        if (s.contains("exclusiveMaximum") && !(d < s.at("exclusiveMaximum").get<double>()))
            return failed(f, path, depth, num(d) + " is not < " + num(s.at("exclusiveMaximum").get<double>()));
    }
    if (v.is_array()) {
        const bool lo = s.contains("minItems"), hi = s.contains("maxItems");
        const size_t n = v.size(), min = lo ? s.at("minItems").get<size_t>() : 0,
                     max = hi ? s.at("maxItems").get<size_t>() : 0;
        if ((lo && n < min) || (hi && n > max)) {
            const std::string want = lo && hi ? (min == max ? std::to_string(min) : std::to_string(min) + " to " +
                                                                                    std::to_string(max))
                                     : lo     ? "at least " + std::to_string(min)
                                              : "at most " + std::to_string(max);
            return failed(f, path, depth, "expected " + want + " items, got " + std::to_string(n));
        }
        if (s.contains("items"))
            for (size_t i = 0; i < n; ++i)
                if (!check(s.at("items"), v[i], path + "[" + std::to_string(i) + "]", depth + 1, f)) return false;
    }
    if (v.is_object() && !check_object(s, v, path, depth, f)) return false;
    if (s.contains("not") && check(s.at("not"), v, path, depth, nullptr))
        return failed(f, path, depth, not_message(s.at("not")));
    if (s.contains("allOf"))
        for (const Json &sub : s.at("allOf"))
            if (!check(sub, v, path, depth, f)) return false;
    if (s.contains("anyOf") && !check_alternatives(s, "anyOf", v, path, depth, f)) return false;
    if (s.contains("oneOf") && !check_alternatives(s, "oneOf", v, path, depth, f)) return false;
    if (s.contains("if")) {
        const char *branch = check(s.at("if"), v, path, depth, nullptr) ? "then" : "else";
        if (s.contains(branch) && !check(s.at(branch), v, path, depth, f)) return false;
    }
    return true;
}

bool Schema::check_object(const Json &s, const Json &v, const std::string &path, int depth, Failure *f) const
{
    if (s.contains("required"))
        for (const Json &name : s.at("required"))
            if (!v.contains(name.get<std::string>()))
                return failed(f, path, depth, "missing required member '" + name.get<std::string>() + "'");
    if (s.contains("dependentRequired"))
        for (const auto &d : s.at("dependentRequired").items()) {
            if (!v.contains(d.key())) continue;
            for (const Json &need : d.value())
                if (!v.contains(need.get<std::string>()))
                    return failed(f, path, depth, d.key() + " needs " + need.get<std::string>());
        }
    const Json *props = s.contains("properties") ? &s.at("properties") : nullptr;
    const Json *extra = s.contains("additionalProperties") ? &s.at("additionalProperties") : nullptr;
    for (const auto &m : v.items()) {
        const std::string sub = path + "." + m.key();
        if (props && props->contains(m.key())) {
            if (!check(props->at(m.key()), m.value(), sub, depth + 1, f)) return false;
        } else if (extra && extra->is_boolean() && !extra->get<bool>()) {
            return failed(f, path, depth, "member '" + m.key() + "' is not allowed here");
        } else if (extra && !check(*extra, m.value(), sub, depth + 1, f)) {
            return false;
        }
    }
    return true;
}

// anyOf (at least one alternative) or oneOf (exactly one). When none fits, the problem
// reported is that of the alternative the instance was most likely meant to be: the one with
// most of its required members present, then the one that got furthest into the instance;
// when every alternative wants another JSON type here, the types they want.
bool Schema::check_alternatives(const Json &s, const char *key, const Json &v, const std::string &path, int depth,
                                Failure *f) const
{
    const Json &alts = s.at(key);
    const bool exactly_one = std::string(key) == "oneOf";
    size_t matched = 0;
    std::vector<Failure> fails(alts.size());
    for (size_t i = 0; i < alts.size(); ++i) {
        if (check(alts[i], v, path, depth, &fails[i])) {
            if (!exactly_one) return true;
            ++matched;
        }
    }
    if (matched == 1) return true;
    if (matched > 1)
        return failed(f, path, depth,
                      "fits " + std::to_string(matched) + " of the schema's alternatives (oneOf), not exactly one");
    if (!f) return false;
    bool all_type = true;
    std::vector<std::string> types;
    for (const Failure &fl : fails) {
        all_type = all_type && fl.type_only && fl.problem.path == path;
        bool seen = false;
        for (const std::string &t : types) seen = seen || t == fl.expected;
        if (!seen) types.push_back(fl.expected);
    }
    if (all_type) {
        std::string want;
        for (size_t i = 0; i < types.size(); ++i) want += (i ? (i + 1 == types.size() ? " or " : ", ") : "") + types[i];
        failed(f, path, depth, "expected " + want + ", got " + value_type(v));
        f->type_only = true;
        f->expected = want;
        return false;
    }
    size_t best = 0;
    for (size_t i = 1; i < alts.size(); ++i) {
        const size_t ri = required_present(alts[i], v), rb = required_present(alts[best], v);
        if (ri > rb || (ri == rb && fails[i].depth > fails[best].depth)) best = i;
    }
    *f = fails[best];
    return false;
}

} // namespace gj_json_schema
