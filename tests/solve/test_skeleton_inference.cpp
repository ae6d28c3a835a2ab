// The skeleton inferred from markers' motion alone, on generated takes: three surface markers per
// segment on a recorded motion (CMU 131_01, a Bandai-Namco walk), names scrambled, 0.5 mm noise.
// The grouping must be exact, the tree the truth's, the joint centres within 15 mm of the truth's
// joints, and the limbs named by their body role and side.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "huecap/io/read.hpp"
#include "huecap/solve/joint_targets.hpp"
#include "huecap/solve/marker_set_writer.hpp"
#include "huecap/solve/skeleton_inference.hpp"
#include "huecap/solve/solve.hpp"
#include "support/test_support.hpp"

using namespace huecap;

namespace {

struct Segment {
    const char* joint;     // the BVH joint that moves the segment
    const char* toward;    // a joint below it: the bone the markers line
    double radius;         // of the body around the bone, metres
    const char* role;      // the joint name the inference should give it
};

struct GeneratedTake {
    MarkerSequence markers;
    std::vector<int> segment_of;   // per marker column: index into the segment list
    Clip clip;                     // the motion with unmarked joints held rigid
    std::vector<int> truth_parent; // per segment: the parent segment in the truth
};

// Joints between marked segments keep their motion; the others (a clavicle, the lumbar joints,
// the hip offset joints) are held at their first frame's rotation, so that every joint between two marked segments is
// one joint of the truth and the truth's centre is well defined.
GeneratedTake generate(const Clip& motion, const std::vector<Segment>& segments, unsigned seed) {
    GeneratedTake g;
    g.clip = motion;
    const Skeleton& sk = motion.skeleton;
    std::vector<int> seg_joint;
    for (const auto& s : segments) {
        seg_joint.push_back(sk.find(s.joint));
        EXPECT_GE(seg_joint.back(), 0) << s.joint;
    }
    for (int j = 1; j < sk.joint_count(); ++j)
        if (std::find(seg_joint.begin(), seg_joint.end(), j) == seg_joint.end())
            for (int f = 1; f < g.clip.frame_count(); ++f) g.clip.rotation(f, j) = g.clip.rotation(0, j);
    for (std::size_t s = 0; s < segments.size(); ++s) {
        int a = sk.joints[seg_joint[s]].parent, parent = -1;
        for (; a >= 0 && parent < 0; a = sk.joints[a].parent)
            for (std::size_t t = 0; t < segments.size(); ++t)
                if (seg_joint[t] == a) parent = static_cast<int>(t);
        g.truth_parent.push_back(parent);
    }
    // Three markers per segment along its bone, a third of a turn apart around it.
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.0005);
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    std::vector<Eigen::Vector3d> local;
    std::vector<int> joint_of;
    for (std::size_t s = 0; s < segments.size(); ++s) {
        const int toward = sk.find(segments[s].toward);
        Eigen::Vector3d bone = toward >= 0 ? Eigen::Vector3d(sk.rest_positions()[toward] - sk.rest_positions()[seg_joint[s]])
                                           : Eigen::Vector3d(0, 0.15, 0);
        if (bone.norm() < 0.05) bone = Eigen::Vector3d(0, 0.15, 0);  // a joint at its parent's place (CMU lowerback)
        const Eigen::Vector3d u = bone.unitOrthogonal(), v = bone.normalized().cross(u);
        for (int i = 0; i < 3; ++i) {
            const double angle = 2.0 * M_PI * i / 3 + jitter(rng);
            local.push_back((0.3 + 0.25 * i) * bone + segments[s].radius * (std::cos(angle) * u + std::sin(angle) * v));
            joint_of.push_back(seg_joint[s]);
            g.segment_of.push_back(static_cast<int>(s));
        }
    }
    // Scrambled names, scrambled column order.
    std::vector<int> order(local.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), rng);
    MarkerSequence& m = g.markers;
    m.rate = motion.rate;
    m.first_frame = motion.first_frame;
    std::vector<int> segment_of(order.size());
    for (std::size_t c = 0; c < order.size(); ++c) {
        m.names.push_back("M" + std::to_string(1000 + rng() % 9000) + "_" + std::to_string(c));
        segment_of[c] = g.segment_of[order[c]];
    }
    g.segment_of = segment_of;
    m.resize(motion.frame_count());
    std::vector<Eigen::Isometry3d> world;
    for (int f = 0; f < motion.frame_count(); ++f) {
        world_transforms(g.clip, f, world);
        for (std::size_t c = 0; c < order.size(); ++c) {
            const Eigen::Vector3d p = world[joint_of[order[c]]] * local[order[c]];
            m.at(f, static_cast<int>(c)) = (p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).cast<float>();
        }
    }
    m.source_format = "capture", m.source_units = "m", m.source_up_axis = "Y";
    return g;
}

void check(const Clip& motion, const std::vector<Segment>& segments, const std::string& label) {
    const GeneratedTake g = generate(motion, segments, 5);
    const InferredSkeleton inf = infer_skeleton(g.markers);
    std::printf("%s: %s\n", label.c_str(), inf.summary.c_str());

    // Grouping: each inferred segment is exactly one truth segment's markers, every one found.
    ASSERT_EQ(inf.segments.members.size(), segments.size());
    std::vector<int> truth_of(segments.size(), -1);
    std::set<int> found;
    for (std::size_t s = 0; s < inf.segments.members.size(); ++s) {
        std::set<int> truth;
        for (int c : inf.segments.members[s]) truth.insert(g.segment_of[c]);
        ASSERT_EQ(truth.size(), 1u) << "inferred segment " << s << " mixes truth segments";
        truth_of[s] = *truth.begin();
        found.insert(truth_of[s]);
        EXPECT_EQ(inf.segments.members[s].size(), 3u);
    }
    EXPECT_EQ(found.size(), segments.size());
    // Topology: the same undirected edges.
    std::set<std::pair<int, int>> truth_edges, inferred_edges;
    for (std::size_t t = 0; t < segments.size(); ++t)
        if (g.truth_parent[t] >= 0) truth_edges.insert(std::minmax(static_cast<int>(t), g.truth_parent[t]));
    for (std::size_t s = 0; s < segments.size(); ++s)
        if (inf.segment_parent[s] >= 0) inferred_edges.insert(std::minmax(truth_of[s], truth_of[inf.segment_parent[s]]));
    EXPECT_EQ(inferred_edges, truth_edges);
    // Names: each segment's joint named by its role.
    for (std::size_t s = 0; s < segments.size(); ++s)
        if (*segments[truth_of[s]].role) EXPECT_EQ(inf.segment_joint[s], segments[truth_of[s]].role) << segments[truth_of[s]].joint;

    // Joint centres: the inferred set's targets against the truth's joints, every frame.
    const MarkerBinding b = bind_marker_set(inf.set, inf.skeleton.skeleton, g.markers.names);
    const JointTargets targets = compute_joint_targets(b, g.markers, inf.skeleton.skeleton.joint_count());
    std::vector<Eigen::Isometry3d> world;
    for (std::size_t s = 0; s < segments.size(); ++s) {
        if (inf.segment_parent[s] < 0) continue;
        const int t = truth_of[s], tp = truth_of[inf.segment_parent[s]];
        const int child = g.truth_parent[t] == tp ? t : tp;  // the truth joint of this edge
        const int truth_joint = g.clip.skeleton.find(segments[child].joint);
        const int joint = inf.skeleton.skeleton.find(inf.segment_joint[s]);
        double sum = 0;
        int n = 0;
        for (int f = 0; f < g.clip.frame_count(); ++f) {
            if (!targets.has(f, joint)) continue;
            world_transforms(g.clip, f, world);
            sum += (targets.at(f, joint) - world[truth_joint].translation()).norm(), ++n;
        }
        ASSERT_GT(n, 0);
        std::printf("  %-12s (%s): %.1f mm from the truth\n", inf.segment_joint[s].c_str(), segments[child].joint, 1000 * sum / n);
        EXPECT_LT(1000 * sum / n, 15.0) << inf.segment_joint[s];
    }

    // It solves, under 30 mm, and the saved set reads back to the same targets.
    const SolveResult r = solve_markers(g.markers, inf.set, inf.skeleton);
    std::printf("  solve: residual mean %.1f mm\n", r.report.mean_residual_mm);
    EXPECT_LT(r.report.mean_residual_mm, 30.0);
    const std::filesystem::path dir = test::scratch_dir("inferred_" + label);
    write_marker_set_files(inf.set, inf.skeleton, dir / "set.json");
    const MarkerSet again = load_marker_set(dir / "set.json");
    const SkeletonTemplate skeleton_again = find_skeleton_template(again.default_skeleton);
    const JointTargets t2 = compute_joint_targets(bind_marker_set(again, skeleton_again.skeleton, g.markers.names), g.markers,
                                                  skeleton_again.skeleton.joint_count());
    ASSERT_EQ(t2.positions.size(), targets.positions.size());
    for (std::size_t i = 0; i < targets.positions.size(); i += 97)
        if (targets.positions[i].allFinite()) EXPECT_LT((t2.positions[i] - targets.positions[i]).norm(), 1e-9);
}

}  // namespace

TEST(SkeletonInference, CmuWalkSurfaceMarkers) {
    HUECAP_REQUIRE_DATA(path, "bvh/cmu_131_01.bvh");
    const Clip motion = read_motion(path, {0.0254 / 0.45});
    check(motion,
          {{"Hips", "lowerback", 0.10, "pelvis"},
           {"LeftHip", "LeftKnee", 0.06, "l_hip"}, {"LeftKnee", "LeftAnkle", 0.05, "l_knee"}, {"LeftAnkle", "LeftToe", 0.04, "l_ankle"},
           {"RightHip", "RightKnee", 0.06, "r_hip"}, {"RightKnee", "RightAnkle", 0.05, "r_knee"}, {"RightAnkle", "RightToe", 0.04, "r_ankle"},
           {"Chest2", "lowerneck", 0.10, "chest"},
           {"LeftShoulder", "LeftElbow", 0.05, "l_shoulder"}, {"LeftElbow", "LeftWrist", 0.04, "l_elbow"},
           {"RightShoulder", "RightElbow", 0.05, "r_shoulder"}, {"RightElbow", "RightWrist", 0.04, "r_elbow"}},
          "cmu_131_01");
}

TEST(SkeletonInference, BandaiWalkSurfaceMarkers) {
    HUECAP_REQUIRE_DATA(path, "bvh/bandai_dataset-2_walk-turn-left_normal_001.bvh");
    const Clip motion = read_motion(path, {0.01});
    check(motion,
          {{"Hips", "Spine", 0.10, "pelvis"},
           {"UpperLeg_L", "LowerLeg_L", 0.06, "l_hip"}, {"LowerLeg_L", "Foot_L", 0.05, "l_knee"}, {"Foot_L", "Toes_L", 0.04, "l_ankle"},
           {"UpperLeg_R", "LowerLeg_R", 0.06, "r_hip"}, {"LowerLeg_R", "Foot_R", 0.05, "r_knee"}, {"Foot_R", "Toes_R", 0.04, "r_ankle"},
           {"Chest", "Neck", 0.10, "chest"},
           {"UpperArm_L", "LowerArm_L", 0.05, "l_shoulder"}, {"LowerArm_L", "Hand_L", 0.04, "l_elbow"},
           {"UpperArm_R", "LowerArm_R", 0.05, "r_shoulder"}, {"LowerArm_R", "Hand_R", 0.04, "r_elbow"}},
          "bandai_walk_turn");
}
