#include "command.hpp"

int main(int argc, char** argv) { return teleassist::apps::RunProgram(argc, argv); }
