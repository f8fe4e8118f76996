# hsmm_bench: GMR, adaptation, planning, the occupancy forward step and EM on the valve data;
# gauss_bench: the Gaussian primitives.
teleassist_add_benchmark(hsmm_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hsmm_bench.cpp
  LIBS teleassist::hsmm teleassist::core)
teleassist_add_benchmark(gauss_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/gauss_bench.cpp
  LIBS teleassist::gauss)
