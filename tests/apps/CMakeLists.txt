# Command-line tests: they run the built `teleassist` program (path passed as TELEASSIST_PROGRAM)
# and check its outputs, files and exit codes. They link the libraries to compute expected values.
file(GLOB TELEASSIST_APPS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(TELEASSIST_APPS_TEST_LIBS)
foreach(module IN LISTS TELEASSIST_MODULES)
  if(TARGET teleassist_${module})
    list(APPEND TELEASSIST_APPS_TEST_LIBS teleassist::${module})
  endif()
endforeach()
teleassist_add_test(apps_test
  SOURCES ${TELEASSIST_APPS_TEST_SOURCES}
  LIBS ${TELEASSIST_APPS_TEST_LIBS})
target_compile_definitions(apps_test PRIVATE TELEASSIST_PROGRAM="$<TARGET_FILE:teleassist>")
add_dependencies(apps_test teleassist)
