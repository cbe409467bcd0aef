# oris::library: the viseme library (data + format), phoneme sets and mappings, transcripts,
# the animator. Uses rig only (STYLE.md 1): no Ceres, OpenCV, fit or capture.
oris_add_module(library
  SOURCES
    viseme_library.cpp
    phonemes.cpp
    starter.cpp
    lip_checks.cpp
    pronouncing_dictionary.cpp
    transcript.cpp
    animate.cpp
  PUBLIC oris::rig
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(oris_library PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers

# Front end: oris library / animate / pose --library.
set_property(GLOBAL APPEND PROPERTY ORIS_CLI_SOURCES ${PROJECT_SOURCE_DIR}/cli/cmd_library.cpp)
set_property(GLOBAL APPEND PROPERTY ORIS_CLI_LIBS oris::library)

# `oris animate` encodes H.264 MP4 (+ AAC audio) with FFmpeg's libraries (Debian libav*-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ORIS_LIBAV REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libavutil libswscale libswresample)
get_target_property(_libav_inc PkgConfig::ORIS_LIBAV INTERFACE_INCLUDE_DIRECTORIES)
if(_libav_inc)
  set_target_properties(PkgConfig::ORIS_LIBAV PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_libav_inc}")
endif()
set_property(GLOBAL APPEND PROPERTY ORIS_CLI_SOURCES
  ${PROJECT_SOURCE_DIR}/cli/cmd_animate.cpp
  ${PROJECT_SOURCE_DIR}/cli/video_encoder.cpp
  ${PROJECT_SOURCE_DIR}/cli/plot.cpp)
set_property(GLOBAL APPEND PROPERTY ORIS_CLI_LIBS PkgConfig::ORIS_LIBAV)
