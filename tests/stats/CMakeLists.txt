# Module stats tests: normal quantiles, the seeded index stream, bootstrap intervals (coverage on
# synthetic data, Efron & Tibshirani's worked example, the fast paths against the generic one),
# Wilson intervals against Newcombe (1998), the Wilcoxon test against Hollander & Wolfe (1973) and
# against enumeration, paired comparisons, determinism. No simulator.
teleassist_add_test(stats_test
  SOURCES bootstrap_test.cpp coverage_test.cpp normal_test.cpp paired_test.cpp
          proportion_test.cpp resample_test.cpp wilcoxon_test.cpp
  LIBS teleassist::stats)
