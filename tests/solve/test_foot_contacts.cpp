// Feet: stance detection, the contact track, planted feet and a toe from the foot's plane, on
// the built-in walk (paper15, no toe markers) at several rates and noise levels, markers on the
// 15 marked joints as a huecap capture gives them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "huecap/io/builtin_motions.hpp"
#include "huecap/solve/solve.hpp"
#include "support/test_support.hpp"

using namespace huecap;

namespace {

MarkerSequence captured_walk(const Clip& truth, const MarkerSet& set, double sigma_m, unsigned seed) {
    MarkerSequence m;
    std::vector<std::string> joints;  // the 15 marked joints: paper15's toes are optional and unmarked here
    for (const auto& jf : set.joints)
        if (!jf.optional) m.names.push_back(jf.markers.at(0)), joints.push_back(jf.joint);
    m.rate = truth.rate;
    m.resize(truth.frame_count());
    m.source_format = "capture";
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, sigma_m);
    for (int f = 0; f < truth.frame_count(); ++f) {
        const auto p = world_positions(truth, f);
        for (int k = 0; k < m.marker_count(); ++k) {
            const int j = truth.skeleton.find(joints[k]);
            m.at(f, k) = (p[j] + Eigen::Vector3d(g(rng), g(rng), g(rng))).cast<float>();
        }
    }
    return m;
}

double horizontal_speed(const Clip& c, int joint, int f) {
    const int f0 = std::max(0, f - 1), f1 = std::min(c.frame_count() - 1, f + 1);
    Eigen::Vector3d v = (world_positions(c, f1)[joint] - world_positions(c, f0)[joint]) * c.rate / (f1 - f0);
    v.y() = 0;
    return v.norm();
}

struct FeetFigures {
    double ankle_speed = 0, toe_speed = 0;  // mean over true stance frames, both feet
    double truth_ankle_speed = 0, truth_toe_speed = 0;
    double toe_error_mm = 0;                // RMS against the truth's toes
    double lowest_m = 1e9;                  // lowest joint over the take
    double stance_agreement = 0;            // share of frames whose detected stance matches the truth's
};

FeetFigures judge(const Clip& truth, const SolveResult& r) {
    FeetFigures out;
    int n = 0, agree = 0, all = 0;
    double toe_sq = 0;
    const int F = truth.frame_count();
    for (const auto& [ankle_name, toe_name, foot] : {std::tuple{"l_ankle", "l_toe", 0}, std::tuple{"r_ankle", "r_toe", 1}}) {
        const int a = truth.skeleton.find(ankle_name), t = truth.skeleton.find(toe_name);
        for (int f = 0; f < F; ++f) {
            const bool stance = horizontal_speed(truth, a, f) < 0.1;
            if (!r.contacts.feet.empty()) agree += stance == r.contacts.in_stance(f, foot), ++all;
            toe_sq += (world_positions(truth, f)[t] - world_positions(r.clip, f)[t]).squaredNorm();
            if (!stance) continue;
            out.ankle_speed += horizontal_speed(r.clip, a, f), out.toe_speed += horizontal_speed(r.clip, t, f);
            out.truth_ankle_speed += horizontal_speed(truth, a, f), out.truth_toe_speed += horizontal_speed(truth, t, f);
            ++n;
        }
    }
    out.ankle_speed /= n, out.toe_speed /= n, out.truth_ankle_speed /= n, out.truth_toe_speed /= n;
    out.toe_error_mm = 1000 * std::sqrt(toe_sq / (2 * F));
    out.stance_agreement = all ? static_cast<double>(agree) / all : 0.0;
    for (int f = 0; f < F; ++f)
        for (const auto& p : world_positions(r.clip, f)) out.lowest_m = std::min(out.lowest_m, p.y());
    return out;
}

}  // namespace

TEST(FootContacts, StanceFeetStayPlantedAndToesFollowTheFoot) {
    const MarkerSet set = find_marker_set("paper15");
    const SkeletonTemplate t = find_skeleton_template("paper15");
    for (const auto& [rate, sigma] : {std::pair{30.0, 0.005}, std::pair{60.0, 0.008}, std::pair{120.0, 0.003}}) {
        BuiltinMotionOptions mo;
        mo.rate = rate;
        mo.duration_s = 4.0;
        const Clip truth = builtin_walk(mo);
        const MarkerSequence markers = captured_walk(truth, set, sigma, static_cast<unsigned>(rate));
        SolveOptions planted;  // a capture: contacts on by default
        SolveOptions free = planted;
        free.contacts.mode = ContactOptions::Mode::off;
        const SolveResult on = solve_markers(markers, set, t, planted), off = solve_markers(markers, set, t, free);
        ASSERT_EQ(on.contacts.feet.size(), 2u);
        EXPECT_TRUE(off.contacts.feet.empty());
        const FeetFigures a = judge(truth, on), b = judge(truth, off);
        std::printf("%.0f fps, %.0f mm noise: stance agreement %.0f %%; during true stance ankle %.3f m/s (off %.3f, truth %.3f), "
                    "toe %.3f m/s (off %.3f, truth %.3f); toe error %.1f mm (off %.1f); lowest joint %.3f m (off %.3f)\n",
                    rate, 1000 * sigma, 100 * a.stance_agreement, a.ankle_speed, b.ankle_speed, a.truth_ankle_speed, a.toe_speed,
                    b.toe_speed, a.truth_toe_speed, a.toe_error_mm, b.toe_error_mm, a.lowest_m, b.lowest_m);
        // The detected runs take the heel-strike frames where the smoothed ankle is still a few
        // centimetres from the place it will hold; the truth's speed rule (under 0.1 m/s) calls
        // some of them swing: agreement 80 / 82 / 79 %.
        EXPECT_GT(a.stance_agreement, 0.75);
        // Measured: ankle 0.018 / 0.038 / 0.024 m/s in true stance against 0.116 / 0.171 / 0.080
        // free (truth 0.057); the toe, which has no marker, 0.014 / 0.027 / 0.022 against 0.331 /
        // 0.263 / 0.138 (truth 0.040), its frame square to the shin and facing the pelvis's way.
        EXPECT_LT(a.ankle_speed, 0.6 * b.ankle_speed);
        EXPECT_LT(a.ankle_speed, 1.5 * a.truth_ankle_speed + 0.01);
        EXPECT_LT(a.toe_speed, 0.5 * b.toe_speed);
        EXPECT_LT(a.toe_speed, 1.5 * a.truth_toe_speed + 0.01);
        EXPECT_LT(a.toe_error_mm, b.toe_error_mm);
        EXPECT_GT(a.lowest_m, -0.005);
        // The report carries the slide and jitter, the contact track goes to CSV and back.
        ASSERT_EQ(on.report.feet.size(), 2u);
        EXPECT_EQ(on.report.feet[0].stance_frames, on.contacts.stance_frames(0));
        EXPECT_EQ(on.report.jitter.size(), static_cast<std::size_t>(t.skeleton.joint_count()));
        const auto csv = test::scratch_dir("foot_contacts") / "contacts.csv";
        write_contacts_csv(on.contacts, on.clip.rate, on.clip.first_frame, csv);
        std::ifstream in(csv);
        std::string line;
        std::getline(in, line);
        EXPECT_EQ(line, "frame,time,left_contact,right_contact");
        int rows = 0, left = 0;
        while (std::getline(in, line)) {
            ++rows;
            left += line[line.find(',', line.find(',') + 1) + 1] == '1';
        }
        EXPECT_EQ(rows, truth.frame_count());
        EXPECT_EQ(left, on.contacts.stance_frames(0));
    }
}
