teleassist_add_module(sweep
  SOURCES sweep.cpp sweep_plan.cpp runner.cpp worker.cpp report.cpp report_plots.cpp regress.cpp
  PUBLIC teleassist::experiments teleassist::stats teleassist::core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json yaml-cpp)
