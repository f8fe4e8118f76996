// The reproduce report: Table I and II from the trials' folders, beside the paper's figures, as
// Markdown and CSV with 95 % intervals (module stats); README.md; the plots are report_plots.cpp
// (report.hpp).
#include "report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/stats/bootstrap.hpp"
#include "teleassist/sweep/runner.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;

// the paper's Table I (its "cm": mean squared errors, DC and the modes on train / test) and
// Table II (s), transcribed from ../shared/paper.md
struct PaperRow {
  double train = 0.0, test = 0.0;
};
struct PaperTask {
  std::map<std::string, PaperRow> error;
  std::map<std::string, double> time_s;
  int states = 0;
};
const std::map<std::string, PaperTask>& Paper() {
  static const std::map<std::string, PaperTask> paper = {
      {"valve",
       {{{"dc", {1.412, 1.261}},
         {"sc", {0.717, 0.721}},
         {"ac", {0.737, 0.464}},
         {"vfc", {2.836, 2.011}}},
        {{"dc", 18.2}, {"sc", 13.6}, {"ac", 12.3}, {"vfc", 13.1}},
        7}},
      {"target",
       {{{"dc", {1.954, 1.959}},
         {"sc", {0.23, 0.31}},
         {"ac", {0.109, 0.178}},
         {"vfc", {0.183, 0.311}}},
        {{"dc", 7.2}, {"sc", 4.3}, {"ac", 5.1}, {"vfc", 5.6}},
        2}}};
  return paper;
}

}  // namespace

std::string PaperRatio(const std::string& task, const std::string& mode, bool test) {
  const auto t = Paper().find(task);
  if (t == Paper().end()) return "";
  const auto m = t->second.error.find(mode), dc = t->second.error.find("dc");
  if (m == t->second.error.end()) return "";
  return fmt::format("{:.2f}",
                     test ? m->second.test / dc->second.test : m->second.train / dc->second.train);
}

// a number for a CSV field: empty when undefined
std::string Field(double v) { return std::isnan(v) ? std::string() : core::FormatNumber(v); }

std::string WithInterval(const stats::Estimate& e, int digits, int n) {
  if (std::isnan(e.value)) return "–";
  if (!e.ci.defined()) return fmt::format("{:.{}f}", e.value, digits);
  return fmt::format("{:.{}f} [{:.{}f}, {:.{}f}]{}", e.value, digits, e.ci.lo, digits, e.ci.hi,
                     digits, n >= 0 && n < stats::kFewObservations ? " †" : "");
}

std::string FewNote() {
  return fmt::format(
      " † marks a bootstrap interval of fewer than {} observations: resamples of so few take few "
      "values and the interval covers less than 95 %; read it as the spread of the data.",
      stats::kFewObservations);
}

std::optional<Outcome> ReadOutcome(const fs::path& dir) {
  const fs::path file = dir / "metrics.json";
  if (!fs::exists(file)) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(core::ReadFile(file), nullptr, false);
  if (j.is_discarded()) throw core::FileFormatError(file.string(), "", "not valid JSON");
  Outcome o;
  o.success = j.value("success", false);
  o.time_s = j.value("completion_time_s", -1.0);
  o.corrections = j.value("operator_corrections", 0);
  o.failed_attempts = j.value("operator_failed_attempts", 0);
  o.gave_up = j.value("operator_gave_up", false);
  if (o.success && !(std::isfinite(o.time_s) && o.time_s > 0.0)) {
    throw core::FileFormatError(
        file.string(), "completion_time_s",
        "a successful trial needs a positive completion time, got " + core::FormatNumber(o.time_s));
  }
  return o;
}

namespace {

std::string PaperTimeText(const std::string& task, const std::string& mode, bool ratio) {
  const double v = PaperTable2(task, mode, ratio);
  if (std::isnan(v)) return "";
  return ratio ? fmt::format("{:.2f}", v) : fmt::format("{:.1f}", v);
}

std::string PValue(const stats::PairedComparison& p) {
  if (p.both_succeeded == 0) return "–";
  const double v = p.wilcoxon.p_value;
  return (v >= 0.001 ? fmt::format("{:.3f}", v) : fmt::format("{:.1e}", v)) +
         (p.wilcoxon.exact ? " (exact)" : "");
}

std::string MetricName(teleop::TaskKind task) {
  return task == teleop::TaskKind::kTarget
             ? "squared end-point error of the remote end-effector against the demonstration "
               "recorded for the configuration (cm²)"
             : "mean squared error over time-aligned samples (0.1 s) of the remote end-effector "
               "path against the demonstration recorded for the configuration (cm²)";
}

// ---- Table II ----------------------------------------------------------------------------------

// one row of Table II's Markdown and CSV
void Table2Row(const std::string& family, const std::string& model, const std::string& mode,
               const std::string& task, const Table2Cell& c, std::ostream& md, std::ostream& csv) {
  const stats::PairedComparison& p = c.vs_dc;
  const stats::Estimate ratio = mode == "dc" ? stats::Estimate{1.0, {}} : p.ratio;
  const std::string pairs = c.compared
                                ? fmt::format("{} / {} / {} / {}", p.both_succeeded,
                                              p.only_a_failed, p.only_b_failed, p.both_failed)
                                : "–";
  md << fmt::format(
      "| {} | {} | {} | {}/{} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
      family == "-" ? "mode config" : family, model, mode, c.success.successes, c.success.n,
      WithInterval({c.success.rate, {c.success.lo, c.success.hi}}, 2),
      WithInterval(c.time.mean, 1, c.time.n), WithInterval(c.time.median, 1, c.time.n),
      mode == "dc" || c.compared ? WithInterval(ratio, 2, p.both_succeeded) : "–",
      c.compared ? pairs : "–", c.compared ? PValue(p) : "–",
      c.corrections.n
          ? fmt::format("{} / {:.2f} / {}", WithInterval(c.corrections.mean, 2, c.corrections.n),
                        c.failed_attempts, c.gave_up)
          : "–",
      PaperTimeText(task, mode, false), PaperTimeText(task, mode, true));
  csv << fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}"
      ","
      "{},{}\n",
      task, family, model, mode, c.success.n, c.success.successes, Field(c.success.lo),
      Field(c.success.hi), c.time.n, Field(c.time.mean.value), Field(c.time.mean.ci.lo),
      Field(c.time.mean.ci.hi), Field(c.time.median.value), Field(c.time.median.ci.lo),
      Field(c.time.median.ci.hi), Field(c.time.std), Field(ratio.value), Field(ratio.ci.lo),
      Field(ratio.ci.hi), c.compared ? std::to_string(p.pairs) : "",
      c.compared ? std::to_string(p.both_succeeded) : "",
      c.compared ? std::to_string(p.only_a_failed) : "",
      c.compared ? std::to_string(p.only_b_failed) : "",
      c.compared ? std::to_string(p.both_failed) : "",
      c.compared && p.both_succeeded ? Field(p.wilcoxon.p_value) : "",
      c.compared && p.both_succeeded ? (p.wilcoxon.exact ? "1" : "0") : "",
      PaperTimeText(task, mode, false), PaperTimeText(task, mode, true),
      Field(c.corrections.mean.value), Field(c.corrections.mean.ci.lo),
      Field(c.corrections.mean.ci.hi), Field(c.failed_attempts), c.gave_up);
}

Table2Cells Table2(const ReproduceOptions& plan, const TaskData& data, std::uint64_t seed,
                   std::ostream& md, std::ostream& csv, int* missing) {
  const Table2Cells cells = Table2Statistics(data, seed, missing);
  const std::string& task = data.plan->name;
  const bool population = plan.table2.population.enabled;
  md << "### " << task << "\n\nSuccess: successful / run, the rate with its 95 % Wilson "
     << "interval. Completion time over the successful trials (s): mean with its 95 % BCa and "
        "median with its 95 % percentile bootstrap interval. Ratio to DC: the mode's mean time "
        "over direct control's over the pairs of trials "
     << (population ? "of the same operator (family and member) and initial condition"
                    : "from the same initial condition")
     << " in which both succeeded, with a 95 % paired BCa interval; pairs: both succeeded / only "
        "the mode failed / only DC failed / both failed; p: two-sided Wilcoxon signed-rank test "
        "of the paired time differences; operators: corrective strokes per trial (mean with "
        "its 95 % BCa interval) / failed attempts per trial / trials given up, over every trial."
     << (population ? fmt::format(" Per family: {} operators × {} initial conditions.",
                                  plan.table2.population.size, plan.table2.repeats)
                    : std::string())
     << FewNote() << "\n\n"
     << "| operators | model | mode | success | success rate [95 % CI] | time mean [95 % CI] (s) "
        "| time median [95 % CI] (s) | ratio to DC [95 % CI] | pairs | Wilcoxon p | operators: "
        "corrections / failed attempts / gave up | paper (s) | paper's ratio |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& family : Table2Families(data)) {
    for (const LearnedModel& m : data.models) {
      for (const std::string& mode : plan.modes) {
        const auto it = cells.find({family, mode == "dc" ? "-" : m.variant.name, mode});
        const Table2Cell c = it == cells.end() ? Table2Cell{} : it->second;
        Table2Row(family, m.variant.name, mode, task, c, md, csv);
      }
    }
  }
  md << "\n";
  return cells;
}

std::string Table2Protocol(const ReproduceOptions& plan) {
  const Table2Options& t2 = plan.table2;
  if (!t2.population.enabled) {
    return fmt::format(
        "- **Table II** (execution time): the closed-loop scripted operator of "
        "`<task>_<mode>.yaml`, from {} initial conditions per mode (the task's configurations, "
        "test set first; seeds 1, 2, …) under a {} s one-way delay; time to task completion "
        "(limit {} s).\n\n",
        t2.repeats, t2.delay_s, t2.time_limit_s);
  }
  std::string families;
  for (const operators::Family f : t2.families) {
    families += (families.empty() ? "" : ", ") + std::string(operators::FamilyName(f));
  }
  return fmt::format(
      "- **Table II** (execution time): a population of {} simulated operators (seed {}; "
      "docs/OPERATOR.md: Fitts timing, reaction time and tremor drawn per person from published "
      "ranges), each family ({}) of them performing each task in every mode from {} initial "
      "conditions (the task's configurations, test set first; seeds 1, 2, …), the mode's "
      "options of `<task>_<mode>.yaml`, under a {} s one-way delay; time to task completion "
      "(limit {} s). Accepting operators judge what the delayed view shows; insisting ones "
      "correct until the remote reaches their own belief. Every mode meets the same people from "
      "the same initial conditions.\n\n",
      t2.population.size, t2.population.seed, families, t2.repeats, t2.delay_s, t2.time_limit_s);
}

}  // namespace

// ---- the statistics ----------------------------------------------------------------------------

double PaperTable2(const std::string& task, const std::string& mode, bool ratio) {
  const auto t = Paper().find(task);
  if (t == Paper().end()) return NAN;
  const auto m = t->second.time_s.find(mode);
  if (m == t->second.time_s.end()) return NAN;
  return ratio ? m->second / t->second.time_s.at("dc") : m->second;
}

std::vector<std::string> Table2Families(const TaskData& data) {
  std::vector<std::string> out;
  for (const Job& j : data.table2) {
    if (std::find(out.begin(), out.end(), j.family) == out.end()) out.push_back(j.family);
  }
  return out;
}

Table2Cells Table2Statistics(const TaskData& data, std::uint64_t seed, int* missing) {
  // outcomes per (family, model, mode) and pair key (member, initial condition, repeat)
  using PairKey = std::tuple<int, int, int>;
  std::map<Table2Key, std::map<PairKey, Outcome>> outcomes;
  for (const Job& j : data.table2) {
    const std::optional<Outcome> o = ReadOutcome(j.dir);
    if (!o) {
      ++*missing;
      continue;
    }
    outcomes[{j.family, j.model, j.mode}][{j.member, j.c, j.repeat}] = *o;
  }
  Table2Cells cells;
  for (const auto& [key, trials] : outcomes) {
    const auto& [family, model, mode] = key;
    Table2Cell& cell = cells[key];
    std::vector<double> times;
    for (const auto& [pair, o] : trials) {
      if (o.success) times.push_back(o.time_s);
    }
    cell.success = stats::Wilson(static_cast<int>(times.size()), static_cast<int>(trials.size()));
    const std::string label = fmt::format("table2/{}/{}{}/{}/", data.plan->name,
                                          family == "-" ? "" : family + "/", model, mode);
    stats::BootstrapOptions o;
    o.seed = stats::SeedFor(seed, label + "time");
    cell.time = stats::Summarize(times, o);
    std::vector<double> corrections;
    double attempts = 0.0;
    for (const auto& [pair, t] : trials) {
      corrections.push_back(t.corrections);
      attempts += t.failed_attempts;
      cell.gave_up += t.gave_up ? 1 : 0;
    }
    o.seed = stats::SeedFor(seed, label + "corrections");
    cell.corrections = stats::Summarize(corrections, o);
    cell.failed_attempts = attempts / static_cast<double>(trials.size());
    o.seed = stats::SeedFor(seed, label + "time");
    const auto dc = outcomes.find({family, "-", "dc"});
    if (mode == "dc" || dc == outcomes.end()) continue;
    std::vector<stats::PairedTrial> pairs;
    for (const auto& [pair, a] : trials) {
      const auto b = dc->second.find(pair);
      if (b != dc->second.end())
        pairs.push_back({a.success, a.time_s, b->second.success, b->second.time_s});
    }
    if (pairs.empty()) continue;
    o.seed = stats::SeedFor(seed, label + "ratio_to_dc");
    cell.vs_dc = stats::ComparePaired(pairs, o);
    cell.compared = true;
  }
  return cells;
}

Eigen::MatrixX3d ReadPositions(const fs::path& file) {
  const core::CsvTable t = core::ReadCsv(file);
  Eigen::MatrixX3d p(t.values.rows(), 3);
  p.col(0) = t.Column("x");
  p.col(1) = t.Column("y");
  p.col(2) = t.Column("z");
  return p;
}

double MeanSquaredPathError(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const Eigen::Index n = std::min(a.rows(), b.rows());
  if (n == 0) return 0.0;
  return (a.topRows(n) - b.topRows(n)).rowwise().squaredNorm().mean();
}

double SquaredEndPointError(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  if (a.rows() == 0 || b.rows() == 0) return 0.0;
  return (a.row(a.rows() - 1) - b.row(b.rows() - 1)).squaredNorm();
}

Stat Summarise(const std::vector<double>& values) {
  Stat s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  for (double v : values) s.mean += v;
  s.mean /= s.n;
  if (s.n > 1) {
    double sum = 0.0;
    for (double v : values) sum += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(sum / (s.n - 1));
  }
  return s;
}

namespace {

// README.md: what ran, both tables, plots, videos
void WriteReadme(const ReproduceOptions& plan, const std::vector<TaskData>& tasks,
                 const RunOptions& r, const Summary& summary, int missing,
                 const std::string& models, const std::string& t1md, const std::string& t2md,
                 const std::vector<std::string>& plots) {
  std::ostringstream readme;
  readme << "# The paper's experiments in simulation (`teleassist reproduce"
         << (r.quick ? "" : " --full") << "`)\n\n"
         << (r.quick ? "The **quick** plan (`scripts/run.sh`'s default): Table I on the test "
                       "configurations with a few demonstrations each, Table II with fewer "
                       "repeats, the model variants of the `quick:` section. `teleassist "
                       "reproduce --full` runs the whole protocol.\n\n"
                     : "The **full** protocol.\n\n")
         << fmt::format(
                "{} trials ({} failed{}), {:.0f} s wall time on {} worker(s). Plan: {}.\n\n",
                summary.trials, summary.failed,
                missing ? fmt::format(", {} without results", missing) : std::string(),
                summary.wall_time_s, r.jobs > 0 ? r.jobs : sweep::CoreCount(), plan.file.string())
         << "## What ran\n\n"
         << "- Demonstrations: the scripted operator in every configuration of each task's demos "
            "config (`demos/<task>/`), split as the paper does:\n";
  for (const TaskData& data : tasks) {
    readme << fmt::format("  - {}: {} configurations, train {}, test {}\n", data.plan->name,
                          data.count, fmt::join(data.plan->train, " "),
                          fmt::join(data.plan->test, " "));
  }
  readme << "- Models learned on the training demonstrations (`models/`); N_p as in Table I:\n\n"
         << models << "\n"
         << "- **Table I** (task error): each demonstration d replayed by the recorded operator "
            "while the remote scene is in configuration c (the scene and link of c's own "
            "demonstration: no delay), switched to the mode at the start, through the full "
            "simulation (delay line, assistance engine, tracker, physics); the remote "
            "end-effector path is compared with the demonstration recorded for c. Direct "
            "control's error is the spread between the demonstrations.\n"
         << Table2Protocol(plan)
         << fmt::format(
                "Intervals are 95 %: bootstrap (B = 2000, resampling seed {}, `--resampling-seed`) "
                "for means (BCa), medians (percentile) and each mode's ratio to DC (paired BCa "
                "over the trials of equal {} in which both succeeded), Wilson "
                "score intervals for success rates; the paired time differences also get a "
                "two-sided Wilcoxon signed-rank p-value.\n\n",
                r.resampling_seed,
                plan.table2.population.enabled ? "operator and initial condition"
                                               : "initial condition")
         << "The paper's numbers are from a person on a real Baxter; compare through the ratios to "
            "DC on the same protocol. Its \"cm\" are mean squared errors: ours are in cm², "
            "stated per table. Where an ordering of the paper does not appear here, "
            "`docs/RESULTS.md` in the source tree says why, with the measurements.\n\n"
         << "## Table I\n\n"
         << t1md << "## Table II\n\n"
         << t2md << "## Plots\n\n";
  for (const std::string& p : plots) readme << "![" << p << "](plots/" << p << ")\n\n";
  if (plan.videos) {
    readme << "## Videos\n\n";
    for (const TaskData& data : tasks) {
      for (const std::string& mode : plan.modes) {
        const std::string v = fmt::format("videos/{}_{}.mp4", data.plan->name, mode);
        if (fs::exists(r.out_dir / v)) readme << "- [" << v << "](" << v << ")\n";
      }
    }
    readme << "\n";
  }
  readme << "Every trial's folder (config, trajectory, events, metrics) is under `trials/`; "
            "`teleassist trial trials/<table>/configs/<ID>.yaml` reruns one.\n";
  core::WriteFileAtomically(r.out_dir / "README.md", readme.str());
}

}  // namespace

void WriteReport(const ReproduceOptions& plan, const std::vector<TaskData>& tasks,
                 const std::vector<OfflineTable>& offline, const std::string& offline_note,
                 const RunOptions& r, const Summary& summary, const std::vector<TaskData>& real) {
  std::ostringstream t1md, t1csv, t1pairs, t2md, t2csv, t2phases, models;
  t2phases << "task,family,model,mode,phase,n,mean_s,mean_lo_s,mean_hi_s\n";
  t1pairs << "task,model,mode,set,configuration,demonstration,error_cm2,success,vf_phase_back\n";
  t1csv << Table1CsvHeader();
  t2csv << "task,family,model,mode,trials,successes,success_lo,success_hi,time_n,time_mean_s,"
           "time_mean_lo_s,time_mean_hi_s,time_median_s,time_median_lo_s,time_median_hi_s,"
           "time_std_s,ratio_to_dc,ratio_lo,ratio_hi,pairs,pairs_both_succeeded,"
           "pairs_only_mode_failed,pairs_only_dc_failed,pairs_both_failed,wilcoxon_p,"
           "wilcoxon_exact,paper_time_s,paper_ratio_to_dc,corrections_mean,corrections_lo,"
           "corrections_hi,failed_attempts_mean,gave_up\n";
  models << "| task | model | K | frames | N_p | N_p (phase model) | log-likelihood | EM "
            "iterations | unused states |\n|---|---|---|---|---|---|---|---|---|\n";
  int missing1 = 0, missing2 = 0;
  std::vector<Table1Cells> t1cells;
  std::vector<Table2Cells> t2cells;
  for (const TaskData& data : tasks) {
    const ErrorMap errors = Table1Errors(data, &missing1, &t1pairs);
    t1cells.push_back(Table1Section(data.plan->name, MetricName(data.plan->task), data.plan->name,
                                    data.models, plan.modes, errors, "simulation",
                                    r.resampling_seed, t1md, t1csv));
    t2cells.push_back(Table2(plan, data, r.resampling_seed, t2md, t2csv, &missing2));
    t2md << Table2Phases(plan, data, r.resampling_seed, t2phases);
    for (const LearnedModel& m : data.models) {
      models << fmt::format("| {} | {} | {} | {} | {} | {} | {:.1f} | {} | {} |\n", data.plan->name,
                            m.variant.name, m.variant.states, m.frames, m.parameters,
                            m.phase_parameters, m.log_likelihood, m.iterations, m.unused_states);
    }
  }
  for (const TaskData& data : real) {
    const ErrorMap errors = Table1Errors(data, &missing1, &t1pairs);
    Table1Section("valve, real Baxter recordings, simulation at the recordings' placement",
                  MetricName(data.plan->task) +
                      " — each real recording d replayed by the recorded operator (gripper "
                      "derived from the path, both arms in the path's posture) with the valve "
                      "where the recordings had it, at configuration c's frame-1 angle",
                  "valve", data.models, plan.modes, errors, "simulation_real", r.resampling_seed,
                  t1md, t1csv);
  }
  std::ostringstream offmd, segments;
  segments << "table,model,mode,segment,pairs,mse_mean_cm2,ratio_to_dc,ratio_lo,ratio_hi\n";
  for (const OfflineTable& t : offline) {
    const bool on_real = t.name.find("real") != std::string::npos;
    const std::string table = on_real ? "offline_real" : "offline";
    Table1Section(t.name,
                  MetricName(t.task) +
                      " — the model's output alone (dc: the demonstration "
                      "itself; sc: GMR on every sample; ac: the plan from the "
                      "first sample; vfc: GMR on the phase of normalised time)",
                  t.task == teleop::TaskKind::kTarget ? "target" : "valve", t.models, plan.modes,
                  t.errors, table, r.resampling_seed, offmd, t1csv);
    if (t.task == teleop::TaskKind::kValve) {
      Table1Segments(t.name, table, t.models, plan.modes, t.errors, r.resampling_seed, offmd,
                     segments);
    }
  }
  if (!offline_note.empty()) offmd << offline_note << "\n\n";
  t1md << "## Offline (model output only)\n\n" << offmd.str();
  core::WriteFileAtomically(r.out_dir / "table1.md", t1md.str());
  core::WriteFileAtomically(r.out_dir / "table1.csv", t1csv.str());
  core::WriteFileAtomically(r.out_dir / "table1_pairs.csv", t1pairs.str());
  core::WriteFileAtomically(r.out_dir / "table1_segments.csv", segments.str());
  core::WriteFileAtomically(r.out_dir / "table2.md", t2md.str());
  core::WriteFileAtomically(r.out_dir / "table2.csv", t2csv.str());
  core::WriteFileAtomically(r.out_dir / "table2_phases.csv", t2phases.str());
  core::WriteFileAtomically(r.out_dir / "models.md", models.str());
  const std::vector<std::string> plots =
      WritePlots(plan, tasks, t1cells, t2cells, r.out_dir / "plots");
  WriteReadme(plan, tasks, r, summary, missing1 + missing2, models.str(), t1md.str(), t2md.str(),
              plots);
}

}  // namespace teleassist::reproduce
