#include "huecap/import/node_skeleton.hpp"

#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "huecap/error.hpp"
#include "huecap/import/assimp_scene.hpp"

namespace huecap {

namespace {

bool ends_with_nocase(const std::string& s, const std::string& suffix) {
    if (s.size() < suffix.size()) return false;
    return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(), [](char a, char b) {
        return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
    });
}

// Blender's "add leaf bones" tails and assimp's BVH end nodes.
bool is_end_node_name(const std::string& name) {
    return ends_with_nocase(name, "_end") || ends_with_nocase(name, "_endsite") ||
           ends_with_nocase(name, "end site");
}

// assimp's glTF importer gives a bone that weighs no vertex one weight of zero (it wants a
// weight per bone): only a weight above zero counts.
bool weighs_a_vertex(const aiBone& bone) {
    for (unsigned k = 0; k < bone.mNumWeights; ++k)
        if (bone.mWeights[k].mWeight > 0) return true;
    return false;
}

bool is_fbx_null(const aiNode& node) {
    bool value = false;
    return node.mMetaData && node.mMetaData->Get("IsNull", value) && value;
}

// World transform of a node in the file's coordinates, from the nodes' own transforms.
Eigen::Affine3d default_world(const aiNode* node) {
    Eigen::Affine3d w = Eigen::Affine3d::Identity();
    for (const aiNode* n = node; n; n = n->mParent) w = local_transform(*n) * w;
    return w;
}

Eigen::Affine3d to_eigen(const aiMatrix4x4& m) {
    Eigen::Matrix4d e;
    e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
        m.d4;
    return Eigen::Affine3d(e);
}

void collect_nodes(const aiNode* node, std::map<std::string, const aiNode*>& by_name,
                   std::map<const aiNode*, std::vector<unsigned>>& meshes_of) {
    by_name.emplace(node->mName.C_Str(), node);
    for (unsigned i = 0; i < node->mNumMeshes; ++i) meshes_of[node].push_back(node->mMeshes[i]);
    for (unsigned i = 0; i < node->mNumChildren; ++i)
        collect_nodes(node->mChildren[i], by_name, meshes_of);
}

// The real node below a chain of helper nodes ("X_$AssimpFbx$_Rotation" -> ... -> "X").
const aiNode* below_helpers(const aiNode* node) {
    while (node && is_assimp_helper_node(node->mName.C_Str())) {
        const aiNode* next = nullptr;
        for (unsigned i = 0; i < node->mNumChildren && !next; ++i) next = node->mChildren[i];
        node = next;
    }
    return node;
}

bool is_ancestor(const aiNode* a, const aiNode* b) {  // a is b or above b
    for (const aiNode* n = b; n; n = n->mParent)
        if (n == a) return true;
    return false;
}

Eigen::Isometry3d rigid(const Eigen::Affine3d& a) {
    Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
    r.linear() = a.rotation();
    r.translation() = a.translation();
    return r;
}

}  // namespace

bool is_assimp_helper_node(const std::string& name) {
    return name.find("$AssimpFbx$") != std::string::npos;
}

NodeSkeleton build_node_skeleton(const AssimpScene& assimp) {
    const aiScene& scene = assimp.scene();
    const std::string file = assimp.path().string();
    std::map<std::string, const aiNode*> by_name;
    std::map<const aiNode*, std::vector<unsigned>> meshes_of;
    collect_nodes(scene.mRootNode, by_name, meshes_of);

    // Bones (with the file-space bind transform from the first skin naming them) and
    // animated nodes.
    std::map<const aiNode*, Eigen::Affine3d> bind;
    std::set<const aiNode*> weighted;
    for (const auto& [mesh_node, meshes] : meshes_of) {
        const Eigen::Affine3d mesh_world = default_world(mesh_node);
        for (unsigned mi : meshes) {
            if (mi >= scene.mNumMeshes) continue;
            const aiMesh* mesh = scene.mMeshes[mi];
            for (unsigned b = 0; b < mesh->mNumBones; ++b) {
                const aiBone* bone = mesh->mBones[b];
                auto it = by_name.find(bone->mName.C_Str());
                if (it == by_name.end()) continue;
                const aiNode* node = below_helpers(it->second);
                if (!node) continue;
                if (!bind.count(node)) bind[node] = mesh_world * to_eigen(bone->mOffsetMatrix).inverse();
                if (weighs_a_vertex(*bone)) weighted.insert(node);
            }
        }
    }
    std::set<const aiNode*> marked, animated;
    for (const auto& [node, b] : bind) marked.insert(node);
    for (unsigned a = 0; a < scene.mNumAnimations; ++a) {
        const aiAnimation* anim = scene.mAnimations[a];
        for (unsigned c = 0; c < anim->mNumChannels; ++c) {
            auto it = by_name.find(anim->mChannels[c]->mNodeName.C_Str());
            if (it == by_name.end()) continue;
            if (const aiNode* node = below_helpers(it->second)) {
                marked.insert(node);
                animated.insert(node);
            }
        }
    }
    if (marked.empty())
        throw Error(file + ": no skeleton: the file has neither skinned meshes nor animated nodes");

    // Lowest common ancestor of everything marked; every node between it and them is a joint.
    const aiNode* top = *marked.begin();
    for (const aiNode* n : marked)
        while (!is_ancestor(top, n)) top = top->mParent;
    std::set<const aiNode*> joints;
    for (const aiNode* n : marked)
        for (const aiNode* p = n; p; p = p->mParent) {
            if (!is_assimp_helper_node(p->mName.C_Str())) joints.insert(p);
            if (p == top) break;
        }

    // The nearest joints below a node, through helpers and dropped nodes, in the file's order.
    std::function<void(const aiNode*, std::vector<const aiNode*>&)> gather =
        [&](const aiNode* n, std::vector<const aiNode*>& out) {
            for (unsigned i = 0; i < n->mNumChildren; ++i) {
                const aiNode* c = n->mChildren[i];
                if (joints.count(c)) out.push_back(c);
                else gather(c, out);
            }
        };
    auto children_in_set = [&](const aiNode* n) {
        std::vector<const aiNode*> out;
        gather(n, out);
        return out;
    };
    // Nodes without a skin or a channel still belong to the skeleton when they hang below a joint
    // (an unanimated Head under an animated Neck) or, in a file without skins, above the top one
    // (an unanimated Hips above an animated Spine), except for containers: mesh nodes, the scene
    // root, FBX Nulls (Blender's armature object).
    std::function<void(const aiNode*)> add_below = [&](const aiNode* n) {
        for (unsigned i = 0; i < n->mNumChildren; ++i) {
            const aiNode* c = n->mChildren[i];
            if (c->mNumMeshes > 0) continue;
            if (!is_assimp_helper_node(c->mName.C_Str())) joints.insert(c);
            add_below(c);
        }
    };
    for (const aiNode* n : std::vector<const aiNode*>(joints.begin(), joints.end())) add_below(n);
    if (bind.empty()) {
        while (top->mParent && top->mParent != scene.mRootNode) {
            const aiNode* p = top->mParent;
            if (p->mNumMeshes > 0 || is_fbx_null(*p)) break;
            if (!is_assimp_helper_node(p->mName.C_Str())) joints.insert(p);
            top = p;
        }
    }

    // Containers above the root joint (the armature object, the scene root, mesh nodes) are part
    // of the world, not joints. An animated scene root is a joint: assimp makes a glTF scene's
    // only root node the scene root (a skin-less take whose root joint has one child).
    while (joints.count(top) && !bind.count(top)) {
        const auto kids = children_in_set(top);
        const bool container = is_fbx_null(*top) || (top == scene.mRootNode && !animated.count(top)) ||
                               top->mNumMeshes > 0 || !bind.empty();
        if (kids.size() != 1 || !container) break;
        joints.erase(top);
        top = kids[0];
    }
    if (!joints.count(top)) top = below_helpers(top);

    // End nodes: unweighted leaves named "..._end" become End Sites of their parent joint.
    std::map<const aiNode*, const aiNode*> end_site_of;
    for (auto it = joints.begin(); it != joints.end();) {
        const aiNode* n = *it;
        if (n != top && !weighted.count(n) && is_end_node_name(n->mName.C_Str()) &&
            children_in_set(n).empty()) {
            const aiNode* p = n->mParent;
            while (p && !joints.count(p)) p = p->mParent;
            if (p && !end_site_of.count(p)) end_site_of[p] = n;
            it = joints.erase(it);
        } else {
            ++it;
        }
    }

    // Depth-first order, parents before children, in the file's child order.
    NodeSkeleton out;
    std::map<const aiNode*, int> index;
    std::vector<Eigen::Affine3d> rest_file;
    const Eigen::Affine3d& h = assimp.to_huecap();
    const Eigen::Affine3d h_inv = h.inverse();
    std::set<std::string> used;
    std::vector<std::pair<const aiNode*, int>> stack{{top, kNoParent}};
    while (!stack.empty()) {
        const auto [node, parent] = stack.back();
        stack.pop_back();
        const int j = static_cast<int>(out.nodes.size());
        index[node] = j;
        out.nodes.push_back(node);
        out.file_names.push_back(node->mName.C_Str());

        Joint joint;
        std::string name = node->mName.C_Str();
        if (name.empty()) name = "joint";
        for (int k = 1; !used.insert(name).second; ++k) {
            char suffix[16];
            std::snprintf(suffix, sizeof suffix, ".%03d", k);
            name = std::string(node->mName.C_Str()) + suffix;
        }
        joint.name = name;
        joint.parent = parent;

        Eigen::Affine3d w;
        if (auto b = bind.find(node); b != bind.end()) w = b->second;
        else if (parent == kNoParent) w = default_world(node);
        else w = rest_file[parent] * default_world(out.nodes[parent]).inverse() * default_world(node);
        rest_file.push_back(w);
        out.rest.push_back(rigid(h * w * h_inv));
        const Eigen::Vector3d p = out.rest.back().translation();
        joint.offset = parent == kNoParent ? p : Eigen::Vector3d(p - out.rest[parent].translation());
        if (auto e = end_site_of.find(node); e != end_site_of.end()) {
            const Eigen::Affine3d we = w * default_world(node).inverse() * default_world(e->second);
            joint.end_site = (h * we).translation() - p;
        }
        joint.channels = default_channels(parent == kNoParent);
        out.skeleton.joints.push_back(joint);

        const auto kids = children_in_set(node);
        for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, j});
    }
    out.skeleton.validate();
    return out;
}

}  // namespace huecap
