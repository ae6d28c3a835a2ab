// libFuzzer target: BVH text through parse_bvh (hierarchy and motion).
#include "fuzz_contract.hpp"
#include "huecap/io/bvh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace huecap;
    fuzz::expect_result_or_error("parse_bvh", [&] {
        const Clip clip = parse_bvh(fuzz::as_text(data, size), "fuzz.bvh");
        const std::size_t samples = static_cast<std::size_t>(clip.frame_count()) * clip.skeleton.joints.size();
        fuzz::require(clip.translations.size() == samples && clip.rotations.size() == samples, "parse_bvh",
                      "not one translation and rotation per joint and frame");
        fuzz::require(std::isfinite(clip.rate) && clip.rate > 0, "parse_bvh", "the rate is not positive and finite");
    });
    return 0;
}
