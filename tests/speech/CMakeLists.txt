# speech_test: the phone table and mappings, transcript formats, forced alignment and the speech
# commands (say, align, sync) end to end.
add_executable(speech_test
  phone_table_test.cpp
  phonemes_test.cpp
  transcript_test.cpp
  align_test.cpp
  audio_test.cpp)
target_link_libraries(speech_test PRIVATE oris::speech oris::library nlohmann_json::nlohmann_json GTest::gtest_main oris_warnings)
target_compile_definitions(speech_test PRIVATE ${ORIS_TEST_DEFS} ORIS_BINARY="$<TARGET_FILE:oris>")
target_include_directories(speech_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(speech_test PRIVATE -Wno-maybe-uninitialized)
add_dependencies(speech_test oris)  # align_test runs say / align / sync
gtest_discover_tests(speech_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS speech)
