# Fuzz targets, one per reader of user files (docs/FUZZING.md). Each target is one
# LLVMFuzzerTestOneInput calling the reader the program calls, held to the contract of
# fuzz_harness.hpp.
#
# - In the ordinary builds (gcc: release, debug, asan) a target links replay_main.cpp: test
#   `fuzz_replay.<target>` (label fuzz-replay, part of every ctest run) replays its seeds (the
#   project's own files listed below), the committed corpus (corpus/<target>/) and the crash
#   regressions (regressions/<target>/).
# - With TELEASSIST_FUZZ=ON (preset `fuzz`: clang, ASan + UBSan, every library instrumented for
#   coverage) a target is a libFuzzer program; besides the replay, test `fuzz.<target>` (label
#   fuzz, opt-in: `ctest --preset fuzz -L fuzz`) fuzzes it for TELEASSIST_FUZZ_SECONDS from its
#   seeds and corpus. scripts/fuzz.sh runs one target for longer.
set(TELEASSIST_FUZZ_SECONDS 10 CACHE STRING "Seconds of each fuzz.<target> smoke test (preset fuzz)")

add_library(teleassist_fuzz_harness STATIC fuzz_harness.cpp)
target_include_directories(teleassist_fuzz_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleassist_fuzz_harness PUBLIC teleassist::core PRIVATE teleassist::options)
target_compile_definitions(teleassist_fuzz_harness PRIVATE
  TELEASSIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(NOT TELEASSIST_FUZZ)
  add_library(teleassist_fuzz_replay STATIC replay_main.cpp)
  target_link_libraries(teleassist_fuzz_replay PRIVATE teleassist::options)
endif()
add_custom_target(teleassist_fuzzers)

# teleassist_add_fuzz_target(<name> LIBS ... SEEDS <globs relative to the source folder>)
function(teleassist_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS;SEEDS" ${ARGN})
  set(exe fuzz_${name})
  add_executable(${exe} ${name}_fuzz.cpp)
  target_link_libraries(${exe} PRIVATE teleassist_fuzz_harness ${ARG_LIBS} teleassist::options)
  if(TELEASSIST_FUZZ)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(${exe} PRIVATE teleassist_fuzz_replay)
  endif()
  add_dependencies(teleassist_fuzzers ${exe})

  # the seeds, listed in <build>/tests/fuzz/<name>.seeds for scripts/fuzz.sh
  set(seeds)
  foreach(pattern IN LISTS ARG_SEEDS)
    file(GLOB matched CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${pattern}")
    list(APPEND seeds ${matched})
  endforeach()
  list(SORT seeds)
  if(NOT seeds)
    message(FATAL_ERROR "fuzz target ${name}: no seed matches ${ARG_SEEDS}")
  endif()
  list(JOIN seeds "\n" seed_lines)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.seeds "${seed_lines}\n")

  # files only (libFuzzer runs a list of files once each, but treats folders as a corpus to grow);
  # a file added to corpus/ or regressions/ re-runs the configuration (CONFIGURE_DEPENDS)
  set(inputs ${seeds})
  foreach(dir corpus regressions)
    file(GLOB_RECURSE present CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${name}/*")
    list(SORT present)
    list(APPEND inputs ${present})
  endforeach()
  add_test(NAME fuzz_replay.${name} COMMAND ${exe} -runs=0 ${inputs})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS fuzz-replay TIMEOUT 600
    ENVIRONMENT "${TELEASSIST_TEST_ENVIRONMENT}")
  if(TELEASSIST_FUZZ)
    add_test(NAME fuzz.${name}
      COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build ${PROJECT_BINARY_DIR}
              ${name} ${TELEASSIST_FUZZ_SECONDS})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz
      TIMEOUT 1200 ENVIRONMENT "${TELEASSIST_TEST_ENVIRONMENT}")
  endif()
endfunction()

teleassist_add_fuzz_target(trial_config LIBS teleassist::experiments
  SEEDS configs/*.yaml tests/sweep/data/base_target.yaml tests/baselines/regress/base.yaml)
teleassist_add_fuzz_target(sweep LIBS teleassist::sweep
  SEEDS configs/sweeps/*.yaml tests/sweep/data/golden.yaml tests/sweep/data/quick.yaml
        tests/sweep/data/random.yaml tests/baselines/regress/sweep.yaml)
teleassist_add_fuzz_target(recording LIBS teleassist::operators
  SEEDS data/baxter_valve/demo_*.csv tests/data/hsmm/*/demo_*.csv)
teleassist_add_fuzz_target(demonstration LIBS teleassist::hsmm
  SEEDS data/baxter_valve/demo_*.csv tests/data/hsmm/*/demo_*.csv)
teleassist_add_fuzz_target(frames LIBS teleassist::hsmm
  SEEDS data/baxter_valve/frames.csv tests/data/hsmm/*/frames.csv)
teleassist_add_fuzz_target(model LIBS teleassist::hsmm
  SEEDS models/tp_hsmm/*.json)
teleassist_add_fuzz_target(urdf LIBS teleassist::robot
  SEEDS models/baxter/*.urdf tests/data/robot/*.urdf)
teleassist_add_fuzz_target(stage LIBS teleassist::robot teleassist::sim
  SEEDS scenes/*.xml tests/data/robot/*_stage.xml)

# the findings' messages (findings_test.cpp), in the builds with tests
if(TELEASSIST_BUILD_TESTS)
  teleassist_add_test(fuzz_findings_test SOURCES findings_test.cpp LIBS teleassist::robot)
endif()
