// `teleassist report <sweep-dir>`: summary.csv, summary.md and plots of a sweep's trials.
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "teleassist/sweep/report.hpp"

namespace teleassist::apps {
namespace {

struct ReportArgs {
  std::string dir;
  bool allow_missing = false;
  bool no_plots = false;
};

void RunReportCommand(const ReportArgs& args) {
  sweep::ReportOptions options;
  options.allow_missing = args.allow_missing;
  options.plots = !args.no_plots;
  const sweep::ReportSummary r = sweep::WriteReport(args.dir, options);
  std::printf(
      "report: %d of %d trials complete%s, %d group(s), %zu plot(s); %s/summary.csv, "
      "summary.md\n",
      r.complete, r.trials,
      r.missing.empty() ? "" : (", " + std::to_string(r.missing.size()) + " missing").c_str(),
      r.groups, r.plots.size(), args.dir.c_str());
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
  cmd->callback([args] { RunReportCommand(*args); });
});

}  // namespace
}  // namespace teleassist::apps
