# bench_speech: forced-alignment real-time factor (audio seconds per second of alignment) on the
# bundled GRID clip's audio track. Run it on one core:
#   taskset -c 0 <build>/tests/bench/bench_speech
add_executable(bench_speech speech_bench.cpp)
target_link_libraries(bench_speech PRIVATE oris::speech benchmark::benchmark oris_warnings)
target_compile_definitions(bench_speech PRIVATE ORIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
