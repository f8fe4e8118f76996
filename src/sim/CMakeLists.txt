teleassist_add_module(sim
  SOURCES arm.cpp handlers.cpp model.cpp simulation.cpp
  PUBLIC teleassist::core mujoco::mujoco Eigen3::Eigen
  PRIVATE fmt::fmt spdlog::spdlog)
