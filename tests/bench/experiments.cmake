teleassist_add_benchmark(trial_bench
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/trial_bench.cpp
  LIBS teleassist::experiments)
