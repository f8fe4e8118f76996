# The `teleassist` program: main() plus one cmd_*.cpp per command group, each registering itself.
file(GLOB TELEASSIST_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(teleassist main.cpp command.cpp ${TELEASSIST_COMMAND_SOURCES})
target_link_libraries(teleassist PRIVATE ${TELEASSIST_MODULE_TARGETS} CLI11::CLI11 fmt::fmt spdlog::spdlog
                      teleassist::options)
target_compile_definitions(teleassist PRIVATE TELEASSIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
