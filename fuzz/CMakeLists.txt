# The readers every fuzz target drives (fuzz/readers.h), shared with the fuzz regression test
# (tests/fuzz_regression_test.cpp). The MPEG program-stream walker, the --set parser and the
# author module's clip manifest and shape map are compiled in from capture/, cli/ and author/ so
# fuzzing needs neither OpenCV/dlib, render, media nor the program.
add_library(oris_fuzz_readers STATIC
  readers.cpp
  ${PROJECT_SOURCE_DIR}/capture/detail/mpeg_ps.cpp
  ${PROJECT_SOURCE_DIR}/cli/common.cpp
  ${PROJECT_SOURCE_DIR}/author/manifest.cpp
  ${PROJECT_SOURCE_DIR}/author/shape_map.cpp)
target_link_libraries(oris_fuzz_readers
  PUBLIC oris::rig oris::trackio oris::speech oris::fit oris::library oris::gltf CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE oris_warnings)
target_compile_definitions(oris_fuzz_readers PRIVATE
  ORIS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples" ORIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(oris_fuzz_readers PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers

# libFuzzer targets, fuzz_<reader>: `bash .ci/fuzz [SECONDS]` builds and runs them.
if(ORIS_FUZZ)
  set(ORIS_FUZZ_READERS
    mesh_obj mesh_ply mesh_off mesh_stl rig landmarks library targets lip_track_json
    activation_track emotion_track transcript_lab transcript_textgrid transcript_mfa
    transcript_rhubarb_tsv transcript_rhubarb_json transcript_align transcript_tsv mpeg_ps lip_line dictionary glb audio
    set_option emotion_option manifest shape_map stream_events)
  add_custom_target(oris_fuzzers)
  foreach(reader IN LISTS ORIS_FUZZ_READERS)
    add_executable(fuzz_${reader} fuzz_main.cpp)
    target_compile_definitions(fuzz_${reader} PRIVATE ORIS_FUZZ_READER="${reader}")
    target_link_libraries(fuzz_${reader} PRIVATE oris_fuzz_readers)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    add_dependencies(oris_fuzzers fuzz_${reader})
  endforeach()
endif()
