add_executable(library_test
  viseme_library_test.cpp
  starter_test.cpp
  animate_test.cpp
  stream_test.cpp
  lip_class_test.cpp
  mouth_parts_test.cpp
  facs_check_test.cpp
  eyes_test.cpp
)
target_link_libraries(library_test PRIVATE oris::library GTest::gtest_main nlohmann_json::nlohmann_json oris_warnings)
target_compile_definitions(library_test PRIVATE ${ORIS_TEST_DEFS})
target_include_directories(library_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(library_test PRIVATE -Wno-maybe-uninitialized)
gtest_discover_tests(library_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS library)

# The command line, end to end (needs the oris program and ffprobe from Debian's ffmpeg).
add_executable(library_cli_test cli_test.cpp stream_cli_test.cpp)
target_link_libraries(library_cli_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json oris_warnings)
target_compile_definitions(library_cli_test PRIVATE ORIS_BINARY="$<TARGET_FILE:oris>" ${ORIS_TEST_DEFS})
target_include_directories(library_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(library_cli_test oris)
gtest_discover_tests(library_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS library)
