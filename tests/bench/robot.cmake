# Module robot benchmarks: URDF loading, workcell composition, DH kinematics.
teleassist_add_benchmark(robot_bench
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/robot_bench.cpp
  LIBS teleassist::robot)
