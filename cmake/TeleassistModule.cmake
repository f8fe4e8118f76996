# teleassist_add_module(<name> SOURCES ... [PUBLIC ...] [PRIVATE ...])
#   One static library per module, target teleassist_<name>, alias teleassist::<name>.
#   PUBLIC/PRIVATE are the links; together they are the architecture diagram of docs/ARCHITECTURE.md.
function(teleassist_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(teleassist_${name} STATIC ${ARG_SOURCES})
  add_library(teleassist::${name} ALIAS teleassist_${name})
  target_include_directories(teleassist_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(teleassist_${name} PUBLIC ${ARG_PUBLIC} PRIVATE teleassist::options ${ARG_PRIVATE})
  set_target_properties(teleassist_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# teleassist_add_test(<name> SOURCES ... LIBS ... [LABELS ...])
#   A GoogleTest executable registered with CTest test by test (each test with the LABELS, for
#   `ctest -L`). Tests get the source folder as a compile definition so they find models/, scenes/
#   and data/ without a working directory.
function(teleassist_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} teleassist::testing GTest::gtest GTest::gmock
                        GTest::gtest_main teleassist::options)
  # the sanitizers' options (TeleassistOptions.cmake; read only in sanitizer builds)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${TELEASSIST_TEST_ENVIRONMENT}" TIMEOUT 600 LABELS "${ARG_LABELS}")
endfunction()

# teleassist_add_benchmark(<name> SOURCES ... LIBS ...): built with the tests, run on demand.
function(teleassist_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark teleassist::options)
  target_compile_definitions(${name} PRIVATE
    TELEASSIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
