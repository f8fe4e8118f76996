# Module reproduce: the paper's experiments end to end (teleassist reproduce): demonstrations,
# learning, Tables I and II through the sweep runner, tables with intervals (stats), plots
# (gnuplot), videos, README.
teleassist_add_module(reproduce
  SOURCES offline.cpp options.cpp real_valve.cpp reproduce.cpp report.cpp report_plots.cpp table1.cpp table1_segments.cpp
          table2_phases.cpp
  PUBLIC teleassist::sweep teleassist::experiments teleassist::hsmm teleassist::assist
         teleassist::operators teleassist::teleop teleassist::stats teleassist::core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(teleassist_reproduce PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
