// The reproduce report's plots: Table I and II as bars with their 95 % intervals, the paired
// ratios to DC beside the paper's, one Table I pair's paths per mode, the learned model
// (report.hpp).
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "report.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/model_file.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// a tick step of 1, 2 or 5 × 10^k giving about 5 to 6 ticks over `range`
double NiceStep(double range) {
  const double raw = std::max(range, 1e-9) / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

// the paths' gnuplot script: two panels (x-y from above, x-z from the side), each scaled to its
// data with at most about 5 labelled x ticks, and one legend in a strip below both panels
std::string PathsScript(const std::string& stem, const std::string& title,
                        const std::vector<Eigen::MatrixX3d>& paths,
                        const std::vector<std::string>& titles) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1200,640 noenhanced\nset output '" << stem << ".png'\n"
     << "set multiplot layout 1,2 title " << GpString(title + " (axes scaled to the data)")
     << "\nset grid\nset bmargin at screen 0.27\nset tmargin at screen 0.9\n"
     << "set format x '%.2f'\nset format y '%.2f'\n";
  for (const auto& [x, y, label] : {std::tuple{0, 1, "y (m)"}, std::tuple{0, 2, "z (m)"}}) {
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (const Eigen::MatrixX3d& p : paths) {
      if (p.rows() == 0) continue;
      lo = lo.cwiseMin(Eigen::Vector2d(p.col(x).minCoeff(), p.col(y).minCoeff()));
      hi = hi.cwiseMax(Eigen::Vector2d(p.col(x).maxCoeff(), p.col(y).maxCoeff()));
    }
    const Eigen::Vector2d pad = 0.05 * (hi - lo).cwiseMax(1e-3);
    gp << fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\nset xtics {}\n", lo.x() - pad.x(),
                      hi.x() + pad.x(), lo.y() - pad.y(), hi.y() + pad.y(),
                      NiceStep(hi.x() - lo.x()))
       << "set xlabel 'x (m)'\nset ylabel '" << label << "'\n";
    // the legend once, centred in the strip below both panels
    if (y == 1)
      gp << "set key at screen 0.5, screen 0.03 center bottom vertical font ',10'\n";
    else
      gp << "unset key\n";
    gp << "plot ";
    for (std::size_t i = 0; i < titles.size(); ++i) {
      gp << (i ? ", " : "") << "'" << stem << ".dat' index " << i << " using " << x + 1 << ":"
         << y + 1 << " with lines lw " << (i < 2 ? 3 : 1.5) << (i == 1 ? " dt 2" : "") << " title "
         << GpString(titles[i]);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

// remote paths of one (c, d) pair per mode (first model variant) against demonstrations c and d,
// seen from above (x, y) and along the table (x, z)
std::string PathsPlot(const ReproduceOptions& plan, const TaskData& data, const fs::path& dir) {
  if (data.table1.empty()) return "";
  const int c = data.table1.front().c;
  int d = 0;
  for (const Job& j : data.table1) {
    if (j.c == c && j.d != c) {
      d = j.d;
      break;
    }
  }
  if (d == 0) d = data.table1.front().d;
  std::ostringstream dat;
  std::vector<Eigen::MatrixX3d> paths;
  std::vector<std::string> titles;
  const auto block = [&](const Eigen::MatrixX3d& p, const std::string& title) {
    for (Eigen::Index k = 0; k < p.rows(); ++k)
      dat << p(k, 0) << " " << p(k, 1) << " " << p(k, 2) << "\n";
    dat << "\n\n";
    paths.push_back(p);
    titles.push_back(title);
  };
  block(ReadPositions(data.demo_files[static_cast<std::size_t>(c - 1)]),
        fmt::format("demonstration {} (configuration {}: the goal)", c, c));
  block(ReadPositions(data.demo_files[static_cast<std::size_t>(d - 1)]),
        fmt::format("demonstration {} (the operator's input)", d));
  const std::string first_model = data.models.empty() ? "-" : data.models.front().variant.name;
  for (const std::string& mode : plan.modes) {
    for (const Job& j : data.table1) {
      if (j.c != c || j.d != d || j.mode != mode || (mode != "dc" && j.model != first_model))
        continue;
      if (fs::exists(j.dir / "demonstration.csv"))
        block(ReadPositions(j.dir / "demonstration.csv"), "remote, " + mode);
    }
  }
  const std::string stem = "paths_" + data.plan->name;
  core::WriteFileAtomically(dir / (stem + ".dat"), dat.str());
  core::WriteFileAtomically(
      dir / (stem + ".gp"),
      PathsScript(stem,
                  fmt::format("{}: demonstration {} replayed in configuration {} (Table I)",
                              data.plan->name, d, c),
                  paths, titles));
  return stem;
}

// one bar's value and interval for a data file: NaN without a value (no bar), the value for both
// ends without an interval (a bar without an error bar)
std::string BarColumns(const stats::Estimate& e) {
  const bool bar = e.ci.defined();
  return core::FormatNumber(e.value) + " " + core::FormatNumber(bar ? e.ci.lo : e.value) + " " +
         core::FormatNumber(bar ? e.ci.hi : e.value);
}

struct Bar {
  std::string label;
  stats::Estimate first, second;  ///< second: NaN for a single series
};

// bars per mode with their 95 % intervals as error bars; `reference` draws a dashed line there
std::string BarsPlot(const std::string& stem, const std::string& title, const std::string& ylabel,
                     const std::vector<Bar>& rows, const std::string& first,
                     const std::string& second, const fs::path& dir, double reference = NAN) {
  std::ostringstream dat;
  for (const Bar& b : rows)
    dat << GpString(b.label) << " " << BarColumns(b.first) << " " << BarColumns(b.second) << "\n";
  core::WriteFileAtomically(dir / (stem + ".dat"), dat.str());
  // only the series with a value (the quick plan has no training pairs in Table I)
  const auto any = [&rows](bool second_series) {
    return std::any_of(rows.begin(), rows.end(), [&](const Bar& b) {
      return !std::isnan(second_series ? b.second.value : b.first.value);
    });
  };
  std::vector<std::string> series;
  if (any(false)) series.push_back("using 2:3:4:xtic(1) title " + GpString(first));
  if (!second.empty() && any(true))
    series.push_back(std::string(series.empty() ? "using 5:6:7:xtic(1)" : "'' using 5:6:7") +
                     " title " + GpString(second));
  if (series.empty()) return "";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,500 noenhanced\nset output '" << stem << ".png'\n"
     << "set title " << GpString(title) << "\nset ylabel " << GpString(ylabel)
     << "\nset grid ytics\n"
     << "set style data histograms\nset style histogram errorbars gap 2 lw 1\n"
     << "set style fill solid 0.6 border -1\nset yrange [0:*]\nset key outside right top\n"
     << "set xtics rotate by -30\n"
     << "plot '" << stem << ".dat' " << series[0];
  if (series.size() > 1) gp << ", " << series[1];
  if (!std::isnan(reference))
    gp << ", " << reference << " with lines dt 2 lc rgb '#555555' title 'direct control (1)'";
  gp << "\n";
  core::WriteFileAtomically(dir / (stem + ".gp"), gp.str());
  return stem;
}

bool RunGnuplot(const fs::path& dir, const std::string& stem) {
  const std::string command =
      "cd " + Quote(dir.string()) + " && gnuplot " + Quote(stem + ".gp") + " >> gnuplot.log 2>&1";
  return std::system(command.c_str()) == 0;
}

// The paper's Fig. 3–4: the training demonstrations and the learned states as 1σ ellipses, seen
// from above (x, y): the input (global pose) and the output in each task frame
std::string ModelPlot(const TaskData& data, const fs::path& dir) {
  if (data.models.empty()) return "";
  const LearnedModel& learned = data.models.front();
  const hsmm::TpHsmm m = hsmm::LoadModel(learned.model);
  std::vector<fs::path> files;
  for (int i : data.plan->train) files.push_back(data.demo_files[static_cast<std::size_t>(i - 1)]);
  const std::vector<hsmm::Demonstration> demos =
      hsmm::LoadDemonstrations(files, data.dir / "frames.csv");
  std::ostringstream dat;
  const auto ellipses = [&](int offset, int frame) {
    for (int i = 0; i < m.num_states; ++i) {
      const Eigen::Vector2d mu =
          m.mu[static_cast<std::size_t>(frame)][static_cast<std::size_t>(i)].segment<2>(offset);
      const Eigen::Matrix2d C =
          m.sigma[static_cast<std::size_t>(frame)][static_cast<std::size_t>(i)].block<2, 2>(offset,
                                                                                            offset);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
      const Eigen::Matrix2d L =
          eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
      for (int k = 0; k <= 48; ++k) {
        const double a = 2.0 * 3.141592653589793 * k / 48.0;
        const Eigen::Vector2d p = mu + L * Eigen::Vector2d(std::cos(a), std::sin(a));
        dat << p.x() << " " << p.y() << "\n";
      }
      dat << "\n";
    }
    dat << "\n";
  };
  // panel 0: the input (global); panel 1 + j: the output in frame j
  std::vector<std::string> titles = {"input: global pose"};
  for (const hsmm::Demonstration& d : demos) {
    for (Eigen::Index k = 0; k < d.pose.rows(); ++k)
      dat << d.pose(k, 0) << " " << d.pose(k, 1) << "\n";
    dat << "\n";
  }
  dat << "\n";
  ellipses(0, 0);
  for (int j = 0; j < m.num_frames; ++j) {
    titles.push_back(fmt::format("output in frame {}", j + 1));
    for (const hsmm::Demonstration& d : demos) {
      const core::Pose& F = d.frames[static_cast<std::size_t>(j)];
      const Eigen::Matrix3d R = core::QuatToRotation(F.q);
      for (Eigen::Index k = 0; k < d.pose.rows(); ++k) {
        const Eigen::Vector3d local = R.transpose() * (d.pose.row(k).head<3>().transpose() - F.p);
        dat << local.x() << " " << local.y() << "\n";
      }
      dat << "\n";
    }
    dat << "\n";
    ellipses(m.input_dim, j);
  }
  const std::string stem = "model_" + data.plan->name;
  core::WriteFileAtomically(dir / (stem + ".dat"), dat.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << 450 * titles.size() << ",480 noenhanced\nset output '"
     << stem << ".png'\nset multiplot layout 1," << titles.size() << " title "
     << GpString(fmt::format("{}: {} training demonstrations and the {} states of model '{}' "
                             "(1 sigma, x-y)",
                             data.plan->name, demos.size(), m.num_states, learned.variant.name))
     << "\nset grid\nset size ratio -1\nunset key\nset xtics rotate by -45\n";
  for (std::size_t p = 0; p < titles.size(); ++p) {
    gp << "set title " << GpString(titles[p]) << "\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n"
       << "plot '" << stem << ".dat' index " << 2 * p << " with lines lc rgb '#999999', '" << stem
       << ".dat' index " << 2 * p + 1 << " with lines lw 2 lc rgb '#cc3311'\n";
  }
  gp << "unset multiplot\n";
  core::WriteFileAtomically(dir / (stem + ".gp"), gp.str());
  return stem;
}

std::string TaskLabel(const std::string& mode, const std::string& model) {
  return mode == "dc" ? std::string("dc") : mode + " " + model;
}

}  // namespace

// a gnuplot string literal (double quotes: titles may hold apostrophes; noenhanced terminals)
std::string GpString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::vector<std::string> WritePlots(const ReproduceOptions& plan,
                                    const std::vector<TaskData>& tasks,
                                    const std::vector<Table1Cells>& table1,
                                    const std::vector<Table2Cells>& table2, const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<std::string> stems;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const TaskData& data = tasks[t];
    std::vector<Bar> t1, t2, ratios;
    for (const std::string& mode : plan.modes) {
      for (const LearnedModel& m : data.models) {
        const std::string model = mode == "dc" ? "-" : m.variant.name;
        const auto error = [&](bool test) {
          const auto it = table1[t].find({model, mode, test});
          return it == table1[t].end() ? stats::Estimate{} : it->second.error.mean;
        };
        t1.push_back({TaskLabel(mode, m.variant.name), error(false), error(true)});
        // one bar per operators' family (the label names it when there are families)
        for (const std::string& family : Table2Families(data)) {
          const std::string label = family == "-" ? TaskLabel(mode, m.variant.name)
                                                  : TaskLabel(mode, m.variant.name) + " " + family;
          const auto cell = table2[t].find({family, model, mode});
          if (cell == table2[t].end()) continue;
          t2.push_back({label, cell->second.time.mean, {}});
          if (cell->second.compared) {
            ratios.push_back(
                {label, cell->second.vs_dc.ratio, {PaperTable2(data.plan->name, mode, true), {}}});
          }
        }
        if (mode == "dc") break;
      }
    }
    const auto add = [&stems](const std::string& stem) {
      if (!stem.empty()) stems.push_back(stem);
    };
    add(BarsPlot("table1_" + data.plan->name,
                 data.plan->name + ": Table I error, mean and 95 % BCa interval",
                 data.plan->task == teleop::TaskKind::kTarget ? "squared end-point error (cm²)"
                                                              : "mean squared path error (cm²)",
                 t1, "train", "test", dir));
    add(BarsPlot("table2_" + data.plan->name,
                 fmt::format("{}: Table II completion time, {} s delay", data.plan->name,
                             plan.table2.delay_s),
                 "completion time (s), successful trials: mean, 95 % BCa interval", t2, "time", "",
                 dir));
    if (!ratios.empty()) {
      add(BarsPlot("table2_ratio_" + data.plan->name,
                   fmt::format("{}: Table II time / direct control's, {} s delay", data.plan->name,
                               plan.table2.delay_s),
                   "ratio of mean times over paired trials, 95 % BCa interval", ratios,
                   "simulation (paired)", "paper", dir, 1.0));
    }
    add(PathsPlot(plan, data, dir));
    add(ModelPlot(data, dir));
  }
  std::vector<std::string> written;
  for (const std::string& stem : stems) {
    if (RunGnuplot(dir, stem))
      written.push_back(stem + ".png");
    else
      std::fprintf(stderr, "reproduce: warning: gnuplot failed on %s (see %s)\n",
                   (dir / (stem + ".gp")).c_str(), (dir / "gnuplot.log").c_str());
  }
  return written;
}

}  // namespace teleassist::reproduce
