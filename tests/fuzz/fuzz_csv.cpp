// libFuzzer target: huecap marker CSV text through parse_markers_csv.
#include <vector>

#include "fuzz_contract.hpp"
#include "huecap/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace huecap;
    std::vector<std::string> warnings;
    fuzz::expect_result_or_error("parse_markers_csv", [&] {
        fuzz::check_markers(parse_markers_csv(fuzz::as_text(data, size), "fuzz.csv", &warnings),
                            "parse_markers_csv");
    });
    return 0;
}
