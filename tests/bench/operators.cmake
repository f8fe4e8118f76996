# operators_bench: per-tick cost of the operators (scripted through a whole valve trial in the test
# loop, recorded replay) against a bare minimum-jerk stroke evaluation.
teleassist_add_benchmark(operators_bench
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/operators_bench.cpp
  LIBS teleassist::operators)
target_include_directories(operators_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/operators)
