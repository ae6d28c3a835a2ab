// libFuzzer target: marker_colours.json text through parse_marker_colours.
#include "fuzz_contract.hpp"
#include "huecap/detect/marker_colours_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace huecap;
    const std::string text(fuzz::as_text(data, size));
    fuzz::expect_result_or_error("parse_marker_colours", [&] { (void)parse_marker_colours(text, "fuzz_colours.json"); });
    return 0;
}
