# Module claims: the results docs/RESULTS.md states, as checks on reproduce's tables and on sweep
# reports, judged on their 95 % intervals (teleassist reproduce --check); runs the sweeps the
# claims name through the sweep runner.
teleassist_add_module(claims
  SOURCES check.cpp claims_file.cpp sweeps.cpp
  PUBLIC teleassist::core
  PRIVATE teleassist::sweep fmt::fmt)
