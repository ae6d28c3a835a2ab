include(GNUInstallDirs)

# huecap_library(NAME DIR DEPS... [EXCLUDE FILE...]): a static library of every .cpp in DIR but
# the excluded ones (paths relative to the source tree), or an interface target while DIR has
# none yet. Public headers live in include/huecap/; installed, the targets are huecap::NAME.
function(huecap_library name dir)
  cmake_parse_arguments(L "" "" "EXCLUDE" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
  foreach(f ${L_EXCLUDE})
    list(REMOVE_ITEM sources ${PROJECT_SOURCE_DIR}/${f})
  endforeach()
  huecap_library_of(${name} SOURCES ${sources} DEPS ${L_UNPARSED_ARGUMENTS})
endfunction()

# huecap_library_of(NAME SOURCES FILE... DEPS DEP...): the same from a list of sources.
function(huecap_library_of name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  if(L_SOURCES)
    add_library(${name} STATIC ${L_SOURCES})
    target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${name} PUBLIC ${L_DEPS})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${name} INTERFACE ${L_DEPS})
  endif()
  set_property(GLOBAL APPEND PROPERTY HUECAP_LIBRARIES ${name})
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
      PROPERTIES LABELS ${area} ENVIRONMENT "HUECAP_BUILD_DIR=${PROJECT_BINARY_DIR}"
      # Tests keep the colour-table cache in the build tree, never in the user's own (a second
      # variable goes through ENVIRONMENT_MODIFICATION: gtest_discover_tests splits lists).
      ENVIRONMENT_MODIFICATION "XDG_CACHE_HOME=set:${PROJECT_BINARY_DIR}/test-cache")
    list(APPEND targets ${target})
  endforeach()
  set(HUECAP_TESTS_${area} ${targets} PARENT_SCOPE)
endfunction()

# huecap_bench(NAME LIBS...): bench/NAME.cpp as an executable huecap_NAME.
function(huecap_bench name)
  add_executable(huecap_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(huecap_${name} PRIVATE ${ARGN})
endfunction()
