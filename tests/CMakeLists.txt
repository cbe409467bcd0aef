find_package(GTest REQUIRED)
include(GoogleTest)

# Where tests find the bundled samples and test data.
set(ORIS_TEST_DEFS ORIS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples" ORIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(rig_test
  rig/mesh_test.cpp
  rig/rig_io_test.cpp
  rig/place_test.cpp
  rig/deform_test.cpp
  rig/measure_test.cpp
  rig/track_io_test.cpp
  rig/json_io_test.cpp
  rig/robustness_test.cpp
  rig/lip_region_test.cpp)
target_link_libraries(rig_test PRIVATE oris::rig oris::trackio GTest::gtest_main oris_warnings)
target_compile_definitions(rig_test PRIVATE ${ORIS_TEST_DEFS})
target_include_directories(rig_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(rig_test PRIVATE -Wno-maybe-uninitialized)
gtest_discover_tests(rig_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rig)

add_subdirectory(render)

# Pipeline modules' test suites, one executable each (tests/<module>/CMakeLists.txt).
foreach(module speech capture fit library gltf author produce capi package)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The command line, end to end: exit codes, --json, error messages, outputs.
add_executable(cli_test cli/cli_test.cpp)
target_link_libraries(cli_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json oris_warnings)
target_include_directories(cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(cli_test PRIVATE ORIS_BINARY="$<TARGET_FILE:oris>" ORIS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
add_dependencies(cli_test oris)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# The bad-input table (README "Hostile input"): every reader through the commands, exit 1 or 2
# with a message naming the file, never a signal.
add_executable(bad_input_test cli/bad_input_test.cpp)
target_link_libraries(bad_input_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json oris_warnings)
target_include_directories(bad_input_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bad_input_test PRIVATE ORIS_BINARY="$<TARGET_FILE:oris>" ${ORIS_TEST_DEFS})
add_dependencies(bad_input_test oris)
gtest_discover_tests(bad_input_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# The fuzz regression inputs (tests/data/fuzz/<reader>/: seeds and every input a fuzz run found
# a defect with) fed through the readers the fuzz targets drive (fuzz/readers.h).
add_executable(fuzz_regression_test fuzz_regression_test.cpp)
target_link_libraries(fuzz_regression_test PRIVATE oris_fuzz_readers GTest::gtest_main oris_warnings)
target_include_directories(fuzz_regression_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fuzz_regression_test PRIVATE ${ORIS_TEST_DEFS})
target_compile_options(fuzz_regression_test PRIVATE -Wno-maybe-uninitialized)
gtest_discover_tests(fuzz_regression_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fuzz)

# The layering of README "Layout", checked mechanically on includes and build files; the
# self-test plants one violation of each rule in a scratch tree and expects it refused.
add_test(NAME layering_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_selftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering_selftest.sh ${PROJECT_SOURCE_DIR})
