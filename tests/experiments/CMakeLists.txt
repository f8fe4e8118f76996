teleassist_add_test(experiments_test
  SOURCES assist_trial_test.cpp autonomous_angles_test.cpp hold_trial_test.cpp operator_trial_test.cpp
          trial_config_test.cpp trial_test.cpp
  LIBS teleassist::experiments teleassist::hsmm nlohmann_json::nlohmann_json)
