#pragma once
// The renderer's unit shapes as plain vertex and index arrays (no OpenGL here), each closed
// shape wound counter-clockwise seen from outside so back faces can be culled, and the choice
// of how finely to tessellate a round shape for the size it appears on screen.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "huecap/render/scene.hpp"

namespace huecap::render::detail {

struct ShapeVertex {
    float position[3];
    float normal[3];
    float end;  // capsules: 0 on the `a` half, 1 on the `b` half (moved by the capsule's axis)
};

struct ShapeMesh {
    std::vector<ShapeVertex> vertices;
    std::vector<unsigned> indices;  // triangles
};

// Unit sphere: `segments` around and segments / 2 rings from pole to pole.
ShapeMesh unit_sphere(int segments);
// Unit-radius capsule along +y from the origin: the unit sphere cut at its equator, the upper
// half marked end = 1, joined by an open cylinder. A vertex lands at
// model * position + end * (b - a), so one mesh draws any length without stretching the caps.
ShapeMesh unit_capsule(int segments);
// Cube from -1 to 1 with face normals.
ShapeMesh unit_cube();
// Square in the y = 0 plane from -1 to 1, facing +y.
ShapeMesh unit_quad();

// A tube of `radius` along `points` (world space), `sides` vertices around each point: the rings
// carried along the path without twist, widened across bends so the tube keeps its width, wound
// counter-clockwise seen from outside, open at both ends (the caller caps them). Points within a
// hundredth of the radius of the previous one are skipped; fewer than two left: no triangles.
TriangleMesh tube_along(const std::vector<Eigen::Vector3d>& points, double radius, int sides);

// The tessellation levels round shapes are drawn at (segments around), coarsest first.
inline constexpr std::array<int, 7> kTessellationLevels{8, 12, 16, 24, 32, 48, 64};
// Index into kTessellationLevels of the coarsest level whose polygonal outline stays within
// `tolerance_px` of the true circle for a ball `radius_px` pixels across on screen, and no finer
// than `max_segments`.
int tessellation_level(double radius_px, double tolerance_px, int max_segments);

}  // namespace huecap::render::detail
