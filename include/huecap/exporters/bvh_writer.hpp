#pragma once
// BVH writer: hierarchy and motion, each joint's channel order honoured, root with six channels,
// End Sites; Y up facing +Z, so Blender's importer with its defaults shows the take upright.
#include <filesystem>
#include <string>

#include "huecap/clip.hpp"

namespace huecap {

enum class LengthUnit { Metre, Centimetre, Millimetre };
// "m", "cm", "mm" (or their long names, io/units.hpp); throws Error for any other unit.
LengthUnit parse_length_unit(const std::string& text);
double metres_to(LengthUnit unit);  // factor: 1, 100, 1000

struct BvhWriteOptions {
    LengthUnit units = LengthUnit::Metre;
};

// Written to a temporary file and renamed into place. Throws Error.
void write_bvh(const Clip& clip, const std::filesystem::path& path, const BvhWriteOptions& options = {});
std::string bvh_to_string(const Clip& clip, const BvhWriteOptions& options = {});

}  // namespace huecap
