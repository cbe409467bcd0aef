# bench_author: `oris build`'s path from video to fitted library entries — one 3-s GRID clip with
# its word alignment, all stages (capture, phone timings, key postures, pool, fit) and each
# stage's share — and a batch of the 10 bundled s1 clips with a .align built in one process with
# --jobs 1 and 2, next to the decode-only rate of the same clips on the same two threads.
# Run it on one core for the single clip, on two for the batch:
#   taskset -c 0 <build>/tests/bench/bench_author --benchmark_filter=OneClip
#   taskset -c 0,1 <build>/tests/bench/bench_author --benchmark_filter=Batch
find_package(OpenCV 4 REQUIRED COMPONENTS core videoio)
add_executable(bench_author author_bench.cpp)
target_link_libraries(bench_author PRIVATE oris::author ${OpenCV_LIBS} benchmark::benchmark oris_warnings)
target_include_directories(bench_author SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(bench_author PRIVATE ORIS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
target_compile_options(bench_author PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
