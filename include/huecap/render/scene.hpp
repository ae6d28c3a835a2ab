#pragma once
// What the renderer draws: plain shapes in world coordinates (metres, Y up) with sRGB colours.
// Building a scene from a clip or a marker take is in skeleton_scene.hpp; the renderer itself
// knows nothing of skeletons.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace huecap::render {

using Colour = Eigen::Vector3f;  // sRGB, 0..1

struct Sphere {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0.02;
    Colour colour = Colour::Ones();
    bool is_marker = false;  // markers are counted by visibility queries
};

// A cylinder with hemispherical caps from a to b.
struct Capsule {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::UnitY();
    double radius = 0.03;
    Colour colour = Colour::Ones();
};

struct Box {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // box centre and axes in the world
    Eigen::Vector3d half_size = Eigen::Vector3d::Constant(0.1);
    Colour colour = Colour::Ones();
};

// A path drawn as a thin tube (joint trails).
struct Polyline {
    std::vector<Eigen::Vector3d> points;
    double radius = 0.005;
    Colour colour = Colour::Ones();
};

// A triangle mesh already placed in the world (a skinned character's deformed mesh, see
// skinned_mesh.hpp). normals: one per position (world space).
struct TriangleMesh {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> normals;
    std::vector<std::uint32_t> indices;  // triangles
    Colour colour = Colour::Ones();
};

struct Ground {
    bool visible = true;
    double half_extent = 15.0;  // metres, centred on `centre`
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double spacing = 0.5;       // grid line spacing, metres
    Colour colour{0.55f, 0.56f, 0.58f};
    Colour line_colour{0.38f, 0.39f, 0.41f};
};

// A directional light plus a sky/ground hemisphere ambient term (soft lighting).
struct Lighting {
    Eigen::Vector3d towards_light = Eigen::Vector3d(0.4, 1.0, 0.6).normalized();
    float directional = 0.75f;
    float sky_ambient = 0.45f;
    float ground_ambient = 0.2f;
    float specular = 0.12f;
};

struct Scene {
    std::vector<Sphere> spheres;
    std::vector<Capsule> capsules;
    std::vector<Box> boxes;
    std::vector<Polyline> trails;
    std::vector<TriangleMesh> meshes;
    Ground ground;
    Lighting lighting;
    Colour background{0.86f, 0.88f, 0.91f};
};

}  // namespace huecap::render
