# Renderer tests. Included by tests/CMakeLists.txt, which has already run find_package(GTest)
# and include(GoogleTest). They need a working EGL + Mesa (llvmpipe is enough): if no context can
# be made the tests fail rather than skip, since rendering is a requirement on every machine.
if(NOT TARGET PNG::PNG)
  find_package(PNG REQUIRED)  # the round-trip test reads PNGs back with libpng
endif()

add_executable(render_test render_test.cpp)
target_link_libraries(render_test PRIVATE oris::render PNG::PNG GTest::gtest_main)
if(TARGET oris_warnings)
  target_link_libraries(render_test PRIVATE oris_warnings)
endif()
gtest_discover_tests(render_test)
