teleassist_add_module(experiments
  SOURCES demos.cpp hold_trial.cpp live_demos.cpp start_pose.cpp trial.cpp trial_cache.cpp
          trial_config.cpp trial_config_emit.cpp trial_log.cpp trial_operator.cpp trial_settings.cpp
          trial_setup.cpp valve_placement.cpp
  PUBLIC teleassist::assist teleassist::sim teleassist::robot teleassist::render teleassist::control
         teleassist::operators teleassist::delay teleassist::teleop teleassist::core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json yaml-cpp)

# provenance for the trial manifest: the project version and, when known, the commit configured
find_package(Git QUIET)
set(TELEASSIST_GIT_COMMIT "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE TELEASSIST_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
endif()
set_source_files_properties(trial_log.cpp PROPERTIES COMPILE_DEFINITIONS
  "TELEASSIST_VERSION=\"${PROJECT_VERSION}\";TELEASSIST_GIT_COMMIT=\"${TELEASSIST_GIT_COMMIT}\"")
