// huecap render: PNG frames and/or an MP4 preview of a motion or marker take.
#include <cstdio>

#include "commands.hpp"
#include "huecap/error.hpp"
#include "huecap/import/animation.hpp"
#include "huecap/import/character.hpp"
#include "onto_options.hpp"
#include "huecap/io/read.hpp"
#include "huecap/io/size_text.hpp"
#include "huecap/render/frame_output.hpp"
#include "huecap/render/take_render.hpp"

namespace huecap::cli {

namespace {

struct RenderArgs {
    std::string input, frames, video, size = "1280x720";
    double fps = 0.0;
    int supersample = 1;
    render::TakeRenderOptions options;
    OntoOptions onto;
    bool sticks = false;
};

bool is_rig_file(const std::string& path) {
    const std::string ext = lower_extension(path);
    return ext == ".glb" || ext == ".gltf" || ext == ".fbx" || ext == ".dae" || ext == ".x" || ext == ".md5mesh";
}

// The character whose own skinned mesh is drawn: the --onto rig's, else the input's; null for
// bare skeletons (the stick figure).
std::shared_ptr<const Character> preview_character(const RenderArgs& a) {
    const std::string& file = a.onto.rig.empty() ? a.input : a.onto.rig;
    if (a.sticks || !is_rig_file(file)) return nullptr;
    auto character = std::make_shared<Character>(import_character(file));
    if (character->meshes.empty()) return nullptr;
    return character;
}

void run(RenderArgs& a) {
    if (a.frames.empty() && a.video.empty()) throw Error("render: give -o FOLDER for PNG frames and/or --video FILE.mp4");
    parse_whole_size(a.size, "--size", "1280x720 (at most 8192 each)", 8192, a.options.width, a.options.height);
    a.options.quality.supersample = a.supersample;
    std::unique_ptr<render::TakeRenderer> take;
    if (is_marker_file(a.input)) {
        if (!a.onto.rig.empty()) throw Error("render: --onto needs a motion, not a marker take");
        take = std::make_unique<render::TakeRenderer>(read_markers(a.input), a.options);
    } else {
        const Clip motion = is_rig_file(a.input) ? import_animation(a.input) : read_motion(a.input);
        a.options.character = preview_character(a);
        if (a.options.character)
            std::printf("drawing %s's skinned mesh (%d vertices)\n",
                        std::filesystem::path(a.onto.rig.empty() ? a.input : a.onto.rig).filename().c_str(),
                        a.options.character->vertex_count());
        take = std::make_unique<render::TakeRenderer>(apply_onto(motion, a.onto), a.options);
    }
    const double fps = a.fps > 0 ? a.fps : (take->rate() > 0 ? take->rate() / std::max(1, a.options.every) : 30.0);
    std::unique_ptr<render::VideoFileWriter> video;
    if (!a.video.empty()) video = std::make_unique<render::VideoFileWriter>(a.video, a.options.width, a.options.height, render::VideoOptions{fps, 18, "veryfast"});
    if (!a.frames.empty()) std::filesystem::create_directories(a.frames);
    const int n = take->frame_count();
    for (int i = 0; i < n; ++i) {
        const cv::Mat image = take->render(i);
        if (!a.frames.empty())
            render::write_image(image, std::filesystem::path(a.frames) / render::numbered_name("frame_", take->source_frame(i) + 1, 6, ".png"));
        if (video) video->write(image);
        const int width = 30, filled = width * (i + 1) / n;
        std::fprintf(stderr, "\rrender: [%s%s] %d/%d frames", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), i + 1, n);
    }
    std::fprintf(stderr, "\n");
    if (video) video->close();
    std::printf("rendered %d frames at %dx%d%s%s\n", n, a.options.width, a.options.height,
                a.frames.empty() ? "" : (" to " + a.frames).c_str(), a.video.empty() ? "" : (", video " + a.video).c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto a = std::make_shared<RenderArgs>();
    CLI::App* cmd = app.add_subcommand(
        "render",
        "Renders a motion (.bvh, .glb/.gltf, .fbx, .dae, builtin:walk) or a marker take (.trc, .c3d, .csv) to\n"
        "PNG frames and/or an H.264 MP4 (yuv420p): body, coloured markers, floor grid, trails, overlay.\n"
        "A character file with a skinned mesh (the input or the --onto rig) is drawn as that mesh, deformed\n"
        "by linear blend skinning; bare skeletons as a stick figure.\n"
        "Example: huecap render take.bvh --video preview.mp4 --size 1280x720 --trails l_ankle,r_ankle --angles l_knee_flexion");
    cmd->add_option("input", a->input, "motion or marker file")->required();
    cmd->add_option("-o,--frames", a->frames, "folder for numbered PNG frames");
    cmd->add_option("--video", a->video, "MP4 file to write");
    cmd->add_option("--size", a->size, "image size WIDTHxHEIGHT")->capture_default_str();
    cmd->add_option("--fps", a->fps, "video frame rate (default: the take's rate / --every)");
    cmd->add_option("--every", a->options.every, "render every K-th frame")->capture_default_str()->check(CLI::PositiveNumber);
    cmd->add_option("--first", a->options.first, "first frame (0-based)")->capture_default_str();
    cmd->add_option("--last", a->options.last, "last frame (0-based, -1 = end)")->capture_default_str();
    cmd->add_option("--azimuth", a->options.view.azimuth_deg, "camera azimuth, degrees")->capture_default_str();
    cmd->add_option("--elevation", a->options.view.elevation_deg, "camera elevation, degrees")->capture_default_str();
    cmd->add_option("--distance", a->options.view.distance, "camera distance, metres (0 frames the take)")->capture_default_str();
    cmd->add_flag("--follow", a->options.follow_root, "camera follows the root instead of framing the whole take");
    cmd->add_option("--trails", a->options.trail_joints, "joints or markers to draw trails of")->delimiter(',');
    cmd->add_option("--trail-seconds", a->options.trail_seconds, "trail length, seconds")->capture_default_str();
    cmd->add_option("--angles", a->options.angles, "bend angles shown in the overlay (l_knee_flexion,...)")->delimiter(',');
    cmd->add_flag("!--no-overlay", a->options.overlay, "no frame/time text");
    add_onto_options(*cmd, a->onto);
    cmd->add_flag("--sticks", a->sticks, "draw the stick figure even when the character has a mesh");
    cmd->add_option("--supersample", a->supersample, "N x N samples per pixel on top of 4x MSAA")->capture_default_str()->check(CLI::Range(1, 4));
    cmd->callback([a] { run(*a); });
}

}  // namespace huecap::cli
