cmake_minimum_required(VERSION 3.25)
project(oris VERSION 0.2.0 LANGUAGES C CXX)

# ---- options ---------------------------------------------------------------------------------
option(ORIS_WARNINGS_AS_ERRORS "-Werror on oris targets" OFF)  # .ci/run turns it on
option(ORIS_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(ORIS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ORIS_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(ORIS_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; .ci/fuzz)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(ORIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ORIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ORIS_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every oris library
endif()

# ---- dependencies (Debian 12 packages; .ci/install-deps installs them) -----------------------
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)  # no version file: pass no version
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

# Third-party headers are SYSTEM so their warnings are not ours.
foreach(dep glm::glm OpenMeshCore nlohmann_json::nlohmann_json CLI11::CLI11)
  get_target_property(_inc ${dep} INTERFACE_INCLUDE_DIRECTORIES)
  if(_inc)
    set_target_properties(${dep} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_inc}")
  endif()
endforeach()

add_library(oris_warnings INTERFACE)
target_compile_options(oris_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
    $<$<BOOL:${ORIS_WARNINGS_AS_ERRORS}>:-Werror>)

# ---- vocabulary: header-only, shared by every module ------------------------------------------
add_library(oris_vocab INTERFACE)
add_library(oris::vocab ALIAS oris_vocab)
target_include_directories(oris_vocab INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(oris_vocab INTERFACE glm::glm nlohmann_json::nlohmann_json)
target_compile_features(oris_vocab INTERFACE cxx_std_20)

function(oris_add_module name)  # one static library per module
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(oris_${name} STATIC ${M_SOURCES})
  add_library(oris::${name} ALIAS oris_${name})
  target_compile_features(oris_${name} PUBLIC cxx_std_20)
  target_link_libraries(oris_${name} PUBLIC oris::vocab ${M_PUBLIC} PRIVATE oris_warnings ${M_PRIVATE})
endfunction()

# ---- track IO: lip track files, shared by capture (writes) and fit (reads); no mesh code ----
oris_add_module(trackio SOURCES rig/track_io.cpp PRIVATE nlohmann_json::nlohmann_json)

# ---- rig: mesh, landmarks, muscle placement, deformation, lip measurement --------------------
oris_add_module(rig
  SOURCES
    rig/mesh.cpp
    rig/landmarks.cpp
    rig/rig_io.cpp
    rig/lip_regions.cpp
    rig/place.cpp
    rig/deform.cpp
    rig/measure.cpp
    rig/mouth_parts.cpp
    rig/detail/triangle_bvh.cpp
    rig/eyelids.cpp
  PUBLIC OpenMeshCore
  PRIVATE nlohmann_json::nlohmann_json)
# GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh's Property.hh when inlined here.
target_compile_options(oris_rig PRIVATE -Wno-maybe-uninitialized)
find_package(ZLIB REQUIRED)  # meshes may be gzip-compressed (<name>.obj.gz)
target_link_libraries(oris_rig PRIVATE ZLIB::ZLIB)

# ---- render: headless EGL + OpenGL 3.3 core --------------------------------------------------
oris_add_module(render
  SOURCES render/render.cpp render/png.cpp
  PRIVATE OpenGL::EGL OpenGL::OpenGL)
find_package(PNG REQUIRED)
target_link_libraries(oris_render PRIVATE PNG::PNG)

# ---- the modules above the vocabulary, bottom up (README "Layout"): speech beside rig; capture,
# fit, library, media above them; author and produce on top; the oris program last.
foreach(module speech capture fit library media gltf author produce cli)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# ---- the installed package (liboris, orisConfig.cmake, oris.pc, cpack) and the C interface ----
include(cmake/package.cmake)
add_subdirectory(capi)

# ---- fuzz targets (and the readers the fuzz regression test feeds) ----------------------------
if(ORIS_FUZZ OR ORIS_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()

# ---- tests and benchmarks --------------------------------------------------------------------
if(ORIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ORIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()
