teleassist_add_module(sweep
  SOURCES sweep.cpp runner.cpp report.cpp report_plots.cpp regress.cpp
  PUBLIC teleassist::experiments teleassist::stats teleassist::core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json yaml-cpp)
