# delay_bench: Send + Step of the delay line per 1 kHz tick with a 2 s delay (in order, out of
# order with jitter), for a pose-sized and a downlink-sized packet.
if(TARGET teleassist_delay)
  teleassist_add_benchmark(delay_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/delay_bench.cpp
    LIBS teleassist::delay)
endif()
