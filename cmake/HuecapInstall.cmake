# `cmake --install`: the programs (bin/huecap, libexec/huecap/huecap-*, see HuecapPrograms.cmake),
# the data under share/huecap, the headers and static libraries with a CMake package, so that
# `find_package(huecap)` gives C++ users huecap::core, huecap::io, huecap::solve, ...; CPack makes
# a .deb of the same tree (`cpack -G DEB` in the build folder).
include(CMakePackageConfigHelpers)

# huecap_skeletons_dir() relies on this layout: <prefix>/share/huecap/skeletons.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/skeletons DESTINATION ${CMAKE_INSTALL_DATADIR}/huecap COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/huecap DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)

get_property(huecap_libraries GLOBAL PROPERTY HUECAP_LIBRARIES)
foreach(lib ${huecap_libraries})
  string(REGEX REPLACE "^huecap_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
endforeach()
install(TARGETS ${huecap_libraries} EXPORT huecapTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(HUECAP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/huecap)
install(EXPORT huecapTargets NAMESPACE huecap:: DESTINATION ${HUECAP_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/huecapConfig.cmake.in
  ${PROJECT_BINARY_DIR}/huecapConfig.cmake INSTALL_DESTINATION ${HUECAP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/huecapConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/huecapConfig.cmake ${PROJECT_BINARY_DIR}/huecapConfigVersion.cmake
        DESTINATION ${HUECAP_CMAKE_DIR} COMPONENT dev)

set(CPACK_PACKAGE_NAME huecap)
set(CPACK_PACKAGE_VENDOR huecap)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Colour-marker stereo motion capture to BVH and glTF")
set(CPACK_PACKAGE_CONTACT "huecap maintainers <huecap@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends: from the shared libraries the programs load,
set(CPACK_DEBIAN_PACKAGE_DEPENDS ffmpeg)  # and the ffmpeg program that encodes rendered video
set(CPACK_DEB_COMPONENT_INSTALL OFF)    # one package: programs, data, headers, CMake package
include(CPack)
