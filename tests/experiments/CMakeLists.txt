teleassist_add_test(experiments_test
  SOURCES assist_trial_test.cpp autonomous_angles_test.cpp hold_trial_test.cpp limits_trial_test.cpp
          operator_trial_test.cpp real_placement_test.cpp trial_cache_test.cpp trial_config_test.cpp trial_log_test.cpp trial_test.cpp
  LIBS teleassist::experiments teleassist::hsmm teleassist::sim nlohmann_json::nlohmann_json)
# trial_log_test.cpp reads the internal log header
target_include_directories(experiments_test PRIVATE ${PROJECT_SOURCE_DIR}/src/experiments)

# Allocation check of the trajectory log's rows: replaces malloc in this executable by a counting
# forwarder to glibc, which a sanitizer's own allocator would conflict with.
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(experiments_noalloc_test SOURCES trial_log_noalloc_test.cpp
                      LIBS teleassist::experiments teleassist::malloc_counter)
  target_include_directories(experiments_noalloc_test PRIVATE ${PROJECT_SOURCE_DIR}/src/experiments)
endif()
