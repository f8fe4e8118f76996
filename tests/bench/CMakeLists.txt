# Google Benchmark programs: built with the tests, run on demand (never by ctest).
# Each module adds its programs in tests/bench/<module>.cmake.
file(GLOB TELEASSIST_BENCH_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment IN LISTS TELEASSIST_BENCH_FRAGMENTS)
  include(${fragment})
endforeach()
