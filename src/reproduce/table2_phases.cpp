// Where Table II's time goes: per cell, the mean duration of each of the operator's phases (from
// the trials' events.csv), with its interval (report.hpp). A mode that saves time in one phase and
// loses it in another shows it here.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "report.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/stats/bootstrap.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;

// a trial's phase intervals: each phase from its first start to the next phase's first start
// (or the success), in the order the trial entered them
std::vector<std::pair<std::string, double>> PhaseDurations(const fs::path& events) {
  std::vector<std::pair<std::string, double>> starts;
  double success = NAN;
  std::istringstream in(core::ReadFile(events));
  std::string line;
  std::getline(in, line);  // header t,event,value,detail
  while (std::getline(in, line)) {
    const std::size_t a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    if (c == std::string::npos) continue;
    const std::string event = line.substr(a + 1, b - a - 1);
    const double t = std::strtod(line.c_str(), nullptr);
    if (event == "success" && std::isnan(success)) success = t;
    if (event != "phase") continue;
    const std::string name = line.substr(c + 1);
    bool seen = false;
    for (const auto& s : starts) seen = seen || s.first == name;
    if (!seen) starts.emplace_back(name, t);
  }
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const double end = i + 1 < starts.size() ? starts[i + 1].second : success;
    if (!std::isnan(end)) out.emplace_back(starts[i].first, end - starts[i].second);
  }
  return out;
}

}  // namespace

std::string Table2Phases(const ReproduceOptions& plan, const TaskData& data, std::uint64_t seed,
                         std::ostream& csv) {
  // durations per (family, model, mode) and phase, successful trials only, phases in the order
  // first seen
  std::map<Table2Key, std::map<std::string, std::vector<double>>> cells;
  std::vector<std::string> phases;
  for (const Job& j : data.table2) {
    const std::optional<Outcome> o = ReadOutcome(j.dir);
    if (!o || !o->success || !fs::exists(j.dir / "events.csv")) continue;
    for (const auto& [phase, d] : PhaseDurations(j.dir / "events.csv")) {
      cells[{j.family, j.model, j.mode}][phase].push_back(d);
      if (std::find(phases.begin(), phases.end(), phase) == phases.end()) phases.push_back(phase);
    }
  }
  std::ostringstream md;
  md << "Where the time goes (" << data.plan->name
     << "): the mean duration (s) of each of the operator's phases over the successful trials, "
        "from its start to the next phase's (the last to the success), with its 95 % BCa "
        "interval; n trials in parentheses. A mode that ends a phase on the operator's behalf "
        "(AC) skips its phases.\n\n| operators | model | mode |";
  for (const std::string& p : phases) md << " " << p << " |";
  md << "\n|---|---|---|";
  for (std::size_t i = 0; i < phases.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& family : Table2Families(data)) {
    for (const LearnedModel& m : data.models) {
      for (const std::string& mode : plan.modes) {
        if (mode == "dc" && &m != &data.models.front()) continue;  // one dc row per family
        const std::string model = mode == "dc" ? "-" : m.variant.name;
        const auto it = cells.find({family, model, mode});
        if (it == cells.end()) continue;
        md << fmt::format("| {} | {} | {} |", family == "-" ? "mode config" : family,
                          m.variant.name, mode);
        for (const std::string& p : phases) {
          const auto d = it->second.find(p);
          if (d == it->second.end()) {
            md << " – |";
            continue;
          }
          stats::BootstrapOptions o;
          o.seed = stats::SeedFor(seed, fmt::format("table2_phases/{}/{}/{}/{}/{}", data.plan->name,
                                                    family, model, mode, p));
          const stats::SampleSummary s = stats::Summarize(d->second, o);
          md << " " << WithInterval(s.mean, 2, s.n) << " (" << s.n << ") |";
          csv << fmt::format("{},{},{},{},{},{},{},{},{}\n", data.plan->name, family, model, mode,
                             p, s.n, Field(s.mean.value), Field(s.mean.ci.lo), Field(s.mean.ci.hi));
        }
        md << "\n";
      }
    }
  }
  return md.str() + "\n";
}

}  // namespace teleassist::reproduce
