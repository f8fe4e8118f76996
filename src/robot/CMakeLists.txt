# Module robot: URDF arm descriptions, the MJCF scene composer, DH kinematics. Never MuJoCo.
find_package(console_bridge REQUIRED)
teleassist_add_module(robot
  SOURCES arm_description.cpp dh.cpp stage.cpp workcell.cpp
  PUBLIC teleassist::core Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge tinyxml2::tinyxml2)

# The composed workcell is build output (never committed): `cmake --build <dir> --target workcell_composed`
# writes <dir>/scenes/workcell_composed.xml with `teleassist scene compose`.
set(TELEASSIST_COMPOSED_WORKCELL ${CMAKE_BINARY_DIR}/scenes/workcell_composed.xml)
add_custom_command(
  OUTPUT ${TELEASSIST_COMPOSED_WORKCELL}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/scenes
  COMMAND $<TARGET_FILE:teleassist> scene compose --out ${TELEASSIST_COMPOSED_WORKCELL}
  DEPENDS teleassist ${PROJECT_SOURCE_DIR}/scenes/workcell.xml
          ${PROJECT_SOURCE_DIR}/models/baxter/baxter_arm.urdf
          ${PROJECT_SOURCE_DIR}/models/baxter/baxter_torso.urdf
          ${PROJECT_SOURCE_DIR}/models/tools/screwdriver.xml
  COMMENT "Composing the workcell MJCF"
  VERBATIM)
add_custom_target(workcell_composed DEPENDS ${TELEASSIST_COMPOSED_WORKCELL})
