// Rigs that translate below the root (Bandai-Namco: every joint has 6 channels, joint_Root stays
// at the origin, Hips walks away through its own position channels). Closed loop through the
// CLI: the file's own joint positions as markers -> `huecap solve --skeleton FILE.bvh` -> BVH,
// read back and compared joint by joint, with the channel layout kept. Generated rigs, and
// the two Bandai files of ../shared/data when present.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/read.hpp"
#include "huecap/solve/reroot.hpp"
#include "synthetic_take.hpp"
#include "support/test_support.hpp"

using namespace huecap;

namespace {

std::vector<Channel> six() {
    return {Channel::Xposition, Channel::Yposition, Channel::Zposition,
            Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
}

// A still root, a translating hips and two legs and a spine below it; every joint with six
// channels, as Bandai-Namco's. `lift` puts the root off the origin (a still root elsewhere).
Clip generated_rig(unsigned seed, const Eigen::Vector3d& root_at) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Skeleton s;
    auto add = [&](const std::string& name, int parent, Eigen::Vector3d offset) {
        Joint j;
        j.name = name;
        j.parent = parent;
        j.offset = offset;
        j.channels = six();
        s.joints.push_back(j);
        return s.joint_count() - 1;
    };
    const int root = add("joint_Root", kNoParent, root_at);
    const int hips = add("Hips", root, {0.0, 0.94, 0.0});
    for (const char* side : {"Left", "Right"}) {
        const double x = std::string(side) == "Left" ? 0.09 : -0.09;
        const int up = add(std::string(side) + "UpLeg", hips, {x, -0.05, 0.0});
        const int leg = add(std::string(side) + "Leg", up, {0.0, -0.42, 0.01});
        const int foot = add(std::string(side) + "Foot", leg, {0.0, -0.41, -0.02});
        add(std::string(side) + "Toe", foot, {0.0, -0.04, 0.12});
    }
    const int spine = add("Spine", hips, {0.0, 0.12, 0.0});
    const int chest = add("Chest", spine, {0.0, 0.2, 0.01});
    const int neck = add("Neck", chest, {0.0, 0.22, 0.0});
    add("Head", neck, {0.0, 0.1, 0.02});
    for (const char* side : {"Left", "Right"}) {
        const double x = std::string(side) == "Left" ? 1 : -1;
        const int arm = add(std::string(side) + "Arm", chest, {0.17 * x, 0.18, 0.0});
        const int fore = add(std::string(side) + "ForeArm", arm, {0.28 * x, 0.0, 0.0});
        add(std::string(side) + "Hand", fore, {0.25 * x, 0.0, 0.0});
    }
    s.validate();
    Clip c;
    c.skeleton = s;
    c.rate = 30;
    const int frames = 40;
    c.resize(frames);
    std::vector<Eigen::Vector3d> phase(s.joints.size());
    for (auto& p : phase) p = {u(rng) * 3, u(rng) * 3, u(rng) * 3};
    for (int f = 0; f < frames; ++f) {
        const double t = f / c.rate;
        c.translation(f, hips) = Eigen::Vector3d(0.6 * t + 0.05 * u(rng), 0.94 + 0.03 * std::sin(6 * t), -0.8 * t);
        for (int j = 1; j < s.joint_count(); ++j) {
            const Eigen::Vector3d a = 0.5 * Eigen::Vector3d(std::sin(2 * t + phase[j].x()), std::sin(3 * t + phase[j].y()),
                                                            std::sin(1.5 * t + phase[j].z()));
            c.rotation(f, j) = Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY());
        }
    }
    return c;
}

struct Loop {
    double joint_rms_mm = 0, joint_max_mm = 0;
    bool layout_kept = true;
    std::string output;
};

// Markers at `truth`'s joints -> huecap solve --skeleton `rig` -> BVH read back, compared.
Loop closed_loop(const Clip& truth, const std::filesystem::path& rig, const std::string& scratch) {
    const auto dir = test::scratch_dir(scratch);
    write_markers_csv(test::joints_as_markers(truth), dir / "joints.csv");
    Loop l;
    const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " solve " +
                                     test::shell_quote((dir / "joints.csv").string()) + " --skeleton " +
                                     test::shell_quote(rig.string()) + " -o " + test::shell_quote((dir / "solved.bvh").string()));
    l.output = r.output;
    EXPECT_EQ(r.exit_code, 0) << r.output;
    if (r.exit_code != 0) return l;
    const Clip back = read_bvh(dir / "solved.bvh");
    EXPECT_EQ(back.frame_count(), truth.frame_count());
    EXPECT_EQ(back.joint_count(), truth.joint_count());
    if (back.frame_count() != truth.frame_count() || back.joint_count() != truth.joint_count()) return l;
    for (int j = 0; j < truth.joint_count(); ++j)
        l.layout_kept = l.layout_kept && back.skeleton.joints[j].channels == truth.skeleton.joints[j].channels;
    double sq = 0;
    long n = 0;
    for (int f = 0; f < truth.frame_count(); ++f) {
        const auto p = world_positions(truth, f), q = world_positions(back, f);
        for (std::size_t j = 0; j < p.size(); ++j) {
            const double d = (p[j] - q[j]).norm() * 1000;
            sq += d * d, ++n;
            l.joint_max_mm = std::max(l.joint_max_mm, d);
        }
    }
    l.joint_rms_mm = std::sqrt(sq / n);
    return l;
}

}  // namespace

TEST(TranslatingJoint, ConstantPositionChannelsAreOffsetsVaryingOnesMarkTheJoint) {
    const Clip rig = generated_rig(1, Eigen::Vector3d::Zero());
    const Clip back = parse_bvh(bvh_to_string(rig), "rig.bvh");
    ASSERT_EQ(back.joint_count(), rig.joint_count());
    for (int j = 0; j < back.joint_count(); ++j) {
        EXPECT_EQ(back.skeleton.joints[j].translates, back.skeleton.joints[j].name == "Hips") << back.skeleton.joints[j].name;
        EXPECT_TRUE(back.skeleton.joints[j].offset.isApprox(rig.skeleton.joints[j].offset, 1e-6) ||
                    back.skeleton.joints[j].name == "Hips");
    }
    EXPECT_EQ(translating_joints(back), std::vector<std::string>{"Hips"});
    EXPECT_EQ(free_joint_below_root(back.skeleton), back.skeleton.find("Hips"));
}

TEST(TranslatingJoint, SubtreePutBackIntoTheRigGivesTheSameWorldPositions) {
    const Clip rig = generated_rig(2, Eigen::Vector3d(0.3, 0.0, -0.2));
    const int hips = rig.skeleton.find("Hips");
    const SkeletonTemplate full = template_from_skeleton(rig.skeleton, "rig");
    const SkeletonTemplate sub = subtree_template(full, hips);
    ASSERT_EQ(sub.skeleton.joint_count(), rig.joint_count() - 1);
    EXPECT_EQ(sub.skeleton.joints[sub.role(Role::LeftKnee)].name, "LeftLeg");
    // The rig's own pose expressed on the subtree (root = Hips in world), then put back.
    Clip part;
    part.skeleton = sub.skeleton;
    part.rate = rig.rate;
    part.resize(rig.frame_count());
    for (int f = 0; f < rig.frame_count(); ++f)
        for (int i = 0; i < part.joint_count(); ++i) {
            part.translation(f, i) = rig.translation(f, hips + i);
            part.rotation(f, i) = rig.rotation(f, hips + i);
        }
    for (int f = 0; f < rig.frame_count(); ++f) part.translation(f, 0) += rig.skeleton.joints[0].offset;
    const Clip whole = clip_in_full_rig(part, rig.skeleton, hips);
    for (int f = 0; f < rig.frame_count(); f += 7) {
        const auto p = world_positions(rig, f), q = world_positions(whole, f);
        for (std::size_t j = 0; j < p.size(); ++j) EXPECT_LT((p[j] - q[j]).norm(), 1e-12) << f << " " << j;
    }
}

TEST(TranslatingJoint, GeneratedRigsClosedLoopBelowAMillimetreWithTheLayoutKept) {
    for (unsigned seed : {3u, 4u}) {
        const Clip truth = generated_rig(seed, seed == 3 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.3, 0.0, -0.2));
        const auto dir = test::scratch_dir("translating_rig_" + std::to_string(seed));
        write_bvh(truth, dir / "rig.bvh");
        const Clip read = read_bvh(dir / "rig.bvh");
        const Loop l = closed_loop(read, dir / "rig.bvh", "translating_loop_" + std::to_string(seed));
        std::printf("generated rig %u: joints %.4f mm RMS, %.4f mm worst\n", seed, l.joint_rms_mm, l.joint_max_mm);
        EXPECT_LT(l.joint_rms_mm, 1.0) << l.output;
        EXPECT_TRUE(l.layout_kept);
    }
}

TEST(TranslatingJoint, BandaiFilesClosedLoopBelowAMillimetre) {
    for (const char* rel : {"bvh/bandai_dataset-1_bow_normal_001.bvh", "bvh/bandai_dataset-2_walk-turn-left_normal_001.bvh"}) {
        HUECAP_REQUIRE_DATA(bvh, rel);
        const Clip truth = read_bvh(bvh, BvhReadOptions{0.01});  // centimetres
        EXPECT_EQ(translating_joints(truth), std::vector<std::string>{"Hips"});
        const std::string stem = bvh.stem().string();
        const Loop l = closed_loop(truth, bvh, "bandai_loop_" + stem.substr(0, 16));
        std::printf("%s: joints %.4f mm RMS, %.4f mm worst\n", rel, l.joint_rms_mm, l.joint_max_mm);
        EXPECT_LT(l.joint_rms_mm, 1.0) << l.output;
        EXPECT_TRUE(l.layout_kept);
    }
}
