# The C interface from C (capi_test.c) and from Python through ctypes (samples/python/).
add_executable(capi_test capi_test.c)
target_link_libraries(capi_test PRIVATE oris::c m)
set_target_properties(capi_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(capi_test PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${ORIS_WARNINGS_AS_ERRORS}>:-Werror>)
add_test(NAME capi_test COMMAND capi_test ${PROJECT_SOURCE_DIR}/samples)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME capi_python_sample
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/samples/python/oris_stream.py
                   --lib $<TARGET_FILE:oris_c> --samples ${PROJECT_SOURCE_DIR}/samples)
endif()
set_tests_properties(capi_test PROPERTIES LABELS capi)
