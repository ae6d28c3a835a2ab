#pragma once
// A user's skinned character as the glTF writer takes it: plain data, filled by whoever read the
// character (src/import reads it through assimp), so the exporters need no importer.
//
// Vertices are given in world space at the bind pose (metres, Y up, as the clip). Influences
// name joints by index into `joint_names`, and the writer finds them in the clip's skeleton by
// name, so the mesh may come from a rig whose joint order differs from the clip's. The inverse
// bind matrices are the inverses of `bind_world`.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "huecap/exporters/body_mesh.hpp"
#include "huecap/skeleton.hpp"

namespace huecap {

struct SkinInfluence {
    int joint = 0;  // index into CharacterMesh::joint_names
    float weight = 0.0f;
};

struct CharacterMeshPart {
    std::string name;      // the mesh's name in the file it came from
    std::string material;  // material name ("" when the file has none)
    Eigen::Vector4f base_colour{0.8f, 0.8f, 0.8f, 1.0f};  // linear RGBA
    std::string texture;  // base colour texture file, as the character's file names it ("" for none)
    std::vector<Eigen::Vector3f> positions;               // world space at the bind pose
    std::vector<Eigen::Vector3f> normals;                 // empty, or one per vertex
    std::vector<Eigen::Vector2f> uvs;                     // empty, or one per vertex (origin bottom left, as FBX and assimp)
    std::vector<std::vector<SkinInfluence>> influences;   // per vertex, any number, any scale
    std::vector<std::uint32_t> indices;                   // three per triangle
};

struct CharacterMesh {
    std::vector<std::string> joint_names;
    std::vector<Eigen::Isometry3d> bind_world;  // per joint: its world transform at the bind pose
    std::vector<CharacterMeshPart> parts;

    int vertex_count() const;
    int triangle_count() const;
};

// The bind pose of a huecap skeleton (world-aligned rest, identity rotations): joint names and
// world transforms, ready for CharacterMesh::joint_names and bind_world.
void set_bind_pose(CharacterMesh& mesh, const Skeleton& skeleton);

// The world transform of every joint of `skeleton` at the bind pose, as the glTF and FBX writers
// bind the mesh: the character's `bind_world` for the joints it names, the rest pose
// (world-aligned, identity rotation) for the others; all rest poses without a character.
std::vector<Eigen::Isometry3d> skeleton_bind_world(const Skeleton& skeleton, const CharacterMesh* character);

// One part made ready for the file, with joint indices into `skeleton`: at most four influences
// per vertex (the strongest; repeated joints merged), renormalised so the float32 weights sum to
// 1; normals of unit length (a zero or non-finite normal is replaced by the vertex's area-weighted
// face normal). Throws Error naming the part and vertex for a joint the skeleton lacks, a
// negative or non-finite weight, a vertex without weight, a non-finite position, an index past
// the vertices, an index count that is not a multiple of three, or UVs that are neither none
// nor one per vertex. (UVs are not packed: BodyMesh has none; the FBX writer takes them from the
// part.)
BodyMesh pack_character_part(const CharacterMesh& mesh, const CharacterMeshPart& part, const Skeleton& skeleton);

}  // namespace huecap
