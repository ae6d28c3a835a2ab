// The body mesh: shapes where the bones are, closed and facing outwards, bound to the right
// joints, and posed by linear blend skinning like an engine would.
#include <cmath>
#include <map>

#include "clip_fixtures.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/body_mesh.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

using test::make_joint;
using test::make_mixed_clip;

Skeleton one_bone(double length) {
    Skeleton s;
    s.joints.push_back(make_joint("a", kNoParent, {0, 0, 0}, default_channels(true)));
    s.joints.push_back(make_joint("b", 0, {0, length, 0}, default_channels(false)));
    return s;
}

// Volume enclosed by the triangles (divergence theorem): positive when they face outwards.
double signed_volume(const BodyMesh& m) {
    double v = 0;
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
        const Eigen::Vector3d a = m.positions[m.indices[i]].cast<double>();
        const Eigen::Vector3d b = m.positions[m.indices[i + 1]].cast<double>();
        const Eigen::Vector3d c = m.positions[m.indices[i + 2]].cast<double>();
        v += a.dot(b.cross(c)) / 6.0;
    }
    return v;
}

// Closed and consistently wound: every directed edge appears once and its reverse once.
void expect_closed(const BodyMesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (std::size_t i = 0; i < m.indices.size(); i += 3)
        for (int k = 0; k < 3; ++k) ++edges[{m.indices[i + k], m.indices[i + (k + 1) % 3]}];
    for (const auto& [e, n] : edges) {
        ASSERT_EQ(n, 1) << "edge " << e.first << "-" << e.second << " used " << n << " times the same way";
        ASSERT_EQ(edges.count({e.second, e.first}), 1u) << "open edge " << e.first << "-" << e.second;
    }
}

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return (p - (a + t * (b - a))).norm();
}

TEST(BodyMesh, CapsuleSurroundsTheBoneAtOneRadius) {
    const double length = 0.5;
    BodyMeshOptions o;
    const BodyMesh m = build_body_mesh(one_bone(length), o);
    // size = 0.5, radius = clamp(0.16 * 0.5, 0.02 * 0.5, 0.035 * 0.5) = 0.0175
    const double r = 0.035 * length;
    ASSERT_EQ(m.vertex_count(), 2 + 2 * o.cap_rings * o.segments);
    ASSERT_EQ(m.triangle_count(), 2 * o.segments + 2 * o.segments * (2 * o.cap_rings - 1));
    const Eigen::Vector3d a(0, 0, 0), b(0, length, 0);
    for (int i = 0; i < m.vertex_count(); ++i) {
        const Eigen::Vector3d p = m.positions[i].cast<double>();
        ASSERT_NEAR(distance_to_segment(p, a, b), r, 1e-6) << "vertex " << i;
        // The normal points from the bone's axis to the vertex.
        const double t = std::clamp(p.y() / length, 0.0, 1.0);
        const Eigen::Vector3d outward = (p - (a + t * (b - a))).normalized();
        ASSERT_GT(m.normals[i].cast<double>().dot(outward), 0.999) << "vertex " << i;
        ASSERT_NEAR(m.normals[i].norm(), 1.0f, 1e-6f);
        ASSERT_EQ(m.joints[i][0], 0);
        ASSERT_EQ(m.weights[i], Eigen::Vector4f(1, 0, 0, 0));
    }
    expect_closed(m);
    // A polygonal capsule encloses a little less than the round one.
    const double exact = M_PI * r * r * length + 4.0 / 3.0 * M_PI * r * r * r;
    EXPECT_LT(signed_volume(m), exact);
    EXPECT_GT(signed_volume(m), 0.9 * exact);
}

TEST(BodyMesh, BoxIsTheBoneLongAndTwoRadiiWide) {
    const double length = 0.5, r = 0.035 * length;
    BodyMeshOptions o;
    o.style = BodyMeshStyle::Box;
    const BodyMesh m = build_body_mesh(one_bone(length), o);
    ASSERT_EQ(m.vertex_count(), 24);
    ASSERT_EQ(m.triangle_count(), 12);
    EXPECT_NEAR(signed_volume(m), 4 * r * r * length, 1e-9);
    for (int i = 0; i < m.vertex_count(); ++i) {
        EXPECT_GE(m.positions[i].y(), -1e-7);
        EXPECT_LE(m.positions[i].y(), length + 1e-7);
        EXPECT_NEAR(std::hypot(m.positions[i].x(), m.positions[i].z()), std::sqrt(2.0) * r, 1e-6);
    }
    // Faces are flat: each face's four vertices share its normal, which points away from the centre.
    for (std::size_t i = 0; i < m.indices.size(); ++i) {
        const auto v = m.indices[i];
        const Eigen::Vector3d from_centre = m.positions[v].cast<double>() - Eigen::Vector3d(0, length / 2, 0);
        EXPECT_GT(m.normals[v].cast<double>().dot(from_centre), 0);
    }
}

TEST(BodyMesh, OneShapePerBoneOfSomeLengthBoundToItsParentJoint) {
    const Skeleton s = make_mixed_clip(1).skeleton;
    BodyMeshOptions o;
    const BodyMesh m = build_body_mesh(s, o);
    // Bones: every parent->child pair and joint->End Site, minus Hips->HipHelper (zero length).
    int bones = 0;
    for (int j = 0; j < s.joint_count(); ++j) bones += static_cast<int>(s.children(j).size()) + (s.joints[j].end_site ? 1 : 0);
    bones -= 1;
    const int per_capsule = 2 + 2 * o.cap_rings * o.segments;
    ASSERT_EQ(m.vertex_count(), bones * per_capsule);
    EXPECT_GT(signed_volume(m), 0);
    // Vertices come in capsules; each capsule belongs to one joint and lies around one of its bones.
    const auto rest = s.rest_positions();
    for (int c = 0; c < bones; ++c) {
        const int joint = m.joints[c * per_capsule][0];
        std::vector<Eigen::Vector3d> ends;
        for (int k : s.children(joint)) ends.push_back(rest[k]);
        if (s.joints[joint].end_site) ends.push_back(rest[joint] + *s.joints[joint].end_site);
        double best = 1e9;
        for (const auto& e : ends) {
            double worst = 0;
            for (int v = c * per_capsule; v < (c + 1) * per_capsule; ++v) {
                ASSERT_EQ(m.joints[v][0], joint);
                worst = std::max(worst, distance_to_segment(m.positions[v].cast<double>(), rest[joint], e));
            }
            best = std::min(best, worst);
        }
        EXPECT_LT(best, 0.035 * s.rest_height() + 1e-6) << "capsule " << c << " of " << s.joints[joint].name;
    }
}

TEST(BodyMesh, NoneAndDegenerateSkeletonsGiveNoMesh) {
    BodyMeshOptions o;
    o.style = BodyMeshStyle::None;
    EXPECT_TRUE(build_body_mesh(one_bone(1.0), o).empty());
    EXPECT_TRUE(build_body_mesh(one_bone(0.0)).empty());
    o.style = BodyMeshStyle::Capsule;
    o.segments = 2;
    EXPECT_THROW(build_body_mesh(one_bone(1.0), o), Error);
    EXPECT_EQ(parse_body_mesh_style("box"), BodyMeshStyle::Box);
    EXPECT_EQ(parse_body_mesh_style(body_mesh_style_name(BodyMeshStyle::None)), BodyMeshStyle::None);
    EXPECT_THROW(parse_body_mesh_style("sphere"), Error);
}

TEST(BodyMesh, PosedMeshMovesRigidlyWithItsJoints) {
    const Clip clip = make_mixed_clip(20);
    const BodyMesh mesh = build_body_mesh(clip.skeleton);
    const auto ibm = rest_inverse_bind_matrices(clip.skeleton);
    const auto rest = clip.skeleton.rest_positions();
    std::vector<Eigen::Vector3f> p, n;

    // In the rest pose nothing moves.
    std::vector<Eigen::Isometry3d> rest_world(rest.size(), Eigen::Isometry3d::Identity());
    for (std::size_t j = 0; j < rest.size(); ++j) rest_world[j].translation() = rest[j];
    pose_body_mesh(mesh, rest_world, ibm, p, n);
    for (int v = 0; v < mesh.vertex_count(); ++v) ASSERT_LT((p[v] - mesh.positions[v]).norm(), 1e-6f);

    for (int f : {0, 7, 19}) {
        std::vector<Eigen::Isometry3d> world;
        world_transforms(clip, f, world);
        pose_body_mesh(mesh, world, ibm, p, n);
        for (int v = 0; v < mesh.vertex_count(); ++v) {
            const int j = mesh.joints[v][0];
            // A vertex keeps its place relative to its joint: world rotation applied to the rest offset.
            const Eigen::Vector3d expected = world[j].translation() +
                                             world[j].linear() * (mesh.positions[v].cast<double>() - rest[j]);
            ASSERT_LT((p[v].cast<double>() - expected).norm(), 1e-5) << "frame " << f << " vertex " << v;
            ASSERT_LT((n[v].cast<double>() - world[j].linear() * mesh.normals[v].cast<double>()).norm(), 1e-5);
        }
    }
    std::vector<Eigen::Isometry3d> too_few(2, Eigen::Isometry3d::Identity());
    EXPECT_THROW(pose_body_mesh(mesh, too_few, ibm, p, n), Error);
}

}  // namespace
}  // namespace huecap
