// Each shipped convention on generated takes: markers placed on a known skeleton (rigid with the
// segment of the joint they define, at a seeded offset), renamed into other spellings of that
// convention, subsets removed. The set must be chosen without being named, solve what the
// markers still define, and say which joints it could not pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <set>

#include "huecap/error.hpp"
#include "huecap/solve/marker_set_choice.hpp"
#include "huecap/solve/solve.hpp"
#include "synthetic_take.hpp"

using namespace huecap;

namespace {

// Markers of `set` on a moving body skeleton: each rides its joint's segment at an offset of up
// to 3 cm per axis, seeded by its index.
MarkerSequence place_markers(const MarkerSet& set, const Clip& clip, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.03, 0.03);
    MarkerSequence m;
    m.rate = clip.rate;
    m.first_frame = clip.first_frame;
    std::vector<int> joint;
    std::vector<Eigen::Vector3d> offset;
    for (const auto& d : set.markers) {
        const int j = clip.skeleton.find(d.joint);
        if (j < 0) continue;
        m.names.push_back(d.name);
        joint.push_back(j);
        offset.emplace_back(u(rng), u(rng), u(rng));
    }
    m.resize(clip.frame_count());
    std::vector<Eigen::Isometry3d> world;
    for (int f = 0; f < clip.frame_count(); ++f) {
        world_transforms(clip, f, world);
        for (int k = 0; k < m.marker_count(); ++k) m.at(f, k) = (world[joint[k]] * offset[k]).cast<float>();
    }
    m.source_format = "capture", m.source_units = "m", m.source_up_axis = "Y";
    return m;
}

// Another spelling of a set's marker name: the side letter moved to a suffix, words spaced, a
// subject prefix, lower case; which one by `style`.
std::string respelled(const std::string& name, int style) {
    std::string side, base = name;
    if (name.size() > 2 && (name[0] == 'L' || name[0] == 'R') && (std::isupper(static_cast<unsigned char>(name[1])) || name[1] == '_')) {
        side = name.substr(0, 1);
        base = name.substr(name[1] == '_' ? 2 : 1);
    }
    std::string lower = base;
    for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (side.empty()) return style % 2 ? "Subject 7:" + base : base;  // case kept: "WaistLFront" has its side inside
    const std::string word = side == "L" ? "left" : "right";
    switch (style % 4) {
        case 0: return base + "_" + side;
        case 1: return "Subject 7:" + side + "_" + base;
        case 2: return word + " " + lower;
        default: return lower + "." + (side == "L" ? "l" : "r");
    }
}

struct Convention {
    const char* set;
    std::vector<std::string> removed_prefixes;  // markers starting with these are taken off
};

void check_convention(const char* set_name, unsigned seed) {
    SCOPED_TRACE(set_name);
    const MarkerSet set = find_marker_set(set_name);
    const SkeletonTemplate body = find_skeleton_template(set.default_skeleton);
    const Clip clip = test::synthetic_clip(body, 90, 60, seed);
    MarkerSequence markers = place_markers(set, clip, seed);
    for (std::size_t k = 0; k < markers.names.size(); ++k) markers.names[k] = respelled(markers.names[k], static_cast<int>(k + seed));

    // The whole set, respelled: chosen, every joint defined, a close fit.
    const auto fit = choose_marker_set(markers.names);
    ASSERT_TRUE(fit.has_value());
    EXPECT_EQ(fit->name, set_name);
    EXPECT_EQ(fit->joints_defined, fit->joints_total - [&] {
        int optional_missing = 0;
        for (const auto& f : set.joints) optional_missing += f.optional && f.all_markers().empty();
        return optional_missing;
    }());
    const SolveResult all = solve_markers(markers, set, body);
    std::printf("%s: %d joints from %d markers, residual mean %.1f mm\n", set_name, fit->joints_defined,
                markers.marker_count(), all.report.mean_residual_mm);
    // Markers at random offsets span frames the real sets never see (a knee's medial direction from
    // two markers 3 cm apart), so the fit is only checked to have converged here; the real
    // recordings (test_any_marker_file) hold the sets to 20 mm.
    EXPECT_LT(all.report.mean_residual_mm, 60.0);
    for (const auto& [joint, why] : all.report.undefined_joints) ADD_FAILURE() << joint << ": " << why;
    EXPECT_EQ(all.report.name_mapping.size(), static_cast<std::size_t>(fit->markers_found));

    // Subsets: a third of the markers taken off at random, five times. Whatever the rest still
    // defines solves; what it cannot define is reported, never silently zero.
    std::mt19937 rng(seed + 100);
    for (int trial = 0; trial < 5; ++trial) {
        std::vector<int> keep;
        for (int k = 0; k < markers.marker_count(); ++k)
            if (rng() % 3 != 0) keep.push_back(k);
        MarkerSequence part;
        part.rate = markers.rate;
        part.first_frame = markers.first_frame;
        for (int k : keep) part.names.push_back(markers.names[k]);
        part.resize(markers.frame_count());
        for (int f = 0; f < markers.frame_count(); ++f)
            for (std::size_t i = 0; i < keep.size(); ++i) part.at(f, static_cast<int>(i)) = markers.at(f, keep[i]);
        const MarkerBinding b = [&] {
            try {
                return bind_marker_set(set, body.skeleton, part.names);
            } catch (const Error&) {
                return MarkerBinding{};
            }
        }();
        if (b.terms.empty()) continue;  // nothing left to pose: refused (tested elsewhere)
        SolveResult r;
        try {
            r = solve_markers(part, set, body);
        } catch (const Error& e) {
            ADD_FAILURE() << "trial " << trial << ": " << e.what();
            continue;
        }
        EXPECT_EQ(r.report.posed_joints.size(), b.terms.size());
        EXPECT_EQ(r.report.undefined_joints.size(), b.undefined_joints.size());
        if (!b.undefined_joints.empty()) {
            EXPECT_FALSE(r.report.warnings.empty());
        }
        EXPECT_EQ(r.report.solved_frames, r.report.frames);
        EXPECT_LT(r.report.mean_residual_mm, 80.0) << "trial " << trial;
    }
}

}  // namespace

TEST(MarkerConventions, PlugInGait) { check_convention("plugin-gait", 1); }
TEST(MarkerConventions, Cmu41) { check_convention("cmu41", 2); }
TEST(MarkerConventions, HelenHayesDavis) { check_convention("helen-hayes", 3); }
TEST(MarkerConventions, IsbQualisysSports) { check_convention("isb-qualisys", 4); }
TEST(MarkerConventions, OptiTrackSkeletonNames) { check_convention("optitrack-skeleton", 5); }
TEST(MarkerConventions, OptiTrackBaseline) { check_convention("optitrack-baseline", 6); }
TEST(MarkerConventions, JointCentreKeypoints) { check_convention("keypoints", 7); }
TEST(MarkerConventions, OpenSimGait2392) { check_convention("opensim-gait2392", 8); }

namespace {

// A take of `set` with only the markers `keep` accepts.
MarkerSequence only(const MarkerSequence& m, const std::function<bool(const std::string&)>& keep) {
    MarkerSequence out;
    out.rate = m.rate, out.first_frame = m.first_frame;
    std::vector<int> cols;
    for (int k = 0; k < m.marker_count(); ++k)
        if (keep(m.names[k])) cols.push_back(k), out.names.push_back(m.names[k]);
    out.resize(m.frame_count());
    for (int f = 0; f < m.frame_count(); ++f)
        for (std::size_t i = 0; i < cols.size(); ++i) out.at(f, static_cast<int>(i)) = m.at(f, cols[i]);
    return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

}  // namespace

// Lower-body gait data in Plug-in Gait: legs and pelvis posed, the trunk, head and arms left at
// the template's rest pose, with a warning naming them.
TEST(PartialBodies, PlugInGaitLowerBody) {
    const MarkerSet set = find_marker_set("plugin-gait");
    const SkeletonTemplate body = find_skeleton_template("body");
    const Clip clip = test::synthetic_clip(body, 90, 60, 11);
    const std::set<std::string> lower{"LASI", "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB", "LANK", "LHEE", "LTOE",
                                      "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE"};
    const MarkerSequence take = only(place_markers(set, clip, 11), [&](const std::string& n) { return lower.count(n) > 0; });
    const auto fit = choose_marker_set(take.names);
    ASSERT_TRUE(fit.has_value());
    EXPECT_EQ(fit->name, "plugin-gait");
    const SolveResult r = solve_markers(take, set, body);
    for (const char* j : {"pelvis", "l_hip", "l_knee", "l_ankle", "l_toe", "r_hip", "r_knee", "r_ankle", "r_toe"})
        EXPECT_TRUE(contains(r.report.posed_joints, j)) << j;
    for (const char* j : {"chest", "head", "l_shoulder", "l_elbow", "r_wrist"}) {
        EXPECT_TRUE(contains(r.report.rest_joints, j)) << j;
        EXPECT_EQ(r.report.undefined_joints.size(), 13u);
    }
    ASSERT_EQ(r.report.warnings.size(), 1u);
    EXPECT_NE(r.report.warnings[0].find("not posed (left at the template's rest pose): spine chest"), std::string::npos)
        << r.report.warnings[0];
    EXPECT_EQ(r.report.solved_frames, r.report.frames);
    // The unposed arm keeps its rest rotation relative to the chest.
    const int elbow = r.clip.skeleton.find("l_elbow");
    for (int f = 0; f < r.clip.frame_count(); f += 30) EXPECT_LT(r.clip.rotation(f, elbow).vec().norm(), 1e-9);
}

// A study of one arm and the shoulder girdle (ISB names, Qualisys): the arm and neck pose, the
// pelvis and legs are placed from the template.
TEST(PartialBodies, OneArmAndScapula) {
    const MarkerSet set = find_marker_set("isb-qualisys");
    const SkeletonTemplate body = find_skeleton_template("body");
    const Clip clip = test::synthetic_clip(body, 90, 60, 12);
    const std::set<std::string> arm{"L_SAJ", "R_SAJ", "CV7", "SNJ", "L_HLE", "L_HME", "L_RSP", "L_UHE", "L_HM2", "L_HM5"};
    const MarkerSequence take = only(place_markers(set, clip, 12), [&](const std::string& n) { return arm.count(n) > 0; });
    const auto fit = choose_marker_set(take.names);
    ASSERT_TRUE(fit.has_value());
    EXPECT_EQ(fit->name, "isb-qualisys");
    const SolveResult r = solve_markers(take, set, body);
    for (const char* j : {"neck", "l_shoulder", "r_shoulder", "l_elbow", "l_wrist", "l_hand"})
        EXPECT_TRUE(contains(r.report.posed_joints, j)) << j;
    for (const char* j : {"l_knee", "r_ankle", "r_elbow", "head"}) EXPECT_TRUE(contains(r.report.rest_joints, j)) << j;
    EXPECT_FALSE(r.report.warnings.empty());
    EXPECT_EQ(r.report.solved_frames, r.report.frames);
    EXPECT_LT(r.report.mean_residual_mm, 60.0);
}
