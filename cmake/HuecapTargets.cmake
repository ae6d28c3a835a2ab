# huecap_library(NAME DIR DEPS...): a static library of every .cpp in DIR, or an interface
# target while DIR has none yet. Public headers live in include/huecap/.
function(huecap_library name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

# huecap_tests(AREA LIBS...): one GoogleTest executable per tests/AREA/test_*.cpp, named
# test_AREA_<file>, labelled AREA in CTest.
function(huecap_tests area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/test_*.cpp)
  set(targets)
  foreach(src ${sources})
    get_filename_component(stem ${src} NAME_WE)
    string(REGEX REPLACE "^test_" "" stem ${stem})
    set(target test_${area}_${stem})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE huecap_test_support ${ARGN} GTest::gtest GTest::gtest_main)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS ${area} ENVIRONMENT "HUECAP_BUILD_DIR=${PROJECT_BINARY_DIR}")
    list(APPEND targets ${target})
  endforeach()
  set(HUECAP_TESTS_${area} ${targets} PARENT_SCOPE)
endfunction()

# huecap_bench(NAME LIBS...): bench/NAME.cpp as an executable huecap_NAME.
function(huecap_bench name)
  add_executable(huecap_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(huecap_${name} PRIVATE ${ARGN})
endfunction()
