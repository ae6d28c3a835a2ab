#include "onto_options.hpp"

#include <cstdio>

#include "huecap/error.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/import/onto.hpp"

namespace huecap::cli {

void add_onto_options(CLI::App& command, OntoOptions& o) {
    auto* onto = command.add_option("--onto", o.rig,
                                    "Retarget the motion onto this rig (FBX, DAE, glTF/GLB, X, MD5, BVH): joints\n"
                                    "paired by name maps (skeletons/maps), rotations relative to each rest pose,\n"
                                    "root translation scaled by leg length, unpaired joints at rest")
                     ->check(CLI::ExistingFile)
                     ->each([](const std::string& rig) {
                         // Asked while parsing, before anything runs: in the huecap front an FBX,
                         // Collada... rig hands the command to huecap-import (src/import/assimp_handoff.cpp).
                         (void)is_assimp_file(rig);
                     });
    command
        .add_option("--map", o.map,
                    "With --onto: a joint name map (JSON: a naming scheme, or {\"pairs\": {source: target}};\n"
                    "see skeletons/maps/README.md)")
        ->check(CLI::ExistingFile)
        ->needs(onto);
}

Clip apply_onto(const Clip& motion, const OntoOptions& o, bool quiet) {
    if (o.rig.empty()) return motion;
    RetargetReport report;
    Clip out = retarget_onto(motion, o.rig, o.map.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.map),
                             &report);
    if (!quiet)
        std::printf("retargeted onto %s: %s -> %s names, %d of %d joints paired, leg-length scale %.4g%s\n",
                    o.rig.c_str(), report.source_scheme.c_str(), report.target_scheme.c_str(), report.mapped,
                    out.joint_count(), report.scale,
                    report.unmapped.empty() ? "" : (", " + std::to_string(report.unmapped.size()) + " at rest").c_str());
    return out;
}

}  // namespace huecap::cli
