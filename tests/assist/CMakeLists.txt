# The assistance engine against the math it calls, mode switching, fallback, blend (engine_test);
# the policies beyond the paper's first three (virtual fixtures, linear blending) and the phase
# dynamics of Eq. (12), shared control's valve hold (assist_policies_test); all without a simulator.
teleassist_add_test(assist_test SOURCES engine_test.cpp LIBS teleassist::assist)
teleassist_add_test(assist_policies_test
  SOURCES phase_dynamics_test.cpp virtual_fixture_test.cpp blend_test.cpp shared_test.cpp
  LIBS teleassist::assist)

# Allocation check of the engine's and the remote controller's Step in every registered mode,
# switching, re-planning and re-adapting (see tests/hsmm).
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(assist_noalloc_test SOURCES no_alloc_test.cpp
                      LIBS teleassist::assist teleassist::malloc_counter)
endif()

# The policy contract for every registered policy (policy_contract_test.cpp; a new mode is covered
# by registering it). Its allocation check replaces malloc in this executable, which a sanitizer's
# own allocator would conflict with: in a sanitizer build the other checks run without it.
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(assist_policy_contract_test SOURCES policy_contract_test.cpp
                      LIBS teleassist::assist teleassist::malloc_counter)
else()
  teleassist_add_test(assist_policy_contract_test SOURCES policy_contract_test.cpp
                      LIBS teleassist::assist)
  target_compile_definitions(assist_policy_contract_test PRIVATE TELEASSIST_NO_ALLOC_COUNT)
endif()
