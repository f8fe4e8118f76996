teleassist_add_module(teleop
  SOURCES clutch_map.cpp packets.cpp task.cpp
  PUBLIC teleassist::core)
