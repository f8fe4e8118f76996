# Module robot tests: URDF validation, MJCF emission, DH kinematics. No MuJoCo.
teleassist_add_test(robot_test
  SOURCES arm_description_test.cpp workcell_test.cpp dh_test.cpp
  LIBS teleassist::robot tinyxml2::tinyxml2)
