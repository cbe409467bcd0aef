# Fit speed (issue 3): single-viseme fits/s on the MediaPipe face, a 3-s (75-frame) track,
# a 56-viseme refit onto the MakeHuman head. Run: <build>/tests/bench/bench_fit
add_executable(bench_fit ${CMAKE_CURRENT_LIST_DIR}/fit_bench.cpp)
target_link_libraries(bench_fit PRIVATE oris::fit oris::rig oris::trackio benchmark::benchmark oris_warnings)
target_compile_definitions(bench_fit PRIVATE ORIS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
                                             ORIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_include_directories(bench_fit PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/fit)
target_compile_options(bench_fit PRIVATE -Wno-maybe-uninitialized)  # OpenMesh, as on oris_rig
