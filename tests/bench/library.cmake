# Speech animation speed (issue 4): contractions-to-mesh per frame and rendered frames per second.
add_executable(bench_library ${CMAKE_CURRENT_LIST_DIR}/library_bench.cpp)
target_link_libraries(bench_library PRIVATE oris::library oris::render benchmark::benchmark oris_warnings)
target_compile_definitions(bench_library PRIVATE ORIS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
                          ORIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_include_directories(bench_library PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(bench_library PRIVATE -Wno-maybe-uninitialized)

# Live animation (issue 14): one streamed frame, posed or as weights; oris stream's work per frame.
add_executable(bench_stream ${CMAKE_CURRENT_LIST_DIR}/stream_bench.cpp)
target_link_libraries(bench_stream PRIVATE oris::library benchmark::benchmark oris_warnings)
target_compile_definitions(bench_stream PRIVATE ORIS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
                          ORIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_include_directories(bench_stream PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(bench_stream PRIVATE -Wno-maybe-uninitialized)
