// Frame rates from key times (glTF states none): generated glTF takes at 24, 25, 29.97, 60 and
// 120 Hz whose keys sit a hair off the frame grid, one key repeated a hair after another (as
// merged x/y/z curves leave them), read at their own rate with every frame; keys at no common
// rate are read at the rate they give, with a note saying how to choose one (--rate).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "huecap/import/animation.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;

namespace {

// A two-node glTF (Hips, Knee) whose Knee rotation is keyed at `times`; the keys in keys.bin.
fs::path write_keyed_gltf(const fs::path& dir, const std::string& name, const std::vector<float>& times) {
    std::vector<float> data(times);
    for (std::size_t k = 0; k < times.size(); ++k) {
        const float a = 0.01f * static_cast<float>(k);
        for (float v : {std::sin(a / 2), 0.0f, 0.0f, std::cos(a / 2)}) data.push_back(v);  // x y z w
    }
    std::ofstream(dir / (name + ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
    const std::size_t n = times.size();
    const std::string gltf =
        "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
        "\"nodes\":[{\"name\":\"Hips\",\"translation\":[0,0.9,0],\"children\":[1]},{\"name\":\"Knee\",\"translation\":[0,-0.45,0]}],"
        "\"buffers\":[{\"uri\":\"" + name + ".bin\",\"byteLength\":" + std::to_string(data.size() * 4) + "}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" + std::to_string(n * 4) + "},"
        "{\"buffer\":0,\"byteOffset\":" + std::to_string(n * 4) + ",\"byteLength\":" + std::to_string(n * 16) + "}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(n) +
        ",\"type\":\"SCALAR\",\"min\":[" + std::to_string(*std::min_element(times.begin(), times.end())) + "],\"max\":[" +
        std::to_string(*std::max_element(times.begin(), times.end())) + "]},"
        "{\"bufferView\":1,\"componentType\":5126,\"count\":" + std::to_string(n) + ",\"type\":\"VEC4\"}],"
        "\"animations\":[{\"name\":\"take\",\"samplers\":[{\"input\":0,\"output\":1,\"interpolation\":\"LINEAR\"}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"rotation\"}}]}]}";
    const fs::path path = dir / (name + ".gltf");
    std::ofstream(path) << gltf;
    return path;
}

// `frames` keys at `rate`, each up to 0.5% of a frame off the grid, and frame 3's key repeated
// 20 microseconds later.
std::vector<float> keys_a_hair_off(double rate, int frames, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> hair(-0.005, 0.005);
    std::vector<float> t;
    for (int f = 0; f < frames; ++f) {
        t.push_back(static_cast<float>((f + (f == 0 || f == frames - 1 ? 0.0 : hair(rng))) / rate));
        if (f == 3) t.push_back(t.back() + 2e-5f);
    }
    return t;
}

}  // namespace

TEST(KeyRates, KeysAHairOffTheGridReadAtTheirRateWithEveryFrame) {
    const fs::path dir = huecap::test::scratch_dir("key_rates");
    for (const double rate : {24.0, 25.0, 30000.0 / 1001, 60.0, 120.0}) {
        const int frames = static_cast<int>(std::lround(2.5 * rate));
        const fs::path file = write_keyed_gltf(dir, "take" + std::to_string(std::lround(rate * 100)),
                                               keys_a_hair_off(rate, frames, static_cast<unsigned>(rate)));
        std::vector<std::string> notes;
        huecap::AnimationImportOptions options;
        options.warnings = &notes;
        const huecap::Clip clip = huecap::import_animation(file, options);
        std::printf("keys at %.3f Hz: read at %.4f Hz, %d of %d frames\n", rate, clip.rate, clip.frame_count(), frames);
        EXPECT_NEAR(clip.rate, rate, 1e-9 * rate);
        EXPECT_EQ(clip.frame_count(), frames);
        EXPECT_TRUE(notes.empty()) << notes.front();
    }
}

TEST(KeyRates, KeysAtNoCommonRateAreReadAtTheirsWithANoteNamingRate) {
    const fs::path dir = huecap::test::scratch_dir("key_rates_odd");
    std::vector<float> t;
    for (int f = 0; f < 40; ++f) t.push_back(static_cast<float>(f / 37.3));
    std::vector<std::string> notes;
    huecap::AnimationImportOptions options;
    options.warnings = &notes;
    const huecap::Clip clip = huecap::import_animation(write_keyed_gltf(dir, "odd", t), options);
    EXPECT_NEAR(clip.rate, 37.3, 1e-3);
    EXPECT_EQ(clip.frame_count(), 40);
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_NE(notes[0].find("--rate"), std::string::npos) << notes[0];
    options.rate = 50;
    EXPECT_EQ(huecap::import_animation(write_keyed_gltf(dir, "odd", t), options).frame_count(), 53);  // 39 / 37.3 s at 50 Hz
}
