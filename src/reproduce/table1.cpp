// Table I of the reproduce report: the pairs' errors from the trials' folders, their statistics
// (the errors' mean and median, the paired ratio to DC, the success rate, VFC's phase running
// back) and their Markdown and CSV rows (report.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "report.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/stats/bootstrap.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;
constexpr double kCm2 = 1e4;  // m² → cm²

bool InTest(const TaskPlan& t, int c) {
  return std::find(t.test.begin(), t.test.end(), c) != t.test.end();
}

// the ratio of a cell to DC's over the pairs (c, d) both have, paired BCa
stats::Estimate RatioToDc(const PairMap& mode, const PairMap& dc, stats::BootstrapOptions o) {
  std::vector<double> a, b;
  for (const auto& [pair, r] : mode) {
    const auto it = dc.find(pair);
    if (it == dc.end()) continue;
    a.push_back(r.error_cm2);
    b.push_back(it->second.error_cm2);
  }
  double sum = 0.0;
  for (const double v : b) sum += v;
  if (a.empty() || !(sum > 0.0)) return {};
  return stats::PairedRatioOfMeans(a, b, o);
}

Table1Cell CellStatistics(const std::string& label, const ErrorKey& key, const PairMap& pairs,
                          const ErrorMap& errors, std::uint64_t seed) {
  Table1Cell cell;
  std::vector<double> values, back;
  int tried = 0, successes = 0;
  for (const auto& [pair, r] : pairs) {
    values.push_back(r.error_cm2);
    if (r.success >= 0) ++tried, successes += r.success;
    if (!std::isnan(r.phase_back)) back.push_back(r.phase_back);
  }
  stats::BootstrapOptions o;
  o.seed = stats::SeedFor(seed, label);
  cell.error = stats::Summarize(values, o);
  cell.success = stats::Wilson(successes, tried);
  o.seed = stats::SeedFor(seed, label + "/vf_phase_back");
  cell.phase_back = stats::Summarize(back, o);
  if (!back.empty()) cell.phase_back_max = *std::max_element(back.begin(), back.end());
  if (key.mode == "dc") {
    cell.ratio = {1.0, {}};
    return cell;
  }
  const auto dc = errors.find({"-", "dc", key.test});
  if (dc == errors.end()) return cell;
  o.seed = stats::SeedFor(seed, label + "/ratio_to_dc");
  cell.ratio = RatioToDc(pairs, dc->second, o);
  return cell;
}

std::string RatioText(const stats::Estimate& e, int n) {
  return std::isnan(e.value) ? "–" : WithInterval(e, 2, n);
}

}  // namespace

double PhaseRunBack(const fs::path& trajectory) {
  const core::CsvTable t = core::ReadCsv(trajectory);
  if (!t.HasColumn("vf_phase")) return NAN;
  const Eigen::VectorXd s = t.Column("vf_phase");
  double peak = -INFINITY, back = NAN;
  for (const double v : s) {
    if (!std::isfinite(v)) continue;
    peak = std::max(peak, v);
    back = std::isnan(back) ? peak - v : std::max(back, peak - v);
  }
  return back;
}

ErrorMap Table1Errors(const TaskData& data, int* missing, std::ostream* pairs) {
  ErrorMap errors;
  for (const Job& j : data.table1) {
    const fs::path path = j.dir / "demonstration.csv";
    if (!fs::exists(path)) {
      ++*missing;
      continue;
    }
    const Eigen::MatrixX3d remote = ReadPositions(path);
    const Eigen::MatrixX3d demo = ReadPositions(data.demo_files[static_cast<std::size_t>(j.c - 1)]);
    PairResult r;
    r.error_cm2 =
        kCm2 * (data.plan->task == teleop::TaskKind::kTarget ? SquaredEndPointError(remote, demo)
                                                             : MeanSquaredPathError(remote, demo));
    const std::optional<Outcome> outcome = ReadOutcome(j.dir);
    r.success = outcome ? (outcome->success ? 1 : 0) : -1;
    if (j.mode == "vfc" && fs::exists(j.dir / "trajectory.csv"))
      r.phase_back = PhaseRunBack(j.dir / "trajectory.csv");
    errors[{j.model, j.mode, InTest(*data.plan, j.c)}][{j.c, j.d}] = r;
    if (pairs) {
      *pairs << fmt::format(
          "{},{},{},{},{},{},{},{},{}\n", data.plan->name, j.model, j.mode,
          InTest(*data.plan, j.c) ? "test" : "train", j.c, j.d, core::FormatNumber(r.error_cm2),
          r.success < 0 ? std::string() : std::to_string(r.success), Field(r.phase_back));
    }
  }
  return errors;
}

Table1Cells Table1Statistics(const std::string& protocol, const std::string& task,
                             const ErrorMap& errors, std::uint64_t seed) {
  Table1Cells cells;
  for (const auto& [key, pairs] : errors) {
    const std::string label = fmt::format("table1/{}/{}/{}/{}/{}", protocol, task, key.model,
                                          key.mode, key.test ? "test" : "train");
    cells[key] = CellStatistics(label, key, pairs, errors, seed);
  }
  return cells;
}

std::string Table1CsvHeader() {
  return "protocol,task,model,states,parameters,mode,set,pairs,mse_mean_cm2,mse_mean_lo_cm2,"
         "mse_mean_hi_cm2,mse_median_cm2,mse_std_cm2,ratio_to_dc,ratio_lo,ratio_hi,"
         "paper_ratio_to_dc,trials,successes,success_lo,success_hi,vf_phase_back_n,"
         "vf_phase_back_mean,vf_phase_back_lo,vf_phase_back_hi,vf_phase_back_max\n";
}

Table1Cells Table1Section(const std::string& title, const std::string& metric,
                          const std::string& task, const std::vector<LearnedModel>& models,
                          const std::vector<std::string>& modes, const ErrorMap& errors,
                          const std::string& table, std::uint64_t seed, std::ostream& md,
                          std::ostream& csv) {
  const Table1Cells cells = Table1Statistics(table, task, errors, seed);
  const auto cell = [&](const std::string& model, const std::string& mode, bool test) {
    const auto it = cells.find({mode == "dc" ? "-" : model, mode, test});
    return it == cells.end() ? Table1Cell{} : it->second;
  };
  md << "### " << title << "\n\nMetric: " << metric
     << "; mean over all (configuration, demonstration) pairs of the set with its 95 % BCa "
        "bootstrap interval, n pairs per set; ratio to DC: the mean error over DC's over the "
        "same pairs, with its 95 % paired BCa interval (pairs resampled); success: the trials "
        "that completed the task (simulation only)."
     << FewNote() << "\n\n"
     << "| model | K | N_p | mode | n (train / test) | train | test | ratio to DC, train | ratio "
        "to DC, test | success (train / test) | paper's ratio (train / test) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto success = [](const stats::Proportion& p) {
    return p.n ? fmt::format("{}/{}", p.successes, p.n) : std::string("–");
  };
  for (const LearnedModel& m : models) {
    for (const std::string& mode : modes) {
      const Table1Cell train = cell(m.variant.name, mode, false),
                       test = cell(m.variant.name, mode, true);
      md << fmt::format("| {} | {} | {} | {} | {} / {} | {} | {} | {} | {} | {} / {} | {} / {} |\n",
                        m.variant.name, m.variant.states, m.parameters, mode, train.error.n,
                        test.error.n, WithInterval(train.error.mean, 3, train.error.n),
                        WithInterval(test.error.mean, 3, test.error.n),
                        RatioText(train.ratio, train.error.n), RatioText(test.ratio, test.error.n),
                        success(train.success), success(test.success),
                        PaperRatio(task, mode, false), PaperRatio(task, mode, true));
      for (bool t : {false, true}) {
        const Table1Cell& c = t ? test : train;
        const stats::SampleSummary& s = c.error;
        const stats::SampleSummary& b = c.phase_back;
        csv << fmt::format(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            table, task, m.variant.name, m.variant.states, m.parameters, mode, t ? "test" : "train",
            s.n, Field(s.mean.value), Field(s.mean.ci.lo), Field(s.mean.ci.hi),
            Field(s.median.value), Field(s.std), Field(c.ratio.value), Field(c.ratio.ci.lo),
            Field(c.ratio.ci.hi), PaperRatio(task, mode, t), c.success.n, c.success.successes,
            Field(c.success.lo), Field(c.success.hi), b.n, Field(b.mean.value), Field(b.mean.ci.lo),
            Field(b.mean.ci.hi), Field(c.phase_back_max));
      }
    }
  }
  for (const LearnedModel& m : models) {
    for (bool t : {false, true}) {
      const Table1Cell c = cell(m.variant.name, "vfc", t);
      if (c.phase_back.n == 0) continue;
      md << fmt::format(
          "VFC's phase ran back (its largest drop below its running maximum per trial), {} on "
          "the {} set: mean {} over {} trials, at most {:.3f}.\n\n",
          m.variant.name, t ? "test" : "train", WithInterval(c.phase_back.mean, 3, c.phase_back.n),
          c.phase_back.n, c.phase_back_max);
    }
  }
  md << "\n";
  return cells;
}

}  // namespace teleassist::reproduce
