#include "huecap/render/skinned_mesh.hpp"

#include <cmath>

#include "huecap/error.hpp"

namespace huecap::render {

namespace {

float linear_to_srgb(float c) {
    c = std::min(std::max(c, 0.f), 1.f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.f / 2.4f) - 0.055f;
}

// Area-weighted vertex normals (for meshes stored without normals).
std::vector<Eigen::Vector3f> triangle_normals(const std::vector<Eigen::Vector3f>& p,
                                              const std::vector<std::uint32_t>& indices) {
    std::vector<Eigen::Vector3f> n(p.size(), Eigen::Vector3f::Zero());
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const auto a = indices[t], b = indices[t + 1], c = indices[t + 2];
        const Eigen::Vector3f face = (p[b] - p[a]).cross(p[c] - p[a]);
        n[a] += face;
        n[b] += face;
        n[c] += face;
    }
    for (auto& v : n) v = v.squaredNorm() > 0 ? v.normalized() : Eigen::Vector3f::UnitY();
    return n;
}

}  // namespace

std::vector<Eigen::Isometry3d> skinning_transforms(const Skeleton& rest,
                                                   const std::vector<Eigen::Isometry3d>& posed_world) {
    if (static_cast<int>(posed_world.size()) != rest.joint_count())
        throw Error("skinning: " + std::to_string(posed_world.size()) + " joint poses for a skeleton of " +
                    std::to_string(rest.joint_count()) + " joints");
    const std::vector<Eigen::Vector3d> at_rest = rest.rest_positions();
    std::vector<Eigen::Isometry3d> skin(posed_world.size());
    for (std::size_t j = 0; j < skin.size(); ++j)
        skin[j] = posed_world[j] * Eigen::Translation3d(-at_rest[j]);
    return skin;
}

TriangleMesh skin_mesh(const SkinnedMesh& mesh, const std::vector<Eigen::Isometry3d>& skin) {
    const std::size_t n = mesh.positions.size();
    if (mesh.joints.size() != n || mesh.weights.size() != n)
        throw Error("skinning: mesh '" + mesh.name + "' has " + std::to_string(n) + " vertices but " +
                    std::to_string(mesh.joints.size()) + " joint sets and " +
                    std::to_string(mesh.weights.size()) + " weight sets");
    const bool has_normals = mesh.normals.size() == n;
    TriangleMesh out;
    out.positions.resize(n);
    if (has_normals) out.normals.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
        Eigen::Matrix<double, 3, 4> blend = Eigen::Matrix<double, 3, 4>::Zero();
        double total = 0.0;
        for (int k = 0; k < kMaxInfluences; ++k) {
            const double w = mesh.weights[v][k];
            if (w == 0.0) continue;
            const int j = mesh.joints[v][k];
            if (j < 0 || j >= static_cast<int>(skin.size()))
                throw Error("skinning: mesh '" + mesh.name + "' vertex " + std::to_string(v) +
                            " is bound to joint " + std::to_string(j) + " of " + std::to_string(skin.size()));
            blend += w * skin[j].matrix().topRows<3>();
            total += w;
        }
        // Weights should sum to 1; a vertex with none stays where it is.
        if (total <= 0.0) blend.leftCols<3>().setIdentity();
        else blend /= total;
        const Eigen::Vector3d p = mesh.positions[v].cast<double>();
        out.positions[v] = (blend.leftCols<3>() * p + blend.col(3)).cast<float>();
        if (has_normals) {
            // The blended linear part is nearly a rotation: its inverse transpose keeps normals
            // perpendicular where the blend shears.
            const Eigen::Matrix3d normal = blend.leftCols<3>().inverse().transpose();
            const Eigen::Vector3d nn = normal * mesh.normals[v].cast<double>();
            out.normals[v] = (nn.squaredNorm() > 0 ? nn.normalized() : nn).cast<float>();
        }
    }
    out.indices = mesh.indices;
    if (!has_normals) out.normals = triangle_normals(out.positions, out.indices);
    out.colour = Colour(linear_to_srgb(mesh.base_colour.x()), linear_to_srgb(mesh.base_colour.y()),
                        linear_to_srgb(mesh.base_colour.z()));
    return out;
}

std::vector<int> match_joints(const Skeleton& character, const Skeleton& clip) {
    std::vector<int> out;
    for (const auto& j : character.joints) out.push_back(clip.find(j.name));
    return out;
}

std::vector<Eigen::Isometry3d> character_pose(const Skeleton& character, const std::vector<int>& clip_joint,
                                              const std::vector<Eigen::Isometry3d>& clip_world) {
    const std::vector<Eigen::Vector3d> at_rest = character.rest_positions();
    std::vector<Eigen::Isometry3d> out(character.joints.size());
    for (int j = 0; j < character.joint_count(); ++j) {
        const int c = j < static_cast<int>(clip_joint.size()) ? clip_joint[j] : -1;
        const int parent = character.joints[j].parent;
        if (c >= 0 && c < static_cast<int>(clip_world.size())) {
            out[j] = clip_world[c];
        } else if (parent != kNoParent) {
            out[j] = out[parent] * Eigen::Translation3d(character.joints[j].offset);
        } else {
            out[j] = Eigen::Isometry3d(Eigen::Translation3d(at_rest[j]));
        }
    }
    return out;
}

void add_skinned_character(Scene& scene, const Character& character,
                           const std::vector<Eigen::Isometry3d>& posed_world) {
    const std::vector<Eigen::Isometry3d> skin = skinning_transforms(character.skeleton, posed_world);
    for (const auto& mesh : character.meshes) scene.meshes.push_back(skin_mesh(mesh, skin));
}

}  // namespace huecap::render
