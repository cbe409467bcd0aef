# oris::author: libraries built from posed targets, refit, validation and its HTML report.
add_executable(author_test
  build_test.cpp
  refit_validate_test.cpp
  report_html_test.cpp
  eval_scans_test.cpp
  calibrate_test.cpp)
target_link_libraries(author_test PRIVATE oris::author GTest::gtest_main oris_warnings)
target_compile_definitions(author_test PRIVATE ${ORIS_TEST_DEFS})
target_include_directories(author_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(author_test PRIVATE -Wno-maybe-uninitialized)  # OpenMesh, as on oris_rig
gtest_discover_tests(author_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS author)
