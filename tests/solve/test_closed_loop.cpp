// Closed loop on real motion: CMU 131_01 -> forward kinematics -> markers named after the joints
// -> solve onto the same BVH skeleton -> BVH -> read back, compared with the original.
// Lengths are judged on a body scaled to 1.75 m.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/io/read.hpp"
#include "huecap/io/units.hpp"
#include "huecap/solve/solve.hpp"
#include "synthetic_take.hpp"
#include "support/test_support.hpp"

using namespace huecap;

namespace {

struct Truth {
    Clip clip;
    SkeletonTemplate skeleton;
    double to_175 = 1.0;  // factor taking lengths to a 1.75 m body
};

Truth load_truth(const std::filesystem::path& bvh) {
    Truth t;
    t.clip = read_motion(bvh, MotionReadOptions{*metres_per_unit("cmu")});
    t.skeleton = template_from_skeleton(t.clip.skeleton, "cmu_131_01");
    t.to_175 = 1.75 / t.clip.skeleton.rest_height();
    return t;
}

struct Errors {
    double joint_rms_mm = 0;  // on the 1.75 m body
    double peak_wrist_speed = 0;  // m/s on the 1.75 m body, the faster wrist's peak
    double worst_angle_rms_deg = 0;
    std::string worst_angle;
    double knee_rms_deg = 0;
    bool all_finite = true;
};

// The truth's joints as markers: a marker file from elsewhere, not a huecap capture (so the
// default solve plants no feet: CMU 131_01 is a dance whose feet pivot and slide).
MarkerSequence joint_markers(const Truth& truth) {
    MarkerSequence m = test::joints_as_markers(truth.clip);
    m.source_format = "bvh";
    return m;
}

// Solves the markers, writes BVH, reads it back and compares joints and bend angles.
Errors solve_and_compare(const Truth& truth, const MarkerSequence& markers, const SolveOptions& options,
                         const std::string& scratch) {
    const MarkerSet set = marker_set_from_joint_names(truth.clip.skeleton, markers.names);
    const SolveResult result = solve_markers(markers, set, truth.skeleton, options);
    const auto dir = test::scratch_dir(scratch);
    write_bvh(result.clip, dir / "solved.bvh");
    const Clip back = read_motion(dir / "solved.bvh");
    EXPECT_EQ(back.frame_count(), truth.clip.frame_count());
    EXPECT_EQ(result.report.solved_frames, truth.clip.frame_count());
    Errors e;
    double sq = 0;
    long n = 0;
    for (int f = 0; f < truth.clip.frame_count(); ++f) {
        const auto p = world_positions(truth.clip, f), q = world_positions(back, f);
        for (std::size_t j = 0; j < p.size(); ++j) {
            e.all_finite = e.all_finite && q[j].allFinite();
            sq += (p[j] - q[j]).squaredNorm(), ++n;
        }
    }
    e.joint_rms_mm = std::sqrt(sq / n) * truth.to_175 * 1000;
    for (const char* wrist : {"LeftWrist", "RightWrist"}) {
        const int w = back.skeleton.find(wrist);
        EXPECT_GE(w, 0) << wrist;
        if (w < 0) continue;
        for (int f = 1; f + 1 < back.frame_count(); ++f) {
            const double v = (world_positions(back, f + 1)[w] - world_positions(back, f - 1)[w]).norm() * back.rate / 2;
            e.peak_wrist_speed = std::max(e.peak_wrist_speed, v * truth.to_175);
        }
    }
    const BendAngles a = compute_bend_angles(truth.clip, truth.skeleton.roles);
    const BendAngles b = compute_bend_angles(back, truth.skeleton.roles);
    EXPECT_EQ(a.names, b.names);
    EXPECT_GE(a.names.size(), 12u);
    for (std::size_t k = 0; k < a.names.size(); ++k) {
        double s = 0;
        for (int f = 0; f < a.frames; ++f) s += std::pow(a.at(f, k) - b.at(f, k), 2);
        const double rms = std::sqrt(s / a.frames);
        if (rms > e.worst_angle_rms_deg) e.worst_angle_rms_deg = rms, e.worst_angle = a.names[k];
        if (a.names[k].find("knee_flexion") != std::string::npos) e.knee_rms_deg = std::max(e.knee_rms_deg, rms);
    }
    return e;
}

}  // namespace

TEST(ClosedLoop, Cmu131ExactMarkers) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const Truth truth = load_truth(bvh);
    ASSERT_EQ(truth.clip.joint_count(), 31);
    const Errors e = solve_and_compare(truth, joint_markers(truth), {}, "closed_loop_exact");
    std::printf("exact markers: joints %.4f mm RMS, worst bend angle %s %.4f deg RMS\n", e.joint_rms_mm,
                e.worst_angle.c_str(), e.worst_angle_rms_deg);
    EXPECT_LT(e.joint_rms_mm, 0.5);
    EXPECT_LT(e.worst_angle_rms_deg, 0.5) << e.worst_angle;
}

TEST(ClosedLoop, Cmu131WithFiveMillimetreNoise) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const Truth truth = load_truth(bvh);
    MarkerSequence markers = joint_markers(truth);
    std::mt19937 rng(20261213);
    std::normal_distribution<float> noise(0.0f, static_cast<float>(0.005 / truth.to_175));  // 5 mm per axis
    for (auto& p : markers.positions) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    SolveOptions options;
    options.lowpass_hz = 6.0;
    const Errors e = solve_and_compare(truth, markers, options, "closed_loop_noise");
    std::printf("5 mm noise, 6 Hz low pass: joints %.2f mm RMS, knee flexion %.2f deg RMS, worst angle %s %.2f deg\n",
                e.joint_rms_mm, e.knee_rms_deg, e.worst_angle.c_str(), e.worst_angle_rms_deg);
    EXPECT_LT(e.joint_rms_mm, 6.0);
    EXPECT_LT(e.knee_rms_deg, 3.0);
    // Without the filter the joints still stay inside the noise (8.7 mm RMS in 3-D): the fixed
    // bone lengths absorb the part of it along each bone, the temporal solve most of the rest.
    const Errors raw = solve_and_compare(truth, markers, {}, "closed_loop_noise_raw");
    std::printf("5 mm noise, no low pass (temporal solve): joints %.2f mm RMS, knee flexion %.2f deg RMS\n", raw.joint_rms_mm, raw.knee_rms_deg);
    EXPECT_LT(raw.joint_rms_mm, 8.66);
    EXPECT_LT(raw.knee_rms_deg, 3.0);
}

MarkerSequence with_noise(const Truth& truth, double sigma_m, unsigned seed) {
    MarkerSequence markers = joint_markers(truth);
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma_m / truth.to_175));
    for (auto& p : markers.positions) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    return markers;
}

SolveOptions per_frame_only() {
    SolveOptions o;
    o.temporal.enabled = false;
    return o;
}

// The default solve (the temporal solve on, no low pass) takes the noise out without rounding
// off the fastest motion: the wrists' peak speed stays that of the clean solve.
TEST(ClosedLoop, Cmu131TemporalSolveRemovesNoiseAndKeepsPeakSpeed) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const Truth truth = load_truth(bvh);
    const Errors clean = solve_and_compare(truth, joint_markers(truth), per_frame_only(), "closed_loop_clean");
    for (unsigned seed : {20261213u, 7u}) {
        const MarkerSequence markers = with_noise(truth, 0.005, seed);
        const Errors e = solve_and_compare(truth, markers, {}, "closed_loop_temporal");
        const Errors raw = solve_and_compare(truth, markers, per_frame_only(), "closed_loop_per_frame");
        std::printf("5 mm noise, seed %u: temporal solve %.2f mm RMS, knee %.2f deg, peak wrist %.3f m/s; per-frame %.2f mm, peak wrist %.3f m/s; clean peak wrist %.3f m/s\n",
                    seed, e.joint_rms_mm, e.knee_rms_deg, e.peak_wrist_speed, raw.joint_rms_mm, raw.peak_wrist_speed, clean.peak_wrist_speed);
        EXPECT_LT(e.joint_rms_mm, 3.0);
        EXPECT_NEAR(e.peak_wrist_speed, clean.peak_wrist_speed, 0.05 * clean.peak_wrist_speed);
        EXPECT_LT(e.joint_rms_mm, 0.6 * raw.joint_rms_mm);  // the prior matters: per frame alone keeps the noise
    }
}

TEST(ClosedLoop, Cmu131WithDroppedSamplesAndGaps) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const Truth truth = load_truth(bvh);
    MarkerSequence markers = joint_markers(truth);
    std::mt19937 rng(131);
    std::bernoulli_distribution drop(0.10);
    int dropped = 0;
    for (auto& p : markers.positions)
        if (drop(rng)) p = missing_position(), ++dropped;
    const int knee = markers.find("LeftKnee");
    ASSERT_GE(knee, 0);
    for (int start : {200, 600})
        for (int f = start; f < start + 30; ++f) markers.at(f, knee) = missing_position();
    EXPECT_GT(dropped, static_cast<int>(0.09 * markers.positions.size()));
    const Errors e = solve_and_compare(truth, markers, {}, "closed_loop_gaps");
    std::printf("10%% dropped + two 30-frame gaps: joints %.2f mm RMS, worst angle %s %.2f deg RMS\n",
                e.joint_rms_mm, e.worst_angle.c_str(), e.worst_angle_rms_deg);
    EXPECT_TRUE(e.all_finite);
    EXPECT_LT(e.joint_rms_mm, 10.0);
}
