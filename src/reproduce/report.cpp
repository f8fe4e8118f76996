// The reproduce report: Table I and II from the trials' folders, beside the paper's figures, as
// Markdown and CSV; plots through gnuplot; README.md (report.hpp).
#include "report.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <tuple>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/model_file.hpp"
#include "teleassist/sweep/runner.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;
constexpr double kCm2 = 1e4;  // m² → cm²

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

std::string PaperRatio(const std::string& task, const std::string& mode, bool test) {
  const auto t = Paper().find(task);
  if (t == Paper().end()) return "";
  const auto m = t->second.error.find(mode), dc = t->second.error.find("dc");
  if (m == t->second.error.end()) return "";
  return fmt::format("{:.2f}",
                     test ? m->second.test / dc->second.test : m->second.train / dc->second.train);
}

std::string PaperTime(const std::string& task, const std::string& mode, bool ratio) {
  const auto t = Paper().find(task);
  if (t == Paper().end()) return "";
  const auto m = t->second.time_s.find(mode);
  if (m == t->second.time_s.end()) return "";
  return ratio ? fmt::format("{:.2f}", m->second / t->second.time_s.at("dc"))
               : fmt::format("{:.1f}", m->second);
}

std::string MeanStd(const Stat& s, int digits) {
  if (s.n == 0) return "–";
  return fmt::format("{:.{}f} ± {:.{}f}", s.mean, digits, s.std, digits);
}

bool InTest(const TaskPlan& t, int c) {
  return std::find(t.test.begin(), t.test.end(), c) != t.test.end();
}

// ---- Table I -----------------------------------------------------------------------------------

ErrorMap Table1Errors(const TaskData& data, int* missing, std::ostream* pairs = nullptr) {
  ErrorMap errors;
  for (const Job& j : data.table1) {
    const fs::path path = j.dir / "demonstration.csv";
    if (!fs::exists(path)) {
      ++*missing;
      continue;
    }
    const Eigen::MatrixX3d remote = ReadPositions(path);
    const Eigen::MatrixX3d demo = ReadPositions(data.demo_files[static_cast<std::size_t>(j.c - 1)]);
    const double e = data.plan->task == teleop::TaskKind::kTarget
                         ? SquaredEndPointError(remote, demo)
                         : MeanSquaredPathError(remote, demo);
    errors[{j.model, j.mode, InTest(*data.plan, j.c)}].push_back(kCm2 * e);
    if (pairs) {
      *pairs << fmt::format("{},{},{},{},{},{},{}\n", data.plan->name, j.model, j.mode,
                            InTest(*data.plan, j.c) ? "test" : "train", j.c, j.d,
                            core::FormatNumber(kCm2 * e));
    }
  }
  return errors;
}

std::string MetricName(teleop::TaskKind task) {
  return task == teleop::TaskKind::kTarget
             ? "squared end-point error of the remote end-effector against the demonstration "
               "recorded for the configuration (cm²)"
             : "mean squared error over time-aligned samples (0.1 s) of the remote end-effector "
               "path against the demonstration recorded for the configuration (cm²)";
}

// one task's Table I rows (Markdown and CSV) from its errors
void Table1Section(const std::string& title, const std::string& metric, const std::string& task,
                   const std::vector<LearnedModel>& models, const std::vector<std::string>& modes,
                   const ErrorMap& errors, const std::string& table, std::ostream& md,
                   std::ostream& csv) {
  const auto stat = [&](const std::string& model, const std::string& mode, bool test) {
    const auto it = errors.find({mode == "dc" ? "-" : model, mode, test});
    return it == errors.end() ? Stat{} : Summarise(it->second);
  };
  md << "### " << title << "\n\nMetric: " << metric
     << "; mean ± std over all (configuration, demonstration) pairs of the set.\n\n"
     << "| model | K | N_p | mode | train | test | ratio to DC (train / test) | paper's ratio "
        "(train / "
        "test) |\n|---|---|---|---|---|---|---|---|\n";
  const auto ratio = [](const Stat& s, const Stat& dc) {
    return s.n && dc.mean > 0 ? fmt::format("{:.2f}", s.mean / dc.mean) : std::string("–");
  };
  for (const LearnedModel& m : models) {
    const Stat dc_train = stat(m.variant.name, "dc", false),
               dc_test = stat(m.variant.name, "dc", true);
    for (const std::string& mode : modes) {
      const Stat train = stat(m.variant.name, mode, false), test = stat(m.variant.name, mode, true);
      md << fmt::format("| {} | {} | {} | {} | {} | {} | {} / {} | {} / {} |\n", m.variant.name,
                        m.variant.states, m.parameters, mode, MeanStd(train, 3), MeanStd(test, 3),
                        ratio(train, dc_train), ratio(test, dc_test), PaperRatio(task, mode, false),
                        PaperRatio(task, mode, true));
      for (bool t : {false, true}) {
        const Stat s = t ? test : train, dc = t ? dc_test : dc_train;
        csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", table, task, m.variant.name,
                           m.variant.states, m.parameters, mode, t ? "test" : "train", s.n,
                           s.n ? core::FormatNumber(s.mean) : "",
                           s.n ? core::FormatNumber(s.std) : "",
                           s.n && dc.mean > 0 ? core::FormatNumber(s.mean / dc.mean) : "",
                           PaperRatio(task, mode, t));
      }
    }
  }
  md << "\n";
}

void Table1(const ReproduceOptions& plan, const TaskData& data, std::ostream& md, std::ostream& csv,
            std::ostream& pairs, int* missing) {
  const ErrorMap errors = Table1Errors(data, missing, &pairs);
  Table1Section(data.plan->name, MetricName(data.plan->task), data.plan->name, data.models,
                plan.modes, errors, "simulation", md, csv);
}

// ---- Table II ----------------------------------------------------------------------------------

struct Outcome {
  bool success = false;
  double time_s = 0.0;
};

std::optional<Outcome> ReadOutcome(const fs::path& dir) {
  const fs::path file = dir / "metrics.json";
  if (!fs::exists(file)) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(core::ReadFile(file), nullptr, false);
  if (j.is_discarded()) throw core::FileFormatError(file.string(), "", "not valid JSON");
  Outcome o;
  o.success = j.value("success", false);
  o.time_s = j.value("completion_time_s", -1.0);
  return o;
}

// the families of a task's Table II jobs, in the order they ran (`-`: the mode configs' operator)
std::vector<std::string> Families(const TaskData& data) {
  std::vector<std::string> out;
  for (const Job& j : data.table2) {
    if (std::find(out.begin(), out.end(), j.family) == out.end()) out.push_back(j.family);
  }
  return out;
}

void Table2(const ReproduceOptions& plan, const TaskData& data, std::ostream& md, std::ostream& csv,
            int* missing) {
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<Outcome>> outcomes;
  for (const Job& j : data.table2) {
    const std::optional<Outcome> o = ReadOutcome(j.dir);
    if (!o) {
      ++*missing;
      continue;
    }
    outcomes[{j.family, j.model, j.mode}].push_back(*o);
  }
  const bool population = plan.table2.population.enabled;
  md << "### " << data.plan->name << "\n\nCompletion time (s): mean ± std over the successful "
     << "trials; success: successful / run"
     << (population ? fmt::format("; per family, {} operators × {} initial conditions",
                                  plan.table2.population.size, plan.table2.repeats)
                    : std::string())
     << ".\n\n"
     << "| operators | model | mode | success | time (s) | ratio to DC | paper (s) | paper's ratio |\n"
        "|---|---|---|---|---|---|---|---|\n";
  const auto times = [&](const std::string& family, const std::string& model,
                         const std::string& mode, int* ok, int* n) {
    std::vector<double> t;
    *ok = *n = 0;
    const auto it = outcomes.find({family, mode == "dc" ? "-" : model, mode});
    if (it == outcomes.end()) return Stat{};
    for (const Outcome& o : it->second) {
      ++*n;
      if (o.success) {
        ++*ok;
        t.push_back(o.time_s);
      }
    }
    return Summarise(t);
  };
  for (const std::string& family : Families(data)) {
    const std::string label = family == "-" ? "mode config" : family;
    for (const LearnedModel& m : data.models) {
      int dc_ok = 0, dc_n = 0;
      const Stat dc = times(family, m.variant.name, "dc", &dc_ok, &dc_n);
      for (const std::string& mode : plan.modes) {
        int ok = 0, n = 0;
        const Stat s = times(family, m.variant.name, mode, &ok, &n);
        const std::string ratio =
            s.n && dc.n ? fmt::format("{:.2f}", s.mean / dc.mean) : std::string("–");
        md << fmt::format("| {} | {} | {} | {}/{} | {} | {} | {} | {} |\n", label,
                          m.variant.name, mode, ok, n, MeanStd(s, 1), ratio,
                          PaperTime(data.plan->name, mode, false),
                          PaperTime(data.plan->name, mode, true));
        csv << fmt::format(
            "{},{},{},{},{},{},{},{},{},{},{}\n", data.plan->name, family, m.variant.name, mode, n,
            ok, s.n ? core::FormatNumber(s.mean) : "", s.n ? core::FormatNumber(s.std) : "",
            s.n && dc.n ? core::FormatNumber(s.mean / dc.mean) : "",
            PaperTime(data.plan->name, mode, false), PaperTime(data.plan->name, mode, true));
      }
    }
  }
  md << "\n";
}

// ---- plots -------------------------------------------------------------------------------------

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// a gnuplot string literal (double quotes: titles may hold apostrophes; noenhanced terminals)
std::string GpString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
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
  std::vector<std::string> titles;
  const auto block = [&](const Eigen::MatrixX3d& p, const std::string& title) {
    for (Eigen::Index k = 0; k < p.rows(); ++k)
      dat << p(k, 0) << " " << p(k, 1) << " " << p(k, 2) << "\n";
    dat << "\n\n";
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
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1200,520 noenhanced\nset output '" << stem << ".png'\n"
     << "set multiplot layout 1,2 title "
     << GpString(fmt::format("{}: demonstration {} replayed in configuration {} (Table I)",
                             data.plan->name, d, c))
     << "\n"
     << "set grid\nset key bottom left font ',9'\nset size ratio -1\n";
  for (const auto& [x, y, label] : {std::tuple{1, 2, "y (m)"}, std::tuple{1, 3, "z (m)"}}) {
    gp << "set xlabel 'x (m)'\nset ylabel '" << label << "'\nplot ";
    for (std::size_t i = 0; i < titles.size(); ++i) {
      gp << (i ? ", " : "") << "'" << stem << ".dat' index " << i << " using " << x << ":" << y
         << " with lines lw " << (i < 2 ? 3 : 1.5) << (i == 1 ? " dt 2" : "") << " title "
         << GpString(titles[i]);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  core::WriteFileAtomically(dir / (stem + ".gp"), gp.str());
  return stem;
}

// Table I and II per mode as bars with error bars (from the CSV rows just written)
std::string BarsPlot(const std::string& stem, const std::string& title, const std::string& ylabel,
                     const std::vector<std::tuple<std::string, Stat, Stat>>& rows,
                     const std::string& first, const std::string& second, const fs::path& dir) {
  std::ostringstream dat;
  for (const auto& [label, a, b] : rows) {
    dat << GpString(label) << " " << a.mean << " " << a.std << " " << b.mean << " " << b.std
        << "\n";
  }
  core::WriteFileAtomically(dir / (stem + ".dat"), dat.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,500 noenhanced\nset output '" << stem << ".png'\n"
     << "set title " << GpString(title) << "\nset ylabel " << GpString(ylabel)
     << "\nset grid ytics\n"
     << "set style data histograms\nset style histogram errorbars gap 2 lw 1\n"
     << "set style fill solid 0.6 border -1\nset yrange [0:*]\nset key top left\n"
     << "plot '" << stem << ".dat' using 2:3:xtic(1) title '" << first << "'";
  if (!second.empty()) gp << ", '' using 4:5 title '" << second << "'";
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

std::vector<std::string> Plots(const ReproduceOptions& plan, const std::vector<TaskData>& tasks,
                               const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<std::string> stems;
  for (const TaskData& data : tasks) {
    int ignored = 0;
    const auto errors = Table1Errors(data, &ignored);
    std::vector<std::tuple<std::string, Stat, Stat>> t1, t2;
    std::map<std::tuple<std::string, std::string, std::string>, std::vector<double>> times;
    for (const Job& j : data.table2) {
      const std::optional<Outcome> o = ReadOutcome(j.dir);
      if (o && o->success) times[{j.family, j.model, j.mode}].push_back(o->time_s);
    }
    const std::vector<std::string> families = Families(data);
    for (const std::string& mode : plan.modes) {
      for (const LearnedModel& m : data.models) {
        const std::string model = mode == "dc" ? "-" : m.variant.name;
        const std::string label = mode == "dc" ? "dc" : mode + " " + m.variant.name;
        const auto get = [&](bool test) {
          const auto it = errors.find({model, mode, test});
          return it == errors.end() ? Stat{} : Summarise(it->second);
        };
        t1.emplace_back(label, get(false), get(true));
        for (const std::string& family : families) {
          const auto it = times.find({family, model, mode});
          t2.emplace_back(family == "-" ? label : label + " " + family,
                          it == times.end() ? Stat{} : Summarise(it->second), Stat{});
        }
        if (mode == "dc") break;
      }
    }
    stems.push_back(BarsPlot("table1_" + data.plan->name, data.plan->name + ": Table I error",
                             data.plan->task == teleop::TaskKind::kTarget
                                 ? "squared end-point error (cm²)"
                                 : "mean squared path error (cm²)",
                             t1, "train", "test", dir));
    stems.push_back(BarsPlot("table2_" + data.plan->name,
                             fmt::format("{}: Table II completion time, {} s delay",
                                         data.plan->name, plan.table2.delay_s),
                             "completion time (s), successful trials", t2, "time", "", dir));
    const std::string paths = PathsPlot(plan, data, dir);
    if (!paths.empty()) stems.push_back(paths);
    const std::string model = ModelPlot(data, dir);
    if (!model.empty()) stems.push_back(model);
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

}  // namespace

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

void WriteReport(const ReproduceOptions& plan, const std::vector<TaskData>& tasks,
                 const std::vector<OfflineTable>& offline, const std::string& offline_note,
                 const RunOptions& r, const Summary& summary) {
  std::ostringstream t1md, t1csv, t1pairs, t2md, t2csv, models;
  t1pairs << "task,model,mode,set,configuration,demonstration,error_cm2\n";
  t1csv << "protocol,task,model,states,parameters,mode,set,pairs,mse_mean_cm2,mse_std_cm2,"
           "ratio_to_dc,paper_ratio_to_dc\n";
  t2csv << "task,family,model,mode,trials,successes,time_mean_s,time_std_s,ratio_to_dc,paper_time_s,"
           "paper_ratio_to_dc\n";
  models << "| task | model | K | frames | N_p | N_p (phase model) | log-likelihood | EM "
            "iterations | unused states |\n|---|---|---|---|---|---|---|---|---|\n";
  int missing1 = 0, missing2 = 0;
  for (const TaskData& data : tasks) {
    Table1(plan, data, t1md, t1csv, t1pairs, &missing1);
    Table2(plan, data, t2md, t2csv, &missing2);
    for (const LearnedModel& m : data.models) {
      models << fmt::format("| {} | {} | {} | {} | {} | {} | {:.1f} | {} | {} |\n", data.plan->name,
                            m.variant.name, m.variant.states, m.frames, m.parameters,
                            m.phase_parameters, m.log_likelihood, m.iterations, m.unused_states);
    }
  }
  std::ostringstream offmd;
  for (const OfflineTable& t : offline) {
    const bool real = t.name.find("real") != std::string::npos;
    Table1Section(t.name,
                  MetricName(t.task) +
                      " — the model's output alone (dc: the demonstration "
                      "itself; sc: GMR on every sample; ac: the plan from the "
                      "first sample; vfc: GMR on the phase of normalised time)",
                  t.task == teleop::TaskKind::kTarget ? "target" : "valve", t.models, plan.modes,
                  t.errors, real ? "offline_real" : "offline", offmd, t1csv);
  }
  if (!offline_note.empty()) offmd << offline_note << "\n\n";
  t1md << "## Offline (model output only)\n\n" << offmd.str();
  core::WriteFileAtomically(r.out_dir / "table1.md", t1md.str());
  core::WriteFileAtomically(r.out_dir / "table1.csv", t1csv.str());
  core::WriteFileAtomically(r.out_dir / "table1_pairs.csv", t1pairs.str());
  core::WriteFileAtomically(r.out_dir / "table2.md", t2md.str());
  core::WriteFileAtomically(r.out_dir / "table2.csv", t2csv.str());
  core::WriteFileAtomically(r.out_dir / "models.md", models.str());
  const std::vector<std::string> plots = Plots(plan, tasks, r.out_dir / "plots");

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
                missing1 + missing2 ? fmt::format(", {} without results", missing1 + missing2)
                                    : std::string(),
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
         << models.str() << "\n"
         << "- **Table I** (task error): each demonstration d replayed by the recorded operator "
            "while the remote scene is in configuration c (the scene and link of c's own "
            "demonstration: no delay), switched to the mode at the start, through the full "
            "simulation (delay line, assistance engine, tracker, physics); the remote "
            "end-effector path is compared with the demonstration recorded for c. Direct "
            "control's error is the spread between the demonstrations.\n"
         << Table2Protocol(plan)
         << "The paper's numbers are from a person on a real Baxter; compare through the ratios to "
            "DC on the same protocol. Its \"cm\" are mean squared errors: ours are in cm², "
            "stated per table. Where an ordering of the paper does not appear here, "
            "`docs/RESULTS.md` in the source tree says why, with the measurements.\n\n"
         << "## Table I\n\n"
         << t1md.str() << "## Table II\n\n"
         << t2md.str() << "## Plots\n\n";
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

}  // namespace teleassist::reproduce
