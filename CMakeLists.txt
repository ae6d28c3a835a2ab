cmake_minimum_required(VERSION 3.16)
project(huecap VERSION 0.1.0 LANGUAGES CXX)

# huecap: colour-marker stereo motion capture to BVH and glTF. See README.md.

option(HUECAP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HUECAP_BUILD_RENDER "Build the OSMesa renderer (render/, huecap render/synth/demo)" ON)
option(HUECAP_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(HUECAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HUECAP_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz/ (clang; see scripts/fuzz.sh)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)
if(HUECAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
include(cmake/HuecapFuzz.cmake)

message(STATUS "huecap ${PROJECT_VERSION}: build type ${CMAKE_BUILD_TYPE}")
message(STATUS "  HUECAP_BUILD_TESTS  = ${HUECAP_BUILD_TESTS}")
message(STATUS "  HUECAP_BUILD_RENDER = ${HUECAP_BUILD_RENDER}")
message(STATUS "  HUECAP_BUILD_BENCH  = ${HUECAP_BUILD_BENCH}")
message(STATUS "  HUECAP_SANITIZE     = ${HUECAP_SANITIZE}")
message(STATUS "  HUECAP_BUILD_FUZZ   = ${HUECAP_BUILD_FUZZ}")

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(assimp REQUIRED)
find_package(ZLIB REQUIRED)  # compressed arrays in FBX files
find_package(PkgConfig REQUIRED)
# Video is decoded in-process (src/stereo/ffmpeg_decoder.cpp).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
# The OpenCV modules the capture chain links. Each module more costs a capture's start-up the
# libraries it loads: videoio and imgcodecs pull in about 220 (GStreamer, GDAL, ...); image files
# go through a module loaded on first use instead (huecap_image_files below).
set(HUECAP_OPENCV_VISION opencv_core opencv_imgproc opencv_calib3d)
if(HUECAP_BUILD_RENDER)
  find_package(glm REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  # OSMesa exports the GL API itself.
  add_compile_definitions(GL_GLEXT_PROTOTYPES HUECAP_HAVE_RENDER=1)
endif()

include(cmake/HuecapTargets.cmake)
include(cmake/HuecapPrograms.cmake)

# Dependencies run one way: a target includes and links only targets defined above it here,
#   core <- io, colour, image_files <- detect, stereo, solve, exporters, import_core
#   <- track (stereo, detect) <- capture (track, and the solver's marker sets as tracker models),
#      import (the assimp readers) <- render <- the programs (src/cli/); batch needs only core.
# The maths never includes an exporter or the renderer; the renderer only draws; OpenCV, OSMesa,
# assimp and ffmpeg are linked only by the programs whose subcommands use them, never by the
# front (bin/huecap).
huecap_library(huecap_core      src/core    Eigen3::Eigen Threads::Threads)
huecap_library(huecap_io        src/io      huecap_core nlohmann_json::nlohmann_json)
huecap_library(huecap_colour    src/colour  huecap_core)
# Image files through OpenCV's imgcodecs, in a module (huecap-image-codecs.so) that
# huecap_image_files loads the first time an image is read or written (image_files.hpp).
add_library(huecap_image_codecs MODULE src/image_files/opencv_image_codecs.cpp)
target_link_libraries(huecap_image_codecs PRIVATE opencv_imgcodecs)
set_target_properties(huecap_image_codecs PROPERTIES PREFIX "" OUTPUT_NAME huecap-image-codecs
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS huecap_image_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/huecap COMPONENT runtime)
huecap_library(huecap_image_files src/image_files huecap_core opencv_core ${CMAKE_DL_LIBS}
  EXCLUDE src/image_files/opencv_image_codecs.cpp)
target_compile_definitions(huecap_image_files PRIVATE HUECAP_IMAGE_CODECS_BUILT="$<TARGET_FILE:huecap_image_codecs>"
  HUECAP_IMAGE_CODECS_INSTALLED="${CMAKE_INSTALL_FULL_LIBEXECDIR}/huecap/huecap-image-codecs.so")
add_dependencies(huecap_image_files huecap_image_codecs)
huecap_library(huecap_detect    src/detect  huecap_colour huecap_image_files nlohmann_json::nlohmann_json
  ${HUECAP_OPENCV_VISION})
# The detector's square roots inline to one instruction (no errno to set: the values are the same).
target_compile_options(huecap_detect PRIVATE -fno-math-errno)
huecap_library(huecap_stereo    src/stereo  huecap_io huecap_image_files nlohmann_json::nlohmann_json
  ${HUECAP_OPENCV_VISION} PkgConfig::FFMPEG)
huecap_library(huecap_solve     src/solve   huecap_io nlohmann_json::nlohmann_json)
huecap_library(huecap_track     src/track   huecap_stereo huecap_detect)
# The capture chain (frame sources -> detect -> link -> track) and marker sets as tracker models.
huecap_library(huecap_capture   src/capture huecap_track huecap_solve)
# TinyGLTF before assimp: assimp pulls in libdraco, which carries another copy of tinygltf.
huecap_library(huecap_exporters exporters   huecap_io TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json ZLIB::ZLIB)
# src/import: joint pairing and retargeting need no assimp (huecap_import_core); the readers that
# do are huecap_import. The front links their stand-ins instead (huecap_import_handoff), which
# hand a command naming an FBX, Collada, glTF... file over to huecap-import.
set(HUECAP_ASSIMP_READERS src/import/assimp_scene.cpp src/import/animation.cpp src/import/character.cpp
    src/import/node_skeleton.cpp)
huecap_library(huecap_import_core src/import huecap_io nlohmann_json::nlohmann_json
  EXCLUDE ${HUECAP_ASSIMP_READERS} src/import/onto.cpp src/import/assimp_handoff.cpp)
# TinyGLTF is named only to come before assimp wherever assimp is linked (the draco clash above).
huecap_library_of(huecap_import SOURCES ${HUECAP_ASSIMP_READERS} src/import/onto.cpp
  DEPS huecap_import_core TinyGLTF::TinyGLTF assimp::assimp)
huecap_library_of(huecap_import_handoff SOURCES src/import/assimp_handoff.cpp src/import/onto.cpp
  DEPS huecap_import_core)
huecap_library(huecap_batch     src/batch   huecap_core nlohmann_json::nlohmann_json)
target_compile_definitions(huecap_batch PRIVATE HUECAP_VERSION="${PROJECT_VERSION}")
if(HUECAP_BUILD_RENDER)
  # render/ only draws; synthetic takes (filmed with a rig, written with their truth) and their
  # scoring are src/synth.
  huecap_library(huecap_render  render      huecap_solve huecap_detect glm::glm PkgConfig::OSMESA ${OpenCV_LIBS})
  huecap_library(huecap_synth   src/synth   huecap_render huecap_capture huecap_exporters)
endif()

# Data shipped with the project (skeleton templates, marker sets) is found by one function,
# huecap::skeletons_dir() (src/core/data_folder.cpp): $HUECAP_SKELETONS, the install prefix's
# share/huecap, else the source tree, whose path only that file is compiled with.
# An installed library also looks in the data folder of the prefix it was configured for.
set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/core/data_folder.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  HUECAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HUECAP_CONFIGURED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/huecap")

# The colour-table cache (src/colour/marker_class_lut_cache.cpp) is keyed by the table code's
# version: a hash of src/colour and its headers, taken again whenever one of them changes.
file(GLOB HUECAP_COLOUR_CODE ${PROJECT_SOURCE_DIR}/src/colour/*.cpp ${PROJECT_SOURCE_DIR}/include/huecap/colour/*.hpp)
list(SORT HUECAP_COLOUR_CODE)
set(colour_hashes "")
foreach(f ${HUECAP_COLOUR_CODE})
  file(SHA256 ${f} h)
  string(APPEND colour_hashes ${h})
endforeach()
string(SHA256 HUECAP_COLOUR_TABLE_CODE "${colour_hashes}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HUECAP_COLOUR_CODE})
set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/colour/marker_class_lut_cache.cpp APPEND PROPERTY
  COMPILE_DEFINITIONS HUECAP_COLOUR_TABLE_CODE="${HUECAP_COLOUR_TABLE_CODE}")

# The programs (src/cli/program.hpp). `huecap` is the front: it runs --help, --version, info,
# convert and solve itself, linking none of OpenCV, OSMesa, assimp or ffmpeg, and hands every
# other subcommand (and a file only assimp reads) to the program below that carries it. A new
# subcommand src/cli/NAME.cpp joins the COMMANDS of the program whose libraries it needs.
huecap_program(huecap-vision COMMANDS calibrate rig capture
  LIBS huecap_capture huecap_track huecap_stereo huecap_detect huecap_solve huecap_exporters huecap_io)
huecap_program(huecap-import COMMANDS info convert solve
  LIBS huecap_solve huecap_exporters huecap_import huecap_stereo)
# `solve --rig` reads the stereo rig (OpenCV): the front hands it to huecap-import.
target_compile_definitions(huecap-import PRIVATE HUECAP_WITH_STEREO=1)
if(HUECAP_BUILD_RENDER)
  huecap_program(huecap-render COMMANDS synth render demo
    LIBS huecap_synth huecap_render huecap_capture huecap_track huecap_stereo huecap_detect huecap_solve huecap_exporters huecap_import)
endif()
huecap_front(huecap COMMANDS info convert solve batch
  LIBS huecap_solve huecap_exporters huecap_import_handoff huecap_batch)

include(cmake/HuecapInstall.cmake)

if(HUECAP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(HUECAP_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(HUECAP_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
