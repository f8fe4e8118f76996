# The claims file's errors, every bound on its interval, and every committed claim able to fail.
teleassist_add_test(claims_test
  SOURCES claims_test.cpp
  LIBS teleassist::claims)
