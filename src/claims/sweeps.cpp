// The sweeps claims are about, run and reported under the results folder (claims.hpp).
#include <fmt/format.h>

#include <cstdio>
#include <system_error>

#include "teleassist/claims/claims.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sweep/report.hpp"
#include "teleassist/sweep/runner.hpp"
#include "teleassist/sweep/sweep.hpp"

namespace teleassist::claims {
namespace {

namespace fs = std::filesystem;

// points `link` at `target` (a name in the same folder), replacing an older link atomically
void PointAt(const fs::path& link, const std::string& target) {
  const fs::path tmp = link.string() + ".tmp-link";
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_directory_symlink(target, tmp, ec);
  if (!ec) fs::rename(tmp, link, ec);
  if (ec) throw core::IoError(link.string(), "cannot point it at " + target + ": " + ec.message());
}

}  // namespace

void RunClaimSweeps(const ClaimsFile& claims, const std::string& plan, const fs::path& results,
                    const SweepRunOptions& options) {
  for (const ClaimSweep* cs : SweepsFor(claims, plan)) {
    const sweep::Sweep s = sweep::LoadSweep(cs->file, options.source_dir);
    // the folder carries a hash of the trials' IDs: a changed config or build runs afresh in a
    // folder of its own, and sweeps/<name> points at the current one
    std::string ids;
    for (const sweep::SweepTrial& t : s.trials) ids += t.id;
    const std::string folder = cs->name + "_" + sweep::Fnv1a64(ids).substr(0, 8);
    const fs::path dir = results / "sweeps" / folder;
    fs::create_directories(dir);
    sweep::RunOptions run;
    run.program = options.program;
    run.out_dir = dir;
    run.jobs = options.jobs;
    run.resume = true;
    run.progress = options.progress;
    if (options.progress)
      std::fprintf(stderr, "claims: sweep %s: %zu trials in %s\n", cs->name.c_str(),
                   s.trials.size(), dir.c_str());
    const sweep::RunSummary r = sweep::RunSweep(s, run);
    if (r.interrupted) throw core::InternalError("claims: sweep " + cs->name + " interrupted");
    if (r.failed > 0) {
      throw core::InternalError(
          fmt::format("claims: {} trial(s) of sweep {} failed (see {}/failed); rerun to retry them",
                      r.failed, cs->name, dir.string()));
    }
    sweep::ReportOptions report;
    report.resampling_seed = options.resampling_seed;
    report.replicate_keys = cs->replicate_keys;
    sweep::WriteReport(dir, report);
    PointAt(SweepDir(results, cs->name), folder);
  }
}

}  // namespace teleassist::claims
