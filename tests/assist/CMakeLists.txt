# The assistance engine against the math it calls, mode switching, fallback, blend (engine_test);
# the policies beyond the paper's first three (virtual fixtures, linear blending) and the phase
# dynamics of Eq. (12), shared control's valve hold (assist_policies_test); all without a simulator.
teleassist_add_test(assist_test SOURCES engine_test.cpp LIBS teleassist::assist)
teleassist_add_test(assist_policies_test
  SOURCES phase_dynamics_test.cpp virtual_fixture_test.cpp blend_test.cpp shared_test.cpp
  LIBS teleassist::assist)

# Allocation check of the engine's and the remote controller's Step (see tests/hsmm).
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(assist_noalloc_test SOURCES no_alloc_test.cpp
                      LIBS teleassist::assist teleassist::malloc_counter)
endif()

# Allocation check of Activate() and Step() (replaces malloc in this executable; not with a
# sanitizer, whose allocator it would conflict with)
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(assist_policies_noalloc_test
    SOURCES policies_noalloc_test.cpp
    LIBS teleassist::assist teleassist::malloc_counter)
endif()
