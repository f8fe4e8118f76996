// `teleassist report`'s plots: per numeric grouping key, completion time, end error and success
// rate with their 95 % intervals as error bars, and in mode sweeps the paired time ratio to DC,
// through gnuplot (report_internal.hpp).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "report_internal.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"

namespace teleassist::sweep::report_detail {
namespace {

namespace fs = std::filesystem;

// a grouping value already found numeric (IsNumber), as its number
double Number(const std::string& text) {
  double v = 0.0;
  core::ParseNumber(text, &v);
  return v;
}

std::string FileSafe(const std::string& key) {
  std::string s = key;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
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

// a gnuplot string literal (double quotes, so labels and values may hold apostrophes)
std::string GpString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// value, low and high end for a data file: NaN (gnuplot skips the point) without a value, the
// value itself for both ends without an interval (a point without a bar)
std::string Point(double value, double lo, double hi, double scale) {
  const bool bar = !std::isnan(lo) && !std::isnan(hi);
  return core::FormatNumber(value * scale) + ' ' + core::FormatNumber((bar ? lo : value) * scale) +
         ' ' + core::FormatNumber((bar ? hi : value) * scale);
}

struct Series {
  std::string title;
  std::vector<const Cell*> points;  ///< sorted by X
};

// cells as lines against grouping key gx: one per combination of the other grouping keys
std::vector<Series> SeriesAgainst(const Manifest& manifest, const Layout& layout,
                                  const std::vector<Cell>& cells, std::size_t gx,
                                  bool compared_only) {
  std::vector<Series> series;
  std::map<std::vector<std::string>, std::size_t> index;
  for (const Cell& c : cells) {
    if (compared_only && !c.compared) continue;
    std::vector<std::string> other;
    std::string title;
    for (std::size_t o = 0; o < layout.group_keys.size(); ++o) {
      if (o == gx) continue;
      other.push_back(c.values[o]);
      title +=
          (title.empty() ? "" : ", ") + manifest.keys[layout.group_keys[o]] + "=" + c.values[o];
    }
    const auto [it, fresh] = index.emplace(other, series.size());
    if (fresh) series.push_back({title, {}});
    series[it->second].points.push_back(&c);
  }
  for (Series& s : series) {
    std::sort(s.points.begin(), s.points.end(), [gx](const Cell* a, const Cell* b) {
      return Number(a->values[gx]) < Number(b->values[gx]);
    });
  }
  return series;
}

// 1 % of the key's numeric range (0 for a single value)
double Dodge(const std::vector<Cell>& cells, std::size_t gx) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Cell& c : cells) {
    const double x = Number(c.values[gx]);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return hi > lo ? 0.01 * (hi - lo) : 0.0;
}

struct Plot {
  std::string name, ylabel, columns, style;  ///< columns after x, e.g. "2:3:4"
  bool ratio = false;  ///< from the ratio data file, with a reference line at 1
};

// the gnuplot script of one key's plots; series s of S is drawn shifted in x by
// (s − (S − 1)/2)·dodge so that equal values of several series stay apart
std::string Script(const std::string& stem, const std::string& xlabel, double dodge,
                   const std::vector<Plot>& plots, const std::vector<Series>& series,
                   const std::vector<Series>& ratio_series) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,500 noenhanced\nset key outside right top\nset grid\n"
     << "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
     << "set xlabel " << GpString(xlabel + (series.size() > 1 ? " (lines shifted apart)" : ""))
     << "\n";
  for (const Plot& p : plots) {
    const std::vector<Series>& lines = p.ratio ? ratio_series : series;
    gp << "set output '" << p.name << "_vs_" << stem << ".png'\nset ylabel " << GpString(p.ylabel)
       << "\n"
       << (p.name == "success_rate" ? "set yrange [-0.05:1.05]\n" : "") << "plot ";
    for (std::size_t s = 0; s < lines.size(); ++s) {
      const std::string title = lines[s].title.empty() ? p.name : lines[s].title;
      const double shift =
          (static_cast<double>(s) - 0.5 * static_cast<double>(lines.size() - 1)) * dodge;
      gp << (s ? ", " : "") << "'" << stem << (p.ratio ? "_ratio" : "") << ".dat' index " << s
         << " using ($1+(" << core::FormatNumber(shift) << ")):" << p.columns << " with " << p.style
         << " title " << GpString(title);
    }
    if (p.ratio) gp << ", 1 with lines dt 2 lc rgb '#555555' title 'dc (ratio 1)'";
    gp << "\nset autoscale y\n";
  }
  return gp.str();
}

}  // namespace

std::vector<std::string> WritePlots(const fs::path& dir, const Manifest& manifest,
                                    const Layout& layout, const std::vector<Cell>& cells,
                                    double confidence, ReportSummary* summary) {
  std::vector<std::string> md;
  if (!HaveGnuplot()) {
    summary->note = "gnuplot not found: no plots";
    return md;
  }
  const std::string level = Num(100.0 * confidence, 0) + " %";
  for (std::size_t gx = 0; gx < layout.group_keys.size(); ++gx) {
    const std::string& key = manifest.keys[layout.group_keys[gx]];
    bool numeric = !cells.empty();
    for (const Cell& c : cells) {
      double v;
      numeric = numeric && IsNumber(c.values[gx], &v);
    }
    if (!numeric) continue;
    const std::vector<Series> series = SeriesAgainst(manifest, layout, cells, gx, false);
    const std::vector<Series> ratio = SeriesAgainst(manifest, layout, cells, gx, true);
    const fs::path plots = dir / "plots";
    std::error_code ec;
    fs::create_directories(plots, ec);
    const std::string stem = FileSafe(key);
    std::ostringstream dat, ratio_dat;
    dat << "# " << key << " completion_mean_s lo hi end_error_mean_mm lo hi success_rate lo hi "
        << "(" << level << " intervals: BCa, BCa, Wilson)\n";
    for (const Series& s : series) {
      for (const Cell* c : s.points) {
        dat << c->values[gx] << ' '
            << Point(c->completion.mean.value, c->completion.mean.ci.lo, c->completion.mean.ci.hi,
                     1.0)
            << ' '
            << Point(c->end_error.mean.value, c->end_error.mean.ci.lo, c->end_error.mean.ci.hi, 1e3)
            << ' ' << Point(c->success.rate, c->success.lo, c->success.hi, 1.0) << '\n';
      }
      dat << "\n\n";
    }
    ratio_dat << "# " << key << " time_ratio_to_dc lo hi (" << level << " paired BCa)\n";
    for (const Series& s : ratio) {
      for (const Cell* c : s.points) {
        const stats::Estimate& r = c->vs_dc.ratio;
        ratio_dat << c->values[gx] << ' ' << Point(r.value, r.ci.lo, r.ci.hi, 1.0) << '\n';
      }
      ratio_dat << "\n\n";
    }
    core::WriteFileAtomically(plots / (stem + ".dat"), dat.str());
    std::vector<Plot> kinds = {
        {"completion_time", "completion time (s), mean of successful trials, " + level + " CI",
         "2:3:4", "yerrorlines"},
        {"end_error", "end error (mm), mean, " + level + " CI", "5:6:7", "yerrorlines"},
        {"success_rate", "success rate, " + level + " Wilson CI", "8:9:10", "yerrorlines"}};
    if (!ratio.empty() && static_cast<int>(gx) != layout.mode) {
      core::WriteFileAtomically(plots / (stem + "_ratio.dat"), ratio_dat.str());
      kinds.push_back({"time_ratio_to_dc",
                       "completion time / direct control's, paired, " + level + " CI", "2:3:4",
                       "yerrorlines", true});
    }
    const auto alias = layout.aliases.find(layout.group_keys[gx]);
    core::WriteFileAtomically(
        plots / (stem + ".gp"),
        Script(stem, key + (alias == layout.aliases.end() ? "" : alias->second), Dodge(cells, gx),
               kinds, series, ratio));
    for (const Plot& p : kinds) {
      const std::string png = p.name + "_vs_" + stem + ".png";
      summary->plots.push_back(plots / png);
      md.push_back("![" + p.name + " against " + key + "](plots/" + png + ")");
    }
    const std::string command = "cd " + Quote(plots.string()) + " && gnuplot " +
                                Quote(stem + ".gp") + " > gnuplot.log 2>&1";
    if (std::system(command.c_str()) != 0) {
      summary->note =
          "gnuplot failed on " + (plots / (stem + ".gp")).string() + " (see gnuplot.log)";
    }
  }
  return md;
}

}  // namespace teleassist::sweep::report_detail
