# Module operators: whoever drives the master arm (a scripted model of a person, a population of
# them, a replayed recording). Plain geometry on the teleop vocabulary and the delay line's Received
# packet: tested without a simulator. (`operator` is a C++ keyword.)
teleassist_add_module(operators
  SOURCES gripper_derivation.cpp min_jerk.cpp mode_scheduler.cpp operator.cpp population.cpp
          recorded_operator.cpp scripted_operator.cpp scripted_options.cpp
  PUBLIC teleassist::teleop teleassist::delay teleassist::core
  PRIVATE fmt::fmt)
