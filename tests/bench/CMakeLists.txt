add_executable(bench_pose pose_bench.cpp)
target_link_libraries(bench_pose PRIVATE oris::rig benchmark::benchmark oris_warnings)
target_compile_definitions(bench_pose PRIVATE ORIS_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
target_compile_options(bench_pose PRIVATE -Wno-maybe-uninitialized)

# Pipeline modules' benchmarks: tests/bench/<module>.cmake, each adding its bench_<module> target.
foreach(module capture fit library author)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
  endif()
endforeach()
