# control_bench: LQT solve, DARE solve, closed-form LQR, per-tick costs of the trackers; with the sim
# and robot modules present, also the full controlled simulation step against bare mj_step.
set(TELEASSIST_CONTROL_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/control_bench.cpp)
set(TELEASSIST_CONTROL_BENCH_LIBS teleassist::control)
if(TARGET teleassist_sim AND TARGET teleassist_robot)
  list(APPEND TELEASSIST_CONTROL_BENCH_LIBS teleassist::sim teleassist::robot)
  set(TELEASSIST_CONTROL_BENCH_SIM ON)
endif()
teleassist_add_benchmark(control_bench
  SOURCES ${TELEASSIST_CONTROL_BENCH_SOURCES}
  LIBS ${TELEASSIST_CONTROL_BENCH_LIBS})
target_include_directories(control_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/control)
if(TELEASSIST_CONTROL_BENCH_SIM)
  target_compile_definitions(control_bench PRIVATE TELEASSIST_CONTROL_BENCH_SIM=1)
endif()
