# Every .cpp here belongs to the hsmm library (math and file formats are written by different people).
file(GLOB TELEASSIST_HSMM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
teleassist_add_module(hsmm
  SOURCES ${TELEASSIST_HSMM_SOURCES}
  PUBLIC teleassist::gauss teleassist::core
  PRIVATE nlohmann_json::nlohmann_json)
