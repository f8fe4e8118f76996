teleassist_add_module(core
  SOURCES atomic_file.cpp config.cpp csv.cpp error.cpp log.cpp quaternion.cpp status.cpp
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE fmt::fmt spdlog::spdlog)
