// libFuzzer target: marker set documents (skeletons/*.json) through parse_marker_set.
#include "fuzz_contract.hpp"
#include "huecap/solve/marker_set.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace huecap;
    const std::string text(fuzz::as_text(data, size));
    fuzz::expect_result_or_error("parse_marker_set", [&] {
        const MarkerSet set = parse_marker_set(text, "fuzz_markerset.json");
        for (const JointFormula& f : set.joints)
            fuzz::require(f.markers.size() == f.weights.size() && !f.markers.empty(), "parse_marker_set",
                          "a joint formula without one weight per marker");
    });
    return 0;
}
