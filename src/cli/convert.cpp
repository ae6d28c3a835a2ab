// huecap convert IN OUT: between marker files (C3D, TRC, CSV) and from motion files (BVH) to
// BVH, glTF/GLB, FBX and joint-position CSV, chosen by the extensions (write_motion).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/motion_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/io/units.hpp"
#include "input_options.hpp"
#include "onto_options.hpp"
#include "rig_character.hpp"

namespace huecap::cli {

namespace {

struct ConvertArgs {
    std::string in, out;
    std::string units;  // BVH output
    std::string mesh;   // glTF output
    InputOptions input;
    OntoOptions onto;
};

void convert_markers(const ConvertArgs& a, const MarkerSequence& markers) {
    const std::string ext = lower_extension(a.out);
    if (ext == ".bvh" || ext == ".gltf" || ext == ".glb")
        throw Error(a.in + " holds markers, not a skeleton animation: run `huecap solve` to fit a skeleton to them, "
                           "then write " + ext + " from its result");
    if (ext != ".trc" && ext != ".csv" && ext != ".c3d")
        throw Error(a.out + ": markers are written as .trc, .csv or .c3d");
    if (!a.units.empty()) throw Error("--units applies to BVH output");
    if (!a.mesh.empty()) throw Error("--mesh applies to glTF/GLB output");
    if (!a.onto.rig.empty()) throw Error("--onto retargets a motion; markers become one through `huecap solve --onto`");
    write_markers(markers, a.out);
    std::printf("wrote %s: %d markers, %d frames at %g Hz\n", a.out.c_str(), markers.marker_count(),
                markers.frame_count(), markers.rate);
}

void convert_motion(const ConvertArgs& a, const Clip& clip) {
    const std::string ext = lower_extension(a.out);
    if (!a.units.empty() && ext != ".bvh") throw Error("--units applies to BVH output");
    if (!a.mesh.empty() && ext != ".gltf" && ext != ".glb") throw Error("--mesh applies to glTF/GLB output");
    if (a.input.motion_units().empty() && !is_assimp_file(a.in)) {  // assimp inputs carry their units
        const std::string_view guess = guess_body_unit(clip.skeleton.rest_height());
        if (!guess.empty() && guess != "m")
            std::fprintf(stderr,
                         "huecap: note: %s names no unit and its rest pose spans %.4g units; read as metres. "
                         "If they are %s, pass --input-units %s\n",
                         a.in.c_str(), clip.skeleton.rest_height(), std::string(guess).c_str(),
                         std::string(guess).c_str());
    }
    if (ext == ".trc" || ext == ".c3d")
        throw Error(a.in + " is a skeleton animation, not markers: write its world joint positions as .csv, "
                           "or the animation as .bvh, .gltf, .glb or .fbx");
    check_motion_path(a.out);
    MotionWriteOptions o;
    if (!a.units.empty()) o.bvh.units = parse_length_unit(a.units);
    const auto character = a.mesh.empty() ? rig_character_mesh(a.onto.rig) : std::nullopt;  // --onto rig's mesh
    o.character = character ? &*character : nullptr;
    if (!a.mesh.empty()) {
        o.gltf.mesh_style = parse_body_mesh_style(a.mesh);
        o.gltf.mesh = o.gltf.mesh_style != BodyMeshStyle::None;
    }
    write_motion(clip, a.out, o);
    std::printf("wrote %s: %d joints, %d frames at %g Hz\n", a.out.c_str(), clip.joint_count(), clip.frame_count(),
                clip.rate);
}

}  // namespace

void add_convert_command(CLI::App& app) {
    auto args = std::make_shared<ConvertArgs>();
    CLI::App* cmd = app.add_subcommand(
        "convert",
        "Convert by extension. Markers: .c3d/.trc/.csv -> .trc/.csv/.c3d. Motion: .bvh ->\n"
        ".bvh/.gltf/.glb/.fbx/.csv (world joint positions). Markers become motion only through\n"
        "`huecap solve`. The output is written under a temporary name and renamed at the end.");
    cmd->add_option("IN", args->in, "Input file")->required();
    cmd->add_option("OUT", args->out, "Output file (its extension picks the format)")->required();
    cmd->add_option("--units", args->units, "BVH output: length unit of the written file (default m)")
        ->check(CLI::IsMember({"m", "cm", "mm"}));
    cmd->add_option("--mesh", args->mesh, "glTF/GLB output: body mesh around the bones (default capsule)")
        ->check(CLI::IsMember({"box", "capsule", "none"}));
    add_input_options(*cmd, args->input);
    add_onto_options(*cmd, args->onto);
    cmd->callback([args] {
        const LoadedInput in = load_input(args->in, args->input);
        for (const std::string& w : in.warnings) std::fprintf(stderr, "huecap: note: %s\n", w.c_str());
        if (in.is_markers) convert_markers(*args, in.markers);
        else convert_motion(*args, apply_onto(in.clip, args->onto));
    });
}

}  // namespace huecap::cli
