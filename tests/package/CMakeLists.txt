# The installed package and the Debian package, end to end (they install the whole build).
add_test(NAME package_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR})
add_test(NAME package_deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package_consumer package_deb PROPERTIES LABELS package TIMEOUT 600)
