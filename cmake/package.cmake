# The installed package (README "oris inside other programs"): liboris (a shared library of the
# vocabulary, rig, speech and library modules: everything a program needs to place a rig, pose it
# and animate it, live or from a transcript), liboris_c (the C interface, capi/oris.h), their
# headers, the oris program, the samples, orisConfig.cmake + version file, oris.pc; `cpack -G
# DEB` makes the Debian package. Shared, so that the private dependencies of speech
# (pocketsphinx, espeak-ng, FFmpeg) stay inside liboris: a consumer links oris::oris and nothing
# else, and needs only GLM (the public headers' one third-party header) to compile.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ORIS_PACKAGED_MODULES oris_trackio oris_rig oris_speech oris_library)
set_target_properties(${ORIS_PACKAGED_MODULES} PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(oris_shared SHARED ${PROJECT_SOURCE_DIR}/cmake/liboris.cpp)
add_library(oris::oris ALIAS oris_shared)
set_target_properties(oris_shared PROPERTIES
  OUTPUT_NAME oris EXPORT_NAME oris VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_compile_definitions(oris_shared PRIVATE ORIS_VERSION="${PROJECT_VERSION}")
# every object of the modules (whole archive), then the modules again for their own dependencies
set(_archives)
foreach(m ${ORIS_PACKAGED_MODULES})
  list(APPEND _archives $<TARGET_FILE:${m}>)
endforeach()
target_link_libraries(oris_shared
  PRIVATE -Wl,--whole-archive ${_archives} -Wl,--no-whole-archive ${ORIS_PACKAGED_MODULES} oris_warnings
  INTERFACE glm::glm)
add_dependencies(oris_shared ${ORIS_PACKAGED_MODULES})
target_include_directories(oris_shared INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/oris>)
target_compile_features(oris_shared INTERFACE cxx_std_20)
target_link_options(oris_shared PRIVATE -Wl,--no-undefined)

# ---- install ---------------------------------------------------------------------------------
install(TARGETS oris_shared EXPORT orisTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT oris)
foreach(dir rig rig/vocab speech library)
  file(GLOB _headers ${PROJECT_SOURCE_DIR}/${dir}/*.h)
  install(FILES ${_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/oris/${dir} COMPONENT oris)
endforeach()
install(TARGETS oris RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT oris)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/samples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/oris/samples
  COMPONENT oris PATTERN "__pycache__" EXCLUDE)

install(EXPORT orisTargets NAMESPACE oris:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/oris COMPONENT oris)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/orisConfig.cmake.in
  ${PROJECT_BINARY_DIR}/orisConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/oris)
# 0.x: a minor version may change the API, so find_package(oris 0.2) takes 0.2.* only
write_basic_package_version_file(${PROJECT_BINARY_DIR}/orisConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/orisConfig.cmake ${PROJECT_BINARY_DIR}/orisConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/oris COMPONENT oris)
string(REGEX REPLACE "[^/]+" ".." ORIS_PC_UP "${CMAKE_INSTALL_LIBDIR}/pkgconfig")  # relocatable
configure_file(${PROJECT_SOURCE_DIR}/cmake/oris.pc.in ${PROJECT_BINARY_DIR}/oris.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/oris.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT oris)

# ---- the Debian package ----------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME oris)
set(CPACK_PACKAGE_VENDOR "oris")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "expressive visual speech on a geometric muscle face: library, C interface and program")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "oris developers <oris@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the run-time libraries, from dpkg-shlibdeps
# compiling against the headers needs GLM (and nlohmann-json for rig/vocab/json_io.h)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libglm-dev, nlohmann-json3-dev")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "cmake, pkg-config, g++")
include(CPack)
