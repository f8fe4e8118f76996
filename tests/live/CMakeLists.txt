# Live window tests: the real teleassist-live in a real X server (Xvfb), input injected with
# xdotool; ctest label `live`. They skip, saying why, without GLFW (teleassist-live not built),
# Xvfb or xdotool.
add_executable(live_test live_test.cpp)
target_link_libraries(live_test PRIVATE ${TELEASSIST_MODULE_TARGETS} nlohmann_json::nlohmann_json
                      teleassist::testing GTest::gtest GTest::gtest_main teleassist::options)
set(TELEASSIST_LIVE_PROGRAM "")
if(TARGET teleassist-live)
  set(TELEASSIST_LIVE_PROGRAM "$<TARGET_FILE:teleassist-live>")
  add_dependencies(live_test teleassist-live)
endif()
target_compile_definitions(live_test PRIVATE TELEASSIST_PROGRAM="$<TARGET_FILE:teleassist>"
                           TELEASSIST_LIVE_PROGRAM="${TELEASSIST_LIVE_PROGRAM}")
add_dependencies(live_test teleassist)
gtest_discover_tests(live_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS live TIMEOUT 120)

# the predictive display's engine copy against the remote engine of batch trials (no window)
if(TARGET teleassist::live)
  add_executable(predictor_test predictor_test.cpp)
  target_link_libraries(predictor_test PRIVATE teleassist::live teleassist::experiments
                        teleassist::testing GTest::gtest GTest::gtest_main teleassist::options)
  gtest_discover_tests(predictor_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS live TIMEOUT 120)
  # teleassist demos --from on live runs recorded through the live operator (no window)
  add_executable(live_demos_test live_demos_test.cpp)
  target_link_libraries(live_demos_test PRIVATE teleassist::live teleassist::experiments
                        teleassist::testing GTest::gtest GTest::gtest_main teleassist::options)
  target_compile_definitions(live_demos_test PRIVATE TELEASSIST_PROGRAM="$<TARGET_FILE:teleassist>")
  add_dependencies(live_demos_test teleassist)
  gtest_discover_tests(live_demos_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS live TIMEOUT 120)
  # no heap allocation in the predictor's and the live operator's Step() (counting malloc: not with
  # a sanitizer, whose allocator it would conflict with)
  if(NOT TELEASSIST_SANITIZE)
    add_executable(live_noalloc_test live_noalloc_test.cpp)
    target_link_libraries(live_noalloc_test PRIVATE teleassist::live teleassist::experiments
                          teleassist::malloc_counter teleassist::testing GTest::gtest
                          GTest::gtest_main teleassist::options)
    gtest_discover_tests(live_noalloc_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS live TIMEOUT 120)
  endif()
endif()
