// BVH reader: the CMU file with its mixed channel orders against forward kinematics computed
// here from the raw text, the conventions (position channels replace offsets, channel order,
// scale, rate), and malformed files refused with the line.
#include <cmath>
#include <fstream>
#include <sstream>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/read.hpp"
#include "support/test_support.hpp"

namespace {

using huecap::Clip;
using huecap::parse_bvh;

constexpr const char* kCmu = "bvh/cmu_131_01.bvh";

// The numbers on motion line `frame` (0-based) of a BVH file, read plainly.
std::vector<double> raw_motion_line(const std::filesystem::path& path, int frame) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line) && line.rfind("Frame Time", 0) != 0) {
    }
    for (int f = 0; f <= frame; ++f) std::getline(in, line);
    std::istringstream s(line);
    std::vector<double> v;
    double x;
    while (s >> x) v.push_back(x);
    return v;
}

// World joint positions from raw channel values with 4x4 matrices, one channel at a time:
// an independent reading of the BVH convention.
std::vector<Eigen::Vector3d> reference_positions(const huecap::Skeleton& skel, const std::vector<double>& values) {
    std::vector<Eigen::Matrix4d> world(skel.joints.size());
    std::vector<Eigen::Vector3d> out;
    std::size_t k = 0;
    for (std::size_t j = 0; j < skel.joints.size(); ++j) {
        const huecap::Joint& joint = skel.joints[j];
        Eigen::Vector3d t = joint.offset;
        Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
        for (huecap::Channel c : joint.channels) {
            const int axis = static_cast<int>(huecap::channel_axis(c));
            const double v = values.at(k++);
            if (huecap::is_rotation(c))
                r = r * Eigen::AngleAxisd(v * M_PI / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
            else
                t[axis] = v;
        }
        Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
        local.topLeftCorner<3, 3>() = r;
        local.topRightCorner<3, 1>() = t;
        world[j] = joint.parent < 0 ? local : Eigen::Matrix4d(world[joint.parent] * local);
        out.push_back(world[j].topRightCorner<3, 1>());
    }
    EXPECT_EQ(k, values.size());
    return out;
}

TEST(BvhReader, CmuFileHasTheDocumentedShape) {
    HUECAP_REQUIRE_DATA(path, kCmu);
    const Clip clip = huecap::read_bvh(path);
    EXPECT_EQ(clip.joint_count(), 31);
    EXPECT_EQ(clip.frame_count(), 994);
    EXPECT_DOUBLE_EQ(clip.rate, 120.0);  // Frame Time .0083333
    EXPECT_EQ(clip.skeleton.joints[0].name, "Hips");
    int end_sites = 0, zxy = 0, zyx = 0;
    std::size_t channels = 0;
    for (const huecap::Joint& j : clip.skeleton.joints) {
        end_sites += j.end_site ? 1 : 0;
        channels += j.channels.size();
        const std::string order = huecap::order_name(j.rotation_order());
        zxy += order == "ZXY";
        zyx += order == "ZYX";
    }
    EXPECT_EQ(end_sites, 7);
    EXPECT_EQ(channels, 6u + 30u * 3u);
    EXPECT_EQ(zxy + zyx, 31);  // both orders are present in this file
    EXPECT_GT(zxy, 0);
    EXPECT_GT(zyx, 0);
    const int left_hip = clip.skeleton.find("LeftHip");
    ASSERT_GE(left_hip, 0);
    EXPECT_EQ(clip.skeleton.joints[left_hip].offset, Eigen::Vector3d(1.24777, -1.64261, 0.71711));
    EXPECT_EQ(huecap::read_motion(path).frame_count(), 994);
}

TEST(BvhReader, CmuWorldPositionsMatchAnIndependentForwardKinematics) {
    HUECAP_REQUIRE_DATA(path, kCmu);
    const Clip clip = huecap::read_bvh(path);
    const double height = clip.skeleton.rest_height();
    ASSERT_GT(height, 20.0);  // CMU units: about 30 for a person
    for (int frame : {0, 1, 250, 600, 993}) {
        SCOPED_TRACE(frame);
        const auto expected = reference_positions(clip.skeleton, raw_motion_line(path, frame));
        const auto got = huecap::world_positions(clip, frame);
        for (std::size_t j = 0; j < got.size(); ++j) ASSERT_LT((got[j] - expected[j]).norm(), 1e-9 * height) << j;
    }
}

TEST(BvhReader, ScaleConvertsEveryLength) {
    HUECAP_REQUIRE_DATA(path, kCmu);
    const double cmu = 0.0254 / 0.45;
    const Clip units = huecap::read_bvh(path);
    const Clip metres = huecap::read_bvh(path, {cmu});
    EXPECT_NEAR(metres.skeleton.rest_height(), units.skeleton.rest_height() * cmu, 1e-12);
    for (int frame : {0, 500}) {
        const auto a = huecap::world_positions(units, frame);
        const auto b = huecap::world_positions(metres, frame);
        for (std::size_t j = 0; j < a.size(); ++j) EXPECT_LT((a[j] * cmu - b[j]).norm(), 1e-12);
    }
    EXPECT_GT(metres.skeleton.rest_height(), 1.2);  // a person (toe to head joint), in metres
    EXPECT_LT(metres.skeleton.rest_height(), 2.2);
}

TEST(BvhReader, SkeletonTemplateNeedsNoMotion) {
    HUECAP_REQUIRE_DATA(path, kCmu);
    const huecap::Skeleton full = huecap::read_bvh(path).skeleton;
    const huecap::Skeleton only = huecap::read_bvh_skeleton(path);
    ASSERT_EQ(only.joint_count(), full.joint_count());
    for (int j = 0; j < only.joint_count(); ++j) {
        EXPECT_EQ(only.joints[j].name, full.joints[j].name);
        EXPECT_EQ(only.joints[j].parent, full.joints[j].parent);
        EXPECT_EQ(only.joints[j].offset, full.joints[j].offset);
        EXPECT_EQ(only.joints[j].channels, full.joints[j].channels);
    }
    const std::string text = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n End Site\n {\n OFFSET 0 1 0\n }\n}\n";
    EXPECT_EQ(huecap::parse_bvh_skeleton(text, "t.bvh").rest_height(), 1.0);
}

TEST(BvhReader, PositionChannelsReplaceTheOffsetAndRotationsComposeInOrder) {
    // Child: six channels, offset (5, 0, 0) that the channels replace. Tip: rotated by
    // X 90 then Y 90 (R = Rx * Ry), so its end site (0, 0, 1) lands at Rx(Ry(0, 0, 1)).
    const std::string text =
        "HIERARCHY\r\nROOT Root\r\n{\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n"
        "\tJOINT Child Joint\r\n\t{\r\n\t\tOFFSET 5 0 0\r\n\t\tCHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\r\n"
        "\t\tJOINT Tip{\r\n\t\t\tOFFSET 0 1 0\r\n\t\t\tCHANNELS 2 Xrotation Yrotation\r\n"
        "\t\t\tEnd Site\r\n\t\t\t{\r\n\t\t\t\tOFFSET 0 0 1\r\n\t\t\t}\r\n\t\t}\r\n\t}\r\n}\r\n"
        "MOTION\r\nFrames:\t2\r\nFrame Time:\t0.04\r\n"
        "1 2 3 0 0 0 0 2 0 0 0 0 90 90\r\n"
        "\t0 0 0 0 0 0 +0 0 .5 0 0 0 0 0\r\n";
    const Clip clip = parse_bvh(text, "six.bvh");
    ASSERT_EQ(clip.joint_count(), 3);
    EXPECT_EQ(clip.skeleton.joints[1].name, "Child Joint");
    EXPECT_DOUBLE_EQ(clip.rate, 25.0);
    const auto p = huecap::world_positions(clip, 0);
    EXPECT_LT((p[1] - Eigen::Vector3d(1, 4, 3)).norm(), 1e-12);  // (1,2,3) + (0,2,0), offset 5 ignored
    EXPECT_LT((p[2] - Eigen::Vector3d(1, 5, 3)).norm(), 1e-12);
    std::vector<Eigen::Isometry3d> world;
    huecap::world_transforms(clip, 0, world);
    const Eigen::Vector3d tip_end = world[2] * Eigen::Vector3d(0, 0, 1);
    const Eigen::Vector3d expected_dir =
        Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) * (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(0, 0, 1));
    EXPECT_LT((tip_end - p[2] - expected_dir).norm(), 1e-12);
    EXPECT_LT((huecap::world_positions(clip, 1)[1] - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-12);
}

TEST(BvhReader, RateComesFromFrameTimeSnappedOnlyWhenThePrintedDigitsAgree) {
    auto rate = [](const std::string& frame_time) {
        return parse_bvh("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: " +
                             frame_time + "\n5\n",
                         "r.bvh")
            .rate;
    };
    EXPECT_DOUBLE_EQ(rate(".0083333"), 120.0);
    EXPECT_DOUBLE_EQ(rate("0.033333"), 30.0);
    EXPECT_DOUBLE_EQ(rate("0.0333"), 30.0);
    EXPECT_DOUBLE_EQ(rate("0.0125"), 80.0);
    EXPECT_DOUBLE_EQ(rate("0.0123"), 1.0 / 0.0123);  // 81.3 Hz: no whole rate prints as 0.0123
    EXPECT_DOUBLE_EQ(rate("0.03336"), 1.0 / 0.03336);  // 29.98 Hz, not 30
}

struct BadBvh {
    const char* name;
    std::string text;
    int line;
    const char* what;
};

const std::string kGoodHierarchy =
    "HIERARCHY\n"                                              // 1
    "ROOT Hips\n"                                              // 2
    "{\n"                                                      // 3
    "  OFFSET 0 0 0\n"                                         // 4
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "  JOINT Leg\n"                                            // 6
    "  {\n"                                                    // 7
    "    OFFSET 0 -1 0\n"                                      // 8
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"           // 9
    "    End Site\n"                                           // 10
    "    {\n"                                                  // 11
    "      OFFSET 0 -1 0\n"                                    // 12
    "    }\n"                                                  // 13
    "  }\n"                                                    // 14
    "}\n";                                                     // 15

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
}

TEST(BvhReader, MalformedFilesGiveTheLineAndWhatWasExpected) {
    const std::string motion = "MOTION\nFrames: 2\nFrame Time: 0.01\n";  // lines 16-18
    const std::string row = "1 2 3 4 5 6 7 8 9\n";
    const BadBvh cases[] = {
        {"empty", "", 1, "HIERARCHY"},
        {"no hierarchy", "ROOT Hips\n", 1, "HIERARCHY"},
        {"missing open brace", replaced(kGoodHierarchy, "  {\n", "") + motion + row + row, 7, "'{'"},
        {"missing close brace", replaced(kGoodHierarchy, "  }\n}\n", "}\n") + motion + row + row, 15, "not closed"},
        {"ends inside the hierarchy", kGoodHierarchy.substr(0, 60), 5, "channel names"},
        {"file ends in a joint", kGoodHierarchy.substr(0, kGoodHierarchy.size() - 2), 15, "not closed"},
        {"non-numeric offset", replaced(kGoodHierarchy, "0 -1 0\n    CH", "0 minus1 0\n    CH"), 8, "OFFSET"},
        {"seven channels", replaced(kGoodHierarchy, "CHANNELS 3", "CHANNELS 7"), 9, "0 to 6"},
        {"unknown channel", replaced(kGoodHierarchy, "Xrotation Yrotation\n    End", "Wrotation Yrotation\n    End"), 9, "channel names"},
        {"repeated channel", replaced(kGoodHierarchy, "Xrotation Yrotation\n    End", "Zrotation Yrotation\n    End"), 9, "repeats"},
        {"repeated joint name", replaced(kGoodHierarchy, "JOINT Leg", "JOINT Hips"), 6, "repeats"},
        {"End without Site", replaced(kGoodHierarchy, "End Site", "End Sight"), 10, "End Site"},
        {"unknown keyword", replaced(kGoodHierarchy, "  OFFSET 0 0 0\n", "  OFSET 0 0 0\n"), 4, "OFSET"},
        {"no MOTION", kGoodHierarchy, 16, "MOTION"},
        {"too few values", kGoodHierarchy + motion + row + "1 2 3 4 5 6 7 8\n", 20, "found 8"},
        {"too many values", kGoodHierarchy + motion + "1 2 3 4 5 6 7 8 9 10\n" + row, 19, "found more"},
        {"non-numeric value", kGoodHierarchy + motion + row + "1 2 3 4 five 6 7 8 9\n", 20, "'five'"},
        {"glued value", kGoodHierarchy + motion + "1 2 3 4 5 6 7 8 9x\n" + row, 19, "'9x'"},
        {"non-finite value", kGoodHierarchy + motion + "1 2 3 4 5 6 7 8 inf\n" + row, 19, "'inf'"},
        {"truncated motion", kGoodHierarchy + motion + row, 20, "1 of 2 frames"},
        {"extra motion", kGoodHierarchy + motion + row + row + row, 21, "more motion lines"},
        {"absurd frame count", kGoodHierarchy + "MOTION\nFrames: 2000000000\nFrame Time: 0.01\n" + row, 17, "bytes of motion"},
        {"negative frame count", kGoodHierarchy + "MOTION\nFrames: -3\nFrame Time: 0.01\n" + row, 17, "non-negative"},
        {"zero frame time", kGoodHierarchy + "MOTION\nFrames: 1\nFrame Time: 0\n" + row, 18, "positive"},
        {"no frame time", kGoodHierarchy + "MOTION\nFrames: 1\n" + row, 18, "Frame"},
    };
    for (const BadBvh& c : cases) {
        SCOPED_TRACE(c.name);
        try {
            parse_bvh(c.text, "bad.bvh");
            ADD_FAILURE() << "no error";
        } catch (const huecap::ParseError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find("bad.bvh: line " + std::to_string(c.line) + ":"), std::string::npos) << message;
            EXPECT_NE(message.find(c.what), std::string::npos) << message;
        }
    }
    EXPECT_NO_THROW(parse_bvh(kGoodHierarchy + motion + row + row + "\n\n", "good.bvh"));
}

TEST(BvhReader, EveryPrefixOfARealFileFailsCleanlyOrParses) {
    HUECAP_REQUIRE_DATA(path, kCmu);
    const std::string text = huecap::read_file(path);
    // Cut inside the hierarchy, the motion header and the motion lines: never a crash, and a
    // located error unless the cut falls after the last value.
    for (std::size_t cut = 0; cut < text.size(); cut += cut < 8000 ? 37 : 49999) {
        try {
            parse_bvh(std::string_view(text).substr(0, cut), "cut.bvh");
            ADD_FAILURE() << "cut at " << cut << " parsed";
        } catch (const huecap::ParseError& e) {
            EXPECT_NE(std::string(e.what()).find("cut.bvh: line "), std::string::npos) << e.what();
        }
    }
}

}  // namespace
