#include "rig_character.hpp"

#include "huecap/import/assimp_scene.hpp"
#include "huecap/import/character.hpp"

namespace huecap::cli {

std::optional<CharacterMesh> rig_character_mesh(const std::string& rig) {
    if (rig.empty() || !is_assimp_file(rig)) return std::nullopt;
    const Character character = import_character(rig);
    CharacterMesh out;
    set_bind_pose(out, character.skeleton);  // the importer's meshes are in its rest (bind) pose
    for (const SkinnedMesh& m : character.meshes) {
        CharacterMeshPart part;
        part.name = m.name;
        part.material = m.material;
        part.base_colour = m.base_colour;
        part.positions = m.positions;
        part.normals = m.normals;
        part.uvs = m.uvs;
        part.texture = m.texture;
        part.indices = m.indices;
        part.influences.resize(m.joints.size());
        for (std::size_t v = 0; v < m.joints.size(); ++v)
            for (int k = 0; k < kMaxInfluences; ++k)
                if (m.weights[v][k] > 0) part.influences[v].push_back({m.joints[v][k], m.weights[v][k]});
        out.parts.push_back(std::move(part));
    }
    if (out.triangle_count() == 0) return std::nullopt;
    return out;
}

}  // namespace huecap::cli
