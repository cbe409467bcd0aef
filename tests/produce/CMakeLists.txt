# produce_test: animate to video (MP4 frames, atomic writes, the curves CSV, the plot) and the
# labelled library sheet, through the library API (ffprobe from Debian's ffmpeg checks the MP4).
add_executable(produce_test
  animate_to_video_test.cpp
  pictures_test.cpp)
target_link_libraries(produce_test PRIVATE oris::produce GTest::gtest_main oris_warnings)
target_compile_definitions(produce_test PRIVATE ${ORIS_TEST_DEFS})
target_include_directories(produce_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(produce_test PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
gtest_discover_tests(produce_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS produce)
