// The skinned preview draws a character's own mesh where linear blend skinning puts it: two boxes
// skinned to a two-joint arm, the forearm bent up 90 degrees. Expected places are worked out by
// hand (a rotation about the elbow), not by the skinning code.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "huecap/error.hpp"
#include "huecap/import/character.hpp"
#include "import/blender_rigs.hpp"
#include "huecap/render/renderer.hpp"
#include "huecap/render/skinned_mesh.hpp"
#include "huecap/render/take_render.hpp"

namespace {

using namespace huecap;
using namespace huecap::render;

const Eigen::Vector3d kShoulder(0.0, 1.0, 0.0), kElbow(0.5, 1.0, 0.0);
constexpr double kHalf = 0.06;  // half thickness of both boxes

// Adds an axis-aligned box from x0 to x1 along the arm, bound fully to `joint`.
void add_box(SkinnedMesh& mesh, double x0, double x1, int joint) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (int k = 0; k < 8; ++k) {
        mesh.positions.emplace_back(float(k & 1 ? x1 : x0), float(1.0 + (k & 2 ? kHalf : -kHalf)),
                                    float(k & 4 ? kHalf : -kHalf));
        mesh.joints.push_back({joint, 0, 0, 0});
        mesh.weights.push_back({1.f, 0.f, 0.f, 0.f});
    }
    // Twelve triangles over the eight corners (normals come from the triangles).
    const std::uint32_t faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                       {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& f : faces)
        for (std::uint32_t i : {f[0], f[1], f[2], f[0], f[2], f[3]}) mesh.indices.push_back(base + i);
}

Character two_box_arm() {
    Character c;
    c.skeleton.joints = {{"shoulder", kNoParent, kShoulder, {}, {}},
                         {"elbow", 0, kElbow - kShoulder, {}, Eigen::Vector3d(0.5, 0, 0)}};
    SkinnedMesh mesh;
    mesh.name = "arm";
    mesh.base_colour = Eigen::Vector4f(0.8f, 0.1f, 0.05f, 1.f);  // linear
    add_box(mesh, -0.1, 0.5, 0);
    add_box(mesh, 0.5, 1.0, 1);
    c.meshes.push_back(mesh);
    return c;
}

// The forearm turned +90 degrees about Z at the elbow: it points up.
std::vector<Eigen::Isometry3d> bent_pose() {
    std::vector<Eigen::Isometry3d> world(2);
    world[0] = Eigen::Translation3d(kShoulder) * Eigen::Isometry3d::Identity();
    world[1] = Eigen::Translation3d(kElbow) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
    return world;
}

// Where the bent forearm's point at (x, y, z) of the rest pose goes, by hand: (dx, dy) -> (-dy, dx).
Eigen::Vector3d bent(const Eigen::Vector3d& rest) {
    const Eigen::Vector3d d = rest - kElbow;
    return kElbow + Eigen::Vector3d(-d.y(), d.x(), d.z());
}

std::vector<Eigen::Vector3d> box_corners(double x0, double x1, bool bend) {
    std::vector<Eigen::Vector3d> out;
    for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d p(k & 1 ? x1 : x0, 1.0 + (k & 2 ? kHalf : -kHalf), k & 4 ? kHalf : -kHalf);
        out.push_back(bend ? bent(p) : p);
    }
    return out;
}

// Pixels inside the projected outline of a set of boxes (each the convex hull of its corners).
cv::Mat silhouette(const Camera& cam, const std::vector<std::vector<Eigen::Vector3d>>& boxes) {
    cv::Mat mask = cv::Mat::zeros(cam.height, cam.width, CV_8U);
    for (const auto& corners : boxes) {
        std::vector<cv::Point> pts, hull;
        for (const auto& c : corners) {
            const Eigen::Vector2d p = cam.project(c);
            pts.emplace_back(int(std::lround(p.x())), int(std::lround(p.y())));
        }
        cv::convexHull(pts, hull);
        cv::fillConvexPoly(mask, hull, 255);
    }
    return mask;
}

Scene flat_scene() {
    Scene scene;
    scene.ground.visible = false;
    scene.background = Colour(51 / 255.f, 77 / 255.f, 102 / 255.f);
    scene.lighting.directional = 0.f;
    scene.lighting.specular = 0.f;
    scene.lighting.sky_ambient = scene.lighting.ground_ambient = 1.f;
    return scene;
}

bool is_background(const cv::Vec3b& p) { return p == cv::Vec3b(102, 77, 51); }

// Mesh colour: the base colour 0.8, 0.1, 0.05 linear is about (231, 89, 63) in sRGB.
bool is_mesh(const cv::Vec3b& p) {
    return std::abs(p[2] - 231) <= 3 && std::abs(p[1] - 89) <= 3 && std::abs(p[0] - 63) <= 3;
}

TEST(SkinnedMesh, VerticesFollowTheirJointsAndBlendBetweenThem) {
    Character c = two_box_arm();
    SkinnedMesh& m = c.meshes[0];
    // One vertex shared half and half by the two joints.
    m.positions.push_back(Eigen::Vector3f(1.0f, 1.0f, 0.0f));
    m.joints.push_back({0, 1, 0, 0});
    m.weights.push_back({0.5f, 0.5f, 0.f, 0.f});
    const TriangleMesh out = skin_mesh(m, skinning_transforms(c.skeleton, bent_pose()));
    ASSERT_EQ(out.positions.size(), m.positions.size());
    ASSERT_EQ(out.normals.size(), m.positions.size());
    for (int v = 0; v < 8; ++v)  // upper arm: bound to the unmoved shoulder
        EXPECT_LT((out.positions[v].cast<double>() - m.positions[v].cast<double>()).norm(), 1e-6);
    for (int v = 8; v < 16; ++v)
        EXPECT_LT((out.positions[v].cast<double>() - bent(m.positions[v].cast<double>())).norm(), 1e-6);
    const Eigen::Vector3d half = 0.5 * (Eigen::Vector3d(1, 1, 0) + bent({1, 1, 0}));
    EXPECT_LT((out.positions[16].cast<double>() - half).norm(), 1e-6);
    EXPECT_NEAR(out.colour.x(), 231 / 255.f, 2 / 255.f);
}

TEST(SkinnedMesh, RejectsJointsOutsideTheSkeleton) {
    Character c = two_box_arm();
    c.meshes[0].joints[3][0] = 7;
    EXPECT_THROW(skin_mesh(c.meshes[0], skinning_transforms(c.skeleton, bent_pose())), Error);
}

TEST(SkinnedPreview, MeshCoversTheJointsAndTheBentPartAndNothingElse) {
    const Character c = two_box_arm();
    Renderer renderer(RenderQuality{1, 1, 24});  // no anti-aliasing: exact edge colours
    const Camera cam = look_at({0.4, 1.3, 2.5}, {0.4, 1.2, 0}, 40, 320, 240);
    Scene scene = flat_scene();
    add_skinned_character(scene, c, bent_pose());
    const cv::Mat image = renderer.render(scene, cam);

    auto pixel = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector2d q = cam.project(p);
        return image.at<cv::Vec3b>(int(std::lround(q.y())), int(std::lround(q.x())));
    };
    // Joints are inside the mesh.
    EXPECT_TRUE(is_mesh(pixel(kShoulder)));
    EXPECT_TRUE(is_mesh(pixel(kElbow)));
    // The forearm's far end went up, and its rest place is empty.
    EXPECT_TRUE(is_mesh(pixel(bent({0.95, 1.0, 0.0})))) << "bent forearm tip";
    EXPECT_TRUE(is_mesh(pixel(bent({0.75, 1.0, kHalf}))));
    EXPECT_TRUE(is_background(pixel({0.95, 1.0, 0.0}))) << "forearm left at rest";

    // Every pixel: mesh inside the expected outline (away from its edge), background outside.
    const cv::Mat expected = silhouette(cam, {box_corners(-0.1, 0.5, false), box_corners(0.5, 1.0, true)});
    cv::Mat inner, outer;
    cv::erode(expected, inner, cv::Mat(), {-1, -1}, 2);
    cv::dilate(expected, outer, cv::Mat(), {-1, -1}, 2);
    int inside = 0, wrong_inside = 0, wrong_outside = 0;
    for (int y = 0; y < image.rows; ++y)
        for (int x = 0; x < image.cols; ++x) {
            const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
            if (inner.at<uchar>(y, x)) {
                ++inside;
                wrong_inside += !is_mesh(p);
            } else if (!outer.at<uchar>(y, x)) {
                wrong_outside += !is_background(p);
            }
        }
    EXPECT_GT(inside, 1000);  // the arm fills a good part of the picture
    EXPECT_EQ(wrong_inside, 0);
    EXPECT_EQ(wrong_outside, 0);
}

// Through the take renderer: a clip with the character's joint names (and one extra joint the
// character lacks) bends the mesh instead of drawing the stick figure.
TEST(SkinnedPreview, TakeRendererDrawsTheCharacterPosedByTheClip) {
    auto character = std::make_shared<Character>(two_box_arm());
    Clip clip;
    clip.skeleton = character->skeleton;
    clip.skeleton.joints.push_back({"hand", 1, Eigen::Vector3d(0.5, 0, 0), {}, {}});
    clip.rate = 30;
    clip.resize(2);
    clip.rotation(1, 1) = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));

    TakeRenderOptions options;
    options.width = 320;
    options.height = 240;
    options.overlay = false;
    options.quality = RenderQuality{1, 1, 24};
    options.view.azimuth_deg = 0;
    options.view.elevation_deg = 0;
    options.character = character;
    TakeRenderer take(clip, options);
    ASSERT_EQ(take.frame_count(), 2);
    std::vector<cv::Mat> images{take.render(0), take.render(1)};

    // The camera frames the whole take, so both frames share it: the arm lies flat at frame 0
    // and has its forearm up at frame 1. The mesh is shaded, so it is found by its red hue.
    auto red_box = [](const cv::Mat& im) {
        cv::Mat red(im.rows, im.cols, CV_8U);
        for (int y = 0; y < im.rows; ++y)
            for (int x = 0; x < im.cols; ++x) {
                const cv::Vec3b p = im.at<cv::Vec3b>(y, x);
                red.at<uchar>(y, x) = (p[2] > p[1] + 60 && p[2] > p[0] + 60) ? 255 : 0;
            }
        return std::make_pair(cv::boundingRect(red), cv::countNonZero(red));
    };
    const auto [flat, flat_count] = red_box(images[0]);
    const auto [up, up_count] = red_box(images[1]);
    EXPECT_GT(flat_count, 300);
    EXPECT_GT(up_count, 300);
    EXPECT_GT(flat.width, 3 * flat.height) << "arm lying flat";
    EXPECT_GT(up.height, 3 * flat.height) << "forearm raised";
    EXPECT_LT(up.width, 0.75 * flat.width);
}

// The Blender-made test character (tests/import/blender_rigs.hpp) (Mixamo names, A-pose, boxes skinned to the
// bones), made once per build tree; skipped with the reason when Blender is missing.
std::optional<std::filesystem::path> blender_character() {
    static std::string why;
    static const auto dir = huecap::test::make_blender_rigs("character", why);
    if (!dir) std::cerr << why << "\n";
    return dir;
}

// Its own mesh, in its rest pose through a known camera, covers every joint's projection except
// the ends of chains (tips of fingers, toes and head sit on the mesh's surface) and leaves most of
// the picture clear.
TEST(SkinnedPreview, BlenderCharacterCoversItsJointsAtRest) {
    const auto dir = blender_character();
    if (!dir) GTEST_SKIP() << "no Blender-made character";
    const Character c = import_character(*dir / "character.glb");
    ASSERT_FALSE(c.meshes.empty());
    std::vector<Eigen::Isometry3d> rest;
    for (const auto& p : c.skeleton.rest_positions()) rest.emplace_back(Eigen::Translation3d(p));
    const auto joints = c.skeleton.rest_positions();
    Eigen::Vector3d lo = joints[0], hi = joints[0];
    for (const auto& p : joints) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    const Camera cam = look_at(centre + Eigen::Vector3d(0, 0, 2.2 * (hi - lo).maxCoeff()), centre, 40, 320, 240);
    Scene scene = flat_scene();
    add_skinned_character(scene, c, rest);
    Renderer renderer(RenderQuality{1, 1, 24});
    const cv::Mat image = renderer.render(scene, cam);

    int inner = 0, covered = 0;
    for (int j = 0; j < c.skeleton.joint_count(); ++j) {
        if (c.skeleton.children(j).empty()) continue;
        ++inner;
        const Eigen::Vector2d q = cam.project(joints[j]);
        const bool on = !is_background(image.at<cv::Vec3b>(int(std::lround(q.y())), int(std::lround(q.x()))));
        covered += on;
        EXPECT_TRUE(on) << c.skeleton.joints[j].name << " at " << q.transpose() << " is not covered";
    }
    EXPECT_GT(inner, 10);
    cv::Mat clear;
    cv::inRange(image, cv::Scalar(102, 77, 51), cv::Scalar(102, 77, 51), clear);
    EXPECT_GT(cv::countNonZero(clear), image.total() / 2) << "the character fills the whole picture";
}

std::string huecap_cmd(const std::string& args) {
    return huecap::test::shell_quote(huecap::test::huecap_exe().string()) + " " + args;
}

// Pixels of the character's blue shirt (no other part of the preview is that blue).
int shirt_pixels(const std::filesystem::path& png) {
    const cv::Mat im = cv::imread(png.string());
    if (im.empty()) return -1;
    int n = 0;
    for (int y = 0; y < im.rows; ++y)
        for (int x = 0; x < im.cols; ++x) {
            const cv::Vec3b p = im.at<cv::Vec3b>(y, x);
            n += p[0] > p[2] + 60;
        }
    return n;
}

// `huecap render` on the character file draws its mesh (--sticks: the stick figure), and so
// does a BVH motion rendered `--onto` the character.
TEST(SkinnedPreviewCli, RendersTheCharactersOwnMesh) {
    const auto dir = blender_character();
    if (!dir) GTEST_SKIP() << "no Blender-made character";
    const auto out = huecap::test::scratch_dir("skinned_preview_cli");
    const std::string glb = huecap::test::shell_quote((*dir / "character.glb").string());
    const std::string common = " --size 320x240 --last 0 --no-overlay";
    auto r = huecap::test::run_command(huecap_cmd("render " + glb + " -o " + (out / "mesh").string() + common));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("skinned mesh"), std::string::npos) << r.output;
    r = huecap::test::run_command(huecap_cmd("render " + glb + " --sticks -o " + (out / "sticks").string() + common));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const int mesh = shirt_pixels(out / "mesh" / "frame_000001.png");
    const int sticks = shirt_pixels(out / "sticks" / "frame_000001.png");
    EXPECT_GT(mesh, 1000);
    EXPECT_EQ(sticks, 0);

    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    r = huecap::test::run_command(huecap_cmd("render " + huecap::test::shell_quote(bvh.string()) + " --onto " +
                                             huecap::test::shell_quote((*dir / "character.fbx").string()) +
                                             " -o " + (out / "onto").string() +
                                             " --size 320x240 --first 200 --last 200 --no-overlay"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_GT(shirt_pixels(out / "onto" / "frame_000201.png"), 1000);
}

}  // namespace
