# stats_bench: the statistics of 10^4 trials (40 cells x 250 trials: Wilson, mean and median with
# bootstrap intervals, 30 paired comparisons with DC) against a plain sort of the same times.
if(TARGET teleassist_stats)
  teleassist_add_benchmark(stats_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/stats_bench.cpp
    LIBS teleassist::stats)
endif()
