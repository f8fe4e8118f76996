teleassist_add_benchmark(sim_bench
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sim_bench.cpp
  LIBS teleassist::sim teleassist::robot)
