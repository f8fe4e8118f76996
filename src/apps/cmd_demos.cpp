// `teleassist demos <demos.yaml>`: demonstrations from the scripted operator for `teleassist
// learn`.
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "teleassist/experiments/trial.hpp"

namespace teleassist::apps {
namespace {

struct DemosArgs {
  std::string config;
  std::string out = "results/demos";
  bool quiet = false;
};

const CommandRegistrar kDemos("demos", [](CLI::App& program) {
  auto args = std::make_shared<DemosArgs>();
  CLI::App* cmd = program.add_subcommand(
      "demos", "Record demonstrations with the scripted operator (no delay, no assistance)");
  cmd->add_option("config", args->config,
                  "demos config (YAML: trial, sample_period_s, configurations)")
      ->required();
  cmd->add_option("--out", args->out, "output folder: demo_<i>.csv, frames.csv, trials/")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] {
    const experiments::DemosResult r = experiments::RecordDemonstrations(
        args->config, TELEASSIST_SOURCE_DIR, args->out, args->quiet);
    std::printf("demos: %d demonstrations in %s (teleassist learn --demos %s)\n", r.demonstrations,
                args->out.c_str(), args->out.c_str());
  });
});

}  // namespace
}  // namespace teleassist::apps
