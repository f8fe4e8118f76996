// `teleassist demos <demos.yaml>`: demonstrations from the scripted operator for `teleassist
// learn`; `teleassist demos --from <live-run>...`: the same from live runs (teleassist live).
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/live_demos.hpp"
#include "teleassist/experiments/trial.hpp"

namespace teleassist::apps {
namespace {

struct DemosArgs {
  std::string config;
  std::vector<std::string> from;
  std::string out = "results/demos";
  double sample_period_s = 0.1;
  bool quiet = false;
};

const CommandRegistrar kDemos("demos", [](CLI::App& program) {
  auto args = std::make_shared<DemosArgs>();
  CLI::App* cmd = program.add_subcommand(
      "demos",
      "Record demonstrations with the scripted operator (no delay, no assistance), or convert "
      "live runs (--from)");
  cmd->add_option("config", args->config,
                  "demos config (YAML: trial, sample_period_s, configurations)");
  cmd->add_option("--from", args->from,
                  "live run folders (teleassist live --out): their operator.csv as demonstrations")
      ->expected(1, -1);
  cmd->add_option("--sample-period", args->sample_period_s,
                  "with --from: the demonstrations' sample period (s)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output folder: demo_<i>.csv, frames.csv, trials/")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] {
    if (args->config.empty() == args->from.empty()) {
      throw core::UsageError(
          "demos: give either a demos config or --from <live-run>... (one of the two)");
    }
    if (!args->from.empty()) {
      const std::vector<std::filesystem::path> runs(args->from.begin(), args->from.end());
      const experiments::DemosResult r = experiments::ConvertLiveRuns(
          runs, TELEASSIST_SOURCE_DIR, args->out, args->sample_period_s);
      std::printf("demos: %d demonstrations from live runs in %s (teleassist learn --demos %s)\n",
                  r.demonstrations, args->out.c_str(), args->out.c_str());
      return;
    }
    const experiments::DemosResult r = experiments::RecordDemonstrations(
        args->config, TELEASSIST_SOURCE_DIR, args->out, args->quiet);
    std::printf("demos: %d demonstrations in %s (teleassist learn --demos %s)\n", r.demonstrations,
                args->out.c_str(), args->out.c_str());
  });
});

}  // namespace
}  // namespace teleassist::apps
