file(GLOB TELEASSIST_HSMM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
teleassist_add_test(hsmm_test
  SOURCES ${TELEASSIST_HSMM_TEST_SOURCES}
  LIBS teleassist::hsmm nlohmann_json::nlohmann_json)
