// GLB write throughput for the 31-joint CMU skeleton (cmu_131_01.bvh, 994 frames at 120 Hz):
// frames per second of motion written, with the capsule body and without (`--mesh none`),
// to memory and through AtomicFile to disk; and beside it the FBX writer (skeleton and curves,
// no mesh: compare with `--mesh none`). Then both writers with a skinned character mesh, as
// `--onto` writes one: the capsule body handed over as the character (CharacterMesh).
//
// Each figure is the steady state of repeated writes with glibc told to keep freed memory
// (M_TRIM_THRESHOLD, M_MMAP_THRESHOLD): otherwise, depending on the exact sizes, malloc hands
// the megabyte-sized blocks back to the kernel after every file and the next one pays fresh page
// faults (10x slower on a virtual machine), which measures the allocator, not the writer. The
// first write of the run (cold memory, what a one-file `huecap convert` pays) is printed apart.
//
//   huecap_bench_gltf [path/to/cmu_131_01.bvh] [--seconds S]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <malloc.h>
#include <unistd.h>

#include "huecap/exporters/body_mesh.hpp"
#include "huecap/exporters/character_mesh.hpp"
#include "huecap/exporters/fbx_writer.hpp"
#include "huecap/exporters/gltf_writer.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/units.hpp"

namespace {

namespace fs = std::filesystem;

// The capsule body as a user's character: what --onto gives the writers, without assimp.
huecap::CharacterMesh capsule_character(const huecap::Skeleton& skeleton) {
    const huecap::BodyMesh body = huecap::build_body_mesh(skeleton, {});
    huecap::CharacterMesh mesh;
    huecap::set_bind_pose(mesh, skeleton);
    huecap::CharacterMeshPart part;
    part.name = "Body";
    part.material = "Skin";
    part.positions = body.positions;
    part.normals = body.normals;
    part.indices = body.indices;
    for (std::size_t v = 0; v < body.positions.size(); ++v) {
        part.influences.emplace_back();
        for (int k = 0; k < 4; ++k)
            if (body.weights[v][k] > 0) part.influences.back().push_back({body.joints[v][k], body.weights[v][k]});
    }
    mesh.parts.push_back(std::move(part));
    return mesh;
}
using Clock = std::chrono::steady_clock;

struct Figures {
    double frames_per_s, mb_per_s, ms_per_file;
    std::size_t bytes;
};

// Repeats `write` for at least `seconds` (and at least 3 times); returns throughput figures.
template <typename Write>
Figures measure(const huecap::Clip& clip, double seconds, Write write) {
    std::size_t bytes = write();  // warm-up
    int runs = 0;
    const auto start = Clock::now();
    double elapsed = 0;
    while (runs < 3 || elapsed < seconds) {
        bytes = write();
        ++runs;
        elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    }
    return {clip.frame_count() * runs / elapsed, bytes * runs / elapsed / 1e6, 1000 * elapsed / runs, bytes};
}

void print(const char* what, const Figures& f) {
    std::printf("%-34s %10.0f frames/s %8.1f MB/s %8.2f ms/file %9zu bytes\n", what, f.frames_per_s, f.mb_per_s,
                f.ms_per_file, f.bytes);
}

}  // namespace

int main(int argc, char** argv) {
    fs::path bvh = fs::path(HUECAP_SOURCE_DIR) / ".." / "shared" / "data" / "bvh" / "cmu_131_01.bvh";
    if (const char* data = std::getenv("HUECAP_DATA"); data && *data) bvh = fs::path(data) / "bvh" / "cmu_131_01.bvh";
    double seconds = 1.0;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc)
            seconds = std::atof(argv[++i]);
        else
            bvh = argv[i];
    }
    if (!fs::exists(bvh)) {
        std::fprintf(stderr, "bench_gltf: %s not found (pass the path or set HUECAP_DATA)\n", bvh.string().c_str());
        return 1;
    }
    try {
        huecap::BvhReadOptions read;
        read.scale = *huecap::metres_per_unit("cmu");
        const huecap::Clip clip = huecap::read_bvh(bvh, read);
        std::printf("GLB write, %s: %d joints, %d frames at %.0f Hz\n", bvh.filename().string().c_str(),
                    clip.joint_count(), clip.frame_count(), clip.rate);

        huecap::GltfWriteOptions body, none;
        body.binary = none.binary = true;
        none.mesh = false;
        const auto cold_start = Clock::now();
        const std::size_t cold_bytes = huecap::gltf_to_bytes(clip, body).size();
        std::printf("%-34s %10.2f ms (%zu bytes)\n", "first GLB, capsule body (cold)",
                    1000 * std::chrono::duration<double>(Clock::now() - cold_start).count(), cold_bytes);
        mallopt(M_TRIM_THRESHOLD, 256 << 20);
        mallopt(M_MMAP_THRESHOLD, 64 << 20);
        print("GLB in memory, capsule body", measure(clip, seconds, [&] { return huecap::gltf_to_bytes(clip, body).size(); }));
        print("GLB in memory, --mesh none", measure(clip, seconds, [&] { return huecap::gltf_to_bytes(clip, none).size(); }));
        print("FBX in memory", measure(clip, seconds, [&] { return huecap::fbx_to_bytes(clip).size(); }));
        const huecap::CharacterMesh character = capsule_character(clip.skeleton);
        std::printf("character mesh: %d vertices, %d triangles\n", character.vertex_count(), character.triangle_count());
        huecap::GltfWriteOptions glb_character = body;
        glb_character.character = &character;
        huecap::FbxWriteOptions fbx_character;
        fbx_character.character = &character;
        print("GLB in memory, character", measure(clip, seconds, [&] { return huecap::gltf_to_bytes(clip, glb_character).size(); }));
        print("FBX in memory, character", measure(clip, seconds, [&] { return huecap::fbx_to_bytes(clip, fbx_character).size(); }));

        const fs::path out = fs::temp_directory_path() / ("huecap_bench_gltf_" + std::to_string(::getpid()) + ".glb");
        auto to_disk = [&](const huecap::GltfWriteOptions& o) {
            huecap::write_gltf(clip, out, o);
            return static_cast<std::size_t>(fs::file_size(out));
        };
        print("GLB file (AtomicFile), capsule body", measure(clip, seconds, [&] { return to_disk(body); }));
        print("GLB file (AtomicFile), --mesh none", measure(clip, seconds, [&] { return to_disk(none); }));
        const fs::path fbx = fs::path(out).replace_extension(".fbx");
        print("FBX file (AtomicFile)", measure(clip, seconds, [&] {
                  huecap::write_fbx(clip, fbx);
                  return static_cast<std::size_t>(fs::file_size(fbx));
              }));
        fs::remove(fbx);
        fs::remove(out);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_gltf: %s\n", e.what());
        return 1;
    }
    return 0;
}
