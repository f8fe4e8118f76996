# The live teleoperation window (GLFW + MuJoCo's mjr_ rendering) and its program teleassist-live.
# Optional: without GLFW (libglfw3-dev) neither is built, and `teleassist live` says so. Only
# teleassist-live links GLFW; the batch program `teleassist` never does (it execs teleassist-live).
find_package(glfw3 3.3 QUIET)
if(NOT glfw3_FOUND)
  message(STATUS "teleassist: GLFW not found, teleassist-live not built (install libglfw3-dev)")
  return()
endif()
teleassist_add_module(live
  SOURCES live_operator.cpp predictor.cpp space_mouse.cpp window.cpp
  PUBLIC teleassist::operators teleassist::assist teleassist::delay teleassist::teleop mujoco::mujoco
  PRIVATE teleassist::sim glfw)
# a 3D mouse through libspnav (libspnav-dev) when found; without it the support is a no-op
find_path(TELEASSIST_SPNAV_INCLUDE_DIR spnav.h)
find_library(TELEASSIST_SPNAV_LIBRARY spnav)
if(TELEASSIST_SPNAV_INCLUDE_DIR AND TELEASSIST_SPNAV_LIBRARY)
  message(STATUS "teleassist: libspnav found, teleassist-live reads a 3D mouse (spacenavd)")
  target_compile_definitions(teleassist_live PRIVATE TELEASSIST_HAVE_SPNAV)
  target_include_directories(teleassist_live PRIVATE ${TELEASSIST_SPNAV_INCLUDE_DIR})
  target_link_libraries(teleassist_live PRIVATE ${TELEASSIST_SPNAV_LIBRARY})
endif()
add_executable(teleassist-live live_main.cpp)
target_link_libraries(teleassist-live PRIVATE teleassist::live teleassist::experiments glfw
                      CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json teleassist::options)
target_compile_definitions(teleassist-live PRIVATE TELEASSIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# next to `teleassist`, which finds it there (cmd_live.cpp)
set_target_properties(teleassist-live PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/src/apps)
set(TELEASSIST_LIVE_BUILT ON PARENT_SCOPE)
