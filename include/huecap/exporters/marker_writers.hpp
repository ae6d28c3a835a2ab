#pragma once
// Marker writers: TRC (OpenSim), CSV (huecap's documented plain format) and C3D.
// All write to a temporary file and rename into place; missing samples stay missing.
#include <filesystem>

#include "huecap/clip.hpp"
#include "huecap/marker_sequence.hpp"

namespace huecap {

void write_trc(const MarkerSequence& markers, const std::filesystem::path& path);
// CSV: header "frame,time,NAME_x,NAME_y,NAME_z,..." in metres, empty cells for missing.
void write_markers_csv(const MarkerSequence& markers, const std::filesystem::path& path);
void write_c3d(const MarkerSequence& markers, const std::filesystem::path& path);
// By extension: .trc, .csv, .c3d.
void write_markers(const MarkerSequence& markers, const std::filesystem::path& path);

// World joint positions per frame: "frame,time,JOINT_x,JOINT_y,JOINT_z,...", metres.
void write_joints_csv(const Clip& clip, const std::filesystem::path& path);

}  // namespace huecap
