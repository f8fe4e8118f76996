teleassist_add_module(experiments
  SOURCES hold_trial.cpp
  PUBLIC teleassist::sim teleassist::robot teleassist::render teleassist::control teleassist::core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
