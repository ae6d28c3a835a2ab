# Tests mirror the code: tests/AREA/test_*.cpp. Real recordings are read from ../shared/data
# (or $HUECAP_DATA); tests that need them skip with a message when they are absent.
add_library(huecap_test_support STATIC support/test_support.cpp)
target_include_directories(huecap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(huecap_test_support PUBLIC huecap_core GTest::gtest)
target_compile_definitions(huecap_test_support PRIVATE
  HUECAP_DEFAULT_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  HUECAP_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
  HUECAP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HUECAP_EXE="$<TARGET_FILE:huecap>")

huecap_tests(core      huecap_core)
huecap_tests(io        huecap_io huecap_exporters)
# TinyGLTF before assimp (see the top-level CMakeLists.txt): the tests read glTF with both.
huecap_tests(exporters huecap_exporters huecap_io huecap_solve TinyGLTF::TinyGLTF assimp::assimp)
huecap_tests(colour    huecap_colour)
# Tests that make image and video fixtures themselves use OpenCV's imgcodecs and videoio.
huecap_tests(detect    huecap_detect huecap_stereo ${OpenCV_LIBS})
huecap_tests(stereo    huecap_stereo huecap_detect ${OpenCV_LIBS})
huecap_tests(track     huecap_track)
huecap_tests(capture   huecap_capture ${OpenCV_LIBS})
huecap_tests(solve     huecap_solve huecap_exporters)
huecap_tests(import    huecap_exporters huecap_import)
huecap_tests(cli       huecap_io huecap_exporters)
huecap_tests(batch     huecap_batch)
if(HUECAP_BUILD_RENDER)
  huecap_tests(render  huecap_render huecap_synth huecap_capture huecap_import)
  huecap_tests(synth   huecap_synth)
endif()

huecap_tests(install   huecap_core)
foreach(t ${HUECAP_TESTS_install} test_batch_slurm)
  target_compile_definitions(${t} PRIVATE HUECAP_CMAKE="${CMAKE_COMMAND}" HUECAP_BUILD_TREE="${PROJECT_BINARY_DIR}")
endforeach()

# The CLI tests (and the import tests' `huecap convert` checks) run the huecap executable.
foreach(t ${HUECAP_TESTS_cli} ${HUECAP_TESTS_import} ${HUECAP_TESTS_render} ${HUECAP_TESTS_batch} ${HUECAP_TESTS_install})
  add_dependencies(${t} huecap)
endforeach()
# The glTF and FBX character tests run `huecap convert --onto`; the FBX tests `huecap convert` and `solve`.
add_dependencies(test_exporters_gltf_character huecap)
add_dependencies(test_exporters_fbx_writer huecap)
add_dependencies(test_exporters_fbx_character huecap)
add_dependencies(test_exporters_fbx_blender huecap)
add_dependencies(test_exporters_godot huecap)
# The solver's real-data tests run `huecap solve`.
foreach(t ${HUECAP_TESTS_solve})
  add_dependencies(${t} huecap)
endforeach()

# What CI also runs under AddressSanitizer and UndefinedBehaviorSanitizer: the parsers.
add_custom_target(huecap_parser_tests DEPENDS ${HUECAP_TESTS_core} ${HUECAP_TESTS_io})
