# the live window and loop (only with GLFW: the live module exists then)
if(TARGET teleassist::live)
  teleassist_add_benchmark(live_bench
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/live_bench.cpp
    LIBS teleassist::live teleassist::experiments)
endif()
