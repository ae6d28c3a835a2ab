#include "shape_meshes.hpp"

#include <algorithm>
#include <cmath>

namespace huecap::render::detail {

namespace {

// Rings of a unit sphere from the north pole down, `segments` + 1 vertices each (the seam is
// doubled). Ring r is at polar angle pi r / rings.
void add_ring(ShapeMesh& m, int r, int rings, int segments, float end) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s <= segments; ++s) {
        const double phi = 2 * M_PI * s / segments;
        const float x = static_cast<float>(std::sin(theta) * std::cos(phi));
        const float y = static_cast<float>(std::cos(theta));
        const float z = static_cast<float>(std::sin(theta) * std::sin(phi));
        m.vertices.push_back({{x, y, z}, {x, y, z}, end});
    }
}

// Quads between consecutive rings `first` .. `last` (vertex ring indices in the mesh), wound
// counter-clockwise seen from outside: going down a ring and around in +phi is clockwise from
// outside, so each quad is (upper s, upper s+1, lower s).
void join_rings(ShapeMesh& m, int first, int last, int segments) {
    for (int r = first; r < last; ++r)
        for (int s = 0; s < segments; ++s) {
            const unsigned a = r * (segments + 1) + s, b = a + segments + 1;
            m.indices.insert(m.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
        }
}

int rings_for(int segments) {
    const int rings = std::max(segments / 2, 4);
    return rings + rings % 2;  // even, so capsules cut at a ring
}

}  // namespace

ShapeMesh unit_sphere(int segments) {
    ShapeMesh m;
    const int rings = rings_for(segments);
    for (int r = 0; r <= rings; ++r) add_ring(m, r, rings, segments, 0.f);
    join_rings(m, 0, rings, segments);
    return m;
}

ShapeMesh unit_capsule(int segments) {
    ShapeMesh m;
    const int rings = rings_for(segments);
    // North half (end 1, around b), the equator twice (end 1 then end 0: the cylinder between
    // them), south half (end 0, around a).
    for (int r = 0; r <= rings / 2; ++r) add_ring(m, r, rings, segments, 1.f);
    for (int r = rings / 2; r <= rings; ++r) add_ring(m, r, rings, segments, 0.f);
    join_rings(m, 0, rings + 1, segments);
    return m;
}

ShapeMesh unit_cube() {
    ShapeMesh m;
    for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            const unsigned base = static_cast<unsigned>(m.vertices.size());
            for (int k = 0; k < 4; ++k) {
                ShapeVertex v{};
                v.position[axis] = static_cast<float>(sign);
                v.position[u] = (k & 1) ? 1.f : -1.f;
                v.position[w] = (k & 2) ? 1.f : -1.f;
                v.normal[axis] = static_cast<float>(sign);
                m.vertices.push_back(v);
            }
            // (u, w, axis) is right-handed, so corners 0, 1, 2 turn counter-clockwise about
            // +axis: keep that order on the + face, reverse it on the - face.
            if (sign > 0) m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base + 2, base + 1, base + 3});
            else m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base + 2, base + 3, base + 1});
        }
    return m;
}

ShapeMesh unit_quad() {
    ShapeMesh m;
    m.vertices = {{{-1, 0, -1}, {0, 1, 0}, 0}, {{1, 0, -1}, {0, 1, 0}, 0},
                  {{-1, 0, 1}, {0, 1, 0}, 0}, {{1, 0, 1}, {0, 1, 0}, 0}};
    m.indices = {0, 2, 1, 1, 2, 3};
    return m;
}

TriangleMesh tube_along(const std::vector<Eigen::Vector3d>& points, double radius, int sides) {
    TriangleMesh m;
    std::vector<Eigen::Vector3d> p;
    for (const auto& q : points)
        if (p.empty() || (q - p.back()).norm() > 0.01 * radius) p.push_back(q);
    if (p.size() < 2 || sides < 3) return m;
    const int n = static_cast<int>(p.size());
    auto direction = [&](int i) { return (p[i + 1] - p[i]).normalized().eval(); };
    // Any unit vector square to the first segment starts the ring frame.
    const Eigen::Vector3d t0 = direction(0);
    Eigen::Vector3d u = t0.unitOrthogonal();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d before = direction(std::max(i - 1, 0)), after = direction(std::min(i, n - 2));
        Eigen::Vector3d t = before + after;
        t = t.norm() > 1e-9 ? t.normalized() : after;
        // The frame carried to this point: its first axis made square to the new tangent.
        u -= u.dot(t) * t;
        u = u.norm() > 1e-9 ? u.normalized() : t.unitOrthogonal();
        const Eigen::Vector3d w = t.cross(u);
        // Across a bend of angle theta the cut through the tube is an ellipse: 1 / cos(theta / 2)
        // wider in the plane of the bend (at most twice: a path that turns back on itself).
        Eigen::Vector3d bend = after - before;
        bend -= bend.dot(t) * t;
        const double cos_half = std::clamp(before.dot(t), 0.5, 1.0);
        const bool bent = bend.norm() > 1e-9;
        if (bent) bend.normalize();
        for (int k = 0; k < sides; ++k) {
            const double phi = 2 * M_PI * k / sides;
            const Eigen::Vector3d o = std::cos(phi) * u + std::sin(phi) * w;
            const Eigen::Vector3d offset = bent ? (o + (1.0 / cos_half - 1.0) * o.dot(bend) * bend).eval() : o;
            m.positions.push_back((p[i] + radius * offset).cast<float>());
            m.normals.push_back(o.cast<float>());
        }
    }
    // Ring i to ring i + 1: (a, b, c) with b one step on around t and c one ring on is
    // counter-clockwise seen from outside ((t x o) x t = o).
    for (int i = 0; i + 1 < n; ++i)
        for (int k = 0; k < sides; ++k) {
            const auto a = static_cast<std::uint32_t>(i * sides + k);
            const auto b = static_cast<std::uint32_t>(i * sides + (k + 1) % sides);
            const auto c = a + static_cast<std::uint32_t>(sides), d = b + static_cast<std::uint32_t>(sides);
            m.indices.insert(m.indices.end(), {a, b, c, b, d, c});
        }
    return m;
}

int tessellation_level(double radius_px, double tolerance_px, int max_segments) {
    const auto& levels = kTessellationLevels;
    int chosen = 0;
    for (int i = 0; i < static_cast<int>(levels.size()) && levels[i] <= std::max(max_segments, levels[0]); ++i) {
        chosen = i;
        // An inscribed polygon of n sides falls short of the circle by r (1 - cos(pi / n)).
        if (radius_px * (1.0 - std::cos(M_PI / levels[i])) <= tolerance_px) break;
    }
    return chosen;
}

}  // namespace huecap::render::detail
