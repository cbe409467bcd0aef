# oris::c: the C interface (oris.h) as liboris_c.so over liboris (cmake/package.cmake), for C
# programs and FFIs (samples/python/ uses it through ctypes). Sees rig, speech and library only.
add_library(oris_c SHARED oris_c.cpp)
add_library(oris::c ALIAS oris_c)
set_target_properties(oris_c PROPERTIES
  EXPORT_NAME c VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
  INSTALL_RPATH "$ORIGIN")
target_compile_definitions(oris_c PRIVATE ORIS_VERSION="${PROJECT_VERSION}")
target_link_libraries(oris_c PRIVATE oris_shared oris_warnings)
target_compile_options(oris_c PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
target_link_options(oris_c PRIVATE -Wl,--no-undefined)
target_include_directories(oris_c INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/oris>)
install(TARGETS oris_c EXPORT orisTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT oris)
install(FILES oris.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/oris COMPONENT oris)
