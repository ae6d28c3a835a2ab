// A character's UVs and base colour texture survive huecap's own FBX: a skinned character with
// both, written by the FBX writer and read back by the character import (assimp), has every
// vertex's UV and the texture's file name, so `--onto` passes them on.
#include <gtest/gtest.h>

#include "exporters/character_fixtures.hpp"
#include "exporters/clip_fixtures.hpp"
#include "huecap/exporters/fbx_writer.hpp"
#include "huecap/import/character.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;

TEST(CharacterUvs, FbxWrittenByHuecapReadsBackWithUvsAndTexture) {
    const fs::path dir = test::scratch_dir("character_uvs");
    const Clip clip = test::make_mixed_clip(6);
    CharacterMesh mesh = test::make_tube_character(clip.skeleton);
    CharacterMeshPart& part = mesh.parts[0];
    for (std::size_t v = 0; v < part.positions.size(); ++v)
        part.uvs.emplace_back(0.1f + 0.8f * (v % 6) / 6.0f, 0.05f + 0.3f * ((v / 6) % 4));
    part.texture = "shirt_albedo.png";
    FbxWriteOptions o;
    o.character = &mesh;
    write_fbx(clip, dir / "tube.fbx", o);

    const Character back = import_character(dir / "tube.fbx");
    int textured = 0, checked = 0;
    for (const SkinnedMesh& m : back.meshes) {
        if (m.material != part.material) {
            EXPECT_TRUE(m.texture.empty()) << m.material;
            continue;
        }
        ++textured;
        EXPECT_EQ(m.texture, "shirt_albedo.png");
        ASSERT_EQ(m.uvs.size(), m.positions.size());
        // Each vertex read back is an input vertex with its UV, and each input vertex is there.
        auto same = [](const Eigen::Vector3f& p, const Eigen::Vector2f& uv, const Eigen::Vector3f& q, const Eigen::Vector2f& vw) {
            return (p - q).norm() < 1e-6f && (uv - vw).norm() < 1e-6f;
        };
        for (std::size_t v = 0; v < m.positions.size(); ++v) {
            bool found = false;
            for (std::size_t w = 0; w < part.positions.size() && !found; ++w) found = same(part.positions[w], part.uvs[w], m.positions[v], m.uvs[v]);
            EXPECT_TRUE(found) << "vertex " << v << " at " << m.positions[v].transpose() << " uv " << m.uvs[v].transpose();
        }
        for (std::size_t w = 0; w < part.positions.size(); ++w) {
            bool found = false;
            for (std::size_t v = 0; v < m.positions.size() && !found; ++v) found = same(part.positions[w], part.uvs[w], m.positions[v], m.uvs[v]);
            EXPECT_TRUE(found) << "input vertex " << w;
            ++checked;
        }
    }
    EXPECT_EQ(textured, 1);
    EXPECT_EQ(checked, static_cast<int>(part.positions.size()));
}

}  // namespace
}  // namespace huecap
