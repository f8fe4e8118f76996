# The reproduce plan's errors and Table I's metrics (library), and the quick reproduce run end to
# end as a user runs it (the built program, real trials; without videos, which the render tests
# cover), then its claims (configs/claims.yaml) checked: labels `reproduce` and `claims`.
teleassist_add_test(reproduce_test
  SOURCES reproduce_test.cpp
  LIBS teleassist::reproduce)
target_include_directories(reproduce_test PRIVATE ${PROJECT_SOURCE_DIR}/src/reproduce)
teleassist_add_test(reproduce_cli_test
  SOURCES reproduce_cli_test.cpp
  LIBS teleassist::reproduce
  LABELS reproduce claims)
target_include_directories(reproduce_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/src/reproduce)
target_compile_definitions(reproduce_cli_test PRIVATE TELEASSIST_PROGRAM="$<TARGET_FILE:teleassist>")
# the plots are decoded and looked at, not only found (lodepng, as the render tests)
target_include_directories(reproduce_cli_test PRIVATE ${LODEPNG_INCLUDE_DIR})
target_link_libraries(reproduce_cli_test PRIVATE ${LODEPNG_LIBRARY})
add_dependencies(reproduce_cli_test teleassist)
