teleassist_add_test(sim_test
  SOURCES arm_test.cpp model_test.cpp simulation_test.cpp
  LIBS teleassist::sim)
