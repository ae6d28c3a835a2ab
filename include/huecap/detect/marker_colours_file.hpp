#pragma once
// skeletons/marker_colours.json: the marker colour classes and the colour model they are judged
// in. The renderer paints markers with each class's display colour; the detector finds them.
#include <filesystem>
#include <string>
#include <vector>

#include "huecap/colour/marker_colour_class.hpp"

namespace huecap {

struct MarkerColourSet {
    ColourModel model;
    std::vector<MarkerColourClass> classes;

    int index_of(const std::string& name) const;  // -1 when absent
};

// Throws huecap::ParseError (file and what was expected) on malformed input.
MarkerColourSet parse_marker_colours(const std::string& json_text, const std::string& file_name = "<marker colours>");
MarkerColourSet load_marker_colours(const std::filesystem::path& file);
// $HUECAP_SKELETONS/marker_colours.json, else the source tree's skeletons/marker_colours.json.
std::filesystem::path default_marker_colours_path();
MarkerColourSet default_marker_colours();

}  // namespace huecap
