#pragma once
// Reading the skeletons/*.json documents with errors that name the file and the field, so a
// user writing their own template or marker set sees what to fix.
#include <Eigen/Core>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "huecap/error.hpp"

namespace huecap::json_fields {

using nlohmann::json;

// Deeper than huecap's documents ever nest (they need four levels). The error messages below
// print values with json::dump(), which recurses: a document nested 300000 deep would
// overflow the stack there, so it is refused before parsing. (Not with a parser callback:
// nlohmann's callback parser rescans an object's members after each one, quadratic in them.)
inline constexpr int kMaxDepth = 64;

// The deepest nesting of [ and { outside strings.
inline int nesting_depth(const std::string& text) {
    int depth = 0, deepest = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return deepest;
}

inline json parse_document(const std::string& text, const std::string& source) {
    if (nesting_depth(text) > kMaxDepth)
        throw ParseError(source, "", "nested deeper than " + std::to_string(kMaxDepth) + " levels");
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        throw ParseError(source, at_byte(static_cast<long long>(e.byte)),
                         std::string("not valid JSON: ") + e.what());
    } catch (const json::exception& e) {  // a number beyond double range (1e400)
        throw ParseError(source, "", std::string("not valid JSON: ") + e.what());
    }
}

[[noreturn]] inline void fail(const std::string& source, const std::string& field,
                              const std::string& what) {
    throw ParseError(source, "field '" + field + "'", what);
}

inline std::string string_field(const json& j, const char* key, const std::string& source,
                                const std::string& path, bool required) {
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) {
        if (required) fail(source, path + key, "missing (expected a string)");
        return {};
    }
    if (!it->is_string()) fail(source, path + key, "expected a string, found " + it->dump());
    return it->get<std::string>();
}

inline double number(const json& j, const std::string& source, const std::string& field) {
    if (!j.is_number()) fail(source, field, "expected a number, found " + j.dump());
    return j.get<double>();
}

inline Eigen::Vector3d vector3(const json& j, const std::string& source, const std::string& field) {
    if (!j.is_array() || j.size() != 3)
        fail(source, field, "expected [x, y, z], found " + j.dump());
    return {number(j[0], source, field), number(j[1], source, field), number(j[2], source, field)};
}

// A marker name or a list of names (their mean).
inline std::vector<std::string> names(const json& j, const std::string& source,
                                      const std::string& field) {
    std::vector<std::string> out;
    if (j.is_string()) {
        out.push_back(j.get<std::string>());
    } else if (j.is_array() && !j.empty()) {
        for (const auto& e : j) {
            if (!e.is_string()) fail(source, field, "expected marker names, found " + e.dump());
            out.push_back(e.get<std::string>());
        }
    } else {
        fail(source, field, "expected a marker name or a list of names, found " + j.dump());
    }
    return out;
}

inline void check_format(const json& doc, const char* format, const std::string& source) {
    if (!doc.is_object()) throw ParseError(source, "", "expected a JSON object");
    const std::string f = string_field(doc, "format", source, "", true);
    if (f != format) fail(source, "format", "expected \"" + std::string(format) + "\", found \"" + f + "\"");
    const auto v = doc.find("version");
    if (v != doc.end() && (!v->is_number_integer() || *v != 1))  // get<int>() wraps 4294967297 to 1
        fail(source, "version", "this huecap reads version 1, found " + v->dump());
}

}  // namespace huecap::json_fields
