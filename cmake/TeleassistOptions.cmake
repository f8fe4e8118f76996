# Compiler options shared by every teleassist target: warnings, sanitizers, Eigen debug switches.
set(TELEASSIST_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. 'address,undefined'")
option(TELEASSIST_EIGEN_NAN_INIT "Initialise every Eigen matrix with NaN (catches reads of unset entries)" OFF)
option(TELEASSIST_WERROR "Treat warnings as errors" OFF)
option(TELEASSIST_FUZZ "Build the fuzz targets as libFuzzer programs, every library instrumented for coverage (clang; preset fuzz)" OFF)

add_library(teleassist_options INTERFACE)
add_library(teleassist::options ALIAS teleassist_options)
target_compile_options(teleassist_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(TELEASSIST_WERROR)
  target_compile_options(teleassist_options INTERFACE -Werror)
endif()
if(TELEASSIST_SANITIZE)
  # no recovery: undefined behaviour aborts, so it fails the test that meets it (not only a line
  # on stderr)
  target_compile_options(teleassist_options INTERFACE -fsanitize=${TELEASSIST_SANITIZE}
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(teleassist_options INTERFACE -fsanitize=${TELEASSIST_SANITIZE})
endif()
if(TELEASSIST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TELEASSIST_FUZZ needs clang (libFuzzer): configure with preset fuzz")
  endif()
  target_compile_options(teleassist_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
# Environment of every test (one variable: gtest_discover_tests splits lists): LeakSanitizer reads
# the suppressions of third-party leaks, tests/testing/lsan.supp, which says what each one is. The
# asan and fuzz test presets set it too (with UBSAN_OPTIONS=print_stacktrace=1), so a program a
# test runs and anything run through `ctest --preset` gets it.
set(TELEASSIST_TEST_ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/testing/lsan.supp:print_suppressions=0")
if(TELEASSIST_EIGEN_NAN_INIT)
  target_compile_definitions(teleassist_options INTERFACE EIGEN_INITIALIZE_MATRICES_BY_NAN)
endif()
