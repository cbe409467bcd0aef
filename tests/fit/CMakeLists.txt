find_package(Ceres REQUIRED)
add_executable(fit_test
  lip_model_test.cpp
  gradient_test.cpp
  fit_pose_test.cpp
  fit_track_test.cpp
  refit_test.cpp
  io_test.cpp
  pool_test.cpp
  cli_fit_test.cpp
  fit_shape_test.cpp)
target_link_libraries(fit_test PRIVATE oris::fit oris::rig oris::trackio Ceres::ceres nlohmann_json::nlohmann_json GTest::gtest_main oris_warnings)
target_compile_definitions(fit_test PRIVATE ${ORIS_TEST_DEFS} ORIS_BINARY="$<TARGET_FILE:oris>")
add_dependencies(fit_test oris)  # cli_fit_test runs the program
target_include_directories(fit_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_options(fit_test PRIVATE -Wno-maybe-uninitialized)  # OpenMesh, as on oris_rig
gtest_discover_tests(fit_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fit)
