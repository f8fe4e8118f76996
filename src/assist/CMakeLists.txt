# Module assist: the assistance engine on the remote side (TP-HSMM adapted to the sensed frames,
# the online filter, the policies of the four modes and users' own, mode switching and blending)
# and the remote controller that tracks its references. No MuJoCo: tested without a simulator.
# A policy is one file in policies/ plus one line in policies/policies.def (docs/EXTENDING.md).
file(GLOB TELEASSIST_POLICY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/policies/*.cpp)
teleassist_add_module(assist
  SOURCES engine.cpp held_object.cpp limits.cpp options.cpp phase_dynamics.cpp pose_math.cpp registry.cpp
          remote_controller.cpp
          ${TELEASSIST_POLICY_SOURCES}
  PUBLIC teleassist::hsmm teleassist::control teleassist::delay teleassist::teleop teleassist::core
  PRIVATE fmt::fmt)
target_include_directories(teleassist_assist PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
