# Module stats: bootstrap intervals (percentile, BCa), Wilson score intervals, the Wilcoxon
# signed-rank test, paired comparisons with direct control; seeded and deterministic. A math
# module: links core only, never MuJoCo.
teleassist_add_module(stats
  SOURCES bootstrap.cpp normal.cpp paired.cpp proportion.cpp resample.cpp wilcoxon.cpp
  PUBLIC teleassist::core)
