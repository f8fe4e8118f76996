teleassist_add_module(core
  SOURCES atomic_file.cpp csv.cpp error.cpp log.cpp quaternion.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt spdlog::spdlog)
