# Integration tests: the composed workcell compiled and simulated with MuJoCo (modules robot + sim),
# the grasp site against the real recordings, the contact pairs, and the `teleassist scene` command
# run as a program.
teleassist_add_test(integration_test
  SOURCES workcell_sim_test.cpp scene_cli_test.cpp grasp_reach_test.cpp
  LIBS teleassist::robot teleassist::sim teleassist::hsmm)
target_include_directories(integration_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
add_dependencies(integration_test teleassist)
target_compile_definitions(integration_test PRIVATE TELEASSIST_PROGRAM="$<TARGET_FILE:teleassist>")
