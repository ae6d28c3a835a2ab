// libFuzzer target: rig.json text through rig_from_json (parallel and calibrated rigs; the
// calibrated one runs OpenCV's rectification on whatever the file holds).
#include "fuzz_contract.hpp"
#include "huecap/stereo/rig.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace huecap;
    const std::string text(fuzz::as_text(data, size));
    fuzz::expect_result_or_error("rig_from_json", [&] {
        const StereoRig rig = rig_from_json(text, "fuzz_rig.json");
        fuzz::require(rig.width() > 0 && rig.height() > 0, "rig_from_json", "an image size that is not positive");
    });
    return 0;
}
