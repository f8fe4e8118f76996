// `teleassist report`: merges a sweep folder's trial metrics into summary.csv, cells.csv and
// summary.md with the cells' statistics (module stats), and plots (report_plots.cpp).
#include "teleassist/sweep/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "report_internal.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sweep/runner.hpp"
#include "teleassist/sweep/sweep.hpp"

namespace teleassist::sweep {
namespace report_detail {

std::string Num(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

std::string WithInterval(const stats::Estimate& e, double scale, int digits, int n) {
  if (std::isnan(e.value)) return "–";
  std::string s = Num(e.value * scale, digits);
  if (e.ci.defined()) {
    s += " [" + Num(e.ci.lo * scale, digits) + ", " + Num(e.ci.hi * scale, digits) + "]";
    if (n >= 0 && n < stats::kFewObservations) s += " †";
  }
  return s;
}

bool IsNumber(const std::string& text, double* value) { return core::ParseNumber(text, value); }

}  // namespace report_detail

namespace {

namespace fs = std::filesystem;
using report_detail::Cell;
using report_detail::Layout;
using report_detail::Num;
using report_detail::Row;
using report_detail::WithInterval;

constexpr double kConfidence = 0.95;

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// a number for a CSV field: empty when undefined
std::string Field(double v) { return std::isnan(v) ? std::string() : core::FormatNumber(v); }

std::string PValue(const stats::WilcoxonResult& w) {
  const std::string p = w.p_value >= 0.001 ? Num(w.p_value, 3) : fmt::format("{:.1e}", w.p_value);
  return p + (w.exact ? " (exact)" : "");
}

// the statistics need a time for every success: a metrics file without one is bad data
void CheckOutcome(const fs::path& file, const Row& row) {
  const double t = row.metrics.at("completion_time_s");
  if (row.metrics.at("success") == 1.0 && !(std::isfinite(t) && t > 0.0)) {
    throw core::FileFormatError(
        file.string(), "completion_time_s",
        "a successful trial needs a positive completion time, got " + core::FormatNumber(t));
  }
}

std::vector<Row> ReadRows(const fs::path& dir, const Manifest& manifest, ReportSummary* summary) {
  std::vector<Row> rows;
  for (const ManifestEntry& e : manifest.trials) {
    if (!TrialComplete(dir, e.id)) {
      summary->missing.push_back(e.id);
      continue;
    }
    const fs::path file = dir / e.id / "metrics.json";
    Row row;
    row.entry = &e;
    try {
      const nlohmann::json j = nlohmann::json::parse(core::ReadFile(file));
      for (const std::string& m : ReportMetrics()) {
        double v = NAN;
        if (j.contains(m)) {
          const nlohmann::json& x = j.at(m);
          if (!x.is_boolean() && !x.is_number()) {
            throw core::FileFormatError(file.string(), "/" + m,
                                        std::string("expected a number, got ") + x.type_name());
          }
          v = x.is_boolean() ? (x.get<bool>() ? 1.0 : 0.0) : x.get<double>();
        }
        row.metrics[m] = v;
      }
    } catch (const nlohmann::json::exception& ex) {
      throw core::FileFormatError(file.string(), "",
                                  std::string("not a metrics file: ") + ex.what());
    }
    CheckOutcome(file, row);
    rows.push_back(std::move(row));
  }
  return rows;
}

// the grouping keys: every swept key but seed, the random keys and the replicate keys; a key
// swept together with an earlier one ('a+b' in the sweep file) is the same axis
Layout MakeLayout(const Manifest& manifest, const ReportOptions& options) {
  Layout layout;
  for (std::size_t k = 0; k < manifest.keys.size(); ++k) {
    const std::string& key = manifest.keys[k];
    const auto listed = [&key](const std::vector<std::string>& list) {
      return std::find(list.begin(), list.end(), key) != list.end();
    };
    if (key == "seed" || listed(manifest.random_keys) || listed(options.replicate_keys)) continue;
    bool alias = false;
    for (const std::size_t g : layout.group_keys) {
      bool same = true;
      for (const ManifestEntry& e : manifest.trials)
        same = same && e.varied[k].value == e.varied[g].value;
      if (same && !manifest.trials.empty()) {
        layout.aliases[g] += " = " + key;
        alias = true;
        break;
      }
    }
    if (alias) continue;
    if (key == report_detail::kModeKey) layout.mode = static_cast<int>(layout.group_keys.size());
    layout.group_keys.push_back(k);
  }
  return layout;
}

std::vector<Cell> MakeCells(const Layout& layout, std::vector<Row>* rows) {
  std::vector<Cell> cells;
  std::map<std::vector<std::string>, std::size_t> cell_of;
  for (Row& r : *rows) {
    std::vector<std::string> values;
    for (const std::size_t k : layout.group_keys) values.push_back(r.entry->varied[k].value);
    const auto [it, fresh] = cell_of.emplace(values, cells.size());
    if (fresh) cells.push_back(Cell{values, {}, {}, {}, {}, {}, false, {}});
    r.cell = static_cast<int>(it->second);
    cells[it->second].rows.push_back(&r);
  }
  return cells;
}

// the cell's name in seeds: its grouping keys and values, independent of the cells' order
std::string CellLabel(const Manifest& manifest, const Layout& layout, const Cell& cell) {
  std::string label;
  for (std::size_t g = 0; g < layout.group_keys.size(); ++g)
    label += manifest.keys[layout.group_keys[g]] + "=" + cell.values[g] + ";";
  return label;
}

void CellStatistics(const Manifest& manifest, const Layout& layout, const ReportOptions& options,
                    std::vector<Cell>* cells) {
  for (Cell& c : *cells) {
    std::vector<double> ct, err, rmse;
    int successes = 0;
    for (const Row* r : c.rows) {
      if (r->metrics.at("success") == 1.0) {
        ++successes;
        ct.push_back(r->metrics.at("completion_time_s"));
      }
      if (std::isfinite(r->metrics.at("end_error_m"))) err.push_back(r->metrics.at("end_error_m"));
      if (r->metrics.at("trajectory_rmse_m") >= 0)
        rmse.push_back(r->metrics.at("trajectory_rmse_m"));
    }
    c.success = stats::Wilson(successes, static_cast<int>(c.rows.size()), kConfidence);
    const std::string label = CellLabel(manifest, layout, c);
    stats::BootstrapOptions o;
    o.resamples = options.resamples;
    o.confidence = kConfidence;
    o.seed = stats::SeedFor(options.resampling_seed, label + "completion_time_s");
    c.completion = stats::Summarize(ct, o);
    o.seed = stats::SeedFor(options.resampling_seed, label + "end_error_m");
    c.end_error = stats::Summarize(err, o);
    o.seed = stats::SeedFor(options.resampling_seed, label + "trajectory_rmse_m");
    c.rmse = stats::Summarize(rmse, o);
  }
}

// each trial of a mode other than dc with the dc trial of equal other swept values (seed and
// random keys included); each such cell compared with direct control over its pairs
int PairWithDc(const Manifest& manifest, const Layout& layout, const ReportOptions& options,
               std::vector<Row>* rows, std::vector<Cell>* cells) {
  if (layout.mode < 0) return 0;
  const std::size_t mode_key = layout.group_keys[static_cast<std::size_t>(layout.mode)];
  const auto others = [&](const Row& r) {
    std::vector<std::string> v;
    for (std::size_t k = 0; k < manifest.keys.size(); ++k) {
      if (k != mode_key) v.push_back(r.entry->varied[k].value);
    }
    return v;
  };
  std::map<std::vector<std::string>, const Row*> dc;
  for (const Row& r : *rows) {
    if (r.entry->varied[mode_key].value == "dc") dc.emplace(others(r), &r);
  }
  if (dc.empty()) return 0;
  for (Row& r : *rows) {
    if (r.entry->varied[mode_key].value == "dc") continue;
    const auto it = dc.find(others(r));
    if (it != dc.end()) r.dc = it->second;
  }
  int compared = 0;
  for (Cell& c : *cells) {
    std::vector<stats::PairedTrial> pairs;
    for (const Row* r : c.rows) {
      if (!r->dc) continue;
      pairs.push_back({r->metrics.at("success") == 1.0, r->metrics.at("completion_time_s"),
                       r->dc->metrics.at("success") == 1.0,
                       r->dc->metrics.at("completion_time_s")});
    }
    if (pairs.empty()) continue;
    stats::BootstrapOptions o;
    o.resamples = options.resamples;
    o.confidence = kConfidence;
    o.seed = stats::SeedFor(options.resampling_seed,
                            CellLabel(manifest, layout, c) + "time_ratio_to_dc");
    c.vs_dc = stats::ComparePaired(pairs, o);
    c.compared = true;
    ++compared;
  }
  return compared;
}

// a trial's time over its direct-control partner's, when both succeeded
double RatioToDc(const Row& r) {
  if (!r.dc || r.metrics.at("success") != 1.0 || r.dc->metrics.at("success") != 1.0) return NAN;
  return r.metrics.at("completion_time_s") / r.dc->metrics.at("completion_time_s");
}

void WriteSummaryCsv(const fs::path& dir, const Manifest& manifest, const std::vector<Row>& rows) {
  std::ostringstream csv;
  csv << "index,id";
  for (const std::string& k : manifest.keys) csv << ',' << CsvField(k);
  for (const std::string& m : ReportMetrics()) csv << ',' << m;
  csv << ",cell,dc_id,time_ratio_to_dc\n";
  for (const Row& r : rows) {
    csv << r.entry->index << ',' << r.entry->id;
    for (const KeyValue& kv : r.entry->varied) csv << ',' << CsvField(kv.value);
    for (const std::string& m : ReportMetrics()) csv << ',' << core::FormatNumber(r.metrics.at(m));
    csv << ',' << r.cell << ',' << (r.dc ? r.dc->entry->id : "") << ',' << Field(RatioToDc(r))
        << '\n';
  }
  core::WriteFileAtomically(dir / "summary.csv", csv.str());
}

std::string SummaryColumns(const std::string& prefix, const std::string& unit) {
  std::string columns = "," + prefix + "_n";
  for (const char* part :
       {"_mean", "_mean_lo", "_mean_hi", "_median", "_median_lo", "_median_hi", "_std"})
    columns.append(",").append(prefix).append(part).append(unit);
  return columns;
}

std::string SummaryFields(const stats::SampleSummary& s) {
  std::ostringstream out;
  out << ',' << s.n;
  for (const double v : {s.mean.value, s.mean.ci.lo, s.mean.ci.hi, s.median.value, s.median.ci.lo,
                         s.median.ci.hi, s.std})
    out << ',' << Field(v);
  return out.str();
}

void WriteCellsCsv(const fs::path& dir, const Manifest& manifest, const Layout& layout,
                   const std::vector<Cell>& cells) {
  std::ostringstream csv;
  csv << "cell";
  for (const std::size_t k : layout.group_keys) csv << ',' << CsvField(manifest.keys[k]);
  csv << ",trials,successes,success_rate,success_lo,success_hi" << SummaryColumns("time", "_s")
      << SummaryColumns("end_error", "_m") << SummaryColumns("trajectory_rmse", "_m")
      << ",pairs,pairs_both_succeeded,pairs_only_mode_failed,pairs_only_dc_failed,"
         "pairs_both_failed,time_ratio_to_dc,time_ratio_lo,time_ratio_hi,wilcoxon_n,"
         "wilcoxon_t_plus,wilcoxon_p,wilcoxon_exact\n";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell& c = cells[i];
    csv << i;
    for (const std::string& v : c.values) csv << ',' << CsvField(v);
    csv << ',' << c.success.n << ',' << c.success.successes << ',' << Field(c.success.rate) << ','
        << Field(c.success.lo) << ',' << Field(c.success.hi) << SummaryFields(c.completion)
        << SummaryFields(c.end_error) << SummaryFields(c.rmse);
    if (c.compared) {
      const stats::PairedComparison& p = c.vs_dc;
      csv << ',' << p.pairs << ',' << p.both_succeeded << ',' << p.only_a_failed << ','
          << p.only_b_failed << ',' << p.both_failed << ',' << Field(p.ratio.value) << ','
          << Field(p.ratio.ci.lo) << ',' << Field(p.ratio.ci.hi) << ',' << p.wilcoxon.n << ','
          << Field(p.wilcoxon.t_plus) << ',' << Field(p.wilcoxon.p_value) << ','
          << (p.wilcoxon.exact ? 1 : 0);
    } else {
      csv << ",,,,,,,,,,,,";
    }
    csv << '\n';
  }
  core::WriteFileAtomically(dir / "cells.csv", csv.str());
}

std::string KeyHeader(const Manifest& manifest, const Layout& layout) {
  std::string h;
  for (const std::size_t k : layout.group_keys) {
    const auto alias = layout.aliases.find(k);
    h += "| " + manifest.keys[k] + (alias == layout.aliases.end() ? "" : alias->second) + " ";
  }
  return h;
}

std::string Rule(std::size_t columns) {
  std::string r;
  for (std::size_t i = 0; i < columns; ++i) r += "|---";
  return r + "|\n";
}

void CellTables(const Manifest& manifest, const Layout& layout, const std::vector<Cell>& cells,
                std::ostream& md) {
  md << "## Cells\n\n"
     << KeyHeader(manifest, layout)
     << "| n | success | success rate [95 % CI] | time mean [95 % CI] (s) | time median [95 % CI] "
        "(s) | end error mean [95 % CI] (mm) | trajectory RMSE mean [95 % CI] (mm) |\n"
     << Rule(layout.group_keys.size() + 7);
  for (const Cell& c : cells) {
    for (const std::string& v : c.values) md << "| " << v << " ";
    md << "| " << c.rows.size() << " | " << c.success.successes << "/" << c.rows.size() << " | "
       << WithInterval({c.success.rate, {c.success.lo, c.success.hi}}, 1.0, 2) << " | "
       << WithInterval(c.completion.mean, 1.0, 2, c.completion.n) << " | "
       << WithInterval(c.completion.median, 1.0, 2, c.completion.n) << " | "
       << WithInterval(c.end_error.mean, 1e3, 1, c.end_error.n) << " | "
       << WithInterval(c.rmse.mean, 1e3, 1, c.rmse.n) << " |\n";
  }
  if (std::none_of(cells.begin(), cells.end(), [](const Cell& c) { return c.compared; })) return;
  md << "\n## Paired with direct control\n\n"
     << "Each trial of a mode other than dc against the dc trial with the same value of every "
        "other swept key (seed included). Time ratio: the mode's mean completion time over dc's, "
        "over the pairs in which both succeeded, with a 95 % BCa interval from resampling pairs; "
        "p: two-sided Wilcoxon signed-rank test of the time differences over the same pairs "
        "(Pratt's zeros, mid-ranks; exact up to 50 pairs, else normal with continuity "
        "correction). Pairs in which a side failed are counted and left out of both.\n\n"
     << KeyHeader(manifest, layout)
     << "| pairs | both succeeded | only mode failed | only dc failed | both failed | time ratio "
        "to dc [95 % CI] | Wilcoxon p |\n"
     << Rule(layout.group_keys.size() + 7);
  for (const Cell& c : cells) {
    if (!c.compared) continue;
    const stats::PairedComparison& p = c.vs_dc;
    for (const std::string& v : c.values) md << "| " << v << " ";
    md << "| " << p.pairs << " | " << p.both_succeeded << " | " << p.only_a_failed << " | "
       << p.only_b_failed << " | " << p.both_failed << " | "
       << WithInterval(p.ratio, 1.0, 2, p.both_succeeded) << " | "
       << (p.both_succeeded ? PValue(p.wilcoxon) : "–") << " |\n";
  }
}

void TrialTable(const Manifest& manifest, const std::vector<Row>& rows, std::ostream& md) {
  md << "\n## Trials\n\n| index | id ";
  for (const std::string& k : manifest.keys) md << "| " << k << " ";
  md << "| success | completion time (s) | end error (mm) | grasps |\n|---|---"
     << Rule(manifest.keys.size() + 4);
  for (const Row& r : rows) {
    md << "| " << r.entry->index << " | `" << r.entry->id << "` ";
    for (const KeyValue& kv : r.entry->varied) md << "| " << kv.value << " ";
    md << "| " << (r.metrics.at("success") == 1.0 ? "yes" : "no") << " | "
       << (r.metrics.at("success") == 1.0 ? Num(r.metrics.at("completion_time_s"), 2) : "–")
       << " | " << Num(1e3 * r.metrics.at("end_error_m"), 1) << " | "
       << Num(r.metrics.at("grasps"), 0) << " |\n";
  }
}

void WriteMarkdown(const fs::path& dir, const Manifest& manifest, const Layout& layout,
                   const std::vector<Row>& rows, const std::vector<Cell>& cells,
                   const std::vector<std::string>& plot_md, const ReportOptions& options,
                   const ReportSummary& summary) {
  std::ostringstream md;
  md << "# Sweep `" << manifest.name << "`\n\n"
     << summary.complete << " of " << summary.trials << " trials complete";
  if (!summary.missing.empty()) md << "; **" << summary.missing.size() << " missing**";
  md << ". A cell holds the trials with equal swept values other than the replicates (seed, "
        "random keys"
     << (options.replicate_keys.empty() ? "" : ", ");
  for (std::size_t i = 0; i < options.replicate_keys.size(); ++i)
    md << (i ? ", " : "") << "`" << options.replicate_keys[i] << "`";
  md << "). Success: successful / run, the rate with its 95 % Wilson score interval. Completion "
        "time over the cell's successful trials (s): mean with its 95 % BCa bootstrap interval, "
        "median with its 95 % percentile interval. End error: hand–handle (valve) or "
        "tip–target (target) distance at the end (mm); trajectory RMSE against the config's "
        "reference (mm), where set; both mean with a BCa interval. Bootstrap: B = "
     << options.resamples << " resamples, resampling seed " << options.resampling_seed
     << " (`--resampling-seed`), one stream per cell and statistic. † marks a bootstrap interval "
        "of fewer than "
     << stats::kFewObservations
     << " trials (pairs): resamples of so few take few values and the interval covers less than "
        "95 %; read it as the spread of the data.\n\n";
  CellTables(manifest, layout, cells, md);
  TrialTable(manifest, rows, md);
  if (!summary.missing.empty()) {
    md << "\nMissing trials:";
    for (const std::string& id : summary.missing) md << " `" << id << "`";
    md << "\n";
  }
  if (!plot_md.empty()) {
    md << "\n## Plots\n\n";
    for (const std::string& p : plot_md) md << p << "\n\n";
  }
  if (!summary.note.empty()) md << "\n" << summary.note << "\n";
  core::WriteFileAtomically(dir / "summary.md", md.str());
}

}  // namespace

const std::vector<std::string>& ReportMetrics() {
  static const std::vector<std::string> metrics = {"complete",
                                                   "success",
                                                   "completion_time_s",
                                                   "sim_time_s",
                                                   "end_error_m",
                                                   "final_valve_angle_rad",
                                                   "trajectory_rmse_m",
                                                   "max_torque_fraction",
                                                   "max_torque_step_fraction",
                                                   "grasps",
                                                   "mode_switches",
                                                   "fallback_ticks",
                                                   "operator_corrections",
                                                   "operator_failed_attempts"};
  return metrics;
}

ReportSummary WriteReport(const fs::path& dir, const ReportOptions& options) {
  const Manifest manifest = ReadManifest(dir);
  ReportSummary summary;
  summary.trials = static_cast<int>(manifest.trials.size());
  std::vector<Row> rows = ReadRows(dir, manifest, &summary);
  summary.complete = static_cast<int>(rows.size());
  if (!summary.missing.empty() && !options.allow_missing) {
    std::string list;
    for (std::size_t i = 0; i < summary.missing.size() && i < 20; ++i) {
      list += (i ? ", " : "") + summary.missing[i];
    }
    if (summary.missing.size() > 20) list += ", ...";
    throw core::MissingInputError(
        dir.string(), std::to_string(summary.missing.size()) + " of " +
                          std::to_string(summary.trials) + " trials missing (" + list +
                          "): run the sweep again with --resume (or its other shards), or report "
                          "with --allow-missing");
  }
  const Layout layout = MakeLayout(manifest, options);
  std::vector<Cell> cells = MakeCells(layout, &rows);
  CellStatistics(manifest, layout, options, &cells);
  summary.groups = static_cast<int>(cells.size());
  summary.comparisons = PairWithDc(manifest, layout, options, &rows, &cells);
  WriteSummaryCsv(dir, manifest, rows);
  WriteCellsCsv(dir, manifest, layout, cells);
  std::vector<std::string> plot_md;
  if (options.plots) {
    plot_md = report_detail::WritePlots(dir, manifest, layout, cells, kConfidence, &summary);
  }
  WriteMarkdown(dir, manifest, layout, rows, cells, plot_md, options, summary);
  return summary;
}

}  // namespace teleassist::sweep
