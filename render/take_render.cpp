#include "huecap/render/take_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "huecap/error.hpp"
#include "huecap/render/body_scene.hpp"
#include "huecap/render/overlay.hpp"
#include "huecap/render/skinned_mesh.hpp"
#include "huecap/solve/bend_angles.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap::render {

struct TakeRenderer::Angles {
    BendAngles values;
    std::vector<int> shown;
};

TakeRenderer::TakeRenderer(const Clip& clip, const TakeRenderOptions& options)
    : clip_(clip), options_(options), renderer_(options.quality) {
    init();
}

TakeRenderer::TakeRenderer(const MarkerSequence& markers, const TakeRenderOptions& options)
    : markers_(markers), options_(options), renderer_(options.quality) {
    init();
}

TakeRenderer::~TakeRenderer() = default;

double TakeRenderer::rate() const { return clip_ ? clip_->rate : markers_->rate; }

std::vector<Eigen::Vector3d> TakeRenderer::points(int frame) const {
    if (clip_) return world_positions(*clip_, frame);
    std::vector<Eigen::Vector3d> p;
    for (int m = 0; m < markers_->marker_count(); ++m) p.push_back(markers_->at(frame, m).cast<double>());
    return p;
}

void TakeRenderer::init() {
    const int n = clip_ ? clip_->frame_count() : markers_->frame_count();
    if (n == 0) throw Error("render: the take has no frames");
    const int last = options_.last < 0 ? n - 1 : std::min(options_.last, n - 1);
    if (options_.first < 0 || options_.first > last) throw Error("render: the frame range is empty");
    for (int f = options_.first; f <= last; f += std::max(1, options_.every)) frames_.push_back(f);

    std::vector<std::string> names;
    if (clip_)
        for (const auto& j : clip_->skeleton.joints) names.push_back(j.name);
    else
        names = markers_->names;
    for (const auto& t : options_.trail_joints) {
        int k = -1;
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == t) k = static_cast<int>(i);
        if (k < 0) throw Error("render: no joint or marker '" + t + "' for a trail");
        trails_.push_back(k);
    }
    if (options_.character && options_.character->meshes.empty()) options_.character.reset();
    if (options_.character && !clip_) throw Error("render: a character mesh needs a skeleton motion, not markers");
    if (options_.character) {
        character_joints_ = match_joints(options_.character->skeleton, clip_->skeleton);
        if (std::count(character_joints_.begin(), character_joints_.end(), -1) == static_cast<long>(character_joints_.size()))
            throw Error("render: no joint of the character's skeleton is in the motion (retarget it with --onto)");
    }
    point_colours_ = marker_display_colours(names, "paper15", Colour(0.35f, 0.37f, 0.42f));

    // Frame the whole take (or the first frame when following the root).
    std::vector<Eigen::Vector3d> all;
    const int stride = std::max(1, static_cast<int>(frames_.size()) / 60);
    for (std::size_t i = 0; i < frames_.size(); i += options_.follow_root ? frames_.size() : stride) {
        const auto p = points(frames_[i]);
        all.insert(all.end(), p.begin(), p.end());
        if (clip_) {  // end sites too: the top of the head, the toes, the hands
            std::vector<Eigen::Isometry3d> world;
            world_transforms(*clip_, frames_[i], world);
            for (int j = 0; j < clip_->joint_count(); ++j)
                if (clip_->skeleton.joints[j].end_site) all.push_back(world[j] * *clip_->skeleton.joints[j].end_site);
            if (options_.character) {  // the mesh reaches past the joints (the top of the head)
                Scene posed;
                add_skinned_character(posed, *options_.character,
                                      character_pose(options_.character->skeleton, character_joints_, world));
                for (const auto& mesh : posed.meshes) {
                    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
                    for (const auto& v : mesh.positions) {
                        lo = lo.cwiseMin(v);
                        hi = hi.cwiseMax(v);
                    }
                    if (lo.x() <= hi.x()) {
                        all.push_back(lo.cast<double>());
                        all.push_back(hi.cast<double>());
                    }
                }
            }
        }
    }
    if (options_.follow_root) framed_root_ = points(frames_[0])[0];
    all.push_back(Eigen::Vector3d(all.front().x(), 0.0, all.front().z()));  // keep the floor in view
    camera_ = frame_points(all, options_.view, options_.width, options_.height);
    // The floor reaches 30 m beyond the take every way (as far as around each frame's root).
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& q : all)
        if (q.allFinite()) {
            lo = lo.cwiseMin(q);
            hi = hi.cwiseMax(q);
        }
    ground_.centre = Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.0, 0.5 * (lo.z() + hi.z()));
    ground_.half_extent = 30.0 + 0.5 * std::max(hi.x() - lo.x(), hi.z() - lo.z());

    if (clip_ && !options_.angles.empty()) {
        angles_ = std::make_unique<Angles>();
        const SkeletonTemplate t = template_from_skeleton(clip_->skeleton, "take");
        angles_->values = compute_bend_angles(*clip_, t.roles);
        for (const auto& a : options_.angles) {
            const int k = angles_->values.find(a);
            if (k < 0) {
                std::string known;
                for (const auto& v : angles_->values.names) known += (known.empty() ? "" : ", ") + v;
                throw Error("render: no bend angle '" + a + "' (this take has: " + known + ")");
            }
            angles_->shown.push_back(k);
        }
    }
}

cv::Mat TakeRenderer::render(int i) {
    const int f = frames_.at(i);
    Scene scene;
    scene.background = options_.background;
    const auto p = points(f);
    Camera cam = options_.follow_root ? follow(camera_, framed_root_, p[0]) : camera_;
    scene.ground = ground_;
    if (options_.follow_root) scene.ground.centre = Eigen::Vector3d(p[0].x(), 0, p[0].z());
    if (clip_) {
        std::vector<Eigen::Isometry3d> world;
        world_transforms(*clip_, f, world);
        if (options_.character) {
            add_skinned_character(scene, *options_.character,
                                  character_pose(options_.character->skeleton, character_joints_, world));
        } else {
            BodyStyle style;
            style.max_radius_per_height = 0.017;  // thinner than the coloured joint balls
            add_body(scene, clip_->skeleton, world, style);
        }
        // Joints that carry a paper15 marker are shown in its colour.
        for (int j = 0; j < clip_->joint_count() && !options_.character; ++j)
            if (point_colours_[j] != Colour(0.35f, 0.37f, 0.42f))
                scene.spheres.push_back({p[j], 0.02 * clip_->skeleton.rest_height(), point_colours_[j], true});
    } else {
        double size = 0.02;
        add_markers(scene, p, point_colours_, size);
    }
    const int span = static_cast<int>(std::lround(options_.trail_seconds * rate()));
    for (std::size_t t = 0; t < trails_.size(); ++t) {
        Polyline line;
        line.colour = point_colours_[trails_[t]];
        line.radius = 0.006;
        for (int g = std::max(0, f - span); g <= f; ++g) line.points.push_back(points(g)[trails_[t]]);
        scene.trails.push_back(std::move(line));
    }
    cv::Mat image = renderer_.render(scene, cam);
    if (options_.overlay) {
        const int first = clip_ ? clip_->first_frame : markers_->first_frame;
        char text[128];
        std::vector<std::string> lines;
        std::snprintf(text, sizeof text, "frame %d   t = %.3f s", first + f, rate() > 0 ? f / rate() : 0.0);
        lines.push_back(text);
        if (angles_)
            for (int k : angles_->shown) {
                std::snprintf(text, sizeof text, "%s %.1f deg", angles_->values.names[k].c_str(), angles_->values.at(f, k));
                lines.push_back(text);
            }
        draw_overlay(image, lines);
    }
    return image;
}

}  // namespace huecap::render
