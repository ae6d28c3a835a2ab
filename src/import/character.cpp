#include "huecap/import/character.hpp"

#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <map>

#include "huecap/error.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/import/node_skeleton.hpp"

namespace huecap {

namespace {

Eigen::Vector4f base_colour_of(const aiMaterial& material) {
    aiColor4D c(0.8f, 0.8f, 0.8f, 1.0f);
    if (material.Get(AI_MATKEY_BASE_COLOR, c) != AI_SUCCESS)
        material.Get(AI_MATKEY_COLOR_DIFFUSE, c);
    float opacity = 1.0f;
    if (material.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS && opacity >= 0 && opacity < 1)
        c.a = std::min(c.a, opacity);
    return {c.r, c.g, c.b, c.a};
}

struct MeshContext {
    const aiScene& scene;
    const AssimpScene& assimp;
    const NodeSkeleton& rig;
    std::map<const aiNode*, int> joint_of;
    std::map<std::string, int> joint_by_file_name;
};

// The joint a node moves with: itself, or the nearest joint above it (the root when none).
int joint_above(const MeshContext& ctx, const aiNode* node) {
    for (const aiNode* n = node; n; n = n->mParent)
        if (auto it = ctx.joint_of.find(n); it != ctx.joint_of.end()) return it->second;
    return 0;
}

int joint_of_bone(const MeshContext& ctx, const std::string& bone) {
    if (auto it = ctx.joint_by_file_name.find(bone); it != ctx.joint_by_file_name.end()) return it->second;
    const aiNode* node = ctx.scene.mRootNode->FindNode(bone.c_str());
    if (!node) return -1;
    // A helper above the joint, or an end bone folded into an End Site of its parent.
    for (const aiNode* n = node; n; n = n->mParent) {
        if (auto it = ctx.joint_of.find(n); it != ctx.joint_of.end()) return it->second;
        if (n->mNumChildren == 1 && is_assimp_helper_node(n->mName.C_Str())) {
            const aiNode* below = n;
            while (below->mNumChildren == 1 && !ctx.joint_of.count(below)) below = below->mChildren[0];
            if (auto it = ctx.joint_of.find(below); it != ctx.joint_of.end()) return it->second;
        }
    }
    return -1;
}

SkinnedMesh convert_mesh(const MeshContext& ctx, const aiMesh& mesh, const aiNode& node,
                         const Eigen::Affine3d& to_world) {
    SkinnedMesh out;
    out.name = mesh.mName.length ? mesh.mName.C_Str() : node.mName.C_Str();
    if (mesh.mMaterialIndex < ctx.scene.mNumMaterials) {
        const aiMaterial& m = *ctx.scene.mMaterials[mesh.mMaterialIndex];
        aiString name;
        if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.material = name.C_Str();
        out.base_colour = base_colour_of(m);
        aiString texture;
        if (m.GetTexture(aiTextureType_BASE_COLOR, 0, &texture) == AI_SUCCESS ||
            m.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS)
            out.texture = texture.C_Str();
    }
    const Eigen::Matrix3d normal_matrix = to_world.linear().inverse().transpose();
    out.positions.reserve(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D& a = mesh.mVertices[v];
        out.positions.push_back((to_world * Eigen::Vector3d(a.x, a.y, a.z)).cast<float>());
    }
    if (mesh.mNormals)
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiVector3D& n = mesh.mNormals[v];
            out.normals.push_back((normal_matrix * Eigen::Vector3d(n.x, n.y, n.z)).normalized().cast<float>());
        }
    if (mesh.HasTextureCoords(0))
        for (unsigned v = 0; v < mesh.mNumVertices; ++v)
            out.uvs.emplace_back(mesh.mTextureCoords[0][v].x, mesh.mTextureCoords[0][v].y);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;
        bool inside = true;
        for (unsigned k = 0; k < 3; ++k) inside = inside && face.mIndices[k] < mesh.mNumVertices;
        if (!inside) continue;
        out.indices.insert(out.indices.end(), face.mIndices, face.mIndices + 3);
    }

    // Influences: the strongest four per vertex, normalised.
    std::vector<std::vector<std::pair<float, int>>> influences(mesh.mNumVertices);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
        const aiBone& bone = *mesh.mBones[b];
        const int joint = joint_of_bone(ctx, bone.mName.C_Str());
        if (joint < 0) continue;
        for (unsigned w = 0; w < bone.mNumWeights; ++w) {
            const aiVertexWeight& vw = bone.mWeights[w];
            if (vw.mVertexId < mesh.mNumVertices && vw.mWeight > 0)
                influences[vw.mVertexId].push_back({vw.mWeight, joint});
        }
    }
    const int rigid_joint = joint_above(ctx, &node);
    out.joints.resize(mesh.mNumVertices);
    out.weights.resize(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        auto& in = influences[v];
        std::sort(in.begin(), in.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        if (in.empty()) in.push_back({1.0f, rigid_joint});
        if (in.size() > kMaxInfluences) in.resize(kMaxInfluences);
        float sum = 0;
        for (const auto& [w, j] : in) sum += w;
        out.joints[v].fill(0);
        out.weights[v].fill(0.0f);
        for (std::size_t k = 0; k < in.size(); ++k) {
            out.joints[v][k] = in[k].second;
            out.weights[v][k] = in[k].first / sum;
        }
    }
    return out;
}

void collect_meshes(const MeshContext& ctx, const aiNode& node, const Eigen::Affine3d& parent_world,
                    std::vector<SkinnedMesh>& out) {
    const Eigen::Affine3d world = parent_world * local_transform(node);
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
        if (node.mMeshes[i] >= ctx.scene.mNumMeshes) continue;
        const aiMesh& mesh = *ctx.scene.mMeshes[node.mMeshes[i]];
        if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || mesh.mNumVertices == 0) continue;
        out.push_back(convert_mesh(ctx, mesh, node, ctx.assimp.to_huecap() * world));
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) collect_meshes(ctx, *node.mChildren[c], world, out);
}

}  // namespace

int Character::vertex_count() const {
    int n = 0;
    for (const auto& m : meshes) n += static_cast<int>(m.positions.size());
    return n;
}

int Character::triangle_count() const {
    int n = 0;
    for (const auto& m : meshes) n += static_cast<int>(m.indices.size() / 3);
    return n;
}

Character import_character(const std::filesystem::path& path) {
    const AssimpScene assimp(path);
    const NodeSkeleton rig = build_node_skeleton(assimp);
    MeshContext ctx{assimp.scene(), assimp, rig, {}, {}};
    for (std::size_t j = 0; j < rig.nodes.size(); ++j) {
        ctx.joint_of[rig.nodes[j]] = static_cast<int>(j);
        ctx.joint_by_file_name.emplace(rig.file_names[j], static_cast<int>(j));
    }
    Character character;
    character.source = path;
    character.skeleton = rig.skeleton;
    collect_meshes(ctx, *assimp.scene().mRootNode, Eigen::Affine3d::Identity(), character.meshes);
    return character;
}

}  // namespace huecap
