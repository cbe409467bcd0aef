# bench_capture: frames per second of `oris capture` on the bundled GRID clips, side by side
# with the decode-only rate of the same clips (the ceiling for this stage). Run it on one core:
#   taskset -c 0 <build>/tests/bench/bench_capture
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ORIS_BENCH_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
add_executable(bench_capture capture_bench.cpp)
target_link_libraries(bench_capture PRIVATE oris::capture ${OpenCV_LIBS} PkgConfig::ORIS_BENCH_LIBAV benchmark::benchmark oris_warnings)
target_include_directories(bench_capture SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(bench_capture PRIVATE ORIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# forced-alignment speed (oris align): tests/bench/speech.cmake
include(${CMAKE_CURRENT_LIST_DIR}/speech.cmake)
