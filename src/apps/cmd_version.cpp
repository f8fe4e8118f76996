// `teleassist version`: prints the program and library versions.
#include <cstdio>

#include "command.hpp"

namespace teleassist::apps {
namespace {

const CommandRegistrar kVersion("version", [](CLI::App& program) {
  CLI::App* cmd = program.add_subcommand("version", "Print the teleassist version");
  cmd->callback([] { std::printf("teleassist 0.1.0\n"); });
});

}  // namespace
}  // namespace teleassist::apps
