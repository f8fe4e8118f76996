# Module delay tests: timing, jitter, loss and bursts, ordering, hold-last, determinism, send rate,
# statistics and config errors of the delay line. No simulator.
teleassist_add_test(delay_test
  SOURCES delay_line_test.cpp channel_options_test.cpp
  LIBS teleassist::delay)

# Allocation check of Send()/Step(): replaces malloc in this executable by a counting forwarder to
# glibc, which a sanitizer's own allocator would conflict with.
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(delay_noalloc_test SOURCES no_alloc_test.cpp LIBS teleassist::delay teleassist::malloc_counter)
endif()
