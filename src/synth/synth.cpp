#include "huecap/synth/synth.hpp"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/render/body_scene.hpp"
#include "huecap/render/frame_output.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "huecap/synth/visibility.hpp"
#include "sensor_noise.hpp"

namespace huecap::synth {

namespace fs = std::filesystem;
using namespace render;  // synthetic takes are drawn with the renderer's scenes and cameras

namespace {

Eigen::Vector3d horizontal(const Eigen::Vector3d& v) { return {v.x(), 0.0, v.z()}; }

// A clip with only the chosen frames, at the output rate.
Clip pick_frames(const Clip& clip, const std::vector<int>& frames, double rate) {
    Clip out;
    out.skeleton = clip.skeleton;
    out.rate = rate;
    out.first_frame = 1;
    out.resize(static_cast<int>(frames.size()));
    for (std::size_t i = 0; i < frames.size(); ++i)
        for (int j = 0; j < clip.joint_count(); ++j) {
            out.translation(static_cast<int>(i), j) = clip.translation(frames[i], j);
            out.rotation(static_cast<int>(i), j) = clip.rotation(frames[i], j);
        }
    return out;
}

void scale_clip(Clip& clip, double s) {
    for (auto& j : clip.skeleton.joints) {
        j.offset *= s;
        if (j.end_site) *j.end_site *= s;
    }
    for (auto& t : clip.translations) t *= s;
}

bool is_paper15(const Skeleton& s) {
    const Skeleton p = [] {
        SkeletonTemplate t = find_skeleton_template("paper15");
        return t.skeleton;
    }();
    if (s.joint_count() != p.joint_count()) return false;
    for (int j = 0; j < s.joint_count(); ++j)
        if (s.joints[j].name != p.joints[j].name) return false;
    return true;
}

Camera camera_of(const StereoRig& rig, StereoSide side) {
    const CameraView v = rig.camera_view(side);
    for (double d : v.distortion)
        if (d != 0.0) throw Error("synth: the rig's cameras have lens distortion; huecap synth draws undistorted cameras only");
    Camera c;
    c.width = v.width;
    c.height = v.height;
    c.fx = v.K(0, 0);
    c.fy = v.K(1, 1);
    c.cx = v.K(0, 2);
    c.cy = v.K(1, 2);
    c.world_to_camera = v.world_to_camera;
    c.near_plane = 0.1;
    c.far_plane = 200.0;
    return c;
}

}  // namespace

SynthPlan plan_synth(const Clip& source, const SynthOptions& options) {
    if (source.frame_count() == 0) throw Error("synth: the motion has no frames");
    if (!(options.rate > 0)) throw Error("synth: the frame rate must be positive");
    SynthPlan plan;
    plan.motion = source;
    if (!is_paper15(source.skeleton)) {
        // The rest pose's height, or the first frame's where that stands taller: a rig whose
        // rest pose is not upright (Bandai-Namco's lies along x) would be scaled to a giant.
        double h = source.skeleton.rest_height();
        double lo = 1e300, hi = -1e300;
        for (const Eigen::Vector3d& p : world_positions(source, 0)) {
            lo = std::min(lo, p.y());
            hi = std::max(hi, p.y());
        }
        if (hi > lo) h = std::max(h, hi - lo);
        if (!(h > 0)) throw Error("synth: the motion's skeleton has no height");
        scale_clip(plan.motion, options.body_height / h);
    }
    // Markers: the paper15 set's (non-optional) markers on the joints playing their roles.
    const SkeletonTemplate roles = template_from_skeleton(plan.motion.skeleton, "motion");
    const MarkerSet set = find_marker_set(options.marker_set);
    for (const auto& m : set.markers) {
        if (m.optional) continue;
        int joint = -1;
        for (int r = 0; r < kRoleCount; ++r)
            if (m.joint.empty() ? m.name == role_name(static_cast<Role>(r)) : m.joint == role_name(static_cast<Role>(r)))
                joint = roles.roles[r];
        if (joint < 0) joint = plan.motion.skeleton.find(m.name);
        if (joint < 0) throw Error("synth: no joint of the motion carries the " + set.name + " marker '" + m.name + "'");
        plan.truth.names.push_back(m.name);
        plan.marker_joint.push_back(joint);
    }
    // Output frames.
    const double source_rate = source.rate > 0 ? source.rate : options.rate;
    const int step = std::max(1, static_cast<int>(std::lround(source_rate / options.rate)));
    int last = source.frame_count() - 1;
    if (options.max_seconds > 0)
        last = std::min(last, static_cast<int>(std::floor(options.max_seconds * source_rate)));
    for (int f = 0; f <= last; f += step) plan.source_frames.push_back(f);

    // Rig and placement.
    plan.rig = options.rig;
    if (options.place_rig)
        plan.rig.pose = RigPose::looking_at(Eigen::Vector3d(0, options.camera_height, 0),
                                            Eigen::Vector3d(0, 0.9, -options.distance));
    if (options.place_actor) {
        const Eigen::Vector3d eye = plan.rig.pose.translation;
        Eigen::Vector3d forward = horizontal(plan.rig.pose.rotation.col(2));
        if (forward.norm() < 1e-6) throw Error("synth: the rig looks straight down");
        forward.normalize();
        const Eigen::Vector3d centre = horizontal(eye) + options.distance * forward;
        const Eigen::Vector3d a = horizontal(plan.motion.translation(plan.source_frames.front(), 0));
        const Eigen::Vector3d b = horizontal(plan.motion.translation(plan.source_frames.back(), 0));
        Eigen::Vector3d travel = b - a;
        if (travel.norm() < 0.3)  // in place: turn the actor's front instead
            travel = horizontal(plan.motion.rotation(plan.source_frames.front(), 0) * Eigen::Vector3d::UnitZ());
        travel.normalize();
        const Eigen::Vector3d want =
            Eigen::AngleAxisd(options.approach_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()) * -forward;
        const double yaw = std::atan2(travel.cross(want).y(), travel.dot(want));
        const Eigen::Quaterniond turn(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
        const Eigen::Vector3d middle = 0.5 * (a + b);
        for (int f = 0; f < plan.motion.frame_count(); ++f) {
            Eigen::Vector3d& t = plan.motion.translation(f, 0);
            t = turn * (t - middle) + centre;
            plan.motion.rotation(f, 0) = (turn * plan.motion.rotation(f, 0)).normalized();
        }
    }
    // Truth.
    plan.truth.rate = source_rate / step;
    plan.truth.first_frame = 1;
    plan.truth.source_format = "synth";
    plan.truth.source_units = "m";
    plan.truth.source_up_axis = "Y";
    plan.truth.resize(static_cast<int>(plan.source_frames.size()));
    for (std::size_t i = 0; i < plan.source_frames.size(); ++i) {
        const auto p = world_positions(plan.motion, plan.source_frames[i]);
        for (std::size_t m = 0; m < plan.marker_joint.size(); ++m)
            plan.truth.at(static_cast<int>(i), static_cast<int>(m)) = p[plan.marker_joint[m]].cast<float>();
    }
    return plan;
}

struct SynthRenderer::Extras {
    explicit Extras(double noise_sigma) : noise(noise_sigma) {}
    Camera left, right;
    detail::SensorNoise noise;
    std::vector<Colour> colours;
    std::vector<double> clearance;
    std::vector<Box> clutter;
};

SynthRenderer::SynthRenderer(const SynthPlan& plan, const SynthOptions& options)
    : plan_(plan), options_(options), renderer_(options.quality), extras_(std::make_unique<Extras>(options.noise_sigma)) {
    Extras& x = *extras_;
    x.left = camera_of(plan.rig, StereoSide::left);
    x.right = camera_of(plan.rig, StereoSide::right);
    x.colours = marker_display_colours(plan.truth.names, options.marker_set);
    x.clearance.assign(plan.motion.joint_count(), 0.0);
    for (int j : plan.marker_joint) x.clearance[j] = options.marker_radius;
    if (options.clutter) {
        std::mt19937 rng(options.seed);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const Eigen::Matrix3d r = plan.rig.pose.rotation;
        for (int i = 0; i < 40; ++i) {
            const double depth = options.distance + 3.0 + 5.0 * u(rng);
            Box b;
            Eigen::Vector3d p = plan.rig.pose.translation + depth * r.col(2) + (u(rng) - 0.5) * 0.8 * depth * r.col(0);
            b.half_size = Eigen::Vector3d(0.15 + 0.5 * u(rng), 0.15 + 0.6 * u(rng), 0.15 + 0.4 * u(rng));
            p.y() = b.half_size.y() + (u(rng) < 0.3 ? 1.2 * u(rng) : 0.0);
            b.pose = Eigen::Translation3d(p) * Eigen::AngleAxisd(u(rng) * M_PI, Eigen::Vector3d::UnitY());
            cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(180 * u(rng), 255 * 0.5 * u(rng), 255 * (0.3 + 0.6 * u(rng))));
            cv::Mat bgr;
            cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
            const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
            b.colour = Colour(c[2] / 255.f, c[1] / 255.f, c[0] / 255.f);
            x.clutter.push_back(b);
        }
    }
}

SynthRenderer::~SynthRenderer() = default;

SynthFrame SynthRenderer::render(int i, std::vector<MarkerVisibility>* left_visibility,
                                 std::vector<MarkerVisibility>* right_visibility) {
    const Extras& x = *extras_;
    std::vector<Eigen::Isometry3d> world;
    world_transforms(plan_.motion, plan_.source_frames.at(i), world);
    Scene scene;
    scene.background = Colour(0.80f, 0.80f, 0.79f);
    scene.ground.colour = Colour(0.52f, 0.52f, 0.51f);
    scene.ground.line_colour = Colour(0.45f, 0.45f, 0.45f);
    scene.ground.half_extent = 40.0;
    scene.lighting.towards_light = Eigen::Vector3d(-0.3, 1.0, 0.5).normalized();
    scene.lighting.directional = 0.55f;
    scene.lighting.sky_ambient = 0.6f;
    scene.lighting.ground_ambient = 0.35f;
    scene.lighting.specular = 0.0f;  // matte balls: no white highlight inside a marker
    BodyStyle style;
    style.joints = false;
    style.max_radius = 0.06;
    add_body(scene, plan_.motion.skeleton, world, style, x.clearance);
    std::vector<Eigen::Vector3d> centres;
    for (int j : plan_.marker_joint) centres.push_back(world[j].translation());
    add_markers(scene, centres, x.colours, options_.marker_radius);
    scene.boxes.insert(scene.boxes.end(), x.clutter.begin(), x.clutter.end());

    SynthFrame out;
    out.left = renderer_.render(scene, x.left, left_visibility);
    out.right = renderer_.render(scene, x.right, right_visibility);
    // A ball partly out of the frame is not wholly seen, though every pixel the image holds of
    // it shows (the renderer counts within the image only).
    for (auto [v, camera] : {std::pair{left_visibility, &x.left}, std::pair{right_visibility, &x.right}})
        if (v)
            for (std::size_t k = 0; k < v->size() && k < centres.size(); ++k)
                count_outside_image_as_hidden((*v)[k], ball_share_in_image(*camera, centres[k], options_.marker_radius));
    cv::RNG rng(options_.seed * 7919u + static_cast<unsigned>(i));
    for (cv::Mat* image : {&out.left, &out.right}) {
        if (options_.blur_sigma_px > 0) cv::GaussianBlur(*image, *image, cv::Size(), options_.blur_sigma_px);
        if (options_.noise_sigma > 0) x.noise.add(*image, rng);
    }
    return out;
}

Clip truth_clip(const SynthPlan& plan) { return pick_frames(plan.motion, plan.source_frames, plan.truth.rate); }

double mean_marker_depth_m(const SynthPlan& plan) {
    double sum = 0;
    long samples = 0;
    for (int f = 0; f < plan.truth.frame_count(); ++f)
        for (int m = 0; m < plan.truth.marker_count(); ++m, ++samples)
            sum += plan.rig.world_to_rig(plan.truth.at(f, m).cast<double>()).z();
    return samples ? sum / samples : 0.0;
}

SynthSummary write_synth_take(const SynthPlan& plan, const SynthOptions& options, const SynthOutput& output,
                              const fs::path& folder) {
    const auto start = std::chrono::steady_clock::now();
    fs::create_directories(folder);
    SynthRenderer renderer(plan, options);
    const int w = plan.rig.width(), h = plan.rig.height();
    std::unique_ptr<VideoFileWriter> left_video, right_video;
    if (output.video) {
        VideoOptions v{plan.truth.rate, output.crf, "veryfast"};
        left_video = std::make_unique<VideoFileWriter>(folder / "left.mp4", w, h, v);
        right_video = std::make_unique<VideoFileWriter>(folder / "right.mp4", w, h, v);
    } else {
        fs::create_directories(folder / "left");
        fs::create_directories(folder / "right");
    }
    std::ostringstream csv;
    csv << "frame,marker,left_visible,right_visible\n";
    SynthSummary summary;
    summary.frames = renderer.frame_count();
    std::vector<MarkerVisibility> lv, rv;
    for (int i = 0; i < renderer.frame_count(); ++i) {
        const SynthFrame frame = renderer.render(i, &lv, &rv);
        if (output.video) {
            left_video->write(frame.left);
            right_video->write(frame.right);
        } else {
            write_image(frame.left, folder / "left" / numbered_name("", i + 1, 6, ".png"));
            write_image(frame.right, folder / "right" / numbered_name("", i + 1, 6, ".png"));
        }
        summary.visibility.add_frame(lv, rv);
        for (int m = 0; m < plan.truth.marker_count(); ++m) {
            char line[160];
            std::snprintf(line, sizeof line, "%d,%s,%.4f,%.4f\n", plan.truth.first_frame + i,
                          plan.truth.names[m].c_str(), lv[m].fraction(), rv[m].fraction());
            csv << line;
        }
        if (output.progress) output.progress(i + 1, renderer.frame_count());
    }
    if (output.video) {
        left_video->close();
        right_video->close();
    }
    save_rig(plan.rig, folder / "rig.json");
    write_trc(plan.truth, folder / "truth_markers.trc");
    write_bvh(truth_clip(plan), folder / "truth.bvh");
    write_file_atomically(folder / "truth_visibility.csv", csv.str());
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary.mean_depth_m = mean_marker_depth_m(plan);
    summary.visible_fraction = summary.visibility.share_seen_by_both(0.9);
    return summary;
}

}  // namespace huecap::synth
