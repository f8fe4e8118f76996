// `teleassist regress <baseline-dir>`: re-run a baseline's trials and compare with tolerances.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sweep/regress.hpp"

namespace teleassist::apps {
namespace {

struct RegressArgs {
  std::string dir;
  std::string out;
  int jobs = 0;
  bool update = false;
  bool quiet = false;
  std::vector<std::string> set;
};

void RunRegressCommand(const RegressArgs& args) {
  sweep::RegressOptions options;
  options.baseline = args.dir;
  std::error_code ec;
  options.program = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw core::InternalError("cannot find the program's own executable: " + ec.message());
  options.source_dir = TELEASSIST_SOURCE_DIR;
  options.out_dir = args.out;
  options.jobs = args.jobs;
  options.update = args.update;
  options.progress = !args.quiet;
  for (const std::string& s : args.set) options.set.push_back(sweep::ParseKeyValue(s));
  const sweep::RegressResult r = sweep::RunRegress(options);
  for (const std::string& n : r.notes) std::printf("note: %s\n", n.c_str());
  if (r.updated) {
    std::printf("regress: baseline %s updated from %d trials (run in %s)\n", args.dir.c_str(),
                r.trials, r.out_dir.c_str());
    return;
  }
  for (const std::string& g : r.regressions) std::printf("regression: %s\n", g.c_str());
  if (!r.regressions.empty()) {
    std::fflush(stdout);
    throw core::Error(static_cast<core::ExitCode>(1),
                      "regress: " + std::to_string(r.regressions.size()) + " regression(s) in " +
                          std::to_string(r.trials) + " trials against " + args.dir +
                          " (new outputs in " + r.out_dir.string() + ")");
  }
  std::printf("regress: %d trials match the baseline %s within tolerance (outputs in %s)\n",
              r.trials, args.dir.c_str(), r.out_dir.c_str());
}

const CommandRegistrar kRegress("regress", [](CLI::App& program) {
  auto args = std::make_shared<RegressArgs>();
  CLI::App* cmd = program.add_subcommand(
      "regress",
      "Re-run a baseline's trials and compare metrics and trajectories (exit 1: regression)");
  cmd->add_option("baseline-dir", args->dir,
                  "baseline folder: sweep.yaml, metrics.csv, trajectories/")
      ->required();
  cmd->add_flag("--update", args->update, "rewrite the baseline from this run");
  cmd->add_option("--set", args->set,
                  "key=value applied to every trial config (e.g. control.lqr_r=4)");
  cmd->add_option("--out", args->out, "where the trials run (default: a new folder under /tmp)");
  cmd->add_option("-j,--jobs", args->jobs, "parallel workers (default: every core)");
  cmd->add_flag("--quiet", args->quiet, "no progress line on stderr");
  cmd->callback([args] { RunRegressCommand(*args); });
});

}  // namespace
}  // namespace teleassist::apps
