teleassist_add_test(control_test
  SOURCES dare_test.cpp double_integrator_lqr_test.cpp finite_horizon_lqt_test.cpp
          impedance_drive_test.cpp operational_space_tracker_test.cpp pose_regulator_test.cpp
          pose_space_test.cpp receding_horizon_tracker_test.cpp saturation_test.cpp
  LIBS teleassist::control)

# Allocation check of every Step(): replaces malloc in this executable by a counting forwarder to
# glibc, which a sanitizer's own allocator would conflict with.
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(control_noalloc_test SOURCES no_alloc_test.cpp LIBS teleassist::control teleassist::malloc_counter)
endif()
