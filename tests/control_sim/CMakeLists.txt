# Simulation tests of the control module: the trackers driving the composed Baxter workcell.
teleassist_add_test(control_sim_test
  SOURCES control_sim_test.cpp
  LIBS teleassist::control teleassist::sim teleassist::robot)
target_include_directories(control_sim_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
