# capture_test: properties of the geometry and smoother, transcripts and key postures, the
# bundled GRID clips, error handling, and painted-lip clips rendered by oris itself (which is
# why the test, not the capture library, links oris::rig and oris::render).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(dlib REQUIRED)  # predictor_test compares our shape predictor with dlib's own
add_executable(capture_test
  geometry_test.cpp
  transcript_test.cpp
  grid_test.cpp
  errors_test.cpp
  painted_test.cpp
  refine_test.cpp
  closure_test.cpp
  predictor_test.cpp
  model_cache_test.cpp)
target_link_libraries(capture_test PRIVATE oris::capture oris::trackio oris::rig oris::render ${OpenCV_LIBS}
                      nlohmann_json::nlohmann_json dlib::dlib GTest::gtest_main oris_warnings)
get_target_property(_dlib_inc dlib::dlib INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(dlib::dlib PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_dlib_inc}")
target_include_directories(capture_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_include_directories(capture_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(capture_test PRIVATE ${ORIS_TEST_DEFS} ORIS_BINARY="$<TARGET_FILE:oris>")
target_compile_options(capture_test PRIVATE -Wno-maybe-uninitialized)  # OpenMesh via rig headers
# predictor_test runs dlib::shape_predictor itself (~300x slower at -O0), as the
# reference: as written, without fused multiply-adds even where the target has them.
set_source_files_properties(predictor_test.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>:-O2>;-ffp-contract=off")
add_dependencies(capture_test oris)
gtest_discover_tests(capture_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS capture)
