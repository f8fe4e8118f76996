// `teleassist report`: merges a sweep folder's trial metrics into summary.csv / summary.md and
// plots.
#include "teleassist/sweep/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sweep/runner.hpp"
#include "teleassist/sweep/sweep.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;

struct Row {
  const ManifestEntry* entry = nullptr;
  std::map<std::string, double> metrics;  ///< NaN when absent
};

struct Stats {
  int n = 0;
  double mean = NAN, std = NAN;
};

Stats Of(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (const double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0.0;
  for (const double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;  // sample std; 0 for a single trial
  return s;
}

std::string Num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

std::string PlusMinus(const Stats& s, double scale, int digits) {
  if (s.n == 0) return "–";
  return Num(s.mean * scale, digits) + " ± " + Num(s.std * scale, digits);
}

bool IsNumber(const std::string& text, double* value) {
  try {
    std::size_t used = 0;
    *value = std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

std::string FileSafe(const std::string& key) {
  std::string s = key;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

bool HaveGnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && ::access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// A group of trials with equal values of the grouping keys.
struct Group {
  std::vector<std::string> values;  ///< of the grouping keys
  std::vector<const Row*> rows;
  Stats completion, end_error, rmse;
  int successes = 0;
};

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
  std::vector<Row> rows;
  for (const ManifestEntry& e : manifest.trials) {
    if (!TrialComplete(dir, e.id)) {
      summary.missing.push_back(e.id);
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
    rows.push_back(std::move(row));
  }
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

  // summary.csv: one row per complete trial
  {
    std::ostringstream csv;
    csv << "index,id";
    for (const std::string& k : manifest.keys) csv << ',' << CsvField(k);
    for (const std::string& m : ReportMetrics()) csv << ',' << m;
    csv << '\n';
    for (const Row& r : rows) {
      csv << r.entry->index << ',' << r.entry->id;
      for (const KeyValue& kv : r.entry->varied) csv << ',' << CsvField(kv.value);
      for (const std::string& m : ReportMetrics())
        csv << ',' << core::FormatNumber(r.metrics.at(m));
      csv << '\n';
    }
    core::WriteFileAtomically(dir / "summary.csv", csv.str());
  }

  // groups: equal values of the swept keys other than seed and the random ones
  std::vector<std::size_t> group_keys;
  std::map<std::size_t, std::string> aliases;  // " = other.key" for keys swept together
  for (std::size_t k = 0; k < manifest.keys.size(); ++k) {
    const std::string& key = manifest.keys[k];
    const bool random = std::find(manifest.random_keys.begin(), manifest.random_keys.end(), key) !=
                        manifest.random_keys.end();
    if (key == "seed" || random) continue;
    // a key set together with an earlier one ('a+b' in the sweep file) is the same axis
    bool alias = false;
    for (const std::size_t g : group_keys) {
      bool same = true;
      for (const ManifestEntry& e : manifest.trials)
        same = same && e.varied[k].value == e.varied[g].value;
      if (same && !manifest.trials.empty()) {
        aliases[g] += " = " + key;
        alias = true;
        break;
      }
    }
    if (!alias) group_keys.push_back(k);
  }
  std::vector<Group> groups;
  std::map<std::vector<std::string>, std::size_t> group_of;
  for (const Row& r : rows) {
    std::vector<std::string> values;
    for (const std::size_t k : group_keys) values.push_back(r.entry->varied[k].value);
    const auto [it, fresh] = group_of.emplace(values, groups.size());
    if (fresh) groups.push_back(Group{values, {}, {}, {}, {}, 0});
    groups[it->second].rows.push_back(&r);
  }
  for (Group& g : groups) {
    std::vector<double> ct, err, rmse;
    for (const Row* r : g.rows) {
      if (r->metrics.at("success") == 1.0) {
        ++g.successes;
        ct.push_back(r->metrics.at("completion_time_s"));
      }
      if (std::isfinite(r->metrics.at("end_error_m"))) err.push_back(r->metrics.at("end_error_m"));
      if (r->metrics.at("trajectory_rmse_m") >= 0)
        rmse.push_back(r->metrics.at("trajectory_rmse_m"));
    }
    g.completion = Of(ct);
    g.end_error = Of(err);
    g.rmse = Of(rmse);
  }
  summary.groups = static_cast<int>(groups.size());

  // plots: per numeric grouping key X, one line per combination of the other grouping keys
  std::vector<std::string> plot_md;
  const bool gnuplot = options.plots && HaveGnuplot();
  if (options.plots && !gnuplot) summary.note = "gnuplot not found: no plots";
  for (std::size_t gx = 0; gnuplot && gx < group_keys.size(); ++gx) {
    const std::string& key = manifest.keys[group_keys[gx]];
    bool numeric = !groups.empty();
    for (const Group& g : groups) {
      double v;
      numeric = numeric && IsNumber(g.values[gx], &v);
    }
    if (!numeric) continue;
    std::vector<std::vector<std::string>> series_keys;
    std::map<std::vector<std::string>, std::vector<const Group*>> series;
    for (const Group& g : groups) {
      std::vector<std::string> other;
      for (std::size_t o = 0; o < group_keys.size(); ++o) {
        if (o != gx) other.push_back(manifest.keys[group_keys[o]] + "=" + g.values[o]);
      }
      if (!series.count(other)) series_keys.push_back(other);
      series[other].push_back(&g);
    }
    const fs::path plots = dir / "plots";
    std::error_code ec;
    fs::create_directories(plots, ec);
    const std::string stem = FileSafe(key);
    std::ostringstream dat;
    dat << "# " << key
        << " completion_mean_s completion_std_s end_error_mean_mm end_error_std_mm success_rate\n";
    for (const std::vector<std::string>& s : series_keys) {
      std::vector<const Group*> points = series[s];
      std::sort(points.begin(), points.end(), [gx](const Group* a, const Group* b) {
        return std::stod(a->values[gx]) < std::stod(b->values[gx]);
      });
      for (const Group* g : points) {
        dat << g->values[gx] << ' ' << core::FormatNumber(g->completion.mean) << ' '
            << core::FormatNumber(g->completion.std) << ' '
            << core::FormatNumber(1e3 * g->end_error.mean) << ' '
            << core::FormatNumber(1e3 * g->end_error.std) << ' '
            << core::FormatNumber(static_cast<double>(g->successes) /
                                  static_cast<double>(g->rows.size()))
            << '\n';
      }
      dat << "\n\n";
    }
    core::WriteFileAtomically(plots / (stem + ".dat"), dat.str());
    struct Plot {
      std::string name, ylabel, columns, style;
    };
    const std::vector<Plot> kinds = {
        {"completion_time", "completion time (s), mean ± std of successful trials", "1:2:3",
         "yerrorlines"},
        {"end_error", "end error (mm), mean ± std", "1:4:5", "yerrorlines"},
        {"success_rate", "success rate", "1:6", "linespoints"}};
    std::ostringstream gp;
    gp << "set terminal pngcairo size 800,500 noenhanced\nset key outside right\nset grid\n"
       << "set offsets graph 0.05, graph 0.05, 0, 0\n"
       << "set xlabel '" << key << aliases[group_keys[gx]] << "'\n";
    for (const Plot& p : kinds) {
      const std::string png = p.name + "_vs_" + stem + ".png";
      gp << "set output '" << png << "'\nset ylabel '" << p.ylabel << "'\n";
      if (p.name == "success_rate")
        gp << "set yrange [-0.05:1.05]\n"
           << "";
      gp << "plot ";
      for (std::size_t s = 0; s < series_keys.size(); ++s) {
        std::string title;
        for (const std::string& part : series_keys[s]) title += (title.empty() ? "" : ", ") + part;
        if (title.empty()) title = p.name;
        gp << (s ? ", " : "") << "'" << stem << ".dat' index " << s << " using " << p.columns
           << " with " << p.style << " title '" << title << "'";
      }
      gp << "\nset autoscale y\n";
      summary.plots.push_back(plots / png);
      plot_md.push_back("![" + p.name + " against " + key + "](plots/" + png + ")");
    }
    core::WriteFileAtomically(plots / (stem + ".gp"), gp.str());
    const std::string command = "cd " + Quote(plots.string()) + " && gnuplot " +
                                Quote(stem + ".gp") + " > gnuplot.log 2>&1";
    if (std::system(command.c_str()) != 0) {
      summary.note =
          "gnuplot failed on " + (plots / (stem + ".gp")).string() + " (see gnuplot.log)";
    }
  }

  // summary.md
  std::ostringstream md;
  md << "# Sweep `" << manifest.name << "`\n\n"
     << summary.complete << " of " << summary.trials << " trials complete";
  if (!summary.missing.empty()) md << "; **" << summary.missing.size() << " missing**";
  md << ". Completion time: mean ± sample std over a group's successful trials (s); end error: "
        "hand–handle (valve) or tip–target (target) distance at the end (mm); trajectory RMSE "
        "against the config's reference (mm), where set.\n\n## Groups\n\n";
  for (const std::size_t k : group_keys) md << "| " << manifest.keys[k] << aliases[k] << " ";
  md << "| n | success | completion time (s) | end error (mm) | trajectory RMSE (mm) |\n";
  for (std::size_t k = 0; k < group_keys.size(); ++k) md << "|---";
  md << "|---|---|---|---|---|\n";
  for (const Group& g : groups) {
    for (const std::string& v : g.values) md << "| " << v << " ";
    md << "| " << g.rows.size() << " | " << g.successes << "/" << g.rows.size() << " | "
       << PlusMinus(g.completion, 1.0, 2) << " | " << PlusMinus(g.end_error, 1e3, 1) << " | "
       << PlusMinus(g.rmse, 1e3, 1) << " |\n";
  }
  md << "\n## Trials\n\n| index | id ";
  for (const std::string& k : manifest.keys) md << "| " << k << " ";
  md << "| success | completion time (s) | end error (mm) | grasps |\n|---|---";
  for (std::size_t k = 0; k < manifest.keys.size(); ++k) md << "|---";
  md << "|---|---|---|---|\n";
  for (const Row& r : rows) {
    md << "| " << r.entry->index << " | `" << r.entry->id << "` ";
    for (const KeyValue& kv : r.entry->varied) md << "| " << kv.value << " ";
    md << "| " << (r.metrics.at("success") == 1.0 ? "yes" : "no") << " | "
       << (r.metrics.at("success") == 1.0 ? Num(r.metrics.at("completion_time_s"), 2) : "–")
       << " | " << Num(1e3 * r.metrics.at("end_error_m"), 1) << " | "
       << Num(r.metrics.at("grasps"), 0) << " |\n";
  }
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
  return summary;
}

}  // namespace teleassist::sweep
