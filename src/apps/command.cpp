#include "command.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <new>

#include "teleassist/core/error.hpp"
#include "teleassist/core/log.hpp"

namespace teleassist::apps {
namespace {

std::map<std::string, CommandSetup>& Registry() {
  static std::map<std::string, CommandSetup> registry;  // sorted: help lists commands by name
  return registry;
}

int Fail(core::ExitCode code, const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return static_cast<int>(code);
}

}  // namespace

CommandRegistrar::CommandRegistrar(std::string name, CommandSetup setup) {
  Registry().emplace(std::move(name), std::move(setup));
}

int RunProgram(int argc, char** argv) {
  CLI::App program{
      "teleassist: assisted teleoperation under communication delay, simulated with MuJoCo.\n"
      "Exit codes: 0 success, 64 bad usage, 65 bad data in an input file, 66 missing input,\n"
      "70 internal error, 74 I/O failure.",
      "teleassist"};
  program.require_subcommand(1);
  std::string log_level = "info";
  program.add_option("--log-level", log_level, "trace, debug, info, warn, error or off");
  program.parse_complete_callback([&log_level] { core::InitLogging(log_level); });
  for (const std::pair<const std::string, CommandSetup>& entry : Registry()) entry.second(program);
  try {
    program.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return program.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return program.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return program.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(core::ExitCode::kUsage, e.what() + std::string(" (run with --help for usage)"));
  } catch (const core::Error& e) {
    return Fail(e.code(), e.what());
  } catch (const std::bad_alloc&) {
    return Fail(core::ExitCode::kInternal, "out of memory");
  } catch (const std::exception& e) {
    return Fail(core::ExitCode::kInternal, std::string("internal error: ") + e.what());
  }
  return 0;
}

}  // namespace teleassist::apps
