teleassist_add_test(operators_test
  SOURCES behaviour_test.cpp gripper_derivation_test.cpp min_jerk_test.cpp population_test.cpp
          recorded_operator_test.cpp
          scripted_operator_test.cpp
  LIBS teleassist::operators)

# Allocation check of every Step(): replaces malloc in this executable by a counting forwarder to
# glibc, which a sanitizer's own allocator would conflict with.
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(operators_noalloc_test SOURCES no_alloc_test.cpp LIBS teleassist::operators teleassist::malloc_counter)
endif()
