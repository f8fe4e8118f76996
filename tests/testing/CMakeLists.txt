add_library(teleassist_testing STATIC testing.cpp)
add_library(teleassist::testing ALIAS teleassist_testing)
target_include_directories(teleassist_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleassist_testing PUBLIC Eigen3::Eigen GTest::gtest PRIVATE teleassist::options)
target_compile_definitions(teleassist_testing PUBLIC
  TELEASSIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TELEASSIST_SHARED_DIR="${TELEASSIST_SHARED_DIR}")
