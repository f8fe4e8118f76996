# Sweep expansion, IDs, shards and errors, the report's statistics on a synthetic folder (library), and the sweep / report / regress commands run
# as a user would (the built `teleassist` program, path passed as TELEASSIST_PROGRAM).
teleassist_add_test(sweep_test
  SOURCES sweep_test.cpp report_test.cpp
  LIBS teleassist::sweep nlohmann_json::nlohmann_json)
teleassist_add_test(sweep_cli_test
  SOURCES sweep_cli_test.cpp
  LIBS teleassist::sweep nlohmann_json::nlohmann_json)
target_compile_definitions(sweep_cli_test PRIVATE TELEASSIST_PROGRAM="$<TARGET_FILE:teleassist>")
add_dependencies(sweep_cli_test teleassist)
