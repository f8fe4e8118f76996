// `teleassist report <sweep-dir>`: summary.csv, summary.md and plots of a sweep's trials.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "teleassist/sweep/report.hpp"

namespace teleassist::apps {
namespace {

struct ReportArgs {
  std::string dir;
  bool allow_missing = false;
  bool no_plots = false;
  std::uint64_t resampling_seed = stats::kDefaultSeed;
  std::vector<std::string> replicate_keys;
};

void RunReportCommand(const ReportArgs& args) {
  sweep::ReportOptions options;
  options.allow_missing = args.allow_missing;
  options.plots = !args.no_plots;
  options.resampling_seed = args.resampling_seed;
  options.replicate_keys = args.replicate_keys;
  const sweep::ReportSummary r = sweep::WriteReport(args.dir, options);
  std::printf(
      "report: %d of %d trials complete%s, %d cell(s), %d paired with dc, %zu plot(s); "
      "%s/summary.csv, cells.csv, summary.md\n",
      r.complete, r.trials,
      r.missing.empty() ? "" : (", " + std::to_string(r.missing.size()) + " missing").c_str(),
      r.groups, r.comparisons, r.plots.size(), args.dir.c_str());
  if (!r.note.empty()) std::fprintf(stderr, "note: %s\n", r.note.c_str());
}

const CommandRegistrar kReport("report", [](CLI::App& program) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = program.add_subcommand(
      "report", "Merge a sweep folder's trials into summary.csv, summary.md and plots");
  cmd->add_option("sweep-dir", args->dir, "the sweep's output folder (shards: their shared folder)")
      ->required();
  cmd->add_flag("--allow-missing", args->allow_missing,
                "report the complete trials even when some are missing (exit 66 otherwise)");
  cmd->add_flag("--no-plots", args->no_plots, "no gnuplot PNGs");
  cmd->add_option("--resampling-seed", args->resampling_seed,
                  "seed of the bootstrap resampling (default " +
                      std::to_string(stats::kDefaultSeed) +
                      "): the same seed and trials give byte-identical outputs")
      ->check(CLI::Validator(
          [](std::string& text) {
            return !text.empty() && text.size() <= 19 &&
                           text.find_first_not_of("0123456789") == std::string::npos
                       ? std::string()
                       : "expected a non-negative integer below 10^19, got '" + text + "'";
          },
          "SEED"));
  cmd->add_option("--replicate-key", args->replicate_keys,
                  "a swept key whose values are replicates, not conditions (like seed): left out "
                  "of the cells (repeatable)");
  cmd->callback([args] { RunReportCommand(*args); });
});

}  // namespace
}  // namespace teleassist::apps
