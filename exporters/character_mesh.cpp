#include "huecap/exporters/character_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "huecap/error.hpp"

namespace huecap {

int CharacterMesh::vertex_count() const {
    int n = 0;
    for (const auto& p : parts) n += static_cast<int>(p.positions.size());
    return n;
}

int CharacterMesh::triangle_count() const {
    int n = 0;
    for (const auto& p : parts) n += static_cast<int>(p.indices.size() / 3);
    return n;
}

void set_bind_pose(CharacterMesh& mesh, const Skeleton& skeleton) {
    const auto rest = skeleton.rest_positions();
    mesh.joint_names.clear();
    mesh.bind_world.clear();
    for (int j = 0; j < skeleton.joint_count(); ++j) {
        mesh.joint_names.push_back(skeleton.joints[j].name);
        Eigen::Isometry3d world = Eigen::Isometry3d::Identity();
        world.translation() = rest[j];
        mesh.bind_world.push_back(world);
    }
}

std::vector<Eigen::Isometry3d> skeleton_bind_world(const Skeleton& skeleton, const CharacterMesh* character) {
    const auto rest = skeleton.rest_positions();
    std::vector<Eigen::Isometry3d> out(rest.size(), Eigen::Isometry3d::Identity());
    for (std::size_t j = 0; j < rest.size(); ++j) out[j].translation() = rest[j];
    if (character)
        for (std::size_t k = 0; k < character->joint_names.size() && k < character->bind_world.size(); ++k) {
            const int j = skeleton.find(character->joint_names[k]);
            if (j >= 0) out[j] = character->bind_world[k];
        }
    return out;
}

namespace {

std::string where(const CharacterMeshPart& part, std::size_t vertex) {
    return "character mesh '" + part.name + "', vertex " + std::to_string(vertex);
}

// The strongest four influences with weights that sum to 1 in float32 (the validator checks the
// stored sum), repeated joints merged first.
void pack_influences(const CharacterMeshPart& part, std::size_t v, const std::vector<int>& to_skeleton,
                     std::array<std::uint16_t, 4>& joints, Eigen::Vector4f& weights) {
    std::map<int, double> merged;
    for (const SkinInfluence& in : part.influences[v]) {
        if (!std::isfinite(in.weight) || in.weight < 0)
            throw Error(where(part, v) + ": weight " + std::to_string(in.weight) + " is negative or not finite");
        if (in.joint < 0 || in.joint >= static_cast<int>(to_skeleton.size()))
            throw Error(where(part, v) + ": joint index " + std::to_string(in.joint) + " is not one of the mesh's " +
                        std::to_string(to_skeleton.size()) + " joints");
        if (in.weight == 0) continue;
        if (to_skeleton[in.joint] < 0)
            throw Error(where(part, v) + ": weighted to a joint the animation's skeleton lacks");
        merged[to_skeleton[in.joint]] += in.weight;
    }
    std::vector<std::pair<double, int>> strongest;
    for (const auto& [joint, weight] : merged) strongest.push_back({weight, joint});
    // Heaviest first; ties by joint index, so the result does not depend on the input order.
    std::sort(strongest.begin(), strongest.end(),
              [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
    if (strongest.size() > 4) strongest.resize(4);
    double sum = 0;
    for (const auto& s : strongest) sum += s.first;
    if (!(sum > 0)) throw Error(where(part, v) + ": no joint influences it (all weights zero)");
    joints.fill(0);
    weights.setZero();
    float rest = 1.0f;
    for (std::size_t k = 1; k < strongest.size(); ++k) {
        joints[k] = static_cast<std::uint16_t>(strongest[k].second);
        weights[k] = static_cast<float>(strongest[k].first / sum);
        rest -= weights[k];
    }
    // The heaviest takes what is left, so the float sum is 1 up to one rounding.
    joints[0] = static_cast<std::uint16_t>(strongest[0].second);
    weights[0] = rest;
}

// Area-weighted normals of the triangles around each vertex.
std::vector<Eigen::Vector3f> face_normals(const CharacterMeshPart& part) {
    std::vector<Eigen::Vector3d> sum(part.positions.size(), Eigen::Vector3d::Zero());
    for (std::size_t t = 0; t + 2 < part.indices.size(); t += 3) {
        const auto a = part.positions[part.indices[t]].cast<double>();
        const auto b = part.positions[part.indices[t + 1]].cast<double>();
        const auto c = part.positions[part.indices[t + 2]].cast<double>();
        const Eigen::Vector3d n = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k) sum[part.indices[t + k]] += n;
    }
    std::vector<Eigen::Vector3f> out(sum.size(), Eigen::Vector3f::UnitY());
    for (std::size_t i = 0; i < sum.size(); ++i)
        if (sum[i].norm() > 0) out[i] = sum[i].normalized().cast<float>();
    return out;
}

}  // namespace

BodyMesh pack_character_part(const CharacterMesh& mesh, const CharacterMeshPart& part, const Skeleton& skeleton) {
    if (mesh.bind_world.size() != mesh.joint_names.size())
        throw Error("character mesh: " + std::to_string(mesh.joint_names.size()) + " joint names but " +
                    std::to_string(mesh.bind_world.size()) + " bind transforms");
    if (skeleton.joint_count() > 65536) throw Error("character mesh: at most 65536 joints");
    const std::size_t n = part.positions.size();
    if (part.influences.size() != n || (!part.normals.empty() && part.normals.size() != n))
        throw Error("character mesh '" + part.name + "': " + std::to_string(n) + " positions, " +
                    std::to_string(part.normals.size()) + " normals and " + std::to_string(part.influences.size()) +
                    " influence lists: expected one of each per vertex (or no normals)");
    if (!part.uvs.empty() && part.uvs.size() != n)
        throw Error("character mesh '" + part.name + "': " + std::to_string(part.uvs.size()) + " UVs for " +
                    std::to_string(n) + " vertices: expected one per vertex (or none)");
    if (part.indices.size() % 3 != 0)
        throw Error("character mesh '" + part.name + "': " + std::to_string(part.indices.size()) +
                    " indices, not a whole number of triangles");
    for (std::size_t i = 0; i < part.indices.size(); ++i)
        if (part.indices[i] >= n)
            throw Error("character mesh '" + part.name + "': index " + std::to_string(i) + " is " +
                        std::to_string(part.indices[i]) + ", past its " + std::to_string(n) + " vertices");

    std::vector<int> to_skeleton(mesh.joint_names.size());
    for (std::size_t j = 0; j < to_skeleton.size(); ++j) to_skeleton[j] = skeleton.find(mesh.joint_names[j]);

    BodyMesh out;
    out.positions = part.positions;
    out.indices = part.indices;
    out.joints.resize(n);
    out.weights.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
        if (!part.positions[v].allFinite()) throw Error(where(part, v) + ": position is not finite");
        pack_influences(part, v, to_skeleton, out.joints[v], out.weights[v]);
    }
    std::vector<Eigen::Vector3f> fallback;
    out.normals.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
        const Eigen::Vector3f given = part.normals.empty() ? Eigen::Vector3f::Zero() : part.normals[v];
        const float length = given.norm();
        if (std::isfinite(length) && length > 1e-12f) {
            out.normals[v] = given / length;
        } else {
            if (fallback.empty()) fallback = face_normals(part);
            out.normals[v] = fallback[v];
        }
    }
    return out;
}

}  // namespace huecap
