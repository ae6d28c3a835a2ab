#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/data_folder.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"

namespace huecap {
namespace {

using nlohmann::json;

double number_in(const json& j, const char* key, const std::string& file, const std::string& where) {
    if (!j.contains(key) || !j[key].is_number()) throw ParseError(file, where, std::string("expected a number '") + key + "'");
    return j[key].get<double>();
}

MarkerColourClass parse_class(const json& j, const std::string& file, size_t i) {
    const std::string where = "classes[" + std::to_string(i) + "]";
    if (!j.is_object()) throw ParseError(file, where, "expected an object");
    MarkerColourClass c;
    if (!j.contains("name") || !j["name"].is_string()) throw ParseError(file, where, "expected a string 'name'");
    c.name = j["name"].get<std::string>();
    const bool dominant = j.contains("wavelength_nm"), complementary = j.contains("complementary_nm");
    if (dominant == complementary)
        throw ParseError(file, where, "expected exactly one of 'wavelength_nm' or 'complementary_nm' ([min, max])");
    const json& window = j[dominant ? "wavelength_nm" : "complementary_nm"];
    if (!window.is_array() || window.size() != 2 || !window[0].is_number() || !window[1].is_number())
        throw ParseError(file, where, "expected the wavelength window as [min_nm, max_nm]");
    c.min_nm = window[0].get<double>();
    c.max_nm = window[1].get<double>();
    c.complementary = complementary;
    c.min_purity = number_in(j, "min_purity", file, where);
    c.min_luminance = number_in(j, "min_luminance", file, where);
    const json& d = j.contains("display_srgb") ? j["display_srgb"] : json();
    if (!d.is_array() || d.size() != 3) throw ParseError(file, where, "expected 'display_srgb' as [r, g, b] in 0..255");
    for (int k = 0; k < 3; ++k) {
        if (!d[k].is_number_integer() || d[k].get<int>() < 0 || d[k].get<int>() > 255)
            throw ParseError(file, where, "expected 'display_srgb' as [r, g, b] in 0..255");
        c.display_srgb[k] = static_cast<std::uint8_t>(d[k].get<int>());
    }
    return c;
}

}  // namespace

int MarkerColourSet::index_of(const std::string& name) const {
    for (size_t i = 0; i < classes.size(); ++i)
        if (classes[i].name == name) return static_cast<int>(i);
    return -1;
}

MarkerColourSet parse_marker_colours(const std::string& text, const std::string& file) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        throw ParseError(file, at_byte(static_cast<long long>(e.byte)), "malformed JSON");
    } catch (const json::exception& e) {  // a number beyond double range (1e400)
        throw ParseError(file, "", std::string("malformed JSON: ") + e.what());
    }
    // Not json::value(): it throws type_error for a member that is there but not a string.
    if (!j.is_object() || !j.contains("format") || j["format"] != "huecap-marker-colours")
        throw ParseError(file, "", "expected an object with \"format\": \"huecap-marker-colours\"");
    if (!j.contains("version") || !j["version"].is_number_integer() || j["version"] != 1)
        throw ParseError(file, "", "expected \"version\": 1");
    MarkerColourSet set;
    if (j.contains("colour_model")) {
        const json& m = j["colour_model"];
        const auto name = [&](const char* key) {
            if (!m.is_object()) throw ParseError(file, "colour_model", "expected an object");
            if (!m.contains(key)) return std::string("srgb");
            if (!m[key].is_string()) throw ParseError(file, std::string("colour_model.") + key, "expected a string");
            return m[key].get<std::string>();
        };
        try {
            set.model.primaries = primaries_by_name(name("primaries"));
            set.model.transfer = transfer_by_name(name("transfer"));
        } catch (const ParseError&) {
            throw;
        } catch (const Error& e) {
            throw ParseError(file, "colour_model", e.what());
        }
    }
    if (!j.contains("classes") || !j["classes"].is_array()) throw ParseError(file, "", "expected an array 'classes'");
    for (size_t i = 0; i < j["classes"].size(); ++i) set.classes.push_back(parse_class(j["classes"][i], file, i));
    try {
        validate_marker_colours(set.classes);
    } catch (const ParseError&) {
        throw;
    } catch (const Error& e) {
        throw ParseError(file, "classes", e.what());
    }
    return set;
}

MarkerColourSet load_marker_colours(const std::filesystem::path& file) {
    return parse_marker_colours(read_file(file), file.string());
}

std::filesystem::path default_marker_colours_path() {
    return skeletons_dir() / "marker_colours.json";
}

MarkerColourSet default_marker_colours() { return load_marker_colours(default_marker_colours_path()); }

}  // namespace huecap
