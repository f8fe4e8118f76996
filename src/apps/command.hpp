#pragma once
/// @file
/// Registry of `teleassist` subcommands. Each cmd_*.cpp registers its own subcommands with a static
/// CommandRegistrar, so adding a command touches one file. Commands do their work in the CLI11
/// callback and report failure by throwing a core::Error (which carries the exit code).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace teleassist::apps {

/// Adds one top-level subcommand (and its children) to the program.
using CommandSetup = std::function<void(CLI::App& program)>;

struct CommandRegistrar {
  CommandRegistrar(std::string name, CommandSetup setup);
};

/// Runs the program: parses, dispatches, maps errors to exit codes. Used by main().
int RunProgram(int argc, char** argv);

}  // namespace teleassist::apps
