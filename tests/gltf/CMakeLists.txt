# oris::gltf: the .glb read back with tinygltf (Debian's libtinygltf-dev, .ci/packages/gltf.txt).
find_package(TinyGLTF REQUIRED)
get_target_property(_tinygltf_inc TinyGLTF::TinyGLTF INTERFACE_INCLUDE_DIRECTORIES)
if(_tinygltf_inc)
  set_target_properties(TinyGLTF::TinyGLTF PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_tinygltf_inc}")
endif()
add_executable(gltf_test glb_test.cpp)
target_link_libraries(gltf_test PRIVATE oris::gltf oris::author TinyGLTF::TinyGLTF GTest::gtest_main oris_warnings)
target_compile_definitions(gltf_test PRIVATE ${ORIS_TEST_DEFS})
target_include_directories(gltf_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(gltf_test PRIVATE -Wno-maybe-uninitialized)
gtest_discover_tests(gltf_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gltf)

# End to end through the oris program: the glTF Validator (node) and headless Chromium need the
# npm packages of web/package.json, installed once by the fixture below (web/install.sh).
find_package(PNG REQUIRED)
add_executable(export_cli_test export_cli_test.cpp)
target_link_libraries(export_cli_test PRIVATE oris::produce oris::speech TinyGLTF::TinyGLTF PNG::PNG
  GTest::gtest_main nlohmann_json::nlohmann_json oris_warnings)
target_compile_definitions(export_cli_test PRIVATE ORIS_BINARY="$<TARGET_FILE:oris>" ${ORIS_TEST_DEFS}
  ORIS_WEB_DIR="${PROJECT_SOURCE_DIR}/web" ORIS_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(export_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(export_cli_test PRIVATE -Wno-maybe-uninitialized)
add_dependencies(export_cli_test oris)
add_test(NAME web_install COMMAND bash ${PROJECT_SOURCE_DIR}/web/install.sh)
set_tests_properties(web_install PROPERTIES FIXTURES_SETUP web LABELS gltf)
gtest_discover_tests(export_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gltf FIXTURES_REQUIRED web)
