# The oris program: parses options, calls the modules, prints reports. Each cmd_*.cpp registers
# its subcommands (cli/registry.h).
add_executable(oris
  main.cpp
  common.cpp
  arkit_targets.cpp
  cmd_rig.cpp
  cmd_pose.cpp
  cmd_demo.cpp
  cmd_capture.cpp
  cmd_fit.cpp
  cmd_build.cpp
  cmd_eval_corpus.cpp
  cmd_library.cpp
  cmd_animate.cpp
  cmd_speech.cpp
  cmd_export.cpp
  cmd_stream.cpp
  cmd_eval_scans.cpp
  cmd_rig_calibrate.cpp)
target_link_libraries(oris PRIVATE
  oris::rig oris::render oris::speech oris::capture oris::fit oris::library oris::media oris::author
  oris::produce oris::gltf
  oris::trackio CLI11::CLI11 nlohmann_json::nlohmann_json oris_warnings)
target_compile_options(oris PRIVATE -Wno-maybe-uninitialized)  # OpenMesh, as on oris_rig
target_compile_definitions(oris PRIVATE ORIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The program stays at build/oris, where the README and .ci/ call it.
set_target_properties(oris PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
