# Command-line tests: they run the built `teleassist` program (path passed as TELEASSIST_PROGRAM)
# and check its outputs, files and exit codes. They link the libraries to compute expected values.
file(GLOB TELEASSIST_APPS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
teleassist_add_test(apps_test
  SOURCES ${TELEASSIST_APPS_TEST_SOURCES}
  LIBS ${TELEASSIST_MODULE_TARGETS})
target_compile_definitions(apps_test PRIVATE TELEASSIST_PROGRAM="$<TARGET_FILE:teleassist>")
add_dependencies(apps_test teleassist)
