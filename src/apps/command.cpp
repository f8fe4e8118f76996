#include "command.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <new>

#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/log.hpp"

namespace teleassist::apps {
namespace {

std::map<std::string, CommandSetup>& Registry() {
  static std::map<std::string, CommandSetup> registry;  // sorted: help lists commands by name
  return registry;
}

/// A line of an error message longer than this keeps its start and its end: the safety net for
/// messages that echo a huge value whole (the config reader caps its own echoes at 200 bytes).
constexpr std::size_t kMaxLineBytes = 1000;

/// `at` moved back to the start of a UTF-8 character.
std::size_t CharacterStart(const std::string& text, std::size_t at) {
  while (at > 0 && (static_cast<unsigned char>(text[at]) & 0xc0) == 0x80) --at;
  return at;
}

std::string CapLines(const std::string& message) {
  std::string out;
  std::size_t begin = 0;
  while (begin <= message.size()) {
    const std::size_t end = std::min(message.find('\n', begin), message.size());
    const std::string line = message.substr(begin, end - begin);
    if (line.size() <= kMaxLineBytes) {
      out += line;
    } else {
      const std::size_t head = CharacterStart(line, 2 * kMaxLineBytes / 3);
      const std::size_t tail = CharacterStart(line, line.size() - kMaxLineBytes / 3);
      out += line.substr(0, head) + "\xe2\x80\xa6 (" + std::to_string(tail - head) +
             " bytes left out) \xe2\x80\xa6" + line.substr(tail);
    }
    if (end < message.size()) out += '\n';
    begin = end + 1;
  }
  return out;
}

int Fail(core::ExitCode code, const std::string& message) {
  std::fprintf(stderr, "error: %s\n", CapLines(message).c_str());
  return static_cast<int>(code);
}

/// The names of the commands of `app`, for messages.
std::string CommandNames(CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return names;
}

/// The problem with a command word of the command line that names no command (`teleassist
/// frobnicate`, also with --help, and `teleassist model frobnicate`), or "". CLI11 would say "A
/// subcommand is required", and with --help print the main help and exit 0.
std::string UnknownCommand(CLI::App& program, int argc, char** argv) {
  CLI::App* app = &program;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() > 1 && arg[0] == '-') {
      const CLI::Option* option = app->get_option_no_throw(arg);
      if (option != nullptr && arg.find('=') == std::string::npos &&
          option->get_items_expected_min() > 0) {
        ++i;  // its value
      }
      continue;
    }
    const std::vector<CLI::App*> commands = app->get_subcommands([](CLI::App*) { return true; });
    if (commands.empty()) return "";
    CLI::App* next = nullptr;
    for (CLI::App* c : commands) next = c->check_name(arg) ? c : next;
    if (next != nullptr) {
      app = next;
      continue;
    }
    if (!app->get_options([](const CLI::Option* o) { return o->get_positional(); }).empty()) {
      return "";  // a positional argument of this command
    }
    const std::string of = app == &program ? "" : " of '" + app->get_name() + "'";
    return "unknown command '" + core::EchoValue(arg) + "'" + of +
           " (commands: " + CommandNames(*app) + ")";
  }
  return "";
}

}  // namespace

CommandRegistrar::CommandRegistrar(std::string name, CommandSetup setup) {
  Registry().emplace(std::move(name), std::move(setup));
}

int RunProgram(int argc, char** argv) {
  CLI::App program{
      "teleassist: assisted teleoperation under communication delay, simulated with MuJoCo.\n"
      "Exit codes: 0 success, 64 bad usage, 65 bad data in an input file, 66 missing input,\n"
      "70 internal error, 74 I/O failure; 1 a regression (regress), 3 a failed claim\n"
      "(reproduce --check).",
      "teleassist"};
  program.require_subcommand(1);
  std::string log_level = "info";
  program.add_option("--log-level", log_level, "trace, debug, info, warn, error or off");
  program.parse_complete_callback([&log_level] { core::InitLogging(log_level); });
  for (const std::pair<const std::string, CommandSetup>& entry : Registry()) entry.second(program);
  const std::string unknown = UnknownCommand(program, argc, argv);
  if (!unknown.empty())
    return Fail(core::ExitCode::kUsage, unknown + " (run with --help for usage)");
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
