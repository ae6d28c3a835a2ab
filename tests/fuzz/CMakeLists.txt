# libFuzzer targets, one per reader: fuzz_<reader> runs the reader's public API on each input
# and aborts when it breaks the readers' contract (see fuzz_contract.hpp). Built with
# -DHUECAP_BUILD_FUZZ=ON and clang; scripts/fuzz.sh builds and runs them with their seeds.
function(huecap_fuzzer name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND HUECAP_FUZZERS fuzz_${name})
  set(HUECAP_FUZZERS ${HUECAP_FUZZERS} PARENT_SCOPE)
endfunction()

set(HUECAP_FUZZERS)
# The file readers (core and io only: quick to build, what CI fuzzes).
huecap_fuzzer(c3d huecap_io)
huecap_fuzzer(trc huecap_io)
huecap_fuzzer(csv huecap_io)
huecap_fuzzer(bvh huecap_io)
add_custom_target(huecap_fuzz_readers DEPENDS ${HUECAP_FUZZERS})
# The JSON documents: rig files, marker colours, marker sets, skeleton templates.
huecap_fuzzer(rig_json huecap_stereo)
huecap_fuzzer(marker_colours huecap_detect)
huecap_fuzzer(marker_set huecap_solve)
huecap_fuzzer(skeleton_template huecap_solve)
add_custom_target(huecap_fuzzers DEPENDS ${HUECAP_FUZZERS})
