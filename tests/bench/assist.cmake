teleassist_add_benchmark(assist_bench
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/assist_bench.cpp
  LIBS teleassist::assist)
