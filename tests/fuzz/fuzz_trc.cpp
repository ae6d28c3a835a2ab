// libFuzzer target: TRC text through parse_trc.
#include <vector>

#include "fuzz_contract.hpp"
#include "huecap/io/trc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace huecap;
    std::vector<std::string> warnings;
    fuzz::expect_result_or_error("parse_trc", [&] {
        fuzz::check_markers(parse_trc(fuzz::as_text(data, size), "fuzz.trc", &warnings), "parse_trc");
    });
    return 0;
}
