#pragma once
// A skinned character built in the tests, for the glTF and FBX writers' `--onto` output.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "huecap/exporters/character_mesh.hpp"
#include "huecap/skeleton.hpp"

namespace huecap::test {

// A tube of rings around every bone of `skeleton` (rest pose, world space). Vertex weights are
// deliberately awkward: unnormalised (they sum to 2), the parent's share split over two entries
// of the same joint, and three faint extra influences, so five distinct joints touch each vertex
// and the writer must drop one and renormalise. The first part has normals, the second none.
// Joint names are listed in reverse skeleton order, so indices must be mapped by name.
inline CharacterMesh make_tube_character(const Skeleton& skeleton) {
    const auto rest = skeleton.rest_positions();
    const int n = skeleton.joint_count();
    CharacterMesh mesh;
    for (int j = n - 1; j >= 0; --j) {
        mesh.joint_names.push_back(skeleton.joints[j].name);
        Eigen::Isometry3d bind = Eigen::Isometry3d::Identity();
        bind.translation() = rest[j];
        mesh.bind_world.push_back(bind);
    }
    auto index_of = [&](int joint) { return n - 1 - joint; };
    mesh.parts.resize(2);
    mesh.parts[0].name = "torso";
    mesh.parts[0].material = "Shirt";
    mesh.parts[0].base_colour = {0.1f, 0.35f, 0.8f, 1.0f};
    mesh.parts[1].name = "limbs";
    mesh.parts[1].material = "Skin";
    mesh.parts[1].base_colour = {0.8f, 0.6f, 0.45f, 1.0f};
    constexpr int kSegments = 6, kRings = 4;
    for (int j = 1; j < n; ++j) {
        const int parent = skeleton.joints[j].parent;
        const Eigen::Vector3d a = rest[parent], b = rest[j];
        if ((b - a).norm() < 1e-6) continue;
        CharacterMeshPart& part = mesh.parts[j % 2];
        const Eigen::Vector3d axis = (b - a).normalized();
        const Eigen::Vector3d side = axis.unitOrthogonal(), up = axis.cross(side);
        const auto base = static_cast<std::uint32_t>(part.positions.size());
        for (int r = 0; r < kRings; ++r) {
            const double t = r / double(kRings - 1);
            for (int s = 0; s < kSegments; ++s) {
                const double angle = 2 * M_PI * s / kSegments;
                const Eigen::Vector3d radial = std::cos(angle) * side + std::sin(angle) * up;
                part.positions.push_back((a + t * (b - a) + 0.03 * radial).cast<float>());
                if (&part == &mesh.parts[0]) part.normals.push_back(radial.cast<float>());
                std::vector<SkinInfluence> in;
                in.push_back({index_of(parent), float(1 - t)});
                in.push_back({index_of(parent), float(1 - t)});
                in.push_back({index_of(j), float(2 * t)});
                for (int k = 1; k <= 3; ++k) {
                    const int other = (j + 2 * k) % n;
                    if (other != j && other != parent) in.push_back({index_of(other), 0.01f * k});
                }
                part.influences.push_back(in);
            }
        }
        for (int r = 0; r + 1 < kRings; ++r)
            for (int s = 0; s < kSegments; ++s) {
                const std::uint32_t i0 = base + r * kSegments + s, i1 = base + r * kSegments + (s + 1) % kSegments;
                const std::uint32_t i2 = i0 + kSegments, i3 = i1 + kSegments;
                part.indices.insert(part.indices.end(), {i0, i1, i3, i0, i3, i2});
            }
    }
    return mesh;
}

// What the file should hold for one vertex: joint (by name) -> weight, the four strongest of the
// merged influences divided by their sum.
inline std::map<std::string, double> expected_weights(const CharacterMesh& mesh, const std::vector<SkinInfluence>& in) {
    std::map<std::string, double> merged;
    for (const auto& i : in)
        if (i.weight > 0) merged[mesh.joint_names[i.joint]] += i.weight;
    std::vector<std::pair<double, std::string>> sorted;
    for (const auto& [name, w] : merged) sorted.push_back({w, name});
    std::sort(sorted.rbegin(), sorted.rend());
    sorted.resize(std::min<std::size_t>(4, sorted.size()));
    double sum = 0;
    for (const auto& s : sorted) sum += s.first;
    std::map<std::string, double> out;
    for (const auto& [w, name] : sorted) out[name] = w / sum;
    return out;
}

}  // namespace huecap::test
