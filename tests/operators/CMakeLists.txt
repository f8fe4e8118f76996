teleassist_add_test(operators_test
  SOURCES min_jerk_test.cpp recorded_operator_test.cpp
  LIBS teleassist::operators)
