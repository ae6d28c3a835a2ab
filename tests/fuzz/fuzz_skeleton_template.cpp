// libFuzzer target: skeleton templates (skeletons/*.skeleton.json) through parse_skeleton_template.
#include "fuzz_contract.hpp"
#include "huecap/solve/skeleton_template.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace huecap;
    const std::string text(fuzz::as_text(data, size));
    fuzz::expect_result_or_error("parse_skeleton_template", [&] {
        const SkeletonTemplate t = parse_skeleton_template(text, "fuzz.skeleton.json");
        fuzz::require(t.hinges.size() == t.skeleton.joints.size(), "parse_skeleton_template", "a hinge slot per joint");
        for (int r : t.roles)
            fuzz::require(r >= -1 && r < t.skeleton.joint_count(), "parse_skeleton_template",
                          "a role that names no joint");
    });
    return 0;
}
