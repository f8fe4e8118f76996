teleassist_add_test(core_test
  SOURCES atomic_file_test.cpp config_test.cpp csv_test.cpp quaternion_test.cpp
  LIBS teleassist::core)
