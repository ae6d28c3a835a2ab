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
if(HUECAP_BUILD_RENDER)
  find_package(glm REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  # OSMesa exports the GL API itself.
  add_compile_definitions(GL_GLEXT_PROTOTYPES HUECAP_HAVE_RENDER=1)
endif()

include(cmake/HuecapTargets.cmake)

# Libraries, one per stage; dependencies run one way (core <- stages <- exporters, render <- cli).
huecap_library(huecap_core      src/core    Eigen3::Eigen Threads::Threads)
huecap_library(huecap_io        src/io      huecap_core)
huecap_library(huecap_colour    src/colour  huecap_core)
huecap_library(huecap_detect    src/detect  huecap_colour nlohmann_json::nlohmann_json ${OpenCV_LIBS})
huecap_library(huecap_stereo    src/stereo  huecap_core nlohmann_json::nlohmann_json ${OpenCV_LIBS})
huecap_library(huecap_track     src/track   huecap_stereo huecap_detect)
huecap_library(huecap_solve     src/solve   huecap_io nlohmann_json::nlohmann_json)
# The capture chain (frame sources -> detect -> link -> track) and marker sets as tracker models.
huecap_library(huecap_capture   src/capture huecap_track huecap_solve)
# TinyGLTF before assimp: assimp pulls in libdraco, which carries another copy of tinygltf.
huecap_library(huecap_exporters exporters   huecap_io TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json ZLIB::ZLIB)
huecap_library(huecap_import    src/import  huecap_exporters assimp::assimp)
huecap_library(huecap_batch     src/batch   huecap_core nlohmann_json::nlohmann_json)
target_compile_definitions(huecap_batch PRIVATE HUECAP_VERSION="${PROJECT_VERSION}")
set(HUECAP_CLI_LIBS huecap_core huecap_io huecap_colour huecap_detect huecap_stereo huecap_track
    huecap_solve huecap_capture huecap_exporters huecap_import huecap_batch)
if(HUECAP_BUILD_RENDER)
  huecap_library(huecap_render  render      huecap_solve huecap_exporters huecap_detect huecap_stereo glm::glm PkgConfig::OSMESA ${OpenCV_LIBS})
  list(APPEND HUECAP_CLI_LIBS huecap_render)
endif()

# Data shipped with the project (skeleton templates, marker sets) is found by one function,
# huecap::skeletons_dir() (src/core/data_folder.cpp): $HUECAP_SKELETONS, the install prefix's
# share/huecap, else the source tree, whose path only that file is compiled with.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/core/data_folder.cpp PROPERTIES
  COMPILE_DEFINITIONS HUECAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB HUECAP_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(huecap ${HUECAP_CLI_SOURCES})
target_link_libraries(huecap PRIVATE ${HUECAP_CLI_LIBS} CLI11::CLI11)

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
