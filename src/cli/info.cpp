// huecap info FILE: what a marker or motion file holds, as text or as one JSON object.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/io/units.hpp"
#include "input_options.hpp"

namespace huecap::cli {

namespace {

using nlohmann::ordered_json;

std::string upper(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return s;
}

ordered_json describe_markers(const std::string& path, const MarkerSequence& m) {
    ordered_json j;
    j["file"] = path;
    j["format"] = m.source_format;
    j["frames"] = m.frame_count();
    j["rate"] = m.rate;
    j["duration"] = m.duration();
    j["first_frame"] = m.first_frame;
    j["markers"] = m.marker_count();
    j["units"] = m.source_units;
    j["up_axis"] = m.source_up_axis;
    j["marker_names"] = m.names;
    ordered_json missing = ordered_json::object();
    long total = 0;
    for (int i = 0; i < m.marker_count(); ++i) {
        const int n = m.missing_count(i);
        missing[m.names[i]] = n;
        total += n;
    }
    j["missing_samples"] = total;
    j["missing_per_marker"] = missing;
    return j;
}

ordered_json describe_motion(const std::string& path, const MotionSummary& c, const InputOptions& options) {
    ordered_json j;
    j["file"] = path;
    const bool bvh = lower_extension(path) == ".bvh";
    j["format"] = is_assimp_file(path) ? lower_extension(path).substr(1)
                  : bvh                ? "bvh"
                                       : "builtin";  // read_motion("builtin:walk")
    j["frames"] = c.frames;
    j["rate"] = c.rate;
    j["duration"] = c.duration();
    j["first_frame"] = c.first_frame;
    j["joints"] = c.skeleton.joint_count();
    const std::string units = bvh ? options.motion_units() : "m";  // only BVH names no unit
    j["units"] = units.empty() ? "unspecified" : units;
    j["up_axis"] = "Y";
    const double height = c.skeleton.rest_height();
    j["rest_height"] = height;  // in metres as read (file units x scale)
    const std::string_view guess = guess_body_unit(height);
    if (units.empty()) j["units_guess"] = guess.empty() ? ordered_json() : ordered_json(std::string(guess));
    int end_sites = 0, channels = 0;
    std::map<std::string, int> orders;
    ordered_json names = ordered_json::array();
    for (const Joint& joint : c.skeleton.joints) {
        end_sites += joint.end_site ? 1 : 0;
        channels += static_cast<int>(joint.channels.size());
        int rotations = 0;
        for (Channel ch : joint.channels) rotations += is_rotation(ch) ? 1 : 0;
        if (rotations == 3) ++orders[order_name(joint.rotation_order())];
        names.push_back(joint.name);
    }
    j["end_sites"] = end_sites;
    j["channels"] = channels;
    j["rotation_orders"] = orders;
    j["root"] = c.skeleton.joints.front().name;
    j["translating_joints"] = c.translating_joints;  // position channels that vary
    j["joint_names"] = names;
    return j;
}

void print_markers(const ordered_json& j) {
    std::printf("file       %s\n", j["file"].get<std::string>().c_str());
    std::printf("format     %s marker file\n", upper(j["format"].get<std::string>()).c_str());
    std::printf("frames     %d (first frame %d)\n", j["frames"].get<int>(), j["first_frame"].get<int>());
    std::printf("rate       %g Hz\n", j["rate"].get<double>());
    std::printf("duration   %.3f s\n", j["duration"].get<double>());
    std::printf("units      %s in the file (read as metres)\n", j["units"].get<std::string>().c_str());
    std::printf("up axis    %s in the file (read as Y up)\n", j["up_axis"].get<std::string>().c_str());
    const long samples = static_cast<long>(j["frames"].get<int>()) * j["markers"].get<int>();
    std::printf("markers    %d, missing %ld of %ld samples (%.1f%%)\n", j["markers"].get<int>(),
                j["missing_samples"].get<long>(), samples,
                samples ? 100.0 * j["missing_samples"].get<long>() / samples : 0.0);
    std::printf("\n  %-24s %8s\n", "marker", "missing");
    for (const auto& [name, count] : j["missing_per_marker"].items())
        std::printf("  %-24s %8d\n", name.c_str(), count.get<int>());
}

void print_motion(const ordered_json& j, const MotionSummary& c) {
    std::printf("file       %s\n", j["file"].get<std::string>().c_str());
    std::printf("format     %s motion file\n", upper(j["format"].get<std::string>()).c_str());
    std::printf("frames     %d (first frame %d)\n", j["frames"].get<int>(), j["first_frame"].get<int>());
    std::printf("rate       %g Hz\n", j["rate"].get<double>());
    std::printf("duration   %.3f s\n", j["duration"].get<double>());
    const double height = j["rest_height"].get<double>();
    if (j["units"] == "unspecified") {
        std::printf("units      unspecified (BVH names none); lengths read as metres\n");
        const auto& guess = j["units_guess"];
        if (guess.is_string() && guess != "m")
            std::printf("           the rest pose spans %.4g units: looks like %s (--input-units %s gives %.2f m)\n",
                        height, guess.get<std::string>().c_str(), guess.get<std::string>().c_str(),
                        height * *metres_per_unit(guess.get<std::string>()));
    } else {
        std::printf("units      %s (rest pose spans %.3f m)\n", j["units"].get<std::string>().c_str(), height);
    }
    std::printf("up axis    Y\n");
    std::printf("joints     %d (root %s), %d End Sites, %d channels\n", j["joints"].get<int>(),
                j["root"].get<std::string>().c_str(), j["end_sites"].get<int>(), j["channels"].get<int>());
    std::string moving;
    for (const auto& name : j["translating_joints"]) moving += (moving.empty() ? "" : ", ") + name.get<std::string>();
    std::printf("translate  %s\n", moving.empty() ? "none (every position channel holds one value: an offset)"
                                                  : (moving + " (position channels that vary)").c_str());
    std::printf("\n  %-24s %s\n", "joint", "channels");
    for (const Joint& joint : c.skeleton.joints) {
        int depth = 0;
        for (int p = joint.parent; p != kNoParent; p = c.skeleton.joints[p].parent) ++depth;
        std::string line(static_cast<std::size_t>(depth), ' ');
        line += joint.name;
        std::string channels;
        for (Channel ch : joint.channels) channels += std::string(channels.empty() ? "" : " ") + channel_name(ch);
        std::printf("  %-24s %s%s\n", line.c_str(), channels.c_str(), joint.end_site ? "  (End Site)" : "");
    }
}

struct InfoArgs {
    std::string file;
    bool json = false;
    InputOptions input;
};

}  // namespace

void add_info_command(CLI::App& app) {
    auto args = std::make_shared<InfoArgs>();
    CLI::App* cmd = app.add_subcommand(
        "info", "Summarise a marker file (C3D, TRC, CSV) or a motion file (BVH): format, frames, rate,\n"
                "duration, first frame, markers or joints, units, up axis, missing samples per marker.");
    cmd->add_option("FILE", args->file, "The file to describe")->required();
    cmd->add_flag("--json", args->json,
                  "Print one JSON object (keys format, frames, rate, duration, first_frame, units,\n"
                  "up_axis and markers + missing_per_marker, or joints + joint_names)");
    add_input_options(*cmd, args->input);
    cmd->callback([args] {
        const LoadedInput in = load_input(args->file, args->input, /*poses=*/false);
        ordered_json j = in.is_markers ? describe_markers(args->file, in.markers)
                                       : describe_motion(args->file, in.motion, args->input);
        j["warnings"] = in.warnings;
        if (args->json) {
            std::cout << j.dump(2, ' ', false, ordered_json::error_handler_t::replace) << "\n";
            return;
        }
        if (in.is_markers) print_markers(j);
        else print_motion(j, in.motion);
        for (const std::string& w : in.warnings) std::printf("note: %s\n", w.c_str());
    });
}

}  // namespace huecap::cli
