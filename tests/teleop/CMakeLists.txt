teleassist_add_test(teleop_test
  SOURCES clutch_map_test.cpp task_test.cpp
  LIBS teleassist::teleop)
