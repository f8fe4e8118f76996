teleassist_add_test(render_test
  SOURCES render_test.cpp
  LIBS teleassist::render)
target_include_directories(render_test PRIVATE ${LODEPNG_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../sim)
target_link_libraries(render_test PRIVATE ${LODEPNG_LIBRARY})

# the `teleassist render` command, run as a program (exit codes and messages)
teleassist_add_test(render_cli_test
  SOURCES cmd_render_test.cpp
  LIBS teleassist::core)
target_include_directories(render_cli_test PRIVATE ${LODEPNG_INCLUDE_DIR})
target_link_libraries(render_cli_test PRIVATE ${LODEPNG_LIBRARY})
target_compile_definitions(render_cli_test PRIVATE TELEASSIST_PROGRAM="$<TARGET_FILE:teleassist>")
add_dependencies(render_cli_test teleassist)
