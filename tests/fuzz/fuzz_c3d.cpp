// libFuzzer target: C3D bytes through read_c3d_bytes, with the default options and with every
// option flipped (so the non-marker, prefix and zero-as-missing paths are fuzzed too).
#include <vector>

#include "fuzz_contract.hpp"
#include "huecap/io/c3d.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace huecap;
    const std::string_view bytes = fuzz::as_text(data, size);
    std::vector<std::string> warnings;
    MarkerReadOptions defaults;
    defaults.warnings = &warnings;
    MarkerReadOptions flipped;
    flipped.zero_is_missing = true;
    flipped.keep_non_markers = true;
    flipped.strip_prefixes = false;
    for (const MarkerReadOptions& options : {defaults, flipped})
        fuzz::expect_result_or_error("read_c3d_bytes", [&] {
            const MarkerSequence m = read_c3d_bytes(bytes, "fuzz.c3d", options);
            fuzz::check_markers(m, "read_c3d_bytes");
            fuzz::require(m.residuals.size() == m.positions.size(), "read_c3d_bytes", "a residual per sample");
        });
    return 0;
}
