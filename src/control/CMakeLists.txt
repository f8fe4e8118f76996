teleassist_add_module(control
  SOURCES dare.cpp double_integrator.cpp double_integrator_lqr.cpp finite_horizon_lqt.cpp
          impedance_drive.cpp operational_space_tracker.cpp pose_regulator.cpp pose_space.cpp
          receding_horizon_tracker.cpp saturation.cpp
  PUBLIC teleassist::core)
