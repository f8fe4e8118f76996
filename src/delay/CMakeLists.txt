# Module delay: one-way communication channels in simulated time (latency, jitter, loss, bursts,
# send rate, ordering). Links core only: tested without a simulator.
teleassist_add_module(delay
  SOURCES channel_options.cpp channel_schedule.cpp
  PUBLIC teleassist::core)
