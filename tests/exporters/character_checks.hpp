#pragma once
// What the glTF and FBX writers' character tests check the same way: weights and surfaces that
// come back, the file as assimp reads it, and the broken meshes both writers must refuse.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "huecap/error.hpp"
#include "huecap/exporters/character_mesh.hpp"

namespace huecap::test {

// Whether two vertices' weights (joint -> weight) name the same joints with weights within
// `tolerance`.
inline bool same_weights(const std::map<std::string, double>& a, const std::map<std::string, double>& b, double tolerance) {
    if (a.size() != b.size()) return false;
    for (const auto& [joint, w] : a)
        if (!b.count(joint) || std::abs(b.at(joint) - w) > tolerance) return false;
    return true;
}

// How far the farthest of `points` is from its nearest in `others`: two surfaces whose vertices
// are split differently compare as point sets, both ways.
inline double farthest_from(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& others) {
    double worst = 0;
    for (const auto& p : points) {
        double nearest = 1e9;
        for (const auto& q : others) nearest = std::min(nearest, (p - q).norm());
        worst = std::max(worst, nearest);
    }
    return worst;
}

// A skinned file as assimp reads it: its meshes, their vertices and weights, bones and materials.
struct AssimpCharacter {
    int meshes = 0, vertices = 0, animations = 0;
    std::vector<int> mesh_vertices;  // per mesh
    bool every_mesh_has_normals = true;
    double worst_weight_sum_error = 0;  // over vertices, |sum of weights - 1|
    int unweighted_vertices = 0;
    std::set<std::string> bone_names, materials;  // bones that weigh some vertex
};

inline AssimpCharacter read_character_with_assimp(const std::filesystem::path& path) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
    AssimpCharacter out;
    EXPECT_NE(scene, nullptr) << path << ": " << importer.GetErrorString();
    if (!scene) return out;
    out.meshes = static_cast<int>(scene->mNumMeshes);
    out.animations = static_cast<int>(scene->mNumAnimations);
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& mesh = *scene->mMeshes[m];
        out.vertices += static_cast<int>(mesh.mNumVertices);
        out.mesh_vertices.push_back(static_cast<int>(mesh.mNumVertices));
        out.every_mesh_has_normals = out.every_mesh_has_normals && mesh.HasNormals();
        std::vector<double> sum(mesh.mNumVertices, 0.0);
        for (unsigned b = 0; b < mesh.mNumBones; ++b) {
            const aiBone& bone = *mesh.mBones[b];
            // assimp gives a joint no vertex uses one weight of 0: such bones do not count.
            for (unsigned w = 0; w < bone.mNumWeights; ++w) {
                sum.at(bone.mWeights[w].mVertexId) += bone.mWeights[w].mWeight;
                if (bone.mWeights[w].mWeight > 0) out.bone_names.insert(bone.mName.C_Str());
            }
        }
        for (double s : sum) {
            out.unweighted_vertices += s == 0 ? 1 : 0;
            out.worst_weight_sum_error = std::max(out.worst_weight_sum_error, std::abs(s - 1));
        }
        aiString name;
        if (scene->mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_NAME, name) == AI_SUCCESS)
            out.materials.insert(name.C_Str());
    }
    return out;
}

// Broken variants of a good character mesh, each with a fragment of the error that must name
// what is wrong.
struct BrokenCharacter {
    CharacterMesh mesh;
    std::string error;
};

inline std::vector<BrokenCharacter> broken_characters(const CharacterMesh& good) {
    std::vector<BrokenCharacter> out;
    auto add = [&](const std::string& error, const std::function<void(CharacterMesh&)>& breaks) {
        CharacterMesh m = good;
        breaks(m);
        out.push_back({std::move(m), error});
    };
    add("lacks", [](CharacterMesh& m) { m.joint_names[m.parts[0].influences[0][0].joint] = "NotInTheClip"; });
    add("vertex 3: weight", [](CharacterMesh& m) { m.parts[1].influences[3][0].weight = -0.5f; });
    add("vertex 5: no joint", [](CharacterMesh& m) {
        for (auto& in : m.parts[0].influences[5]) in.weight = 0;
    });
    add("index 4", [](CharacterMesh& m) { m.parts[0].indices[4] = static_cast<std::uint32_t>(m.parts[0].positions.size()); });
    add("whole number of triangles", [](CharacterMesh& m) { m.parts[0].indices.pop_back(); });
    add("influence lists", [](CharacterMesh& m) { m.parts[1].influences.pop_back(); });
    add("vertex 2: position", [](CharacterMesh& m) { m.parts[0].positions[2].x() = std::nanf(""); });
    add("vertex 2: position", [](CharacterMesh& m) { m.parts[1].positions[2].y() = std::nanf(""); });
    add("3 UVs for", [](CharacterMesh& m) { m.parts[0].uvs.assign(3, Eigen::Vector2f::Zero()); });
    return out;
}

// Each broken character refused by `write` (which writes into `dir`) with its error, leaving
// neither the file nor a temporary one.
inline void expect_broken_characters_refused(const CharacterMesh& good, const std::filesystem::path& dir,
                                             const std::function<void(const CharacterMesh&)>& write) {
    for (const BrokenCharacter& b : broken_characters(good)) {
        try {
            write(b.mesh);
            ADD_FAILURE() << "accepted a mesh that should fail with '" << b.error << "'";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(b.error), std::string::npos) << e.what();
        }
        EXPECT_TRUE(std::filesystem::is_empty(dir)) << b.error << ": no file, no temporary file left behind";
    }
}

}  // namespace huecap::test
