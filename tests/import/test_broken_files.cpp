// Broken, unsupported and skeleton-less files: a huecap Error carrying the file name and assimp's
// own reason, never a crash.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <random>

#include "huecap/error.hpp"
#include "huecap/import/animation.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/import/character.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;

namespace {

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const huecap::Error& e) {
        return e.what();
    }
    return "";
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return dir / name;
}

TEST(BrokenFiles, MissingFile) {
    const std::string m = error_of([] { huecap::import_animation("/nonexistent/take.fbx"); });
    EXPECT_NE(m.find("/nonexistent/take.fbx: no such file"), std::string::npos) << m;
}

TEST(BrokenFiles, GarbageAndTruncatedFilesGiveAssimpsReason) {
    const auto dir = huecap::test::scratch_dir("import_broken");
    std::mt19937 rng(7);
    std::string noise(4096, '\0');
    for (char& c : noise) c = static_cast<char>(rng());
    const std::vector<fs::path> files{
        write(dir, "empty.fbx", ""),
        write(dir, "noise.fbx", noise),
        write(dir, "truncated_binary.fbx", std::string("Kaydara FBX Binary  \0\x1a\0\xe8\x1c\0\0", 27)),
        write(dir, "noise.glb", "glTF" + noise.substr(0, 64)),
        write(dir, "bad_reference.gltf",
              R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 4}]})"),
        write(dir, "unclosed.dae", "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\"><library_nodes>"),
    };
    for (const auto& f : files) {
        const std::string m = error_of([&] { huecap::import_character(f); });
        EXPECT_NE(m.find(f.string() + ": "), std::string::npos) << f << ": " << m;
        EXPECT_TRUE(m.find("assimp cannot read it: ") != std::string::npos || m.find("no skeleton") != std::string::npos)
            << m;
        std::cout << m << "\n";
    }
}

TEST(BrokenFiles, UnsupportedFormat) {
    const auto dir = huecap::test::scratch_dir("import_unsupported");
    const auto f = write(dir, "take.xyz", "hello");
    EXPECT_FALSE(huecap::is_assimp_file(f));
    const std::string m = error_of([&] { huecap::AssimpScene s(f); });
    EXPECT_NE(m.find("assimp cannot read it"), std::string::npos) << m;
    std::cout << m << "\n";
}

TEST(BrokenFiles, AMeshWithoutSkeletonIsRefused) {
    const auto dir = huecap::test::scratch_dir("import_static");
    const auto f = write(dir, "box.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string m = error_of([&] { huecap::import_animation(f); });
    EXPECT_NE(m.find("box.obj: no skeleton"), std::string::npos) << m;
}

TEST(BrokenFiles, FormatsByExtension) {
    for (const char* f : {"a.fbx", "b.FBX", "c.dae", "d.gltf", "e.glb", "f.x", "g.md5mesh", "h.md5anim"})
        EXPECT_TRUE(huecap::is_assimp_file(f)) << f;
    for (const char* f : {"a.bvh", "b.c3d", "c.trc", "d.csv", "e.json", "noext"}) EXPECT_FALSE(huecap::is_assimp_file(f)) << f;
}

}  // namespace
