// The BVH summary `huecap info` prints (read_bvh_summary: no rotation composed) against the full
// reader's clip summarised, on the real files and a generated family of rigs whose position
// channels hold still, move, move by less than rounding or only in the last frame; and every cut
// of a file and every broken value fails with the full reader's message.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/io/bvh.hpp"
#include "support/test_support.hpp"

using namespace huecap;

namespace {

void expect_same(const MotionSummary& got, const MotionSummary& want, const std::string& what) {
    SCOPED_TRACE(what);
    EXPECT_EQ(got.frames, want.frames);
    EXPECT_EQ(got.rate, want.rate);
    EXPECT_EQ(got.first_frame, want.first_frame);
    EXPECT_EQ(got.translating_joints, want.translating_joints);
    ASSERT_EQ(got.skeleton.joint_count(), want.skeleton.joint_count());
    for (int j = 0; j < want.skeleton.joint_count(); ++j) {
        const Joint &a = got.skeleton.joints[j], &b = want.skeleton.joints[j];
        EXPECT_EQ(a.name, b.name);
        EXPECT_EQ(a.parent, b.parent);
        EXPECT_EQ(a.offset, b.offset) << a.name;  // exactly: the same numbers, the same rule
        EXPECT_EQ(a.translates, b.translates) << a.name;
        EXPECT_EQ(a.channels, b.channels) << a.name;
        EXPECT_EQ(a.end_site.has_value(), b.end_site.has_value()) << a.name;
    }
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

void expect_same_reading(const std::string& text, const std::string& what, double scale = 1.0) {
    const BvhReadOptions o{scale};
    const std::string full_error = error_of([&] { parse_bvh(text, "f.bvh", o); });
    const std::string summary_error = error_of([&] { parse_bvh_summary(text, "f.bvh", o); });
    EXPECT_EQ(summary_error, full_error) << what;
    if (full_error == "(no error)") expect_same(parse_bvh_summary(text, "f.bvh", o), summarise(parse_bvh(text, "f.bvh", o)), what);
}

// A chain of joints below a 6-channel root; each joint's position channels (when it has them)
// hold its offset, move every frame, move by 1e-12 (rounding), or move only in the last frame.
std::string generated_rig(unsigned seed, int frames) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> kind(0, 4);
    std::uniform_real_distribution<double> u(-1, 1);
    const int joints = 3 + static_cast<int>(seed % 5);
    std::vector<int> kinds{1};  // the root moves
    std::string t = "HIERARCHY\nROOT Root\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    std::vector<Eigen::Vector3d> offsets{Eigen::Vector3d::Zero()};
    for (int j = 1; j < joints; ++j) {
        kinds.push_back(kind(rng));
        offsets.emplace_back(u(rng), u(rng), u(rng));
        char line[200];
        std::snprintf(line, sizeof line, "JOINT J%d\n{\n  OFFSET %.6f %.6f %.6f\n", j, offsets[j].x(), offsets[j].y(), offsets[j].z());
        t += line;
        t += kinds[j] == 0 ? "  CHANNELS 3 Zrotation Xrotation Yrotation\n"
                           : "  CHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation\n";
    }
    t += "End Site\n{\n  OFFSET 0 0.1 0\n}\n";
    for (int j = 0; j < joints; ++j) t += "}\n";
    t += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0083333\n";
    for (int f = 0; f < frames; ++f) {
        for (int j = 0; j < joints; ++j) {
            if (kinds[j] != 0) {
                Eigen::Vector3d p = offsets[j] + Eigen::Vector3d(0.5, 0.25, -0.5);  // a constant other than the offset
                if (kinds[j] == 1) p += Eigen::Vector3d(0.01 * f, 0, u(rng));
                if (kinds[j] == 2) p.x() += (f % 2) * 1e-12;
                if (kinds[j] == 3 && f == frames - 1) p.y() += 0.2;
                if (kinds[j] == 4) p = offsets[j];  // channels repeating the offset (Bandai-Namco)
                char v[120];
                std::snprintf(v, sizeof v, "%.15g %.15g %.15g ", p.x(), p.y(), p.z());
                t += v;
            }
            char r[120];
            std::snprintf(r, sizeof r, "%.3f %.3f %.3f ", 90 * u(rng), 90 * u(rng), 90 * u(rng));
            t += r;
        }
        t += "\n";
    }
    return t;
}

}  // namespace

TEST(BvhSummary, RealFilesSummariseAsTheirClips) {
    int files = 0;
    for (const char* name : {"bvh/cmu_131_01.bvh", "bvh/bandai_dataset-1_bow_normal_001.bvh",
                             "bvh/bandai_dataset-2_walk-turn-left_normal_001.bvh"}) {
        const auto data = test::shared_data_dir();
        if (!data || !std::filesystem::exists(*data / name)) continue;
        const std::filesystem::path path = *data / name;
        expect_same(read_bvh_summary(path), summarise(read_bvh(path)), name);
        expect_same(read_bvh_summary(path, {0.01}), summarise(read_bvh(path, {0.01})), std::string(name) + " in cm");
        ++files;
    }
    if (files == 0) GTEST_SKIP() << "no BVH files in the shared data (set HUECAP_DATA)";
}

TEST(BvhSummary, GeneratedRigsSummariseAsTheirClips) {
    for (unsigned seed = 1; seed <= 40; ++seed)
        for (int frames : {0, 1, 2, 7})
            expect_same_reading(generated_rig(seed, frames), "seed " + std::to_string(seed) + ", " + std::to_string(frames) + " frames",
                                seed % 3 ? 1.0 : 0.056444);
}

TEST(BvhSummary, BrokenFilesFailWithTheFullReadersMessage) {
    const std::string text = generated_rig(7, 4);
    for (std::size_t cut = 0; cut < text.size(); cut += 3) expect_same_reading(text.substr(0, cut), "cut at " + std::to_string(cut));
    // Each motion value in turn made unreadable.
    const std::size_t motion = text.find("Frame Time");
    for (std::size_t at = text.find('\n', motion) + 1; at < text.size(); at = text.find(' ', at) + 1) {
        if (at == 0) break;
        std::string bad = text;
        bad.insert(at, "x");
        expect_same_reading(bad, "x at " + std::to_string(at));
    }
}
