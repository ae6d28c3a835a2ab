// Retargeting the CMU walk (T-pose rest, CMU names) onto the Blender-made A-pose character with
// Mixamo names: feet on the floor in stance, knee flexion as in the source, arms following.
#include <gtest/gtest.h>

#include <cmath>

#include "blender_rigs.hpp"
#include "huecap/import/character.hpp"
#include "huecap/import/joint_pairing.hpp"
#include "huecap/import/retarget.hpp"
#include "huecap/io/read.hpp"
#include "huecap/io/units.hpp"

namespace fs = std::filesystem;

namespace {

struct Retargeted {
    huecap::Clip source, result;
    huecap::JointPairing pairing;
    huecap::RetargetReport report;
};

const Retargeted* retargeted(std::string& why) {
    static std::string reason;
    static const std::optional<Retargeted> r = []() -> std::optional<Retargeted> {
        const auto data = huecap::test::shared_data_dir();
        if (!data || !fs::exists(*data / "bvh/cmu_131_01.bvh")) {
            reason = "shared data not found (bvh/cmu_131_01.bvh): set HUECAP_DATA";
            return std::nullopt;
        }
        const auto rigs = huecap::test::make_blender_rigs("character", reason);
        if (!rigs) return std::nullopt;
        Retargeted out;
        huecap::MotionReadOptions o;
        o.scale = *huecap::metres_per_unit("cmu");
        out.source = huecap::read_motion(*data / "bvh/cmu_131_01.bvh", o);
        const huecap::Character character = huecap::import_character(*rigs / "character.fbx");
        out.pairing = huecap::pair_joints(out.source.skeleton, character.skeleton, huecap::builtin_name_maps());
        out.result = huecap::retarget(out.source, character.skeleton, out.pairing, {}, &out.report);
        return out;
    }();
    why = reason;
    return r ? &*r : nullptr;
}

#define REQUIRE_RETARGETED(r)          \
    std::string why_;                  \
    const Retargeted* r = retargeted(why_); \
    if (!r) GTEST_SKIP() << why_

double degrees(double radians) { return radians * 180.0 / M_PI; }

// Flexion at `knee`: the angle between thigh and shank directions.
double flexion(const std::vector<Eigen::Vector3d>& p, int hip, int knee, int ankle) {
    const Eigen::Vector3d a = (p[knee] - p[hip]).normalized(), b = (p[ankle] - p[knee]).normalized();
    return degrees(std::acos(std::clamp(a.dot(b), -1.0, 1.0)));
}

std::pair<int, int> joints_of(const Retargeted& r, const std::string& canonical) {
    return r.pairing.canonical.at(canonical);
}

TEST(Retarget, SchemesAreDetectedAndJointsPaired) {
    REQUIRE_RETARGETED(r);
    EXPECT_EQ(r->report.source_scheme, "cmu");
    EXPECT_EQ(r->report.target_scheme, "mixamo");
    EXPECT_EQ(r->report.mapped, 21);  // all canonical joints; Spine1 has no CMU counterpart
    ASSERT_EQ(r->report.unmapped.size(), 1u);
    EXPECT_EQ(r->report.unmapped[0], "mixamorig:Spine1");
    EXPECT_EQ(r->result.frame_count(), r->source.frame_count());
    EXPECT_EQ(r->result.rate, r->source.rate);
    std::cout << "leg length scale " << r->report.scale << ", floor offset " << r->report.floor_offset << " m\n";
}

TEST(Retarget, KneeFlexionFollowsTheSourceWithin2Degrees) {
    REQUIRE_RETARGETED(r);
    for (const char* side : {"l_", "r_"}) {
        const auto hip = joints_of(*r, std::string(side) + "hip"), knee = joints_of(*r, std::string(side) + "knee"),
                   ankle = joints_of(*r, std::string(side) + "ankle");
        double sum = 0, range_lo = 1e9, range_hi = -1e9;
        for (int f = 0; f < r->source.frame_count(); ++f) {
            const auto ps = huecap::world_positions(r->source, f);
            const auto pt = huecap::world_positions(r->result, f);
            const double s = flexion(ps, hip.first, knee.first, ankle.first);
            const double t = flexion(pt, hip.second, knee.second, ankle.second);
            sum += (s - t) * (s - t);
            range_lo = std::min(range_lo, s);
            range_hi = std::max(range_hi, s);
        }
        const double rms = std::sqrt(sum / r->source.frame_count());
        std::cout << side << "knee: source flexion " << range_lo << ".." << range_hi << " deg, RMS difference " << rms
                  << " deg\n";
        EXPECT_GT(range_hi - range_lo, 30.0);  // a walk: the curve has something to follow
        EXPECT_LT(rms, 2.0);
    }
}

TEST(Retarget, FeetStayOnTheFloorDuringStance) {
    REQUIRE_RETARGETED(r);
    const auto& src = r->source;
    const double rate = src.rate;
    const auto rest_t = r->result.skeleton.rest_positions();
    const auto rest_s = src.skeleton.rest_positions();
    int stance_frames = 0;
    double worst = 0, sum = 0;
    for (const char* side : {"l_", "r_"}) {
        const auto ankle = joints_of(*r, std::string(side) + "ankle");
        // Stance in the source: the ankle within 1.5 % of a leg length of its lowest and nearly
        // still (below 0.1 leg lengths per second horizontally).
        const auto hip = joints_of(*r, std::string(side) + "hip"), knee = joints_of(*r, std::string(side) + "knee");
        const double leg = (rest_s[knee.first] - rest_s[hip.first]).norm() + (rest_s[ankle.first] - rest_s[knee.first]).norm();
        double low = 1e9;
        std::vector<Eigen::Vector3d> a(src.frame_count());
        for (int f = 0; f < src.frame_count(); ++f) {
            a[f] = huecap::world_positions(src, f)[ankle.first];
            low = std::min(low, a[f].y());
        }
        for (int f = 1; f + 1 < src.frame_count(); ++f) {
            Eigen::Vector3d v = (a[f + 1] - a[f - 1]) * rate / 2;
            v.y() = 0;
            if (v.norm() > 0.1 * leg || a[f].y() > low + 0.015 * leg) continue;
            ++stance_frames;
            const double height = huecap::world_positions(r->result, f)[ankle.second].y() - rest_t[ankle.second].y();
            worst = std::max(worst, std::abs(height));
            sum += height;
        }
    }
    std::cout << "stance frames " << stance_frames << " (both feet), ankle height off the rest height: mean "
              << sum / std::max(stance_frames, 1) * 100 << " cm, worst " << worst * 100 << " cm\n";
    EXPECT_GT(stance_frames, 100);
    EXPECT_LT(worst, 0.02);
}

TEST(Retarget, APoseArmsFollowTPoseArms) {
    REQUIRE_RETARGETED(r);
    // The source rests in a T-pose, the target in an A-pose: after rest alignment the upper arms
    // point the same way in every frame.
    double worst = 0;
    for (const char* side : {"l_", "r_"}) {
        const auto shoulder = joints_of(*r, std::string(side) + "shoulder"), elbow = joints_of(*r, std::string(side) + "elbow");
        for (int f = 0; f < r->source.frame_count(); f += 7) {
            const auto ps = huecap::world_positions(r->source, f), pt = huecap::world_positions(r->result, f);
            const Eigen::Vector3d s = (ps[elbow.first] - ps[shoulder.first]).normalized();
            const Eigen::Vector3d t = (pt[elbow.second] - pt[shoulder.second]).normalized();
            worst = std::max(worst, degrees(std::acos(std::clamp(s.dot(t), -1.0, 1.0))));
        }
    }
    EXPECT_LT(worst, 0.5);
    // ...whereas copying local rotations without the alignment would leave them 45 degrees off.
    const auto rest = r->result.skeleton.rest_positions();
    const auto sh = joints_of(*r, "l_shoulder").second, el = joints_of(*r, "l_elbow").second;
    EXPECT_NEAR(degrees(std::asin(-(rest[el] - rest[sh]).normalized().y())), 45.0, 1.0);
}

TEST(Retarget, RootTranslationIsScaledByLegLength) {
    REQUIRE_RETARGETED(r);
    // The translation is carried at the midpoint of the hip joints.
    const auto lh = joints_of(*r, "l_hip"), rh = joints_of(*r, "r_hip");
    auto centre = [&](const huecap::Clip& c, int f, bool source) {
        const auto p = huecap::world_positions(c, f);
        return Eigen::Vector3d((p[source ? lh.first : lh.second] + p[source ? rh.first : rh.second]) / 2);
    };
    const int last = r->source.frame_count() - 1;
    const Eigen::Vector3d ds = centre(r->source, last, true) - centre(r->source, 0, true);
    const Eigen::Vector3d dt = centre(r->result, last, false) - centre(r->result, 0, false);
    EXPECT_GT(ds.norm(), 1.0);  // the take walks somewhere
    EXPECT_LT((dt - r->report.scale * ds).norm(), 1e-9);
    // Scale: the character's legs (0.86 m hip to ankle) over the CMU subject's.
    const auto rs = r->source.skeleton.rest_positions(), rt = r->result.skeleton.rest_positions();
    auto leg = [](const std::vector<Eigen::Vector3d>& p, int h, int k, int a) { return (p[k] - p[h]).norm() + (p[a] - p[k]).norm(); };
    const auto h = joints_of(*r, "l_hip"), k = joints_of(*r, "l_knee"), a = joints_of(*r, "l_ankle");
    EXPECT_NEAR(r->report.scale, leg(rt, h.second, k.second, a.second) / leg(rs, h.first, k.first, a.first), 0.05);
}

TEST(Retarget, UnmappedJointsStayAtRest) {
    REQUIRE_RETARGETED(r);
    const int spine1 = r->result.skeleton.find("mixamorig:Spine1");
    ASSERT_GE(spine1, 0);
    for (int f = 0; f < r->result.frame_count(); ++f)
        ASSERT_LT(r->result.rotation(f, spine1).angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
}

}  // namespace
